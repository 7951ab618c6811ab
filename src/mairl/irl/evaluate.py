"""Evaluate eq. 18's constraints and objective at any reward vector ``theta``."""

from __future__ import annotations

import numpy as np
import scipy.sparse.linalg as spla

from mairl.errors import ValidationError
from mairl.irl.problem import build_problem, regularizer_value, validate_options
from mairl.mdp.model import expected_next, validate_transitions


def _theta_array(theta: object, n: int) -> np.ndarray:
    arr = np.asarray(theta, dtype=np.float64)
    if arr.shape != (n,):
        raise ValidationError(f"theta must have shape ({n},); got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValidationError(f"theta[{int(np.flatnonzero(~np.isfinite(arr))[0])}] is not finite")
    return arr


def constraint_values(P: object, policy: object, theta: object, *, eps: float = 0.01) -> np.ndarray:
    """``(N, A)`` array of ``(P_pi(s) - P_a(s)) G^{-1} theta``.

    Entry ``[s, a]`` is how much better the expert's action is than ``a`` in ``s`` under
    the value ``v = G^{-1} theta``; NaN where ``a == pi(s)`` and on rows with
    ``policy[s] == -1``. ``theta`` satisfies eq. 18's constraints iff no entry is negative.
    Uses a sparse LU solve of ``G``, never an inverse.
    """
    validate_options(regularizer="l1", lam=0.0, eps=eps, theta_max=0.0)
    problem = build_problem(P, policy)
    theta_arr = _theta_array(theta, problem.n_states)
    g = problem.conditioning_matrix(float(eps)).tocsc()
    v = np.atleast_1d(spla.spsolve(g, theta_arr)).astype(np.float64)
    by_action = expected_next(validate_transitions(P), v)  # (N, A): P_a(s) v
    expert = problem.p_pi @ v
    out = expert[:, None] - by_action
    known = problem.policy >= 0
    out[~known] = np.nan
    out[np.flatnonzero(known), problem.policy[known]] = np.nan
    return out


def objective_value(
    P: object,
    policy: object,
    theta: object,
    *,
    regularizer: str = "l1",
    lam: float = 1.0,
    eps: float = 0.01,
) -> float:
    """Eq. 18's objective at ``theta``: ``-lam R(theta) + sum_s min_{a != pi(s)} gap[s, a]``.

    Feasibility is not checked (see :func:`constraint_values`).
    """
    reg, lam_f, _, _ = validate_options(regularizer=regularizer, lam=lam, eps=eps, theta_max=0.0)
    gaps = constraint_values(P, policy, theta, eps=eps)
    known = ~np.all(np.isnan(gaps), axis=1)
    margins = np.nanmin(gaps[known], axis=1) if known.any() else np.zeros(0)
    return float(
        -lam_f * regularizer_value(reg, np.asarray(theta, dtype=np.float64)) + margins.sum()
    )
