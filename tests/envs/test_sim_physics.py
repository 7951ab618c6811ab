"""Physics of the grid: free flow, red lights, spillback, lost time, saturation, conservation."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mairl.envs.traffic import GridConfig, TrafficSim
from mairl.envs.traffic.network import EAST, NORTH, SOUTH, WEST

from .helpers import check_invariants, quiet_sim, route_phases


def _point(sim: TrafficSim, node: int, side: int) -> int:
    return sim.net.boundary.index((node, side))


def _run_until_exit(sim: TrafficSim, actions: np.ndarray, limit: int = 500) -> int:
    for _ in range(limit):
        sim.step(actions)
        check_invariants(sim)
        if sim.measures()["exited"]:
            return sim.measures()["time"]
    raise AssertionError("vehicle never left")


def test_lone_vehicle_takes_free_flow_time_by_hand() -> None:
    # S1 north -> S4 south on a 2 x 2 grid: S1 through, S3 left (towards S4), S4 right.
    sim = quiet_sim(link_length=50.0, boundary_length=80.0, speed=10.0, lost_time=0.0)
    entry, exit_ = _point(sim, 0, NORTH), _point(sim, 3, SOUTH)
    expected_steps = 8 + 5 + 5 + 8  # entry link, S1->S3, S3->S4, exit link
    assert sim.free_flow_time(entry, exit_) == expected_steps
    sim.add_vehicle(entry, exit_)
    actions = np.array([0, 0, 2, 1])
    _run_until_exit(sim, actions)
    m = sim.measures()
    assert m["exited"] == 1
    assert m["mean_travel_time"] == expected_steps
    assert m["mean_delay"] == 0.0
    assert m["in_network"] == 0


@pytest.mark.parametrize("step_seconds", [1.0, 2.0])
def test_every_route_takes_its_free_flow_time_when_green(step_seconds: float) -> None:
    sim = quiet_sim(rows=3, cols=2, lost_time=0.0, step_seconds=step_seconds, link_length=70.0)
    k = sim.net.n_boundary
    for entry, exit_ in itertools.product(range(k), range(k)):
        if entry == exit_:
            continue
        sim.reset(seed=0)
        sim.add_vehicle(entry, exit_)
        _run_until_exit(sim, route_phases(sim, entry, exit_))
        m = sim.measures()
        # The trip left at the end of step ``time - 1``, ``time - 1`` steps after departure.
        assert m["mean_travel_time"] == sim.free_flow_time(entry, exit_)
        assert m["mean_delay"] == 0.0
        assert (m["time"] - 1) * step_seconds == m["mean_travel_time"]
        manhattan = len(sim.net.route(entry, exit_)) - 2
        r0, c0 = divmod(sim.net.boundary[entry][0], 2)
        r1, c1 = divmod(sim.net.boundary[exit_][0], 2)
        assert manhattan == abs(r1 - r0) + abs(c1 - c0)


def test_red_light_holds_and_lost_time_serves_nobody() -> None:
    for lost in (0, 3):
        sim = quiet_sim(rows=1, cols=1, lost_time=float(lost))
        ff_entry, ff_exit = 10, 10
        sim.add_vehicle(_point(sim, 0, NORTH), _point(sim, 0, SOUTH))
        red = np.array([1])  # east-west through: the north approach is red
        switch_at = 40
        for t in range(switch_at):
            sim.step(red)
            check_invariants(sim)
            assert sim.measures()["exited"] == 0
            assert sim.agent_waiting[0, 0] == (1 if t >= ff_entry else 0)
        green = np.array([0])
        for j in range(lost):  # lost time: queued, green chosen, nobody served
            sim.step(green)
            assert sim.agent_waiting[0, 0] == 1
            assert sim.lost_left[0, 0] == lost - 1 - j and sim.phase[0, 0] == 0
        sim.step(green)  # served now
        assert sim.agent_waiting[0, 0] == 0
        exit_step = _run_until_exit(sim, green) - 1
        assert exit_step == switch_at + lost + ff_exit
        m = sim.measures()
        assert m["mean_travel_time"] == switch_at + lost + ff_exit
        assert m["mean_delay"] == m["mean_travel_time"] - (ff_entry + ff_exit)


def test_full_link_blocks_upstream() -> None:
    # 1 x 2 grid: vehicles S1 west -> S2 east; S2 stays north-south so S1->S2 fills up.
    sim = quiet_sim(rows=1, cols=2, lost_time=0.0, entry_buffer=200)
    entry, exit_ = _point(sim, 0, WEST), _point(sim, 1, EAST)
    middle = 4 * 1 + WEST  # the link into S2 from its west side
    entry_link = int(sim.net.entry_link[entry])
    cap = int(sim.net.link_cap[middle])
    for _ in range(cap + 30):
        sim.add_vehicle(entry, exit_)
    hold = np.array([1, 0])  # S1 green east-west, S2 green north-south
    for _ in range(300):
        sim.step(hold)
        check_invariants(sim)
        assert sim.occ[0, middle] <= cap
    assert sim.occ[0, middle] == cap
    assert sim.q_cnt[0, entry_link].sum() > 0  # queued at a green light: blocked
    assert sim.measures()["exited"] == 0
    before = sim.measures()["waiting"]
    for _ in range(5):  # still blocked while S2 is red
        sim.step(hold)
    assert sim.measures()["waiting"] == before
    release = np.array([1, 1])
    for _ in range(600):
        sim.step(release)
        check_invariants(sim)
    m = sim.measures()
    assert m["exited"] == cap + 30 and m["in_network"] == 0 and m["buffered"] == 0


def test_saturation_flow_spaces_departures() -> None:
    sim = quiet_sim(rows=1, cols=1, lost_time=0.0, saturation_flow=0.5)
    for _ in range(8):
        sim.add_vehicle(_point(sim, 0, SOUTH), _point(sim, 0, NORTH))
    for _ in range(30):
        sim.step(np.array([1]))
    exits = []
    for _ in range(60):
        sim.step(np.array([0]))
        exits.append(sim.measures()["throughput"])
    times = np.flatnonzero(exits)
    assert len(times) == 8 and np.all(np.diff(times) == 2)


def test_conservation_under_heavy_random_control() -> None:
    cfg = GridConfig(rows=3, cols=3, arrival_rate=0.3, ramp_rate=0.9, entry_buffer=50)
    sim = TrafficSim(cfg, seed=3)
    rng = np.random.default_rng(0)
    for _ in range(600):
        sim.step(rng.integers(0, 4, size=9))
        check_invariants(sim)
    m = sim.measures()
    assert m["dropped"] > 0 and m["exited"] > 0  # the heavy case really is congested


@pytest.mark.parametrize(("process", "var_ratio"), [("poisson", 1.0), ("bernoulli", 0.7)])
def test_arrival_processes_have_their_rates(process: str, var_ratio: float) -> None:
    rate, steps = 0.3, 20000
    cfg = GridConfig(rows=1, cols=1, arrival_rate=rate, ramp_rate=rate, arrival_process=process)
    sim = TrafficSim(cfg, seed=11)
    counts = np.empty(steps)
    for t in range(steps):
        sim.step(np.array([(t // 10) % 4]))
        counts[t] = sim.measures()["step_arrivals"]
    mean = rate * 4
    assert abs(counts.mean() - mean) < 5 * np.sqrt(mean / steps)
    expected_var = mean * var_ratio  # Bernoulli: 4 p (1 - p) = 0.7 * mean at p = 0.3
    assert abs(counts.var() / expected_var - 1) < 0.06


@settings(max_examples=30, deadline=None)
@given(
    rows=st.integers(1, 3),
    cols=st.integers(1, 3),
    rate=st.floats(0.0, 0.8),
    lanes=st.integers(1, 3),
    length=st.floats(8.0, 120.0),
    step_seconds=st.sampled_from([0.5, 1.0, 3.0]),
    lost=st.floats(0.0, 6.0),
    saturation=st.floats(0.2, 2.5),
    process=st.sampled_from(["poisson", "bernoulli"]),
    buffer=st.integers(1, 30),
    seed=st.integers(0, 2**32),
)
def test_invariants_hold_for_any_configuration(
    rows, cols, rate, lanes, length, step_seconds, lost, saturation, process, buffer, seed
) -> None:
    if process == "bernoulli":
        rate = min(rate, 1.0 / step_seconds)
    cfg = GridConfig(
        rows=rows, cols=cols, arrival_rate=rate, ramp_rate=None, lanes=lanes,
        link_length=length, boundary_length=length, step_seconds=step_seconds, lost_time=lost,
        saturation_flow=saturation, arrival_process=process, entry_buffer=buffer,
    )  # fmt: skip
    sim = TrafficSim(cfg, seed=seed)
    rng = np.random.default_rng(seed)
    for t in range(150):
        sim.step(rng.integers(0, 4, size=rows * cols) if t % 5 == 0 else sim.phase[0])
        check_invariants(sim)
        m = sim.measures()
        if m["exited"]:
            assert m["mean_delay"] >= 0.0


@pytest.mark.parametrize(("batch_size", "parallel"), [(1, False), (3, True)])
def test_a_held_decision_is_its_single_steps_summarised(batch_size: int, parallel: bool) -> None:
    # advance(hold) runs the hold compiled; stepping one second at a time in a twin sim
    # and summarising by hand (levels and waiting averaged, per-step counts summed, the
    # cumulative rest at the end) must give the same numbers and the same next state
    from mairl.envs.traffic import kernel as K

    cfg = GridConfig(rows=2, cols=2, arrival_rate=0.2)
    held = TrafficSim(cfg, batch_size=batch_size, parallel=parallel, seed=7)
    single = TrafficSim(cfg, batch_size=batch_size, seed=7)
    rng = np.random.default_rng(0)
    levels = [K.IN_NETWORK, K.WAITING, K.BUFFERED]
    per_step = list(range(K.STEP_ARRIVALS, K.STEP_DELAY + 1))
    rest = [c for c in range(K.N_STATS) if c not in levels + per_step]
    for _ in range(30):
        actions = rng.integers(0, 4, size=(batch_size, cfg.n_agents))
        hold = int(rng.integers(2, 7))
        held.step(actions, hold=hold)
        stats, waiting = [], []
        for _ in range(hold):
            single.step(actions)
            stats.append(single.stats.astype(np.float64))
            waiting.append(single.agent_waiting.astype(np.float64))
        stats = np.stack(stats)
        assert held.held_steps == hold
        np.testing.assert_array_equal(held.stats, single.stats)
        np.testing.assert_array_equal(held.obs_index, single.obs_index)
        np.testing.assert_allclose(held.held_stats[:, levels], stats[:, :, levels].mean(axis=0))
        np.testing.assert_array_equal(held.held_stats[:, per_step], stats[:, :, per_step].sum(0))
        np.testing.assert_array_equal(held.held_stats[:, rest], stats[-1][:, rest])
        np.testing.assert_allclose(held.held_waiting, np.mean(waiting, axis=0))
