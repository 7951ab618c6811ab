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
(slacks) ``t_s + xi_s >= 0``; (Linf) ``p_j + q_j - z <= 0``. Under hard constraints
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
    """``min c.x + 0.5 x.Hx`` s.t. ``row_lower <= A x <= row_upper``, ``lower <= x <= upper``."""

    layout: ColumnLayout
    cost: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    matrix: sp.csc_matrix
    row_lower: np.ndarray
    row_upper: np.ndarray
    hessian: sp.csc_matrix | None
    weights: np.ndarray | None = None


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
) -> SparseProgram:
    """Assemble the sparse program (see the module docstring) without Python loops over states.

    ``state_weights``: ``(N,)`` normalised weights of the states' objective terms (the
    margin ``t_s`` and its slack), or ``None`` for weight 1. The defaults
    (``slack_penalty = margin_cap = inf``, no features, no weights) build the paper's
    program exactly as it has always been built.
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

    eye = sp.identity(n, format="csr", dtype=np.float64)
    eye_k = eye if features is None else sp.identity(k, format="csr", dtype=np.float64)
    # The parameter block as it appears in the value rows: the coefficient of theta = Phi w.
    phi = eye if features is None else features
    theta_block = sp.hstack([phi, -phi]) if split else phi
    param_block = sp.hstack([eye_k, -eye_k]) if split else eye_k
    g = problem.conditioning_matrix(eps)
    n_k = n_d * n_alt
    # Margin row k belongs to constrained state k // (A - 1): t selector.
    t_select = sp.csr_matrix(
        (np.ones(n_k), (np.arange(n_k), np.repeat(np.arange(n_d), n_alt))), shape=(n_k, n_d)
    )

    def zeros(r: int, c: int) -> sp.csr_matrix:
        return sp.csr_matrix((r, c))

    n_theta = lay.n_theta_cols
    n_cmp_cols = n_comp * k
    z_cols = int(has_z)

    def row(*parts: sp.spmatrix, xi: sp.spmatrix | None = None) -> list[sp.spmatrix]:
        """One block row (parameters, components, v, t, z); the slack block sits
        before z and exists only when the program has slacks."""
        if not n_slack:
            return list(parts)
        return [*parts[:4], xi if xi is not None else zeros(parts[0].shape[0], n_slack), parts[4]]

    blocks = [row(-theta_block, zeros(n, n_cmp_cols), g, zeros(n, n_d), zeros(n, z_cols))]
    row_lo = [np.zeros(n)]
    row_hi = [np.zeros(n)]
    if weights is not None and n_comp:
        mix = sp.hstack([w * eye_k for w in weights])
        blocks.append(row(param_block, -mix, zeros(k, n), zeros(k, n_d), zeros(k, z_cols)))
        row_lo.append(np.zeros(k))
        row_hi.append(np.zeros(k))
    blocks.append(
        row(
            zeros(n_k, n_theta), zeros(n_k, n_cmp_cols), -problem.diff, t_select, zeros(n_k, z_cols)
        )
    )
    row_lo.append(np.full(n_k, -inf))
    row_hi.append(np.zeros(n_k))
    if n_slack:
        eye_d = sp.identity(n_d, format="csr", dtype=np.float64)
        blocks.append(
            row(
                zeros(n_d, n_theta),
                zeros(n_d, n_cmp_cols),
                zeros(n_d, n),
                eye_d,
                zeros(n_d, z_cols),
                xi=eye_d,
            )
        )
        row_lo.append(np.zeros(n_d))
        row_hi.append(np.full(n_d, inf))
    if has_z:
        blocks.append(
            row(
                sp.hstack([eye_k, eye_k]),
                zeros(k, n_cmp_cols),
                zeros(k, n),
                zeros(k, n_d),
                sp.csr_matrix(-np.ones((k, 1))),
            )
        )
        row_lo.append(np.full(k, -inf))
        row_hi.append(np.zeros(k))
    matrix = sp.csc_matrix(sp.bmat(blocks, format="csr"))
    matrix.eliminate_zeros()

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
        diag = np.zeros(lay.n_cols)
        diag[:k] = 2.0 * lam
        hessian = sp.csc_matrix(sp.diags(diag))
        hessian.eliminate_zeros()
    return SparseProgram(
        lay,
        cost,
        lower,
        upper,
        matrix,
        np.concatenate(row_lo),
        np.concatenate(row_hi),
        hessian,
        weights,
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
    n, n_d, n_alt = lay.n_states, lay.n_margins, lay.n_alternatives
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
    n_eq = n + (k if lay.n_components else 0)
    row[:n_eq] = 0  # equality rows: nonbasic
    row[n_eq + np.arange(n_d) * n_alt] = 2  # first alternative's margin row is tight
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
