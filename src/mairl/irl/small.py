"""Small programs without value variables: ``v = G^{-1} Phi w`` substituted, solved dense.

For a few hundred states the value vector can be eliminated: with ``H = G^{-1} Phi``
(``G^{-1}`` itself for the table form; one dense inverse of ``G``) every margin row becomes
``t_s - (P_pi(s) - P_a(s)) H w <= 0``, a dense row in the reward parameters only. What
remains is the program of :mod:`mairl.irl.highs_backend` without its ``N`` value rows and
columns (the bounds on ``v`` there are implied):

* columns ``p, q`` (``w = p - q``, each in ``[0, theta_max]``; ``q = 0`` with known
  signs), ``t`` (one per constrained state), ``xi`` (slacks, soft constraints with a
  positive penalty), ``z`` (Linf);
* rows: the margin rows, ``t_s + xi_s >= 0``, ``p_j + q_j - z <= 0``, ``sum_j p_j = 1``.

:func:`mairl.irl.dense_simplex.dual_simplex` solves it from a basis like the sparse
path's (``t`` basic, one margin row per state tight: the tightest at the start point; the
reward columns put at whichever bound keeps the basis dual feasible), and
:func:`solve_small` accepts the answer only if it carries its own proof of optimality
(primal feasible, and a dual bound equal to its objective); otherwise it returns ``None``
and the caller solves the sparse program instead. The joint form (eq. 17) and the L2
regulariser (a QP) are not handled here.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from numba import njit

from mairl.irl.dense_simplex import OPTIMAL, certificate_gap, dual_simplex, vertex
from mairl.irl.problem import IRLProblem

PRIMAL_TOL = 1e-9
DUAL_TOL = 1e-9
PIVOT_TOL = 1e-9
# The answer is accepted when the proof holds to this (relative to max(1, |objective|)).
CERTIFICATE_TOL = 1e-8


@dataclass(frozen=True)
class SmallSolution:
    """The reward parameters ``w`` (``theta`` for the table form), the values ``v``, the
    program's optimal value (as a maximum) and the simplex iterations."""

    params: np.ndarray
    v: np.ndarray
    objective: float
    iterations: int
    solver_time: float


@dataclass(frozen=True)
class DenseProgram:
    """``min cost.x``, ``lo <= (x, A x) <= hi``; ``t_col``: the first ``t`` column,
    ``first_rows``: each constrained state's first margin row (its block of ``n_alt``; ``t_s``
    starts basic in the block's tightest row),
    ``owner``: ``(rows,)`` the constrained state whose ``t`` each row holds (``-1``: none),
    ``n_alt``: margin rows per constrained state (the first ``n_d * n_alt`` rows);
    ``opposite_pairs``: column ``q_j`` is ``-p_j``'s wherever ``q_j`` can move (not with
    the Linf rows ``p_j + q_j <= z``), so the simplex stores one column for both."""

    A: np.ndarray
    cost: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    n_params: int
    t_col: int
    first_rows: np.ndarray
    owner: np.ndarray
    n_alt: int
    opposite_pairs: bool


def build_dense(
    problem: IRLProblem,
    H: np.ndarray,
    *,
    regularizer: str,
    lam: float,
    theta_max: float,
    slack_penalty: float,
    margin_cap: float,
    state_weights: np.ndarray | None,
    known_signs: bool,
) -> DenseProgram:
    """The eliminated program for ``H = G^{-1} Phi`` ``(N, K)`` (see the module docstring)."""
    k = H.shape[1]
    n_d = problem.constrained.size
    n_alt = problem.n_actions - 1
    hard = math.isinf(slack_penalty)
    n_xi = n_d if (not hard and slack_penalty > 0) else 0
    has_z = regularizer in ("linf", "l1+linf")
    weight = np.ones(n_d) if state_weights is None else state_weights[problem.constrained]
    margin = _sparse_rows_times(problem.diff_dense, H)  # (P_pi(s) - P_a(s)) G^{-1} Phi
    A, cost, lo, hi, owner = _assemble(
        margin,
        weight,
        n_alt,
        lam if regularizer in ("l1", "l1+linf") else 0.0,
        lam if has_z else -1.0,
        theta_max,
        slack_penalty if n_xi else -1.0,
        0.0 if hard else -np.inf,
        margin_cap,
        known_signs,
    )
    t0 = 2 * k
    states = np.arange(n_d)
    return DenseProgram(A, cost, lo, hi, k, t0, states * n_alt, owner, n_alt, not has_z)


@njit(cache=True)
def _values_matrix(p_pi: np.ndarray, eps: float, phi: np.ndarray) -> np.ndarray:
    """``H = G^{-1} Phi`` with ``G = I - (1 - eps) P_pi`` (``Phi = I`` when ``phi`` is
    empty): ``v = H w``. Through the inverse in both cases, so that identity features give
    the table form's program entry for entry (and the same vertex when optima tie)."""
    g = (eps - 1.0) * p_pi
    for i in range(g.shape[0]):
        g[i, i] += 1.0
    inverse = np.ascontiguousarray(np.linalg.inv(g))  # numba returns it column-major
    return inverse if phi.size == 0 else inverse @ phi


@njit(cache=True)
def _sparse_rows_times(D: np.ndarray, H: np.ndarray) -> np.ndarray:
    """``D @ H`` skipping the zeros of ``D`` (a difference row holds two rows' successors):
    measured 0.065 ms against BLAS' 0.099 ms on the 5-successor 81-state MDP, 0.073 ms
    against 0.099 ms on the traffic-like one (up to 32 of 81 entries); ``H`` row-major."""
    m, n = D.shape
    k = H.shape[1]
    out = np.zeros((m, k))
    for i in range(m):
        for j in range(n):
            a = D[i, j]
            if a != 0.0:
                for c in range(k):
                    out[i, c] += a * H[j, c]
    return out


@njit(cache=True)
def _assemble(
    margin: np.ndarray,
    weight: np.ndarray,
    n_alt: int,
    l1: float,
    linf: float,
    theta_max: float,
    penalty: float,
    t_lower: float,
    margin_cap: float,
    known_signs: bool,
):  # -> (A, cost, lo, hi, owner)
    """The dense program's arrays (see the module docstring for its columns and rows).

    ``l1``: the cost of ``p`` and ``q``; ``linf < 0``: no ``z`` column (else its cost);
    ``penalty < 0``: no slacks ``xi`` (else their cost per unit weight); ``t_lower``: 0
    for hard constraints, ``-inf`` for soft ones.
    """
    n_m, k = margin.shape
    n_d = weight.size
    n_xi = n_d if penalty >= 0 else 0
    n_z = 1 if linf >= 0 else 0
    t0 = 2 * k
    xi0 = t0 + n_d
    z_col = xi0 + n_xi
    n_cols = z_col + n_z
    n_rows = n_m + n_xi + k * n_z + int(known_signs)
    A = np.zeros((n_rows, n_cols))
    owner = np.full(n_rows, -1, dtype=np.int64)
    for i in range(n_m):  # margin rows: t_s - M w <= 0, w = p - q
        s = i // n_alt
        for j in range(k):
            A[i, j] = -margin[i, j]
            A[i, k + j] = margin[i, j]
        A[i, t0 + s] = 1.0
        owner[i] = s
    row = n_m
    for s in range(n_xi):  # slack rows: t_s + xi_s >= 0
        A[row + s, t0 + s] = 1.0
        A[row + s, xi0 + s] = 1.0
        owner[row + s] = s
    row += n_xi
    if n_z:
        for j in range(k):  # Linf rows: p_j + q_j - z <= 0
            A[row + j, j] = 1.0
            A[row + j, k + j] = 1.0
            A[row + j, z_col] = -1.0
        row += k
    if known_signs:  # sum_j p_j = 1
        A[row, :k] = 1.0
    cost = np.zeros(n_cols)
    cost[:t0] = l1
    cost[t0:xi0] = -weight
    if n_xi:
        cost[xi0:z_col] = penalty * weight
    if n_z:
        cost[z_col] = linf
    lo = np.zeros(n_cols + n_rows)
    hi = np.zeros(n_cols + n_rows)
    hi[:t0] = theta_max
    if known_signs:
        hi[k:t0] = 0.0  # q = 0: w = p
    lo[t0:xi0] = t_lower
    hi[t0:xi0] = margin_cap
    hi[xi0:n_cols] = np.inf  # xi, z >= 0
    lo[n_cols : n_cols + n_m] = -np.inf  # margin rows <= 0
    hi[n_cols + n_m : n_cols + n_m + n_xi] = np.inf  # slack rows >= 0
    lo[n_cols + n_m + n_xi : n_cols + n_m + n_xi + k * n_z] = -np.inf
    if known_signs:
        lo[-1] = hi[-1] = 1.0
    return A, cost, lo, hi, owner


@njit(cache=True)
def _tableau(
    A: np.ndarray, n_pairs: int, t0: int, first: np.ndarray, owner: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``(T, basic, slot)`` for ``t_s`` basic in row ``first[s]`` (its coefficient there
    is 1) and every other row's slack basic; row ``i`` holds ``t_{owner[i]}`` with
    coefficient ``A[i, t0 + owner[i]]`` (``owner[i] = -1``: none). Slot ``j <
    n_pairs`` holds the pair ``p_j, q_j`` (opposite columns): the ``q`` columns
    ``n_pairs .. 2 n_pairs`` are not stored."""
    n_rows, n_cols = A.shape
    n_d = first.size
    other = np.concatenate(
        (np.arange(n_pairs), np.arange(2 * n_pairs, t0), np.arange(t0 + n_d, n_cols))
    )
    n_x = other.size
    T = np.zeros((n_rows, n_x + n_d))
    for i in range(n_rows):
        s = owner[i]
        if s >= 0 and first[s] == i:  # t_s = r_i - A_i,x x
            for j in range(n_x):
                T[i, j] = -A[i, other[j]]
            T[i, n_x + s] = 1.0
        elif s >= 0:  # r_i = A_i,x x + a (r_f - A_f,x x)
            a = A[i, t0 + s]
            f = first[s]
            for j in range(n_x):
                T[i, j] = A[i, other[j]] - a * A[f, other[j]]
            T[i, n_x + s] = a
        else:
            for j in range(n_x):
                T[i, j] = A[i, other[j]]
    basic = n_cols + np.arange(n_rows)
    for s in range(n_d):
        basic[first[s]] = t0 + s
    slot = np.empty(n_x + n_d, dtype=np.int64)
    slot[:n_x] = other
    slot[n_x:] = n_cols + first
    return T, basic, slot


@dataclass
class _Start:
    """A dual feasible starting basis in :func:`dual_simplex`'s terms."""

    TD: np.ndarray
    TS: np.ndarray
    d: np.ndarray
    basic: np.ndarray
    slot: np.ndarray
    paired: np.ndarray
    partner: np.ndarray
    cost: np.ndarray
    at_upper: np.ndarray

    def vertex(self, prog: DenseProgram) -> np.ndarray:
        return vertex(
            self.TD, self.TS, self.basic, self.slot, self.paired, self.partner, self.at_upper,
            prog.lo, prog.hi,
        )  # fmt: skip


def _start(prog: DenseProgram) -> _Start | None:
    """The starting tableau: ``t_s`` basic in its state's tightest margin row (see
    :func:`_tightest_rows`), every other row's slack basic, each other variable at the
    bound its reduced cost asks for. ``None`` if some variable would need an infinite
    bound (no dual feasible start)."""
    first = prog.first_rows
    if first.size:
        first = _tightest_rows(
            prog.A, prog.cost, prog.hi, prog.n_params, prog.t_col, first, prog.n_alt
        )
    k = prog.n_params if prog.opposite_pairs else 0
    out = _prepare(prog.A, prog.cost, prog.lo, prog.hi, k, prog.t_col, first, prog.owner, DUAL_TOL)
    return None if out is None else _Start(*out)


@njit(cache=True)
def _tightest_rows(
    A: np.ndarray,
    cost: np.ndarray,
    hi: np.ndarray,
    k: int,
    t0: int,
    first: np.ndarray,
    n_alt: int,
) -> np.ndarray:
    """Each state's margin row that is tightest where the start puts the reward columns.

    With ``t_s`` basic in rows ``F`` the reduced costs are ``cost + c_t A[F]``: each ``p_j``
    (``q_j``) sits at ``theta_max`` where its reduced cost is negative. Starting ``t_s`` in
    the row that is tightest at that point saves about a quarter of the iterations on
    81-state programs (measured over 18 programs: 2,596 -> 1,971).
    """
    n_d = first.size
    x = np.zeros(k)
    for j in range(k):
        d = cost[j]
        for s in range(n_d):
            d -= cost[t0 + s] * A[first[s], j]
        d_q = cost[k + j] - d + cost[j]  # the q column is -p's in the margin rows
        x[j] = (hi[j] if d < 0 else 0.0) - (hi[k + j] if d_q < 0 else 0.0)
    out = np.empty(n_d, dtype=np.int64)
    for s in range(n_d):
        best, pick = -np.inf, s * n_alt
        for a in range(n_alt):
            i = s * n_alt + a
            val = 0.0
            for j in range(k):
                val += A[i, j] * x[j]  # rows read t_s - M w <= 0: the largest binds
            if val > best:
                best, pick = val, i
        out[s] = pick
    return out


@njit(cache=True)
def _prepare(
    A: np.ndarray,
    cost0: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    k: int,
    t0: int,
    first: np.ndarray,
    owner: np.ndarray,
    dtol: float,
):  # -> tuple of the _Start fields, or None
    n_rows, n_cols = A.shape
    T, basic, slot = _tableau(A, k, t0, first, owner)
    n_var = n_cols + n_rows
    cost = np.zeros(n_var)
    cost[:n_cols] = cost0
    m, n_slots = T.shape
    d = np.empty(n_slots)
    for j in range(n_slots):
        d[j] = cost[slot[j]]
    for i in range(m):
        c = cost[basic[i]]
        if c != 0.0:
            for j in range(n_slots):
                d[j] += c * T[i, j]
    partner = np.full(n_var, -1, dtype=np.int64)
    paired = np.zeros(n_slots, dtype=np.bool_)
    for j in range(k):
        partner[j], partner[k + j] = k + j, j
        paired[j] = True
    at_upper = np.zeros(n_var, dtype=np.bool_)
    for j in range(n_slots + k):
        if j < n_slots:
            v, dv = slot[j], d[j]
        else:  # the q of pair j - n_slots
            v = k + j - n_slots
            dv = cost[j - n_slots] + cost[v] - d[j - n_slots]
        up_ok, lo_ok = np.isfinite(hi[v]), np.isfinite(lo[v])
        if (dv < -dtol and not up_ok) or (dv > dtol and not lo_ok):
            return None
        at_upper[v] = up_ok and (dv < 0 or not lo_ok)
    n_dense = n_slots - first.size  # the reward (and xi, z) columns; then the margin slacks
    TD = np.ascontiguousarray(T[:, :n_dense])
    TS = np.ascontiguousarray(T[:, n_dense:].T)
    return TD, TS, d, basic, slot, paired, partner, cost, at_upper


def solve_dense(
    prog: DenseProgram, *, max_iter: int | None = None
) -> tuple[np.ndarray, int, float] | None:
    """``(x, iterations, min value)`` of ``prog`` by the dense dual simplex, or ``None``
    when it fails or its answer does not prove itself optimal."""
    start = _start(prog)
    if start is None:
        return None
    n_rows, n_cols = prog.A.shape
    limit = 20 * (n_rows + n_cols) if max_iter is None else max_iter
    st = start
    status, iters = dual_simplex(
        st.TD, st.TS, st.d, st.basic, st.slot, st.paired, st.partner, st.cost, st.at_upper,
        prog.lo, prog.hi, limit, PRIMAL_TOL, DUAL_TOL, PIVOT_TOL,
    )  # fmt: skip
    if status != OPTIMAL:
        return None
    z = st.vertex(prog)
    x = z[:n_cols]
    y = np.zeros(n_rows)
    slack = st.slot >= n_cols
    y[st.slot[slack] - n_cols] = -st.d[slack]
    if not _proven(prog, x, y):
        # Hundreds of rank-one updates leave rounding in the tableau: recompute the
        # vertex and its duals from the final basis and the original rows, then check again.
        x, y = _basis_solution(prog, st.basic, z)
        if not _proven(prog, x, y):
            return None
    return x, iters, float(prog.cost @ x)


def _proven(prog: DenseProgram, x: np.ndarray, y: np.ndarray) -> bool:
    scale = max(1.0, abs(float(prog.cost @ x)))
    violation, gap = certificate_gap(prog.A, prog.cost, prog.lo, prog.hi, x, y)
    return violation <= CERTIFICATE_TOL * scale and abs(gap) <= CERTIFICATE_TOL * scale


def _basis_solution(
    prog: DenseProgram, basic: np.ndarray, z: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """The basis' vertex and row duals from the original rows: the basic columns solve
    the rows whose slack is nonbasic (as many as there are basic columns)."""
    A, cost = prog.A, prog.cost
    n_cols = A.shape[1]
    cols = np.sort(basic[basic < n_cols])
    tight = np.setdiff1d(np.arange(A.shape[0]), basic[basic >= n_cols] - n_cols)
    x = z[:n_cols].copy()
    y = np.zeros(A.shape[0])
    if cols.size:
        fixed = np.ones(n_cols, dtype=bool)
        fixed[cols] = False
        kernel = A[np.ix_(tight, cols)]
        rhs = z[n_cols + tight] - A[np.ix_(tight, np.flatnonzero(fixed))] @ x[fixed]
        try:
            x[cols] = np.linalg.solve(kernel, rhs)
            y[tight] = np.linalg.solve(kernel.T, -cost[cols])
        except np.linalg.LinAlgError:
            pass  # singular: the check fails and the caller falls back
    return x, y


def solve_small(
    problem: IRLProblem,
    *,
    regularizer: str,
    lam: float,
    eps: float,
    theta_max: float,
    slack_penalty: float,
    margin_cap: float,
    features: sp.csr_matrix | None,
    state_weights: np.ndarray | None,
    known_signs: bool,
) -> SmallSolution | None:
    """The program by elimination and the dense dual simplex; ``None`` if that did not
    give a proven optimum (then solve the sparse program)."""
    started = time.perf_counter()
    phi = np.zeros((0, 0)) if features is None else features.toarray()
    try:
        H = _values_matrix(problem.p_pi_dense, eps, phi)
    except np.linalg.LinAlgError:
        return None  # G is never singular for eps > 0; leave any surprise to the sparse path
    prog = build_dense(
        problem,
        H,
        regularizer=regularizer,
        lam=lam,
        theta_max=theta_max,
        slack_penalty=slack_penalty,
        margin_cap=margin_cap,
        state_weights=state_weights,
        known_signs=known_signs,
    )
    out = solve_dense(prog)
    if out is None:
        return None
    x, iters, value = out
    k = prog.n_params
    params = x[:k] - x[k : 2 * k]
    v = H @ params
    return SmallSolution(params, v, -value, iters, time.perf_counter() - started)
