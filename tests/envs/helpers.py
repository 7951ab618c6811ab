"""Shared helpers of the traffic-grid tests."""

from __future__ import annotations

import numpy as np

from mairl.envs.traffic import GridConfig, TrafficSim
from mairl.envs.traffic.network import PHASE_MOVES, PHASE_SIDES


def quiet_sim(**config: object) -> TrafficSim:
    """A simulator with no random demand (vehicles only by ``add_vehicle``)."""
    cfg = GridConfig(**{"arrival_rate": 0.0, "ramp_rate": 0.0, **config})
    return TrafficSim(cfg, seed=0)


def phase_serving(side: int, move: int) -> int:
    """The phase (0-based) that serves ``move`` on the approach from ``side``."""
    for p in range(4):
        for s, m in zip(PHASE_SIDES[p], PHASE_MOVES[p], strict=True):
            if s == side and m == move:
                return p
    raise AssertionError(f"no phase serves side {side} move {move}")


def route_phases(sim: TrafficSim, entry: int, exit_: int) -> np.ndarray:
    """Actions that give a vehicle from ``entry`` to ``exit_`` green all along its route."""
    net = sim.net
    actions = np.zeros(sim.n_agents, np.int64)
    for link in net.route(entry, exit_)[:-1]:
        node, side = divmod(link, 4)
        actions[node] = phase_serving(side, int(net.route_move[link, exit_]))
    return actions


def check_invariants(sim: TrafficSim, b: int = 0) -> None:
    """Conservation and bookkeeping identities that hold after every step."""
    m = sim.measures(b)
    n_in = 4 * sim.net.n_nodes
    allocated = sim._pool - int(sim._free_top[b])
    assert m["entered"] - m["exited"] == m["in_network"] == allocated == int(sim.occ[b].sum())
    assert m["arrivals"] == m["entered"] + m["buffered"] + m["dropped"]
    assert m["buffered"] == int(sim.buf_cnt[b].sum())
    assert np.array_equal(sim.mov_cnt[b, :n_in].sum(axis=1), sim.occ[b, :n_in])
    assert np.all(sim.q_cnt[b] <= sim.mov_cnt[b])
    assert np.all(sim.occ[b, :n_in] <= sim.net.link_cap[:n_in])
    assert int(sim.agent_waiting[b].sum()) == m["waiting"] == int(sim.q_cnt[b].sum())
