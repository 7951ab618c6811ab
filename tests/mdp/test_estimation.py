import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mairl.errors import ValidationError
from mairl.mdp import estimate_transitions, expert_policy, random_mdp, validate_transitions


def sample_tuples(P, n, rng):
    n_actions, n_states, _ = P.shape
    s = rng.integers(n_states, size=n)
    a = rng.integers(n_actions, size=n)
    cdf = np.cumsum(P[a, s], axis=1)
    s2 = np.minimum((cdf < rng.random((n, 1))).sum(axis=1), n_states - 1)
    return s, a, s2


@settings(max_examples=30, deadline=None)
@given(
    n_states=st.integers(1, 8),
    n_actions=st.integers(1, 4),
    n=st.integers(1, 300),
    seed=st.integers(0, 2**31 - 1),
    rule=st.sampled_from(["pool", "uniform", "self"]),
    sparse=st.booleans(),
)
def test_counts_conserved_and_rows_stochastic(n_states, n_actions, n, seed, rule, sparse):
    rng = np.random.default_rng(seed)
    P, _ = random_mdp(n_states, n_actions, seed=rng)
    s, a, s2 = sample_tuples(P, n, rng)
    est = estimate_transitions(
        s, a, s2, n_states=n_states, n_actions=n_actions, unseen=rule, sparse=sparse
    )
    counts = np.stack([np.asarray(m.todense()) if sparse else m for m in est.counts])
    assert counts.sum() == n
    np.testing.assert_array_equal(counts.sum(axis=2).T, est.visits)
    validate_transitions(est.P)  # rows sum to one, no negatives
    for k in range(n_actions):
        Pk = est.P[k].toarray() if sparse else est.P[k]
        seen = est.visits[:, k] > 0
        np.testing.assert_allclose(Pk[seen], counts[k][seen] / est.visits[seen, k][:, None])


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**31 - 1))
def test_estimate_converges_to_truth(seed):
    rng = np.random.default_rng(seed)
    P, _ = random_mdp(5, 2, seed=rng)
    errors = []
    for n in (200, 2_000, 200_000):
        est = estimate_transitions(*sample_tuples(P, n, rng), n_states=5, n_actions=2)
        errors.append(np.abs(est.P - P).max())
    assert errors[-1] < 0.02
    assert errors[-1] < errors[0]


def test_unseen_rules():
    # state 0 tried action 0 only (to state 1); state 2 never visited
    s, a, s2 = [0, 0, 1], [0, 0, 1], [1, 1, 0]
    pool = estimate_transitions(s, a, s2, n_states=3, n_actions=2)
    np.testing.assert_allclose(pool.P[1, 0], [0, 1, 0])  # pooled from action 0 in state 0
    np.testing.assert_allclose(pool.P[0, 2], [0, 0, 1])  # unvisited state: self-loop
    assert pool.unseen[0, 1] and not pool.unseen[0, 0]
    uni = estimate_transitions(s, a, s2, n_states=3, n_actions=2, unseen="uniform")
    np.testing.assert_allclose(uni.P[1, 0], [1 / 3] * 3)
    self_ = estimate_transitions(s, a, s2, n_states=3, n_actions=2, unseen="self")
    np.testing.assert_allclose(self_.P[1, 0], [1, 0, 0])


def test_dirichlet_prior_is_posterior_mean():
    est = estimate_transitions([0, 0], [0, 0], [1, 1], n_states=2, n_actions=1, prior=1.0)
    np.testing.assert_allclose(est.P[0], [[1 / 4, 3 / 4], [1 / 2, 1 / 2]])


def test_expert_policy_most_frequent_with_smallest_tie():
    s = [0, 0, 0, 1, 1, 3]
    a = [2, 2, 1, 0, 1, 1]
    pi = expert_policy(s, a, n_states=4, n_actions=3)
    np.testing.assert_array_equal(pi, [2, 0, -1, 1])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (([], [], []), "empty"),
        (([0, 5], [0, 0], [0, 0]), r"states\[1\] = 5 is out of range"),
        (([0, 1], [0, -1], [0, 0]), r"actions\[1\] = -1 is out of range"),
        (([0, 1], [0, 0], [0, 2]), r"next_states\[1\] = 2"),
        (([0, 1], [0], [0, 1]), "equal lengths"),
        (([0.5], [0], [0]), "integer state"),
        (([[0]], [0], [0]), "one-dimensional"),
    ],
)
def test_bad_tuples(args, message):
    with pytest.raises(ValidationError, match=message):
        estimate_transitions(*args, n_states=2, n_actions=1)


def test_bad_options():
    with pytest.raises(ValidationError, match="prior"):
        estimate_transitions([0], [0], [0], n_states=1, n_actions=1, prior=-1)
    with pytest.raises(ValidationError, match="unseen"):
        estimate_transitions([0], [0], [0], n_states=1, n_actions=1, unseen="zero")
    with pytest.raises(ValidationError, match="empty"):
        expert_policy([], [], n_states=2, n_actions=2)
