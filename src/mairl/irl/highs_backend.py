"""Sparse LP/QP of eq. 17/18 and its family, with value variables, solved by HiGHS.

Columns (in this order):

* the reward parameters ``w``: ``theta`` itself for the table form, or the feature
  weights with ``theta = Phi w``; in ``[-theta_max, theta_max]`` for L2, otherwise split
  as ``w = p - q`` with ``p, q`` in ``[0, theta_max]`` so that ``|w_j| = p_j + q_j`` at an
  optimum without extra rows (for ``lam > 0``; with ``lam = 0`` only ``w`` matters);
* (joint form only) the components' parameters, ``M * K`` columns in
  ``[-theta_max, theta_max]``;
* the values ``v`` (free), ``N`` columns;
* the margins ``t``, one per constrained state: ``t >= 0`` under hard constraints,
  free otherwise, and ``t <= margin_cap``;
* (soft constraints with a positive penalty) the slacks ``xi >= 0``, one per constrained
  state;
* (Linf) one bound ``z >= 0`` on ``max_j |w_j|``.

Rows: ``G v - Phi w = 0``; (joint) ``w - sum_i c_i w_i = 0``;
``t_s - (P_pi(s) - P_a(s)) v <= 0`` for every constrained ``s`` and ``a != pi(s)``;
(slacks) ``t_s + xi_s >= 0``; (Linf) ``p_j + q_j - z <= 0``; (known signs) ``sum_j w_j = 1``
with every ``w_j >= 0`` (``q = 0``). Under hard constraints
``t_s >= 0`` makes the margin rows enforce ``(P_pi(s) - P_a(s)) v >= 0``; no duplicate
rows are needed. HiGHS minimises ``lam * R(w) - sum_s c_s (t_s - slack_penalty * xi_s)``
(``c_s`` the state weights, 1 by default), the negation of the family's objective (so
``xi_s = max(0, -t_s)`` at an optimum).
"""

from __future__ import annotations

import math
import os
import sys
import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from mairl.errors import SolverError, ValidationError
from mairl.irl.problem import IRLProblem, feature_scale


@dataclass(frozen=True)
class ColumnLayout:
    """Where each block of variables sits in the column vector.

    ``n_params`` is ``K`` (the number of features), or ``n_states`` for the table form.
    """

    n_states: int
    split: bool
    n_components: int
    n_margins: int
    has_z: bool
    n_alternatives: int = 1
    n_params: int | None = None
    n_slacks: int = 0

    @property
    def n_weights(self) -> int:
        return self.n_states if self.n_params is None else self.n_params

    @property
    def n_theta_cols(self) -> int:
        return 2 * self.n_weights if self.split else self.n_weights

    @property
    def components_start(self) -> int:
        return self.n_theta_cols

    @property
    def v_start(self) -> int:
        return self.components_start + self.n_components * self.n_weights

    @property
    def t_start(self) -> int:
        return self.v_start + self.n_states

    @property
    def slack_start(self) -> int:
        return self.t_start + self.n_margins

    @property
    def n_cols(self) -> int:
        return self.slack_start + self.n_slacks + int(self.has_z)

    def theta(self, x: np.ndarray) -> np.ndarray:
        """The reward parameters: ``theta`` (table form) or the feature weights ``w``."""
        k = self.n_weights
        return x[:k] - x[k : 2 * k] if self.split else x[:k].copy()

    def components(self, x: np.ndarray) -> np.ndarray:
        block = x[self.components_start : self.v_start]
        return block.reshape(self.n_components, self.n_weights).copy()

    def values(self, x: np.ndarray) -> np.ndarray:
        return x[self.v_start : self.t_start].copy()


@dataclass(frozen=True)
class SparseProgram:
    """``min c.x + 0.5 x.Hx`` s.t. ``row_lower <= A x <= row_upper``, ``lower <= x <= upper``.

    ``margin_rows``: ``(R,)`` the difference rows of the problem (indices into
    ``IRLProblem.diff``) that the program's margin rows hold, in order; ``None``: all of
    them (the full program).
    """

    layout: ColumnLayout
    cost: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    matrix: sp.csc_matrix
    row_lower: np.ndarray
    row_upper: np.ndarray
    hessian: sp.csc_matrix | None
    weights: np.ndarray | None = None
    margin_rows: np.ndarray | None = None

    @property
    def n_eq_rows(self) -> int:
        """The equality rows at the top: the value rows and (joint form) the combination rows."""
        lay = self.layout
        return lay.n_states + (lay.n_weights if lay.n_components else 0)

    def tight_margin_rows(self) -> np.ndarray:
        """Row index of each constrained state's first margin row (tight in the initial basis)."""
        n_alt = self.layout.n_alternatives
        if self.margin_rows is None:
            return self.n_eq_rows + np.arange(self.layout.n_margins) * n_alt
        owner = self.margin_rows // n_alt
        _, first = np.unique(owner, return_index=True)
        return self.n_eq_rows + first


def _shifted(m: sp.spmatrix, row0: int, col0: int, scale: float = 1.0) -> tuple[np.ndarray, ...]:
    """The entries of ``scale * m`` placed at offset ``(row0, col0)``, as COO arrays."""
    if not (sp.isspmatrix_csr(m) and m.has_canonical_format):
        m = sp.csr_matrix(m, copy=True)
        m.sum_duplicates()
    rows = np.repeat(np.arange(row0, row0 + m.shape[0], dtype=np.int64), np.diff(m.indptr))
    vals = m.data if scale == 1.0 else scale * m.data
    return rows, m.indices.astype(np.int64) + col0, vals


def _identity(n: int, row0: int, col0: int, value: float = 1.0) -> tuple[np.ndarray, ...]:
    idx = np.arange(n, dtype=np.int64)
    return idx + row0, idx + col0, np.full(n, value)


def _csc_from_entries(
    rows: np.ndarray, cols: np.ndarray, vals: np.ndarray, shape: tuple[int, int]
) -> sp.csc_matrix:
    """The CSC matrix of distinct ``(row, col)`` entries, zeros dropped, sorted indices."""
    keep = vals != 0
    rows, cols, vals = rows[keep], cols[keep], vals[keep]
    order = np.lexsort((rows, cols))
    indptr = np.zeros(shape[1] + 1, dtype=np.int64)
    np.cumsum(np.bincount(cols, minlength=shape[1]), out=indptr[1:])
    return sp.csc_matrix((vals[order], rows[order], indptr), shape=shape)


def build_program(
    problem: IRLProblem,
    *,
    regularizer: str,
    lam: float,
    eps: float,
    theta_max: float,
    weights: np.ndarray | None = None,
    slack_penalty: float = math.inf,
    margin_cap: float = math.inf,
    features: sp.csr_matrix | None = None,
    state_weights: np.ndarray | None = None,
    margin_rows: np.ndarray | None = None,
    known_signs: bool = False,
) -> SparseProgram:
    """Assemble the sparse program (see the module docstring) without Python loops over states.

    ``known_signs``: every reward parameter ``w_j >= 0`` and ``sum_j w_j = 1`` (one more
    row, the last); see :func:`mairl.irl.solve`.

    ``state_weights``: ``(N,)`` normalised weights of the states' objective terms (the
    margin ``t_s`` and its slack), or ``None`` for weight 1. ``margin_rows``: ``(R,)``
    indices of the difference rows to state as margin rows (constraint generation's
    working set; every constrained state needs at least one), ``None`` for all of them.
    The matrix is assembled from coordinate lists in one conversion; the defaults build
    the paper's program exactly (same entries, same order) as it has always been built.
    """
    n = problem.n_states
    n_d = problem.constrained.size
    n_alt = problem.n_actions - 1
    split = regularizer != "l2"
    has_z = regularizer in ("linf", "l1+linf")
    n_comp = 0 if weights is None else weights.size
    hard = math.isinf(slack_penalty)
    n_slack = n_d if (not hard and slack_penalty > 0) else 0
    k = n if features is None else features.shape[1]
    lay = ColumnLayout(
        n, split, n_comp, n_d, has_z, n_alt, None if features is None else k, n_slack
    )
    inf = np.inf
    if margin_rows is None:
        diff = problem.diff
        owner = np.repeat(np.arange(n_d, dtype=np.int64), n_alt)
    else:
        margin_rows = np.asarray(margin_rows, dtype=np.int64)
        diff = problem.diff[margin_rows]
        owner = margin_rows // n_alt
    n_m = owner.size
    z_col = lay.n_cols - 1

    parts: list[tuple[np.ndarray, ...]] = []
    # Value rows: G v - Phi (p - q) = 0 (or G v - Phi w = 0).
    if features is None:
        parts.append(_identity(n, 0, 0, -1.0))
        if split:
            parts.append(_identity(n, 0, k))
    else:
        parts.append(_shifted(features, 0, 0, -1.0))
        if split:
            parts.append(_shifted(features, 0, k))
    parts.append(_shifted(problem.conditioning_matrix(eps), 0, lay.v_start))
    row0 = n
    if n_comp:
        # Combination rows: (p - q) - sum_i c_i w_i = 0.
        parts.append(_identity(k, row0, 0))
        if split:
            parts.append(_identity(k, row0, k, -1.0))
        for i, w in enumerate(weights):  # M components, not states
            parts.append(_identity(k, row0, lay.components_start + i * k, -float(w)))
        row0 += k
    # Margin rows: t_s - (P_pi(s) - P_a(s)) v <= 0.
    parts.append(_shifted(diff, row0, lay.v_start, -1.0))
    parts.append((np.arange(n_m, dtype=np.int64) + row0, owner + lay.t_start, np.ones(n_m)))
    margin_start = row0
    row0 += n_m
    if n_slack:
        # Slack rows: t_s + xi_s >= 0.
        parts.append(_identity(n_d, row0, lay.t_start))
        parts.append(_identity(n_d, row0, lay.slack_start))
        row0 += n_d
    linf_start = row0
    if has_z:
        # Linf rows: p_j + q_j - z <= 0.
        parts.append(_identity(k, row0, 0))
        parts.append(_identity(k, row0, k))
        parts.append((np.arange(k, dtype=np.int64) + row0, np.full(k, z_col), -np.ones(k)))
        row0 += k
    if known_signs:
        # Normalisation row: sum_j p_j = 1 (q = 0 below), or sum_j w_j = 1.
        parts.append((np.full(k, row0, dtype=np.int64), np.arange(k, dtype=np.int64), np.ones(k)))
        row0 += 1
    rows, cols, vals = (np.concatenate(x) for x in zip(*parts, strict=True))
    matrix = _csc_from_entries(rows, cols, vals, (row0, lay.n_cols))

    row_lo = np.zeros(row0)
    row_hi = np.zeros(row0)
    row_lo[margin_start : margin_start + n_m] = -inf
    if n_slack:
        row_hi[margin_start + n_m : margin_start + n_m + n_d] = inf
    if has_z:
        row_lo[linf_start : linf_start + k] = -inf
    if known_signs:
        row_lo[-1] = row_hi[-1] = 1.0

    n_theta = lay.n_theta_cols
    cost = np.zeros(lay.n_cols)
    lower = np.full(lay.n_cols, -inf)
    upper = np.full(lay.n_cols, inf)
    if split:
        lower[:n_theta] = 0.0
        upper[:n_theta] = theta_max
        if regularizer in ("l1", "l1+linf"):
            cost[:n_theta] = lam
    else:
        lower[:k] = -theta_max
        upper[:k] = theta_max
    if known_signs:
        if split:
            upper[k:n_theta] = 0.0  # q = 0: w = p
        else:
            lower[:k] = 0.0
    lower[lay.components_start : lay.v_start] = -theta_max
    upper[lay.components_start : lay.v_start] = theta_max
    # |v| <= max|theta| / eps is implied (||G^{-1}||_inf = 1 / eps); stating it keeps every
    # column boxed, which the interior-point solver needs on large problems.
    v_bound = theta_max / eps if features is None else theta_max * feature_scale(features) / eps
    lower[lay.v_start : lay.t_start] = -v_bound
    upper[lay.v_start : lay.t_start] = v_bound
    weight = 1.0 if state_weights is None else state_weights[problem.constrained]
    cost[lay.t_start : lay.t_start + n_d] = -weight
    if hard:
        lower[lay.t_start : lay.t_start + n_d] = 0.0
    upper[lay.t_start : lay.t_start + n_d] = margin_cap
    if n_slack:
        cost[lay.slack_start : lay.slack_start + n_d] = slack_penalty * weight
        lower[lay.slack_start : lay.slack_start + n_d] = 0.0
    if has_z:
        cost[-1] = lam
        lower[-1] = 0.0
    hessian = None
    if regularizer == "l2" and lam > 0:
        # HiGHS minimises 0.5 x.Hx, so H = 2 lam on the parameter diagonal gives lam * ||w||^2.
        idx = np.arange(k)
        hessian = sp.csc_matrix((np.full(k, 2.0 * lam), (idx, idx)), shape=(lay.n_cols,) * 2)
    return SparseProgram(
        lay, cost, lower, upper, matrix, row_lo, row_hi, hessian, weights, margin_rows
    )


QP_REGULARIZATION = 1e-10

_banner_lock = threading.Lock()
_banner_shown = False


def _new_highs() -> Any:
    """A silent ``highspy.Highs``.

    HiGHS prints a copyright banner to the C stdout on the first construction in a
    process, before any option can be set; that one construction runs with file
    descriptor 1 pointed at ``/dev/null``.
    """
    global _banner_shown
    import highspy

    with _banner_lock:
        if not _banner_shown:
            _banner_shown = True
            try:
                sys.stdout.flush()
                saved = os.dup(1)
            except (OSError, ValueError):
                saved = None
            if saved is not None:
                devnull = os.open(os.devnull, os.O_WRONLY)
                try:
                    os.dup2(devnull, 1)
                    h = highspy.Highs()
                finally:
                    os.dup2(saved, 1)
                    os.close(saved)
                    os.close(devnull)
            else:
                h = highspy.Highs()
        else:
            h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    return h


def _set_initial_basis(h: Any, program: SparseProgram) -> None:
    """Start the simplex at theta = 0 with v, t basic and one tight margin row per state.

    The default slack basis spends about N pivots just bringing the free value variables
    into the basis; this basis is feasible (everything is 0) and roughly halves the
    iterations on traffic-sized problems. Block-triangular, hence non-singular:
    ``G`` for the value rows, ``-w_k I`` for the combination rows, ``I`` for ``t``; the
    slack rows ``t_s + xi_s >= 0`` (if any) are basic.
    """
    import highspy

    lay = program.layout
    n_d = lay.n_margins
    status = highspy.HighsBasisStatus
    lookup = [status.kLower, status.kBasic, status.kUpper]
    col = np.zeros(lay.n_cols, dtype=np.int8)  # 0: at lower bound
    col[lay.v_start : lay.t_start + n_d] = 1  # v and t basic (slacks xi: at 0)
    k = lay.n_weights
    if program.weights is not None:
        start = lay.components_start + int(np.argmax(program.weights)) * k
        col[start : start + k] = 1
    n_rows = program.matrix.shape[0]
    row = np.ones(n_rows, dtype=np.int8)
    row[: program.n_eq_rows] = 0  # equality rows: nonbasic
    row[program.tight_margin_rows()] = 2  # each state's first margin row is tight
    # Free v columns must not be "at lower"; they are basic. Bounds of the rest are finite.
    basis = highspy.HighsBasis()
    basis.col_status = [lookup[i] for i in col]
    basis.row_status = [lookup[i] for i in row]
    basis.valid = True
    basis.alien = False
    if h.setBasis(basis) != highspy.HighsStatus.kOk:
        raise SolverError("HiGHS rejected the initial basis", status="basis error")


@dataclass(frozen=True)
class ProgramSolution:
    x: np.ndarray
    objective: float
    status: str
    iterations: int
    solver_time: float


def solve_program(
    program: SparseProgram, options: Mapping[str, object] | None = None
) -> ProgramSolution:
    """Pass the program to HiGHS once and solve it; raise ``SolverError`` unless optimal.

    ``options`` are HiGHS option names and values, e.g. ``{"solver": "ipm"}`` or
    ``{"solver": "pdlp", "time_limit": 60.0}``.
    """
    import highspy

    h = _new_highs()
    chosen: dict[str, object] = {}
    if program.hessian is not None:
        # The QP solver's default regularisation (1e-7) shifts the optimum by ~1e-6
        # relative; 1e-10 keeps it stable and accurate (checked against Clarabel).
        chosen["qp_regularization_value"] = QP_REGULARIZATION
    else:
        # Every coefficient is a probability or +-1, so scaling the LP only
        # costs time; measured ~25% fewer simplex iterations without it.
        chosen["simplex_scale_strategy"] = 0
    chosen.update(options or {})
    for key, value in chosen.items():
        if h.setOptionValue(str(key), value) != highspy.HighsStatus.kOk:
            raise ValidationError(f"HiGHS rejected option {key!r} = {value!r}")
    m = program.matrix
    lay = program.layout
    common = (
        program.cost,
        program.lower,
        program.upper,
        program.row_lower,
        program.row_upper,
        m.indptr.astype(np.int32),
        m.indices.astype(np.int32),
        m.data,
    )
    colwise = int(highspy.MatrixFormat.kColwise)
    minimize = int(highspy.ObjSense.kMinimize)
    no_integrality = np.zeros(lay.n_cols, dtype=np.int32)  # all continuous
    n_rows = m.shape[0]
    if program.hessian is None:
        status = h.passModel(
            lay.n_cols, n_rows, m.nnz, colwise, minimize, 0.0, *common, no_integrality
        )
    else:
        q = program.hessian
        status = h.passModel(
            lay.n_cols,
            n_rows,
            m.nnz,
            q.nnz,
            colwise,
            int(highspy.HessianFormat.kTriangular),
            minimize,
            0.0,
            *common,
            q.indptr.astype(np.int32),
            q.indices.astype(np.int32),
            q.data,
            no_integrality,
        )
    if status == highspy.HighsStatus.kError:
        raise SolverError("HiGHS rejected the model (passModel error)", status="load error")
    if program.hessian is None and chosen.get("solver", "choose") in ("choose", "simplex"):
        _set_initial_basis(h, program)
    return run_loaded(h)


def run_loaded(h: Any) -> ProgramSolution:
    """Run a loaded HiGHS model (again, after rows were added, from its last basis) and read
    the solution; :class:`SolverError` naming the status unless it is optimal."""
    import highspy

    start = time.perf_counter()
    h.run()
    elapsed = time.perf_counter() - start
    model_status = h.getModelStatus()
    name = h.modelStatusToString(model_status)
    if model_status != highspy.HighsModelStatus.kOptimal:
        raise SolverError(f"HiGHS did not reach an optimal solution: status {name!r}", status=name)
    info = h.getInfo()
    x = np.asarray(h.getSolution().col_value, dtype=np.float64)
    iterations = (
        int(info.simplex_iteration_count)
        + int(info.ipm_iteration_count)
        + int(info.qp_iteration_count)
    )
    return ProgramSolution(
        x, float(info.objective_function_value), name.lower(), iterations, elapsed
    )
