"""Entropy-regularised (soft) average-reward MDPs, solved exactly.

With temperature ``tau`` a policy ``pi(a | s)`` earns ``r(s, a) - tau * log pi(a | s)`` per step;
its soft gain ``rho`` is the long-run average of that. The optimal soft gain, a bias ``h`` and
the optimal policy solve the differential soft Bellman equation

    ``h(s) + rho = tau * log sum_a exp(q(s, a) / tau)``,  ``q(s, a) = r(s, a) + P_a(s) h``,
    ``pi(a | s) = exp((q(s, a) - rho - h(s)) / tau)``,

with one gain and ``h`` unique up to a constant (normalised ``h[ref_state] = 0``) when the
model has a single *maximal end component* (:mod:`mairl.mdp.end_components`; the model is
then weakly communicating, and every full-support policy, such as the soft-optimal one, is
unichain).

:func:`soft_policy_iteration` is Newton's method on the equation (evaluate the softmax policy by
its Poisson equation, one sparse or dense LU, then take the softmax of the new ``q``): a handful
of solves, quadratic convergence. :func:`soft_relative_value_iteration` is the fixed-point
iteration on the aperiodicity-transformed model (an independent check; the transform keeps the
soft policy, since ``tau' h(s)`` is the same for every action of ``s``).

**Models with several end components.** In an estimated model every state never seen is a
self-loop, and a state seen once, with a self-transition, can be one for some action: each is
a set some policy can stay in forever. Then the best gain depends on the start, and the soft
equations with one gain have no solution (a soft policy that stays ever longer in a rewarding
trap raises its bias without bound; Newton's iterates diverge). :class:`SoftModel` with
``restart=weights`` repairs this: it keeps the maximal end component carrying the most
``weights``, and every state of the other ones restarts with probability ``trap_rate`` per step
(1 by default: at once), whatever the action, from the weights restricted to the kept
component (an unknown region ends the episode and a new one begins where the data are). The
repaired model has a single end component, and the restart part of the rows is never formed:
the equations carry ``z = nu . h``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.special import xlogy

from mairl.errors import SolverError, ValidationError
from mairl.mdp.end_components import maximal_end_components
from mairl.mdp.model import validate_reward
from mairl.mdp.soft_model import PoissonFactor, SoftModel

__all__ = [
    "SoftModel",
    "SoftSolution",
    "logsumexp_rows",
    "maximal_end_components",
    "soft_newton",
    "soft_policy_iteration",
    "soft_relative_value_iteration",
]


@dataclass(frozen=True)
class SoftSolution:
    """The soft-optimal solution of an average-reward MDP at temperature ``tau``.

    ``gain``: optimal soft gain ``rho``; ``bias``: ``(N,)`` ``h``, ``0`` at ``ref_state``;
    ``policy``: ``(N, A)`` soft-optimal ``pi(a | s)``; ``q``: ``(N, A)``
    ``r(s, a) + P_a(s) h`` (so ``policy = softmax((q - rho - h) / tau)``); ``stationary``:
    ``(N,)`` stationary distribution of the policy's chain; ``entropy_rate``: its mean
    entropy ``sum_s stationary[s] H(pi(. | s))`` in nats (``gain`` = mean reward +
    ``tau * entropy_rate``); ``residual``: max abs soft Bellman residual; ``iterations``
    (solvers raise ``SolverError`` rather than return an unconverged solution).
    """

    gain: float
    bias: np.ndarray
    policy: np.ndarray
    q: np.ndarray
    stationary: np.ndarray
    entropy_rate: float
    residual: float
    iterations: int


def logsumexp_rows(q: np.ndarray) -> np.ndarray:
    """``log sum_a exp q[s, a]`` per row, stable."""
    top = q.max(axis=1)
    return top + np.log(np.exp(q - top[:, None]).sum(axis=1))


def _temperature(temperature: object) -> float:
    if isinstance(temperature, bool) or not isinstance(temperature, (int, float, np.floating)):
        raise TypeError(f"temperature must be a real number; got {temperature!r}")
    if not (np.isfinite(temperature) and temperature > 0):
        raise ValidationError(f"temperature must be positive and finite; got {temperature}")
    return float(temperature)


def _reward_table(model: SoftModel, reward: object, tau: float) -> np.ndarray:
    return validate_reward(reward, model.n_states, model.n_actions) / tau


def _as_model(P: object, restart: object | None) -> SoftModel:
    return P if isinstance(P, SoftModel) else SoftModel.create(P, restart=restart)


def _solution(
    model: SoftModel,
    q: np.ndarray,
    rho: float,
    h: np.ndarray,
    it: int,
    near: PoissonFactor | None = None,
) -> SoftSolution:
    """The unit-temperature solution from ``q, rho, h`` (one more solve: the stationary law;
    ``near``: the LU of a nearby policy to refine with)."""
    v = logsumexp_rows(q)
    log_pi = q - v[:, None]
    pi = np.exp(log_pi)
    n = model.n_states
    e_rho = np.zeros(n + 2)
    e_rho[n] = 1.0
    mu = model.solve_transposed(pi, e_rho, near=near)[:n]
    return SoftSolution(
        gain=rho,
        bias=h,
        policy=pi,
        q=q,
        stationary=mu,
        entropy_rate=float(mu @ -np.sum(pi * log_pi, axis=1)),
        residual=float(np.max(np.abs(v - rho - h))),
        iterations=it,
    )


# Halvings of a policy step toward the last evaluable policy before giving up, and the growth
# of |h| in one Newton step (relative to 1 + |h| + span(reward)) beyond which an evaluation is
# taken to be round-off (a policy that nearly never leaves some set of states).
MAX_SAFEGUARD_HALVINGS = 60
BIAS_GROWTH_LIMIT = 1e8
# A chord step (reusing the last LU) is kept while it shrinks the residual at least this much;
# it is tried only where an LU costs more than a back-substitution plus the Python around it
# (sparse LU, or dense with at least CHORD_MIN_STATES states).
CHORD_RATE = 0.25
CHORD_MIN_STATES = 100


def _evaluate_safely(
    model: SoftModel,
    reward: np.ndarray,
    pi: np.ndarray,
    safe: np.ndarray,
    rhs: np.ndarray,
    limit: float,
) -> tuple[PoissonFactor, np.ndarray]:
    """Evaluate ``pi`` (``rhs[:N]`` holds its ``r_pi``): ``(its LU, (h, rho, z))``.

    Far from the solution a Newton policy can be so peaked that its chain is multichain in
    floating point (the system is singular) or nearly so (``|h|`` beyond ``limit``, where
    round-off swamps the residual); then halve the step toward ``safe``, a policy that
    evaluated well, until the evaluation is sound; ``rhs`` follows the policy.
    """
    n = model.n_states
    for _ in range(MAX_SAFEGUARD_HALVINGS):
        try:
            factor = model.factor(pi)
            x = factor.solve(rhs)
            if np.max(np.abs(x[:n])) <= limit:
                return factor, x
        except SolverError:
            pass
        pi = 0.5 * (pi + safe)  # full support wherever `safe` has it
        rhs[:n] = np.sum(pi * reward - xlogy(pi, pi), axis=1)
    raise SolverError(
        "soft policy iteration: no evaluable policy between the step and the last good one",
        status="singular",
    )


def soft_newton(
    model: SoftModel,
    reward: np.ndarray,
    *,
    tol: float = 1e-10,
    max_iter: int = 100,
    bias0: np.ndarray | None = None,
) -> tuple[np.ndarray, float, np.ndarray, int, PoissonFactor]:
    """Soft policy iteration at unit temperature: ``(q (N, A), rho, h (N,), iterations,
    factor)``, ``factor`` the last LU used (of a policy close to the solution's).

    ``reward``: ``(N, A)`` float64 (validated by the caller). A Newton step evaluates the
    softmax policy of the current ``q`` (one LU); a chord step solves the same equations'
    residual with the last LU (one back-substitution), and is repeated while it shrinks the
    residual by ``CHORD_RATE`` or more. Safeguarded: a policy that cannot be evaluated in
    floating point (far from the solution, with large rewards) is pulled back toward the last
    evaluated one (the uniform policy at the start), which keeps the soft policy improvement.
    """
    n = model.n_states
    h = np.zeros(n) if bias0 is None else np.asarray(bias0, dtype=np.float64)
    if h.shape != (n,):
        raise ValidationError(f"bias0 must have shape ({n},); got shape {h.shape}")
    if not tol > 0:
        raise ValidationError(f"tol must be positive; got {tol}")
    q = reward + model.expected_next(h)
    v = logsumexp_rows(q)
    safe = np.full((n, model.n_actions), 1.0 / model.n_actions)
    chords = model.pattern is not None or n >= CHORD_MIN_STATES
    span = float(np.ptp(reward))
    factor, x, residual, use_chord, previous = None, None, None, False, np.inf
    for it in range(1, max_iter + 1):
        chorded = use_chord
        if chorded:  # x <- x - B^-1 F(x), F the soft Bellman residual, B the last LU
            kept = (x, q, v, residual, previous)
            x = x - factor.solve(np.concatenate([residual, [0.0, 0.0]]))
        else:  # Newton: evaluate pi = softmax(q); r_pi(s) = v(s) - sum_a pi(a|s) P_a(s) h
            pi = np.exp(q - v[:, None])
            rhs = np.zeros(n + 2)
            rhs[:n] = v - np.sum(pi * (q - reward), axis=1)
            limit = BIAS_GROWTH_LIMIT * (1.0 + np.max(np.abs(h)) + span)
            factor, x = _evaluate_safely(model, reward, pi, safe, rhs, limit)
            safe = factor.policy
        h, rho = x[:n], float(x[n])
        q = reward + model.expected_next(h)
        v = logsumexp_rows(q)
        residual = h + rho - v
        size = float(np.max(np.abs(residual)))
        if size <= tol:
            return q, rho, h, it, factor
        # try the chord after every Newton step and keep it while it contracts well; a chord
        # step that does not is undone (it may undo the Newton step's progress in gain)
        use_chord = chords and (not chorded or size <= CHORD_RATE * previous)
        if chorded and not use_chord:
            x, q, v, residual, size = kept
        previous = size
    raise SolverError(
        f"soft policy iteration did not converge in {max_iter} iterations", status="max_iter"
    )


def soft_policy_iteration(
    P: object,
    reward: object,
    *,
    temperature: float = 1.0,
    restart: object | None = None,
    tol: float = 1e-10,
    max_iter: int = 100,
    bias0: np.ndarray | None = None,
) -> SoftSolution:
    """The soft-optimal gain, bias and policy by soft policy iteration (exact solves).

    Args:
        P: dense ``(A, N, N)``, ``A`` sparse ``(N, N)`` matrices, or a :class:`SoftModel`.
        reward: ``(N,)`` state or ``(N, A)`` state-action rewards.
        temperature: ``tau > 0``; the entropy weight (``tau -> 0`` approaches the hard optimum).
        restart: ``(N,)`` weights for a multichain model (see :class:`SoftModel`); ignored
            when ``P`` is a :class:`SoftModel`.
        tol: stop when the soft Bellman residual (max abs, unit temperature) is below it.
        max_iter: at most this many policy evaluations.
        bias0: ``(N,)`` warm start for ``h`` (at temperature ``tau``).

    Raises:
        ValidationError: bad input or a multichain model without ``restart``.
        SolverError: no convergence within ``max_iter`` (``status="max_iter"``).
    """
    tau = _temperature(temperature)
    model = _as_model(P, restart)
    R = _reward_table(model, reward, tau)
    h0 = None if bias0 is None else np.asarray(bias0, dtype=np.float64) / tau
    q, rho, h, it, factor = soft_newton(model, R, tol=tol, max_iter=max_iter, bias0=h0)
    return _scaled(_solution(model, q, rho, h, it, factor), tau)


def _scaled(unit: SoftSolution, tau: float) -> SoftSolution:
    if tau == 1.0:
        return unit
    return SoftSolution(
        gain=tau * unit.gain,
        bias=tau * unit.bias,
        policy=unit.policy,
        q=tau * unit.q,
        stationary=unit.stationary,
        entropy_rate=unit.entropy_rate,
        residual=tau * unit.residual,
        iterations=unit.iterations,
    )


def soft_relative_value_iteration(
    P: object,
    reward: object,
    *,
    temperature: float = 1.0,
    restart: object | None = None,
    damping: float = 0.5,
    tol: float = 1e-10,
    max_iter: int = 200_000,
) -> SoftSolution:
    """The same solution by soft relative value iteration on ``damping I + (1 - damping) P``.

    ``h <- tau logsumexp((r + P' h) / tau) - (that at ref_state)``; stops when the span of
    successive differences is below ``tol``. Slower than :func:`soft_policy_iteration`
    (linear convergence); kept as an independent method for checks.
    """
    tau = _temperature(temperature)
    model = _as_model(P, restart)
    R = _reward_table(model, reward, tau)
    if not 0.0 <= damping < 1.0:
        raise ValidationError(f"damping must be in [0, 1); got {damping}")
    n = model.n_states
    g = np.zeros(n)  # bias of the damped model, unit temperature
    lo = hi = 0.0
    for it in range(1, max_iter + 1):
        new = logsumexp_rows(R + (1.0 - damping) * model.expected_next(g)) + damping * g
        diff = new - g
        lo, hi = float(diff.min()), float(diff.max())
        g = new - new[model.ref_state]
        if hi - lo < tol:
            h = (1.0 - damping) * g
            q = R + model.expected_next(h)
            return _scaled(_solution(model, q, 0.5 * (lo + hi), h, it), tau)
    raise SolverError(
        f"soft relative value iteration did not converge in {max_iter} iterations",
        status="max_iter",
    )
