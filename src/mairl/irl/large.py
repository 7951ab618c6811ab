"""Constraint generation for the program family; :func:`mairl.irl.solve` routes here.

:func:`mairl.irl.solve` uses :func:`solve_generated` when asked for
``method="generate"``; :func:`solve_large` is the older entry point for the paper's
program, kept for compatibility.

The full sparse program (:mod:`mairl.irl.highs_backend`) has one margin row
``t_s <= (P_pi(s) - P_a(s)) v`` per constrained state and alternative action, i.e.
``D * (A - 1)`` rows, most of them slack at the optimum. Constraint generation keeps a
*working set*: one row per state to start (the alternative whose transition row is
closest to the expert's, the likeliest to be tight), solves, evaluates every margin row
at the solution with one sparse product, adds the violated ones (all of them, or the
most violated per state) and re-solves, until no row is violated by more than ``tol``.
The last solution is optimal for a relaxation and feasible for the full program, so its
objective is the full program's optimum.

With HiGHS the model stays loaded between rounds and the new rows are appended
(``addRows``), so the dual simplex restarts from the previous optimal basis; Clarabel
(no warm start) re-solves the smaller program from scratch. Memory is linear in the
non-zeros: the difference rows, the working program and the solver's factorisation.
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from mairl.errors import SolverError, ValidationError
from mairl.irl.highs_backend import (
    ProgramSolution,
    SparseProgram,
    build_program,
    solve_program,
)
from mairl.irl.problem import IRLProblem, build_problem, regularizer_value, validate_options

LARGE_SOLVERS = ("auto", "highs", "highs-ipm", "highs-pdlp", "clarabel")
# Below this many states the dual simplex (vertex solutions, cheap warm starts) wins;
# above it Clarabel's direct sparse interior point does (see docs/notes/irl.md).
SIMPLEX_LIMIT = 2_000


@dataclass(frozen=True)
class LargeIRLResult:
    """Solution of eq. 18 by :func:`solve_large`.

    Attributes:
        theta, v: ``(N,)`` reward and values (``G v = theta``).
        margins: ``(N,)`` ``min_{a != pi(s)} (P_pi(s) - P_a(s)) v``; NaN where unconstrained.
        objective: eq. 18 at ``theta`` over *all* margin rows (regulariser included).
        solver: the backend used (``"highs"``, ``"highs-ipm"``, ``"highs-pdlp"``, ``"clarabel"``).
        method: ``"generate"`` or ``"full"``.
        rounds: solves performed (1 for ``"full"``).
        rows_used, rows_full: margin rows in the final working program / in the full one.
        max_violation: largest ``t_s - (P_pi(s) - P_a(s)) v`` over all rows at the end.
        solve_time: wall-clock seconds, building included.
        iterations: solver iterations summed over the rounds.
    """

    theta: np.ndarray
    v: np.ndarray
    margins: np.ndarray
    objective: float
    solver: str
    method: str
    rounds: int
    rows_used: int
    rows_full: int
    max_violation: float
    solve_time: float
    iterations: int


def choose_solver(n_states: int, *, regularizer: str = "l1") -> str:
    """The backend :func:`solve_large` uses for ``solver="auto"``: HiGHS' dual simplex up
    to :data:`SIMPLEX_LIMIT` states, Clarabel beyond, and Clarabel for every L2 problem
    (HiGHS' QP solver stalled on a 10 x 10 windy grid world in our runs)."""
    if regularizer == "l2":
        return "clarabel"
    return "highs" if n_states <= SIMPLEX_LIMIT else "clarabel"


def _initial_rows(problem: IRLProblem) -> np.ndarray:
    """One margin row per constrained state: the alternative closest (L1) to the expert."""
    n_alt = problem.n_actions - 1
    dist = np.asarray(abs(problem.diff).sum(axis=1)).ravel().reshape(-1, n_alt)
    return np.arange(dist.shape[0]) * n_alt + np.argmin(dist, axis=1)


def _margin_block(problem: IRLProblem, rows: np.ndarray, program: SparseProgram) -> sp.csr_matrix:
    """Rows ``t_s - (P_pi(s) - P_a(s)) v <= 0`` for the given difference-row indices."""
    lay = program.layout
    n_alt = problem.n_actions - 1
    diff = problem.diff[rows].tocoo()
    owner = rows // n_alt  # index of the constrained state (= its t column offset)
    r = np.concatenate([diff.row, np.arange(rows.size)])
    c = np.concatenate([diff.col + lay.v_start, owner + lay.t_start])
    d = np.concatenate([-diff.data, np.ones(rows.size)])
    return sp.csr_matrix((d, (r, c)), shape=(rows.size, lay.n_cols))


def _row_slack(
    problem: IRLProblem, x: np.ndarray, program: SparseProgram
) -> tuple[np.ndarray, float]:
    """``(P_pi(s) - P_a(s)) v - t_s`` over every difference row (``>= 0`` when satisfied),
    and the largest violation."""
    lay = program.layout
    v = x[lay.v_start : lay.t_start]
    t = x[lay.t_start : lay.t_start + problem.constrained.size]
    slack = problem.diff @ v - np.repeat(t, problem.n_actions - 1)
    return slack, float(max(0.0, -slack.min())) if slack.size else 0.0


def _violated(
    problem: IRLProblem,
    x: np.ndarray,
    program: SparseProgram,
    in_set: np.ndarray,
    *,
    tol: float,
    add: str,
) -> tuple[np.ndarray, float]:
    """Indices of the difference rows to add, and the largest violation over all rows."""
    n_alt = problem.n_actions - 1
    slack, worst = _row_slack(problem, x, program)
    bad = (slack < -tol) & ~in_set
    if add == "most":
        per_state = np.where(bad, slack, np.inf).reshape(-1, n_alt)
        pick = np.argmin(per_state, axis=1)
        has = np.isfinite(per_state[np.arange(per_state.shape[0]), pick])
        return np.flatnonzero(has) * n_alt + pick[has], worst
    return np.flatnonzero(bad), worst


def _solve_full(
    problem: IRLProblem,
    build: Mapping[str, Any],
    *,
    solver: str,
    options: Mapping[str, object] | None,
) -> GeneratedSolution:
    """Every margin row at once, in one solve."""
    program = build_program(problem, **build)
    sol = solve_once(program, solver, backend_options(solver, options))
    n_rows = problem.diff.shape[0]
    worst = _row_slack(problem, sol.x, program)[1]
    return GeneratedSolution(program, sol, "full", 1, n_rows, n_rows, worst, sol.iterations)


@dataclass(frozen=True)
class GeneratedSolution:
    """What :func:`solve_generated` returns: the last working program and its solution."""

    program: SparseProgram
    solution: ProgramSolution
    method: str
    rounds: int
    rows_used: int
    rows_full: int
    max_violation: float
    iterations: int


def solve_generated(
    problem: IRLProblem,
    build: Mapping[str, Any],
    *,
    solver: str,
    options: Mapping[str, object] | None = None,
    add: str = "all",
    tol: float = 1e-9,
    max_rounds: int = 100,
) -> GeneratedSolution:
    """Any member of the program family by constraint generation over its margin rows.

    ``build``: keyword arguments of :func:`build_program` (all but ``margin_rows``);
    ``solver``: ``"highs"`` (warm-started between rounds), ``"highs-ipm"``,
    ``"highs-pdlp"`` or ``"clarabel"``. Dropping margin rows relaxes the program whatever
    the member (the rows only bound ``t_s`` from above), so the last round, feasible for
    every row, is the full program's optimum. Falls back to the full program when every
    state has a single alternative (nothing to leave out).
    """
    if problem.constrained.size == 0 or problem.n_actions == 2:
        return _solve_full(problem, build, solver=solver, options=options)
    opts = backend_options(solver, options)
    rows_full = problem.diff.shape[0]
    rows = _initial_rows(problem)
    in_set = np.zeros(rows_full, dtype=bool)
    in_set[rows] = True
    program = build_program(problem, margin_rows=rows, **build)
    warm = solver == "highs" and program.hessian is None
    session = _HighsSession(program, opts) if warm else None
    iters, rounds = 0, 0
    while True:
        rounds += 1
        sol = session.solve() if session is not None else solve_once(program, solver, opts)
        iters += sol.iterations
        new, worst = _violated(problem, sol.x, program, in_set, tol=tol, add=add)
        if new.size == 0:
            break
        if rounds >= max_rounds:
            raise SolverError(
                f"constraint generation did not converge in {max_rounds} rounds "
                f"({new.size} rows still violated, worst {worst:.3g})",
                status="max rounds",
            )
        in_set[new] = True
        rows = np.concatenate([rows, new])
        if session is not None:
            session.add_rows(_margin_block(problem, new, program))
        else:
            program = build_program(problem, margin_rows=rows, **build)
    return GeneratedSolution(
        program, sol, "generate", rounds, int(rows.size), rows_full, worst, iters
    )


class _HighsSession:
    """A loaded HiGHS LP that accepts new margin rows and re-solves from the last basis."""

    def __init__(self, program: SparseProgram, options: Mapping[str, object]) -> None:
        self.h: Any = None
        self.program = program
        self.options = options

    def solve(self) -> ProgramSolution:
        if self.h is None:
            self.h = _load_highs(self.program, self.options)
        return _rerun(self.h)

    def add_rows(self, block: sp.csr_matrix) -> None:
        import highspy

        m = sp.csr_matrix(block)
        status = self.h.addRows(
            m.shape[0],
            np.full(m.shape[0], -np.inf),
            np.zeros(m.shape[0]),
            m.nnz,
            m.indptr[:-1].astype(np.int32),
            m.indices.astype(np.int32),
            m.data,
        )
        if status == highspy.HighsStatus.kError:
            raise SolverError("HiGHS rejected the new margin rows", status="load error")


def _load_highs(program: SparseProgram, options: Mapping[str, object]) -> Any:
    """An LP loaded into a fresh HiGHS with the backend's defaults and theta = 0 basis."""
    import highspy

    from mairl.irl.highs_backend import _new_highs, _set_initial_basis

    h = _new_highs()
    chosen: dict[str, object] = {"simplex_scale_strategy": 0}  # see highs_backend
    chosen.update(options)
    for key, value in chosen.items():
        if h.setOptionValue(str(key), value) != highspy.HighsStatus.kOk:
            raise ValidationError(f"HiGHS rejected option {key!r} = {value!r}")
    m = program.matrix
    n_cols = program.layout.n_cols
    status = h.passModel(
        n_cols,
        m.shape[0],
        m.nnz,
        int(highspy.MatrixFormat.kColwise),
        int(highspy.ObjSense.kMinimize),
        0.0,
        program.cost,
        program.lower,
        program.upper,
        program.row_lower,
        program.row_upper,
        m.indptr.astype(np.int32),
        m.indices.astype(np.int32),
        m.data,
        np.zeros(n_cols, dtype=np.int32),
    )
    if status == highspy.HighsStatus.kError:
        raise SolverError("HiGHS rejected the model (passModel error)", status="load error")
    if chosen.get("solver", "choose") in ("choose", "simplex"):
        _set_initial_basis(h, program)
    return h


def _rerun(h: Any) -> ProgramSolution:
    from mairl.irl.highs_backend import run_loaded

    return run_loaded(h)


def backend_options(solver: str, options: Mapping[str, object] | None) -> dict[str, object]:
    chosen: dict[str, object] = {}
    if solver == "clarabel":
        # Clarabel 0.11's "auto" picks the multithreaded faer LDL here, which we measured
        # 4.5x slower than QDLDL on a 10^4-state grid world (18.6 s vs 4.1 s, 42 iterations).
        chosen["direct_solve_method"] = "qdldl"
    elif solver == "highs-ipm":
        chosen["solver"] = "ipm"
    elif solver == "highs-pdlp":
        chosen["solver"] = "pdlp"
    chosen.update(options or {})
    return chosen


def solve_once(program: SparseProgram, solver: str, options: dict[str, object]) -> ProgramSolution:
    if solver == "clarabel":
        from mairl.irl.clarabel_backend import solve_program_clarabel

        return solve_program_clarabel(program, options)
    return solve_program(program, options)


def solve_large(
    P: object,
    policy: object,
    *,
    regularizer: str = "l1",
    lam: float = 1.0,
    eps: float = 0.01,
    theta_max: float = 1.0,
    solver: str = "auto",
    options: Mapping[str, object] | None = None,
    method: str = "generate",
    add: str = "all",
    tol: float = 1e-9,
    max_rounds: int = 100,
) -> LargeIRLResult:
    """Solve eq. 18 on a large sparse MDP, by constraint generation or in full.

    Args:
        P: ``A`` sparse ``(N, N)`` CSR matrices (or a dense ``(A, N, N)`` array).
        policy: ``(N,)`` expert actions, ``-1`` where unknown.
        regularizer, lam, eps, theta_max: as for :func:`mairl.irl.solve`.
        solver: ``"auto"`` (:func:`choose_solver` by size), ``"highs"`` (dual simplex, warm
            started between rounds), ``"highs-ipm"``, ``"highs-pdlp"`` or ``"clarabel"``.
        options: backend options (HiGHS option names or Clarabel settings), override the
            defaults.
        method: ``"generate"`` (constraint generation) or ``"full"`` (every row at once).
        add: ``"all"`` violated rows per round, or only the ``"most"`` violated per state.
        tol: a row counts as violated when ``t_s - (P_pi(s) - P_a(s)) v > tol``.
        max_rounds: give up (``SolverError``) after this many solves.

    Raises:
        ValidationError: bad inputs or options.
        SolverError: a solve was not optimal, or ``max_rounds`` was reached.
    """
    started = time.perf_counter()
    reg, lam_f, eps_f, tmax = validate_options(
        regularizer=regularizer, lam=lam, eps=eps, theta_max=theta_max
    )
    if not isinstance(solver, str) or solver not in LARGE_SOLVERS:
        raise ValidationError(f"solver must be one of {', '.join(LARGE_SOLVERS)}; got {solver!r}")
    if method not in ("generate", "full"):
        raise ValidationError(f"method must be 'generate' or 'full'; got {method!r}")
    if add not in ("all", "most"):
        raise ValidationError(f"add must be 'all' or 'most'; got {add!r}")
    if not (isinstance(tol, (int, float)) and tol >= 0):
        raise ValidationError(f"tol must be a number >= 0; got {tol!r}")
    if isinstance(max_rounds, bool) or not isinstance(max_rounds, int) or max_rounds < 1:
        raise ValidationError(f"max_rounds must be a positive int; got {max_rounds!r}")
    problem = build_problem(P, policy)
    backend = choose_solver(problem.n_states, regularizer=reg) if solver == "auto" else solver
    build = dict(regularizer=reg, lam=lam_f, eps=eps_f, theta_max=tmax)
    if method == "full":
        gen = _solve_full(problem, build, solver=backend, options=options)
    else:
        gen = solve_generated(
            problem, build, solver=backend, options=options, add=add, tol=tol, max_rounds=max_rounds
        )
    lay = gen.program.layout
    theta, v = lay.theta(gen.solution.x), lay.values(gen.solution.x)
    margins = problem.margins_from_values(v)
    objective = -lam_f * regularizer_value(reg, theta) + float(np.nansum(margins))
    return LargeIRLResult(
        theta=theta,
        v=v,
        margins=margins,
        objective=objective,
        solver=backend,
        method=method,
        rounds=gen.rounds,
        rows_used=gen.rows_used,
        rows_full=gen.rows_full,
        max_violation=gen.max_violation,
        solve_time=time.perf_counter() - started,
        iterations=gen.iterations,
    )
