"""H-learning and vector H-learning against exact average-reward solutions."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mairl.mdp import estimate_transitions, gain_of, random_mdp, relative_value_iteration
from mairl.rl import HLearner, Schedule, TabularEnv, VectorHLearner, run_compiled

N, A = 10, 3


def cooling() -> Schedule:
    return Schedule.exponential(1.0, decay=0.9999, end=0.05, name="temperature")


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_hlearner_greedy_gain_within_one_percent_of_rvi(seed: int) -> None:
    P, R = random_mdp(N, A, seed=seed, branching=3)
    optimal = relative_value_iteration(P, R).gain
    learner = HLearner(N, A, seed=seed, temperature=cooling())
    env = TabularEnv(P, R, seed=seed + 100)
    env.reset()
    run_compiled(learner, env, 100_000)
    assert gain_of(P, learner.greedy_policy(), R) >= optimal * 0.99
    assert learner.gain == pytest.approx(optimal, rel=0.02)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_vector_m1_matches_rvi(seed: int) -> None:
    P, R = random_mdp(N, A, seed=seed, branching=3)
    optimal = relative_value_iteration(P, R).gain
    learner = VectorHLearner(N, A, 1, seed=seed, temperature=cooling())
    env = TabularEnv(P, R, seed=seed)
    env.reset()
    run_compiled(learner, env, 100_000)
    assert gain_of(P, learner.greedy_policy(), R) >= optimal * 0.99


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_vector_m3_matches_rvi_on_weighted_reward(seed: int) -> None:
    P, _ = random_mdp(N, A, seed=seed, branching=3)
    rewards = np.random.default_rng(seed).random((3, N, A))
    w = np.array([0.5, 0.3, 0.2])
    weighted = np.tensordot(w, rewards, axes=1)
    optimal = relative_value_iteration(P, weighted).gain
    learner = VectorHLearner(N, A, 3, weights=w, seed=seed, temperature=cooling())
    env = TabularEnv(P, list(rewards), n_rewards=3, seed=seed)
    env.reset()
    run_compiled(learner, env, 100_000)
    assert gain_of(P, learner.greedy_policy(), weighted) >= optimal * 0.99
    # Each gain component estimates that reward's gain under the learned policy.
    pol = learner.greedy_policy()
    per_comp = [gain_of(P, pol, rewards[m]) for m in range(3)]
    np.testing.assert_allclose(learner.gain, per_comp, rtol=0.03)


def test_vector_weights_one_zero_acts_as_hlearner() -> None:
    P, R = random_mdp(N, A, seed=7, branching=4)
    other = np.random.default_rng(1).normal(size=(N, A)) * 100
    single = HLearner(N, A, seed=5, temperature=0.3)
    vector = VectorHLearner(N, A, 2, weights=[1.0, 0.0], seed=5, temperature=0.3)
    env1 = TabularEnv(P, R, seed=9)
    env2 = TabularEnv(P, [R, other], n_rewards=2, seed=9)
    s1, _ = env1.reset()
    s2, _ = env2.reset()
    for _ in range(3000):
        a1, a2 = single.act(s1), vector.act(s2)
        assert a1 == a2
        n1, r1, *_ = env1.step(a1)
        n2, r2, *_ = env2.step(a2)
        single.update(s1, a1, r1, n1)
        vector.update(s2, a2, r2, n2)
        s1, s2 = n1, n2
    np.testing.assert_array_equal(single.bias, vector.bias[:, 0])
    assert single.gain == vector.gain[0]


def test_compiled_loop_reproduces_python_loop_exactly() -> None:
    P, R = random_mdp(N, A, seed=3, branching=3)
    py = HLearner(N, A, seed=11, selection="epsilon", epsilon=Schedule.linear(0.5, 0.05, steps=500))
    env = TabularEnv(P, R, seed=12)
    s, _ = env.reset()
    states, actions = [], []
    for _ in range(2000):
        a = py.act(s)
        nxt, r, *_ = env.step(a)
        py.update(s, a, r, nxt)
        states.append(s)
        actions.append(a)
        s = nxt
    fast = HLearner(
        N,
        A,
        seed=11,
        selection="epsilon",
        epsilon=Schedule.linear(0.5, 0.05, steps=500),
        capacity=1,  # forces the successor lists to grow mid-run
    )
    env2 = TabularEnv(P, R, seed=12)
    env2.reset()
    out = run_compiled(fast, env2, 2000)
    np.testing.assert_array_equal(out["states"], states)
    np.testing.assert_array_equal(out["actions"], actions)
    np.testing.assert_allclose(fast.bias, py.bias, rtol=0, atol=1e-12)
    assert fast.gain == pytest.approx(py.gain, abs=1e-12)
    assert env2.state == env.state and fast.steps == py.steps == 2000
    assert fast.rng.random() == py.rng.random()


def test_learned_model_is_the_maximum_likelihood_estimate() -> None:
    P, R = random_mdp(N, A, seed=4, branching=4)
    rng = np.random.default_rng(0)
    s = rng.integers(0, N, 5000)
    a = rng.integers(0, A, 5000)
    s2 = np.array([rng.choice(N, p=P[ai, si]) for si, ai in zip(s, a, strict=True)])
    learner = HLearner(N, A, capacity=2)
    learner.update_batch(s, a, R[s, a], s2)
    est = estimate_transitions(s, a, s2, n_states=N, n_actions=A)
    np.testing.assert_allclose(learner.model(), est.P, atol=1e-12)
    # running-average rewards equal the deterministic rewards on visited pairs
    np.testing.assert_allclose(learner.rewards[:, :, 0], R, atol=1e-12)


def test_batch_update_equals_sequential_updates() -> None:
    rng = np.random.default_rng(2)
    s, a, s2 = rng.integers(0, N, 800), rng.integers(0, A, 800), rng.integers(0, N, 800)
    r = rng.normal(size=800)
    one, many = HLearner(N, A, capacity=3), HLearner(N, A, capacity=3)
    for i in range(800):
        one.update(int(s[i]), int(a[i]), float(r[i]), int(s2[i]))
    many.update_batch(s, a, r, s2)
    np.testing.assert_allclose(many.bias, one.bias, atol=1e-12)
    assert many.gain == pytest.approx(one.gain, abs=1e-12)


def test_given_model_and_reward_bias_matches_rvi_bias() -> None:
    """With the true model and a state reward (IRL style), h - h[0] -> the optimal bias."""
    P, R = random_mdp(N, A, seed=5, branching=3)
    theta = R[:, 0]
    opt = relative_value_iteration(P, theta)
    learner = HLearner(
        N, A, reward=theta, transitions=P, selection="boltzmann", temperature=0.5, seed=1
    )
    env = TabularEnv(P, np.zeros(N), seed=2)
    s, _ = env.reset()
    for _ in range(20_000):
        a = learner.act(s)
        nxt, *_ = env.step(a)
        learner.update(s, a, None, nxt)
        s = nxt
    np.testing.assert_array_equal(learner.greedy_policy(), opt.policy)
    h = learner.bias
    np.testing.assert_allclose(h - h[0], opt.bias - opt.bias[0], atol=0.05)
    assert learner.gain == pytest.approx(opt.gain, rel=0.02)


def test_untried_action_is_a_self_loop() -> None:
    learner = HLearner(3, 2, initial_reward=0.0)
    learner.update(0, 0, 1.0, 1)
    # action 1 in state 0 is untried: value = initial_reward + h[0]
    q = learner.action_values(0)
    assert q[1] == pytest.approx(learner.bias[0])
    assert q[0] == pytest.approx(1.0 + learner.bias[1])


def test_first_greedy_step_sets_gain_to_observed_reward() -> None:
    # alpha starts at 1: the first greedy step's gain is r - h(s) + h(s') with h = 0.
    learner = HLearner(2, 1, selection="greedy")
    learner.update(0, 0, 3.0, 1)
    assert learner.gain == 3.0
    assert learner.bias[0] == pytest.approx(3.0 + 0.0 - 3.0)
    learner.update(1, 0, 1.0, 0)  # alpha = 1/2 now: rho = (3 + (1 - 0 + 0)) / 2
    assert learner.gain == pytest.approx(2.0)


def test_set_weights_changes_choice() -> None:
    learner = VectorHLearner(
        1,
        2,
        2,
        reward=[np.array([[1.0, 0.0]]), np.array([[0.0, 2.0]])],
        transitions=np.ones((2, 1, 1)),
        selection="greedy",
    )
    learner.set_weights([1.0, 0.0])
    assert learner.act(0) == 0
    learner.set_weights([0.2, 0.8])
    assert learner.act(0) == 1


def test_scalar_learner_equals_one_component_vector_learner() -> None:
    """HLearner is the vector learner with one component of weight 1: same kernels, same numbers."""
    rng = np.random.default_rng(8)
    s, a = rng.integers(0, N, 3000), rng.integers(0, A, 3000)
    s2, r = rng.integers(0, N, 3000), rng.normal(size=3000)
    scalar = HLearner(N, A, capacity=2)
    vector = VectorHLearner(N, A, 1, weights=[1.0], capacity=2)
    scalar.update_batch(s, a, r, s2)
    vector.update_batch(s, a, r, s2)
    np.testing.assert_array_equal(scalar.bias, vector.bias[:, 0])
    assert scalar.gain == vector.gain[0]
    np.testing.assert_array_equal(scalar.model(), vector.model())


@settings(max_examples=40, deadline=None)
@given(
    st.lists(
        st.tuples(st.integers(0, 4), st.integers(0, 2), st.floats(-5, 5), st.integers(0, 4)),
        min_size=1,
        max_size=60,
    ),
    st.integers(1, 3),
)
def test_each_update_is_the_bellman_backup_of_the_learned_model(transitions, n_rewards) -> None:
    """Recomputed in NumPy from the dense learned model: eqs. (2)/(4) and (3)/(5)."""
    n, a_count = 5, 3
    rng = np.random.default_rng(len(transitions))
    w = rng.random(n_rewards) + 0.1
    learner = VectorHLearner(n, a_count, n_rewards, weights=w, selection="greedy", capacity=1)
    for s, a, r, s2 in transitions:
        reward = np.full(n_rewards, r) * np.arange(1, n_rewards + 1)
        h_old, rho_old = learner.bias, learner.gain
        q_old = learner.rewards @ w + np.einsum("asn,nm->sam", learner.model(), h_old)[s] @ w
        alpha = learner._scal[0]
        learner.update(s, a, reward, s2)
        P, R = learner.model(), learner.rewards  # (A, N, N), (N, A, M)
        greedy = q_old[s, a] >= q_old[s].max() - 1e-12 * (1 + abs(q_old[s].max()))
        rho = (
            (1 - alpha) * rho_old + alpha * (R[s, a] - h_old[s] + h_old[s2]) if greedy else rho_old
        )
        np.testing.assert_allclose(learner.gain, rho, atol=1e-9)
        vec_q = R[s] + np.einsum("an,nm->am", P[:, s, :], h_old)  # (A, M)
        best = int(np.argmax(vec_q @ w))
        np.testing.assert_allclose(learner.bias[s], vec_q[best] - rho, atol=1e-9)
        others = np.arange(n) != s
        np.testing.assert_array_equal(learner.bias[others], h_old[others])
