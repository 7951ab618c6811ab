"""The dense dual simplex of the small-program path against an independent LP solver.

Programs are built by :func:`mairl.irl.small.build_dense` from random margin matrices (not
from MDPs), so the simplex meets rows and signs an MDP would not produce; each optimum is
compared with scipy's ``linprog`` on the same arrays, and the certificate must reject
answers that are not optimal.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.optimize import linprog

from mairl.irl.dense_simplex import certificate_gap
from mairl.irl.problem import build_problem
from mairl.irl.small import DenseProgram, build_dense, solve_dense
from mairl.mdp import random_mdp

MEMBERS = [
    dict(regularizer="l1", slack_penalty=np.inf, margin_cap=np.inf),
    dict(regularizer="l1", slack_penalty=0.0, margin_cap=0.3),
    dict(regularizer="l1", slack_penalty=1.5, margin_cap=np.inf),
    dict(regularizer="linf", slack_penalty=np.inf, margin_cap=0.2),
    dict(regularizer="l1+linf", slack_penalty=0.5, margin_cap=np.inf),
]


def _program(seed: int, member: dict, *, known_signs: bool = False) -> DenseProgram:
    rng = np.random.default_rng(seed)
    n, n_actions = int(rng.integers(4, 12)), int(rng.integers(2, 5))
    P, _ = random_mdp(n, n_actions, seed=rng, branching=int(rng.integers(1, n + 1)))
    policy = rng.integers(0, n_actions, size=n)
    problem = build_problem(P, policy)
    k = int(rng.integers(2, 6))
    H = rng.normal(scale=3.0, size=(n, k))  # any H: the simplex does not know G
    weights = rng.uniform(0.2, 2.0, size=n)
    return build_dense(
        problem,
        H,
        lam=float(rng.choice([0.0, 0.05, 0.5])),
        theta_max=1.0,
        state_weights=weights / weights.mean(),
        known_signs=known_signs,
        **member,
    )


def _linprog_value(prog: DenseProgram) -> float:
    n_cols = prog.A.shape[1]
    lo_r, hi_r = prog.lo[n_cols:], prog.hi[n_cols:]
    eq = lo_r == hi_r
    up, down = np.isfinite(hi_r) & ~eq, np.isfinite(lo_r) & ~eq
    res = linprog(
        prog.cost,
        A_ub=np.vstack([prog.A[up], -prog.A[down]]),
        b_ub=np.r_[hi_r[up], -lo_r[down]],
        A_eq=prog.A[eq] if eq.any() else None,
        b_eq=hi_r[eq] if eq.any() else None,
        bounds=list(zip(prog.lo[:n_cols], prog.hi[:n_cols], strict=True)),
        method="highs",
    )
    assert res.status == 0, res.message
    return float(res.fun)


def _member_id(member: dict) -> str:
    return f"{member['regularizer']}-{member['slack_penalty']}"


@pytest.mark.parametrize("member", MEMBERS, ids=_member_id)
def test_dense_simplex_matches_linprog(member) -> None:
    for seed in range(8):
        prog = _program(seed, member)
        out = solve_dense(prog)
        assert out is not None, seed
        x, _, value = out
        ref = _linprog_value(prog)
        assert abs(value - ref) <= 1e-7 * max(1.0, abs(ref)), (seed, value, ref)
        assert np.all(x >= prog.lo[: x.size] - 1e-9) and np.all(x <= prog.hi[: x.size] + 1e-9)


def test_known_signs_and_unpaired_columns_give_the_same_optimum() -> None:
    for seed in range(6):
        prog = _program(100 + seed, MEMBERS[1], known_signs=True)
        ref = _linprog_value(prog)
        paired = solve_dense(prog)
        unpaired = solve_dense(dataclasses.replace(prog, opposite_pairs=False))
        assert paired is not None and unpaired is not None
        for _, _, value in (paired, unpaired):
            assert abs(value - ref) <= 1e-7 * max(1.0, abs(ref))


def test_the_certificate_rejects_what_is_not_optimal() -> None:
    prog = _program(7, MEMBERS[0])
    x, _, value = solve_dense(prog)
    n_rows = prog.A.shape[0]
    # duals from an LP solver on the same program prove x optimal: gap ~ 0
    res = linprog(
        prog.cost,
        A_ub=prog.A,
        b_ub=prog.hi[prog.A.shape[1] :],
        bounds=list(zip(prog.lo[: x.size], prog.hi[: x.size], strict=True)),
        method="highs",
    )
    y = -res.ineqlin.marginals
    violation, gap = certificate_gap(prog.A, prog.cost, prog.lo, prog.hi, x, y)
    assert violation <= 1e-9 and abs(gap) <= 1e-7 * max(1.0, abs(value))
    # a feasible but worse point (theta = 0, t = 0) leaves a gap of its excess cost
    zero = np.zeros_like(x)
    _, gap0 = certificate_gap(prog.A, prog.cost, prog.lo, prog.hi, zero, y)
    assert gap0 == pytest.approx(float(prog.cost @ zero) - value, abs=1e-7)
    assert gap0 > 1e-6 or abs(value) < 1e-9
    # an infeasible point shows its violation, and no duals make a gap of -inf
    bad = x.copy()
    bad[0] = prog.hi[0] + 0.5
    assert certificate_gap(prog.A, prog.cost, prog.lo, prog.hi, bad, y)[0] >= 0.5
    assert certificate_gap(prog.A, prog.cost, prog.lo, prog.hi, x, np.full(n_rows, -1.0))[1] == (
        np.inf
    )


def test_an_iteration_limit_gives_no_answer() -> None:
    for seed in range(20):
        prog = _program(300 + seed, MEMBERS[0])
        _, iterations, _ = solve_dense(prog)
        if iterations >= 2:
            assert solve_dense(prog, max_iter=iterations - 1) is None
            return
    pytest.fail("no program needed two iterations")
