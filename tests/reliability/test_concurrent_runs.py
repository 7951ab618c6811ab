"""Two runs into one output folder: the second is refused at once, the first's folder is
one whole run; two writers of one file leave one whole file."""

from __future__ import annotations

import json
import time

from mairl.cli import main
from mairl.data import read_demonstrations
from mairl.data.runs import LOCK_NAME, read_run

from .helpers import mairl_process


def test_a_second_reproduce_into_the_same_folder_is_refused(tmp_path, capsys):
    out = tmp_path / "run"
    first = mairl_process(["reproduce", "--quick", "--seed", "5", "--out", str(out),
                           "--no-progress"], tmp_path)  # fmt: skip
    start = time.monotonic()
    while not (out / LOCK_NAME).exists() and first.poll() is None:
        assert time.monotonic() - start < 120, "the first run never locked its folder"
        time.sleep(0.01)
    status = main(["reproduce", "--quick", "--seed", "0", "--out", str(out), "--no-progress"])
    err = capsys.readouterr().err.strip()
    assert status == 2
    assert err.startswith("mairl: error: ") and "in use by another mairl run" in err
    assert f"process {first.pid}" in err
    _, first_err = first.communicate(timeout=600)
    assert first.returncode == 0, first_err
    files = read_run(out)  # one complete run: every file checked against the manifest
    assert json.loads(files["results.json"].read_text())["config"]["seed"] == 5
    assert sorted(p.name for p in out.iterdir() if p.name.startswith(".")) == []


def test_two_writers_of_one_file_leave_one_whole_file(tmp_path):
    procs = [mairl_process(["demonstrate", "--steps", str(steps), "--out", "same.csv",
                            "--no-progress"], tmp_path) for steps in (200, 300)]  # fmt: skip
    for proc in procs:
        _, err = proc.communicate(timeout=300)
        assert proc.returncode == 0, err
    assert len(read_demonstrations(tmp_path / "same.csv")) in (4 * 200, 4 * 300)
    assert [p.name for p in tmp_path.iterdir()] == ["same.csv"]
