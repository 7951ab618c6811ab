"""Learning rewards from a demonstration table, saving and loading them."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.data import from_columns
from mairl.irl import solve
from mairl.irl.learned import learn_rewards, load_rewards, save_rewards
from mairl.mdp import estimate_transitions, random_mdp, relative_value_iteration


def _demos(seed: int = 0, n: int = 3000, n_states: int = 9):
    """Two agents on random MDPs: optimal experts, every 4th action random (exploration)."""
    rng = np.random.default_rng(seed)
    cols = {k: [] for k in ("episode", "step", "agent", "state", "action", "next_state", "source")}
    truth = {}
    for agent in ("S1", "S2"):
        P, _ = random_mdp(n_states, 3, seed=rng, branching=3)
        reward = rng.normal(size=n_states)
        policy = relative_value_iteration(P, reward).policy
        truth[agent] = (P, policy)
        s = 0
        for t in range(n):
            explore = t % 4 == 3
            a = int(rng.integers(3)) if explore else int(policy[s])
            s2 = int(rng.choice(n_states, p=P[a, s]))
            for key, v in (("episode", 0), ("step", t), ("agent", agent), ("state", s),
                           ("action", a), ("next_state", s2),
                           ("source", "exploration" if explore else "expert")):  # fmt: skip
                cols[key].append(v)
            s = s2
    return from_columns(**cols, n_states=n_states, n_actions=3), truth


def test_learn_rewards_agrees_with_a_direct_solve():
    demos, truth = _demos()
    rewards = learn_rewards(demos, regularizer="l1", lam=0.1)
    assert rewards.agents == ("S1", "S2")
    for k, agent in enumerate(rewards.agents):
        s, a, s2 = demos.tuples(agent)
        P = estimate_transitions(s, a, s2, n_states=9, n_actions=3).P
        np.testing.assert_allclose(rewards.transitions[k], P)
        seen = rewards.expert_policy[k] >= 0
        # expert rows only: the policy is the true expert's wherever it was seen
        np.testing.assert_array_equal(rewards.expert_policy[k][seen], truth[agent][1][seen])
        direct = solve(P, rewards.expert_policy[k], regularizer="l1", lam=0.1, eps=0.01,
                       theta_max=1.0)  # fmt: skip
        assert rewards.objective[k] == pytest.approx(direct.objective, rel=1e-6, abs=1e-8)
    assert rewards.meta["status"] == {"S1": "optimal", "S2": "optimal"}


def test_examples_limit_rows():
    demos, _ = _demos(n=400)
    rewards = learn_rewards(demos, examples=100)
    assert rewards.meta["tuples_per_agent"] == {"S1": 100, "S2": 100}
    assert [int(v.sum()) for v in rewards.visits] == [100, 100]


def test_save_load_round_trip(tmp_path):
    demos, _ = _demos(n=500)
    rewards = learn_rewards(demos, regularizer="linf")
    npz = save_rewards(tmp_path / "r", rewards)
    assert npz.name == "r.npz" and sorted(p.name for p in tmp_path.iterdir()) == ["r.npz"]
    back = load_rewards(npz)
    for got, want in zip(back.transitions, rewards.transitions, strict=True):
        np.testing.assert_array_equal(got, want)
    np.testing.assert_array_equal(back.theta, rewards.theta)
    np.testing.assert_array_equal(back.expert_policy, rewards.expert_policy)
    assert back.agents == rewards.agents and back.meta["regularizer"] == "linf"
    with pytest.raises(FileNotFoundError):
        load_rewards(tmp_path / "missing.npz")
    (tmp_path / "junk.npz").write_bytes(b"junk")
    with pytest.raises(ValueError, match=r"mairl\.rewards/2"):
        load_rewards(tmp_path / "junk.npz")


def test_rewards_record_the_solver_of_each_agent():
    demos, _ = _demos(n=600)
    got = learn_rewards(demos, regularizer="l2", lam=0.1)
    assert set(got.meta["solver"]) == set(got.agents)
    assert all(v.startswith(("highs", "clarabel")) for v in got.meta["solver"].values())


def test_factored_models_per_agent():
    from mairl.experiments.demonstrate import record_demonstrations
    from mairl.mdp import estimate_factored, factored_transitions
    from mairl.simulators import BuiltinGrid

    sim = BuiltinGrid((1, 2), {"decision_interval": 5})
    demos = record_demonstrations(sim, seconds=1500, seed=1)
    rewards = learn_rewards(demos, lam=0.1, structures=sim.factor_structures())
    assert rewards.meta["model"] == "factored" and rewards.meta["tabular_fallback"] == []
    for k, agent in enumerate(rewards.agents):
        s, a, s2 = demos.tuples(agent)
        want = factored_transitions(
            estimate_factored(s, a, s2, structure=sim.factor_structures()[agent]).model
        )
        np.testing.assert_array_equal(rewards.transitions[k], want)
        assert int(rewards.visits[k].sum()) == s.size
    bad = {a: sim.factor_structures()["S1"] for a in rewards.agents}
    bad["S2"] = __import__("mairl.mdp", fromlist=["FactorStructure"]).FactorStructure.create(
        (3, 3), np.eye(2, dtype=np.int64)
    )
    with pytest.raises(ValueError, match="describe 9 states and 2 actions"):
        learn_rewards(demos, structures=bad)


def test_program_family_options_reach_each_agents_solve():
    """Features, capped soft margins and visit weights: per agent the same objective as a
    direct ``solve`` with that agent's features and its expert visit counts' square root."""
    from mairl.irl.selection import visit_weights
    from mairl.mdp.planning import plan_policy

    demos, _ = _demos(seed=3)
    rng = np.random.default_rng(0)
    features = {"S1": rng.normal(size=(9, 4)), "S2": np.eye(9)[:, :5]}
    options = {"lam": 0.2, "slack_penalty": 0.5, "margin_cap": 0.05}
    rewards = learn_rewards(demos, features=features, state_weights="sqrt_visits",
                            plan=True, prefer_expert=True, **options)  # fmt: skip
    assert rewards.meta["features"] == {"S1": 4, "S2": 5}
    assert rewards.meta["margin_cap"] == 0.05 and rewards.meta["state_weights"] == "sqrt_visits"
    for k, agent in enumerate(rewards.agents):
        s, a, s2 = demos.tuples(agent)
        P = estimate_transitions(s, a, s2, n_states=9, n_actions=3).P
        es, _, _ = demos.tuples(agent, source="expert")
        weights = visit_weights("sqrt_visits", np.bincount(es, minlength=9))
        direct = solve(P, rewards.expert_policy[k], features=features[agent],
                       state_weights=weights, **options)  # fmt: skip
        assert rewards.objective[k] == pytest.approx(direct.objective, rel=1e-6, abs=1e-8)
        np.testing.assert_allclose(rewards.theta[k], direct.theta, atol=1e-7)
        want, _ = plan_policy(P, direct.theta, prefer=rewards.expert_policy[k])
        np.testing.assert_array_equal(rewards.planned_policy[k], want)
    with pytest.raises(ValueError, match="features lack agents"):
        learn_rewards(demos, features={"S1": features["S1"]})


def test_maxent_method_equals_a_direct_solve_maxent_per_agent():
    """``method="maxent"``: per agent the reward of ``solve_maxent`` on the same estimated
    model from the agent's expert (s, a) pairs with its features; the default stays the LP."""
    from mairl.irl import solve_maxent

    demos, _ = _demos(seed=4, n=1500)
    features = {"S1": np.random.default_rng(1).normal(size=(9, 4)), "S2": None}
    options = {"l2": 0.05}
    rewards = learn_rewards(demos, method="maxent", maxent_options=options, features=features)
    assert rewards.meta["method"] == "maxent" and rewards.meta["maxent_options"] == options
    assert learn_rewards(demos, examples=200).meta["method"] == "lp"
    for k, agent in enumerate(rewards.agents):
        s, a, s2 = demos.tuples(agent)
        P = estimate_transitions(s, a, s2, n_states=9, n_actions=3).P
        np.testing.assert_allclose(rewards.transitions[k], P)
        es, ea, _ = demos.tuples(agent, source="expert")
        assert es.size < s.size  # the exploration rows are left out of the likelihood
        direct = solve_maxent(P, es, ea, features=features[agent], **options)
        np.testing.assert_allclose(rewards.theta[k], direct.theta, rtol=1e-9, atol=1e-12)
        assert rewards.objective[k] == pytest.approx(direct.objective, rel=1e-9)
        assert rewards.meta["converged"][agent] == direct.converged
    with pytest.raises(ValueError, match="method must be one of"):
        learn_rewards(demos, method="gail")


def test_maxent_method_on_factored_models():
    from mairl.experiments.demonstrate import record_demonstrations
    from mairl.irl import solve_maxent
    from mairl.simulators import BuiltinGrid

    sim = BuiltinGrid((1, 2), {"decision_interval": 5})
    demos = record_demonstrations(sim, seconds=1500, seed=1)
    features = sim.reward_features()
    rewards = learn_rewards(demos, method="maxent", structures=sim.factor_structures(),
                            features=features, plan=True)  # fmt: skip
    assert rewards.meta["model"] == "factored"
    for k, agent in enumerate(rewards.agents):
        es, ea, _ = demos.tuples(agent, source="expert")
        direct = solve_maxent(rewards.transitions[k], es, ea, features=features[agent])
        np.testing.assert_allclose(rewards.theta[k], direct.theta, rtol=1e-9, atol=1e-12)
