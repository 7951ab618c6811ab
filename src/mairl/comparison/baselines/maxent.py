"""Infinite-horizon maximum causal entropy IRL (Ziebart et al. 2010; the
discounted form of Zhou, Bloem & Bambos 2018) on state rewards ``r = Phi alpha``.

Soft Bellman equations with discount ``gamma``:
``Q(s, a) = r(s) + gamma P_a(s) V``, ``V(s) = log sum_a exp Q(s, a)``,
``pi(a | s) = exp(Q(s, a) - V(s))``. The objective is the mean log-likelihood of
the demonstrated ``(s, a)`` pairs minus ``l2 / 2 * |alpha|^2``. With ``u`` the
demonstrated state counts, ``w = sum c(s, a) P_a(s)`` the expected next-state
counts and ``M = (I - gamma P_pi)^-1``, its gradient in ``r`` is

    ``u - mu``,  with  ``mu = M^T (u - gamma w)``,

the demonstrations' visitation minus the model's discounted visitation from
the start measure ``u - gamma w`` implied by the demonstrations; so at a
stationary point (``l2 = 0``) the visitation frequencies match. One transposed
linear solve per gradient; no trajectories are needed, only tuples.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.optimize import minimize

from mairl.errors import ValidationError
from mairl.mdp.model import (
    Transitions,
    expected_next,
    is_sparse,
    shape_of,
    validate_transitions,
)
from mairl.mdp.soft_average_reward import logsumexp_rows


@dataclass(frozen=True)
class MaxEntResult:
    """``reward`` ``(N,)`` = ``features @ alpha``; ``alpha`` ``(K,)``; ``policy``
    ``(N, A)`` soft-optimal action probabilities; ``log_likelihood`` (mean, at
    the optimum, without the penalty); ``iterations``, ``converged``, ``solve_time``."""

    reward: np.ndarray
    alpha: np.ndarray
    policy: np.ndarray
    log_likelihood: float
    iterations: int
    converged: bool
    solve_time: float


def _soft_policy_matrix(P: Transitions, pi: np.ndarray) -> np.ndarray | sp.spmatrix:
    """``P_pi = sum_a diag(pi[:, a]) P_a`` for a stochastic policy ``(N, A)``."""
    if is_sparse(P):
        return sum(sp.diags(pi[:, a]) @ P[a] for a in range(pi.shape[1]))
    return np.einsum("sa,asn->sn", pi, P)


def _solve_shifted(p_pi, gamma: float, rhs: np.ndarray, *, transpose: bool = False) -> np.ndarray:
    """Solve ``(I - gamma P_pi) x = rhs`` (or its transpose)."""
    n = rhs.size
    if sp.issparse(p_pi):
        a = sp.csc_matrix(sp.identity(n) - gamma * p_pi)
        return np.asarray(spla.spsolve(a.T if transpose else a, rhs)).ravel()
    a = np.eye(n) - gamma * p_pi
    return np.linalg.solve(a.T if transpose else a, rhs)


def soft_value_iteration(
    P: Transitions,
    reward: np.ndarray,
    *,
    gamma: float,
    tol: float = 1e-10,
    max_iter: int = 10_000,
    v0: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Soft values ``V (N,)`` and ``Q (N, A)`` of a state reward ``(N,)``.

    Solves the soft Bellman equations by soft policy iteration (Newton's method
    on them): evaluate the softmax policy of the current ``Q`` exactly,
    ``(I - gamma P_pi) V = r + H(pi)`` with ``H`` the policy's entropy, then
    recompute ``Q``; it improves monotonically and converges quadratically,
    in a handful of linear solves instead of hundreds of Bellman sweeps.
    Stops when successive values differ by less than ``tol`` (sup norm).
    """
    _, n = shape_of(P)
    v = np.zeros(n) if v0 is None else np.array(v0, dtype=np.float64)
    for _ in range(max_iter):
        q = reward[:, None] + gamma * expected_next(P, v)
        log_pi = q - logsumexp_rows(q)[:, None]
        pi = np.exp(log_pi)
        entropy = -np.sum(pi * log_pi, axis=1)
        v_new = _solve_shifted(_soft_policy_matrix(P, pi), gamma, reward + entropy)
        done = np.max(np.abs(v_new - v)) < tol
        v = v_new
        if done:
            break
    q = reward[:, None] + gamma * expected_next(P, v)
    return logsumexp_rows(q), q


def _counts(states, actions, n: int, n_actions: int) -> np.ndarray:
    s = np.asarray(states, dtype=np.int64)
    a = np.asarray(actions, dtype=np.int64)
    if s.shape != a.shape or s.ndim != 1 or s.size == 0:
        raise ValidationError(
            f"states and actions must be non-empty 1-d arrays of equal length; got shapes "
            f"{s.shape} and {a.shape}"
        )
    if s.min() < 0 or s.max() >= n or a.min() < 0 or a.max() >= n_actions:
        raise ValidationError(
            f"demonstrated states must be in 0..{n - 1} and actions in 0..{n_actions - 1}"
        )
    return np.bincount(s * n_actions + a, minlength=n * n_actions).reshape(n, n_actions)


class _Model:
    """The fixed data of one MaxEnt problem, with a warm start for soft VI."""

    def __init__(self, P, counts, features, gamma, l2, tol):
        self.P, self.counts, self.features = P, counts.astype(np.float64), features
        self.gamma, self.l2, self.tol = gamma, l2, tol
        self.total = float(counts.sum())
        self.u = self.counts.sum(axis=1)
        n_actions, n = shape_of(P)
        # w[s'] = sum_{s,a} c(s, a) P_a(s, s'), the expected next-state counts.
        self.w = sum(np.asarray(P[a].T @ self.counts[:, a]).ravel() for a in range(n_actions))
        self.v = np.zeros(n)

    def value_and_grad(self, alpha: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
        r = self.features @ alpha
        v, q = soft_value_iteration(self.P, r, gamma=self.gamma, tol=self.tol, v0=self.v)
        self.v = v
        log_pi = q - v[:, None]
        ll = float(np.sum(self.counts * log_pi)) / self.total
        pi = np.exp(log_pi)
        p_pi = _soft_policy_matrix(self.P, pi)
        mu = _solve_shifted(p_pi, self.gamma, self.u - self.gamma * self.w, transpose=True)
        grad_r = (self.u - np.asarray(mu).ravel()) / self.total
        value = ll - 0.5 * self.l2 * float(alpha @ alpha)
        return value, self.features.T @ grad_r - self.l2 * alpha, pi


def _setup(P, states, actions, features, gamma, l2, tol) -> _Model:
    canon = validate_transitions(P)
    n_actions, n = shape_of(canon)
    if not 0.0 < gamma < 1.0:
        raise ValidationError(f"gamma must be in (0, 1); got {gamma}")
    if not l2 >= 0:
        raise ValidationError(f"l2 must be >= 0; got {l2}")
    phi = np.eye(n) if features is None else np.asarray(features, dtype=np.float64)
    if phi.ndim != 2 or phi.shape[0] != n:
        raise ValidationError(f"features must have shape ({n}, K); got shape {phi.shape}")
    return _Model(canon, _counts(states, actions, n, n_actions), phi, gamma, l2, tol)


def maxent_objective(P, states, actions, alpha, *, features=None, gamma=0.9, l2=0.0) -> float:
    """The penalised mean log-likelihood at ``alpha`` (for checks and tests)."""
    model = _setup(P, states, actions, features, gamma, l2, 1e-12)
    return model.value_and_grad(np.asarray(alpha, dtype=np.float64))[0]


def maxent_gradient(P, states, actions, alpha, *, features=None, gamma=0.9, l2=0.0) -> np.ndarray:
    """The analytic gradient ``(K,)`` of :func:`maxent_objective` at ``alpha``."""
    model = _setup(P, states, actions, features, gamma, l2, 1e-12)
    return model.value_and_grad(np.asarray(alpha, dtype=np.float64))[1]


def maxent_irl(
    P: object,
    states: object,
    actions: object,
    *,
    features: np.ndarray | None = None,
    gamma: float = 0.9,
    l2: float = 1e-3,
    max_iter: int = 500,
    gtol: float = 1e-7,
    soft_tol: float = 1e-10,
) -> MaxEntResult:
    """Maximum causal entropy IRL from demonstrated ``(s, a)`` pairs.

    ``features``: ``(N, K)`` (identity by default: one reward per state).
    ``l2`` keeps the reward finite for a deterministic expert, whose
    unpenalised likelihood has no maximiser. Optimised by L-BFGS (deterministic,
    from ``alpha = 0``); ``converged`` is L-BFGS's own verdict.
    """
    model = _setup(P, states, actions, features, gamma, l2, soft_tol)
    start = time.perf_counter()

    def fun(alpha: np.ndarray) -> tuple[float, np.ndarray]:
        value, grad, _ = model.value_and_grad(alpha)
        return -value, -grad

    k = model.features.shape[1]
    res = minimize(
        fun, np.zeros(k), jac=True, method="L-BFGS-B", options={"maxiter": max_iter, "gtol": gtol}
    )
    alpha = np.asarray(res.x)
    _, _, pi = model.value_and_grad(alpha)
    ll = model.value_and_grad(alpha)[0] + 0.5 * l2 * float(alpha @ alpha)
    return MaxEntResult(
        model.features @ alpha,
        alpha,
        pi,
        ll,
        int(res.nit),
        bool(res.success),
        time.perf_counter() - start,
    )
