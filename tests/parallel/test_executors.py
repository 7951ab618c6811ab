"""Executors: input order, shared objects, per-item failures, equality across executors."""

from __future__ import annotations

import math
import operator

import numpy as np
import pytest

from mairl.errors import ValidationError
from mairl.irl import solve_per_agent
from mairl.irl.per_agent import PerAgentSolveError
from mairl.parallel import (
    ProcessExecutor,
    SerialExecutor,
    TaskFailures,
    get_executor,
    spawn_seeds,
)


@pytest.fixture(scope="module")
def pool():
    with ProcessExecutor(2, chunks_per_job=2) as ex:
        yield ex


def test_serial_map_keeps_order_and_passes_shared() -> None:
    ex = SerialExecutor()
    assert ex.map(operator.neg, [3, 1, 2]) == [-3, -1, -2]
    assert ex.map(operator.mul, [1, 2, 3], shared=10) == [10, 20, 30]
    assert ex.map(operator.neg, []) == []


@pytest.mark.parametrize("make", [SerialExecutor, lambda: ProcessExecutor(2)])
def test_a_failing_item_is_named_and_the_others_kept(make) -> None:
    with make() as ex:
        with pytest.raises(TaskFailures) as info:
            ex.map(math.log, [1.0, math.e, -1.0, 1.0], names=["a", "b", "c", "d"])
    err = info.value
    assert list(err.failures) == ["c"]
    assert "ValueError" in err.failures["c"]
    assert err.results[:2] == [0.0, 1.0] and err.results[2] is None and err.results[3] == 0.0
    assert "'c'" in str(err)


def test_process_pool_equals_serial_with_a_large_shared_array(pool) -> None:
    shared = np.arange(200_000, dtype=np.float64)
    items = list(range(9))
    # np.add(item, shared): each task sees the same shared array.
    got = pool.map(np.add, items, shared=shared)
    want = SerialExecutor().map(np.add, items, shared=shared)
    assert len(got) == 9
    for g, w in zip(got, want, strict=True):
        np.testing.assert_array_equal(g, w)
    # The pool is reused; a second map with another shared object sees the new one.
    assert pool.map(operator.mul, [1, 2], shared=3) == [3, 6]


def test_per_agent_irl_process_equals_serial_exactly(pool, agent_problems) -> None:
    problems = agent_problems(6)
    serial = solve_per_agent(problems, executor="serial", lam=0.1)
    parallel = solve_per_agent(problems, executor=pool, lam=0.1)
    assert list(parallel) == list(problems)
    for agent in problems:
        np.testing.assert_array_equal(parallel[agent].theta, serial[agent].theta)
        assert parallel[agent].objective == serial[agent].objective


def test_malformed_agent_problem_is_reported_by_name(pool, agent_problems) -> None:
    problems = agent_problems(4)
    P, policy = problems["S3"]
    problems["S3"] = (P[:, :5, :], policy)  # not square: a validation error on the worker
    with pytest.raises(PerAgentSolveError) as info:
        solve_per_agent(problems, executor=pool, lam=0.1)
    assert list(info.value.failures) == ["S3"]
    assert "ValidationError" in info.value.failures["S3"]
    assert sorted(info.value.results) == ["S1", "S2", "S4"]


def test_spawn_seeds_do_not_depend_on_the_number_of_tasks() -> None:
    few = spawn_seeds(7, 3)
    many = spawn_seeds(7, 10)
    for a, b in zip(few, many[:3], strict=True):
        assert np.array_equal(a.generate_state(4), b.generate_state(4))
    draws = {tuple(s.generate_state(2)) for s in many}
    assert len(draws) == 10
    with pytest.raises(ValidationError, match="n must be"):
        spawn_seeds(0, -1)


def test_get_executor_validates_names_and_options() -> None:
    assert isinstance(get_executor("serial"), SerialExecutor)
    ex = get_executor("process", n_jobs=2)
    assert isinstance(ex, ProcessExecutor) and ex.n_jobs == 2
    assert get_executor(ex) is ex
    with pytest.raises(ValidationError, match="executor must be one of"):
        get_executor("threads")
    with pytest.raises(ValidationError, match="n_jobs"):
        get_executor("process", n_jobs=0)
    with pytest.raises(ValidationError, match="bad options"):
        get_executor("process", workers=2)
    with pytest.raises(ValidationError, match="names has 1 entries"):
        SerialExecutor().map(operator.neg, [1, 2], names=["x"])
    with pytest.raises(TypeError, match="fn must be callable"):
        SerialExecutor().map(3, [1])  # type: ignore[arg-type]


def test_ray_executor_takes_its_address_from_the_environment(monkeypatch) -> None:
    from mairl.parallel import RayExecutor

    monkeypatch.setenv("RAY_ADDRESS", "ray://head:10001")
    assert RayExecutor().address == "ray://head:10001"
    assert RayExecutor("auto").address == "auto"  # an explicit address wins
    monkeypatch.delenv("RAY_ADDRESS")
    assert RayExecutor(num_cpus=2).address is None
    with pytest.raises(TypeError, match="address must be a string"):
        RayExecutor(5)  # type: ignore[arg-type]
