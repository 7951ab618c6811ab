"""Observations, phase counts, max-pressure weights and rewards against direct recomputation."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.envs.traffic import GridConfig, TrafficSim
from mairl.envs.traffic.rewards import delay_reward, pressure_reward, queue_reward
from mairl.envs.traffic.state_codec import encode_levels

from .helpers import check_invariants

N, E, S, W = 0, 1, 2, 3
# Geometry written out independently of the simulator's tables: the phase serves these
# (approach side, movement) pairs; a vehicle from side d heads opposite to it.
SERVED = {
    0: [(N, "T"), (N, "R"), (S, "T"), (S, "R")],
    1: [(E, "T"), (E, "R"), (W, "T"), (W, "R")],
    2: [(N, "L"), (S, "L")],
    3: [(E, "L"), (W, "L")],
}
HEADING = {N: S, S: N, E: W, W: E}
LEFT_OF = {N: W, E: N, S: E, W: S}
RIGHT_OF = {N: E, E: S, S: W, W: N}
MOVE_INDEX = {"L": 0, "T": 1, "R": 2}
STEP = {N: (-1, 0), E: (0, 1), S: (1, 0), W: (0, -1)}


def _downstream(node: int, side: int, move: str, rows: int, cols: int) -> int | None:
    """Link entered by the movement, or None for an exit."""
    h = HEADING[side]
    out = {"T": h, "L": LEFT_OF[h], "R": RIGHT_OF[h]}[move]
    r, c = divmod(node, cols)
    rr, cc = r + STEP[out][0], c + STEP[out][1]
    if not (0 <= rr < rows and 0 <= cc < cols):
        return None
    return 4 * (rr * cols + cc) + HEADING[out]  # enters the neighbour from the far side


def _vehicles_on(sim: TrafficSim, link: int) -> list[int]:
    """Vehicle ids on a link, travel section and queues, read from the ring buffers."""
    tw, qw = sim.tr_data.shape[2], sim.q_data.shape[3]
    ids = [
        sim.tr_data[0, link, (sim.tr_head[0, link] + j) % tw] for j in range(sim.tr_cnt[0, link])
    ]
    for m in range(3):
        head, cnt = sim.q_head[0, link, m], sim.q_cnt[0, link, m]
        ids += [sim.q_data[0, link, m, (head + j) % qw] for j in range(cnt)]
    return [int(v) for v in ids]


def _expected(sim: TrafficSim) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    cfg, net = sim.config, sim.net
    n = cfg.n_agents
    counts = np.zeros((n, 4), np.int64)
    queues = np.zeros((n, 4), np.int64)
    pressure = np.zeros((n, 4))
    for node in range(n):
        for p, pairs in SERVED.items():
            for side, move in pairs:
                link, m = 4 * node + side, MOVE_INDEX[move]
                on_link = [v for v in _vehicles_on(sim, link)
                           if net.route_move[link, sim.v_dest[0, v]] == m]  # fmt: skip
                counts[node, p] += len(on_link)
                queues[node, p] += sim.q_cnt[0, link, m]
                dn = _downstream(node, side, move, cfg.rows, cfg.cols)
                pressure[node, p] += sim.q_cnt[0, link, m] / net.link_cap[link]
                if dn is not None:
                    pressure[node, p] -= sim.occ[0, dn] / net.link_cap[dn]
    return counts, queues, pressure


@pytest.mark.parametrize("count_mode", ["link", "queue"])
def test_phase_counts_pressure_and_levels_match_definitions(count_mode: str) -> None:
    cfg = GridConfig(rows=2, cols=3, arrival_rate=0.15, ramp_rate=0.4, count_mode=count_mode)
    sim = TrafficSim(cfg, seed=5)
    rng = np.random.default_rng(1)
    checked_congested = False
    for t in range(400):
        sim.step(rng.integers(0, 4, size=cfg.n_agents) if t % 7 == 0 else sim.phase[0])
        if t % 23:
            continue
        counts, queues, pressure = _expected(sim)
        want = queues if count_mode == "queue" else counts
        assert np.array_equal(sim.phase_counts[0], want)
        assert np.array_equal(sim.phase_queues[0], queues)
        np.testing.assert_allclose(sim.phase_pressure[0], pressure, atol=1e-12)
        t1, t2 = cfg.thresholds
        levels = (want >= t1).astype(int) + (want >= t2)
        assert np.array_equal(sim.levels[0], levels)
        assert np.array_equal(sim.obs_index[0], encode_levels(levels))
        checked_congested |= bool(np.any(levels == 2)) and bool(np.any(pressure < 0))
        check_invariants(sim)
    assert checked_congested


def test_rewards() -> None:
    cfg = GridConfig(rows=2, cols=2, arrival_rate=0.2, ramp_rate=0.5, entry_buffer=20)
    sim = TrafficSim(cfg, seed=2)
    for t in range(300):
        sim.step(np.full(4, (t // 30) % 4))
    net = sim.net
    assert np.array_equal(queue_reward(sim)[0], -sim.q_cnt[0, :16].reshape(4, 12).sum(axis=1))
    for node in range(4):
        incoming = sim.q_cnt[0, 4 * node : 4 * node + 4].sum()
        outgoing = sum(
            sim.occ[0, net.node_out[node, side]]
            for side in range(4)
            if net.link_from[net.node_out[node, side]] == node and net.exit_of_link[
                net.node_out[node, side]] < 0
        )  # fmt: skip
        assert pressure_reward(sim)[0, node] == -abs(incoming - outgoing)
        buffered = sum(
            sim.buf_cnt[0, k] for k, (nd, _side) in enumerate(net.boundary) if nd == node
        )
        assert delay_reward(sim)[0, node] == -(incoming + buffered) * cfg.step_seconds
    assert sim.buf_cnt[0].sum() > 0  # the delay reward saw buffered vehicles


def test_max_pressure_beats_holding_one_phase() -> None:
    """A sanity check of the pressure weights: serving the largest one drains the grid."""
    cfg = GridConfig()
    results = {}
    for name in ("max_pressure", "hold_ns"):
        sim = TrafficSim(cfg, seed=0)
        waiting = []
        for _ in range(1500):
            if name == "max_pressure":
                best = sim.phase_pressure[0].argmax(axis=1)
                act = np.where(sim.time_in_phase[0] >= 8, best, sim.phase[0])
            else:
                act = np.zeros(4, np.int64)
            sim.step(act)
            waiting.append(sim.measures()["waiting"])
        results[name] = np.mean(waiting[500:])
    assert results["max_pressure"] < 0.25 * results["hold_ns"]
