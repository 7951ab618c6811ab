"""Large-state IRL: constraint generation reaches the full program's optimum."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from mairl.errors import SolverError, ValidationError
from mairl.irl import solve
from mairl.irl.large import SIMPLEX_LIMIT, choose_solver, solve_large
from mairl.mdp import policy_iteration, random_mdp
from mairl.mdp.gridworld import windy_gridworld


def rel_gap(a: float, b: float) -> float:
    return abs(a - b) / max(1.0, abs(b))


@pytest.fixture(scope="module")
def grid():
    return windy_gridworld(15, 15, wind=0.3)


@pytest.fixture(scope="module")
def garnet():
    """A sparse random MDP (300 states, 5 actions) with a planted optimal expert."""
    rng = np.random.default_rng(11)
    P, _ = random_mdp(300, 5, seed=rng, branching=4)
    expert = policy_iteration(P, rng.normal(size=300)).policy.copy()
    return [sp.csr_matrix(P[a]) for a in range(5)], expert


@pytest.mark.parametrize("regularizer", ["l1", "linf", "l1+linf"])
@pytest.mark.parametrize("add", ["all", "most"])
@pytest.mark.parametrize("solver", ["highs", "clarabel"])
def test_generation_reaches_the_full_objective_on_the_grid(grid, regularizer, add, solver):
    full = solve(grid.P, grid.expert, regularizer=regularizer, lam=0.1)
    gen = solve_large(grid.P, grid.expert, regularizer=regularizer, lam=0.1, solver=solver, add=add)
    assert rel_gap(gen.objective, full.objective) < 1e-6
    assert gen.method == "generate" and gen.rounds >= 1
    assert (
        gen.rows_used <= gen.rows_full == full.margins.size * 3 - np.isnan(full.margins).sum() * 3
    )
    assert gen.max_violation < 1e-6
    # Feasible for every margin row of the full program, not only the generated ones.
    assert np.nanmin(gen.margins) >= -1e-6


@pytest.mark.parametrize("add", ["all", "most"])
def test_generation_on_a_random_mdp_uses_fewer_rows(garnet, add):
    P, expert = garnet
    full = solve(P, expert, lam=0.05)
    gen = solve_large(P, expert, lam=0.05, solver="highs", add=add)
    assert rel_gap(gen.objective, full.objective) < 1e-6
    assert gen.rows_used < gen.rows_full
    assert gen.rounds >= 2


def test_l2_generation_with_clarabel(garnet):
    P, expert = garnet
    full = solve(P, expert, regularizer="l2", lam=0.05, solver="clarabel")
    gen = solve_large(P, expert, regularizer="l2", lam=0.05, solver="auto")
    assert gen.solver == "clarabel"
    assert rel_gap(gen.objective, full.objective) < 1e-6


def test_full_method_and_the_interior_point_options_agree(grid):
    ref = solve(grid.P, grid.expert, lam=0.1)
    for solver in ("highs", "highs-ipm", "clarabel"):
        res = solve_large(grid.P, grid.expert, lam=0.1, solver=solver, method="full")
        assert res.rounds == 1 and res.rows_used == res.rows_full
        assert rel_gap(res.objective, ref.objective) < 1e-6, solver


def test_partial_policy_and_solver_choice(grid):
    policy = grid.expert.copy()
    policy[::4] = -1
    full = solve(grid.P, policy, lam=0.1)
    gen = solve_large(grid.P, policy, lam=0.1)
    assert gen.solver == "highs"  # 225 states: below the simplex limit
    assert rel_gap(gen.objective, full.objective) < 1e-6
    assert np.all(np.isnan(gen.margins[::4]))
    assert choose_solver(SIMPLEX_LIMIT + 1) == "clarabel"
    assert choose_solver(100, regularizer="l2") == "clarabel"


def test_validation_and_round_limit(grid):
    with pytest.raises(ValidationError, match="solver must be one of"):
        solve_large(grid.P, grid.expert, solver="gurobi")
    with pytest.raises(ValidationError, match="method"):
        solve_large(grid.P, grid.expert, method="cutting")
    with pytest.raises(ValidationError, match="add"):
        solve_large(grid.P, grid.expert, add="some")
    with pytest.raises(ValidationError, match="max_rounds"):
        solve_large(grid.P, grid.expert, max_rounds=0)
    with pytest.raises(SolverError, match="did not converge in 1 rounds"):
        solve_large(grid.P, grid.expert, lam=0.1, add="most", max_rounds=1)
