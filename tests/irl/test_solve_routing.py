"""How ``solve`` chooses its formulation and solver, and that every choice is the same program.

Each size class must pick its method (recorded in ``result.method`` / ``result.solver``),
and every (method, solver) pair must reach the same optimum: the objective within 1e-6
relative (``|a - b| <= 1e-6 max(1, |b|)``) on shared problems, paper program and family.
"""

from __future__ import annotations

import importlib
import math

import numpy as np
import pytest

from mairl.errors import ValidationError
from mairl.irl import (
    LARGE_STATES,
    SMALL_STATES,
    choose_method,
    solve,
    solve_joint,
    solve_per_agent,
)
from mairl.irl.large import solve_large
from mairl.mdp.gridworld import windy_gridworld

solve_module = importlib.import_module("mairl.irl.solve")

INF = math.inf
PAIRS = [
    ("full", "highs"),
    ("full", "highs-ipm"),
    ("full", "clarabel"),
    ("generate", "highs"),
    ("generate", "clarabel"),
    ("full", "cvxpy"),
    ("eliminated", "dense-simplex"),
]
MEMBERS = [
    {},
    {"slack_penalty": 0.0},
    {"slack_penalty": 2.0, "margin_cap": 0.2},
    {"margin_cap": 0.05, "regularizer": "linf"},
    {"regularizer": "l1+linf"},
]


def close(a: float, b: float) -> bool:
    return abs(a - b) <= 1e-6 * max(1.0, abs(b))


@pytest.fixture(scope="module")
def grid():
    return windy_gridworld(12, 12, wind=0.3)


def test_each_size_class_picks_its_method() -> None:
    assert choose_method(1) == ("eliminated", "dense-simplex")
    assert choose_method(SMALL_STATES) == ("eliminated", "dense-simplex")
    assert choose_method(SMALL_STATES + 1) == ("full", "highs")
    assert choose_method(100, small_states=50) == ("full", "highs")
    # ... and as many margin rows as 200 states with 4 actions have
    assert choose_method(81, n_actions=8) == ("eliminated", "dense-simplex")
    assert choose_method(100, n_actions=8) == ("full", "highs")
    # The dense path solves one agent's LP: L2 (a QP) and the joint program keep HiGHS.
    assert choose_method(81, regularizer="l2") == ("full", "highs")
    assert choose_method(81, joint=True) == ("full", "highs")
    assert choose_method(81, method="full") == ("full", "highs")
    assert choose_method(81, solver="highs") == ("full", "highs")
    assert choose_method(10**4, method="eliminated") == ("eliminated", "dense-simplex")
    assert choose_method(LARGE_STATES) == ("full", "highs")
    assert choose_method(LARGE_STATES + 1) == ("full", "clarabel")
    assert choose_method(100, large_states=50, small_states=10) == ("full", "clarabel")
    # A forced half keeps the other half of the automatic choice.
    assert choose_method(10, method="generate") == ("generate", "highs")
    assert choose_method(10**5, method="generate") == ("generate", "clarabel")
    assert choose_method(10**5, solver="highs") == ("full", "highs")
    assert choose_method(10**5, solver="cvxpy") == ("full", "cvxpy")


def test_solve_routes_by_size_and_records_it(grid, monkeypatch) -> None:
    tiny = solve(grid.P, grid.expert, lam=0.1)  # the grid has 144 states
    assert (tiny.method, tiny.solver, tiny.rounds) == ("eliminated", "dense-simplex", 1)
    monkeypatch.setattr(solve_module, "SMALL_STATES", 100)
    small = solve(grid.P, grid.expert, lam=0.1)
    assert (small.method, small.solver, small.rounds) == ("full", "highs", 1)
    assert close(tiny.objective, small.objective)
    # HiGHS options ask for HiGHS.
    opts = solve(grid.P, grid.expert, lam=0.1, options={"presolve": "off"})
    assert (opts.method, opts.solver) == ("full", "highs")
    monkeypatch.setattr(solve_module, "LARGE_STATES", 100)
    large = solve(grid.P, grid.expert, lam=0.1)
    assert (large.method, large.solver, large.rounds) == ("full", "clarabel", 1)
    assert close(large.objective, small.objective)
    forced = solve(grid.P, grid.expert, lam=0.1, method="generate")
    assert (forced.method, forced.solver) == ("generate", "clarabel") and forced.rounds >= 1
    assert close(forced.objective, small.objective)
    # Feasible for every margin row, not only the generated ones.
    assert np.nanmin(forced.margins) >= -1e-6


@pytest.mark.parametrize("member", MEMBERS, ids=lambda m: ",".join(map(str, m.items())) or "paper")
def test_every_method_reaches_the_same_objective(planted, member) -> None:
    for seed in range(6):
        case = planted(2100 + seed, partial=seed % 3 == 0)
        kw = dict(lam=case.lam, eps=case.eps, **member)
        ref = solve(case.P, case.expert, **kw, method="full", solver="highs")
        for method, solver in PAIRS[1:]:
            res = solve(case.P, case.expert, **kw, method=method, solver=solver)
            # generate may finish in one round (recorded as full); the dense path never
            # falls back here: its answers carry their proof
            assert res.method in (method, "full" if method == "generate" else method)
            assert res.solver.startswith(solver)
            assert close(res.objective, ref.objective), (seed, method, solver)


@pytest.mark.parametrize("regularizer", ["l1", "linf"])
@pytest.mark.parametrize("member", MEMBERS[:3], ids=["paper", "no-sign", "soft-capped"])
def test_generation_matches_full_on_the_grid(grid, member, regularizer) -> None:
    kw = dict(lam=0.1, regularizer=regularizer, **member)
    full = solve(grid.P, grid.expert, **kw, method="full", solver="highs")
    for solver in ("highs", "clarabel"):
        gen = solve(grid.P, grid.expert, **kw, method="generate", solver=solver)
        assert gen.method == "generate" and gen.rounds >= 1
        assert close(gen.objective, full.objective), solver


def test_generation_with_features_weights_and_joint(grid) -> None:
    rng = np.random.default_rng(5)
    n = grid.P[0].shape[0]
    feats = rng.normal(size=(n, 6))
    visits = rng.integers(1, 20, size=n).astype(float)
    kw = dict(lam=0.05, slack_penalty=1.0, features=feats, state_weights=visits)
    full = solve(grid.P, grid.expert, **kw, method="full")
    gen = solve(grid.P, grid.expert, **kw, method="generate", solver="highs")
    assert close(gen.objective, full.objective)
    joint_kw = dict(lam=0.1, weights=[0.25, 0.75], slack_penalty=0.0)
    jfull = solve_joint(grid.P, grid.expert, **joint_kw, method="full")
    jgen = solve_joint(grid.P, grid.expert, **joint_kw, method="generate", solver="clarabel")
    assert jgen.method == "generate" and close(jgen.objective, jfull.objective)
    np.testing.assert_allclose(jgen.weights @ jgen.components, jgen.theta, atol=1e-7)


def test_solve_large_is_the_same_as_solve_generate(grid) -> None:
    old = solve_large(grid.P, grid.expert, lam=0.1, solver="highs")
    new = solve(grid.P, grid.expert, lam=0.1, method="generate", solver="highs")
    assert close(old.objective, new.objective)
    assert old.rounds == new.rounds


def test_per_agent_forwards_the_method(grid) -> None:
    problems = {"a": (grid.P, grid.expert), "b": (grid.P, grid.expert)}
    out = solve_per_agent(problems, method="generate", lam=0.1)
    assert all(r.method == "generate" for r in out.values())
    auto = solve_per_agent(problems, lam=0.1)
    assert all(r.method == "eliminated" and r.solver == "dense-simplex" for r in auto.values())
    assert close(out["a"].objective, auto["a"].objective)


def test_eliminated_matches_full_with_features_weights_and_signs(planted) -> None:
    for seed in range(4):
        case = planted(2300 + seed, partial=seed % 2 == 0)
        n = case.P.shape[1]
        rng = np.random.default_rng(seed)
        feats = np.abs(rng.normal(size=(n, 4)))
        visits = rng.integers(0, 9, size=n).astype(float) + 1.0
        for kw in (
            dict(features=feats, slack_penalty=1.0),
            dict(state_weights=visits, margin_cap=0.1),
            dict(features=feats, known_signs=True, slack_penalty=0.0),
            dict(known_signs=True, slack_penalty=0.0, regularizer="l1+linf"),
        ):
            full = solve(case.P, case.expert, lam=case.lam, eps=case.eps, **kw, method="full")
            dense = solve(case.P, case.expert, lam=case.lam, eps=case.eps, **kw)
            assert (dense.method, dense.solver) == ("eliminated", "dense-simplex")
            assert close(dense.objective, full.objective), (seed, kw)


@pytest.mark.parametrize("member", MEMBERS, ids=lambda m: ",".join(map(str, m.items())) or "paper")
def test_eliminated_matches_full_on_the_grid(grid, member) -> None:
    full = solve(grid.P, grid.expert, lam=0.05, **member, method="full")
    dense = solve(grid.P, grid.expert, lam=0.05, **member)
    assert (dense.method, dense.solver) == ("eliminated", "dense-simplex")
    assert close(dense.objective, full.objective)
    # The dense answer is a feasible point of the original program.
    if "slack_penalty" not in member:
        assert np.nanmin(dense.margins) >= -1e-8
    assert np.max(np.abs(dense.theta)) <= 1.0 + 1e-9


def test_eliminated_refuses_what_it_does_not_solve(grid) -> None:
    with pytest.raises(ValidationError, match="l2"):
        solve(grid.P, grid.expert, regularizer="l2", method="eliminated")
    with pytest.raises(ValidationError, match="solve_joint"):
        solve_joint(grid.P, grid.expert, n_components=2, method="eliminated")
    with pytest.raises(ValidationError, match="dense-simplex"):
        solve(grid.P, grid.expert, method="eliminated", solver="highs")


def test_bad_method_or_combination_is_rejected(grid) -> None:
    with pytest.raises(ValidationError, match="method"):
        solve(grid.P, grid.expert, method="cutting")
    with pytest.raises(ValidationError, match="cvxpy"):
        solve(grid.P, grid.expert, method="generate", solver="cvxpy")
    with pytest.raises(ValidationError, match="solver"):
        solve(grid.P, grid.expert, solver="gurobi")
