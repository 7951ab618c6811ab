"""Known-sign feature weights (``known_signs=True``: ``w >= 0``, ``sum w = 1``) against the
independent dense cvxpy formulation, and the properties the member must have."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mairl.errors import ValidationError
from mairl.irl import objective_value, solve, solve_joint

INF = math.inf
# (slack_penalty, margin_cap): the members for which every simplex point is feasible.
OPEN_MEMBERS = [(0.0, INF), (0.0, 0.05), (1.0, INF), (0.5, 0.2)]


def _cost_features(case, seed: int) -> np.ndarray:
    """Nonnegative "costs" with the sign built in: minus counts, as the traffic features."""
    rng = np.random.default_rng(seed)
    n = case.P.shape[1]
    return -rng.integers(0, 3, size=(n, int(rng.integers(2, 5)))).astype(float)


def _close(ours: float, ref: float) -> bool:
    return abs(ours - ref) <= 1e-6 * max(abs(ref), 1e-3)


@pytest.mark.parametrize(("slack_penalty", "margin_cap"), OPEN_MEMBERS)
@pytest.mark.parametrize("regularizer", ["l1", "l2", "linf"])
def test_known_signs_match_the_dense_solver(
    slack_penalty: float, margin_cap: float, regularizer: str, planted
) -> None:
    moved = 0
    for seed in range(8):
        case = planted(2000 + seed, partial=seed % 3 == 0)
        phi = _cost_features(case, seed)
        kw = dict(regularizer=regularizer, lam=case.lam, eps=case.eps,
                  slack_penalty=slack_penalty, margin_cap=margin_cap, features=phi,
                  known_signs=True)  # fmt: skip
        ours = solve(case.P, case.expert, **kw)
        ref = solve(case.P, case.expert, **kw, solver="cvxpy")
        assert _close(ours.objective, ref.objective), (seed, ours.objective, ref.objective)
        w = ours.feature_weights
        assert np.all(w >= -1e-9) and w.sum() == pytest.approx(1.0, abs=1e-9)
        np.testing.assert_allclose(ours.theta, phi @ w, atol=1e-12)
        assert ours.known_signs and ours.settings["known_signs"]
        free = solve(case.P, case.expert, **{**kw, "known_signs": False})
        moved += not np.allclose(free.feature_weights, w, atol=1e-6)
    assert moved >= 4  # the member is not the unconstrained program in disguise


@pytest.mark.parametrize(("slack_penalty", "margin_cap"), OPEN_MEMBERS)
def test_known_signs_optimum_beats_every_simplex_point(
    slack_penalty: float, margin_cap: float, planted
) -> None:
    rng = np.random.default_rng(7)
    for seed in range(8):
        case = planted(2100 + seed, partial=seed % 2 == 0)
        phi = _cost_features(case, seed)
        kw = dict(lam=case.lam, eps=case.eps, slack_penalty=slack_penalty, margin_cap=margin_cap)
        best = solve(case.P, case.expert, **kw, features=phi, known_signs=True).objective
        k = phi.shape[1]
        for w in [*np.eye(k), *rng.dirichlet(np.ones(k), size=20)]:
            assert objective_value(case.P, case.expert, w, **kw, features=phi) <= best + 1e-8


def test_known_signs_return_a_direction_where_zero_would_win() -> None:
    # Two states, two actions; action 0 stays, action 1 swaps. The expert stays in both
    # states, which no reward explains with positive margins in both (staying in the
    # worse state is a mistake under any non-constant reward). Free margins then give
    # theta = 0; with known signs the program must pick a corner of the simplex, here
    # the cost of state 1 alone ("being in state 1 is bad": the expert's stay in
    # state 0 is right, its stay in state 1 wrong).
    stay = np.eye(2)
    swap = np.array([[0.0, 1.0], [1.0, 0.0]])
    P = np.stack([stay, swap])
    expert = np.array([0, 0])
    phi = -np.array([[0.0, 1.0], [1.0, 0.0]])  # column 0: cost of state 1, column 1: state 0
    kw = dict(lam=0.0, eps=0.1, slack_penalty=0.0, features=phi)
    free = solve(P, expert, **kw)
    assert np.allclose(free.theta, 0.0) and free.objective == pytest.approx(0.0, abs=1e-9)
    signed = solve(P, expert, **kw, known_signs=True)
    assert signed.feature_weights.sum() == pytest.approx(1.0)
    assert not np.allclose(signed.theta, 0.0)
    ref = solve(P, expert, **kw, known_signs=True, solver="cvxpy")
    assert signed.objective == pytest.approx(ref.objective, abs=1e-7)


def test_joint_form_takes_known_signs(planted) -> None:
    rng = np.random.default_rng(3)
    for seed in range(4):
        case = planted(2200 + seed, partial=seed % 2 == 0)
        phi = _cost_features(case, seed)
        weights = rng.dirichlet(np.ones(3))
        kw = dict(lam=case.lam, eps=case.eps, slack_penalty=0.0, margin_cap=0.1, features=phi,
                  known_signs=True)  # fmt: skip
        joint = solve_joint(case.P, case.expert, weights=weights, **kw)
        ref = solve_joint(case.P, case.expert, weights=weights, **kw, solver="cvxpy")
        single = solve(case.P, case.expert, **kw)
        assert _close(joint.objective, ref.objective)
        assert joint.objective == pytest.approx(single.objective, rel=1e-7, abs=1e-9)
        combined = weights @ joint.component_weights
        assert np.all(combined >= -1e-9) and combined.sum() == pytest.approx(1.0)


def test_clarabel_and_generation_solve_the_same_member(planted) -> None:
    for seed in range(4):
        case = planted(2300 + seed)
        phi = _cost_features(case, seed)
        kw = dict(lam=case.lam, eps=case.eps, slack_penalty=0.0, margin_cap=0.05, features=phi,
                  known_signs=True)  # fmt: skip
        base = solve(case.P, case.expert, **kw)
        for other in (dict(solver="clarabel"), dict(method="generate")):
            res = solve(case.P, case.expert, **kw, **other)
            assert res.objective == pytest.approx(base.objective, rel=1e-6, abs=1e-7), other


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [({"known_signs": "yes"}, "known_signs must be True or False; got 'yes'"),
     ({"known_signs": True, "theta_max": 0.2}, "theta_max=0.2 forbids: need theta_max >= 1/3")],
)  # fmt: skip
def test_bad_known_signs(kwargs, match: str, planted) -> None:
    case = planted(2400)
    phi = -np.ones((case.P.shape[1], 3))
    with pytest.raises(ValidationError, match=match):
        solve(case.P, case.expert, features=phi, slack_penalty=0.0, **kwargs)
