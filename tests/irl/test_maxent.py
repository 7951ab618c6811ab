"""Average-reward maximum-entropy IRL (mairl.irl.solve_maxent): the gradient, the discounted
limit, planted rewards, dense = sparse, estimated multichain models, per-agent use."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from mairl.comparison.baselines import maxent_irl
from mairl.comparison.demos import make_demo_data
from mairl.comparison.mdps import gridworld
from mairl.errors import ValidationError
from mairl.evaluation.metrics import gain_gap
from mairl.irl import PerAgentSolveError, maxent_value_and_grad, solve_maxent, solve_per_agent
from mairl.mdp import policy_iteration, random_mdp
from mairl.mdp.planning import plan_policy
from mairl.mdp.soft_average_reward import soft_policy_iteration


def sparse(P: np.ndarray) -> list[sp.csr_matrix]:
    return [sp.csr_matrix(m) for m in P]


def soft_demos(seed: int, *, n: int = 8, n_actions: int = 3, T: int = 400, scale: float = 2.0):
    """A random MDP, a planted state reward and ``T`` pairs drawn from its soft policy."""
    rng = np.random.default_rng(seed)
    P, _ = random_mdp(n, n_actions, seed=rng, branching=min(3, n))
    reward = scale * rng.normal(size=n)
    pi = soft_policy_iteration(P, reward).policy
    states = rng.integers(0, n, size=T)
    actions = np.array([rng.choice(n_actions, p=pi[s]) for s in states])
    return P, reward, states, actions


def finite_difference(fun, w: np.ndarray, step: float = 1e-6) -> np.ndarray:
    out = np.empty_like(w)
    for k in range(w.size):
        e = np.zeros_like(w)
        e[k] = step
        out[k] = (fun(w + e) - fun(w - e)) / (2 * step)
    return out


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(0, 10_000), use_features=st.booleans(), l2=st.sampled_from([0.0, 0.1]))
def test_gradient_matches_finite_differences(seed: int, use_features: bool, l2: float) -> None:
    P, _, s, a = soft_demos(seed)
    rng = np.random.default_rng(seed + 1)
    features = rng.normal(size=(8, 3)) if use_features else None
    w = rng.normal(size=3 if use_features else 8)
    _, grad = maxent_value_and_grad(P, s, a, w, features=features, l2=l2)
    fd = finite_difference(
        lambda x: maxent_value_and_grad(P, s, a, x, features=features, l2=l2)[0], w
    )
    np.testing.assert_allclose(grad, fd, rtol=1e-5, atol=1e-8)


def estimated_model(seed: int, n_demos: int = 60, n_explore: int = 20):
    """An estimated 5 x 5 grid model from few tuples: unvisited states are self-loops."""
    mdp = gridworld(5, wind=0.3)
    expert = policy_iteration(mdp.P, mdp.reward).policy
    data = make_demo_data(mdp.P, expert, n_demos, n_explore=n_explore, seed=seed)
    return mdp, expert, data


@pytest.mark.parametrize("as_sparse", [False, True])
def test_gradient_on_an_estimated_multichain_model(as_sparse: bool) -> None:
    _, _, data = estimated_model(0)
    P = sparse(data.model.P) if as_sparse else data.model.P
    s, a = data.expert.states, data.expert.actions
    res = solve_maxent(P, s, a, max_iter=3)
    assert res.opened.any()  # the repair was needed and used
    w = np.random.default_rng(1).normal(size=25)
    for trap_rate in (0.01, 1.0):
        _, grad = maxent_value_and_grad(P, s, a, w, l2=0.01, trap_rate=trap_rate)

        def value(x, trap_rate=trap_rate):
            return maxent_value_and_grad(P, s, a, x, l2=0.01, trap_rate=trap_rate)[0]

        np.testing.assert_allclose(grad, finite_difference(value, w), rtol=1e-5, atol=1e-8)


def test_multichain_model_is_refused_when_asked() -> None:
    _, _, data = estimated_model(0)
    with pytest.raises(ValidationError, match="maximal end components"):
        solve_maxent(data.model.P, data.expert.states, data.expert.actions, restart="error")


def test_restart_repair_on_estimated_models_still_recovers_the_expert() -> None:
    # Unseen states (3 to 11 of 25 here) are end components of their own; they restart from
    # the demonstrated distribution. The learned reward's optimal policy on the true grid is
    # (near) optimal, with trap_rate 0.01 (the default) as with 1 (restart at once).
    for seed in range(6):
        mdp, _, data = estimated_model(seed, n_demos=200, n_explore=50)
        never = data.model.visits.sum(axis=1) == 0
        for trap_rate in (0.01, 1.0):
            res = solve_maxent(
                data.model.P, data.expert.states, data.expert.actions, trap_rate=trap_rate
            )
            assert res.converged and res.opened[never].all()
            np.testing.assert_allclose(res.policy[never], 1 / 4)  # every action alike there
            policy = policy_iteration(mdp.P, res.theta).policy
            assert gain_gap(mdp.P, mdp.reward, policy) < 0.01


def test_discounted_maxent_converges_to_it_as_the_discount_goes_to_one() -> None:
    # Same data, same penalty: the fitted soft policies differ by O(1 - gamma). (The baseline's
    # soft value iteration stalls on its absolute tolerance beyond gamma ~ 0.995, so stop at
    # 0.99; test_soft_average_reward checks the planning limit up to 0.9999.)
    P, _, s, a = soft_demos(3)
    ours = solve_maxent(P, s, a, l2=1e-2, gtol=1e-10)
    discounts = np.array([0.9, 0.97, 0.99])
    gaps = []
    for gamma in discounts:
        disc = maxent_irl(P, s, a, gamma=gamma, l2=1e-2, gtol=1e-10)
        gaps.append(np.abs(disc.policy - ours.policy).max())
    assert gaps[-1] < 5e-3
    ratios = np.array(gaps[1:]) / np.array(gaps[:-1])
    expected = (1 - discounts[1:]) / (1 - discounts[:-1])
    np.testing.assert_allclose(ratios, expected, rtol=0.3)


@pytest.mark.parametrize("seed", range(8))
def test_planted_reward_and_exact_expert(seed: int) -> None:
    # Every state demonstrated once with the exact average-reward optimal action: the learned
    # reward's optimal policy (two planners) is the expert's.
    rng = np.random.default_rng(100 + seed)
    n, n_actions = int(rng.integers(4, 12)), int(rng.integers(2, 5))
    P, _ = random_mdp(n, n_actions, seed=rng, branching=int(rng.integers(2, n + 1)))
    planted = rng.normal(size=n)
    expert = policy_iteration(P, planted).policy
    res = solve_maxent(P, np.arange(n), expert, l2=1e-4)
    np.testing.assert_array_equal(policy_iteration(P, res.theta).policy, expert)
    np.testing.assert_array_equal(plan_policy(P, res.theta)[0], expert)
    np.testing.assert_array_equal(res.policy.argmax(axis=1), expert)


def test_dense_and_sparse_models_give_the_same_answer() -> None:
    P, _, s, a = soft_demos(5, n=10)
    dense = solve_maxent(P, s, a)
    other = solve_maxent(sparse(P), s, a)
    np.testing.assert_allclose(dense.theta, other.theta, atol=1e-7)
    np.testing.assert_allclose(dense.policy, other.policy, atol=1e-8)
    assert dense.objective == pytest.approx(other.objective, rel=1e-10)


def test_result_fields_are_consistent() -> None:
    P, reward, s, a = soft_demos(6, T=3000)
    res = solve_maxent(P, s, a, l2=1e-3)
    sol = soft_policy_iteration(P, res.theta)
    np.testing.assert_allclose(res.policy, sol.policy, atol=1e-10)
    assert res.gain == pytest.approx(sol.gain, rel=1e-10)
    ll = np.mean(np.log(res.policy[s, a]))
    assert res.log_likelihood == pytest.approx(ll, rel=1e-10)
    assert res.objective == pytest.approx(ll - 0.5e-3 * res.weights @ res.weights, rel=1e-10)
    np.testing.assert_allclose(res.theta, res.weights)  # identity features
    assert res.converged and res.iterations > 0 and res.evaluations >= res.iterations
    assert not res.opened.any() and res.solve_time > 0
    # soft-policy data from a planted reward: the reward is recovered up to an offset
    assert np.corrcoef(res.theta, reward)[0, 1] > 0.9


def test_features_are_used() -> None:
    # theta = Phi w with Phi = [planted reward, noise]: the weight goes on the planted column.
    P, reward, s, a = soft_demos(7, T=3000)
    noise = np.random.default_rng(0).normal(size=8)
    res = solve_maxent(P, s, a, features=np.column_stack([reward, noise]), l2=1e-4)
    assert res.weights.shape == (2,)
    assert res.weights[0] == pytest.approx(1.0, abs=0.2) and abs(res.weights[1]) < 0.2
    np.testing.assert_allclose(res.theta, res.weights[0] * reward + res.weights[1] * noise)


def test_bad_input_is_named() -> None:
    P, _, s, a = soft_demos(1)
    with pytest.raises(ValidationError, match="equal length"):
        solve_maxent(P, s, a[:-1])
    with pytest.raises(ValidationError, match=r"actions\[0\] = 9 is out of range"):
        solve_maxent(P, s, np.full_like(a, 9))
    with pytest.raises(ValidationError, match="features must have shape"):
        solve_maxent(P, s, a, features=np.ones((3, 2)))
    with pytest.raises(ValidationError, match="l2"):
        solve_maxent(P, s, a, l2=-1.0)
    with pytest.raises(ValidationError, match="restart must be one of"):
        solve_maxent(P, s, a, restart="teleport")
    with pytest.raises(ValidationError, match="trap_rate"):
        solve_maxent(P, s, a, trap_rate=0.0)
    with pytest.raises(ValidationError, match="weights must have shape"):
        maxent_value_and_grad(P, s, a, np.zeros(3))


@pytest.mark.parametrize("executor", ["serial", "process"])
def test_per_agent_equals_individual_solves(executor: str) -> None:
    problems = {}
    for i in range(3):
        P, _, s, a = soft_demos(20 + i, n=6 + i)
        problems[f"S{i}"] = (P if i % 2 else sparse(P), (s, a))
    results = solve_per_agent(problems, method="maxent", executor=executor, n_jobs=2, l2=1e-2)
    assert list(results) == list(problems)
    for agent, (P, (s, a)) in problems.items():
        alone = solve_maxent(P, s, a, l2=1e-2)
        np.testing.assert_allclose(results[agent].theta, alone.theta, atol=1e-9)
        assert results[agent].objective == pytest.approx(alone.objective, rel=1e-12)


def test_per_agent_failures_and_bad_method() -> None:
    P, _, s, a = soft_demos(30)
    problems = {"ok": (P, (s, a)), "bad": (P, (s, np.full_like(a, 7)))}
    with pytest.raises(PerAgentSolveError, match="'bad'") as info:
        solve_per_agent(problems, method="maxent")
    assert set(info.value.results) == {"ok"}
    with pytest.raises(ValidationError, match="method must be one of"):
        solve_per_agent(problems, method="boltzmann")
    with pytest.raises(ValidationError, match=r"\(P, \(states, actions\)\)"):
        solve_per_agent({"x": (P, a)}, method="maxent")
