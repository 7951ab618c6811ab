"""Entropy-regularised (soft) average-reward MDPs, solved exactly.

With temperature ``tau`` a policy ``pi(a | s)`` earns ``r(s, a) - tau * log pi(a | s)`` per step;
its soft gain ``rho`` is the long-run average of that. The optimal soft gain, a bias ``h`` and
the optimal policy solve the differential soft Bellman equation

    ``h(s) + rho = tau * log sum_a exp(q(s, a) / tau)``,  ``q(s, a) = r(s, a) + P_a(s) h``,
    ``pi(a | s) = exp((q(s, a) - rho - h(s)) / tau)``,

with ``h`` unique up to a constant (normalised ``h[ref_state] = 0``) when every full-support
policy is unichain. A full-support policy's chain has an edge wherever *some* action has one,
so that holds exactly when the union of the actions' graphs has a single closed class.

:func:`soft_policy_iteration` is Newton's method on the equation (evaluate the softmax policy by
its Poisson equation, one sparse or dense LU, then take the softmax of the new ``q``): a handful
of solves, quadratic convergence. :func:`soft_relative_value_iteration` is the fixed-point
iteration on the aperiodicity-transformed model (an independent check; the transform keeps the
soft policy, since ``tau' h(s)`` is the same for every action of ``s``).

**Multichain models.** An estimated model's unseen states are self-loops, which makes several
closed classes; then no soft-optimal policy exists (a full-support policy cannot avoid a bad
class, yet can approach avoiding it). :class:`SoftModel` with ``restart=weights`` repairs this:
it keeps the closed class carrying the most ``weights`` (if any carries weight) and makes every
row of every other closed class's states a *restart*, the distribution ``weights / sum``, for
every action (an unknown state ends the episode and a new one begins where the data are). The
result is unichain, and the restart rows are never formed: the equations carry ``z = nu . h``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.special import xlogy

from mairl.errors import SolverError, ValidationError
from mairl.mdp.average_reward import _recurrent_classes
from mairl.mdp.model import (
    Transitions,
    expected_next,
    is_sparse,
    shape_of,
    validate_reward,
    validate_transitions,
)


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


def closed_classes(P: Transitions) -> tuple[np.ndarray, ...]:
    """Closed classes of the union of the actions' graphs: the recurrent classes of every
    full-support policy. One class means the soft problem is well posed."""
    n_actions = shape_of(P)[0]
    if is_sparse(P):
        union = sum((abs(P[a]) for a in range(1, n_actions)), abs(P[0]))
    else:
        union = sp.csr_matrix(np.abs(P).sum(axis=0))
    return _recurrent_classes(sp.csr_matrix(union))


def _solve_system(B: np.ndarray | sp.spmatrix, rhs: np.ndarray, transpose: bool) -> np.ndarray:
    """One solve with ``B`` or ``B^T`` (a fresh LU each time: each system is used once)."""
    try:
        if sp.issparse(B):
            out = spla.splu(B).solve(rhs, trans="T" if transpose else "N")
        else:
            out = np.linalg.solve(B.T if transpose else B, rhs)
    except (RuntimeError, np.linalg.LinAlgError) as exc:  # exactly singular
        raise SolverError(f"the Poisson system is singular: {exc}", status="singular") from exc
    if not np.all(np.isfinite(out)):
        raise SolverError("the Poisson system is singular (non-finite)", status="singular")
    return out


# Dense models at least this large and at most this full use the sparse LU (measured: a
# 20 x 20 grid world's estimated model, 0.4% full, solves ~8x faster sparse).
SPARSE_LU_MIN_STATES = 150
SPARSE_LU_MAX_DENSITY = 0.05


@dataclass(frozen=True)
class _BorderedPattern:
    """The fixed sparsity of the bordered system in CSC form: only the ``-pi(s, a) P_a(s, s')``
    entries change with the policy, so each solve is one ``bincount`` and one sparse LU.

    ``slot``: CSC data position of each COO entry (fixed entries first, then transitions);
    ``fixed``: the fixed entries' values; ``trans_rows``, ``trans_actions``, ``trans_values``:
    the transition entries, scaled by ``pi[row, action]``.
    """

    indices: np.ndarray
    indptr: np.ndarray
    slot: np.ndarray
    fixed: np.ndarray
    trans_rows: np.ndarray
    trans_actions: np.ndarray
    trans_values: np.ndarray

    @classmethod
    def build(cls, P: Transitions, opened: np.ndarray, restart: np.ndarray, ref: int):
        n_actions, n = shape_of(P)
        mats = [sp.coo_matrix(P[a]) for a in range(n_actions)]
        ar = np.arange(n)
        on = np.flatnonzero(opened)
        nu = np.flatnonzero(restart)
        fixed_rows = np.concatenate([ar, ar, on, [n], np.full(nu.size, n + 1), [n + 1]])
        fixed_cols = np.concatenate(
            [ar, np.full(n, n), np.full(on.size, n + 1), [ref], nu, [n + 1]]
        )
        fixed = np.concatenate(
            [np.ones(n), np.ones(n), -np.ones(on.size), [1.0], restart[nu], [-1.0]]
        )
        t_rows = np.concatenate([m.row for m in mats]).astype(np.int64)
        t_cols = np.concatenate([m.col for m in mats]).astype(np.int64)
        t_acts = np.concatenate([np.full(m.nnz, a, dtype=np.int64) for a, m in enumerate(mats)])
        t_vals = -np.concatenate([m.data for m in mats])
        rows = np.concatenate([fixed_rows, t_rows]).astype(np.int64)
        cols = np.concatenate([fixed_cols, t_cols]).astype(np.int64)
        keys, slot = np.unique(cols * (n + 2) + rows, return_inverse=True)
        indptr = np.searchsorted(keys // (n + 2), np.arange(n + 3)).astype(np.int32)
        indices = (keys % (n + 2)).astype(np.int32)
        return cls(indices, indptr, slot.ravel(), fixed, t_rows, t_acts, t_vals)

    def matrix(self, pi: np.ndarray) -> sp.csc_matrix:
        values = np.concatenate(
            [self.fixed, self.trans_values * pi[self.trans_rows, self.trans_actions]]
        )
        data = np.bincount(self.slot, weights=values, minlength=self.indices.size)
        m = self.indptr.size - 1
        return sp.csc_matrix((data, self.indices, self.indptr), shape=(m, m))


@dataclass(frozen=True)
class SoftModel:
    """A transition model ready for the soft equations, with restart rows where needed.

    ``P``: the canonical model with the rows of ``opened`` states set to zero; ``opened``:
    ``(N,)`` bool, states whose every action restarts at ``restart`` (``(N,)``, sums to one;
    all zeros when nothing is opened); ``ref_state``: where the bias is zero.
    ``pattern``: set when the Poisson systems are solved by sparse LU (sparse models, and
    large dense ones that are mostly zeros). Build it with :meth:`create`.
    """

    P: Transitions
    opened: np.ndarray
    restart: np.ndarray
    ref_state: int = 0
    pattern: _BorderedPattern | None = None

    @classmethod
    def create(cls, P: object, *, restart: object | None = None, ref_state: int = 0) -> SoftModel:
        """Validate ``P``; with ``restart`` ``(N,)`` non-negative weights, open every closed
        class but the one with the most weight (see the module docstring). Without it a
        model with several closed classes raises ``ValidationError``."""
        canon = validate_transitions(P)
        n = shape_of(canon)[1]
        if isinstance(ref_state, bool) or not isinstance(ref_state, (int, np.integer)):
            raise TypeError(f"ref_state must be an int; got {ref_state!r}")
        if not 0 <= ref_state < n:
            raise ValidationError(f"ref_state = {ref_state} is out of range 0..{n - 1}")
        classes = closed_classes(canon)
        opened = np.zeros(n, dtype=bool)
        nu = np.zeros(n)
        if restart is None:
            if len(classes) > 1:
                sizes = sorted((c.size for c in classes), reverse=True)[:5]
                raise ValidationError(
                    f"the model has {len(classes)} closed classes (largest sizes {sizes}), so "
                    "the soft problem has no solution; pass restart=weights (N,) to restart "
                    "from the other classes, or repair the model"
                )
            return cls._with_solver(canon, opened, nu, int(ref_state))
        w = np.asarray(restart, dtype=np.float64)
        if w.shape != (n,) or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
            raise ValidationError(
                f"restart must be (N,) = ({n},) finite non-negative weights with a positive "
                f"sum; got shape {w.shape}"
            )
        nu = w / w.sum()
        if len(classes) > 1:
            mass = np.array([w[c].sum() for c in classes])
            keep = int(np.argmax(mass)) if mass.max() > 0 else -1
            for k, c in enumerate(classes):
                if k != keep:
                    opened[c] = True
            keep_rows = (~opened).astype(np.float64)
            if is_sparse(canon):
                mask = sp.diags(keep_rows)
                canon = [sp.csr_matrix(mask @ m) for m in canon]
            else:
                canon = canon * keep_rows[None, :, None]
        return cls._with_solver(canon, opened, nu if opened.any() else np.zeros(n), int(ref_state))

    @classmethod
    def _with_solver(cls, P: Transitions, opened: np.ndarray, nu: np.ndarray, ref: int):
        n_actions, n = shape_of(P)
        use_sparse = is_sparse(P) or (
            n >= SPARSE_LU_MIN_STATES
            and np.count_nonzero(P) <= SPARSE_LU_MAX_DENSITY * n_actions * n * n
        )
        pattern = _BorderedPattern.build(P, opened, nu, ref) if use_sparse else None
        return cls(P, opened, nu, ref, pattern)

    @property
    def n_states(self) -> int:
        return shape_of(self.P)[1]

    @property
    def n_actions(self) -> int:
        return shape_of(self.P)[0]

    def expected_next(self, h: np.ndarray) -> np.ndarray:
        """``(N, A)``: ``sum_s' P_a(s, s') h(s')`` under the repaired model."""
        out = expected_next(self.P, h)
        if self.opened.any():
            out = out + self.opened[:, None] * float(self.restart @ h)
        return out

    def transitions(self) -> Transitions:
        """The repaired model with its restart rows written out (for checks; may be dense)."""
        if not self.opened.any():
            return self.P
        extra = np.outer(self.opened.astype(np.float64), self.restart)
        if is_sparse(self.P):
            return [sp.csr_matrix(m + sp.csr_matrix(extra)) for m in self.P]
        return self.P + extra[None]

    def policy_rows(self, pi: np.ndarray) -> np.ndarray | sp.csr_matrix:
        """``sum_a diag(pi[:, a]) P_a`` without the restart part, ``(N, N)``."""
        if is_sparse(self.P):
            out = sp.diags(pi[:, 0]) @ self.P[0]
            for a in range(1, pi.shape[1]):
                out = out + sp.diags(pi[:, a]) @ self.P[a]
            return sp.csr_matrix(out)
        return np.einsum("sa,asn->sn", pi, self.P)

    def solve(self, pi: np.ndarray, rhs: np.ndarray, *, transpose: bool = False) -> np.ndarray:
        """Solve the bordered Poisson system ``B`` (or ``B^T``) of the policy ``pi`` ``(N, A)``,
        ``(N + 2,)`` right-hand side; unknowns ``(h, rho, z)``:

        ``(I - P_pi) h + rho 1 - opened z = rhs``, ``h[ref] = 0``, ``restart . h - z = 0``.

        ``B^{-1} [r_pi, 0, 0]`` is the policy's evaluation ``(h, rho, z)``; ``B^{-T} e_rho``
        (``e_rho`` the unit vector at index ``N``) is its stationary distribution (the gain's
        derivative in ``r_pi``). Non-singular for every full-support policy of the model.
        """
        if self.pattern is not None:
            return _solve_system(self.pattern.matrix(pi), rhs, transpose)
        n = self.n_states
        rows = self.policy_rows(pi)
        B = np.zeros((n + 2, n + 2))
        B[:n, :n] = np.eye(n) - rows
        B[:n, n] = 1.0
        B[:n, n + 1] = -self.opened.astype(np.float64)
        B[n, self.ref_state] = 1.0
        B[n + 1, :n] = self.restart
        B[n + 1, n + 1] = -1.0
        return _solve_system(B, rhs, transpose)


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


def _solution(model: SoftModel, q: np.ndarray, rho: float, h: np.ndarray, it: int) -> SoftSolution:
    """The unit-temperature solution from ``q, rho, h`` (one more solve: the stationary law)."""
    v = logsumexp_rows(q)
    log_pi = q - v[:, None]
    pi = np.exp(log_pi)
    n = model.n_states
    e_rho = np.zeros(n + 2)
    e_rho[n] = 1.0
    mu = model.solve(pi, e_rho, transpose=True)[:n]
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


# Halvings of a policy step toward the last evaluable policy before giving up.
MAX_SAFEGUARD_HALVINGS = 60


def _evaluate_safely(
    model: SoftModel, reward: np.ndarray, pi: np.ndarray, safe: np.ndarray, rhs: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Evaluate ``pi`` (``rhs[:N]`` holds its ``r_pi``); if its chain is numerically multichain
    (entries ``exp(-800)`` round to zero, so the Poisson system is singular), halve the step
    toward ``safe``, a policy whose system solved, until it evaluates. ``(x, policy used)``."""
    for _ in range(MAX_SAFEGUARD_HALVINGS):
        try:
            return model.solve(pi, rhs), pi
        except SolverError:
            pi = 0.5 * (pi + safe)  # full support wherever `safe` has it
            rhs[: model.n_states] = np.sum(pi * reward - xlogy(pi, pi), axis=1)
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
) -> tuple[np.ndarray, float, np.ndarray, int]:
    """Soft policy iteration at unit temperature: ``(q (N, A), rho, h (N,), iterations)``.

    ``reward``: ``(N, A)`` float64 (validated by the caller). The building block of
    :func:`soft_policy_iteration`, for callers (IRL) that need no stationary distribution.
    Safeguarded: an iterate whose policy cannot be evaluated in floating point (far from the
    solution, with large rewards) is pulled back toward the last evaluated policy (the
    uniform policy at the start), which keeps the soft policy improvement.
    """
    n = model.n_states
    h = np.zeros(n) if bias0 is None else np.asarray(bias0, dtype=np.float64)
    if h.shape != (n,):
        raise ValidationError(f"bias0 must have shape ({n},); got shape {h.shape}")
    if not tol > 0:
        raise ValidationError(f"tol must be positive; got {tol}")
    q = reward + model.expected_next(h)
    rhs = np.zeros(n + 2)
    safe = np.full((n, model.n_actions), 1.0 / model.n_actions)
    for it in range(1, max_iter + 1):
        v = logsumexp_rows(q)
        pi = np.exp(q - v[:, None])
        # r_pi(s) = sum_a pi (r - log pi) = v(s) - sum_a pi(a|s) P_a(s) h
        rhs[:n] = v - np.sum(pi * (q - reward), axis=1)
        x, safe = _evaluate_safely(model, reward, pi, safe, rhs)
        h, rho = x[:n], float(x[n])
        q = reward + model.expected_next(h)
        if np.max(np.abs(logsumexp_rows(q) - rho - h)) <= tol:
            return q, rho, h, it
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
    q, rho, h, it = soft_newton(model, R, tol=tol, max_iter=max_iter, bias0=h0)
    return _scaled(_solution(model, q, rho, h, it), tau)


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
