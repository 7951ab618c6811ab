"""The ``mairl`` command line: one module per command, none of them asking which simulator.

``main(argv)`` runs one command line and returns its status (in-process tests call it;
the console script and ``python -m mairl`` reach it through :func:`mairl.__main__.entry`).
Every option can also come from a TOML file (``--config FILE``, see :mod:`mairl.cli.config`).

Every failure ends with one line ``mairl: error: ...`` on stderr and no traceback
(``--debug`` shows it) and one exit status: 2 for bad input (an argument, a file given to
read, an output path that cannot be written), 1 for a failure of the run (a solver that
reached no optimum, SUMO failing, the disk full, an internal error), 130 when interrupted
(Ctrl-C) and 143 when terminated (SIGTERM); temporary files are removed on the way out.
Signals are caught from the start: :mod:`mairl.__main__` (the console script and
``python -m mairl``) installs handlers that exit at once with 130 / 143 before it imports
anything, :func:`main` replaces them while the command runs (so that cleanup code runs),
and puts them back for the interpreter's shutdown.
``--backend`` is kept as an alias of ``--simulator`` for one release.

Commands: ``example``, ``simulate``, ``demonstrate``, ``irl``, ``train``, ``evaluate``,
``reproduce`` and ``bench`` (from :mod:`mairl.comparison.cli`).
"""

from __future__ import annotations

import argparse
import errno
import os
import signal
import sys
import threading
from collections.abc import Sequence
from types import ModuleType
from typing import Any

from mairl import __version__
from mairl.errors import MairlError

# stdlib only above: the commands are imported by main(), after the signal handlers are in
COMMAND_NAMES = ("example", "simulate", "demonstrate", "irl", "train", "evaluate", "reproduce")
SIGNAL_STATUS = {signal.SIGINT: 130, signal.SIGTERM: 143}


def commands() -> tuple[ModuleType, ...]:
    """The command modules, in the order of ``mairl --help``."""
    import importlib

    return tuple(importlib.import_module(f"mairl.cli.{name}") for name in COMMAND_NAMES)


class Parser(argparse.ArgumentParser):
    """argparse with one-line errors (``mairl: error: argument --seed: ...``), status 2."""

    def error(self, message: str) -> None:  # type: ignore[override]
        self.exit(2, f"mairl: error: {message} (see '{self.prog} --help')\n")


class Terminated(BaseException):
    """SIGTERM, raised where the program is so that cleanup code runs (like Ctrl-C)."""


class Interrupted(KeyboardInterrupt):
    """Ctrl-C as mairl's handler raises it. A subclass, because CPython marks a bare
    ``KeyboardInterrupt`` that passes through code run by ``PyRun_String`` (which some
    compiled modules call while they are imported) as unhandled, and then ends the process
    by SIGINT at exit although the exception was caught and reported."""


def build_parser() -> argparse.ArgumentParser:
    parser = Parser(
        prog="mairl",
        description="Multi-agent inverse reinforcement learning in the average-reward setting.",
    )
    parser.add_argument("--version", action="version", version=f"mairl {__version__}")
    parser.add_argument("--debug", action="store_true", dest="debug_all",
                        help="show the Python traceback of an error")  # fmt: skip
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for command in commands():
        command.add_parser(sub)
    from mairl.comparison.cli import add_bench_parser  # argparse only: a cheap import

    add_bench_parser(sub)  # ``mairl bench irl`` (owned by mairl.comparison)
    return parser


def _subparsers(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    raise KeyError("sub-commands")  # pragma: no cover - the parser always has sub-commands


def _option_names(parser: argparse.ArgumentParser) -> set[str]:
    return {
        flag.lstrip("-").replace("-", "_") for a in parser._actions for flag in a.option_strings
    }


def _parse(parser: argparse.ArgumentParser, argv: Sequence[str] | None) -> argparse.Namespace:
    from mairl.cli.config import apply_config, load_toml

    args = parser.parse_args(argv)
    if getattr(args, "config", None):
        config = load_toml(args.config)
        subs = _subparsers(parser)
        known = set().union(*(_option_names(p) for p in subs.values()))
        env = apply_config(subs[args.command], config, command=args.command,
                           source=str(args.config), known=known, commands=set(subs))  # fmt: skip
        args = parser.parse_args(argv)  # again, now with the file's values as defaults
        args.env_config = env
    return args


def _exit_status(exc: BaseException) -> tuple[int, str]:
    """The exit status and the one-line message of an error."""
    if isinstance(exc, KeyboardInterrupt):
        return 130, "interrupted"
    if isinstance(exc, Terminated):
        return 143, "terminated"
    text = " ".join(line.strip() for line in str(exc).splitlines()
                    if line.strip() and line.strip() != "^") or type(exc).__name__  # fmt: skip
    if isinstance(exc, ValueError):  # ValidationError and its kin name the bad value
        return 2, text
    if isinstance(exc, MairlError):  # a solver without an optimum, SUMO, a full disk
        return 1, text
    if isinstance(exc, FileNotFoundError):
        return 2, text
    if isinstance(exc, OSError):  # a path given on the command line, else the run failed
        where = f": {exc.filename}" if exc.filename else ""
        reason = f"{exc.strerror or text}{where}"
        return (2 if exc.errno in (errno.EACCES, errno.EISDIR, errno.ENOTDIR, errno.EEXIST)
                else 1), reason  # fmt: skip
    if isinstance(exc, ImportError):  # a missing optional extra names what to install
        return 1, text
    if isinstance(exc, MemoryError):
        return 1, "out of memory"
    return 1, (f"internal error: {type(exc).__name__}: {text} (run again with --debug to see "
               "where; please report it)")  # fmt: skip


class _Signals:
    """What :func:`main` does with SIGINT / SIGTERM (main thread only): raise
    :class:`Interrupted` / :class:`Terminated` where the program is, so that cleanup code
    runs. Compiled code that clears errors (``PyErr_Clear``, e.g. attribute probes while a
    module is imported) can swallow that exception; so a signal is also remembered and
    raised again every ``REPEAT`` seconds until main() reports it (not while the program is
    already unwinding from it, in a ``finally`` block or an ``__exit__``), and the command's
    return is no success after one. An ignored SIGINT stays ignored: a shell starts
    background jobs so, Ctrl-C is not meant for them."""

    REPEAT = 1.0

    def __init__(self) -> None:
        self.saved: dict[int, object] = {}
        self.saved_hook: Any = sys.unraisablehook
        self.received: int | None = None
        self.reported = threading.Event()
        self._resent = False
        self._lock = threading.Lock()  # a resend never comes after hold()

    def install(self) -> None:
        if threading.current_thread() is not threading.main_thread():
            return
        # An exception raised inside a callback from compiled code (ctypes: Numba's
        # compiler) cannot propagate; Python prints it as "Exception ignored" with a
        # traceback. Ours are raised again (REPEAT), so they are not printed.
        self.saved_hook = sys.unraisablehook
        sys.unraisablehook = self._unraisable
        for signum in SIGNAL_STATUS:
            if signum == signal.SIGINT and signal.getsignal(signum) == signal.SIG_IGN:
                continue
            self.saved[signum] = signal.signal(signum, self._handler)

    def _unraisable(self, unraisable: Any) -> None:
        if not isinstance(unraisable.exc_value, (Interrupted, Terminated)):
            self.saved_hook(unraisable)

    def _handler(self, signum: int, frame: object) -> None:
        resent, self._resent = self._resent, False
        if resent and isinstance(sys.exc_info()[1], (Interrupted, Terminated)):
            self._repeat(signum)  # the cleanup of the first one still runs: later
            return
        if self.received is None:
            self.received = signum
        self._repeat(signum)
        raise Terminated if signum == signal.SIGTERM else Interrupted

    def _repeat(self, signum: int) -> None:
        timer = threading.Timer(self.REPEAT, self._resend, args=(signum,))
        timer.daemon = True
        timer.start()

    def _resend(self, signum: int) -> None:
        import _thread

        with self._lock:
            if not self.reported.is_set():
                self._resent = True
                _thread.interrupt_main(signum)  # the handler again, in the main thread

    def raise_unreported(self) -> None:
        """Raise the signal that came and whose exception never arrived (swallowed)."""
        if self.received is not None and not self.reported.is_set():
            raise Terminated if self.received == signal.SIGTERM else Interrupted

    def hold(self) -> None:
        """Ignore further signals (while the error is reported, the first one's status
        stands)."""
        with self._lock:
            self.reported.set()
        for signum in self.saved:
            signal.signal(signum, signal.SIG_IGN)

    def restore(self) -> None:
        with self._lock:
            self.reported.set()
        sys.unraisablehook = self.saved_hook
        for signum, handler in self.saved.items():
            signal.signal(signum, handler)  # type: ignore[arg-type]


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line ``argv`` (default ``sys.argv[1:]``); returns the exit status.
    The signal handlers come first, before any command (or NumPy) is imported, so that an
    interrupt while the program starts is the same one line and status; the caller's
    handlers are back when it returns."""
    signals = _Signals()
    raw: list[str] = []
    try:
        signals.install()
        raw = list(sys.argv[1:] if argv is None else argv)
        status = _run(argv, signals)
        signals.raise_unreported()
        return status
    except BaseException as exc:
        signals.hold()
        debug = "--debug" in raw[: raw.index("--")] if "--" in raw else "--debug" in raw
        status, message = _exit_status(exc)
        if debug:
            import traceback

            traceback.print_exception(exc)
        print(f"mairl: error: {message}", file=sys.stderr)
        return status
    finally:
        signals.restore()


def _run(parser_argv: Sequence[str] | None, signals: _Signals) -> int:
    try:
        parser = build_parser()
        args = _parse(parser, parser_argv)
        signals.raise_unreported()  # a signal swallowed while the commands were imported
        if getattr(args, "func", None) is None:
            parser.print_help()
            return 0
        return int(args.func(args))
    except SystemExit as exc:  # argparse: --help (0) or a bad argument (2)
        return exc.code if isinstance(exc.code, int) else (0 if exc.code is None else 2)
    except BrokenPipeError:  # the reader of stdout went away (``| head``): stop quietly
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
