"""``executor="process"`` names the cause and the fix when its workers cannot start."""

from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[2] / "src"
SCRIPT = """
import numpy as np
from mairl.irl import solve_per_agent
from mairl.mdp import random_mdp
P, _ = random_mdp(12, 3, seed=0, branching=4)
problems = {i: (P, np.zeros(12, int)) for i in range(4)}
print("solved", len(solve_per_agent(problems, executor="process", n_jobs=2)))
"""


def error_line(stderr: str) -> str:
    """The traceback's last line, ``module.ErrorName: message`` (at exit, multiprocessing's
    resource tracker may print a warning after it)."""
    lines = [
        ln for ln in stderr.strip().splitlines() if re.match(r"^[\w.]+(Error|Exception)\b", ln)
    ]
    assert lines, f"no exception line in stderr:\n{stderr}"
    return lines[-1]


def run(args: list[str], stdin: str | None = None) -> subprocess.CompletedProcess:
    env = dict(os.environ, PYTHONPATH=str(SRC))
    return subprocess.run(
        [sys.executable, *args], input=stdin, capture_output=True, text=True, env=env, timeout=300
    )


@pytest.mark.slow
def test_script_from_stdin_gets_the_cause_and_the_fix() -> None:
    proc = run(["-"], stdin=SCRIPT)
    assert proc.returncode != 0
    last = error_line(proc.stderr)
    assert "WorkerStartError" in last and "'<stdin>', which is not a file" in last
    assert "if __name__" in last and "executor='serial'" in last
    assert "BrokenProcessPool" not in last


@pytest.mark.slow
def test_unguarded_script_gets_the_cause_and_the_fix(tmp_path) -> None:
    script = tmp_path / "unguarded.py"
    script.write_text(SCRIPT)
    proc = run([str(script)])
    assert proc.returncode != 0
    last = error_line(proc.stderr)
    assert "WorkerStartError" in last and "unguarded script" in last


@pytest.mark.slow
def test_guarded_script_and_dash_c_work(tmp_path) -> None:
    script = tmp_path / "guarded.py"
    body = "\n".join("    " + line for line in SCRIPT.strip().splitlines())
    script.write_text(f"def main():\n{body}\n\n\nif __name__ == '__main__':\n    main()\n")
    assert "solved 4" in run([str(script)]).stdout
    assert "solved 4" in run(["-c", SCRIPT]).stdout
