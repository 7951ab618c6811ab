"""Maximum-entropy IRL on the average-reward criterion (the problem of Wu, Ke & Wu, NeurIPS 2023).

The expert is modelled as acting with the soft-optimal policy of an unknown state reward
``theta = Phi w`` on the average-reward MDP with temperature 1 (so ``theta`` is measured in
units of the expert's temperature; see :mod:`mairl.mdp.soft_average_reward`). ``w`` maximises

    ``J(w) = (1 / T) sum_t log pi_theta(a_t | s_t) - l2 / 2 * |w|^2``

over the ``T`` demonstrated pairs: a Gaussian prior on ``w`` (MAP estimate). ``l2 > 0`` keeps
``w`` finite for a deterministic expert (whose likelihood only approaches its supremum) and
picks, among the rewards that differ by a constant (the average-reward likelihood cannot tell
them apart: the gain absorbs it), the one of least norm.

**Gradient.** With ``c(s, a)`` the demonstrated counts, ``u(s)`` their state counts and
``log pi(a | s) = r(s) - rho + P_a(s) h - h(s)``, differentiating the soft Bellman equation
gives ``(I - P_pi) dh + 1 drho = dr`` and ``d log pi(a | s) = (P_a(s) - P_pi(s)) dh``, so

    ``dJ / dr = y / T``,  ``(I - P_pi)^T y = g``,  ``1 . y = 0``,
    ``g = sum_a P_a^T (c_a - u pi_a)``.

Writing ``y = u - m``: ``m`` is the visitation the soft policy implies from the demonstrations'
start-minus-end measure, plus ``T`` times its stationary distribution; for one long stationary
trajectory, ``m ~ T mu`` and the gradient is the demonstrated state frequencies minus the soft
policy's stationary distribution. The transposed solve reuses the LU of the policy evaluation.

**Estimated models.** A model with several maximal end components (states never seen are
self-loops; from a few tuples, a state or a pair of states can be a trap some policy stays in)
has no soft solution with one gain. With ``restart="auto"`` every state of every end component
except the one the demonstrations visit most restarts with probability ``trap_rate`` per step
(whatever the action) from the demonstrations' state distribution within that one
(:class:`mairl.mdp.soft_average_reward.SoftModel`); ``result.opened`` lists them. A trap then
holds the chain about ``1 / trap_rate`` steps instead of forever; the rest of its estimated
dynamics is kept. (Restarting at once, ``trap_rate=1``, was worse on sparse data: a 20 x 20
grid estimated from 300 tuples falls into hundreds of such fragments.)
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from mairl.errors import ValidationError
from mairl.mdp.model import shape_of, validate_transitions
from mairl.mdp.soft_average_reward import (
    SoftModel,
    SoftSolution,
    logsumexp_rows,
    soft_newton,
    soft_policy_iteration,
)

RESTART_RULES = ("auto", "error")
# Restart probability per step in the end components other than the demonstrations' main one
# (see the module docstring); chosen on the IRL benchmark's sparse cells (docs/guide/irl.md).
TRAP_RATE = 0.01


@dataclass(frozen=True)
class MaxEntIRLResult:
    """Average-reward maximum-entropy IRL, in the style of :class:`mairl.irl.IRLResult`.

    Attributes:
        theta: ``(N,)`` learned state reward, ``features @ weights`` (its offset is arbitrary).
        weights: ``(K,)`` the fitted ``w``.
        policy: ``(N, A)`` soft-optimal policy of ``theta`` at temperature 1 (the fitted
            model of the expert).
        gain: its soft gain (mean ``theta`` plus entropy rate under ``stationary``).
        bias: ``(N,)`` soft bias, ``0`` at state 0.
        stationary: ``(N,)`` stationary distribution of ``policy`` on the (repaired) model.
        log_likelihood: mean log-likelihood of the demonstrated pairs.
        objective: ``log_likelihood - l2 / 2 * |weights|^2`` (the maximised value).
        status: L-BFGS-B's message; ``converged``: its success flag.
        iterations: L-BFGS-B iterations; ``evaluations``: soft solves (function evaluations).
        solve_time: wall-clock seconds, model checks included.
        l2: the penalty used; ``opened``: ``(N,)`` bool, states given restart rows.
    """

    theta: np.ndarray
    weights: np.ndarray
    policy: np.ndarray
    gain: float
    bias: np.ndarray
    stationary: np.ndarray
    log_likelihood: float
    objective: float
    status: str
    converged: bool
    iterations: int
    evaluations: int
    solve_time: float
    l2: float
    opened: np.ndarray


def demonstration_counts(
    states: object, actions: object, *, n_states: int, n_actions: int
) -> np.ndarray:
    """``(N, A)`` counts of the demonstrated ``(s, a)`` pairs (1-d integer arrays, equal length)."""
    s, a = np.asarray(states), np.asarray(actions)
    if s.ndim != 1 or s.shape != a.shape or s.size == 0:
        raise ValidationError(
            f"states and actions must be non-empty 1-d arrays of equal length; got shapes "
            f"{s.shape} and {a.shape}"
        )
    for name, arr, upper in (("states", s, n_states), ("actions", a, n_actions)):
        if not np.issubdtype(arr.dtype, np.integer):
            if not np.issubdtype(arr.dtype, np.number) or np.any(arr != np.round(arr)):
                raise ValidationError(f"{name} must hold integer indices; got dtype {arr.dtype}")
        bad = np.flatnonzero((arr < 0) | (arr >= upper))
        if bad.size:
            i = int(bad[0])
            raise ValidationError(f"{name}[{i}] = {arr[i]} is out of range 0..{upper - 1}")
    flat = s.astype(np.int64) * n_actions + a.astype(np.int64)
    return np.bincount(flat, minlength=n_states * n_actions).reshape(n_states, n_actions)


class _Likelihood:
    """The fixed data of one problem; keeps the last bias as the next soft solve's warm start."""

    def __init__(
        self,
        model: SoftModel,
        counts: np.ndarray,
        features: np.ndarray,
        l2: float,
        soft_tol: float,
        soft_max_iter: int,
    ) -> None:
        self.model, self.features, self.l2 = model, features, l2
        self.soft_tol, self.soft_max_iter = soft_tol, soft_max_iter
        self.counts = counts.astype(np.float64)
        self.total = float(self.counts.sum())
        self.u = self.counts.sum(axis=1)
        self.h = np.zeros(model.n_states)
        self.evaluations = 0

    def evaluate(self, weights: np.ndarray) -> tuple[float, np.ndarray]:
        """``(J(w), dJ/dw (K,))``; one soft solve and one transposed solve."""
        model = self.model
        reward = np.repeat((self.features @ weights)[:, None], model.n_actions, axis=1)
        q, _, self.h, _, factor = soft_newton(
            model, reward, tol=self.soft_tol, max_iter=self.soft_max_iter, bias0=self.h
        )
        self.evaluations += 1
        log_pi = q - logsumexp_rows(q)[:, None]
        pi = np.exp(log_pi)
        ll = float(np.sum(self.counts * log_pi)) / self.total
        resid = self.counts - self.u[:, None] * pi  # c_a - u pi_a, (N, A)
        g = model.transposed_next(resid)
        rhs = np.concatenate([g, [0.0, 0.0]])
        y = model.solve_transposed(pi, rhs, near=factor)[: model.n_states]
        grad = self.features.T @ (y / self.total) - self.l2 * weights
        return ll - 0.5 * self.l2 * float(weights @ weights), grad

    def solution(self, weights: np.ndarray) -> SoftSolution:
        """The full soft solution of ``theta = features @ weights`` (warm-started)."""
        theta = self.features @ weights
        return soft_policy_iteration(
            self.model, theta, tol=self.soft_tol, max_iter=self.soft_max_iter, bias0=self.h
        )


def _restart_weights(restart: object, counts: np.ndarray, n: int) -> np.ndarray | None:
    if isinstance(restart, str):
        if restart not in RESTART_RULES:
            raise ValidationError(
                f"restart must be one of {', '.join(RESTART_RULES)} or (N,) weights; "
                f"got {restart!r}"
            )
        return counts.sum(axis=1).astype(np.float64) if restart == "auto" else None
    return np.asarray(restart, dtype=np.float64)


def _setup(
    P, states, actions, features, l2, restart, trap_rate, soft_tol, soft_max_iter
) -> _Likelihood:
    canon = validate_transitions(P)
    n_actions, n = shape_of(canon)
    counts = demonstration_counts(states, actions, n_states=n, n_actions=n_actions)
    phi = np.eye(n) if features is None else np.asarray(features, dtype=np.float64)
    if phi.ndim != 2 or phi.shape[0] != n or phi.shape[1] == 0:
        raise ValidationError(f"features must have shape ({n}, K), K >= 1; got {phi.shape}")
    if not np.all(np.isfinite(phi)):
        raise ValidationError("features must be finite")
    if isinstance(l2, bool) or not isinstance(l2, (int, float, np.floating)):
        raise TypeError(f"l2 must be a real number; got {l2!r}")
    if not (np.isfinite(l2) and l2 >= 0):
        raise ValidationError(f"l2 must be finite and >= 0; got {l2}")
    model = SoftModel.create(
        canon, restart=_restart_weights(restart, counts, n), trap_rate=trap_rate
    )
    return _Likelihood(model, counts, phi, float(l2), soft_tol, soft_max_iter)


def maxent_value_and_grad(
    P: object,
    states: object,
    actions: object,
    weights: object,
    *,
    features: np.ndarray | None = None,
    l2: float = 0.0,
    restart: object = "auto",
    trap_rate: float = TRAP_RATE,
    soft_tol: float = 1e-12,
) -> tuple[float, np.ndarray]:
    """``J(w)`` and its exact gradient ``(K,)`` at ``weights`` (for checks and tests)."""
    lik = _setup(P, states, actions, features, l2, restart, trap_rate, soft_tol, 200)
    w = np.asarray(weights, dtype=np.float64)
    if w.shape != (lik.features.shape[1],):
        raise ValidationError(
            f"weights must have shape ({lik.features.shape[1]},); got shape {w.shape}"
        )
    return lik.evaluate(w)


def solve_maxent(
    P: object,
    states: object,
    actions: object,
    *,
    features: np.ndarray | None = None,
    l2: float = 1e-2,
    restart: object = "auto",
    trap_rate: float = TRAP_RATE,
    max_iter: int = 500,
    gtol: float = 1e-7,
    soft_tol: float = 1e-10,
    soft_max_iter: int = 200,
) -> MaxEntIRLResult:
    """Average-reward maximum-entropy IRL from demonstrated ``(s, a)`` pairs.

    Args:
        P: transitions, dense ``(A, N, N)`` or ``A`` sparse ``(N, N)`` (e.g. estimated).
        states, actions: ``(T,)`` integer arrays of the demonstrated pairs.
        features: ``(N, K)`` state features, ``theta = features @ w`` (identity by default:
            one reward per state).
        l2: weight of the ``l2 / 2 * |w|^2`` penalty on the mean log-likelihood, ``>= 0``.
        restart: ``"auto"`` (repair a model with several end components by restarts from
            the demonstrated state distribution; a weakly communicating model is left as it
            is), ``"error"`` (raise instead) or ``(N,)`` restart weights.
        trap_rate: the restart probability per step of the states so repaired, in (0, 1].
        max_iter, gtol: L-BFGS-B's iteration limit and projected-gradient tolerance.
        soft_tol, soft_max_iter: the soft Bellman residual to reach in every soft solve, and
            its iteration limit.

    Deterministic: L-BFGS-B from ``w = 0``. Raises ``ValidationError`` on bad input and
    ``SolverError`` if a soft solve fails.
    """
    from scipy.optimize import minimize  # only here: importing mairl.irl stays light

    start = time.perf_counter()
    lik = _setup(P, states, actions, features, l2, restart, trap_rate, soft_tol, soft_max_iter)

    def fun(w: np.ndarray) -> tuple[float, np.ndarray]:
        value, grad = lik.evaluate(w)
        return -value, -grad

    k = lik.features.shape[1]
    res = minimize(
        fun, np.zeros(k), jac=True, method="L-BFGS-B", options={"maxiter": max_iter, "gtol": gtol}
    )
    w = np.asarray(res.x, dtype=np.float64)
    sol = lik.solution(w)
    ll = float(np.sum(lik.counts * np.log(np.maximum(sol.policy, 1e-300)))) / lik.total
    return MaxEntIRLResult(
        theta=lik.features @ w,
        weights=w,
        policy=sol.policy,
        gain=sol.gain,
        bias=sol.bias,
        stationary=sol.stationary,
        log_likelihood=ll,
        objective=ll - 0.5 * lik.l2 * float(w @ w),
        status=str(res.message),
        converged=bool(res.success),
        iterations=int(res.nit),
        evaluations=lik.evaluations,
        solve_time=time.perf_counter() - start,
        l2=lik.l2,
        opened=lik.model.opened.copy(),
    )
