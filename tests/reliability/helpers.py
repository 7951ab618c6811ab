"""Helpers of the reliability tests: child processes that import this checkout's mairl."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

SRC = Path(__file__).resolve().parents[2] / "src"


def subprocess_env() -> dict[str, str]:
    """The environment of a child Python that imports this checkout's mairl."""
    path = os.pathsep.join([str(SRC), os.environ.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    return {**os.environ, "PYTHONPATH": path}


def python(code: str, cwd: Path, **kwargs) -> subprocess.Popen:
    """Start ``python -c code`` in ``cwd`` (stdout and stderr captured, text)."""
    return subprocess.Popen([sys.executable, "-c", code], cwd=cwd, env=subprocess_env(),
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            **kwargs)  # fmt: skip


def mairl_process(argv: list[str], cwd: Path) -> subprocess.Popen:
    """Start ``python -m mairl argv`` in ``cwd``."""
    return subprocess.Popen([sys.executable, "-m", "mairl", *argv], cwd=cwd,
                            env=subprocess_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)  # fmt: skip
