"""Planning: the optimal policy of a state reward under a tabular model.

Used wherever a learned reward is turned into behaviour (Figure 3's match, the learner's
planned start, the IRL benchmark) and by tests; dense ``(A, N, N)`` and sparse (``A``
CSR matrices) models.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mairl.errors import ValidationError

# Two actions whose Q-values differ by less than TIE_RTOL * (1 + |Q|) count as tied.
TIE_RTOL = 1e-10


def _stacked_solver(P: Any, r: np.ndarray, gamma: float) -> tuple[Any, int, int, Any]:
    """``(stacked rows (A * N, N), A, N, values(picked rows) -> v)`` for dense or sparse ``P``."""
    if isinstance(P, np.ndarray):
        n_actions, n = P.shape[0], P.shape[1]
        stacked: Any = P.reshape(n_actions * n, n)  # row a * N + s
        eye = np.eye(n)

        def values(picked: np.ndarray) -> np.ndarray:
            return np.linalg.solve(eye - gamma * stacked[picked], r)

        return stacked, n_actions, n, values
    import scipy.sparse as sp
    from scipy.sparse.linalg import spsolve

    n_actions, n = len(P), P[0].shape[0]
    stacked = sp.vstack([sp.csr_matrix(m) for m in P]).tocsr()
    sparse_eye = sp.identity(n, format="csc")

    def sparse_values(picked: np.ndarray) -> np.ndarray:
        return spsolve((sparse_eye - gamma * stacked[picked]).tocsc(), r)

    return stacked, n_actions, n, sparse_values


def _policy_iteration(
    P: Any,
    theta: np.ndarray,
    *,
    gamma: float,
    max_iter: int,
    start: np.ndarray | None,
    allowed: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray, bool]:
    """``(policy (N,), Q (N, A) of that policy, converged)``; with ``allowed`` ``(N, A)``
    the policy picks only allowed actions (Q of the others is ``-inf``)."""
    r = np.asarray(theta, dtype=np.float64)
    stacked, n_actions, n, values = _stacked_solver(P, r, gamma)
    rows = np.arange(n)
    policy = np.zeros(n, dtype=np.int64) if start is None else start.copy()
    q = np.zeros((n, n_actions))
    for _ in range(max_iter):
        v = values(policy * n + rows)
        q = r[:, None] + gamma * (stacked @ v).reshape(n_actions, n).T
        if allowed is not None:
            q = np.where(allowed, q, -np.inf)
        best = np.argmax(q, axis=1)
        # keep the current action unless another is clearly better (no cycling on ties)
        improve = q[rows, best] > q[rows, policy] + TIE_RTOL * (1.0 + np.abs(q[rows, policy]))
        if not improve.any():
            return policy, q, True
        policy = np.where(improve, best, policy)
    return policy, q, False


def _tied_with_best(q: np.ndarray) -> np.ndarray:
    """``(N, A)`` bool: the actions within the tie tolerance of each row's best Q-value."""
    top = q.max(axis=1, keepdims=True)
    return q >= top - TIE_RTOL * (1.0 + np.abs(top))


def check_allowed(allowed: object, n: int, n_actions: int) -> np.ndarray:
    """``allowed`` as an ``(N, A)`` bool array with at least one action in every state."""
    arr = np.asarray(allowed)
    if arr.shape != (n, n_actions) or arr.dtype != np.bool_:
        raise ValidationError(
            f"allowed must be a bool array of shape ({n}, {n_actions}); got dtype {arr.dtype}, "
            f"shape {arr.shape}"
        )
    empty = np.flatnonzero(~arr.any(axis=1))
    if empty.size:
        raise ValidationError(f"allowed leaves state {int(empty[0])} without an action")
    return arr


def _check_prefer(prefer: object, n: int, n_actions: int) -> np.ndarray:
    arr = np.asarray(prefer)
    if arr.shape != (n,):
        raise ValidationError(f"prefer must have shape ({n},); got shape {arr.shape}")
    if arr.size and not np.issubdtype(arr.dtype, np.integer):
        raise ValidationError(f"prefer must hold integer actions (-1: none); got dtype {arr.dtype}")
    arr = arr.astype(np.int64)
    bad = np.flatnonzero((arr < -1) | (arr >= n_actions))
    if bad.size:
        s = int(bad[0])
        raise ValidationError(f"prefer[{s}] = {arr[s]} is out of range (-1 or 0..{n_actions - 1})")
    return arr


def plan_policy(
    P: Any,
    theta: np.ndarray,
    *,
    gamma: float = 0.999,
    max_iter: int = 200,
    prefer: object = None,
    allowed: object = None,
) -> tuple[np.ndarray, bool]:
    """Optimal policy of state reward ``theta`` under model ``P``: a dense ``(A, N, N)``
    array or ``A`` scipy.sparse ``(N, N)`` matrices (then sparse LU solves, so SUMO lights
    with 3^8 states plan in well under a second).

    Policy iteration on the discounted criterion with ``gamma`` close to 1: for
    ``gamma`` near enough to 1 the discounted-optimal policy is also average-reward
    optimal (Blackwell optimality), and unlike relative value iteration it is well
    defined and fast on the multichain models that estimation produces (states never
    seen are self-loops). Ties go to the lowest action, or with ``prefer`` (``(N,)`` ints,
    ``-1`` for no preference; e.g. the demonstrated policy) to ``prefer[s]`` wherever that
    action is tied with the best (Q-values within ``TIE_RTOL * (1 + |Q|)``); switching
    between tied greedy actions keeps the policy optimal. ``allowed`` (``(N, A)`` bool, at
    least one action per state; e.g. :func:`mairl.mdp.safe_improvement.bootstrapped_actions`)
    restricts the policy to those actions: the best policy of the restricted MDP. Returns
    ``(policy (N,), converged)``.
    """
    n_actions, n = (
        (P.shape[0], P.shape[1]) if isinstance(P, np.ndarray) else (len(P), P[0].shape[0])
    )
    mask = None if allowed is None else check_allowed(allowed, n, n_actions)
    first_allowed = None if mask is None else np.argmax(mask, axis=1)
    if prefer is None:
        policy, _, converged = _policy_iteration(
            P, theta, gamma=gamma, max_iter=max_iter, start=first_allowed, allowed=mask
        )
        return policy, converged
    pref = _check_prefer(prefer, n, n_actions)
    if mask is not None:  # a preferred action that is not allowed is no preference
        pref = np.where((pref >= 0) & mask[np.arange(n), np.maximum(pref, 0)], pref, -1)
    fallback = np.zeros(n, dtype=np.int64) if first_allowed is None else first_allowed
    start = np.where(pref >= 0, pref, fallback)
    policy, q, converged = _policy_iteration(
        P, theta, gamma=gamma, max_iter=max_iter, start=start, allowed=mask
    )
    rows = np.flatnonzero(pref >= 0)
    tied = _tied_with_best(q)[rows, pref[rows]]
    policy[rows[tied]] = pref[rows[tied]]
    return policy, converged


def optimal_action_sets(
    P: Any, theta: np.ndarray, *, gamma: float = 0.999, max_iter: int = 200
) -> np.ndarray:
    """``(N, A)`` bool: the actions that are optimal for ``theta`` in each state (tied with
    the best Q-value of the planned policy, as in :func:`plan_policy`)."""
    _, q, _ = _policy_iteration(P, theta, gamma=gamma, max_iter=max_iter, start=None)
    return _tied_with_best(q)


def discounted_values(
    P: Any, policy: np.ndarray, reward: np.ndarray, *, gamma: float = 0.999
) -> np.ndarray:
    """``(N,)`` discounted values ``(I - gamma P_pi)^-1 r`` of a policy under ``P`` (dense
    ``(A, N, N)`` or ``A`` sparse matrices): with ``gamma`` near 1, up to a constant the
    average-reward bias of the policy (what an H-learner's ``h`` converges to)."""
    r = np.asarray(reward, dtype=np.float64)
    pi = np.asarray(policy, dtype=np.int64)
    if isinstance(P, np.ndarray):
        n = P.shape[1]
        rows = P[pi, np.arange(n)]
        return np.linalg.solve(np.eye(n) - gamma * rows, r)
    import scipy.sparse as sp
    from scipy.sparse.linalg import spsolve

    n = P[0].shape[0]
    stacked = sp.vstack([sp.csr_matrix(m) for m in P]).tocsr()
    rows = stacked[pi * n + np.arange(n)]
    return np.asarray(spsolve((sp.identity(n, format="csc") - gamma * rows).tocsc(), r))
