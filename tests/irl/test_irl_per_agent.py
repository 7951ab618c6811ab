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
