"""The per-light files of the SUMO pipeline round-trip exactly, and refuse the wrong kind."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.envs.sumo import storage
from mairl.errors import ValidationError


class _Result:
    objective, solver = 0.25, "highs"


def _rewards():
    from mairl.envs.sumo.pipeline import LearnedRewards

    rng = np.random.default_rng(0)
    theta = {"a": rng.normal(size=9), "b": rng.normal(size=27)}  # K = 2 and K = 3 lights
    policy = {"a": rng.integers(-1, 2, 9), "b": rng.integers(-1, 3, 27)}
    return LearnedRewards(theta, policy, {"a": _Result(), "b": _Result()})


def test_rewards_round_trip(tmp_path):
    rewards = _rewards()
    path = storage.save_rewards(tmp_path / "r.npz", rewards, regularizer="l1")
    back = storage.load_rewards(path)
    for agent in ("a", "b"):
        np.testing.assert_array_equal(back.theta[agent], rewards.theta[agent])
        np.testing.assert_array_equal(back.policy[agent], rewards.policy[agent])
    assert back.results["b"] == {"objective": 0.25, "solver": "highs"}
    assert storage.file_kind(path) == storage.REWARDS_KIND


def test_learner_round_trip_acts_and_learns_identically(tmp_path):
    from mairl.envs.sumo.controllers import HLearningController

    theta = _rewards().theta
    learner = HLearningController({"a": 2, "b": 3}, theta, seed=4, temperature=0.3)
    rng = np.random.default_rng(1)
    for _ in range(200):
        obs = {"a": int(rng.integers(9)), "b": int(rng.integers(27))}
        nxt = {"a": int(rng.integers(9)), "b": int(rng.integers(27))}
        learner.observe(obs, learner.act(obs), nxt)
    back = storage.load_learner(storage.save_learner(tmp_path / "l.npz", learner))
    assert back.learner_kwargs == {"temperature": 0.3}
    for _ in range(50):  # the same Boltzmann draws and the same updates from here on
        obs = {"a": int(rng.integers(9)), "b": int(rng.integers(27))}
        acts = learner.act(obs)
        assert back.act(obs) == acts
        nxt = {"a": int(rng.integers(9)), "b": int(rng.integers(27))}
        learner.observe(obs, acts, nxt)
        back.observe(obs, acts, nxt)
    for agent in ("a", "b"):
        np.testing.assert_array_equal(back.learners[agent].bias, learner.learners[agent].bias)


def test_wrong_kind_missing_and_broken_files_are_named(tmp_path):
    path = storage.save_rewards(tmp_path / "r.npz", _rewards())
    with pytest.raises(ValidationError, match=r"r\.npz.*mairl\.sumo-rewards/1.*sumo-learner"):
        storage.load_learner(path)
    with pytest.raises(FileNotFoundError, match=r"nope\.npz"):
        storage.load_rewards(tmp_path / "nope.npz")
    broken = tmp_path / "broken.npz"
    broken.write_text("not a zip")
    with pytest.raises(ValidationError, match=r"broken\.npz"):
        storage.load_rewards(broken)
    assert storage.file_kind(broken) is None and storage.file_kind(tmp_path / "x.csv") is None


def test_learner_options_survive_the_file(tmp_path):
    from mairl.envs.sumo.controllers import HLearningController

    theta = _rewards().theta
    learner = HLearningController({"a": 2, "b": 3}, theta, seed=0, temperature=0.05)
    fallback = {"a": np.arange(9) % 2, "b": np.arange(27) % 3}
    learner.set_tie_break("policy", fallback)
    learner.set_temperature(0.005)
    learner.smdp, learner.greedy = True, True
    back = storage.load_learner(storage.save_learner(tmp_path / "l.npz", learner))
    assert back.tie_break == "policy" and back.smdp and back.greedy
    assert back.learner_kwargs["temperature"] == 0.005
    np.testing.assert_array_equal(back.fallback["b"], fallback["b"])
