"""Public entry points: :func:`solve` (eq. 18) and :func:`solve_joint` (eq. 17)."""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from mairl.errors import ValidationError
from mairl.irl.problem import IRLProblem, build_problem, regularizer_value, validate_options

if TYPE_CHECKING:
    from mairl.irl.highs_backend import ProgramSolution, SparseProgram

SOLVERS = ("highs", "clarabel", "cvxpy")


@dataclass(frozen=True)
class IRLResult:
    """Solution of the single-agent program, eq. 18.

    Attributes:
        theta: ``(N,)`` average-adjusted reward (unique only up to the regulariser: adding a
            constant changes no constraint).
        v: ``(N,)`` value vector, ``G v = theta``.
        margins: ``(N,)`` per-state margin ``min_{a != pi(s)} (P_pi(s) - P_a(s)) v``; NaN for
            states with ``policy[s] == -1``.
        objective: eq. 18 at ``theta``: ``-lam * R(theta) + sum(margins)``.
        solver_objective: the solver's own optimal value (negated to a maximum).
        status: the solver's status string (``"optimal"``).
        solve_time: wall-clock seconds, model building included.
        iterations: solver iterations (simplex + ipm + qp).
        regularizer, lam, eps, theta_max: the options used.
        solver: the backend that produced the solution; ``"clarabel (after HiGHS: ...)"``
            when HiGHS failed and the same sparse program was re-solved by Clarabel.
    """

    theta: np.ndarray
    v: np.ndarray
    margins: np.ndarray
    objective: float
    solver_objective: float
    status: str
    solve_time: float
    iterations: int
    regularizer: str
    lam: float
    eps: float
    theta_max: float
    solver: str = "highs"


@dataclass(frozen=True)
class JointIRLResult(IRLResult):
    """Solution of the joint program, eq. 17.

    ``theta = weights @ components``; ``components`` is ``(M, N)`` with every entry in
    ``[-theta_max, theta_max]`` (not unique: only the weighted sum is pinned).
    """

    components: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    weights: np.ndarray = field(default_factory=lambda: np.zeros(0))


def _validate_solver(solver: object) -> str:
    if not isinstance(solver, str) or solver.lower() not in SOLVERS:
        raise ValidationError(f"solver must be one of {', '.join(SOLVERS)}; got {solver!r}")
    return solver.lower()


def validate_weights(weights: object, n_components: object) -> np.ndarray:
    """Return simplex weights ``(M,)``; equal weights when ``weights`` is None."""
    if weights is None:
        if isinstance(n_components, bool) or not isinstance(n_components, (int, np.integer)):
            raise TypeError(
                f"n_components must be an int when weights is None; got {n_components!r}"
            )
        if n_components < 1:
            raise ValidationError(f"n_components must be >= 1; got {n_components}")
        return np.full(int(n_components), 1.0 / int(n_components))
    w = np.asarray(weights, dtype=np.float64)
    if w.ndim != 1 or w.size == 0:
        raise ValidationError(f"weights must have shape (M,) with M >= 1; got shape {w.shape}")
    if n_components is not None and w.size != n_components:
        raise ValidationError(f"weights has shape {w.shape} but n_components = {n_components}")
    if not np.all(np.isfinite(w)):
        raise ValidationError(f"weights must be finite; got {w}")
    if np.any(w < 0) or abs(w.sum() - 1.0) > 1e-9:
        raise ValidationError(
            f"weights must lie on the simplex (>= 0, summing to 1); got {w} (sum {w.sum():.12g})"
        )
    return w


def _finish(
    problem: IRLProblem,
    theta: np.ndarray,
    v: np.ndarray,
    *,
    solver_objective: float,
    status: str,
    started: float,
    iterations: int,
    regularizer: str,
    lam: float,
    eps: float,
    theta_max: float,
) -> dict[str, object]:
    margins = problem.margins_from_values(v)
    objective = -lam * regularizer_value(regularizer, theta) + float(np.nansum(margins))
    return dict(
        theta=theta,
        v=v,
        margins=margins,
        objective=objective,
        solver_objective=solver_objective,
        status=status,
        solve_time=time.perf_counter() - started,
        iterations=iterations,
        regularizer=regularizer,
        lam=lam,
        eps=eps,
        theta_max=theta_max,
    )


def _solve_any(
    P: object,
    policy: object,
    *,
    weights: np.ndarray | None,
    regularizer: object,
    lam: object,
    eps: object,
    theta_max: object,
    solver: object,
    options: Mapping[str, object] | None,
) -> tuple[dict[str, object], np.ndarray | None]:
    started = time.perf_counter()
    reg, lam_f, eps_f, tmax = validate_options(
        regularizer=regularizer, lam=lam, eps=eps, theta_max=theta_max
    )
    backend = _validate_solver(solver)
    problem = build_problem(P, policy)
    if backend in ("highs", "clarabel"):
        from mairl.irl.highs_backend import build_program

        program = build_program(
            problem, regularizer=reg, lam=lam_f, eps=eps_f, theta_max=tmax, weights=weights
        )
        if backend == "highs":
            sol, used = _solve_highs_then_clarabel(program, options)
        else:
            from mairl.irl.clarabel_backend import solve_program_clarabel

            sol, used = solve_program_clarabel(program, options), "clarabel"
        lay = program.layout
        theta, v = lay.theta(sol.x), lay.values(sol.x)
        comps = lay.components(sol.x) if weights is not None else None
        obj, status, iters = -sol.objective, sol.status, sol.iterations
    else:
        from mairl.irl.reference import solve_reference

        ref = solve_reference(
            P,
            problem.policy,
            regularizer=reg,
            lam=lam_f,
            eps=eps_f,
            theta_max=tmax,
            weights=weights,
            options=options,
        )
        theta, v, comps = ref.theta, ref.v, ref.components
        obj, status, iters = ref.objective, ref.status, ref.iterations
        used = "cvxpy"
    fields = _finish(
        problem,
        theta,
        v,
        solver_objective=obj,
        status=status,
        started=started,
        iterations=iters,
        regularizer=reg,
        lam=lam_f,
        eps=eps_f,
        theta_max=tmax,
    )
    fields["solver"] = used
    return fields, comps


# HiGHS' QP solver may stall on some L2 programs (a 10 x 10 windy grid world never
# returned); bound it so Clarabel, which solves those in milliseconds, gets its turn.
QP_TIME_LIMIT = 2.0


def _solve_highs_then_clarabel(
    program: SparseProgram, options: Mapping[str, object] | None
) -> tuple[ProgramSolution, str]:
    """Solve with HiGHS; if it does not report optimal, re-solve the same sparse program
    with Clarabel (an interior-point method), and say so in the returned solver name.

    HiGHS' QP solver stops with "Solve error" on some well-posed L2 programs from
    estimated traffic models (and rarely the LP simplex does on large ones); Clarabel
    solves those in milliseconds. A problem neither solves is a ``SolverError`` naming both.
    A limit the caller set (``time_limit``, ``simplex_iteration_limit``, ...) is respected.
    """
    from mairl.errors import SolverError
    from mairl.irl.clarabel_backend import solve_program_clarabel
    from mairl.irl.highs_backend import solve_program

    opts = dict(options or {})
    if program.hessian is not None:
        opts.setdefault("time_limit", QP_TIME_LIMIT)
    user_limits = any("limit" in str(key) for key in (options or {}))
    try:
        return solve_program(program, opts), "highs"
    except SolverError as first:
        if user_limits and "limit" in first.status.lower():
            raise  # the caller asked HiGHS to stop there
        try:
            sol = solve_program_clarabel(program, None)
        except SolverError as second:
            raise SolverError(
                f"{first} (status {first.status!r}); Clarabel on the same program: {second}",
                status=first.status,
            ) from second
        return sol, f"clarabel (after HiGHS: {first.status})"


def solve(
    P: object,
    policy: object,
    *,
    regularizer: str = "l1",
    lam: float = 1.0,
    eps: float = 0.01,
    theta_max: float = 1.0,
    solver: str = "highs",
    options: Mapping[str, object] | None = None,
) -> IRLResult:
    """Solve the inverse average-reward program, eq. 18, for one agent.

    ``maximise -lam * R(theta) + sum_{s in D} min_{a != pi(s)} (P_pi(s) - P_a(s)) G^{-1} theta``
    subject to ``(P_pi(s) - P_a(s)) G^{-1} theta >= 0`` and ``|theta_j| <= theta_max``, with
    ``G = I - (1 - eps) P_pi`` and ``D`` the states with a known expert action.

    Args:
        P: transitions, dense ``(A, N, N)`` or a sequence of ``A`` sparse ``(N, N)``; ``A >= 2``.
        policy: ``(N,)`` expert action per state; ``-1`` means no constraint for that state
            (its row of ``P_pi`` in ``G`` is the mean of the actions' rows).
        regularizer: ``"l1"`` (``sum|theta|``), ``"l2"`` (``sum theta^2``, a QP), ``"linf"``
            (``max|theta|``) or ``"l1+linf"`` (``lam * (||theta||_1 + ||theta||_inf)``).
        lam: regularisation weight, ``>= 0``.
        eps: conditioning of ``G``, in ``(0, 1)``; not a discount and not used for acting.
        theta_max: bound on every ``|theta_j|``, ``>= 0``.
        solver: ``"highs"`` (default: the sparse value-variable program, dual simplex from a
            theta = 0 basis, vertex solutions), ``"clarabel"`` (the same sparse program by a
            direct sparse interior-point method; much faster beyond a few thousand states) or
            ``"cvxpy"`` (an independent dense-inverse formulation; small problems only).
        options: backend options: HiGHS option names (e.g. ``{"solver": "ipm"}``,
            ``"simplex"``, ``"pdlp"``, ``"time_limit"``), Clarabel settings
            (``{"tol_gap_rel": 1e-9}``) or keyword arguments of cvxpy's solve.

    Raises:
        ValidationError: bad shapes, probabilities, actions or options.
        SolverError: the solver did not report an optimal solution (``.status`` names it).
    """
    fields, _ = _solve_any(
        P,
        policy,
        weights=None,
        regularizer=regularizer,
        lam=lam,
        eps=eps,
        theta_max=theta_max,
        solver=solver,
        options=options,
    )
    return IRLResult(**fields)  # type: ignore[arg-type]


def solve_joint(
    P: object,
    policy: object,
    *,
    weights: object = None,
    n_components: int | None = None,
    regularizer: str = "l1",
    lam: float = 1.0,
    eps: float = 0.01,
    theta_max: float = 1.0,
    solver: str = "highs",
    options: Mapping[str, object] | None = None,
) -> JointIRLResult:
    """Solve the joint multi-agent program, eq. 17, with fixed weights.

    The combined reward is ``theta = sum_i w_i theta_i``; each component ``theta_i`` (``N,``)
    is bounded by ``|theta_i^j| <= theta_max``, and the regulariser and the constraints of
    eq. 18 apply to the combined ``theta`` on the joint MDP ``P``.

    Args:
        weights: ``(M,)`` on the simplex; ``None`` means equal weights ``1/M`` (then
            ``n_components`` gives ``M``).
        n_components: ``M``; optional when ``weights`` is given (must then agree).
        Other arguments: as for :func:`solve`.
    """
    w = validate_weights(weights, n_components)
    fields, comps = _solve_any(
        P,
        policy,
        weights=w,
        regularizer=regularizer,
        lam=lam,
        eps=eps,
        theta_max=theta_max,
        solver=solver,
        options=options,
    )
    return JointIRLResult(**fields, components=comps, weights=w)  # type: ignore[arg-type]
