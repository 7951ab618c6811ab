"""HiGHS failures fall back to Clarabel on the same sparse program, an unproven dense
simplex answer falls back to HiGHS, and each says so."""

import numpy as np
import pytest

import mairl.irl.highs_backend as highs_backend
from mairl.errors import SolverError
from mairl.irl import solve
from mairl.mdp import random_mdp, relative_value_iteration


def _planted(seed):
    P, _ = random_mdp(8, 3, seed=seed, branching=3)
    reward = np.random.default_rng(seed).normal(size=8)
    return P, relative_value_iteration(P, reward).policy


def _failing_highs(program, options=None):
    raise SolverError("HiGHS did not reach an optimal solution: status 'Solve error'",
                      status="Solve error")  # fmt: skip


@pytest.mark.parametrize("regularizer", ["l1", "l2", "linf"])
def test_highs_failure_is_resolved_by_clarabel(monkeypatch, regularizer):
    P, pi = _planted(3)
    reference = solve(P, pi, regularizer=regularizer, lam=0.1, solver="cvxpy")
    monkeypatch.setattr(highs_backend, "solve_program", _failing_highs)
    result = solve(P, pi, regularizer=regularizer, lam=0.1, method="full")
    assert result.solver == "clarabel (after HiGHS: Solve error)"
    assert result.objective == pytest.approx(reference.objective, rel=1e-6, abs=1e-8)


def test_both_failing_names_both(monkeypatch):
    import mairl.irl.clarabel_backend as clarabel_backend

    P, pi = _planted(4)
    monkeypatch.setattr(highs_backend, "solve_program", _failing_highs)

    def failing_clarabel(program, options=None):
        raise SolverError("Clarabel stopped: status 'MaxIterations'", status="MaxIterations")

    monkeypatch.setattr(clarabel_backend, "solve_program_clarabel", failing_clarabel)
    with pytest.raises(SolverError, match=r"Solve error.*Clarabel.*MaxIterations") as info:
        solve(P, pi, regularizer="l2", lam=0.1)
    assert info.value.status == "Solve error"


def test_default_solver_is_the_dense_simplex_or_highs_when_they_succeed():
    P, pi = _planted(5)
    assert solve(P, pi, lam=0.1).solver == "dense-simplex"
    assert solve(P, pi, lam=0.1, regularizer="l2").solver == "highs"
    assert solve(P, pi, lam=0.1, method="full").solver == "highs"


def test_unproven_dense_answer_is_resolved_by_highs(monkeypatch):
    import mairl.irl.small as small

    P, pi = _planted(6)
    reference = solve(P, pi, lam=0.1, method="full")
    monkeypatch.setattr(small, "solve_small", lambda problem, **kw: None)
    result = solve(P, pi, lam=0.1)
    assert (result.method, result.solver) == (
        "full",
        "highs (after dense-simplex: no proven optimum)",
    )
    assert result.objective == pytest.approx(reference.objective, rel=1e-9, abs=1e-12)
