"""An independent, dense formulation of eq. 17/18 and its family in cvxpy (solved by Clarabel).

Written straight from the equations' text: it forms ``G^{-1}`` explicitly, keeps the
``min`` as a cvxpy atom, states every hard constraint ``(P_pi(s) - P_a(s)) G^{-1} theta >= 0``
and writes the soft and capped members with the ``pos`` and ``minimum`` atoms (no slack
variables, no margin variables). It shares nothing with the sparse HiGHS path except
input validation, so the tests use it to cross-check optimal objective values.
``O(N^3)`` time and ``O(N^2)`` memory: for small problems only.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from mairl.errors import SolverError

TIGHT_CLARABEL = {"tol_gap_abs": 1e-10, "tol_gap_rel": 1e-10, "tol_feas": 1e-10}


@dataclass(frozen=True)
class ReferenceSolution:
    """``theta`` ``(N,)``; ``params`` ``(K,)`` (``theta`` itself without features); ``v``
    ``(N,)``; ``components`` ``(M, K)`` parameters of the joint form or ``None``."""

    theta: np.ndarray
    v: np.ndarray
    components: np.ndarray | None
    objective: float
    status: str
    iterations: int
    params: np.ndarray | None = None


def solve_reference(
    P: object,
    policy: np.ndarray,
    *,
    regularizer: str,
    lam: float,
    eps: float,
    theta_max: float,
    weights: np.ndarray | None = None,
    slack_penalty: float = math.inf,
    margin_cap: float = math.inf,
    features: np.ndarray | None = None,
    state_weights: np.ndarray | None = None,
    known_signs: bool = False,
    options: Mapping[str, object] | None = None,
) -> ReferenceSolution:
    """Solve eq. 18 (or eq. 17 when ``weights`` is given) densely; inputs already validated.

    ``P`` is a dense ``(A, N, N)`` array or a sequence of sparse ``(N, N)`` matrices and
    ``policy`` an ``(N,)`` int array with ``-1`` for unknown states; ``features`` a dense
    ``(N, K)`` array or ``None``; ``state_weights`` ``(N,)`` (normalised) or ``None``. The
    objective is ``sum_s c_s [min(m_s, margin_cap) - slack_penalty * pos(-m_s)] - lam * R(w)``,
    with the hard constraints ``gaps >= 0`` instead of the penalty when ``slack_penalty``
    is infinite; ``known_signs`` adds ``w >= 0, sum(w) = 1``.
    """
    try:
        import cvxpy as cp
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            "the cvxpy reference solver needs cvxpy and clarabel: pip install 'mairl[test]'"
        ) from exc

    if isinstance(P, np.ndarray):
        dense = np.asarray(P, dtype=np.float64)
    else:
        dense = np.stack([np.asarray(m.toarray(), dtype=np.float64) for m in P])  # type: ignore[attr-defined]
    n_actions, n = dense.shape[0], dense.shape[1]
    p_pi = np.empty((n, n))
    for s in range(n):
        p_pi[s] = dense[policy[s], s] if policy[s] >= 0 else dense[:, s].mean(axis=0)
    g_inv = np.linalg.inv(np.eye(n) - (1.0 - eps) * p_pi)
    phi = np.eye(n) if features is None else np.asarray(features, dtype=np.float64)
    k = phi.shape[1]

    if weights is None:
        w = cp.Variable(k)
        components = None
        bounds = [cp.abs(w) <= theta_max]
    else:
        components = cp.Variable((weights.size, k))
        w = weights @ components
        bounds = [cp.abs(components) <= theta_max]
    theta = phi @ w

    hard = math.isinf(slack_penalty)
    constraints = list(bounds)
    if known_signs:
        constraints += [w >= 0, cp.sum(w) == 1]
    terms = []
    for s in range(n):
        if policy[s] < 0:
            continue
        others = [a for a in range(n_actions) if a != policy[s]]
        rows = np.stack([(p_pi[s] - dense[a, s]) @ g_inv for a in others])
        gaps = rows @ theta
        smallest = cp.min(gaps)
        term = cp.minimum(smallest, margin_cap) if math.isfinite(margin_cap) else smallest
        if hard:
            constraints.append(gaps >= 0)
        elif slack_penalty > 0:
            term = term - slack_penalty * cp.pos(-smallest)
        terms.append(term if state_weights is None else float(state_weights[s]) * term)
    penalty = {
        "l1": lambda: cp.norm1(w),
        "l2": lambda: cp.sum_squares(w),
        "linf": lambda: cp.norm_inf(w),
        "l1+linf": lambda: cp.norm1(w) + cp.norm_inf(w),
    }[regularizer]()
    gain = cp.sum(cp.hstack(terms)) if terms else 0.0
    problem = cp.Problem(cp.Maximize(gain - lam * penalty), constraints)
    kwargs = {"solver": cp.CLARABEL, **TIGHT_CLARABEL, **dict(options or {})}
    try:
        problem.solve(**kwargs)
    except cp.SolverError as exc:
        raise SolverError(f"cvxpy/Clarabel failed: {exc}", status="solver error") from exc
    if problem.status != cp.OPTIMAL:
        raise SolverError(
            f"cvxpy/Clarabel did not reach an optimal solution: status {problem.status!r}",
            status=str(problem.status),
        )
    params = np.asarray(w.value, dtype=np.float64).reshape(k)
    theta_value = phi @ params
    comps = None if components is None else np.asarray(components.value, dtype=np.float64)
    iterations = int(getattr(problem.solver_stats, "num_iters", 0) or 0)
    return ReferenceSolution(
        theta_value,
        g_inv @ theta_value,
        comps,
        float(problem.value),
        "optimal",
        iterations,
        params,
    )
