"""``python -m mairl`` and the ``mairl`` console script: the command line as a process.

A process can be interrupted at any moment, also while the interpreter imports the
commands (NumPy, SciPy, ...) or shuts down after the command finished. Outside the
command itself (where :func:`mairl.cli.main` turns SIGINT / SIGTERM into exceptions, so
that temporary files are removed) a signal ends the process at once with the documented
status, 130 / 143, and one line, instead of a traceback or the interpreter's death by the
signal. This module imports the standard library only, so its handlers are in place
within the first milliseconds (only the interpreter's own start-up comes before them).
"""

import os
import signal
import sys

_STATUS = {signal.SIGINT: (130, b"mairl: error: interrupted\n"),
           signal.SIGTERM: (143, b"mairl: error: terminated\n")}  # fmt: skip


def _exit_at_once(signum: int, frame: object) -> None:
    status, line = _STATUS[signum]
    try:  # what the command printed must not be lost (stdout is buffered into a pipe)
        sys.stdout.flush()
    except BaseException:
        pass
    os.write(2, line)
    os._exit(status)


def _ignore_from_now_on() -> None:
    """The last exit callback: from here on SIGINT / SIGTERM are ignored, so the finished
    command keeps its status. Later in the shutdown Python resets the handlers it set to
    the default, and a signal then killed the process silently (status -15 / -2); handlers
    set to "ignore" it leaves alone."""
    for signum in _STATUS:
        if signal.getsignal(signum) is _exit_at_once:
            signal.signal(signum, signal.SIG_IGN)


def entry() -> None:
    """Run ``mairl`` with ``sys.argv`` and exit with its status."""
    import atexit

    atexit.register(_ignore_from_now_on)  # registered first: it runs after every other one
    for signum in _STATUS:
        if signal.getsignal(signum) != signal.SIG_IGN:  # a background job's ignored Ctrl-C
            signal.signal(signum, _exit_at_once)
    from mairl.cli import main

    status = main()
    for stream in (sys.stdout, sys.stderr):
        try:
            stream.flush()
        except (OSError, ValueError):
            pass
    sys.exit(status)


if __name__ == "__main__":
    entry()
