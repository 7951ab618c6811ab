"""The SUMO ParallelEnv: API, phases read from the net, yellow and min-green, observations."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("libsumo")
pytestmark = pytest.mark.sumo

from mairl.envs.sumo.network import read_network  # noqa: E402
from mairl.envs.sumo.scenarios import resco  # noqa: E402
from mairl.envs.traffic.state_codec import decode_state, discretise, encode_levels  # noqa: E402


def test_parallel_api(make_env):
    from pettingzoo.test import parallel_api_test

    parallel_api_test(make_env(horizon=60), num_cycles=30)


def test_parallel_api_raw_observations(make_env):
    from pettingzoo.test import parallel_api_test

    env = make_env(horizon=40, observation="raw")
    parallel_api_test(env, num_cycles=10)
    obs, _ = env.reset(seed=0)
    assert obs["A0"].shape == (3 * 4 + 1,)


@pytest.mark.parametrize("name", ["grid2x2", "cologne8"])
def test_phases_match_the_program_sumo_runs(name, make_env, grid2x2):
    """The env's green phases are the green phases of the program SUMO itself loaded
    (read back through libsumo, independently of the env's XML parser)."""
    from mairl.envs.sumo import SumoTrafficEnv

    sc = grid2x2 if name == "grid2x2" else resco(name)
    env = SumoTrafficEnv(**{**sc.env_kwargs(), "horizon": 10}, signal_control="program")
    try:
        env.reset(seed=0)
        for agent in env.possible_agents:
            logic = env._sim.trafficlight.getAllProgramLogics(agent)[0]
            greens = []
            for phase in logic.phases:
                s = phase.state
                if ("G" in s or "g" in s) and "y" not in s.lower() and s not in greens:
                    greens.append(s)
            assert env.lights[agent].green_states == tuple(greens)
            assert env.observation_space(agent).n == 3 ** len(greens)
            assert env.action_space(agent).n == len(greens)
    finally:
        env.close()


def test_cologne8_has_lights_of_different_phase_counts():
    net = read_network(resco("cologne8").net_file)
    assert sorted({light.n_phases for light in net.lights.values()}) == [2, 3, 4]


@pytest.mark.parametrize(
    "yellow_time, min_green, delta_time", [(3, 10, 1), (2, 5, 1), (4, 0, 1), (3, 7, 5)]
)
def test_yellow_and_min_green_hold_whatever_the_agent_asks(
    make_env, signal_trace, yellow_time, min_green, delta_time
):
    env = make_env(delta_time=delta_time, yellow_time=yellow_time, min_green=min_green, horizon=400)
    rng = np.random.default_rng(0)
    env.reset(seed=3)
    recorder = env._sim = signal_trace(env._sim, env.possible_agents)
    while env.agents:  # a hostile agent: a different phase nearly every step
        env.step({a: int(rng.integers(4)) for a in env.possible_agents})
    trace = recorder.trace
    for agent, states in trace.items():
        greens = env.lights[agent].green_states
        runs = []  # (state, length) of consecutive equal signal states
        for s in states:
            if runs and runs[-1][0] == s:
                runs[-1][1] += 1
            else:
                runs.append([s, 1])
        assert len(runs) > 10, "the agent should have switched often"
        for i, (state, length) in enumerate(runs[:-1]):
            if state in greens:
                if i > 0:  # the first green started before the trace
                    assert length >= min_green, f"{agent}: green {state} held only {length}s"
                nxt = runs[i + 1][0]
                lost = [n for c, n in zip(state, nxt, strict=True) if c in "Gg" and n not in "Gg"]
                if nxt in greens:  # allowed only when no link loses its green
                    assert not lost
                else:  # every link green now and not green next shows yellow
                    assert lost and all(n == "y" for n in lost)
            else:
                assert "y" in state and length == yellow_time
                assert runs[i + 1][0] in greens


def test_min_green_blocks_an_early_switch(make_env):
    env = make_env(delta_time=1, yellow_time=3, min_green=8, horizon=60)
    env.reset(seed=0)
    phases, times = [], []
    for _ in range(20):
        _, _, _, _, infos = env.step({a: 1 for a in env.possible_agents})
        phases.append(infos["A0"]["phase"])
        times.append(infos["A0"]["time_in_phase"])
    # Infos after step j describe time j + 1. Green 0 runs [0, 8) s, yellow [8, 11) s
    # (reported as phase 0 in transition), then green 1 from 11 s.
    assert phases == [0] * 10 + [1] * 10
    assert times == [1, 2, 3, 4, 5, 6, 7, 8, 0, 0, *range(0, 10)]


def test_observation_is_the_density_code_of_the_served_lanes(make_env):
    """Recompute every light's state index from libsumo lane counts, independently."""
    env = make_env(horizon=200)
    obs, _ = env.reset(seed=1)
    for _ in range(30):
        obs, _, _, _, infos = env.step({a: 0 for a in env.possible_agents})
    sim = env._sim
    for agent in env.possible_agents:
        light = env.lights[agent]
        dens = []
        for lanes in light.phase_in_lanes:
            count = sum(sim.lane.getLastStepVehicleNumber(ln) for ln in lanes)
            cap = sum(max(1.0, sim.lane.getLength(ln) / 7.5) for ln in lanes)
            dens.append(count / cap)
        levels = discretise(dens, env.thresholds)
        assert obs[agent] == encode_levels(levels, light.n_phases)
        assert np.array_equal(decode_state(obs[agent], light.n_phases), levels)
        halted = sum(sim.lane.getLastStepHaltingNumber(ln) for ln in light.in_lanes)
        assert infos[agent]["agent_waiting"] == halted
    assert infos["A0"]["in_network"] == sim.vehicle.getIDCount()
    assert infos["A0"]["entered"] - infos["A0"]["exited"] == infos["A0"]["in_network"]


def test_program_mode_reports_the_phase_sumo_shows(make_env):
    env = make_env(signal_control="program", delta_time=1, horizon=100)
    env.reset(seed=0)
    seen = set()
    for _ in range(99):
        _, _, _, _, infos = env.step({})
        state = env._sim.trafficlight.getRedYellowGreenState("A0")
        if not infos["A0"]["in_transition"]:
            assert env.lights["A0"].green_states[infos["A0"]["phase"]] == state
            seen.add(infos["A0"]["phase"])
    assert len(seen) >= 2


def test_same_seed_same_run_and_traci_matches_libsumo(make_env):
    def run(env, seed=7):
        env.reset(seed=seed)
        out = []
        for t in range(30):
            _, r, _, _, _ = env.step({a: (t // 4) % 4 for a in env.possible_agents})
            out.append(sum(r.values()))
        env.close()
        return out

    first = run(make_env(horizon=300))
    assert run(make_env(horizon=300)) == first
    assert run(make_env(horizon=300, backend="traci")) == first
    assert run(make_env(horizon=300), seed=8) != first


def test_two_libsumo_envs_conflict_but_traci_envs_coexist(make_env):
    from mairl.envs.sumo import SumoError

    a = make_env()
    a.reset(seed=0)
    with pytest.raises(SumoError, match="backend='traci'"):
        make_env().reset(seed=0)
    b, c = make_env(backend="traci"), make_env(backend="traci")
    b.reset(seed=0)
    c.reset(seed=0)
    b.step({x: 0 for x in b.possible_agents})
    c.step({x: 1 for x in c.possible_agents})
    a.close()
    make_env().reset(seed=0)  # libsumo free again


def test_bad_actions_are_rejected(make_env):
    from mairl.errors import ValidationError

    env = make_env()
    env.reset(seed=0)
    with pytest.raises(ValidationError, match=r"0\.\.3"):
        env.step({a: 4 for a in env.possible_agents})
    with pytest.raises(ValidationError, match="lack agent"):
        env.step({"A0": 0})


def test_actuated_control_runs_sumo_actuated_program(make_env):
    env = make_env(signal_control="actuated", delta_time=1, horizon=400)
    env.reset(seed=2)
    assert env._sim.trafficlight.getProgram("A1") == "mairl-actuated"
    greens, run, last = [], 0, None
    while env.agents:
        _, _, _, _, infos = env.step({})
        phase = None if infos["A1"]["in_transition"] else infos["A1"]["phase"]
        if phase == last:
            run += 1
        else:
            if last is not None:
                greens.append(run)
            last, run = phase, 1
    assert len(set(greens)) > 2, "actuated greens should vary with traffic"
    assert min(greens) >= env.min_green


def test_sumocfg_begin_and_horizon():
    from mairl.envs.sumo import SumoTrafficEnv
    from mairl.envs.sumo.scenarios import resco_folder

    env = SumoTrafficEnv(sumocfg=resco_folder() / "cologne8" / "cologne8.sumocfg", horizon=20)
    try:
        _, infos = env.reset(seed=0)
        first = next(iter(infos.values()))
        assert first["time"] == 25200.0
        steps = 0
        while env.agents:
            env.step({a: 0 for a in env.possible_agents})
            steps += 1
        assert steps == 4
    finally:
        env.close()
