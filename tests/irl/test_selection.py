"""mairl.irl.select_settings: folds by blocks of time, the tie-fair score, the choice."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mairl.comparison.demos import trajectories
from mairl.comparison.mdps import gridworld
from mairl.errors import ValidationError
from mairl.irl import solve
from mairl.irl.selection import (
    DEFAULT_CANDIDATES,
    choose,
    select_settings,
    solve_from_tuples,
    time_blocks,
)
from mairl.mdp import estimate_transitions, expert_policy, policy_iteration
from mairl.mdp.planning import optimal_action_sets


@settings(max_examples=60, deadline=None)
@given(n=st.integers(1, 500), folds=st.integers(2, 9), offset=st.floats(0, 0.999))
def test_time_blocks_are_contiguous_and_balanced(n: int, folds: int, offset: float) -> None:
    labels = time_blocks(n, folds, offset)
    assert labels.shape == (n,) and labels.min() >= 0 and labels.max() < folds
    sizes = np.bincount(labels, minlength=folds)
    assert sizes.max() - sizes.min() <= 1 + (n < folds)
    # contiguous on the circle: the label changes at most `folds` times going around
    changes = np.count_nonzero(labels != np.roll(labels, 1)) if n > 1 else 0
    assert changes <= folds
    if offset == 0.0:
        assert np.all(np.diff(labels) >= 0)  # no shift: plain consecutive blocks


def _grid_demos(seed: int, n: int = 1500):
    g = gridworld(5, wind=0.3)
    expert = policy_iteration(g.P, g.reward).policy
    demo = trajectories(g.P, expert, n, seed=seed)
    explore = trajectories(g.P, expert, n, explore=1.0, seed=seed + 1)
    both = demo.concat(explore)
    flags = np.r_[np.ones(len(demo), bool), np.zeros(len(explore), bool)]
    return g, both, flags


CANDS = [
    {"lam": 1.0, "slack_penalty": 0.0, "margin_cap": 0.1},
    {"lam": 0.1, "slack_penalty": math.inf, "margin_cap": math.inf},
    {"lam": 100.0, "slack_penalty": math.inf, "margin_cap": math.inf},  # theta = 0
]


@pytest.mark.parametrize("plan_on", ["held_out", "train", "all"])
@pytest.mark.parametrize("weighting", [None, "sqrt_visits"])
def test_score_is_the_tie_credited_held_out_accuracy(plan_on: str, weighting) -> None:
    # An independent transcription of the fold loop for one candidate (no shift).
    _, both, flags = _grid_demos(0)
    s, a, s2 = both.as_tuple()
    cand = {**CANDS[0], "state_weights": weighting}
    sel = select_settings(
        s, a, s2, flags, n_states=25, n_actions=4, candidates=[cand], seed=None, plan_on=plan_on
    )
    folds = 5
    labels = np.empty(s.size, dtype=int)
    for flag in (True, False):
        idx = np.flatnonzero(flags == flag)
        labels[idx] = np.arange(idx.size) * folds // idx.size
    everything = estimate_transitions(s, a, s2, n_states=25, n_actions=4).P
    credit = 0.0
    for k in range(folds):
        train = labels != k
        test = (labels == k) & flags
        model = estimate_transitions(s[train], a[train], s2[train], n_states=25, n_actions=4)
        block = estimate_transitions(
            s[labels == k], a[labels == k], s2[labels == k], n_states=25, n_actions=4
        )
        pi = expert_policy(s[train & flags], a[train & flags], n_states=25, n_actions=4)
        counts = np.bincount(s[train & flags], minlength=25)
        weights = None if weighting is None else np.sqrt(counts)
        theta = solve(model.P, pi, **CANDS[0], state_weights=weights).theta
        planning = {"train": model.P, "held_out": block.P, "all": everything}[plan_on]
        sets = optimal_action_sets(planning, theta)
        for state, action in zip(s[test], a[test], strict=True):
            credit += sets[state, action] / sets[state].sum()
    assert sel.scores[0]["score"] == pytest.approx(credit / flags.sum(), rel=1e-12)
    assert sel.held_out == flags.sum() and sel.folds == folds and sel.plan_on == plan_on


def test_solve_from_tuples_solves_the_chosen_member_on_all_data() -> None:
    _, both, flags = _grid_demos(6, n=800)
    s, a, s2 = both.as_tuple()
    cands = [{**CANDS[0], "state_weights": "sqrt_visits"}, CANDS[2]]
    res, sel = solve_from_tuples(s, a, s2, flags, n_states=25, n_actions=4, candidates=cands)
    assert sel.settings == cands[0]  # the flat candidate cannot win
    model = estimate_transitions(s, a, s2, n_states=25, n_actions=4)
    pi = expert_policy(s[flags], a[flags], n_states=25, n_actions=4)
    weights = np.sqrt(np.bincount(s[flags], minlength=25))
    direct = solve(model.P, pi, **CANDS[0], state_weights=weights)
    np.testing.assert_array_equal(res.theta, direct.theta)
    np.testing.assert_allclose(sel.visit_counts[0], np.bincount(s[flags], minlength=25))


def test_a_flat_reward_scores_chance_and_loses() -> None:
    _, both, flags = _grid_demos(1)
    sel = select_settings(*both.as_tuple(), flags, n_states=25, n_actions=4, candidates=CANDS)
    flat = sel.scores[2]
    assert flat["score"] == pytest.approx(0.25, abs=1e-12)
    assert all(f == pytest.approx(0.25) for f in flat["fold_scores"])
    scores = np.array([r["score"] for r in sel.scores])
    folds = np.array([r["fold_scores"] for r in sel.scores])
    assert sel.settings == CANDS[choose(scores, folds)] and max(scores) > 0.5
    assert sel.rule == "one_se" and sel.settings != CANDS[2]
    assert sel.feature_set == "table" and sel.features is None


def test_deterministic_given_a_seed_and_the_seed_moves_the_folds() -> None:
    _, both, flags = _grid_demos(2, n=800)
    args = (*both.as_tuple(), flags)
    kw = dict(n_states=25, n_actions=4, candidates=CANDS[:2])
    first = select_settings(*args, **kw, seed=3)
    again = select_settings(*args, **kw, seed=3)
    other = select_settings(*args, **kw, seed=4)
    assert [r["fold_scores"] for r in first.scores] == [r["fold_scores"] for r in again.scores]
    assert [r["fold_scores"] for r in first.scores] != [r["fold_scores"] for r in other.scores]


def test_groups_pool_independent_mdps() -> None:
    # Two agents with identical data: the pooled score equals one agent's score.
    _, both, flags = _grid_demos(3, n=800)
    s, a, s2 = both.as_tuple()
    kw = dict(n_states=25, n_actions=4, candidates=CANDS[:2], seed=None)
    one = select_settings(s, a, s2, flags, **kw)
    twice = select_settings(
        np.r_[s, s], np.r_[a, a], np.r_[s2, s2], np.r_[flags, flags],
        groups=np.r_[np.zeros(s.size, int), np.ones(s.size, int)], **kw,
    )  # fmt: skip
    for x, y in zip(one.scores, twice.scores, strict=True):
        assert y["score"] == pytest.approx(x["score"], rel=1e-12)
    assert twice.held_out == 2 * one.held_out


def test_feature_sets_are_crossed_with_candidates() -> None:
    _, both, flags = _grid_demos(4, n=800)
    eye = np.eye(25)
    sel = select_settings(
        *both.as_tuple(), flags, n_states=25, n_actions=4, candidates=CANDS[:2],
        features={"table": None, "identity": eye},
    )  # fmt: skip
    assert [r["features"] for r in sel.scores] == ["table", "identity", "table", "identity"]
    # identity features are the table form: the same scores
    assert sel.scores[0]["score"] == pytest.approx(sel.scores[1]["score"], abs=1e-9)
    kw = sel.solve_kwargs()
    assert kw["features"] is None or kw["features"].shape == (25, 25)


def test_one_standard_error_rule() -> None:
    folds = np.array([[0.80, 0.84, 0.82], [0.83, 0.85, 0.84], [0.5, 0.5, 0.5]])
    scores = folds.mean(axis=1)  # 0.82, 0.84, 0.50; the best's SE is 0.01 / sqrt(3)
    assert choose(scores, folds, rule="best") == 1
    assert choose(scores, folds) == 1  # 0.82 < 0.84 - 0.0058
    wider = np.array([[0.80, 0.84, 0.82], [0.78, 0.90, 0.84], [0.5, 0.5, 0.5]])
    assert choose(wider.mean(axis=1), wider) == 0  # within 0.06 / sqrt(3) of the best
    assert choose(np.array([0.3, 0.3]), np.array([[0.3, 0.3], [0.3, 0.3]])) == 0
    with pytest.raises(ValidationError, match="rule"):
        choose(scores, folds, rule="vote")


def test_default_candidates_include_the_paper_program() -> None:
    assert any(
        c["slack_penalty"] == math.inf and c["margin_cap"] == math.inf for c in DEFAULT_CANDIDATES
    )
    assert len({tuple(sorted(c.items())) for c in DEFAULT_CANDIDATES}) == len(DEFAULT_CANDIDATES)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"folds": 1}, "folds"),
        ({"expert": np.ones(3, bool)}, "expert"),
        ({"candidates": [{"lam": 1.0, "colour": 2}]}, "unknown keys"),
        ({"candidates": []}, "empty"),
        ({"groups": np.zeros(3)}, "groups"),
        ({"plan_on": "future"}, "plan_on"),
        ({"rule": "vote"}, "rule"),
        ({"candidates": [{"lam": 1.0, "state_weights": "often"}]}, "state_weights"),
    ],
)
def test_bad_selection_inputs(kwargs, match: str) -> None:
    _, both, flags = _grid_demos(5, n=200)
    base = {"expert": flags, **kwargs}
    with pytest.raises(ValidationError, match=match):
        select_settings(*both.as_tuple(), n_states=25, n_actions=4, **base)


def test_a_fold_without_expert_tuples_is_an_error() -> None:
    s = np.array([0, 1, 0, 1])
    with pytest.raises(ValidationError, match="no expert tuple"):
        select_settings(
            s, s, s, np.array([True, False, False, False]), n_states=2, n_actions=2, folds=2
        )
