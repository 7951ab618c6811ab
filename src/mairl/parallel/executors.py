"""Executors: run one function over many items, serially, in a process pool, or on Ray.

Every executor has the same contract (:class:`Executor`):

* ``map(fn, items, *, shared=None, names=None)`` returns ``fn(item)`` (or
  ``fn(item, shared)`` when ``shared`` is given) for every item, in input order;
* a failing item never loses the others: every item runs, and if any raised,
  :class:`TaskFailures` is raised with ``.results`` (``None`` at the failed positions)
  and ``.failures`` (item name -> ``"ExcType: message"``);
* ``shared`` is a read-only object every task needs (e.g. large arrays or solver options).
  The serial executor passes it as is, the process pool pickles it once per call and
  unpickles it once per worker, Ray puts it in the object store once and passes the ref.

Randomness must not depend on the executor or on worker order: derive one seed per item
up front with :func:`spawn_seeds` and make it part of the item.
"""

from __future__ import annotations

import contextlib
import math
import os
import pickle
import signal
import threading
from collections.abc import Callable, Hashable, Iterator, Sequence
from typing import Any

import numpy as np

from mairl.errors import MairlError, ValidationError

EXECUTOR_NAMES = ("serial", "process", "ray")


class TaskFailures(MairlError):
    """Some items of an executor map failed.

    Attributes:
        results: list in input order; ``None`` where the item failed.
        failures: item name -> ``"ExceptionType: message"``, in input order.
    """

    def __init__(self, results: list[Any], failures: dict[Hashable, str]) -> None:
        names = ", ".join(repr(a) for a in list(failures)[:5])
        more = f" and {len(failures) - 5} more" if len(failures) > 5 else ""
        first = next(iter(failures.values()))
        super().__init__(
            f"{len(failures)} of {len(results)} tasks failed ({names}{more}); first: {first}"
        )
        self.results = results
        self.failures = failures


def spawn_seeds(seed: int | np.random.SeedSequence | None, n: int) -> list[np.random.SeedSequence]:
    """``n`` independent child seed sequences of ``seed``, one per task.

    Task ``k`` always gets child ``k``, whatever executor or worker runs it.
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 0:
        raise ValidationError(f"n must be a non-negative int; got {n!r}")
    root = seed if isinstance(seed, np.random.SeedSequence) else np.random.SeedSequence(seed)
    return list(root.spawn(int(n)))


def _run_chunk(
    fn: Callable[..., Any], chunk: list[Any], shared: Any, has_shared: bool
) -> list[tuple[Any, str | None]]:
    """Run ``fn`` on each item of a chunk; capture each failure instead of raising."""
    out: list[tuple[Any, str | None]] = []
    for item in chunk:
        try:
            out.append((fn(item, shared) if has_shared else fn(item), None))
        except Exception as exc:  # reported per item, never lost
            out.append((None, f"{type(exc).__name__}: {exc}"))
    return out


def _collect(rows: list[tuple[Any, str | None]], names: Sequence[Hashable]) -> list[Any]:
    results = [value for value, _ in rows]
    failures = {names[k]: err for k, (_, err) in enumerate(rows) if err is not None}
    if failures:
        raise TaskFailures(results, failures)
    return results


def _check_names(items: list[Any], names: Sequence[Hashable] | None) -> list[Hashable]:
    if names is None:
        return list(range(len(items)))
    out = list(names)
    if len(out) != len(items):
        raise ValidationError(f"names has {len(out)} entries for {len(items)} items")
    return out


def _chunks(items: list[Any], n_chunks: int) -> list[list[Any]]:
    size = max(1, math.ceil(len(items) / max(1, n_chunks)))
    return [items[i : i + size] for i in range(0, len(items), size)]


def _positive(name: str, value: object, *, allow_none: bool = True) -> int | None:
    if value is None and allow_none:
        return None
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise ValidationError(f"{name} must be a positive int; got {value!r}")
    return int(value)


class Executor:
    """Base class: subclasses implement :meth:`_map_rows`."""

    name = "base"

    def map(
        self,
        fn: Callable[..., Any],
        items: Sequence[Any],
        *,
        shared: Any = None,
        names: Sequence[Hashable] | None = None,
    ) -> list[Any]:
        """``[fn(item) or fn(item, shared) for item in items]`` in input order.

        Raises:
            TaskFailures: one or more items raised; the others' results are kept.
        """
        if not callable(fn):
            raise TypeError(f"fn must be callable; got {type(fn).__name__}")
        seq = list(items)
        labels = _check_names(seq, names)
        if not seq:
            return []
        return _collect(self._map_rows(fn, seq, shared, shared is not None), labels)

    def _map_rows(
        self, fn: Callable[..., Any], items: list[Any], shared: Any, has_shared: bool
    ) -> list[tuple[Any, str | None]]:
        raise NotImplementedError

    def close(self) -> None:
        """Release workers (a no-op for executors without any)."""

    def __enter__(self) -> Executor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def __repr__(self) -> str:
        return f"{type(self).__name__}()"


class SerialExecutor(Executor):
    """Runs every item in this process, in order."""

    name = "serial"

    def _map_rows(self, fn, items, shared, has_shared):
        return _run_chunk(fn, items, shared, has_shared)


# Worker-side cache of the unpickled shared object of the current map call.
_WORKER_SHARED: dict[str, Any] = {}


def _process_chunk(
    fn: Callable[..., Any], chunk: list[Any], token: str, blob: bytes | None
) -> list[tuple[Any, str | None]]:
    _quiet_on_signals()
    if blob is None:
        return _run_chunk(fn, chunk, None, False)
    if token not in _WORKER_SHARED:
        _WORKER_SHARED.clear()  # keep only the latest call's object
        _WORKER_SHARED[token] = pickle.loads(blob)
    return _run_chunk(fn, chunk, _WORKER_SHARED[token], True)


def _exit_on_signal(signum: int, frame: object) -> None:
    raise SystemExit(128 + signum)


_STOP_SIGNALS = (signal.SIGINT, signal.SIGTERM)


@contextlib.contextmanager
def _signals_deferred() -> Iterator[None]:
    """SIGINT / SIGTERM wait while workers are started (``submit`` starts them). A worker
    inherits the blocked signal mask, so it starts with the two blocked and takes them at
    its first task (:func:`_quiet_on_signals`) instead of raising in the middle of its
    imports. In the parent (main thread) the Python handlers are held off too: an exception
    in the middle of a start leaves the worker reading half its start-up data (an
    ``EOFError`` traceback); a signal that came meanwhile is handled when all are started."""
    held: dict[int, Any] = {}
    pending: list[int] = []
    if threading.current_thread() is threading.main_thread():
        for signum in _STOP_SIGNALS:
            handler = signal.getsignal(signum)
            if callable(handler):
                held[signum] = handler
                signal.signal(signum, lambda got, frame: pending.append(got))
    blocking = hasattr(signal, "pthread_sigmask")
    previous = signal.pthread_sigmask(signal.SIG_BLOCK, _STOP_SIGNALS) if blocking else None
    try:
        yield
    finally:
        if previous is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, previous)
        for signum, handler in held.items():
            signal.signal(signum, handler)
        for signum in dict.fromkeys(pending):
            held[signum](signum, None)  # e.g. raises KeyboardInterrupt now


def _quiet_on_signals() -> None:
    """In a worker, before each task: Ctrl-C (a terminal signals the whole process group)
    and SIGTERM end the task and the worker with status 130 / 143 and no traceback; the
    parent reports the interrupt. (A ``KeyboardInterrupt`` in a worker prints a traceback,
    and a worker killed by SIGTERM leaves the pool's semaphores to the resource tracker,
    which warns.) A signal the parent ignores stays ignored."""
    for signum in _STOP_SIGNALS:
        if signal.getsignal(signum) not in (signal.SIG_IGN, _exit_on_signal):
            signal.signal(signum, _exit_on_signal)
    if hasattr(signal, "pthread_sigmask"):
        signal.pthread_sigmask(signal.SIG_UNBLOCK, _STOP_SIGNALS)


class ProcessExecutor(Executor):
    """A local pool of ``n_jobs`` processes (``spawn``) fed with chunks of items.

    The items are split into about ``n_jobs * chunks_per_job`` chunks, one task each, so
    a map over 1,000 small problems pays a few dozen pickles, not a thousand. The pool is
    started on first use and kept until :meth:`close` (or the ``with`` block) ends, so
    repeated maps do not pay the start-up again. ``fn`` and the items must be picklable
    (module-level functions); scripts must guard their entry point with
    ``if __name__ == "__main__":``.
    """

    name = "process"

    def __init__(self, n_jobs: int | None = None, *, chunks_per_job: int = 4) -> None:
        self.n_jobs = _positive("n_jobs", n_jobs) or os.cpu_count() or 1
        self.chunks_per_job = _positive("chunks_per_job", chunks_per_job, allow_none=False)
        self._pool: Any = None
        self._calls = 0

    def _ensure_pool(self) -> Any:
        if self._pool is None:
            import multiprocessing
            from concurrent.futures import ProcessPoolExecutor

            # spawn: HiGHS and Numba keep thread pools, and forking a threaded process is unsafe.
            ctx = multiprocessing.get_context("spawn")
            self._pool = ProcessPoolExecutor(max_workers=self.n_jobs, mp_context=ctx)
        return self._pool

    def _map_rows(self, fn, items, shared, has_shared):
        if len(items) == 1 and self._pool is None:
            return _run_chunk(fn, items, shared, has_shared)  # not worth a pool
        pool = self._ensure_pool()
        self._calls += 1
        token = f"{os.getpid()}-{id(self)}-{self._calls}"
        blob = pickle.dumps(shared, protocol=pickle.HIGHEST_PROTOCOL) if has_shared else None
        tasks = _chunks(items, self.n_jobs * int(self.chunks_per_job or 1))
        with _signals_deferred():  # (submit starts the workers)
            futures = [pool.submit(_process_chunk, fn, task, token, blob) for task in tasks]
        try:
            return [row for fut in futures for row in fut.result()]
        except SystemExit as exc:  # a worker stopped by a signal of its own
            raise MairlError(
                f"a worker process was stopped by a signal (status {exc.code})"
            ) from None

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def __repr__(self) -> str:
        return f"ProcessExecutor(n_jobs={self.n_jobs}, chunks_per_job={self.chunks_per_job})"


def import_ray() -> Any:
    try:
        import ray
    except ImportError as exc:
        raise ImportError("the Ray executor needs Ray: pip install 'mairl[ray]'") from exc
    return ray


def _ray_chunk(
    fn: Callable[..., Any], chunk: list[Any], shared: Any, has_shared: bool
) -> list[tuple[Any, str | None]]:
    # Ray resolves a top-level ObjectRef argument before the call: ``shared`` arrives as
    # the object itself (numpy arrays zero-copy from the object store).
    return _run_chunk(fn, chunk, shared, has_shared)


class RayExecutor(Executor):
    """Tasks on a Ray cluster: an existing one or a local one started on first use.

    ``address`` (or the ``RAY_ADDRESS`` environment variable) connects to a running
    cluster, e.g. ``"ray://head:10001"`` or ``"auto"``; without either, a local Ray is
    started with ``num_cpus`` CPUs. If Ray is already initialised in this process, it is
    used as is. ``shared`` is put in the object store once per map and every task gets the
    reference. Items go in about ``n_workers * chunks_per_worker`` chunks. Ray is shut
    down by :meth:`close` only if this executor started it.
    """

    name = "ray"

    def __init__(
        self,
        address: str | None = None,
        *,
        num_cpus: int | None = None,
        chunks_per_worker: int = 4,
        init_options: dict[str, Any] | None = None,
    ) -> None:
        if address is not None and not isinstance(address, str):
            raise TypeError(f"address must be a string or None; got {type(address).__name__}")
        self.address = address or os.environ.get("RAY_ADDRESS") or None
        self.num_cpus = _positive("num_cpus", num_cpus)
        self.chunks_per_worker = _positive("chunks_per_worker", chunks_per_worker, allow_none=False)
        self.init_options = dict(init_options or {})
        self._started = False
        self._remote: Any = None

    def _ensure_ray(self) -> Any:
        ray = import_ray()
        if not ray.is_initialized():
            opts: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False}
            if self.address is not None:
                opts["address"] = self.address
            elif self.num_cpus is not None:
                opts["num_cpus"] = self.num_cpus
            opts.update(self.init_options)
            ray.init(**opts)
            self._started = True
        if self._remote is None:
            self._remote = ray.remote(_ray_chunk)
        return ray

    def start(self) -> None:
        """Connect to (or start) Ray now instead of on the first map."""
        self._ensure_ray()

    def _map_rows(self, fn, items, shared, has_shared):
        ray = self._ensure_ray()
        workers = max(1, int(ray.cluster_resources().get("CPU", 1)))
        shared_ref = ray.put(shared) if has_shared else None
        fn_ref = ray.put(fn)
        tasks = _chunks(items, workers * int(self.chunks_per_worker or 1))
        refs = [self._remote.remote(fn_ref, task, shared_ref, has_shared) for task in tasks]
        return [row for chunk in ray.get(refs) for row in chunk]

    def close(self) -> None:
        if self._started:
            import_ray().shutdown()
            self._started = False
            self._remote = None

    def __repr__(self) -> str:
        return f"RayExecutor(address={self.address!r}, num_cpus={self.num_cpus})"


def get_executor(name: str | Executor = "serial", **options: Any) -> Executor:
    """An executor by name: ``"serial"``, ``"process"`` (``n_jobs``, ``chunks_per_job``) or
    ``"ray"`` (``address``, ``num_cpus``, ``chunks_per_worker``, ``init_options``).

    An :class:`Executor` instance is returned unchanged (``options`` must then be empty).
    """
    if isinstance(name, Executor):
        if options:
            raise ValidationError(f"options {sorted(options)} given with an executor instance")
        return name
    if not isinstance(name, str) or name.lower() not in EXECUTOR_NAMES:
        raise ValidationError(f"executor must be one of {', '.join(EXECUTOR_NAMES)}; got {name!r}")
    kind = name.lower()
    try:
        if kind == "serial":
            if options:
                raise TypeError(f"unexpected options {sorted(options)}")
            return SerialExecutor()
        if kind == "process":
            return ProcessExecutor(**options)
        return RayExecutor(**options)
    except TypeError as exc:
        raise ValidationError(f"bad options for the {kind} executor: {exc}") from exc
