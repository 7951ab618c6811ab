"""Finding SUMO and starting simulations through libsumo or TraCI.

Nothing here imports SUMO at module import time. ``SUMO_HOME`` is taken from the
environment, or else from the installed ``eclipse-sumo`` wheel (``sumo.SUMO_HOME``).
libsumo runs SUMO inside this process (fast, but one simulation per process);
TraCI talks to a child ``sumo`` process over a socket (slower, any number at once).

libsumo prints a warning at import when the installed pyarrow's version differs from the
Arrow version SUMO was built against (SUMO uses Arrow for Parquet output). The PyPI
wheel carries its own renamed copy of Arrow (``libsumo.libs/libarrow-<hash>.so``), which
cannot clash with pyarrow's, so :func:`import_backend` silences that one check -- with
SUMO's own switch, ``LIBSUMO_AS_TRACI=quiet``, set only while libsumo is imported -- when
such a private copy is present, and leaves it on for a libsumo linked to a shared Arrow.
"""

from __future__ import annotations

import functools
import importlib.util
import itertools
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path
from types import ModuleType
from typing import Any

from mairl.errors import MairlError

INSTALL_HINT = "pip install 'mairl[sumo]'"
BACKENDS = ("libsumo", "traci")

_labels = itertools.count()
# The one simulation libsumo may run in this process (an owner object or None).
_libsumo_owner: list[object] = []


class SumoNotInstalledError(MairlError, ImportError):
    """SUMO (or one of its Python bindings) is missing; the message says what to install."""


class SumoError(MairlError, RuntimeError):
    """SUMO refused to start or failed while running; the message carries SUMO's reason."""


def sumo_home() -> Path:
    """The SUMO installation folder; sets ``SUMO_HOME`` from the ``sumo`` wheel when unset."""
    home = os.environ.get("SUMO_HOME")
    if home and Path(home, "bin").is_dir():
        return Path(home)
    try:
        import sumo  # the eclipse-sumo wheel
    except ImportError:
        sumo = None
    if sumo is not None and getattr(sumo, "SUMO_HOME", None):
        os.environ["SUMO_HOME"] = str(sumo.SUMO_HOME)
        return Path(sumo.SUMO_HOME)
    exe = shutil.which("sumo")
    if exe is not None:
        found = Path(exe).resolve().parent.parent
        os.environ["SUMO_HOME"] = str(found)
        return found
    raise SumoNotInstalledError(
        f"SUMO was not found (SUMO_HOME={home!r}, no 'sumo' package, no sumo on PATH); "
        f"install it with {INSTALL_HINT}"
    )


def sumo_tool(name: str) -> str:
    """Path of a SUMO executable such as ``sumo``, ``netgenerate`` or ``duarouter``."""
    home = sumo_home()
    for candidate in (home / "bin" / name, home / "bin" / f"{name}.exe"):
        if candidate.exists():
            return str(candidate)
    exe = shutil.which(name)
    if exe is None:
        raise SumoNotInstalledError(f"SUMO tool {name!r} not found under {home}; {INSTALL_HINT}")
    return exe


def sumo_version() -> str:
    """The version of the ``sumo`` binary :func:`start` runs (``"1.28.0"``; ``"unknown"``
    if its ``--version`` text has none), for results to say which simulator made them."""
    return _binary_version(sumo_tool("sumo"))


@functools.lru_cache(maxsize=8)
def _binary_version(binary: str) -> str:
    out = subprocess.run([binary, "--version"], capture_output=True, text=True, check=False)
    found = re.search(r"sumo(?: Version)? v?(\d+\.\d+\.\d+)", out.stdout)
    return found.group(1) if found else "unknown"


def writes_undeparted() -> bool:
    """Whether the ``sumo`` binary takes ``--tripinfo-output.write-undeparted`` as its own
    option: SUMO 1.9 (RESCO's) lists it but refuses it next to ``write-unfinished``, as a
    second value of that option, and so writes no rows for vehicles that never got in."""
    version = sumo_version()
    if version == "unknown":
        return True
    return tuple(int(x) for x in version.split(".")) >= (1, 10, 0)


def import_backend(name: str) -> ModuleType:
    """Import ``libsumo`` or ``traci`` (after locating SUMO_HOME), with an install hint."""
    if name not in BACKENDS:
        raise MairlError(f"backend must be one of {BACKENDS}; got {name!r}")
    sumo_home()
    try:
        if name == "libsumo":
            module = _import_libsumo()
        else:
            import traci as module
    except ImportError as exc:
        raise SumoNotInstalledError(f"cannot import {name} ({exc}); {INSTALL_HINT}") from exc
    return module


def libsumo_has_private_arrow() -> bool:
    """Whether the installed libsumo carries its own (renamed) Arrow library."""
    spec = importlib.util.find_spec("libsumo")
    if spec is None or spec.origin is None:
        return False
    vendored = Path(spec.origin).resolve().parent.parent / "libsumo.libs"
    return vendored.is_dir() and any(vendored.glob("libarrow-*.so*"))


def _import_libsumo() -> ModuleType:
    if "libsumo" in sys.modules:
        return sys.modules["libsumo"]
    if not libsumo_has_private_arrow():
        import libsumo

        return libsumo
    # traci first: with the variable below set, importing traci would load libsumo as traci.
    import traci  # noqa: F401

    key, before = "LIBSUMO_AS_TRACI", os.environ.get("LIBSUMO_AS_TRACI")
    os.environ[key] = "quiet"
    try:
        import libsumo
    finally:
        if before is None:
            del os.environ[key]
        else:
            os.environ[key] = before
    return libsumo


def traci_constants() -> Any:
    """``traci.constants`` (the variable ids, shared by libsumo)."""
    import_backend("traci")
    import traci.constants as tc

    return tc


def start(args: list[str], *, backend: str, owner: object) -> Any:
    """Start a simulation with command-line ``args`` (without the binary); return a handle.

    The handle has the TraCI domain attributes (``trafficlight``, ``lane``,
    ``simulation``, ``vehicle``), ``simulationStep()`` and ``close()``. libsumo can
    run one simulation per process: a second concurrent libsumo start raises and
    names the TraCI alternative.
    """
    module = import_backend(backend)
    cmd = [sumo_tool("sumo"), *args]
    if backend == "libsumo":
        if _libsumo_owner and _libsumo_owner[0] is not owner:
            raise SumoError(
                "libsumo already runs a simulation in this process (it allows only one); "
                "close that environment first or create this one with backend='traci'"
            )
        try:
            module.start(cmd)
        except Exception as exc:  # libsumo raises its own TraCIException / FatalError
            raise SumoError(f"SUMO failed to start: {exc}") from exc
        _libsumo_owner[:] = [owner]
        return module
    label = f"mairl-{os.getpid()}-{next(_labels)}"
    try:
        module.start(cmd, label=label, stdout=subprocess.DEVNULL)
    except Exception as exc:  # FatalTraCIError when sumo exits during start-up
        raise SumoError(f"SUMO failed to start: {exc}") from exc
    return module.getConnection(label)


def close(handle: Any, *, backend: str, owner: object) -> None:
    """Close a simulation started by :func:`start` (flushes SUMO's output files)."""
    try:
        handle.close()
    finally:
        if backend == "libsumo" and _libsumo_owner and _libsumo_owner[0] is owner:
            _libsumo_owner.clear()
