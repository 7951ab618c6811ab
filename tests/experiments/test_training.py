"""The central learner: warm start by replay, reward modes, save and load."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.data import from_columns
from mairl.experiments.training import build_learner, warm_start_learner
from mairl.rl import FactoredController, load_learner, save_learner


def _demos(steps_by_agent):
    rows = [(e, t, a) for a, steps in steps_by_agent.items() for (e, t) in steps]
    n = len(rows)
    rng = np.random.default_rng(0)
    return from_columns(
        episode=[r[0] for r in rows], step=[r[1] for r in rows], agent=[r[2] for r in rows],
        state=rng.integers(0, 81, n), action=rng.integers(0, 4, n),
        next_state=rng.integers(0, 81, n), source=["expert"] * n,
    )  # fmt: skip


def _learner(**kwargs):
    theta = {a: np.linspace(-1, 1, 81) for a in ("S1", "S2")}
    return FactoredController(["S1", "S2"], theta=theta, weights=np.ones(2), **kwargs)


def test_warm_start_replays_the_steps_all_agents_share():
    both = [(0, t) for t in range(10)] + [(1, t) for t in range(3)]
    demos = _demos({"S1": both, "S2": both[:8] + both[10:]})  # S2 lacks steps 8, 9 of ep. 0
    learner = _learner(seed=0)
    assert warm_start_learner(learner, demos) == 11
    assert learner.steps == 11


def test_true_reward_mode_scales_rewards_and_refuses_warm_start():
    learner = build_learner(agents=["S1"], rewards=None, reward_scale=10.0, seed=0)
    assert not learner.fixed_reward and learner.reward_scale == 10.0
    with pytest.raises(ValueError, match="warm_start needs learned rewards"):
        warm_start_learner(learner, _demos({"S1": [(0, 0)]}))
    with pytest.raises(ValueError, match="reward_scale"):
        FactoredController(["S1"], reward_scale=0.0)
    # the env's rewards are divided by the scale: a reward of -20 is learned as -2
    learner.update_array(np.array([3]), np.array([1]), np.array([-20.0]), np.array([4]))
    state, _ = learner.state_dict()
    assert state["g0/rew"][0, 3, 1, 0] == -2.0


def test_save_load_round_trip(tmp_path):
    learner = _learner(temperature=0.01, seed=3)
    warm_start_learner(learner, _demos({a: [(0, t) for t in range(50)] for a in ("S1", "S2")}))
    path = save_learner(tmp_path / "l.npz", learner, meta={"note": "x"})
    back, _, meta = load_learner(path)
    assert meta == {"note": "x"} and back.fixed_reward and back.steps == learner.steps
    assert back.options() == learner.options()
    for a in ("S1", "S2"):
        np.testing.assert_array_equal(back.greedy_policy()[a], learner.greedy_policy()[a])
    obs = {"S1": 5, "S2": 7}
    assert back.act(obs) == learner.act(obs)  # same RNG state restored
    with pytest.raises(FileNotFoundError):
        load_learner(tmp_path / "missing.npz")


def test_agents_of_different_sizes_share_one_controller(tmp_path):
    # a SUMO-like pair: a 2-phase light (9 states) and a 3-phase light (27 states)
    theta = {"a": np.linspace(-1, 1, 9), "b": np.linspace(1, -1, 27)}
    ctrl = FactoredController(["a", "b"], n_states={"a": 9, "b": 27}, n_actions={"a": 2, "b": 3},
                              theta=theta, weights=np.ones(2), temperature=0.5, seed=1)  # fmt: skip
    rng = np.random.default_rng(0)
    for _ in range(200):
        s = np.array([rng.integers(9), rng.integers(27)])
        a = ctrl.act_array(s)
        assert a[0] < 2 and a[1] < 3
        ctrl.update_array(s, a, None, np.array([rng.integers(9), rng.integers(27)]))
    policy = ctrl.greedy_policy()
    assert policy["a"].shape == (9,) and policy["b"].shape == (27,)
    with pytest.raises(ValueError, match="differ in their number of states"):
        _ = ctrl.n_states
    with pytest.raises(ValueError, match="below each agent's count"):
        ctrl.update_array(np.array([0, 0]), np.array([2, 0]), None, np.array([0, 0]))
    back, _, _ = load_learner(save_learner(tmp_path / "r.npz", ctrl))
    for agent in ("a", "b"):
        np.testing.assert_array_equal(back.greedy_policy()[agent], policy[agent])
    s = np.array([4, 20])
    np.testing.assert_array_equal(back.act_array(s), ctrl.act_array(s))


def test_greedy_ties_go_to_the_fallback_policy():
    # a flat reward and no experience: every action ties in every state
    ctrl = FactoredController(["x"], n_states=9, n_actions=3, theta={"x": np.zeros(9)},
                              selection="greedy", seed=0)  # fmt: skip
    assert ctrl.act_array(np.array([4]))[0] == 0  # the kernels' rule: the lowest action
    fallback = {"x": np.array([2, 1, 0, 2, 1, 0, 2, 1, -1])}
    ctrl.set_tie_break("policy", fallback)
    assert [ctrl.act_array(np.array([s]))[0] for s in range(8)] == [2, 1, 0, 2, 1, 0, 2, 1]
    draws = {int(ctrl.act_array(np.array([8]))[0]) for _ in range(60)}
    assert draws == {0, 1, 2}  # unknown there: a uniform draw among the tied actions
    with pytest.raises(ValueError, match="shape"):
        ctrl.set_tie_break("policy", {"x": np.zeros(3, np.int64)})


def test_a_damaged_learner_file_is_refused_before_any_kernel_runs(tmp_path):
    from mairl.data.archive import read_archive, write_archive

    learner = _learner(seed=0)
    warm_start_learner(learner, _demos({a: [(0, t) for t in range(30)] for a in ("S1", "S2")}))
    path = save_learner(tmp_path / "l.npz", learner)
    meta, arrays = read_archive(path, "mairl.learner/2")
    for key, bad, match in (
        ("learner/g0/succ", lambda v: v + 10_000, "successor indices"),
        ("learner/g0/h", lambda v: v * np.nan, "non-finite"),
        ("learner/g0/rew", lambda v: v[:, :3], "shape"),
        ("learner/g0/nsucc", lambda v: v + 999, "nsucc"),
    ):
        broken = {**arrays, key: bad(arrays[key])}
        write_archive(tmp_path / "bad.npz", "mairl.learner/2", meta, broken)
        with pytest.raises(ValueError, match=match):
            load_learner(tmp_path / "bad.npz")


def _small_rewards():
    from mairl.irl.learned import LearnedRewards
    from mairl.mdp import random_mdp

    P, _ = random_mdp(9, 3, seed=2, branching=3)
    theta = np.random.default_rng(2).normal(size=9)
    return LearnedRewards(agents=("S1",), theta=(theta,), expert_policy=(np.zeros(9, int),),
                          visits=(np.ones((9, 3)),), objective=np.zeros(1),
                          transitions=(P,))  # fmt: skip


def test_a_planned_start_acts_as_the_learned_rewards_optimal_policy():
    from mairl.mdp import policy_iteration
    from mairl.mdp.planning import plan_policy

    rewards = _small_rewards()
    learner = build_learner(agents=["S1"], rewards=rewards, start="plan", selection="greedy")
    want, _ = plan_policy(rewards.transitions[0], rewards.theta[0])
    np.testing.assert_array_equal(learner.greedy_policy()["S1"], want)
    best = policy_iteration(rewards.transitions[0], rewards.theta[0])
    assert learner.gain[0] == pytest.approx(best.gain, abs=1e-2)
    with pytest.raises(ValueError, match="start must be"):
        build_learner(agents=["S1"], rewards=rewards, start="dream")


def test_the_fitted_temperature_recovers_a_planted_one():
    from mairl.data import from_arrays
    from mairl.experiments.training import fit_temperature

    rewards = _small_rewards()
    learner = build_learner(agents=["S1"], rewards=rewards, start="plan", selection="greedy")
    q = np.stack([learner.action_values("S1", s) for s in range(9)])
    gap = np.median(np.abs(q - q.max(axis=1, keepdims=True))[q < q.max(axis=1, keepdims=True)])
    rng = np.random.default_rng(0)
    for planted in (0.3 * gap, 2.0 * gap):  # on the scale of the values' differences
        s = rng.integers(0, 9, 20_000)
        p = np.exp((q[s] - q[s].max(axis=1, keepdims=True)) / planted)
        p /= p.sum(axis=1, keepdims=True)
        a = (rng.random(s.size)[:, None] > np.cumsum(p, axis=1)).sum(axis=1)
        demos = from_arrays(episode=np.zeros(s.size, np.int64), step=np.arange(s.size),
                            agent_index=np.zeros(s.size, np.int64), agent_names=["S1"],
                            state=s, action=a, next_state=s, expert=np.ones(s.size, bool),
                            n_states=9, n_actions=3)  # fmt: skip
        assert fit_temperature(learner, demos) == pytest.approx(planted, rel=0.1)


def test_a_safe_learner_never_takes_an_action_its_demonstrations_did_not_support():
    from mairl.irl.learned import LearnedRewards
    from mairl.mdp import random_mdp
    from mairl.mdp.planning import plan_policy
    from mairl.mdp.safe_improvement import bootstrapped_actions

    P, _ = random_mdp(9, 3, seed=3, branching=3)
    rng = np.random.default_rng(3)
    theta, visits = rng.normal(size=9), rng.integers(0, 6, size=(9, 3)).astype(float)
    expert = rng.integers(-1, 3, size=9)
    rewards = LearnedRewards(agents=("S1",), theta=(theta,), expert_policy=(expert,),
                             visits=(visits,), objective=np.zeros(1), transitions=(P,))  # fmt: skip
    from mairl.experiments.training import safe_actions

    allowed = safe_actions(rewards, 3)["S1"]
    spibb = bootstrapped_actions(visits, expert, min_count=3)
    assert not spibb.all() and not (allowed & ~spibb).any()  # the test only narrows SPIBB
    greedy = build_learner(agents=["S1"], rewards=rewards, start="plan", selection="greedy",
                           safe_min_count=3)  # fmt: skip
    want, _ = plan_policy(P, theta, allowed=allowed)
    np.testing.assert_array_equal(greedy.greedy_policy()["S1"], want)
    # Boltzmann at a high temperature draws widely, but never a disallowed action
    soft = build_learner(agents=["S1"], rewards=rewards, start="plan", temperature=5.0,
                         safe_min_count=3, seed=0)  # fmt: skip
    for _ in range(300):
        s = int(rng.integers(0, 9))
        a = soft.act({"S1": s})["S1"]
        assert allowed[s, a]
    with pytest.raises(ValueError, match="safe_min_count needs learned rewards"):
        build_learner(agents=["S1"], rewards=None, safe_min_count=3)
    with pytest.raises(ValueError, match="allowed actions need"):
        build_learner(agents=["S1"], rewards=rewards, selection="epsilon", safe_min_count=3)


def test_a_known_baseline_replaces_the_demonstrated_one_in_every_state():
    from mairl.experiments.training import safe_actions
    from mairl.irl.learned import LearnedRewards
    from mairl.mdp import random_mdp
    from mairl.mdp.safe_improvement import bootstrapped_actions, significant_improvements

    P, _ = random_mdp(9, 3, seed=4, branching=3)
    rng = np.random.default_rng(4)
    theta, visits = rng.normal(size=9), rng.integers(0, 6, size=(9, 3)).astype(float)
    visits[:3] = 0  # three states the demonstrations never reached
    demonstrated = np.where(visits.sum(axis=1) > 0, rng.integers(0, 3, size=9), -1)
    known = rng.integers(0, 3, size=9)
    rewards = LearnedRewards(agents=("S1",), theta=(theta,), expert_policy=(demonstrated,),
                             visits=(visits,), objective=np.zeros(1), transitions=(P,))  # fmt: skip
    allowed = safe_actions(rewards, 2, baseline={"S1": known})["S1"]
    # the known action is allowed everywhere, also where the tuples show no action
    assert allowed[np.arange(9), known].all()
    # unseen states: only the known action (no tuples there, so nothing else is supported)
    assert (allowed[:3].sum(axis=1) == 1).all()
    spibb = bootstrapped_actions(visits, known, min_count=2)
    from mairl.experiments.training import _planned_values

    v = _planned_values(P, theta, 0.999, spibb)
    np.testing.assert_array_equal(allowed, significant_improvements(P, v, known, visits, spibb))
    # a one-step improvement: the advantage is judged in the baseline policy's own values
    from mairl.mdp.planning import discounted_values

    v_b = discounted_values(P, known, theta, gamma=0.999)
    one_step = safe_actions(rewards, 2, baseline={"S1": known}, test_values="baseline")["S1"]
    np.testing.assert_array_equal(one_step, significant_improvements(P, v_b, known, visits, spibb))
    family = safe_actions(rewards, 2, baseline={"S1": known}, test_values="baseline",
                          family_wise=True)["S1"]  # fmt: skip
    np.testing.assert_array_equal(
        family, significant_improvements(P, v_b, known, visits, spibb, family_wise=True)
    )
    with pytest.raises(ValueError, match="test_values must be one of"):
        safe_actions(rewards, 2, test_values="dream")
    with pytest.raises(ValueError, match="safe_test must be one of"):
        build_learner(agents=["S1"], rewards=rewards, safe_min_count=2, safe_test="dream")
    with pytest.raises(ValueError, match="baseline of 'S1' must be"):
        safe_actions(rewards, 2, baseline={"S1": np.full(9, 3)})
    with pytest.raises(ValueError, match="safe_baseline needs safe_min_count"):
        build_learner(agents=["S1"], rewards=rewards, safe_baseline={"S1": known})
