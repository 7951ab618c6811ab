"""R-learning and Differential Q-learning on small MDPs."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.errors import ValidationError
from mairl.mdp import gain_of, random_mdp, relative_value_iteration
from mairl.rl import DifferentialQLearner, RLearner, TabularEnv


def run(learner, P, R, steps: int, seed: int) -> None:
    env = TabularEnv(P, R, seed=seed)
    s, _ = env.reset()
    for _ in range(steps):
        a = learner.act(s)
        nxt, r, *_ = env.step(a)
        learner.update(s, a, r, nxt)
        s = nxt


@pytest.mark.parametrize("seed", [0, 1])
@pytest.mark.parametrize("cls", [RLearner, DifferentialQLearner])
def test_reaches_near_optimal_gain(cls, seed: int) -> None:
    P, R = random_mdp(6, 2, seed=seed, branching=3)
    best = relative_value_iteration(P, R).gain
    learner = cls(6, 2, seed=seed, selection="epsilon", epsilon=0.1)
    run(learner, P, R, 30_000, seed + 50)
    assert gain_of(P, learner.greedy_policy(), R) >= 0.97 * best
    assert learner.gain == pytest.approx(best, rel=0.1)


def test_differential_q_fixed_point_on_a_deterministic_cycle() -> None:
    # One action around a 3-cycle with rewards 0, 3, 0: gain 1, bias differences known.
    P = np.zeros((1, 3, 3))
    P[0, [0, 1, 2], [1, 2, 0]] = 1.0
    R = np.array([0.0, 3.0, 0.0])
    learner = DifferentialQLearner(3, 1, alpha=0.1, eta=0.5, selection="greedy")
    run(learner, P, R, 30_000, 0)
    assert learner.gain == pytest.approx(1.0, abs=0.02)
    h = learner.bias
    # h(s) = r(s) - rho + h(s+1): h0 - h1 = -1, h1 - h2 = 2
    assert h[0] - h[1] == pytest.approx(-1.0, abs=0.05)
    assert h[1] - h[2] == pytest.approx(2.0, abs=0.05)


def test_r_learning_update_by_hand() -> None:
    learner = RLearner(2, 2, beta=0.5, alpha=0.25, selection="greedy")
    learner.update(0, 0, 2.0, 1)  # greedy (all ties): Q = 0.5 * 2 = 1; rho = 0.25 * 2
    assert learner.action_values(0)[0] == pytest.approx(1.0)
    assert learner.gain == pytest.approx(0.5)
    learner.update(0, 1, 0.0, 1)  # not greedy now (Q[0,0] = 1 > 0): rho unchanged
    assert learner.gain == pytest.approx(0.5)
    assert learner.action_values(0)[1] == pytest.approx(0.5 * (0.0 - 0.5 + 0.0))


def test_given_reward_and_bad_inputs() -> None:
    learner = DifferentialQLearner(2, 2, reward=np.array([1.0, 0.0]))
    learner.update(0, 0, None, 1)
    assert learner.gain > 0
    with pytest.raises(ValidationError, match="reward=None"):
        RLearner(2, 2).update(0, 0, None, 1)
    with pytest.raises(ValidationError, match="beta"):
        RLearner(2, 2, beta=0.0)
    with pytest.raises(ValidationError, match="state"):
        RLearner(2, 2).act(5)
    with pytest.raises(ValidationError, match="reward"):
        RLearner(2, 2, reward=np.zeros(3))
