"""Every command fails with one line ``mairl: error: ...`` naming the bad thing, no
traceback, and exit status 2 (bad input) or 1 (a failure of the run); the issue's examples."""

from __future__ import annotations

import errno
import json
import os
import shutil

import numpy as np
import pytest

from mairl.cli import main


def _edit_npz(path, change):
    with np.load(path) as data:
        arrays = {k: data[k] for k in data.files}
    meta = json.loads(str(arrays["meta"]))
    change(arrays, meta)
    arrays["meta"] = np.array(json.dumps(meta))
    with open(path, "wb") as fh:
        np.savez(fh, **arrays)


def _run(argv, capsys):
    status = main([str(a) for a in argv])
    captured = capsys.readouterr()
    return status, captured.err


def _one_line(err):
    lines = [x for x in err.splitlines() if x.strip()]
    assert len(lines) == 1, err
    assert lines[0].startswith("mairl: error: "), err
    assert "Traceback" not in err
    return lines[0]


@pytest.fixture
def here(tmp_path, monkeypatch, files):
    """A fresh folder with copies of the valid files, as the working directory."""
    for f in (files.demos, files.csv, files.rewards, files.learner, files.config):
        shutil.copy(f, tmp_path / f.name)
    (tmp_path / "adir").mkdir()
    (tmp_path / "afile").write_text("keep\n")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def _npz_case(src, change):
    def setup(d):
        shutil.copy(d / src, d / "bad.npz")
        _edit_npz(d / "bad.npz", change)

    return setup


def _set(key, fn):
    def change(arrays, meta):
        arrays[key] = fn(arrays[key].copy())

    return change


def _put(value, index=0):
    def fn(a):
        a.flat[index] = value
        return a

    return fn


SIM = ["simulate", "--steps", "10", "--no-progress"]
TRAIN = ["train", "--rewards", "rewards.npz", "--steps", "10", "--out", "o.npz", "--no-progress"]
LEARNER = ["simulate", "--controller", "learner", "--learner", "bad.npz", "--steps", "10"]
REWARDS = ["train", "--rewards", "bad.npz", "--steps", "10", "--out", "o.npz"]
DEMO = ["demonstrate", "--steps", "10", "--out", "o.parquet", "--no-progress"]

CASES = {
    # the examples
    "learner successors out of range": (LEARNER, _npz_case("learner.npz", _set(
        "learner/g0/succ", _put(2**31 - 1))), 2, "bad.npz"),
    "learner NaN values": (LEARNER, _npz_case("learner.npz", _set(
        "learner/g0/h", _put(np.nan, 5))), 2, "bad.npz"),
    "learner wrong-shaped values": (LEARNER, _npz_case("learner.npz", _set(
        "learner/g0/h", lambda a: a[:, :80])), 2, "bad.npz"),
    "truncated rewards": (REWARDS, lambda d: (d / "bad.npz").write_bytes(
        (d / "rewards.npz").read_bytes()[:5000]), 2, "bad.npz"),
    "byte-flipped learner": (LEARNER, lambda d: (d / "bad.npz").write_bytes(
        _flip_member(d / "learner.npz", "learner/g0/h.npy")), 2, "bad.npz"),
    "directory as --demos": (["irl", "--demos", "adir"], None, 2, "adir"),
    "directory as --out": ([*DEMO[:-3], "--out", "adir"], None, 2, "adir"),
    "directory as --gif": ([*SIM, "--gif", "adir"], None, 2, "adir"),
    "directory as --config": (["example", "--config", "adir"], None, 2, "adir"),
    "binary TOML": (["example", "--config", "bad.toml"], lambda d: (d / "bad.toml").write_bytes(
        b"\xff\xfe\x00\x81" * 20), 2, "bad.toml"),
    "--env seed=3": ([*DEMO, "--env", "seed=3"], None, 2, "seed"),
    "--env rows=5": ([*DEMO, "--env", "rows=5"], None, 2, "rows"),
    "--env observation=counts": ([*DEMO, "--env", "observation=counts"], None, 2, "observation"),
    "--grid 1000x1000": ([*SIM, "--grid", "1000x1000"], None, 2, "GiB"),
    "reproduce --out an existing file": (["reproduce", "--quick", "--out", "afile"], None, 2,
                                         "afile"),
    "state=1e30 in a CSV": (["irl", "--demos", "bad.csv"], lambda d: _csv_cell(d, "1e30"), 2,
                            "1e+30 is not an integer"),
    "Parquet as --rewards": (["train", "--rewards", "demos.parquet", "--steps", "10"], None, 2,
                             "demos.parquet"),
    "--eps 2": (["irl", "--demos", "demos.parquet", "--eps", "2"], None, 2, "--eps"),
    "--seed -5": (["example", "--seed", "-5"], None, 2, "--seed"),
    "unknown top-level TOML key": (["example", "--config", "bad.toml"], lambda d: (
        d / "bad.toml").write_text("sed = 3\n"), 2, "'sed'"),
    "unknown TOML table": (["example", "--config", "bad.toml"], lambda d: (
        d / "bad.toml").write_text("[exmaple]\nseed = 3\n"), 2, "exmaple"),
    # more of the same kinds
    "missing --demos": (["irl", "--demos", "nope.parquet"], None, 2, "nope.parquet"),
    "FIFO as --demos": (["irl", "--demos", "pipe.parquet"], lambda d: os.mkfifo(
        d / "pipe.parquet"), 2, "pipe.parquet"),
    "dangling link as --learner": (LEARNER, lambda d: os.symlink(d / "nowhere", d / "bad.npz"),
                                   2, "bad.npz"),
    "learner as --rewards": (["train", "--rewards", "learner.npz", "--steps", "10"], None, 2,
                             "learner.npz"),
    "rewards with NaN theta": (REWARDS, _npz_case("rewards.npz", _set(
        "theta/S1", _put(np.nan))), 2, "bad.npz"),
    "rewards policy out of range": (REWARDS, _npz_case("rewards.npz", _set(
        "expert_policy/S2", _put(9))), 2, "bad.npz"),
    "rewards model rows not stochastic": (REWARDS, _npz_case("rewards.npz", _set(
        "transitions/S1", lambda a: 2 * a)), 2, "bad.npz"),
    "demonstrate --out .txt": ([*DEMO[:-3], "--out", "x.txt"], None, 2, "x.txt"),
    "--out under a file": ([*DEMO[:-3], "--out", "afile/x.parquet"], None, 2, "afile"),
    "--temperature nan": ([*TRAIN, "--temperature", "nan"], None, 2, "--temperature"),
    "--seed beyond 31 bits": (["example", "--seed", str(2**40)], None, 2, "--seed"),
    "demonstration table too big": (["demonstrate", "--steps", str(10**13), "--out",
                                     "o.parquet"], None, 2, "GiB"),
    "--env lanes=x": ([*SIM, "--env", "lanes=x"], None, 2, "lanes"),
    "unknown command": (["fly"], None, 2, "fly"),
    "learner with a negative temperature": (LEARNER, _npz_case("learner.npz", lambda ar, me: me[
        "learner"]["selection"]["schedule"].update(start=-1.0, end=-1.0)), 2, "bad.npz"),
    "learner with a NaN decay": (LEARNER, _npz_case("learner.npz", lambda ar, me: me[
        "learner"]["selection"]["schedule"].update(kind="exponential", rate="nan")), 2,
        "decay"),
    "--n-states beyond the file's": (["irl", "--demos", "demos.parquet", "--n-states",
                                      "1000000"], None, 2, "exceeds the 81"),
}  # fmt: skip


def _flip_member(path, member: str) -> bytes:
    """The archive's bytes with one byte flipped in the middle of ``member``'s data."""
    import zipfile

    with zipfile.ZipFile(path) as archive:
        info = archive.getinfo(member)
    out = bytearray(path.read_bytes())
    start = info.header_offset + 30 + len(info.filename.encode()) + len(info.extra)
    out[start + info.compress_size // 2] ^= 0xFF
    return bytes(out)


def _csv_cell(d, value, column="state", row=2):
    lines = (d / "demos.csv").read_text().splitlines()
    header = [h.strip('"') for h in lines[0].split(",")]
    cells = lines[row + 1].split(",")
    cells[header.index(column)] = value
    lines[row + 1] = ",".join(cells)
    (d / "bad.csv").write_text("\n".join(lines) + "\n")


@pytest.mark.parametrize("name", list(CASES))
def test_bad_input_gets_one_clear_line(name, here, capsys):
    argv, setup, want, needle = CASES[name]
    if setup is not None:
        setup(here)
    before = set(os.listdir(here))
    status, err = _run(argv, capsys)
    line = _one_line(err)
    assert status == want, line
    assert needle.lower() in line.lower(), line
    # nothing new is left behind: no output, no temporary file
    assert set(os.listdir(here)) == before


def test_example_takes_no_progress(capsys):
    assert main(["example", "--no-progress"]) == 0


def test_debug_shows_the_traceback(here, capsys):
    status, err = _run(["irl", "--demos", "demos.parquet", "--n-states", "3", "--debug"], capsys)
    assert status == 2
    assert "Traceback" in err and err.strip().splitlines()[-1].startswith("mairl: error:")


def test_a_failed_write_is_a_run_failure_naming_the_file(here, capsys, monkeypatch):
    """A full disk (simulated) fails the run with status 1; no temporary file stays."""
    import mairl.data.atomic as atomic

    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(atomic.os, "fsync", full)
    status, err = _run([*DEMO[:-3], "--out", "o.parquet"], capsys)
    line = _one_line(err)
    assert status == 1 and "o.parquet" in line and "No space left" in line
    assert not [n for n in os.listdir(here) if n.endswith(".tmp") or n == "o.parquet"]


def test_interrupt_exits_130_and_cleans_up(here, capsys, monkeypatch):
    import mairl.data.atomic as atomic

    def interrupted(fd):
        raise KeyboardInterrupt

    monkeypatch.setattr(atomic.os, "fsync", interrupted)
    status, err = _run([*DEMO[:-3], "--out", "o.parquet"], capsys)
    assert status == 130 and _one_line(err) == "mairl: error: interrupted"
    assert not [n for n in os.listdir(here) if n.endswith(".tmp") or n == "o.parquet"]


def test_an_unexpected_error_is_one_line_and_asks_for_debug(here, capsys, monkeypatch):
    import mairl.cli.example as example

    def broken(args):
        raise KeyError("surprise")

    monkeypatch.setattr(example, "run", broken)
    parser_status, err = _run(["example"], capsys)
    line = _one_line(err)
    assert parser_status == 1 and "internal error: KeyError" in line and "--debug" in line


def test_unreadable_file_is_refused(here, capsys, monkeypatch):
    """Root reads any file, so the refusal of ``open`` is simulated."""
    import builtins

    real = builtins.open

    def no_read(path, *args, **kwargs):
        if str(path).endswith("demos.parquet"):
            raise PermissionError(errno.EACCES, "Permission denied", str(path))
        return real(path, *args, **kwargs)

    monkeypatch.setattr(builtins, "open", no_read)
    status, err = _run(["irl", "--demos", "demos.parquet"], capsys)
    line = _one_line(err)
    assert status == 2 and "demos.parquet cannot be read: Permission denied" in line


def test_an_empty_config_sets_nothing(here, capsys):
    (here / "empty.toml").write_text("")
    assert main(["example", "--config", "empty.toml", "--no-progress"]) == 0
    assert "error" not in capsys.readouterr().err
