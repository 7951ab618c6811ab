"""Transition models prepared for the soft average-reward equations.

:class:`SoftModel` holds a validated model, the restart repair of a model with several
maximal end components (see :mod:`mairl.mdp.soft_average_reward`) and the means to solve
the *bordered Poisson system* of a stochastic policy ``pi`` ``(N, A)``, unknowns ``(h, rho, z)``:

    ``(I - P_pi) h + rho 1 - rate z = rhs``,  ``h[ref] = 0``,  ``restart . h - z = 0``,

where ``P_pi = sum_a diag(pi[:, a]) P_a`` over the rows scaled by ``1 - rate`` and
``z = restart . h`` stands for the restart part of the rows (never written out). It is
non-singular whenever the policy's chain on the repaired model is unichain, e.g. for every
full-support policy.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.linalg import lapack

from mairl.errors import SolverError, ValidationError
from mairl.mdp.end_components import maximal_end_components
from mairl.mdp.model import ModelSizes, Transitions, is_sparse, shape_of, validate_transitions


class PoissonFactor:
    """The LU of one policy's bordered system (dense or sparse), for solves with ``B`` and
    ``B^T``. ``policy``: the ``(N, A)`` policy it belongs to. Raises ``SolverError``
    (status ``"singular"``) when the system is singular in floating point. Dense systems
    call LAPACK's ``getrf``/``getrs`` directly: on the small systems of IRL the wrappers'
    overhead was most of the time."""

    def __init__(self, B: np.ndarray | sp.csc_matrix, policy: np.ndarray) -> None:
        self.policy = policy
        self._sparse = sp.issparse(B)
        if self._sparse:
            try:
                self._lu = spla.splu(B)
            except RuntimeError as exc:
                raise SolverError(
                    f"the Poisson system is singular: {exc}", status="singular"
                ) from exc
        else:
            lu, piv, info = lapack.dgetrf(B)
            if info != 0:
                raise SolverError(
                    f"the Poisson system is singular (LAPACK getrf info {info})", status="singular"
                )
            self._lu = (lu, piv)

    def solve(self, rhs: np.ndarray, *, transpose: bool = False) -> np.ndarray:
        if self._sparse:
            out = self._lu.solve(rhs, trans="T" if transpose else "N")
        else:
            out, _ = lapack.dgetrs(*self._lu, rhs, trans=1 if transpose else 0)
        if not np.all(np.isfinite(out)):
            raise SolverError("the Poisson system is singular (non-finite)", status="singular")
        return out


# Dense models at least this large and at most this full use the sparse LU (measured: a
# 20 x 20 grid world's estimated model, 0.4% full, solves ~8x faster sparse).
SPARSE_LU_MIN_STATES = 150
# Refinement steps with a nearby policy's LU before a fresh LU is made.
REFINEMENT_STEPS = 6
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
    def build(cls, P: Transitions, rate: np.ndarray, restart: np.ndarray, ref: int):
        n_actions, n = shape_of(P)
        mats = [sp.coo_matrix(P[a]) for a in range(n_actions)]
        ar = np.arange(n)
        on = np.flatnonzero(rate)
        nu = np.flatnonzero(restart)
        fixed_rows = np.concatenate([ar, ar, on, [n], np.full(nu.size, n + 1), [n + 1]])
        fixed_cols = np.concatenate(
            [ar, np.full(n, n), np.full(on.size, n + 1), [ref], nu, [n + 1]]
        )
        fixed = np.concatenate([np.ones(n), np.ones(n), -rate[on], [1.0], restart[nu], [-1.0]])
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
class SoftModel(ModelSizes):
    """A transition model ready for the soft equations, with restart rows where needed.

    ``P``: the canonical model with each row ``s`` scaled by ``1 - rate[s]``; ``rate``: ``(N,)``
    the probability per step that state ``s`` restarts, whatever the action, from ``restart``
    (``(N,)``, sums to one; all zeros when nothing restarts); ``ref_state``: where the bias is
    zero.
    ``pattern``: set when the Poisson systems are solved by sparse LU (sparse models, and
    large dense ones that are mostly zeros); ``stacked``: ``(A * N, N)``, row ``a * N + s`` is
    ``P_a(s)`` (one product serves every action). Build it with :meth:`create`.
    """

    P: Transitions
    rate: np.ndarray
    restart: np.ndarray
    ref_state: int = 0
    pattern: _BorderedPattern | None = None
    stacked: np.ndarray | sp.csr_matrix | None = None

    @classmethod
    def create(
        cls,
        P: object,
        *,
        restart: object | None = None,
        ref_state: int = 0,
        trap_rate: float = 1.0,
    ) -> SoftModel:
        """Validate ``P``. A model with several maximal end components (sets some policy can
        keep the chain in forever; :mod:`mairl.mdp.end_components`) has no soft solution
        with a single gain: without ``restart`` it raises ``ValidationError``; with
        ``restart`` ``(N,)`` non-negative weights, the end component with the most weight
        (the largest if none has any) is kept and every state of the others restarts with
        probability ``trap_rate`` per step, whatever the action, from the weights restricted
        to the kept component: ``P_a(s) <- (1 - trap_rate) P_a(s) + trap_rate * nu``."""
        canon = validate_transitions(P)
        n = shape_of(canon)[1]
        if isinstance(ref_state, bool) or not isinstance(ref_state, (int, np.integer)):
            raise TypeError(f"ref_state must be an int; got {ref_state!r}")
        if not 0 <= ref_state < n:
            raise ValidationError(f"ref_state = {ref_state} is out of range 0..{n - 1}")
        if isinstance(trap_rate, bool) or not isinstance(trap_rate, (int, float, np.floating)):
            raise TypeError(f"trap_rate must be a real number; got {trap_rate!r}")
        if not 0.0 < trap_rate <= 1.0:
            raise ValidationError(f"trap_rate must be in (0, 1]; got {trap_rate}")
        if restart is not None:
            w = np.asarray(restart, dtype=np.float64)
            if w.shape != (n,) or not np.all(np.isfinite(w)) or np.any(w < 0) or w.sum() <= 0:
                raise ValidationError(
                    f"restart must be (N,) = ({n},) finite non-negative weights with a "
                    f"positive sum; got shape {w.shape}"
                )
        components = maximal_end_components(canon)
        opened = np.zeros(n, dtype=bool)
        nu = np.zeros(n)
        rate = np.zeros(n)
        if len(components) > 1:
            if restart is None:
                sizes = sorted((c.size for c in components), reverse=True)[:5]
                raise ValidationError(
                    f"the model has {len(components)} maximal end components (largest sizes "
                    f"{sizes}), so the soft problem has no solution with one gain; pass "
                    "restart=weights (N,) to restart from all but one, or repair the model"
                )
            mass = np.array([w[c].sum() for c in components])
            size = np.array([c.size for c in components])
            keep = int(np.argmax(mass)) if mass.max() > 0 else int(np.argmax(size))
            for k, c in enumerate(components):
                opened[c] = k != keep
            nu[components[keep]] = w[components[keep]] if mass[keep] > 0 else 1.0
            nu /= nu.sum()
            rate[opened] = trap_rate
        if rate.any():
            keep_rows = 1.0 - rate
            if is_sparse(canon):
                mask = sp.diags(keep_rows)
                canon = [sp.csr_matrix(mask @ m) for m in canon]
            else:
                canon = canon * keep_rows[None, :, None]
        return cls._with_solver(canon, rate, nu, int(ref_state))

    @classmethod
    def _with_solver(cls, P: Transitions, rate: np.ndarray, nu: np.ndarray, ref: int):
        n_actions, n = shape_of(P)
        use_sparse = is_sparse(P) or (
            n >= SPARSE_LU_MIN_STATES
            and np.count_nonzero(P) <= SPARSE_LU_MAX_DENSITY * n_actions * n * n
        )
        pattern = _BorderedPattern.build(P, rate, nu, ref) if use_sparse else None
        if is_sparse(P):
            stacked = sp.csr_matrix(sp.vstack(P, format="csr"))
        elif use_sparse:  # mostly zeros: sparse products are cheaper too
            stacked = sp.csr_matrix(P.reshape(n_actions * n, n))
        else:
            stacked = P.reshape(n_actions * n, n)
        return cls(P, rate, nu, ref, pattern, stacked)

    @property
    def opened(self) -> np.ndarray:
        """``(N,)`` bool: the states that restart (the non-kept end components)."""
        return self.rate > 0

    def expected_next(self, h: np.ndarray) -> np.ndarray:
        """``(N, A)``: ``sum_s' P_a(s, s') h(s')`` under the repaired model."""
        out = np.asarray(self.stacked @ h).reshape(self.n_actions, self.n_states).T
        if self.rate.any():
            out = out + self.rate[:, None] * float(self.restart @ h)
        return out

    def transitions(self) -> Transitions:
        """The repaired model with its restart rows written out (for checks; may be dense)."""
        if not self.rate.any():
            return self.P
        extra = np.outer(self.rate, self.restart)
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

    def factor(self, pi: np.ndarray) -> PoissonFactor:
        """The LU of the bordered system of the policy ``pi`` ``(N, A)`` (module docstring).

        ``B^{-1} [r_pi, 0, 0]`` is the policy's evaluation ``(h, rho, z)``; ``B^{-T} e_rho``
        (``e_rho`` the unit vector at index ``N``) is its stationary distribution.
        """
        if self.pattern is not None:
            return PoissonFactor(self.pattern.matrix(pi), pi)
        n = self.n_states
        B = np.zeros((n + 2, n + 2))
        B[:n, :n] = np.eye(n) - self.policy_rows(pi)
        B[:n, n] = 1.0
        B[:n, n + 1] = -self.rate
        B[n, self.ref_state] = 1.0
        B[n + 1, :n] = self.restart
        B[n + 1, n + 1] = -1.0
        return PoissonFactor(B, pi)

    def solve(self, pi: np.ndarray, rhs: np.ndarray, *, transpose: bool = False) -> np.ndarray:
        """One solve with the bordered system of ``pi`` (or its transpose), ``(N + 2,)``."""
        return self.factor(pi).solve(rhs, transpose=transpose)

    def solve_transposed(
        self, pi: np.ndarray, rhs: np.ndarray, *, near: PoissonFactor | None = None
    ) -> np.ndarray:
        """``B(pi)^{-T} rhs``, by iterative refinement with ``near`` (the LU of a nearby
        policy, e.g. the last one of a solve) when it converges in a few steps, else by a
        fresh LU; exact to round-off either way."""
        if near is not None:
            y = near.solve(rhs, transpose=True)
            scale = 1.0 + float(np.max(np.abs(rhs)))
            for _ in range(REFINEMENT_STEPS):
                resid = rhs - self.transposed_product(pi, y)
                if np.max(np.abs(resid)) <= 1e-14 * scale * (1.0 + float(np.max(np.abs(y)))):
                    return y
                y = y + near.solve(resid, transpose=True)
        return self.factor(pi).solve(rhs, transpose=True)

    def transposed_next(self, weights: np.ndarray) -> np.ndarray:
        """``sum_a P_a^T weights[:, a]`` ``(N,)`` for ``weights`` ``(N, A)`` (restart rows
        excluded)."""
        return np.asarray(self.stacked.T @ weights.T.ravel()).ravel()

    def transposed_product(self, pi: np.ndarray, y: np.ndarray) -> np.ndarray:
        """``B(pi)^T y`` for ``y`` ``(N + 2,)`` (one product, no matrix formed)."""
        n = self.n_states
        yh = y[:n]
        top = yh - self.transposed_next(pi * yh[:, None]) + self.restart * y[n + 1]
        top[self.ref_state] += y[n]
        return np.concatenate([top, [yh.sum(), -(self.rate @ yh) - y[n + 1]]])
