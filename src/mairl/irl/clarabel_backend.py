"""The same sparse program as :mod:`mairl.irl.highs_backend`, solved by Clarabel.

Clarabel is an interior-point solver with a direct sparse (LDL) factorisation. On large
grid-like problems it is several times faster than HiGHS' simplex or its Krylov-based
interior-point method; its solutions are interior (not vertices), so an L1 reward is
sparse only up to the solver tolerance.
"""

from __future__ import annotations

import time
from collections.abc import Mapping

import numpy as np
import scipy.sparse as sp

from mairl.errors import SolverError, ValidationError
from mairl.irl.highs_backend import ProgramSolution, SparseProgram


def solve_program_clarabel(
    program: SparseProgram, options: Mapping[str, object] | None = None
) -> ProgramSolution:
    """Solve ``program`` with Clarabel; ``options`` are ``clarabel.DefaultSettings`` fields.

    Clarabel's form is ``A x + s = b``, ``s`` in a product of cones: equality rows go to the
    zero cone; one-sided rows and finite variable bounds become non-negative slacks.
    """
    try:
        import clarabel
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("solver='clarabel' needs clarabel: pip install clarabel") from exc

    a = program.matrix.tocsr()
    n = a.shape[1]
    eq = program.row_lower == program.row_upper
    up = np.isfinite(program.row_upper) & ~eq
    lo = np.isfinite(program.row_lower) & ~eq
    eye = sp.identity(n, format="csr")
    # The bounds |v| <= theta_max / eps are implied; as cone rows they only cost time here
    # (measured: a third fewer iterations on a 100 x 100 grid without them).
    lay = program.layout
    boxed = np.ones(n, dtype=bool)
    boxed[lay.v_start : lay.t_start] = False
    bu = np.isfinite(program.upper) & boxed
    bl = np.isfinite(program.lower) & boxed
    stacked = sp.csc_matrix(sp.vstack([a[eq], a[up], -a[lo], eye[bu], -eye[bl]]))
    rhs = np.concatenate(
        [
            program.row_lower[eq],
            program.row_upper[up],
            -program.row_lower[lo],
            program.upper[bu],
            -program.lower[bl],
        ]
    )
    n_ineq = int(up.sum() + lo.sum() + bu.sum() + bl.sum())
    cones = [clarabel.ZeroConeT(int(eq.sum())), clarabel.NonnegativeConeT(n_ineq)]
    hessian = sp.csc_matrix((n, n)) if program.hessian is None else sp.triu(program.hessian)
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    for key, value in (options or {}).items():
        if not hasattr(settings, str(key)):
            raise ValidationError(f"Clarabel has no setting {key!r}")
        setattr(settings, str(key), value)
    start = time.perf_counter()
    solver = clarabel.DefaultSolver(
        sp.csc_matrix(hessian), program.cost, stacked, rhs, cones, settings
    )
    sol = solver.solve()
    elapsed = time.perf_counter() - start
    status = str(sol.status)
    if status != "Solved":
        raise SolverError(
            f"Clarabel did not reach an optimal solution: status {status!r}", status=status
        )
    x = np.asarray(sol.x, dtype=np.float64)
    return ProgramSolution(x, float(sol.obj_val), "optimal", int(sol.iterations), elapsed)
