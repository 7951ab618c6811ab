"""Gymnasium / PettingZoo conformance, registration, infos, rendering."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test, parallel_seed_test

import mairl.envs.traffic as traffic
from mairl.envs.traffic.state_codec import N_STATES, decode_state

INFO_KEYS = {
    "entered", "exited", "in_network", "waiting", "arrivals", "throughput", "buffered",
    "mean_travel_time", "mean_delay", "phase", "time_in_phase", "phase_counts",
    "phase_pressure", "agent_waiting", "phase_queues", "lost_time_left",
}  # fmt: skip


@pytest.mark.parametrize("observation", ["index", "levels", "counts"])
def test_pettingzoo_api(observation: str) -> None:
    parallel_api_test(traffic.parallel_env(seed=1, observation=observation), num_cycles=300)


def test_pettingzoo_seed() -> None:
    parallel_seed_test(lambda: traffic.parallel_env(rows=2, cols=3), num_cycles=300)


@pytest.mark.parametrize("env_id", traffic.ENV_IDS)
def test_gymnasium_make_and_check(env_id: str) -> None:
    env = gym.make(env_id, render_mode="rgb_array")
    check_env(env.unwrapped)
    env.reset(seed=0)
    env.step(env.action_space.sample())
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3


@pytest.mark.parametrize("observation", ["levels", "counts"])
def test_gymnasium_observation_modes(observation: str) -> None:
    check_env(
        traffic.TrafficGridEnv(rows=1, cols=3, observation=observation), skip_render_check=True
    )
    env = traffic.IntersectionEnv(2, 2, agent="S4", observation=observation)
    check_env(env, skip_render_check=True)


def test_registration_waits_for_the_traffic_package() -> None:
    code = (
        "import gymnasium, mairl\n"
        "assert 'mairl/TrafficGrid-v0' not in gymnasium.registry\n"
        "import mairl.envs.traffic\n"
        "env = gymnasium.make('mairl/TrafficGrid-v0')\n"
        "print(env.action_space)\n"
    )
    src = Path(traffic.__file__).resolve().parents[3]
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True,
        env={"PYTHONPATH": str(src), "PATH": ""},
    )  # fmt: skip
    assert "MultiDiscrete([4 4 4 4])" in out.stdout
    code = (
        "import gymnasium, mairl.envs\n"
        "assert 'mairl/Intersection-v0' not in gymnasium.registry\n"
        "mairl.envs.register_envs()\n"
        "print(gymnasium.make('mairl/Intersection-v0', rows=2, cols=2, agent='S4').spec.id)\n"
    )
    out = subprocess.run(
        [sys.executable, "-c", code], capture_output=True, text=True, check=True,
        env={"PYTHONPATH": str(src), "PATH": ""},
    )  # fmt: skip
    assert "mairl/Intersection-v0" in out.stdout


def test_parallel_env_infos_and_observations() -> None:
    env = traffic.parallel_env(seed=4)
    obs, infos = env.reset()
    assert env.agents == ["S1", "S2", "S3", "S4"]
    assert set(infos["S1"]) >= INFO_KEYS
    for t in range(200):
        actions = {a: (t // 20) % 4 for a in env.agents}
        obs, rewards, terms, truncs, infos = env.step(actions)
    sim = env.sim
    for i, agent in enumerate(env.possible_agents):
        info = infos[agent]
        assert info["phase"] == 1 and info["time_in_phase"] == 20
        assert isinstance(obs[agent], int) and 0 <= obs[agent] < N_STATES
        assert np.array_equal(decode_state(obs[agent]), sim.levels[0, i])
        assert info["phase_counts"].shape == (4,) and info["phase_counts"].dtype.kind == "i"
        assert info["phase_pressure"].shape == (4,) and info["phase_pressure"].dtype.kind == "f"
        assert rewards[agent] == -info["agent_waiting"]
        assert info["waiting"] == sum(infos[a]["agent_waiting"] for a in env.agents)
        assert info["entered"] - info["exited"] == info["in_network"]
    assert not any(terms.values()) and not any(truncs.values())


def test_truncation_at_horizon_and_errors() -> None:
    env = traffic.parallel_env(seed=0, horizon=5)
    env.reset()
    for _ in range(5):
        _o, _r, _te, truncs, _i = env.step(dict.fromkeys(env.agents, 0))
    assert all(truncs.values()) and env.agents == []
    with pytest.raises(ValueError, match="reset"):
        env.step(dict.fromkeys(env.possible_agents, 0))
    env.reset()
    with pytest.raises(ValueError, match="S3"):
        env.step({"S1": 0, "S2": 0, "S4": 0})
    with pytest.raises(ValueError, match="S2"):
        env.step({"S1": 0, "S2": 7, "S3": 0, "S4": 0})
    with pytest.raises(TypeError, match="S4"):
        env.step({"S1": 0, "S2": 1, "S3": 0, "S4": 1.5})


def test_render_and_gif(tmp_path: Path) -> None:
    env = traffic.parallel_env(seed=0, render_mode="rgb_array", arrival_rate=0.2)
    path = traffic.record_episode_gif(env, tmp_path / "ep.gif", steps=60, every=5, seed=0)
    from PIL import Image

    with Image.open(path) as img:
        assert img.n_frames == 13 and img.size == (3 * 96, 3 * 96)
    frame = env.render()
    # queues are drawn in red, green phases in green: both visible after 60 busy steps
    red = np.all(frame == (220, 40, 40), axis=2).sum()
    green = np.all(frame == (40, 220, 60), axis=2).sum()
    assert red > 0 and green > 0
    assert traffic.parallel_env().render() is None

    class Rotate:  # a Controller-like object: reset(seed=) and act(observations, infos)
        def reset(self, *, seed: int | None = None) -> None:
            self.calls = 0

        def act(self, observations: dict, infos: dict) -> dict[str, int]:
            self.calls += 1
            return {a: (self.calls // 10) % 4 for a in observations}

    policy = Rotate()
    traffic.record_episode_gif(env, tmp_path / "rot.gif", policy=policy, steps=30, seed=1)
    assert policy.calls == 30 and env.sim.phase[0].tolist() == [3] * 4


def test_intersection_env_controls_one_signal_and_rotates_the_others() -> None:
    env = traffic.IntersectionEnv(2, 2, agent="S3", others_green=5.0, reward="delay")
    obs, info = env.reset(seed=0)
    for t in range(40):
        obs, reward, terminated, truncated, info = env.step(2)
        assert info["phase"][2] == 2
        assert all(info["phase"][i] == (t // 5) % 4 for i in (0, 1, 3))
        assert reward == float(traffic.REWARDS["delay"](env.sim)[0, 2])
        assert not terminated and not truncated
    assert obs == int(env.sim.obs_index[0, 2])


def test_grid_env_sums_rewards_and_stacks_observations() -> None:
    env = traffic.TrafficGridEnv(rows=1, cols=2, reward="pressure", observation="counts")
    obs, _info = env.reset(seed=1)
    for t in range(50):
        obs, reward, _te, _tr, info = env.step(np.array([t // 10 % 4, 1]))
    assert obs.shape == (2, 4) and np.array_equal(obs, info["phase_counts"])
    assert reward == float(traffic.REWARDS["pressure"](env.sim)[0].sum())
    with pytest.raises(ValueError, match=r"shape \(2,\)"):
        env.step(np.array([0, 1, 2]))


def test_callable_reward_is_used() -> None:
    env = traffic.parallel_env(1, 2, seed=0, reward=lambda sim: np.ones((1, 2)) * 7.0)
    env.reset()
    _o, rewards, *_ = env.step({"S1": 0, "S2": 1})
    assert rewards == {"S1": 7.0, "S2": 7.0}
    bad = traffic.parallel_env(1, 2, seed=0, reward=lambda sim: np.ones(3))
    bad.reset()
    with pytest.raises(ValueError, match=r"shape \(1, 2\).*\(3,\)"):
        bad.step({"S1": 0, "S2": 1})
