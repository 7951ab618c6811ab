"""Evaluate eq. 18's constraints and the family's objective at any reward vector ``theta``."""

from __future__ import annotations

import math

import numpy as np
import scipy.sparse.linalg as spla

from mairl.errors import ValidationError
from mairl.irl.problem import (
    build_problem,
    margin_utility,
    regularizer_value,
    validate_family,
    validate_features,
    validate_options,
    validate_state_weights,
)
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
    slack_penalty: float = math.inf,
    margin_cap: float = math.inf,
    features: object = None,
    state_weights: object = None,
) -> float:
    """The program's objective at ``theta``:
    ``-lam R(w) + sum_s min(m_s, margin_cap) - slack_penalty * max(0, -m_s)`` with
    ``m_s = min_{a != pi(s)} gap[s, a]`` (eq. 18's ``-lam R(theta) + sum_s m_s`` by default).

    With ``features`` ``(N, K)``, ``theta`` is the weight vector ``w`` ``(K,)`` and the
    reward is ``features @ w``; ``state_weights`` as in :func:`mairl.irl.solve`. Feasibility
    is not checked (see :func:`constraint_values`);
    with ``slack_penalty = inf`` violations are not charged.
    """
    reg, lam_f, _, _ = validate_options(regularizer=regularizer, lam=lam, eps=eps, theta_max=0.0)
    penalty, cap = validate_family(slack_penalty=slack_penalty, margin_cap=margin_cap)
    params = np.asarray(theta, dtype=np.float64)
    n = validate_transitions(P)[0].shape[0]
    phi = validate_features(features, n)
    if phi is not None:
        if params.shape != (phi.shape[1],):
            raise ValidationError(
                f"with features of shape {phi.shape}, theta must be the weights "
                f"({phi.shape[1]},); got shape {params.shape}"
            )
        reward = np.asarray(phi @ params, dtype=np.float64)
    else:
        reward = params
    gaps = constraint_values(P, policy, reward, eps=eps)
    weights = validate_state_weights(state_weights, build_problem(P, policy).policy)
    margins = np.full(gaps.shape[0], np.nan)
    known = ~np.all(np.isnan(gaps), axis=1)
    margins[known] = np.nanmin(gaps[known], axis=1)
    return float(
        -lam_f * regularizer_value(reg, params)
        + margin_utility(margins, slack_penalty=penalty, margin_cap=cap, state_weights=weights)
    )
