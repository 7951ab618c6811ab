"""Planning a state reward under a tabular model (mairl.mdp.planning)."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from mairl.mdp import gain_of, policy_iteration, random_mdp
from mairl.mdp.planning import plan_policy


@pytest.mark.parametrize("seed", range(4))
def test_plan_policy_is_average_reward_optimal(seed):
    # independent method: average-reward policy iteration of mairl.mdp on a unichain MDP
    P, _ = random_mdp(12, 3, seed=seed, branching=3)
    reward = np.random.default_rng(seed).normal(size=12)
    policy, converged = plan_policy(P, reward)
    assert converged
    best = policy_iteration(P, reward)
    assert gain_of(P, policy, reward) == pytest.approx(best.gain, abs=1e-9)


def test_plan_policy_closed_form():
    # two states; action 1 moves to the other state, action 0 stays; reward only in state 1
    P = np.array([[[1.0, 0.0], [0.0, 1.0]], [[0.0, 1.0], [1.0, 0.0]]])
    policy, _ = plan_policy(P, np.array([0.0, 1.0]))
    np.testing.assert_array_equal(policy, [1, 0])  # go to state 1, then stay


@pytest.mark.parametrize("seed", range(8))
def test_sparse_planner_equals_the_dense_one(seed):
    rng = np.random.default_rng(seed)
    P, _ = random_mdp(30, 3, seed=seed, branching=4)  # sparse rows, like an estimated model
    theta = rng.normal(size=30)
    dense, ok = plan_policy(P, theta)
    sparse, ok_sparse = plan_policy([sp.csr_matrix(m) for m in P], theta)
    assert ok and ok_sparse
    np.testing.assert_array_equal(sparse, dense)


def test_sparse_planner_follows_the_reward_on_a_chain():
    # two actions: stay, or step right (the last state loops); reward only at the end
    n = 6
    stay = sp.identity(n, format="csr")
    right = sp.csr_matrix((np.ones(n), (np.arange(n), np.minimum(np.arange(n) + 1, n - 1))))
    theta = np.zeros(n)
    theta[-1] = 1.0
    policy, ok = plan_policy([stay, right], theta)
    assert ok and policy[:-1].tolist() == [1] * (n - 1)


def _with_copied_action(seed: int, n: int = 10) -> np.ndarray:
    """A random MDP whose action 2 is an exact copy of action 0 (ties everywhere between them)."""
    P, _ = random_mdp(n, 2, seed=seed, branching=3)
    return np.concatenate([P, P[:1]], axis=0)


def test_prefer_none_and_no_preference_are_the_default():
    P, _ = random_mdp(15, 3, seed=3, branching=3)
    theta = np.random.default_rng(3).normal(size=15)
    default, _ = plan_policy(P, theta)
    for prefer in (None, np.full(15, -1)):
        policy, ok = plan_policy(P, theta, prefer=prefer)
        assert ok
        np.testing.assert_array_equal(policy, default)


@pytest.mark.parametrize("seed", range(6))
def test_prefer_breaks_exact_ties_and_stays_optimal(seed):
    P = _with_copied_action(seed)
    theta = np.random.default_rng(seed).normal(size=10)
    best = policy_iteration(P, theta)
    default, _ = plan_policy(P, theta)
    assert not np.any(default == 2)  # the copy never wins under the lowest-action rule
    prefer = np.random.default_rng(100 + seed).integers(-1, 3, size=10)
    policy, ok = plan_policy(P, theta, prefer=prefer)
    assert ok
    assert gain_of(P, policy, theta) == pytest.approx(best.gain, abs=1e-9)
    # wherever the preferred action is one of the tied copies of the best, it is taken;
    # elsewhere the action is one of the best (a copy, when the best is action 0)
    best_actions = {0: (0, 2), 1: (1,)}
    for s in range(10):
        if prefer[s] in best_actions[int(default[s])]:
            assert policy[s] == prefer[s]
        else:
            assert policy[s] in best_actions[int(default[s])]


def test_prefer_never_takes_a_strictly_worse_action():
    # two states; action 1 moves to the rewarding state 1, action 0 stays
    P = np.array([[[1.0, 0.0], [0.0, 1.0]], [[0.0, 1.0], [1.0, 0.0]]])
    policy, _ = plan_policy(P, np.array([0.0, 1.0]), prefer=np.array([0, 1]))
    np.testing.assert_array_equal(policy, [1, 0])


def test_flat_reward_follows_the_preference_everywhere():
    P, _ = random_mdp(8, 4, seed=1, branching=2)
    prefer = np.array([3, 1, -1, 0, 2, 2, -1, 1])
    policy, _ = plan_policy(P, np.zeros(8), prefer=prefer)
    np.testing.assert_array_equal(policy, np.where(prefer >= 0, prefer, 0))


def test_prefer_on_sparse_models_equals_dense():
    P = _with_copied_action(4, n=12)
    theta = np.random.default_rng(4).normal(size=12)
    prefer = np.random.default_rng(5).integers(-1, 3, size=12)
    dense, _ = plan_policy(P, theta, prefer=prefer)
    sparse, _ = plan_policy([sp.csr_matrix(m) for m in P], theta, prefer=prefer)
    np.testing.assert_array_equal(sparse, dense)


@pytest.mark.parametrize(
    ("prefer", "match"),
    [(np.zeros(3, dtype=int), r"shape \(4,\)"), (np.array([0, 1, 2, 0]), "out of range"),
     (np.array([0, -2, 0, 0]), "out of range"), (np.array([0.5, 0, 0, 0]), "integer")],
)  # fmt: skip
def test_bad_prefer(prefer, match):
    from mairl.errors import ValidationError

    P, _ = random_mdp(4, 2, seed=0)
    with pytest.raises(ValidationError, match=match):
        plan_policy(P, np.zeros(4), prefer=prefer)


def test_optimal_action_sets():
    from mairl.mdp.planning import optimal_action_sets

    P = _with_copied_action(7)
    theta = np.random.default_rng(7).normal(size=10)
    sets = optimal_action_sets(P, theta)
    policy, _ = plan_policy(P, theta)
    assert sets.shape == (10, 3) and np.all(sets[np.arange(10), policy])
    np.testing.assert_array_equal(sets[:, 0], sets[:, 2])  # exact copies tie
    assert np.all(sets[:, 1] != sets[:, 0])  # a generic reward leaves no other tie here
    assert np.all(optimal_action_sets(P, np.zeros(10)))  # a flat reward: every action optimal
