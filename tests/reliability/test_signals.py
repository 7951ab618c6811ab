"""SIGINT / SIGTERM at any moment of a ``mairl`` process: exit 130 / 143, one line, no
temporary file left.

The moments are made exact where timing cannot be: the child sends the signal to itself
while a named module is being imported (before the command runs, while the commands and
NumPy load, while the command's own imports run) or from an ``atexit`` hook (after the
command finished, while the interpreter shuts down). The signal then arrives where a
process started from a shell may get it, and where mairl once died by the signal (-15, -2)
or printed a ``KeyboardInterrupt`` traceback. Real signals from outside follow, sent as
soon as the process has its handlers and at later moments.
"""

from __future__ import annotations

import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from .helpers import subprocess_env

STATUS = {"SIGINT": (130, "mairl: error: interrupted"),
          "SIGTERM": (143, "mairl: error: terminated")}  # fmt: skip

# the child: signal itself at the import of MODULE (or at exit), then run ``python -m mairl``
CHILD = """
import atexit, importlib.abc, os, runpy, signal, sys, time
sig, module, *argv = sys.argv[1:]
sig = signal.Signals[sig]

swallow = module.startswith("swallow:")  # as compiled code that clears errors would
module = module.removeprefix("swallow:")

def send():
    try:
        os.kill(os.getpid(), sig)
        time.sleep(0.5)  # the handler runs here, at the latest
    except BaseException:
        if not swallow:
            raise

class SignalAtImport(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if module == "atexit" and name == "mairl.cli":  # an exit callback of a library
            sys.meta_path.remove(self)                  # mairl imports: it runs before
            atexit.register(send)                       # mairl's last one
        elif name == module:
            sys.meta_path.remove(self)
            send()
        return None

if module == "late-exit":  # registered before mairl's entry: it runs after mairl's last one
    atexit.register(send)
else:
    sys.meta_path.insert(0, SignalAtImport())
sys.argv = ["mairl", *argv]
runpy.run_module("mairl", run_name="__main__", alter_sys=True)
"""

DEMONSTRATE = ["demonstrate", "--steps", "100000", "--out", "d.parquet", "--no-progress"]
# module imported at that moment: first by the entry point, then while the commands load,
# then by the command itself once it runs
MOMENTS = {
    "mairl.cli": ["--version"],
    "numpy": ["--version"],
    "mairl.cli.common": ["--version"],
    "mairl.experiments.demonstrate": DEMONSTRATE,
    "atexit": ["--version"],
    # the exception of the signal swallowed: raised again when the command returns, or
    # a second later while it runs
    "swallow:numpy": ["--version"],
    "swallow:mairl.experiments.demonstrate": DEMONSTRATE,
}


def _child(sig: str, module: str, argv: list[str], cwd: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", CHILD, sig, module, *argv], cwd=cwd,
                          env=subprocess_env(), capture_output=True, text=True,
                          timeout=300, preexec_fn=_default_signals)  # fmt: skip


def _default_signals() -> None:  # as a terminal's foreground job has them
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _check(returncode: int, stderr: str, sig: str, folder: Path) -> None:
    status, line = STATUS[sig]
    assert returncode == status, stderr
    assert stderr.strip().splitlines() == [line]
    assert [p.name for p in folder.iterdir()] == []  # no temporary file, no partial output


@pytest.mark.parametrize("module", list(MOMENTS))
@pytest.mark.parametrize("sig", list(STATUS))
def test_a_signal_at_a_given_moment_exits_with_its_status(sig, module, tmp_path):
    proc = _child(sig, module, MOMENTS[module], tmp_path)
    _check(proc.returncode, proc.stderr, sig, tmp_path)
    if module == "atexit":  # the command had finished: its output is whole
        assert proc.stdout.strip() == "mairl 0.1.0"


@pytest.mark.parametrize("sig", list(STATUS))
def test_a_signal_after_the_last_exit_callback_leaves_the_finished_status(sig, tmp_path):
    # Past mairl's last exit callback Python resets its handlers to the default, and the
    # process used to die by the signal (-15 / -2, no line). The command had finished, so
    # it now keeps its own status.
    proc = _child(sig, "late-exit", ["--version"], tmp_path)
    assert proc.returncode == 0, (proc.returncode, proc.stderr)
    assert proc.stdout.strip() == "mairl 0.1.0" and "Traceback" not in proc.stderr


def test_our_exception_in_a_compiled_callback_is_not_printed(tmp_path):
    # Numba's compiler calls back into Python through ctypes; a signal there raised our
    # exception inside the callback, which Python printed as "Exception ignored" with a
    # traceback (the audit's "SIGTERM train at 1.5 s"). Ours is raised again later, so it
    # is not printed; any other exception still is.
    script = """
import ctypes
from mairl.cli import Terminated, _Signals
signals = _Signals()
signals.install()
def ours():
    raise Terminated
def other():
    raise ValueError("kept")
ctypes.CFUNCTYPE(None)(ours)()
ctypes.CFUNCTYPE(None)(other)()
signals.restore()
ctypes.CFUNCTYPE(None)(ours)()
"""
    proc = subprocess.run([sys.executable, "-c", script], cwd=tmp_path, env=subprocess_env(),
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    assert "ValueError: kept" in proc.stderr
    # once only: after restore() the default hook prints ours as well
    assert proc.stderr.count("mairl.cli.Terminated") == 1


def _catches(pid: int, signum: int) -> bool:
    """True once process ``pid`` has a handler of ``signum`` (Linux ``/proc``)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return False
    caught = int(re.search(r"SigCgt:\s*([0-9a-f]+)", status).group(1), 16)
    return bool(caught >> (signum - 1) & 1)


def _handlers_in(pid: int) -> bool:
    """True once the process catches SIGTERM (mairl's handlers are installed)."""
    return _catches(pid, signal.SIGTERM)


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="needs Linux /proc")
@pytest.mark.parametrize("delay", [0.0, 0.05, 0.5])
@pytest.mark.parametrize("sig", list(STATUS))
def test_a_signal_from_outside_soon_after_the_start(sig, delay, tmp_path):
    """Sent as soon as the process catches signals (the commands, NumPy and PyArrow still
    loading) and a little later; ``demonstrate`` runs far longer than that."""
    proc = subprocess.Popen([sys.executable, "-m", "mairl", *DEMONSTRATE], cwd=tmp_path,
                            env=subprocess_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=_default_signals)  # fmt: skip
    while proc.poll() is None and not _handlers_in(proc.pid):
        time.sleep(0.0005)
    time.sleep(delay)
    assert proc.poll() is None, proc.stderr.read()
    os.kill(proc.pid, signal.Signals[sig])
    _, err = proc.communicate(timeout=300)
    _check(proc.returncode, err, sig, tmp_path)


def test_main_gives_the_callers_handlers_back():
    from mairl.cli import main

    before = {s: signal.getsignal(s) for s in (signal.SIGINT, signal.SIGTERM)}
    assert main(["--version"]) == 0
    assert {s: signal.getsignal(s) for s in before} == before


# a parent with a process pool, as ``--executor process`` runs: signals the whole process
# group (what Ctrl-C at a terminal does) while the workers are busy or idle
POOL_CHILD = """
import signal, sys, time
from mairl.parallel import get_executor

class Stop(BaseException):
    pass

def stop(signum, frame):
    raise Stop

signal.signal(signal.SIGTERM, stop)
try:
    with get_executor("process", n_jobs=2) as pool:
        if sys.argv[1] == "starting":
            print("ready", flush=True)
        pool.map(time.sleep, [0.01, 0.01])  # the workers are up
        if sys.argv[1] != "starting":
            print("ready", flush=True)
        if sys.argv[1] in ("busy", "starting"):
            pool.map(time.sleep, [120, 120])
        else:
            time.sleep(120)
except (KeyboardInterrupt, Stop):
    print("parent stopped", file=sys.stderr)
    sys.exit(3)
"""


@pytest.mark.skipif(not Path(f"/proc/{os.getpid()}/task/{os.getpid()}/children").exists(),
                    reason="needs Linux /proc")  # fmt: skip
@pytest.mark.parametrize("phase", ["starting", "busy", "idle"])
@pytest.mark.parametrize("sig", list(STATUS))
def test_a_signal_to_the_process_group_leaves_one_line(sig, phase, tmp_path):
    """The pool's workers end quietly, and none outlives its parent: signalled as soon as
    a worker's interpreter is up (it still imports NumPy and mairl to unpickle its first
    task), while they run tasks, while idle."""
    proc = subprocess.Popen([sys.executable, "-c", POOL_CHILD, phase], cwd=tmp_path,
                            env=subprocess_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=_default_signals)  # fmt: skip
    assert proc.stdout.readline().strip() == "ready", proc.stderr.read()
    if phase == "starting":  # a worker's interpreter is up: it imports the task's modules
        while proc.poll() is None and not any(
            _catches(child, signal.SIGINT) for child in _children(proc.pid)
        ):
            time.sleep(0.001)
    else:
        time.sleep(0.5)  # the second map's tasks are in the workers' hands (or none is)
    os.killpg(proc.pid, signal.Signals[sig])
    _, err = proc.communicate(timeout=120)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:  # the resource tracker ends when its clients are gone
        try:
            os.killpg(proc.pid, 0)
        except ProcessLookupError:
            break
        time.sleep(0.1)
    else:
        pytest.fail("a process of the group outlived its parent")
    assert proc.returncode == 3, err
    assert err.strip().splitlines() == ["parent stopped"]  # no worker's traceback or warning


def _children(pid: int) -> list[int]:
    """The processes ``pid`` started (Linux)."""
    try:
        return [int(c) for c in Path(f"/proc/{pid}/task/{pid}/children").read_text().split()]
    except OSError:
        return []


def test_an_interrupt_as_the_temporary_file_is_made_leaves_nothing(tmp_path, monkeypatch):
    """The moment right after the temporary file exists, before it is locked (where a
    Ctrl-C once left ``.NAME.XXXX.tmp`` behind)."""
    import mairl.data.atomic as atomic

    real_lock = atomic._lock

    def lock(fd: int, *, wait: bool) -> bool:
        if wait:  # the writer's own new file (sweeps ask without waiting)
            raise KeyboardInterrupt
        return real_lock(fd, wait=wait)

    monkeypatch.setattr(atomic, "_lock", lock)
    (tmp_path / "out.json").write_text("old")
    with pytest.raises(KeyboardInterrupt):
        atomic.write_json(tmp_path / "out.json", {"new": 1})
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]
    assert (tmp_path / "out.json").read_text() == "old"


def test_an_interrupt_as_the_staging_folder_is_made_leaves_nothing(tmp_path, monkeypatch):
    from mairl.data.runs import RunFolder

    real_mkdir = Path.mkdir

    def mkdir(self: Path, *args, **kwargs) -> None:
        real_mkdir(self, *args, **kwargs)
        if self.name.startswith(".staging-"):
            raise KeyboardInterrupt  # right after it exists

    monkeypatch.setattr(Path, "mkdir", mkdir)
    (tmp_path / "run").mkdir()
    with pytest.raises(KeyboardInterrupt):
        with RunFolder(tmp_path / "run"):
            pass
    assert list((tmp_path / "run").iterdir()) == []


# Ctrl-C inside code that a compiled module runs with PyRun_String while it is imported:
# CPython then flags the KeyboardInterrupt as unhandled, and ``python -m`` ends the process
# by SIGINT at exit (-2) although mairl caught and reported it; mairl's own subclass of
# KeyboardInterrupt escapes the flag. (A sitecustomize module puts the hook in place
# before ``python -m mairl`` runs: only that way of running takes the flag's path.)
PYRUN_HOOK = """
import ctypes, importlib.abc, sys
run = ctypes.pythonapi.PyRun_String
run.restype = ctypes.py_object
run.argtypes = [ctypes.c_char_p, ctypes.c_int, ctypes.py_object, ctypes.py_object]
CODE = b"import os, signal, time\\nos.kill(os.getpid(), signal.SIGINT)\\ntime.sleep(0.5)\\n"

class SignalInPyRun(importlib.abc.MetaPathFinder):
    def find_spec(self, name, path, target=None):
        if name == "numpy":
            sys.meta_path.remove(self)
            run(CODE, 257, {}, {})  # 257: Py_file_input
        return None

sys.meta_path.insert(0, SignalInPyRun())
"""


def test_ctrl_c_inside_code_run_by_a_compiled_module_exits_130(tmp_path):
    (tmp_path / "hook").mkdir()
    (tmp_path / "hook" / "sitecustomize.py").write_text(PYRUN_HOOK)
    (tmp_path / "work").mkdir()
    env = subprocess_env()
    env["PYTHONPATH"] = os.pathsep.join([str(tmp_path / "hook"), env["PYTHONPATH"]])
    proc = subprocess.run([sys.executable, "-m", "mairl", "--version"], cwd=tmp_path / "work",
                          env=env, capture_output=True, text=True, timeout=300,
                          preexec_fn=_default_signals)  # fmt: skip
    _check(proc.returncode, proc.stderr, "SIGINT", tmp_path / "work")
