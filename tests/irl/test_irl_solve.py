"""mairl.irl.solve: eq. 18 against an independent solver, planted rewards, invariances."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from mairl.errors import SolverError
from mairl.irl import REGULARIZERS, constraint_values, objective_value, solve
from mairl.irl.highs_backend import SparseProgram, build_program, solve_program
from mairl.irl.problem import build_problem
from mairl.mdp import evaluate_policy, random_mdp, relative_value_iteration

FEAS_TOL = 1e-7


@pytest.mark.parametrize("regularizer", REGULARIZERS)
def test_objective_matches_independent_dense_solver(regularizer: str, planted) -> None:
    nontrivial = 0
    for seed in range(50):
        case = planted(seed, partial=seed % 3 == 0)
        kw = dict(regularizer=regularizer, lam=case.lam, eps=case.eps)
        ours = solve(case.P, case.expert, **kw)
        ref = solve(case.P, case.expert, **kw, solver="cvxpy")
        assert ours.status == "optimal"
        assert ours.objective == pytest.approx(ref.objective, rel=1e-6, abs=1e-9), seed
        nontrivial += ours.objective > 1e-3
    # The comparison must be about real optima, not the trivial theta = 0.
    assert nontrivial >= 40


@pytest.mark.parametrize("regularizer", REGULARIZERS)
def test_objective_is_eq18_at_the_returned_theta(regularizer: str, planted) -> None:
    for seed in range(10):
        case = planted(100 + seed, partial=seed % 2 == 0)
        kw = dict(regularizer=regularizer, lam=case.lam, eps=case.eps)
        res = solve(case.P, case.expert, **kw)
        direct = objective_value(case.P, case.expert, res.theta, **kw)
        assert res.objective == pytest.approx(direct, rel=1e-9, abs=1e-9)
        assert res.objective == pytest.approx(res.solver_objective, rel=1e-7, abs=1e-9)
        assert np.all(np.abs(res.theta) <= res.theta_max + 1e-9)
        # v solves G v = theta (the sparse equality rows).
        gaps = constraint_values(case.P, case.expert, res.theta, eps=case.eps)
        known = case.expert >= 0
        np.testing.assert_allclose(res.margins[known], np.nanmin(gaps[known], axis=1), atol=1e-8)
        assert np.all(np.isnan(res.margins[~known]))


@pytest.mark.parametrize("regularizer", REGULARIZERS)
def test_expert_satisfies_constraints_and_greedy_policy_matches(regularizer: str, planted) -> None:
    checked = 0
    for seed in range(25):
        case = planted(200 + seed)
        res = solve(case.P, case.expert, regularizer=regularizer, lam=0.01, eps=1e-3)
        gaps = constraint_values(case.P, case.expert, res.theta, eps=1e-3)
        assert np.nanmin(gaps) >= -FEAS_TOL
        strict = res.margins > 1e-6
        greedy = relative_value_iteration(case.P, res.theta).policy
        np.testing.assert_array_equal(greedy[strict], case.expert[strict])
        checked += int(strict.sum())
    assert checked > 100


def test_optimum_beats_the_planted_reward_when_it_is_feasible(planted) -> None:
    used = 0
    for seed in range(30):
        case = planted(300 + seed)
        scaled = case.reward / np.abs(case.reward).max()  # within theta_max = 1
        gaps = constraint_values(case.P, case.expert, scaled, eps=case.eps)
        if np.nanmin(gaps) < 0:
            continue  # optimal on average reward, not at this eps: not a feasible point
        used += 1
        for reg in REGULARIZERS:
            res = solve(case.P, case.expert, regularizer=reg, lam=case.lam, eps=case.eps)
            bound = objective_value(
                case.P, case.expert, scaled, regularizer=reg, lam=case.lam, eps=case.eps
            )
            assert res.objective >= bound - 1e-8
    assert used >= 10


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000), shift=st.floats(-5, 5), eps=st.floats(0.001, 0.9))
def test_constant_shift_changes_no_constraint(seed: int, shift: float, eps: float, planted) -> None:
    case = planted(seed, partial=seed % 2 == 1)
    theta = np.random.default_rng(seed).uniform(-1, 1, size=case.P.shape[1])
    base = constraint_values(case.P, case.expert, theta, eps=eps)
    moved = constraint_values(case.P, case.expert, theta + shift, eps=eps)
    np.testing.assert_allclose(moved, base, atol=1e-9 * (1 + abs(shift) / eps))
    zero = constraint_values(case.P, case.expert, np.zeros_like(theta), eps=eps)
    assert np.all(np.nan_to_num(zero) == 0.0)  # theta = 0 is feasible with zero margins


def test_shifted_solution_keeps_margins(planted) -> None:
    case = planted(7)
    res = solve(case.P, case.expert, regularizer="l2", lam=0.1, eps=case.eps)
    room = 1.0 - np.abs(res.theta).max()
    shift = 0.5 * room if room > 0 else 0.0
    gaps = constraint_values(case.P, case.expert, res.theta - shift, eps=case.eps)
    np.testing.assert_allclose(np.nanmin(gaps, axis=1), res.margins, atol=1e-8)


def _with_explicit_rows(program: SparseProgram, problem, *, free_t: bool) -> SparseProgram:
    """Add the rows (P_pi(s) - P_a(s)) v >= 0 explicitly (optionally with t free)."""
    lay = program.layout
    extra = sp.hstack(
        [
            sp.csr_matrix((problem.diff.shape[0], lay.v_start)),
            problem.diff,
            sp.csr_matrix((problem.diff.shape[0], lay.n_cols - lay.t_start)),
        ]
    )
    lower = program.lower.copy()
    if free_t:
        lower[lay.t_start : lay.t_start + lay.n_margins] = -np.inf
    return SparseProgram(
        lay,
        program.cost,
        lower,
        program.upper,
        sp.csc_matrix(sp.vstack([program.matrix, extra])),
        np.concatenate([program.row_lower, np.zeros(extra.shape[0])]),
        np.concatenate([program.row_upper, np.full(extra.shape[0], np.inf)]),
        program.hessian,
    )


@pytest.mark.parametrize("regularizer", REGULARIZERS)
def test_t_nonnegative_replaces_the_duplicate_feasibility_rows(regularizer: str, planted) -> None:
    for seed in range(8):
        case = planted(400 + seed, partial=seed % 2 == 0)
        problem = build_problem(case.P, case.expert)
        program = build_program(
            problem, regularizer=regularizer, lam=case.lam, eps=case.eps, theta_max=1.0
        )
        compact = solve_program(program).objective
        explicit = solve_program(_with_explicit_rows(program, problem, free_t=True)).objective
        both = solve_program(_with_explicit_rows(program, problem, free_t=False)).objective
        assert compact == pytest.approx(explicit, rel=1e-7, abs=1e-9)
        assert compact == pytest.approx(both, rel=1e-7, abs=1e-9)


def test_sparse_and_dense_inputs_agree(planted) -> None:
    case = planted(11, partial=True)
    dense = solve(case.P, case.expert, lam=case.lam, eps=case.eps)
    sparse = solve([sp.csr_matrix(m) for m in case.P], case.expert, lam=case.lam, eps=case.eps)
    assert dense.objective == pytest.approx(sparse.objective, rel=1e-9, abs=1e-12)


def test_all_unknown_policy_gives_zero_reward() -> None:
    P, _ = random_mdp(6, 3, seed=1)
    res = solve(P, -np.ones(6, dtype=int), lam=0.5)
    assert res.objective == pytest.approx(0.0, abs=1e-12)
    np.testing.assert_allclose(res.theta, 0.0, atol=1e-12)
    assert np.all(np.isnan(res.margins))


def test_partial_policy_drops_exactly_the_hidden_states(planted) -> None:
    case = planted(21)
    hidden = case.expert.copy()
    hidden[[0, 1]] = -1
    res = solve(case.P, hidden, lam=0.01, eps=case.eps)
    assert np.all(np.isnan(res.margins[[0, 1]]))
    assert np.all(np.isfinite(res.margins[2:]))
    # Hidden states' rows in G are the action mixture (the documented convention).
    mixed = np.array(case.P[case.expert, np.arange(case.P.shape[1])])
    mixed[[0, 1]] = case.P[:, [0, 1]].mean(axis=0)
    g = np.eye(len(hidden)) - (1 - case.eps) * mixed
    np.testing.assert_allclose(g @ res.v, res.theta, atol=1e-8)


def test_highs_methods_agree(planted) -> None:
    case = planted(5)
    base = solve(case.P, case.expert, lam=0.1, eps=case.eps, options={"solver": "simplex"})
    ipm = solve(case.P, case.expert, lam=0.1, eps=case.eps, options={"solver": "ipm"})
    assert ipm.objective == pytest.approx(base.objective, rel=1e-6)


def test_non_optimal_status_is_an_error_naming_it(planted) -> None:
    case = planted(5)
    with pytest.raises(SolverError, match="limit") as info:
        solve(case.P, case.expert, options={"simplex_iteration_limit": 0, "presolve": "off"})
    assert "limit" in info.value.status.lower()


def test_expert_is_near_gain_optimal_for_theta(planted) -> None:
    # G uses 1 - eps like a discount, so the constraints make the expert optimal for the
    # (1 - eps)-discounted problem; its average-reward loss is then O(eps * span(h*)).
    for seed in range(20):
        case = planted(500 + seed)
        for eps in (0.1, 1e-3):
            res = solve(case.P, case.expert, lam=0.01, eps=eps)
            best = relative_value_iteration(case.P, res.theta)
            own = evaluate_policy(case.P, case.expert, res.theta).gain
            assert 0 <= best.gain - own + 1e-9 <= eps * np.ptp(best.bias) + 2e-9


@pytest.mark.parametrize("regularizer", REGULARIZERS)
def test_clarabel_backend_solves_the_same_sparse_program(regularizer: str, planted) -> None:
    for seed in range(12):
        case = planted(900 + seed, partial=seed % 2 == 0)
        kw = dict(regularizer=regularizer, lam=case.lam, eps=case.eps)
        ours = solve(case.P, case.expert, **kw)
        ipm = solve(case.P, case.expert, **kw, solver="clarabel")
        assert ipm.objective == pytest.approx(ours.objective, rel=1e-6, abs=1e-8)
        assert np.nanmin(constraint_values(case.P, case.expert, ipm.theta, eps=case.eps)) > -1e-6


def test_large_sparse_grid_highs_and_clarabel_agree() -> None:
    from mairl.mdp.gridworld import windy_gridworld

    g = windy_gridworld(12, 12, wind=0.3)
    simplex = solve(g.P, g.expert, eps=0.01)
    ipm = solve(g.P, g.expert, eps=0.01, options={"solver": "ipm"})
    direct = solve(g.P, g.expert, eps=0.01, solver="clarabel")
    assert simplex.objective > 1.0
    assert ipm.objective == pytest.approx(simplex.objective, rel=1e-6)
    assert direct.objective == pytest.approx(simplex.objective, rel=1e-6)
