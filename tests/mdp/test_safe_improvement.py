"""Safe policy improvement (SPIBB): the allowed actions and planning restricted to them."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mairl.errors import ValidationError
from mairl.mdp import random_mdp
from mairl.mdp.planning import discounted_values, plan_policy
from mairl.mdp.safe_improvement import bootstrapped_actions


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000), min_count=st.integers(0, 6))
def test_allowed_actions_follow_the_spibb_rule(seed, min_count):
    rng = np.random.default_rng(seed)
    visits = rng.integers(0, 8, size=(7, 3))
    baseline = rng.integers(-1, 3, size=7)
    ok = bootstrapped_actions(visits, baseline, min_count=min_count)
    for s in range(7):
        if baseline[s] < 0:  # nothing to fall back to: every action
            assert ok[s].all()
            continue
        for a in range(3):
            assert ok[s, a] == (a == baseline[s] or visits[s, a] >= min_count)


def test_bad_inputs_name_the_bad_value():
    with pytest.raises(ValidationError, match="min_count"):
        bootstrapped_actions(np.ones((2, 2)), np.zeros(2, int), min_count=-1)
    with pytest.raises(ValidationError, match="baseline"):
        bootstrapped_actions(np.ones((2, 2)), np.zeros(3, int), min_count=1)
    with pytest.raises(ValidationError, match="baseline actions"):
        bootstrapped_actions(np.ones((2, 2)), np.array([0, 2]), min_count=1)
    with pytest.raises(ValidationError, match="visits"):
        bootstrapped_actions(-np.ones((2, 2)), np.zeros(2, int), min_count=1)
    P, _ = random_mdp(3, 2, seed=0)
    with pytest.raises(ValidationError, match="without an action"):
        plan_policy(P, np.zeros(3), allowed=np.array([[True, True], [False, False], [True, True]]))
    with pytest.raises(ValidationError, match="shape"):
        plan_policy(P, np.zeros(3), allowed=np.ones((3, 3), bool))


@pytest.mark.parametrize("seed", range(6))
def test_restricted_planning_equals_enumerating_the_allowed_policies(seed):
    # independent method: every deterministic policy within the allowed sets, evaluated
    # exactly; the planner's policy must reach the best value in every state at once
    rng = np.random.default_rng(seed)
    P, _ = random_mdp(5, 3, seed=seed, branching=3)
    theta = rng.normal(size=5)
    allowed = rng.random((5, 3)) < 0.6
    allowed[np.arange(5), rng.integers(0, 3, 5)] = True
    policy, converged = plan_policy(P, theta, allowed=allowed, gamma=0.95)
    assert converged
    assert allowed[np.arange(5), policy].all()
    choices = [np.flatnonzero(row) for row in allowed]
    best = np.max(
        [discounted_values(P, np.array(pi), theta, gamma=0.95)
         for pi in itertools.product(*choices)],
        axis=0,
    )  # fmt: skip
    np.testing.assert_allclose(discounted_values(P, policy, theta, gamma=0.95), best, atol=1e-9)


def test_all_actions_allowed_is_plain_planning_and_preferences_stay_allowed():
    P, _ = random_mdp(8, 3, seed=4, branching=3)
    theta = np.random.default_rng(4).normal(size=8)
    plain, _ = plan_policy(P, theta)
    np.testing.assert_array_equal(plan_policy(P, theta, allowed=np.ones((8, 3), bool))[0], plain)
    # only the baseline (the preferred action) allowed: the policy is the baseline
    baseline = np.random.default_rng(5).integers(0, 3, 8)
    only = bootstrapped_actions(np.zeros((8, 3)), baseline, min_count=1)
    policy, _ = plan_policy(P, theta, allowed=only, prefer=baseline)
    np.testing.assert_array_equal(policy, baseline)
    # a preference outside the allowed set is ignored, not taken
    flat = np.zeros(8)
    mask = np.ones((8, 3), bool)
    mask[:, 0] = False
    policy, _ = plan_policy(P, flat, allowed=mask, prefer=np.zeros(8, int))
    assert (policy != 0).all()


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_nearest_baseline_takes_the_closest_most_visited_demonstrated_state(seed):
    from mairl.mdp.factored import decode_factors
    from mairl.mdp.safe_improvement import nearest_baseline

    rng = np.random.default_rng(seed)
    sizes = (3, 2, 3)
    n = 18
    baseline = np.where(rng.random(n) < 0.3, rng.integers(0, 3, n), -1)
    visits = rng.integers(0, 5, n).astype(float)
    got = nearest_baseline(baseline, visits, sizes)
    known = np.flatnonzero(baseline >= 0)
    if known.size == 0:
        np.testing.assert_array_equal(got, baseline)
        return
    np.testing.assert_array_equal(got[known], baseline[known])
    values = decode_factors(np.arange(n), sizes)
    for s in np.flatnonzero(baseline < 0):  # brute force: min distance, most visits, index
        dist = np.abs(values[known] - values[s]).sum(axis=1)
        pick = min(known[dist == dist.min()], key=lambda k: (-visits[k], k))
        assert got[s] == baseline[pick]


def test_nearest_baseline_refuses_sizes_that_do_not_fit():
    from mairl.mdp.safe_improvement import nearest_baseline

    with pytest.raises(ValidationError, match=r"describe 8 states, not 9"):
        nearest_baseline(np.zeros(9, int), np.ones(9), (2, 2, 2))
    with pytest.raises(ValidationError, match="state_visits"):
        nearest_baseline(np.zeros(9, int), np.ones(8), (3, 3))


def _two_way(p):
    # state 0: the baseline's action 0 goes to state 1 (value 0); action 1 reaches state 2
    # (value 1) with probability p, else state 1; states 1 and 2 stay where they are
    P = np.zeros((2, 3, 3))
    P[0, 0, 1] = 1.0
    P[1, 0, 2], P[1, 0, 1] = p, 1.0 - p
    P[:, 1, 1] = P[:, 2, 2] = 1.0
    return P


@pytest.mark.parametrize(
    ("p", "n", "kept"),
    [(0.5, 4, True), (0.1, 4, False), (0.1, 400, True), (0.0, 1000, False)],
)
def test_an_alternative_stays_only_if_it_beats_the_baseline_beyond_its_error(p, n, kept):
    # closed form: gap = p, se = sqrt(p (1 - p) / n) (the baseline's row is certain)
    from mairl.mdp.safe_improvement import Z_95, significant_improvements

    assert (p > Z_95 * np.sqrt(p * (1 - p) / n)) == kept  # the case is what it says
    visits = np.array([[50, n], [1, 1], [1, 1]], dtype=float)
    ok = significant_improvements(_two_way(p), np.array([0.0, 0.0, 1.0]), np.array([0, 0, 0]),
                                  visits, np.ones((3, 2), bool))  # fmt: skip
    assert ok[0, 0] and ok[0, 1] == kept
    # a worse action never stays; unknown baselines keep every action
    every = np.ones((3, 2), bool)
    worse = significant_improvements(_two_way(p), np.array([0.0, 1.0, -1.0]),
                                     np.array([0, 0, 0]), visits, every)  # fmt: skip
    assert not worse[0, 1]
    free = significant_improvements(_two_way(p), np.array([0.0, 0.0, 1.0]),
                                    np.array([-1, -1, -1]), visits, every)  # fmt: skip
    assert free.all()


@pytest.mark.parametrize(("n", "alone", "in_family"), [(36, True, False), (49, True, True)])
def test_a_family_of_tests_raises_the_bar_to_the_bonferroni_level(n, alone, in_family):
    # closed form: z-score sqrt(n p / (1 - p)) = 2.0 (n 36) or 2.33 (n 49) at p = 0.1; three
    # alternatives are tested (one per state), so the family's level is 0.05 / 3: z 2.128
    from scipy.stats import norm

    from mairl.mdp.safe_improvement import significant_improvements

    p, level = 0.1, norm.isf(0.05 / 3)
    assert (np.sqrt(n * p / (1 - p)) > level) == in_family  # the case is what it says
    visits = np.array([[50, n], [1, 1], [1, 1]], dtype=float)
    args = (_two_way(p), np.array([0.0, 0.0, 1.0]), np.array([0, 0, 0]), visits)
    assert significant_improvements(*args, np.ones((3, 2), bool))[0, 1] == alone
    assert significant_improvements(*args, np.ones((3, 2), bool), family_wise=True)[0, 1] == (
        in_family
    )
    # a family of one is the single test
    one = np.array([[True, True], [True, False], [True, False]])
    assert significant_improvements(*args, one, family_wise=True)[0, 1] == alone
