import itertools

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from mairl.errors import ValidationError
from mairl.mdp import (
    cycle_mdp,
    evaluate_policy,
    policy_iteration,
    random_mdp,
    relative_value_iteration,
)


def two_state_chain(p: float, q: float) -> np.ndarray:
    return np.array([[[1 - p, p], [q, 1 - q]]])


@pytest.mark.parametrize(("p", "q", "r0", "r1"), [(0.3, 0.6, 1.0, -2.0), (0.9, 0.05, 0.0, 5.0)])
def test_two_state_chain_closed_form(p, q, r0, r1):
    ev = evaluate_policy(two_state_chain(p, q), [0, 0], [r0, r1])
    gain = (q * r0 + p * r1) / (p + q)
    assert ev.gain == pytest.approx(gain, rel=1e-12)
    assert ev.bias[0] == 0.0
    assert ev.bias[1] == pytest.approx((gain - r0) / p, rel=1e-10)
    assert ev.unichain


def test_cycle_gain_and_bias_closed_form():
    r = np.array([3.0, -1.0, 4.0, 1.0, 5.0])
    P, R = cycle_mdp(5, r)
    ev = evaluate_policy(P, np.zeros(5, dtype=int), R)
    g = r.mean()
    assert ev.gain == pytest.approx(g)
    # h(s+1) = h(s) - r(s) + g with h(0) = 0
    expected = np.concatenate([[0.0], np.cumsum(g - r)[:-1]])
    np.testing.assert_allclose(ev.bias, expected, atol=1e-12)


def test_rvi_converges_on_periodic_chain_where_plain_rvi_oscillates():
    P, R = cycle_mdp(4)
    plain = relative_value_iteration(P, R, tau=0.0, max_iter=5_000)
    assert not plain.converged
    damped = relative_value_iteration(P, R)
    assert damped.converged
    assert damped.gain == pytest.approx(1.5, abs=1e-9)
    ev = evaluate_policy(P, damped.policy, R)
    np.testing.assert_allclose(damped.bias, ev.bias, atol=1e-8)


def brute_force_optimal_gain(P, R):
    n_actions, n, _ = P.shape
    return max(
        evaluate_policy(P, np.array(pi), R).gain
        for pi in itertools.product(range(n_actions), repeat=n)
    )


@settings(max_examples=25, deadline=None)
@given(
    n=st.integers(1, 5),
    a=st.integers(1, 3),
    seed=st.integers(0, 2**31 - 1),
    branching=st.integers(1, 5),
)
def test_rvi_and_policy_iteration_match_enumeration(n, a, seed, branching):
    P, R = random_mdp(n, a, seed=seed, branching=min(branching, n))
    best = brute_force_optimal_gain(P, R)
    rvi = relative_value_iteration(P, R)
    pi = policy_iteration(P, R)
    assert rvi.converged and pi.converged
    assert rvi.gain == pytest.approx(best, abs=1e-8)
    assert pi.gain == pytest.approx(best, abs=1e-10)
    # the greedy policy of RVI is optimal
    assert evaluate_policy(P, rvi.policy, R).gain == pytest.approx(best, abs=1e-8)


def test_sparse_and_dense_agree():
    P, R = random_mdp(30, 3, seed=4, branching=4)
    dense = relative_value_iteration(P, R)
    sparse = relative_value_iteration([sp.csr_matrix(m) for m in P], R)
    assert sparse.gain == pytest.approx(dense.gain, abs=1e-12)
    np.testing.assert_array_equal(sparse.policy, dense.policy)
    ev_d = evaluate_policy(P, dense.policy, R)
    ev_s = evaluate_policy([sp.csr_matrix(m) for m in P], dense.policy, R)
    np.testing.assert_allclose(ev_s.bias, ev_d.bias, atol=1e-10)


def test_multichain_policy_gain_by_state():
    # state 0 is transient and reaches absorbing 1 (reward 1) or 2 (reward 3) half the time each
    P = np.array([[[0.0, 0.5, 0.5], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]])
    ev = evaluate_policy(P, [0, 0, 0], [0.0, 1.0, 3.0])
    np.testing.assert_allclose(ev.gain_vector, [2.0, 1.0, 3.0])
    assert not ev.unichain
    with pytest.raises(ValidationError, match="depends on the start state"):
        _ = ev.gain
    # bias satisfies h = r - g + P h
    r = np.array([0.0, 1.0, 3.0])
    np.testing.assert_allclose(ev.bias, r - ev.gain_vector + P[0] @ ev.bias, atol=1e-12)


def test_bias_satisfies_poisson_equation_and_reference():
    P, R = random_mdp(12, 2, seed=9)
    pi = np.arange(12) % 2
    ev = evaluate_policy(P, pi, R, ref_state=5)
    P_pi = P[pi, np.arange(12)]
    r = R[np.arange(12), pi]
    np.testing.assert_allclose(ev.bias, r - ev.gain + P_pi @ ev.bias, atol=1e-10)
    assert ev.bias[5] == 0.0


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [({"tau": 1.0}, "tau"), ({"tol": 0.0}, "tol"), ({"ref_state": 7}, "ref_state")],
)
def test_rvi_bad_options(kwargs, message):
    P, R = random_mdp(3, 2, seed=0)
    with pytest.raises(ValidationError, match=message):
        relative_value_iteration(P, R, **kwargs)


def test_evaluate_policy_bad_policy():
    P, R = random_mdp(3, 2, seed=0)
    with pytest.raises(ValidationError, match=r"policy\[1\] = 5"):
        evaluate_policy(P, [0, 5, 1], R)
    with pytest.raises(ValidationError, match="shape"):
        evaluate_policy(P, [0, 1], R)
