"""The agent-wise decomposition of eq. 17: one independent problem per agent (eq. 18 by
default, or average-reward maximum-entropy IRL with ``method="maxent"``)."""

from __future__ import annotations

import os
from collections.abc import Hashable, Mapping
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from mairl.errors import MairlError, ValidationError
from mairl.irl.maxent import MaxEntIRLResult, solve_maxent
from mairl.irl.solve import IRLResult, solve
from mairl.parallel.executors import (
    EXECUTOR_NAMES,
    Executor,
    TaskFailures,
    _chunks,  # noqa: F401  (re-exported: the chunking rule lives with the executors)
    get_executor,
)

PER_AGENT_METHODS = ("lp", "full", "generate", "maxent")


class PerAgentSolveError(MairlError):
    """Some agents' programs failed.

    Attributes:
        results: agent -> result (:class:`IRLResult` or :class:`MaxEntIRLResult`) for the
            agents that succeeded.
        failures: agent -> error message (exception type and text) for the others.
    """

    def __init__(
        self,
        results: dict[Hashable, IRLResult | MaxEntIRLResult],
        failures: dict[Hashable, str],
    ) -> None:
        names = ", ".join(repr(a) for a in list(failures)[:5])
        more = f" and {len(failures) - 5} more" if len(failures) > 5 else ""
        first = next(iter(failures.values()))
        super().__init__(
            f"{len(failures)} of {len(results) + len(failures)} agent problems failed "
            f"({names}{more}); first: {first}"
        )
        self.results = results
        self.failures = failures


class WorkerStartError(MairlError, RuntimeError):
    """The process pool's workers could not start (they re-import ``__main__``)."""


_FIX = (
    "run the code from a file whose entry point is guarded by "
    "'if __name__ == \"__main__\":', or pass executor='serial' or executor='ray'"
)


def _check_spawnable_main() -> None:
    """Raise :class:`WorkerStartError` before starting workers that cannot start.

    Spawned workers run the main module's file again (as ``__mp_main__``) before they
    take a task; a main module read from standard input (``python - < script.py``) has
    no file to run, so every worker would die and the pool report only
    ``BrokenProcessPool``.
    """
    import sys

    main = sys.modules.get("__main__")
    if getattr(getattr(main, "__spec__", None), "name", None):
        return  # ``python -m pkg.mod``: workers import it by name
    path = getattr(main, "__file__", None)
    if path is not None and not os.path.isfile(path):
        raise WorkerStartError(
            f"executor='process' cannot start its workers: each worker re-imports the main "
            f"module from {path!r}, which is not a file (a script read from standard input?); "
            + _FIX
        )


def _solve_one(item: tuple[Any, Any], kwargs: dict[str, Any]) -> IRLResult | MaxEntIRLResult:
    """One agent's problem (a module-level function, so every executor can ship it)."""
    P, data = item
    model = P.expand() if isinstance(P, _StackedRows) else P
    options = dict(kwargs)
    method = options.pop("method", "lp")
    if method == "maxent":
        states, actions = data
        return solve_maxent(model, states, actions, **options)
    return solve(model, data, method="auto" if method == "lp" else method, **options)


@dataclass(frozen=True)
class _StackedRows:
    """A dense ``(A, N, N)`` model sent to a worker as one ``(A * N, N)`` CSR matrix."""

    matrix: sp.csr_matrix
    n_actions: int

    def expand(self) -> np.ndarray:
        """The dense ``(A, N, N)`` model again: the worker then builds the program by the
        dense route, as the serial executor does (the same program, in less time)."""
        n = self.matrix.shape[1]
        return self.matrix.toarray().reshape(self.n_actions, n, n)


def _compact(P: Any) -> Any:
    """A mostly-zero dense ``(A, N, N)`` array as stacked CSR rows: a cheaper pickle."""
    if isinstance(P, np.ndarray) and P.ndim == 3 and P.size and P.shape[1] == P.shape[2]:
        if np.count_nonzero(P) < 0.3 * P.size:
            return _StackedRows(sp.csr_matrix(P.reshape(-1, P.shape[2])), P.shape[0])
    return P


def solve_per_agent(
    problems: Mapping[Hashable, tuple[object, object]],
    *,
    method: str = "lp",
    executor: str | Executor = "serial",
    n_jobs: int | None = None,
    chunks_per_job: int = 4,
    ray_address: str | None = None,
    **solve_kwargs: Any,
) -> dict[Hashable, IRLResult | MaxEntIRLResult]:
    """Solve every agent's problem: ``{agent: (P_i, data_i)} -> {agent: result}``.

    Args:
        problems: agent name -> ``(P_i, policy_i)`` (each as accepted by :func:`solve`) for
            ``method="lp"``; ``(P_i, (states_i, actions_i))`` (the demonstrated pairs, as
            accepted by :func:`mairl.irl.solve_maxent`) for ``method="maxent"``.
        method: ``"lp"`` (eq. 18, :class:`IRLResult`; the default: :func:`solve` picks the
            formulation and solver per agent by size), ``"full"`` or ``"generate"`` (eq. 18
            with that formulation forced, see :func:`solve`), or ``"maxent"``
            (average-reward maximum-entropy IRL, :class:`MaxEntIRLResult`).
        executor: ``"serial"`` (in this process, in order), ``"process"`` (a pool of
            ``n_jobs`` worker processes started with ``spawn``; the agents are split into
            about ``n_jobs * chunks_per_job`` chunks, one task each), ``"ray"`` (Ray tasks,
            at ``ray_address`` / ``RAY_ADDRESS`` or a local Ray), or an
            :class:`mairl.parallel.Executor` instance (kept open; the caller closes it).
        n_jobs: pool size for ``"process"`` (default ``os.cpu_count()``) or the CPUs of a
            local Ray.
        solve_kwargs: keyword options passed to every :func:`solve` call
            (``regularizer``, ``lam``, ``eps``, ``theta_max``, ``solver``, ``options``), or
            to every :func:`mairl.irl.solve_maxent` call (``features``, ``l2``, ...).

    Returns:
        agent -> result, in the order of ``problems``.

    Raises:
        PerAgentSolveError: one or more agents failed; ``.results`` holds the others.
    """
    if method not in PER_AGENT_METHODS:
        raise ValidationError(
            f"method must be one of {', '.join(PER_AGENT_METHODS)}; got {method!r}"
        )
    if not isinstance(problems, Mapping):
        raise TypeError(
            f"problems must be a mapping agent -> (P, policy); got {type(problems).__name__}"
        )
    if not isinstance(executor, Executor) and executor not in EXECUTOR_NAMES:
        raise ValidationError(
            f"executor must be one of {', '.join(EXECUTOR_NAMES)}; got {executor!r}"
        )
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
    agents, items = [], []
    for agent, pair in problems.items():
        if not isinstance(pair, tuple) or len(pair) != 2:
            raise ValidationError(f"problems[{agent!r}] must be a (P, policy) tuple")
        if method == "maxent" and (not isinstance(pair[1], (tuple, list)) or len(pair[1]) != 2):
            raise ValidationError(
                f"problems[{agent!r}] must be a (P, (states, actions)) tuple for method='maxent'"
            )
        agents.append(agent)
        items.append(pair)

    owned = not isinstance(executor, Executor)
    if isinstance(executor, Executor):
        runner = executor
    elif executor == "serial" or len(items) <= 1:
        runner = get_executor("serial")
    elif executor == "process":
        runner = get_executor("process", n_jobs=n_jobs, chunks_per_job=chunks_per_job)
    else:
        runner = get_executor(
            "ray", address=ray_address, num_cpus=n_jobs, chunks_per_worker=chunks_per_job
        )
    if runner.name != "serial":
        items = [(_compact(P), pol) for P, pol in items]
    if runner.name == "process":
        _check_spawnable_main()
    try:
        shared = dict(solve_kwargs, method=method)
        values = runner.map(_solve_one, items, shared=shared, names=agents)
    except BrokenProcessPool as exc:
        raise WorkerStartError(
            "executor='process': a worker process died (the workers' own output above "
            "says why). The usual cause: spawned workers re-import the main script, and an "
            "unguarded script starts the pool again inside each worker; " + _FIX
        ) from exc
    except TaskFailures as exc:
        results = {a: r for a, r in zip(agents, exc.results, strict=True) if a not in exc.failures}
        raise PerAgentSolveError(results, dict(exc.failures)) from None
    finally:
        if owned:
            runner.close()
    return dict(zip(agents, values, strict=True))
