"""Public entry points: :func:`solve` (eq. 18 and its family) and :func:`solve_joint` (eq. 17)."""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from mairl.errors import ValidationError
from mairl.irl.problem import (
    IRLProblem,
    build_problem,
    margin_utility,
    regularizer_value,
    validate_family,
    validate_features,
    validate_known_signs,
    validate_options,
    validate_state_weights,
)

if TYPE_CHECKING:
    from mairl.irl.highs_backend import ProgramSolution, SparseProgram
    from mairl.irl.small import SmallSolution

SOLVERS = ("auto", "highs", "highs-ipm", "clarabel", "cvxpy", "dense-simplex")
METHODS = ("auto", "full", "generate", "eliminated")
# Up to this many states (and 3 x as many margin rows, N (A - 1)) ``solve`` eliminates the
# value variables and runs the dense dual simplex of mairl.irl.dense_simplex on the
# (theta, t) program. Measured (CPU ms, one core, L1): 81 states x 4 actions 1.6-2.7 ms
# against 7-10 ms for HiGHS on the sparse program; random 5-successor MDPs N = 100 4.2 vs
# 17.1, N = 200 25 vs 73, N = 300 92 vs 240; windy grid worlds N = 100 4.6 vs 6.5, N = 196
# 17.1 vs 17.7, N = 256 31.8 vs 28.6, N = 324 62 vs 41 (the tableau grows as (N A)^2,
# HiGHS' sparse LU stays cheap on a grid).
SMALL_STATES = 200
# Above this many states ``solve`` switches from HiGHS' dual simplex to Clarabel's direct
# sparse interior point (both on the full program). Measured (benchmarks/irl.py, CPU s,
# windy grid worlds, lam 0.05): N = 256 0.10 vs 0.06, N = 576 0.27 vs 0.11, N = 1,024
# 1.13 vs 0.29, N = 10^4 206 s (issue 15) vs 10.5 s. Below it the simplex is kept: its
# vertex solutions (an exactly sparse L1 reward) and a few milliseconds per traffic agent.
LARGE_STATES = 500


def choose_method(
    n_states: int,
    *,
    method: str = "auto",
    solver: str = "auto",
    large_states: int | None = None,
    small_states: int | None = None,
    regularizer: str = "l1",
    joint: bool = False,
    n_actions: int | None = None,
) -> tuple[str, str]:
    """``(method, solver)`` that :func:`solve` uses for a problem of ``n_states`` states.

    Up to ``small_states`` (default :data:`SMALL_STATES`) states (and, when ``n_actions``
    is given, up to ``3 * small_states`` margin rows ``n_states * (n_actions - 1)``), for
    the LP members of the family (not L2) of one agent (not :func:`solve_joint`):
    ``("eliminated", "dense-simplex")``, the values ``v = G^{-1} theta`` substituted and the dense
    ``(theta, t)`` program solved by a dense dual simplex (vertex solutions, proven optimal
    or re-solved by the next choice). Up to ``large_states`` (default
    :data:`LARGE_STATES`) states ``("full", "highs")`` (the sparse program with value
    variables, dual simplex from a theta = 0 basis), beyond ``("full", "clarabel")``
    (direct sparse interior point). ``"generate"`` (constraint generation) is used only
    when asked for: it was slower on every family measured (grid worlds: after the first
    round ~99% of the remaining margin rows are violated; random MDPs: five rounds). A
    forced ``method`` or ``solver`` replaces only its own half of the choice
    (``"eliminated"`` goes with ``"dense-simplex"`` only).
    """
    large = n_states > (LARGE_STATES if large_states is None else large_states)
    limit = SMALL_STATES if small_states is None else small_states
    small = n_states <= limit and (n_actions is None or n_states * (n_actions - 1) <= 3 * limit)
    dense_ok = regularizer != "l2" and not joint
    if method == "eliminated" or solver == "dense-simplex":
        if not dense_ok:
            raise ValidationError(
                "method='eliminated' (solver='dense-simplex') solves the LP members of one "
                f"agent's program; got regularizer={regularizer!r}"
                + (" in solve_joint" if joint else "")
            )
        if method not in ("auto", "eliminated") or solver not in ("auto", "dense-simplex"):
            raise ValidationError(
                "method='eliminated' goes with solver='dense-simplex' only; got "
                f"method={method!r}, solver={solver!r}"
            )
        return "eliminated", "dense-simplex"
    if method == "auto" and solver == "auto" and small and dense_ok:
        return "eliminated", "dense-simplex"
    chosen_solver = ("clarabel" if large else "highs") if solver == "auto" else solver
    return ("full" if method == "auto" else method), chosen_solver


@dataclass(frozen=True)
class IRLResult:
    """Solution of the single-agent program, eq. 18.

    Attributes:
        theta: ``(N,)`` average-adjusted reward (unique only up to the regulariser: adding a
            constant changes no constraint).
        v: ``(N,)`` value vector, ``G v = theta``.
        margins: ``(N,)`` per-state margin ``min_{a != pi(s)} (P_pi(s) - P_a(s)) v``; NaN for
            states with ``policy[s] == -1``.
        objective: the program's objective at the solution: ``-lam * R(w) + sum_s
            min(m_s, margin_cap) - slack_penalty * max(0, -m_s)`` (eq. 18's
            ``-lam * R(theta) + sum(margins)`` for the paper's program).
        solver_objective: the solver's own optimal value (negated to a maximum).
        status: the solver's status string (``"optimal"``).
        solve_time: wall-clock seconds, model building included.
        iterations: solver iterations (simplex + ipm + qp).
        regularizer, lam, eps, theta_max: the options used.
        solver: the backend that produced the solution (``"highs"``, ``"highs-ipm"``,
            ``"clarabel"``, ``"cvxpy"``); ``"clarabel (after HiGHS: ...)"`` when HiGHS
            failed and the same sparse program was re-solved by Clarabel.
        method: ``"full"`` (every margin row in one solve) or ``"generate"`` (constraint
            generation over the margin rows; same optimum).
        rounds: solves performed (1 for ``"full"``).
        slack_penalty, margin_cap: the program family's options (``inf``, ``inf``: the paper).
        feature_weights: ``(K,)`` weights ``w`` with ``theta = features @ w``; ``None`` for
            the table form.
        state_weights: ``(N,)`` the states' weights in the objective, normalised to mean 1
            over the constrained states (0 elsewhere); ``None``: every state weighs 1.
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
    method: str = "full"
    rounds: int = 1
    slack_penalty: float = math.inf
    margin_cap: float = math.inf
    feature_weights: np.ndarray | None = None
    state_weights: np.ndarray | None = None
    known_signs: bool = False

    @property
    def settings(self) -> dict[str, object]:
        """The program's settings: ``regularizer``, ``lam``, ``eps``, ``theta_max``,
        ``slack_penalty``, ``margin_cap``, ``n_features`` (``None``: table form) and
        ``weighted`` (whether ``state_weights`` were given) and ``known_signs``."""
        return {
            "regularizer": self.regularizer,
            "lam": self.lam,
            "eps": self.eps,
            "theta_max": self.theta_max,
            "slack_penalty": self.slack_penalty,
            "margin_cap": self.margin_cap,
            "n_features": None if self.feature_weights is None else int(self.feature_weights.size),
            "weighted": self.state_weights is not None,
            "known_signs": self.known_signs,
        }


@dataclass(frozen=True)
class JointIRLResult(IRLResult):
    """Solution of the joint program, eq. 17.

    ``theta = weights @ components``; ``components`` is ``(M, N)`` (not unique: only the
    weighted sum is pinned). Table form: every entry in ``[-theta_max, theta_max]``.
    With features, ``components = component_weights @ features.T`` and every entry of
    ``component_weights`` ``(M, K)`` is in ``[-theta_max, theta_max]``.
    """

    components: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    weights: np.ndarray = field(default_factory=lambda: np.zeros(0))
    component_weights: np.ndarray | None = None


def _validate_solver(solver: object, method: object) -> tuple[str, str]:
    if not isinstance(solver, str) or solver.lower() not in SOLVERS:
        raise ValidationError(f"solver must be one of {', '.join(SOLVERS)}; got {solver!r}")
    if not isinstance(method, str) or method.lower() not in METHODS:
        raise ValidationError(f"method must be one of {', '.join(METHODS)}; got {method!r}")
    if solver.lower() == "cvxpy" and method.lower() == "generate":
        raise ValidationError("method='generate' needs a sparse backend, not solver='cvxpy'")
    return solver.lower(), method.lower()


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
    slack_penalty: float,
    margin_cap: float,
    params: np.ndarray,
    state_weights: np.ndarray | None,
) -> dict[str, object]:
    """The result's fields; ``params`` is ``theta`` (table form) or ``w`` (features)."""
    margins = problem.margins_from_values(v)
    objective = -lam * regularizer_value(regularizer, params) + margin_utility(
        margins, slack_penalty=slack_penalty, margin_cap=margin_cap, state_weights=state_weights
    )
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
        slack_penalty=slack_penalty,
        margin_cap=margin_cap,
        feature_weights=None if params is theta else params,
        state_weights=state_weights,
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
    slack_penalty: object,
    margin_cap: object,
    features: object,
    state_weights: object,
    known_signs: object,
    solver: object,
    method: object,
    options: Mapping[str, object] | None,
    problem: IRLProblem | None = None,
) -> tuple[dict[str, object], np.ndarray | None, np.ndarray | None]:
    """The result's fields, the components ``(M, N)`` and their parameters ``(M, K)``.

    ``problem``: the :class:`IRLProblem` of ``(P, policy)`` if already built (a loop over
    settings builds it once).
    """
    started = time.perf_counter()
    reg, lam_f, eps_f, tmax = validate_options(
        regularizer=regularizer, lam=lam, eps=eps, theta_max=theta_max
    )
    penalty, cap = validate_family(slack_penalty=slack_penalty, margin_cap=margin_cap)
    solver_name, method_name = _validate_solver(solver, method)
    if problem is None:
        problem = build_problem(P, policy)
    phi = validate_features(features, problem.n_states)
    weights_s = validate_state_weights(state_weights, problem.policy)
    signs = validate_known_signs(known_signs, phi, problem.n_states, tmax)
    how, backend = choose_method(
        problem.n_states,
        method=method_name,
        solver=solver_name,
        regularizer=reg,
        joint=weights is not None,
        n_actions=problem.n_actions,
        small_states=0 if options else None,  # backend options are HiGHS' (or Clarabel's)
    )
    rounds = 1
    build = dict(
        regularizer=reg,
        lam=lam_f,
        eps=eps_f,
        theta_max=tmax,
        weights=weights,
        slack_penalty=penalty,
        margin_cap=cap,
        features=phi,
        state_weights=weights_s,
        known_signs=signs,
    )
    small, fell_back = None, False
    if backend == "dense-simplex":
        small = _solve_eliminated(problem, build)
        if small is None:  # no proven optimum: the sparse program by HiGHS instead
            how, backend = "full", "highs"
            fell_back = True
    if small is not None:
        params, v, comp_params = small.params, small.v, None
        obj, status, iters, used = small.objective, "optimal", small.iterations, backend
    elif backend != "cvxpy":
        program, sol, used, how, rounds = _solve_sparse(problem, build, backend, how, options)
        if fell_back:
            used = f"{used} (after dense-simplex: no proven optimum)"
        lay = program.layout
        params, v = lay.theta(sol.x), lay.values(sol.x)
        comp_params = lay.components(sol.x) if weights is not None else None
        obj, status, iters = -sol.objective, sol.status, sol.iterations
    else:
        from mairl.irl.reference import solve_reference

        # the independent check takes the features dense
        dense = None if phi is None else phi.toarray()
        ref = solve_reference(P, problem.policy, **{**build, "features": dense}, options=options)
        params, v, comp_params = ref.params, ref.v, ref.components
        obj, status, iters = ref.objective, ref.status, ref.iterations
        used = "cvxpy"
    if phi is None:
        theta, comps = params, comp_params
    else:
        theta = np.asarray(phi @ params, dtype=np.float64)
        comps = None if comp_params is None else np.asarray((phi @ comp_params.T).T)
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
        slack_penalty=penalty,
        margin_cap=cap,
        params=params,
        state_weights=weights_s,
    )
    fields.update(solver=used, method=how, rounds=rounds, known_signs=signs)
    return fields, comps, None if phi is None else comp_params


def _solve_eliminated(problem: IRLProblem, build: dict[str, object]) -> SmallSolution | None:
    """The program with the values eliminated, by the dense dual simplex (None: unproven)."""
    from mairl.irl.small import solve_small

    kw = {key: value for key, value in build.items() if key != "weights"}
    return solve_small(problem, **kw)  # type: ignore[arg-type]


def _solve_sparse(
    problem: IRLProblem,
    build: dict[str, object],
    backend: str,
    how: str,
    options: Mapping[str, object] | None,
) -> tuple[SparseProgram, ProgramSolution, str, str, int]:
    """The sparse program by ``backend`` in full or by constraint generation; returns the
    (last) program, its solution, the solver's name, the method and the rounds."""
    from mairl.irl.highs_backend import build_program

    if how == "generate":
        from mairl.irl.large import solve_generated

        gen = solve_generated(problem, build, solver=backend, options=options)
        sol = dataclasses.replace(gen.solution, iterations=gen.iterations)
        return gen.program, sol, backend, gen.method, gen.rounds
    program = build_program(problem, **build)  # type: ignore[arg-type]
    if backend == "highs":
        sol, used = _solve_highs_then_clarabel(program, options)
        return program, sol, used, how, 1
    from mairl.irl.large import backend_options, solve_once

    sol = solve_once(program, backend, backend_options(backend, options))
    return program, sol, backend, how, 1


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
    slack_penalty: float = math.inf,
    margin_cap: float = math.inf,
    features: object = None,
    state_weights: object = None,
    known_signs: bool = False,
    solver: str = "auto",
    method: str = "auto",
    options: Mapping[str, object] | None = None,
) -> IRLResult:
    """Solve the inverse average-reward program, eq. 18, or a member of its family, for one agent.

    With ``m_s = min_{a != pi(s)} (P_pi(s) - P_a(s)) G^{-1} theta`` (the margin of the
    expert's action in ``s``), ``G = I - (1 - eps) P_pi`` and ``D`` the states with a
    known expert action, the program is

    ``maximise -lam R(w) + sum_{s in D} c_s [min(m_s, margin_cap) - slack_penalty max(0, -m_s)]``

    over ``theta = features @ w`` (``theta = w`` without features) with ``|w_j| <= theta_max``;
    ``slack_penalty = inf`` means the hard constraints ``m_s >= 0`` instead of a penalty;
    ``c_s`` are the ``state_weights`` (1 by default). The defaults are the paper's program:
    hard constraints, no cap, a table reward, equal weights.
    See docs/guide/irl.md for the members and their mathematics.

    Args:
        P: transitions, dense ``(A, N, N)`` or a sequence of ``A`` sparse ``(N, N)``; ``A >= 2``.
        policy: ``(N,)`` expert action per state; ``-1`` means no constraint for that state
            (its row of ``P_pi`` in ``G`` is the mean of the actions' rows).
        regularizer: ``"l1"`` (``sum|w|``), ``"l2"`` (``sum w^2``, a QP), ``"linf"``
            (``max|w|``) or ``"l1+linf"`` (``lam * (||w||_1 + ||w||_inf)``).
        lam: regularisation weight, ``>= 0``.
        eps: conditioning of ``G``, in ``(0, 1)``; not a discount and not used for acting.
        theta_max: bound on every ``|w_j|`` (on every ``|theta_j|`` for the table form), ``>= 0``.
        slack_penalty: in ``[0, inf]``: ``inf`` (default) hard constraints ``m_s >= 0``; a
            finite value charges each unit of violation ``max(0, -m_s)`` that much (a slack
            per constrained state); ``0`` drops the sign constraint altogether (maximise
            the summed smallest margins).
        margin_cap: in ``(0, inf]``: each state's margin counts at most this much
            (``inf``: no cap); the program then spreads margin over states rather than
            piling it on a few.
        features: ``None`` (a reward per state) or an ``(N, K)`` array / sparse matrix
            ``Phi``: the reward is ``theta = Phi w`` and the regulariser and the bound apply
            to ``w`` (``Phi = I`` gives the table form).
        state_weights: ``None`` (every constrained state counts once) or ``(N,)`` weights
            ``>= 0`` of the states' terms, e.g. the expert's visit counts (then the sum runs
            over demonstrations rather than states); normalised to mean 1 over the
            constrained states, so ``lam`` keeps its scale.
        known_signs: ``True``: every ``w_j >= 0`` and ``sum_j w_j = 1``. For features whose
            sign in the reward is known (orient each as "more is better", e.g. minus a
            count of queued phases); the normalisation fixes the reward's scale, so the
            program returns the best direction even where no reward in the span makes
            every margin positive (without it, ``theta = 0`` would win there). Needs
            ``theta_max >= 1 / K``. See docs/theory.md, "Known signs".
        solver: ``"auto"`` (default: chosen by size, see :func:`choose_method`),
            ``"dense-simplex"`` (with ``method="eliminated"``: the values eliminated, a
            dense dual simplex; vertex solutions, each checked by a primal-dual proof),
            ``"highs"`` (the sparse value-variable program by the dual simplex from a
            theta = 0 basis: vertex solutions), ``"highs-ipm"`` (HiGHS' interior point),
            ``"clarabel"`` (the same sparse program by a direct sparse interior-point
            method; much faster beyond a few thousand states) or ``"cvxpy"`` (an
            independent dense-inverse formulation; small problems only).
        method: ``"auto"`` (default: ``"eliminated"`` for small LPs of one agent, else
            ``"full"``), ``"eliminated"`` (``v = G^{-1} theta`` substituted: a dense
            program in the reward and the margins only), ``"full"`` (the sparse program
            with value variables, every margin row in one program; the path before
            ``"eliminated"`` existed) or ``"generate"`` (constraint generation: start from
            one margin row per state, add the violated ones, re-solve; the same optimum,
            fewer rows). ``result.solver`` and ``result.method`` record the choice; an
            eliminated program whose answer does not prove itself optimal is re-solved as
            ``"full"`` by HiGHS (``result.solver`` then says so).
        options: backend options (given with the automatic choice, they select the
            sparse program: the dense simplex takes none): HiGHS option names (e.g.
            ``{"solver": "ipm"}``, ``"simplex"``, ``"pdlp"``, ``"time_limit"``), Clarabel settings
            (``{"tol_gap_rel": 1e-9}``) or keyword arguments of cvxpy's solve.

    Raises:
        ValidationError: bad shapes, probabilities, actions or options.
        SolverError: the solver did not report an optimal solution (``.status`` names it).
    """
    fields, _, _ = _solve_any(
        P,
        policy,
        weights=None,
        regularizer=regularizer,
        lam=lam,
        eps=eps,
        theta_max=theta_max,
        slack_penalty=slack_penalty,
        margin_cap=margin_cap,
        features=features,
        state_weights=state_weights,
        known_signs=known_signs,
        solver=solver,
        method=method,
        options=options,
    )
    return IRLResult(**fields)  # type: ignore[arg-type]


def solve_prepared(problem: IRLProblem, P: object, **kwargs: object) -> IRLResult:
    """:func:`solve` on ``problem = build_problem(P, policy)`` built once by the caller
    (the settings search solves one problem under many settings); ``kwargs`` as for
    :func:`solve`."""
    options = {
        "regularizer": "l1",
        "lam": 1.0,
        "eps": 0.01,
        "theta_max": 1.0,
        "slack_penalty": math.inf,
        "margin_cap": math.inf,
        "features": None,
        "state_weights": None,
        "known_signs": False,
        "solver": "auto",
        "method": "auto",
        "options": None,
        **kwargs,
    }
    fields, _, _ = _solve_any(P, problem.policy, weights=None, problem=problem, **options)  # type: ignore[arg-type]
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
    slack_penalty: float = math.inf,
    margin_cap: float = math.inf,
    features: object = None,
    state_weights: object = None,
    known_signs: bool = False,
    solver: str = "auto",
    method: str = "auto",
    options: Mapping[str, object] | None = None,
) -> JointIRLResult:
    """Solve the joint multi-agent program, eq. 17, with fixed weights.

    The combined reward is ``theta = sum_i c_i theta_i`` (``c = weights``); each component
    ``theta_i = features @ w_i`` (``theta_i = w_i`` without features) is bounded by
    ``|w_i^j| <= theta_max``; the regulariser (on ``w = sum_i c_i w_i``), the constraints or
    penalties and the cap of :func:`solve` apply to the combined reward on the joint MDP ``P``.

    Args:
        weights: ``(M,)`` on the simplex; ``None`` means equal weights ``1/M`` (then
            ``n_components`` gives ``M``).
        n_components: ``M``; optional when ``weights`` is given (must then agree).
        Other arguments: as for :func:`solve`.
    """
    w = validate_weights(weights, n_components)
    fields, comps, comp_params = _solve_any(
        P,
        policy,
        weights=w,
        regularizer=regularizer,
        lam=lam,
        eps=eps,
        theta_max=theta_max,
        slack_penalty=slack_penalty,
        margin_cap=margin_cap,
        features=features,
        state_weights=state_weights,
        known_signs=known_signs,
        solver=solver,
        method=method,
        options=options,
    )
    return JointIRLResult(
        **fields,  # type: ignore[arg-type]
        components=comps,
        weights=w,
        component_weights=comp_params,
    )
