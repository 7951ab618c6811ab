"""The eq. 18 family (soft, free, capped; table or feature rewards) against an independent
dense cvxpy formulation, and the properties each member must have."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from mairl.errors import ValidationError
from mairl.irl import REGULARIZERS, objective_value, solve, solve_joint
from mairl.irl.highs_backend import build_program
from mairl.irl.problem import build_problem

INF = math.inf
# (slack_penalty, margin_cap): soft, free, capped + hard, capped + free, capped + soft.
MEMBERS = [(2.0, INF), (0.0, INF), (INF, 0.05), (0.0, 0.05), (0.5, 0.2)]


def _features(case, seed: int) -> np.ndarray:
    n = case.P.shape[1]
    rng = np.random.default_rng(seed)
    return rng.normal(size=(n, max(1, n // 2)))


def _close(ours: float, ref: float) -> bool:
    return abs(ours - ref) <= 1e-6 * max(abs(ref), 1e-3)


def _weights(case, seed: int) -> np.ndarray:
    """Visit-count-like state weights, some zero."""
    rng = np.random.default_rng(seed)
    return rng.integers(0, 6, size=case.P.shape[1]).astype(float) + (rng.random() < 0.5)


@pytest.mark.parametrize(("slack_penalty", "margin_cap"), MEMBERS)
@pytest.mark.parametrize("regularizer", REGULARIZERS)
def test_member_matches_independent_dense_solver(
    slack_penalty: float, margin_cap: float, regularizer: str, planted
) -> None:
    nontrivial = 0
    for seed in range(8):
        case = planted(1000 + seed, partial=seed % 3 == 0)
        kw = dict(
            regularizer=regularizer,
            lam=case.lam,
            eps=case.eps,
            slack_penalty=slack_penalty,
            margin_cap=margin_cap,
            features=None if seed % 2 == 0 else _features(case, seed),
            state_weights=None if seed % 4 < 2 else _weights(case, seed),
        )
        ours = solve(case.P, case.expert, **kw)
        ref = solve(case.P, case.expert, **kw, solver="cvxpy")
        assert _close(ours.objective, ref.objective), (seed, ours.objective, ref.objective)
        assert ours.objective == pytest.approx(ours.solver_objective, rel=1e-7, abs=1e-9)
        nontrivial += abs(ours.objective) > 1e-3
    assert nontrivial >= 5


def test_state_weights_scale_the_states_terms(planted) -> None:
    # Weights normalise to mean 1 over the constrained states: scaling them changes nothing,
    # equal weights are the unweighted program, and a zero weight drops a state's term.
    for seed in range(6):
        case = planted(1050 + seed, partial=seed % 2 == 0)
        kw = dict(lam=case.lam, eps=case.eps, slack_penalty=0.5, margin_cap=0.2)
        w = _weights(case, seed)
        a = solve(case.P, case.expert, **kw, state_weights=w)
        b = solve(case.P, case.expert, **kw, state_weights=7.0 * w)
        assert a.objective == pytest.approx(b.objective, rel=1e-9, abs=1e-10)
        plain = solve(case.P, case.expert, **kw)
        ones = solve(case.P, case.expert, **kw, state_weights=np.ones(case.P.shape[1]))
        assert ones.objective == pytest.approx(plain.objective, rel=1e-9, abs=1e-10)
        known = case.expert >= 0
        np.testing.assert_allclose(a.state_weights[known].mean(), 1.0)
        assert np.all(a.state_weights[~known] == 0.0) and a.settings["weighted"]
        direct = objective_value(case.P, case.expert, a.theta, **kw, state_weights=w)
        assert a.objective == pytest.approx(direct, rel=1e-9, abs=1e-9)


@pytest.mark.parametrize(("slack_penalty", "margin_cap"), MEMBERS)
def test_clarabel_solves_the_same_members(slack_penalty: float, margin_cap: float, planted) -> None:
    for seed in range(6):
        case = planted(1100 + seed)
        kw = dict(lam=case.lam, eps=case.eps, slack_penalty=slack_penalty, margin_cap=margin_cap)
        for features in (None, _features(case, seed)):
            highs = solve(case.P, case.expert, **kw, features=features)
            clar = solve(case.P, case.expert, **kw, features=features, solver="clarabel")
            assert clar.objective == pytest.approx(highs.objective, rel=1e-6, abs=1e-7)


def test_paper_member_is_the_default_and_unchanged(planted) -> None:
    for seed in range(10):
        case = planted(1200 + seed, partial=seed % 2 == 0)
        for reg in REGULARIZERS:
            kw = dict(regularizer=reg, lam=case.lam, eps=case.eps)
            default = solve(case.P, case.expert, **kw)
            explicit = solve(
                case.P, case.expert, **kw, slack_penalty=INF, margin_cap=INF, features=None
            )
            np.testing.assert_array_equal(default.theta, explicit.theta)
            assert default.objective == explicit.objective
            assert default.settings["slack_penalty"] == INF and default.feature_weights is None
            # Hard constraints: every margin non-negative, the objective their plain sum.
            assert np.nanmin(default.margins, initial=0.0) >= -1e-7
            direct = objective_value(case.P, case.expert, default.theta, **kw)
            assert default.objective == pytest.approx(direct, rel=1e-9, abs=1e-9)


def test_paper_program_has_the_papers_shape(planted) -> None:
    case = planted(3)
    problem = build_problem(case.P, case.expert)
    n, n_d, n_alt = problem.n_states, problem.constrained.size, problem.n_actions - 1
    prog = build_program(problem, regularizer="l1", lam=0.1, eps=0.01, theta_max=1.0)
    lay = prog.layout
    assert lay.n_cols == 2 * n + n + n_d and prog.matrix.shape[0] == n + n_d * n_alt
    t = slice(lay.t_start, lay.t_start + n_d)
    assert np.all(prog.lower[t] == 0.0) and np.all(np.isinf(prog.upper[t]))


@pytest.mark.parametrize(("slack_penalty", "margin_cap"), [(INF, INF), *MEMBERS])
@pytest.mark.parametrize("regularizer", ["l1", "l2"])
def test_identity_features_equal_the_table_form(
    slack_penalty: float, margin_cap: float, regularizer: str, planted
) -> None:
    for seed in range(6):
        case = planted(1300 + seed, partial=seed % 2 == 1)
        kw = dict(
            regularizer=regularizer,
            lam=case.lam,
            eps=case.eps,
            slack_penalty=slack_penalty,
            margin_cap=margin_cap,
        )
        table = solve(case.P, case.expert, **kw)
        eye = np.eye(case.P.shape[1])
        for phi in (eye, sp.csr_matrix(eye)):
            feat = solve(case.P, case.expert, **kw, features=phi)
            assert feat.objective == pytest.approx(table.objective, rel=1e-9, abs=1e-10)
            np.testing.assert_allclose(feat.theta, feat.feature_weights, atol=0)
            np.testing.assert_allclose(feat.theta, table.theta, atol=1e-7)


def test_objective_orders_the_members(planted) -> None:
    # Hard <= any soft penalty <= a smaller penalty <= free; a cap can only lower it.
    for seed in range(15):
        case = planted(1400 + seed, partial=seed % 3 == 0)
        kw = dict(lam=case.lam, eps=case.eps)
        objs = [solve(case.P, case.expert, **kw, slack_penalty=c).objective for c in (INF, 5, 1, 0)]
        assert all(a <= b + 1e-8 for a, b in itertools.pairwise(objs)), objs
        for c in (INF, 1.0, 0.0):
            caps = [
                solve(case.P, case.expert, **kw, slack_penalty=c, margin_cap=m).objective
                for m in (0.01, 0.1, INF)
            ]
            assert all(a <= b + 1e-8 for a, b in itertools.pairwise(caps)), caps


@pytest.mark.parametrize(("slack_penalty", "margin_cap"), [(1.0, INF), (0.0, INF), (0.0, 0.1)])
def test_soft_optimum_beats_every_reward_in_the_box(
    slack_penalty: float, margin_cap: float, planted
) -> None:
    # Without hard constraints every theta in the box is feasible, so none may beat the optimum.
    rng = np.random.default_rng(5)
    for seed in range(10):
        case = planted(1500 + seed, partial=seed % 2 == 0)
        kw = dict(lam=case.lam, eps=case.eps, slack_penalty=slack_penalty, margin_cap=margin_cap)
        best = solve(case.P, case.expert, **kw).objective
        n = case.P.shape[1]
        trials = [case.reward / np.abs(case.reward).max(), *rng.uniform(-1, 1, size=(20, n))]
        for theta in trials:
            assert objective_value(case.P, case.expert, theta, **kw) <= best + 1e-8


@settings(max_examples=20, deadline=None)
@given(seed=st.integers(0, 5000), scale=st.floats(0.2, 5.0))
def test_capped_member_scales_with_cap_and_bound(seed: int, scale: float, planted) -> None:
    # obj(alpha theta; alpha cap) = alpha obj(theta; cap): scaling cap and bound together
    # scales the optimum (the regulariser is linear in theta for L1).
    case = planted(seed)
    kw = dict(lam=case.lam, eps=case.eps, slack_penalty=0.5)
    base = solve(case.P, case.expert, **kw, margin_cap=0.1, theta_max=1.0).objective
    scaled = solve(case.P, case.expert, **kw, margin_cap=0.1 * scale, theta_max=scale).objective
    assert scaled == pytest.approx(scale * base, rel=1e-6, abs=1e-8)


def test_reported_objective_is_the_members_objective(planted) -> None:
    for seed in range(10):
        case = planted(1600 + seed, partial=True)
        phi = _features(case, seed)
        for pen, cap in MEMBERS:
            kw = dict(lam=case.lam, eps=case.eps, slack_penalty=pen, margin_cap=cap)
            for features in (None, phi):
                res = solve(case.P, case.expert, **kw, features=features)
                params = res.theta if features is None else res.feature_weights
                direct = objective_value(case.P, case.expert, params, **kw, features=features)
                assert res.objective == pytest.approx(direct, rel=1e-9, abs=1e-9)
                if features is not None:
                    np.testing.assert_allclose(res.theta, phi @ res.feature_weights, atol=1e-12)
                    assert np.all(np.abs(res.feature_weights) <= 1.0 + 1e-9)
                m = res.margins[~np.isnan(res.margins)]
                if math.isinf(pen):
                    assert np.all(m >= -1e-7)
                assert res.settings == {
                    "regularizer": "l1",
                    "lam": case.lam,
                    "eps": case.eps,
                    "theta_max": 1.0,
                    "slack_penalty": pen,
                    "margin_cap": cap,
                    "n_features": None if features is None else phi.shape[1],
                    "weighted": False,
                    "known_signs": False,
                }


@pytest.mark.parametrize(("slack_penalty", "margin_cap"), [(INF, INF), *MEMBERS])
def test_joint_form_takes_the_same_options(
    slack_penalty: float, margin_cap: float, planted
) -> None:
    rng = np.random.default_rng(11)
    for seed in range(5):
        case = planted(1700 + seed, partial=seed % 2 == 0)
        weights = rng.dirichlet(np.ones(3))
        phi = _features(case, seed)
        kw = dict(lam=case.lam, eps=case.eps, slack_penalty=slack_penalty, margin_cap=margin_cap)
        for features in (None, phi):
            joint = solve_joint(case.P, case.expert, weights=weights, **kw, features=features)
            ref = solve_joint(
                case.P, case.expert, weights=weights, **kw, features=features, solver="cvxpy"
            )
            single = solve(case.P, case.expert, **kw, features=features)
            assert _close(joint.objective, ref.objective)
            # Simplex weights reach the same box of combined parameters as one component.
            assert joint.objective == pytest.approx(single.objective, rel=1e-7, abs=1e-9)
            np.testing.assert_allclose(weights @ joint.components, joint.theta, atol=1e-8)
            if features is None:
                assert joint.component_weights is None
            else:
                assert joint.component_weights.shape == (3, phi.shape[1])
                np.testing.assert_allclose(joint.components, joint.component_weights @ phi.T)
                assert np.all(np.abs(joint.component_weights) <= 1.0 + 1e-9)


@pytest.mark.parametrize(
    ("kwargs", "error", "match"),
    [
        ({"slack_penalty": -1.0}, ValidationError, "slack_penalty"),
        ({"slack_penalty": math.nan}, ValidationError, "slack_penalty"),
        ({"slack_penalty": True}, TypeError, "slack_penalty"),
        ({"slack_penalty": "hard"}, TypeError, "slack_penalty"),
        ({"margin_cap": 0.0}, ValidationError, "margin_cap"),
        ({"margin_cap": -0.5}, ValidationError, "margin_cap"),
        ({"features": np.ones(5)}, ValidationError, "features"),
        ({"features": np.ones((4, 2))}, ValidationError, r"features must have shape \(5, K\)"),
        ({"features": np.ones((5, 0))}, ValidationError, "K >= 1"),
        ({"features": np.full((5, 2), np.nan)}, ValidationError, "finite"),
        ({"state_weights": np.ones(4)}, ValidationError, r"state_weights must have shape \(5,\)"),
        ({"state_weights": -np.ones(5)}, ValidationError, ">= 0"),
        ({"state_weights": np.zeros(5)}, ValidationError, "positive"),
    ],
)
def test_bad_family_options(kwargs, error, match: str) -> None:
    P = np.full((2, 5, 5), 0.2)
    with pytest.raises(error, match=match):
        solve(P, np.zeros(5, dtype=int), **kwargs)
