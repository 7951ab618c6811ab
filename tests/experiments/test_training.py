"""The online learner: warm start by replay, reward modes, save and load."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.data import from_columns
from mairl.experiments.training import OnlineLearner, load_learner, save_learner


def _demos(steps_by_agent):
    rows = [(e, t, a) for a, steps in steps_by_agent.items() for (e, t) in steps]
    n = len(rows)
    rng = np.random.default_rng(0)
    return from_columns(
        episode=[r[0] for r in rows], step=[r[1] for r in rows], agent=[r[2] for r in rows],
        state=rng.integers(0, 81, n), action=rng.integers(0, 4, n),
        next_state=rng.integers(0, 81, n), source=["expert"] * n,
    )  # fmt: skip


def test_warm_start_replays_the_steps_all_agents_share():
    both = [(0, t) for t in range(10)] + [(1, t) for t in range(3)]
    demos = _demos({"S1": both, "S2": both[:8] + both[10:]})  # S2 lacks steps 8, 9 of ep. 0
    theta = {a: np.linspace(-1, 1, 81) for a in ("S1", "S2")}
    learner = OnlineLearner(["S1", "S2"], theta=theta, seed=0)
    assert learner.warm_start(demos) == 11
    assert learner.steps == 11


def test_true_reward_mode_scales_rewards_and_refuses_warm_start():
    learner = OnlineLearner(["S1"], theta=None, reward_scale=10.0, seed=0)
    assert learner.mode == "true"
    with pytest.raises(ValueError, match="warm_start needs learned rewards"):
        learner.warm_start(_demos({"S1": [(0, 0)]}))
    with pytest.raises(ValueError, match="reward_scale"):
        OnlineLearner(["S1"], reward_scale=0.0)


def test_save_load_round_trip(tmp_path):
    theta = {a: np.random.default_rng(1).uniform(-1, 1, 81) for a in ("S1", "S2")}
    learner = OnlineLearner(["S1", "S2"], theta=theta, temperature=0.01, seed=3)
    learner.warm_start(_demos({a: [(0, t) for t in range(50)] for a in ("S1", "S2")}))
    save_learner(tmp_path / "l.npz", learner, {"note": "x"})
    back = load_learner(tmp_path / "l.npz")
    assert back.mode == "learned" and back.steps == learner.steps
    assert back.options == learner.options
    for a in ("S1", "S2"):
        np.testing.assert_array_equal(back.greedy_policy()[a], learner.greedy_policy()[a])
    obs = {"S1": 5, "S2": 7}
    assert back.act(obs) == learner.act(obs)  # same RNG state restored
    with pytest.raises(FileNotFoundError):
        load_learner(tmp_path / "missing.npz")
