"""mairl.irl.solve_per_agent: the decomposed form, serial and in a process pool."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mairl.errors import ValidationError
from mairl.irl import PerAgentSolveError, solve, solve_per_agent
from mairl.irl.per_agent import _chunks


def _problems(planted, n: int) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    out = {}
    for i in range(n):
        case = planted(800 + i, partial=i % 2 == 1)
        out[f"S{i + 1}"] = (case.P, case.expert)
    return out


@pytest.mark.parametrize("executor", ["serial", "process"])
def test_results_equal_individual_solves(executor: str, planted) -> None:
    problems = _problems(planted, 6)
    results = solve_per_agent(problems, executor=executor, n_jobs=2, lam=0.05, regularizer="l2")
    assert list(results) == list(problems)
    for agent, (P, pol) in problems.items():
        alone = solve(P, pol, lam=0.05, regularizer="l2")
        assert results[agent].objective == pytest.approx(alone.objective, rel=1e-9, abs=1e-12)


def test_family_options_reach_every_agent(planted) -> None:
    problems = _problems(planted, 3)
    kw = dict(lam=1.0, slack_penalty=0.0, margin_cap=0.1)
    results = solve_per_agent(problems, **kw)
    for agent, (P, pol) in problems.items():
        alone = solve(P, pol, **kw)
        np.testing.assert_array_equal(results[agent].theta, alone.theta)
        assert results[agent].settings == alone.settings and alone.margin_cap == 0.1


@pytest.mark.parametrize("executor", ["serial", "process"])
def test_a_failing_agent_is_named_and_the_others_kept(executor: str, planted) -> None:
    problems = _problems(planted, 4)
    P, pol = problems["S3"]
    problems["S3"] = (P, np.full_like(pol, 7))  # action out of range
    with pytest.raises(PerAgentSolveError, match="'S3'") as info:
        solve_per_agent(problems, executor=executor, n_jobs=2, lam=0.1)
    err = info.value
    assert set(err.failures) == {"S3"}
    assert "ValidationError" in err.failures["S3"] and "out of range" in err.failures["S3"]
    assert set(err.results) == {"S1", "S2", "S4"}
    assert all(r.status == "optimal" for r in err.results.values())


def test_bad_arguments(planted) -> None:
    problems = _problems(planted, 2)
    with pytest.raises(ValidationError, match="executor must be one of"):
        solve_per_agent(problems, executor="threads")
    with pytest.raises(ValidationError, match="n_jobs"):
        solve_per_agent(problems, executor="process", n_jobs=0)
    with pytest.raises(ValidationError, match=r"problems\['x'\] must be a \(P, policy\) tuple"):
        solve_per_agent({"x": problems["S1"][0]})
    with pytest.raises(TypeError, match="mapping"):
        solve_per_agent([problems["S1"]])


@given(n_items=st.integers(0, 300), n_chunks=st.integers(1, 64))
def test_chunks_cover_every_agent_once_in_order(n_items: int, n_chunks: int) -> None:
    items = list(range(n_items))
    chunks = _chunks(items, n_chunks)
    assert [x for c in chunks for x in c] == items
    assert len(chunks) <= n_chunks
    assert all(chunks)


def test_sparse_models_travel_as_stacked_rows(planted) -> None:
    from mairl.irl.per_agent import _compact, _StackedRows
    from mairl.mdp.gridworld import windy_gridworld

    dense = np.stack([m.toarray() for m in windy_gridworld(4, 5).P])
    packed = _compact(dense)
    assert isinstance(packed, _StackedRows)
    np.testing.assert_array_equal(packed.expand(), dense)
    full = planted(3).P
    assert _compact(full) is full or isinstance(_compact(full), _StackedRows)
    problems = {"grid": (dense, windy_gridworld(4, 5).expert), "other": (full, planted(3).expert)}
    serial = solve_per_agent(problems, lam=0.1)
    pooled = solve_per_agent(problems, executor="process", n_jobs=2, lam=0.1)
    for agent in problems:
        assert pooled[agent].objective == pytest.approx(serial[agent].objective, rel=1e-9)
        # the worker rebuilds the dense model, so it solves the very same program
        np.testing.assert_array_equal(pooled[agent].theta, serial[agent].theta)
