"""The agent-wise decomposition of eq. 17: one independent eq. 18 per agent."""

from __future__ import annotations

import math
import os
from collections.abc import Hashable, Mapping
from typing import Any

import numpy as np
import scipy.sparse as sp

from mairl.errors import MairlError, ValidationError
from mairl.irl.solve import IRLResult, solve

EXECUTORS = ("serial", "process")


class PerAgentSolveError(MairlError):
    """Some agents' programs failed.

    Attributes:
        results: agent -> :class:`IRLResult` for the agents that succeeded.
        failures: agent -> error message (exception type and text) for the others.
    """

    def __init__(self, results: dict[Hashable, IRLResult], failures: dict[Hashable, str]) -> None:
        names = ", ".join(repr(a) for a in list(failures)[:5])
        more = f" and {len(failures) - 5} more" if len(failures) > 5 else ""
        first = next(iter(failures.values()))
        super().__init__(
            f"{len(failures)} of {len(results) + len(failures)} agent problems failed "
            f"({names}{more}); first: {first}"
        )
        self.results = results
        self.failures = failures


def _solve_chunk(
    chunk: list[tuple[Hashable, Any, Any]], kwargs: dict[str, Any]
) -> list[tuple[Hashable, IRLResult | None, str | None]]:
    """Solve several agents in one task so a pool pays one pickle per chunk, not per agent."""
    out: list[tuple[Hashable, IRLResult | None, str | None]] = []
    for agent, P, policy in chunk:
        try:
            out.append((agent, solve(P, policy, **kwargs), None))
        except Exception as exc:  # reported per agent, never lost
            out.append((agent, None, f"{type(exc).__name__}: {exc}"))
    return out


def _compact(P: Any) -> Any:
    """A mostly-zero dense ``(A, N, N)`` array as CSR matrices: a cheaper pickle for a pool."""
    if isinstance(P, np.ndarray) and P.ndim == 3 and P.size:
        if np.count_nonzero(P) < 0.3 * P.size:
            return [sp.csr_matrix(m) for m in P]
    return P


def _chunks(items: list[Any], n_chunks: int) -> list[list[Any]]:
    size = max(1, math.ceil(len(items) / n_chunks))
    return [items[i : i + size] for i in range(0, len(items), size)]


def solve_per_agent(
    problems: Mapping[Hashable, tuple[object, object]],
    *,
    executor: str = "serial",
    n_jobs: int | None = None,
    chunks_per_job: int = 4,
    **solve_kwargs: Any,
) -> dict[Hashable, IRLResult]:
    """Solve eq. 18 for every agent: ``{agent: (P_i, policy_i)} -> {agent: IRLResult}``.

    Args:
        problems: agent name -> ``(P_i, policy_i)`` (each as accepted by :func:`solve`).
        executor: ``"serial"`` (in this process, in order) or ``"process"`` (a pool of
            ``n_jobs`` worker processes started with ``spawn``; the agents are split into
            about ``n_jobs * chunks_per_job`` chunks, one task each).
        n_jobs: pool size for ``"process"``; default ``os.cpu_count()``.
        solve_kwargs: keyword options passed to every :func:`solve` call
            (``regularizer``, ``lam``, ``eps``, ``theta_max``, ``solver``, ``options``).

    Returns:
        agent -> result, in the order of ``problems``.

    Raises:
        PerAgentSolveError: one or more agents failed; ``.results`` holds the others.
    """
    if not isinstance(problems, Mapping):
        raise TypeError(
            f"problems must be a mapping agent -> (P, policy); got {type(problems).__name__}"
        )
    if executor not in EXECUTORS:
        raise ValidationError(f"executor must be one of {', '.join(EXECUTORS)}; got {executor!r}")
    if n_jobs is not None and (
        isinstance(n_jobs, bool) or not isinstance(n_jobs, int) or n_jobs < 1
    ):
        raise ValidationError(f"n_jobs must be a positive int or None; got {n_jobs!r}")
    if (
        isinstance(chunks_per_job, bool)
        or not isinstance(chunks_per_job, int)
        or chunks_per_job < 1
    ):
        raise ValidationError(f"chunks_per_job must be a positive int; got {chunks_per_job!r}")
    items = []
    for agent, pair in problems.items():
        if not isinstance(pair, tuple) or len(pair) != 2:
            raise ValidationError(f"problems[{agent!r}] must be a (P, policy) tuple")
        items.append((agent, pair[0], pair[1]))

    if executor == "serial" or len(items) <= 1:
        done = _solve_chunk(items, solve_kwargs)
    else:
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        workers = min(n_jobs or os.cpu_count() or 1, len(items))
        tasks = _chunks([(a, _compact(P), pol) for a, P, pol in items], workers * chunks_per_job)
        # spawn: HiGHS keeps a thread pool, and forking a threaded process is unsafe.
        ctx = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=workers, mp_context=ctx) as pool:
            futures = [pool.submit(_solve_chunk, task, solve_kwargs) for task in tasks]
            done = [row for fut in futures for row in fut.result()]

    results: dict[Hashable, IRLResult] = {}
    failures: dict[Hashable, str] = {}
    for agent, result, error in done:
        if error is None and result is not None:
            results[agent] = result
        else:
            failures[agent] = error or "no result"
    if failures:
        raise PerAgentSolveError(results, failures)
    return results
