"""mairl.irl.solve_joint: eq. 17 with fixed weights."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.errors import ValidationError
from mairl.irl import REGULARIZERS, solve, solve_joint


@pytest.mark.parametrize("regularizer", REGULARIZERS)
def test_one_component_equals_the_single_form(regularizer: str, planted) -> None:
    for seed in range(10):
        case = planted(600 + seed, partial=seed % 2 == 0)
        kw = dict(regularizer=regularizer, lam=case.lam, eps=case.eps)
        single = solve(case.P, case.expert, **kw)
        joint = solve_joint(case.P, case.expert, n_components=1, **kw)
        assert joint.objective == pytest.approx(single.objective, rel=1e-7, abs=1e-9)
        np.testing.assert_allclose(joint.components[0], joint.theta, atol=1e-9)
        np.testing.assert_allclose(joint.weights, [1.0])


@pytest.mark.parametrize("regularizer", REGULARIZERS)
def test_weighted_components_combine_and_respect_bounds(regularizer: str, planted) -> None:
    rng = np.random.default_rng(3)
    for seed in range(8):
        case = planted(700 + seed)
        m = int(rng.integers(2, 5))
        weights = rng.dirichlet(np.ones(m))
        kw = dict(regularizer=regularizer, lam=case.lam, eps=case.eps, theta_max=0.7)
        joint = solve_joint(case.P, case.expert, weights=weights, **kw)
        assert joint.components.shape == (m, case.P.shape[1])
        np.testing.assert_allclose(weights @ joint.components, joint.theta, atol=1e-8)
        assert np.all(np.abs(joint.components) <= 0.7 + 1e-9)
        # With simplex weights the set of reachable combined rewards is the same box,
        # so the optimum equals the single-agent one.
        single = solve(case.P, case.expert, **kw)
        assert joint.objective == pytest.approx(single.objective, rel=1e-7, abs=1e-9)
        # And an independent dense formulation of eq. 17 agrees.
        ref = solve_joint(case.P, case.expert, weights=weights, solver="cvxpy", **kw)
        assert joint.objective == pytest.approx(ref.objective, rel=1e-6, abs=1e-9)


def test_equal_weights_by_default(planted) -> None:
    case = planted(9)
    joint = solve_joint(case.P, case.expert, n_components=4, lam=0.1)
    np.testing.assert_allclose(joint.weights, np.full(4, 0.25))
    np.testing.assert_allclose(joint.components.mean(axis=0), joint.theta, atol=1e-8)


@pytest.mark.parametrize(
    ("weights", "n_components", "match"),
    [
        (None, None, "n_components"),
        (None, 0, "n_components"),
        ([0.5, 0.6], None, "simplex"),
        ([1.5, -0.5], None, "simplex"),
        ([[0.5, 0.5]], None, r"shape \(M,\)"),
        ([], None, r"shape \(M,\)"),
        ([0.5, np.nan], None, "finite"),
        ([0.5, 0.5], 3, "n_components"),
    ],
)
def test_bad_weights(weights, n_components, match: str, planted) -> None:
    case = planted(9)
    with pytest.raises((ValidationError, TypeError), match=match):
        solve_joint(case.P, case.expert, weights=weights, n_components=n_components)
