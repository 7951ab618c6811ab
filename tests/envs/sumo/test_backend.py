"""libsumo's pyarrow-version warning: why it does not apply to the wheel, and that it is
silenced only then (the traci binding stays the pure-Python one)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

pytest.importorskip("libsumo")
pytestmark = pytest.mark.sumo

from mairl.envs.sumo.backend import libsumo_has_private_arrow  # noqa: E402

SRC = str(Path(__file__).resolve().parents[3] / "src")


def _python(code: str) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": SRC}
    env.pop("LIBSUMO_AS_TRACI", None)
    return subprocess.run(
        [sys.executable, "-c", code],
        capture_output=True,
        text=True,
        env=env,
        timeout=120,
        check=True,
    )


def test_libsumo_and_pyarrow_share_a_process(tmp_path):
    """libsumo writes Parquet with its own Arrow while pyarrow's is loaded, and pyarrow
    reads it back: the two Arrow copies do not interfere."""
    pytest.importorskip("pyarrow")
    if not libsumo_has_private_arrow():
        pytest.skip("this libsumo links a shared Arrow")
    out = tmp_path / "fcd.parquet"
    code = f"""
import pyarrow.parquet as pq
from mairl.envs.sumo.backend import import_backend, sumo_tool
from mairl.envs.sumo.scenarios import resco
import traci
sc = resco("grid4x4")
ls = import_backend("libsumo")
ls.start([sumo_tool("sumo"), "-n", str(sc.net_file), "-r", str(sc.route_files[0]),
          "--end", "60", "--fcd-output", {str(out)!r}, "--no-step-log", "true"])
for _ in range(60):
    ls.simulationStep()
ls.close()
table = pq.read_table({str(out)!r})
print("rows", table.num_rows, "libsumo-as-traci", traci.isLibsumo())
"""
    done = _python(code)
    assert "Warning! pyarrow" not in done.stdout + done.stderr
    rows = int(done.stdout.split("rows")[1].split()[0])
    assert rows > 0
    assert "libsumo-as-traci False" in done.stdout
    assert (
        "LIBSUMO_AS_TRACI"
        not in _python(
            "from mairl.envs.sumo.backend import import_backend; import os; "
            "import_backend('libsumo'); print(sorted(os.environ))"
        ).stdout
    )


def test_the_warning_stays_for_a_shared_arrow():
    """Without a private Arrow copy the import is left alone: the same output as a bare
    ``import libsumo`` (which, with this pyarrow, is the warning when versions differ)."""
    bare = _python("import libsumo").stdout
    patched = _python(
        "import mairl.envs.sumo.backend as bk\n"
        "bk.libsumo_has_private_arrow = lambda: False\n"
        "bk.import_backend('libsumo')"
    ).stdout
    assert patched == bare


@pytest.mark.parametrize(
    "banner, version, undeparted",
    [
        ("Eclipse SUMO sumo Version 1.9.2\n Build features: Linux", "1.9.2", False),
        ("Eclipse SUMO sumo 1.28.0\n Build features: Linux", "1.28.0", True),
        ("something else\n", "unknown", True),
    ],
)
def test_sumo_version_from_the_binary_s_banner(tmp_path, monkeypatch, banner, version, undeparted):
    """Both banners SUMO has printed (``Version 1.9.2`` in 1.9, ``sumo 1.28.0`` now); only
    SUMO 1.9 gets no ``--tripinfo-output.write-undeparted``."""
    from mairl.envs.sumo import backend as bk

    fake = tmp_path / "sumo"
    fake.write_text(f"#!/bin/sh\nprintf '{banner}'\n")
    fake.chmod(0o755)
    monkeypatch.setattr(bk, "sumo_tool", lambda name: str(fake))
    assert bk.sumo_version() == version
    assert bk.writes_undeparted() is undeparted


def test_sumo_version_of_the_installed_sumo():
    from mairl.envs.sumo.backend import sumo_version

    assert [int(x) >= 0 for x in sumo_version().split(".")] == [True] * 3
