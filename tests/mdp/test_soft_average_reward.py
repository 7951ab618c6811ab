"""The soft (entropy-regularised) average-reward solvers: closed forms, an independent solver,
the variational definition, the discounted limit, temperature, and restart repair."""

from __future__ import annotations

import dataclasses
import itertools

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from mairl.comparison.baselines.maxent import soft_value_iteration
from mairl.errors import SolverError, ValidationError
from mairl.mdp import policy_iteration, random_mdp
from mairl.mdp.soft_average_reward import (
    SoftModel,
    maximal_end_components,
    soft_policy_iteration,
    soft_relative_value_iteration,
)

SOLVERS = [soft_policy_iteration, soft_relative_value_iteration]


def softmax(x: np.ndarray) -> np.ndarray:
    e = np.exp(x - x.max(axis=-1, keepdims=True))
    return e / e.sum(axis=-1, keepdims=True)


def tau_logsumexp(x: np.ndarray, tau: float) -> np.ndarray:
    return tau * np.log(np.exp(x / tau).sum(axis=-1))


def sparse(P: np.ndarray) -> list[sp.csr_matrix]:
    return [sp.csr_matrix(m) for m in P]


def chain_gain(P_pi: np.ndarray, r_pi: np.ndarray) -> float:
    """Average of ``r_pi`` under the stationary law of an irreducible chain (independent code)."""
    n = r_pi.size
    A = np.vstack([np.eye(n) - P_pi.T, np.ones((1, n))])
    mu = np.linalg.lstsq(A, np.append(np.zeros(n), 1.0), rcond=None)[0]
    return float(mu @ r_pi)


@pytest.mark.parametrize("solver", SOLVERS)
@pytest.mark.parametrize("tau", [1.0, 0.3])
def test_one_state_is_the_log_partition_function(solver, tau) -> None:
    r = np.array([[0.5, -1.0, 2.0]])
    P = np.ones((3, 1, 1))
    sol = solver(P, r, temperature=tau)
    assert sol.gain == pytest.approx(float(tau_logsumexp(r, tau)[0]), rel=1e-10)
    np.testing.assert_allclose(sol.policy, softmax(r / tau), atol=1e-10)


@pytest.mark.parametrize("solver", SOLVERS)
def test_choosing_the_next_state_closed_form(solver) -> None:
    # Action a moves to state a: h = r + c, rho = tau log sum exp(r / tau), pi(a|s) = softmax(r).
    r = np.array([0.3, -0.7, 1.1, 0.0])
    n, tau = r.size, 0.5
    P = np.zeros((n, n, n))
    for a in range(n):
        P[a, :, a] = 1.0
    sol = solver(P, r, temperature=tau)
    assert sol.gain == pytest.approx(float(tau_logsumexp(r, tau)), rel=1e-10)
    np.testing.assert_allclose(sol.policy, np.tile(softmax(r / tau), (n, 1)), atol=1e-9)
    np.testing.assert_allclose(sol.bias, r - r[0], atol=1e-9)
    np.testing.assert_allclose(sol.stationary, softmax(r / tau), atol=1e-9)


@pytest.mark.parametrize("solver", SOLVERS)
def test_periodic_cycle_closed_form(solver) -> None:
    # Every action moves s -> s + 1 (period N): rho = mean_s L(s), L(s) = logsumexp_a r(s, a),
    # and h(s + 1) - h(s) = rho - L(s).
    rng = np.random.default_rng(3)
    n, n_actions = 5, 3
    P = np.zeros((n_actions, n, n))
    P[:, np.arange(n), (np.arange(n) + 1) % n] = 1.0
    r = rng.normal(size=(n, n_actions))
    L = tau_logsumexp(r, 1.0)
    sol = solver(P, r)
    assert sol.gain == pytest.approx(L.mean(), rel=1e-10)
    np.testing.assert_allclose(np.diff(sol.bias), sol.gain - L[:-1], atol=1e-8)
    np.testing.assert_allclose(sol.policy, softmax(r), atol=1e-9)
    np.testing.assert_allclose(sol.stationary, np.full(n, 1 / n), atol=1e-12)


def test_common_successor_law_closed_form() -> None:
    # Every (s, a) moves by the same law q: h = L + c and rho = q . L.
    rng = np.random.default_rng(4)
    n, n_actions = 6, 2
    q = rng.dirichlet(np.ones(n))
    P = np.broadcast_to(q, (n_actions, n, n)).copy()
    r = rng.normal(size=(n, n_actions))
    L = tau_logsumexp(r, 1.0)
    sol = soft_policy_iteration(P, r)
    assert sol.gain == pytest.approx(float(q @ L), rel=1e-12)
    np.testing.assert_allclose(sol.bias, L - L[0], atol=1e-12)


def random_case(seed: int) -> tuple[np.ndarray, np.ndarray]:
    rng = np.random.default_rng(seed)
    n, n_actions = int(rng.integers(2, 9)), int(rng.integers(1, 4))
    P, _ = random_mdp(n, n_actions, seed=rng, branching=int(rng.integers(1, n + 1)))
    return P, 3.0 * rng.normal(size=(n, n_actions))


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), tau=st.sampled_from([1.0, 0.2, 4.0]))
def test_policy_iteration_equals_relative_value_iteration(seed: int, tau: float) -> None:
    P, r = random_case(seed)
    a = soft_policy_iteration(P, r, temperature=tau)
    b = soft_relative_value_iteration(P, r, temperature=tau, tol=1e-12)
    assert a.gain == pytest.approx(b.gain, rel=1e-8, abs=1e-9)
    np.testing.assert_allclose(a.policy, b.policy, atol=1e-8)
    np.testing.assert_allclose(a.bias, b.bias, atol=1e-7 * (1 + np.abs(a.bias).max()))
    assert a.residual < 1e-9 * tau


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_soft_gain_is_the_best_entropy_regularised_gain(seed: int) -> None:
    # rho_soft = max over policies of (mean reward + entropy rate); attained by sol.policy.
    P, r = random_case(seed)
    sol = soft_policy_iteration(P, r)

    def regularised_gain(pi: np.ndarray) -> float:
        P_pi = np.einsum("sa,asn->sn", pi, P)
        return chain_gain(P_pi, np.sum(pi * (r - np.log(pi)), axis=1))

    assert regularised_gain(sol.policy) == pytest.approx(sol.gain, rel=1e-9, abs=1e-10)
    mu_r = sol.stationary @ np.sum(sol.policy * r, axis=1)
    assert sol.gain == pytest.approx(mu_r + sol.entropy_rate, rel=1e-9, abs=1e-10)
    rng = np.random.default_rng(seed)
    for _ in range(5):
        other = rng.dirichlet(np.ones(r.shape[1]), size=r.shape[0])
        assert regularised_gain(other) <= sol.gain + 1e-9


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_dense_and_sparse_models_agree(seed: int) -> None:
    P, r = random_case(seed)
    a = soft_policy_iteration(P, r)
    b = soft_policy_iteration(sparse(P), r)  # sparse LU and chord steps: equal to tolerance
    assert a.gain == pytest.approx(b.gain, rel=1e-9, abs=1e-10)
    np.testing.assert_allclose(a.policy, b.policy, atol=1e-9)
    np.testing.assert_allclose(a.stationary, b.stationary, atol=1e-9)


def test_discounted_soft_policy_converges_to_the_average_one() -> None:
    # V_gamma = rho / (1 - gamma) + h + O(1 - gamma): the policy error shrinks like 1 - gamma.
    rng = np.random.default_rng(7)
    P, _ = random_mdp(12, 3, seed=rng, branching=4)
    r = rng.normal(size=12)
    sol = soft_policy_iteration(P, r)
    errors, gains = [], []
    for gamma in (0.9, 0.99, 0.999, 0.9999):
        v, q = soft_value_iteration(P, r, gamma=gamma)
        errors.append(np.abs(np.exp(q - v[:, None]) - sol.policy).max())
        gains.append(abs((1 - gamma) * v.mean() - sol.gain))
    assert errors[-1] < 1e-4 and gains[-1] < 1e-3
    for big, small in itertools.pairwise(errors):
        assert small < 0.2 * big


def test_low_temperature_approaches_the_hard_optimum() -> None:
    rng = np.random.default_rng(8)
    P, R = random_mdp(10, 3, seed=rng, branching=3)
    hard = policy_iteration(P, R)
    for tau in (0.1, 0.01, 0.001):
        sol = soft_policy_iteration(P, R, temperature=tau)
        # the entropy adds at most tau log A per step
        assert hard.gain - 1e-10 <= sol.gain <= hard.gain + tau * np.log(3) + 1e-10
    assert np.array_equal(sol.policy.argmax(axis=1), hard.policy)


def test_temperature_is_a_reward_scale() -> None:
    P, r = random_case(11)
    a = soft_policy_iteration(P, r, temperature=0.25)
    b = soft_policy_iteration(P, r / 0.25)
    assert a.gain == pytest.approx(0.25 * b.gain, rel=1e-12)
    np.testing.assert_allclose(a.policy, b.policy, atol=1e-12)
    np.testing.assert_allclose(a.bias, 0.25 * b.bias, atol=1e-12)


def estimated_like_model() -> np.ndarray:
    """States 0-3 communicate; 4 and 5 are self-loops (never seen), 3 can step into 4."""
    rng = np.random.default_rng(5)
    P = np.zeros((2, 6, 6))
    for a in range(2):
        P[a, :4, :4] = rng.dirichlet(np.ones(4), size=4)
    P[1, 3] = 0.0
    P[1, 3, [0, 4]] = 0.5
    P[:, 4, 4] = P[:, 5, 5] = 1.0
    return P


def test_multichain_model_needs_a_restart() -> None:
    P = estimated_like_model()
    components = maximal_end_components(P)
    assert [c.tolist() for c in components] == [[0, 1, 2, 3], [4], [5]]
    with pytest.raises(ValidationError, match="3 maximal end components"):
        soft_policy_iteration(P, np.zeros(6))


@pytest.mark.parametrize("as_sparse", [False, True])
@pytest.mark.parametrize("trap_rate", [1.0, 0.05])
def test_restart_equals_the_model_with_restart_rows_written_out(as_sparse, trap_rate) -> None:
    P = estimated_like_model()
    weights = np.array([3.0, 1.0, 0.0, 2.0, 0.0, 0.0])
    model = SoftModel.create(sparse(P) if as_sparse else P, restart=weights, trap_rate=trap_rate)
    np.testing.assert_array_equal(model.opened, [False] * 4 + [True, True])
    explicit = model.transitions()
    dense = np.stack([m.toarray() for m in explicit]) if as_sparse else explicit
    expected = (1 - trap_rate) * P[:, 4:] + trap_rate * np.broadcast_to(weights / 6, (2, 2, 6))
    np.testing.assert_allclose(dense[:, 4:], expected)
    np.testing.assert_allclose(dense[:, :4], P[:, :4])
    assert len(maximal_end_components(dense)) == 1
    r = np.random.default_rng(0).normal(size=(6, 2))
    a = soft_policy_iteration(model, r, tol=1e-12)
    b = soft_policy_iteration(dense, r, tol=1e-12)
    assert a.gain == pytest.approx(b.gain, rel=1e-11)
    np.testing.assert_allclose(a.policy, b.policy, atol=1e-11)
    np.testing.assert_allclose(a.bias, b.bias, atol=1e-10)
    np.testing.assert_allclose(a.stationary, b.stationary, atol=1e-11)
    c = soft_relative_value_iteration(model, r, tol=1e-12)
    assert a.gain == pytest.approx(c.gain, rel=1e-9)


def test_restart_keeps_the_end_component_with_the_most_weight() -> None:
    # Two closed classes {0, 1} and {2, 3}, plus transient state 4 leading to both.
    P = np.zeros((1, 5, 5))
    P[0, 0, 1] = P[0, 1, 0] = P[0, 2, 3] = P[0, 3, 2] = 1.0
    P[0, 4, [0, 2]] = 0.5
    model = SoftModel.create(P, restart=[1.0, 0.0, 2.0, 2.0, 1.0])
    np.testing.assert_array_equal(model.opened, [True, True, False, False, False])
    assert len(maximal_end_components(model.transitions())) == 1
    # the large dense pattern path (sparse LU) gives the same as the small dense one
    big = SoftModel.create(sparse(P), restart=[1.0, 0.0, 2.0, 2.0, 1.0])
    r = np.arange(5.0)
    assert soft_policy_iteration(model, r).gain == pytest.approx(
        soft_policy_iteration(big, r).gain, rel=1e-12
    )


def test_bad_input_is_named() -> None:
    P, r = random_case(1)
    with pytest.raises(ValidationError, match="temperature"):
        soft_policy_iteration(P, r, temperature=0.0)
    with pytest.raises(TypeError, match="temperature"):
        soft_policy_iteration(P, r, temperature="1")
    with pytest.raises(ValidationError, match="reward must have shape"):
        soft_policy_iteration(P, np.zeros(P.shape[1] + 1))
    with pytest.raises(ValidationError, match="restart must be"):
        SoftModel.create(P, restart=np.zeros(P.shape[1]))
    with pytest.raises(ValidationError, match="trap_rate"):
        SoftModel.create(P, restart=np.ones(P.shape[1]), trap_rate=1.5)
    with pytest.raises(ValidationError, match="bias0"):
        soft_policy_iteration(P, r, bias0=np.zeros(P.shape[1] + 2))
    with pytest.raises(ValidationError, match="damping"):
        soft_relative_value_iteration(P, r, damping=1.0)


def test_large_mostly_zero_dense_models_use_the_sparse_lu_with_the_same_answer() -> None:
    from mairl.comparison.mdps import grid_transitions

    P = grid_transitions(13, wind=0.3, sparse=False)  # 169 states, 3% non-zero
    fast = SoftModel.create(P)
    assert fast.pattern is not None
    plain = dataclasses.replace(fast, pattern=None)  # dense LAPACK solves
    r = np.random.default_rng(2).normal(size=169)
    a, b = soft_policy_iteration(fast, r), soft_policy_iteration(plain, r)
    assert a.gain == pytest.approx(b.gain, rel=1e-12)
    np.testing.assert_allclose(a.policy, b.policy, atol=1e-12)
    np.testing.assert_allclose(a.stationary, b.stationary, atol=1e-12)


def test_an_iterate_that_is_multichain_in_floating_point_is_pulled_back(monkeypatch) -> None:
    # From bias0 both states 'stay' with probability 1 - exp(-1000) == 1: the iterate's chain
    # has two closed classes in floating point. The safeguard steps back toward the uniform
    # policy and reaches the solution (state 1 moves to the rewarding state 0, which stays).
    P = np.zeros((2, 2, 2))
    P[0] = np.eye(2)  # stay
    P[1] = np.eye(2)[::-1]  # switch
    r = np.array([[2000.0, 0.0], [0.0, 0.0]])
    bias0 = np.array([0.0, 1000.0])
    sol = soft_policy_iteration(P, r, bias0=bias0)
    assert sol.gain == pytest.approx(2000.0, rel=1e-12)
    assert sol.gain == pytest.approx(soft_policy_iteration(P, r).gain, rel=1e-12)
    np.testing.assert_allclose(sol.policy, [[1.0, 0.0], [0.0, 1.0]], atol=1e-12)
    np.testing.assert_allclose(sol.stationary, [1.0, 0.0], atol=1e-12)
    monkeypatch.setattr("mairl.mdp.soft_average_reward.MAX_SAFEGUARD_HALVINGS", 0)
    with pytest.raises(SolverError, match="no evaluable policy"):
        soft_policy_iteration(P, r, bias0=bias0)


def test_a_region_some_policy_can_stay_in_is_an_end_component_too() -> None:
    # The only closed class is the absorbing state 2, yet a policy can stay in {0, 1} forever
    # (state 1's action 0): two end components, so the best gain depends on the start (1 in
    # {0, 1}, 0 in {2}) and the soft equations with one gain have no solution. The repair
    # keeps {0, 1}, where the weight is, and opens 2.
    P = np.zeros((2, 3, 3))
    P[:, 0, 1] = 1.0
    P[0, 1, 0] = 1.0
    P[1, 1, 2] = 1.0
    P[:, 2, 2] = 1.0
    assert [c.tolist() for c in maximal_end_components(P)] == [[0, 1], [2]]
    r = np.array([1.0, 1.0, 0.0])
    with pytest.raises(ValidationError, match="2 maximal end components"):
        soft_policy_iteration(P, r)
    model = SoftModel.create(P, restart=[5.0, 5.0, 1.0])
    np.testing.assert_array_equal(model.opened, [False, False, True])
    np.testing.assert_allclose(model.restart, [0.5, 0.5, 0.0])  # within the kept component
    sol = soft_policy_iteration(model, r)
    ref = soft_relative_value_iteration(model.transitions(), r, tol=1e-12)
    assert sol.gain == pytest.approx(ref.gain, rel=1e-9)
    np.testing.assert_allclose(sol.policy[2], 0.5)


def brute_force_end_components(P: np.ndarray) -> list[list[int]]:
    """Maximal end components by enumerating state sets (independent of the refinement)."""
    import itertools as it

    from scipy.sparse.csgraph import connected_components

    n_actions, n, _ = P.shape
    ecs = []
    for k in range(1, n + 1):
        for subset in it.combinations(range(n), k):
            inside = np.zeros(n, dtype=bool)
            inside[list(subset)] = True
            stays = (P[:, inside][:, :, ~inside].sum(axis=2) == 0).T  # (|E|, A)
            if not stays.any(axis=1).all():
                continue
            graph = sum(stays[:, a, None] * P[a][inside][:, inside] for a in range(n_actions))
            if connected_components(graph > 0, directed=True, connection="strong")[0] == 1:
                ecs.append(set(subset))
    return sorted(sorted(e) for e in ecs if not any(e < other for other in ecs))


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 100_000))
def test_end_components_match_brute_force(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n, n_actions = int(rng.integers(1, 7)), int(rng.integers(1, 4))
    P = np.zeros((n_actions, n, n))
    for a in range(n_actions):
        for s in range(n):
            succ = rng.choice(n, size=int(rng.integers(1, min(n, 2) + 1)), replace=False)
            P[a, s, succ] = rng.dirichlet(np.ones(succ.size))
    found = sorted(c.tolist() for c in maximal_end_components(P))
    assert found == brute_force_end_components(P)
    assert sorted(c.tolist() for c in maximal_end_components(sparse(P))) == found
