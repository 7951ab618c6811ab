"""Bad input to mairl.irl.solve is a clear error naming the bad value."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.errors import ValidationError
from mairl.irl import constraint_values, solve
from mairl.mdp import random_mdp


@pytest.fixture
def mdp() -> tuple[np.ndarray, np.ndarray]:
    P, _ = random_mdp(5, 3, seed=0)
    return P, np.array([0, 1, 2, 0, 1])


def test_wrong_transition_shape(mdp) -> None:
    P, pol = mdp
    with pytest.raises(ValidationError, match=r"shape \(A, N, N\).*\(3, 5, 4\)"):
        solve(P[:, :, :4], pol)


def test_rows_not_summing_to_one(mdp) -> None:
    P, pol = mdp
    bad = P.copy()
    bad[1, 2, 0] += 0.1
    with pytest.raises(ValidationError, match=r"P\[1\] row 2 sums to"):
        solve(bad, pol)


def test_nan_in_transitions(mdp) -> None:
    P, pol = mdp
    bad = P.copy()
    bad[0, 3, 1] = np.nan
    with pytest.raises(ValidationError, match="not finite"):
        solve(bad, pol)


def test_single_action_is_rejected() -> None:
    P, _ = random_mdp(4, 1, seed=0)
    with pytest.raises(ValidationError, match="at least 2 actions"):
        solve(P, np.zeros(4, dtype=int))


@pytest.mark.parametrize(
    ("policy", "match"),
    [
        ([0, 1, 3, 0, 1], r"policy\[2\] = 3 is out of range"),
        ([0, 1, -2, 0, 1], r"policy\[2\] = -2 is out of range"),
        ([0, 1, 2, 0], r"shape \(5,\)"),
        ([0, 1, 0.5, 0, 1], r"policy\[2\] = 0.5 is not an integer"),
        ([0, 1, np.nan, 0, 1], r"policy\[2\] = nan"),
    ],
)
def test_bad_policy(mdp, policy, match: str) -> None:
    P, _ = mdp
    with pytest.raises(ValidationError, match=match):
        solve(P, np.asarray(policy))


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"eps": 0.0}, r"eps must lie in the open interval \(0, 1\); got 0.0"),
        ({"eps": 1.0}, "eps must lie"),
        ({"eps": -0.5}, "eps must lie"),
        ({"eps": float("nan")}, "eps must be finite"),
        ({"lam": -1.0}, "lam must be >= 0; got -1.0"),
        ({"lam": float("inf")}, "lam must be finite"),
        ({"theta_max": -0.1}, "theta_max must be >= 0; got -0.1"),
        ({"regularizer": "l3"}, "regularizer must be one of l1, l2, linf, l1\\+linf; got 'l3'"),
        ({"solver": "gurobi"}, "solver must be one of"),
        ({"solver": "clarabel", "options": {"no_such": 1}}, "Clarabel has no setting"),
        ({"options": {"no_such_option": 1}}, "HiGHS rejected option 'no_such_option'"),
    ],
)
def test_bad_options(mdp, kwargs, match: str) -> None:
    P, pol = mdp
    with pytest.raises(ValidationError, match=match):
        solve(P, pol, **kwargs)


@pytest.mark.parametrize("kwargs", [{"eps": "0.1"}, {"lam": None}, {"theta_max": True}])
def test_non_numeric_options_are_type_errors(mdp, kwargs) -> None:
    P, pol = mdp
    with pytest.raises(TypeError, match="must be a real number"):
        solve(P, pol, **kwargs)


def test_theta_max_zero_forces_zero_reward(mdp) -> None:
    P, pol = mdp
    res = solve(P, pol, theta_max=0.0)
    np.testing.assert_allclose(res.theta, 0.0, atol=1e-12)
    assert res.objective == pytest.approx(0.0, abs=1e-12)


def test_bad_theta_in_constraint_values(mdp) -> None:
    P, pol = mdp
    with pytest.raises(ValidationError, match=r"theta must have shape \(5,\); got shape \(4,\)"):
        constraint_values(P, pol, np.zeros(4))
    with pytest.raises(ValidationError, match=r"theta\[1\] is not finite"):
        constraint_values(P, pol, np.array([0.0, np.inf, 0, 0, 0]))
