"""Run folders: staged, committed with the manifest last, checked by every reader, locked."""

from __future__ import annotations

import json
import os

import pytest

from mairl.data.atomic import sweep_stale
from mairl.data.runs import MANIFEST, RunFolder, RunFolderBusy, read_run, run_id_of
from mairl.errors import ValidationError

from .helpers import python


def _write_run(folder, contents, **kwargs):
    with RunFolder(folder, **kwargs) as run:
        for name, text in contents.items():
            run.path(name).write_text(text)
        return run.commit(), run.run_id


def test_a_committed_run_reads_back_whole(tmp_path):
    written, run_id = _write_run(tmp_path / "out", {"a.json": "1", "b.md": "two"})
    files = read_run(tmp_path / "out")
    assert set(files) == {"a.json", "b.md"} and set(written) == {"a.json", "b.md", MANIFEST}
    assert files["b.md"].read_text() == "two"
    assert run_id_of(tmp_path / "out") == run_id
    assert sorted(os.listdir(tmp_path / "out")) == ["a.json", "b.md", MANIFEST]


def test_a_second_run_replaces_the_first_and_drops_its_extra_files(tmp_path):
    _write_run(tmp_path, {"a.json": "1", "old.png": "x"})
    _write_run(tmp_path, {"a.json": "2"})
    assert set(read_run(tmp_path)) == {"a.json"}
    assert not (tmp_path / "old.png").exists()


def test_a_file_of_another_run_is_detected(tmp_path):
    _write_run(tmp_path / "one", {"a.json": "1", "b.md": "first"})
    _write_run(tmp_path / "two", {"a.json": "2", "b.md": "second"})
    os.replace(tmp_path / "two" / "b.md", tmp_path / "one" / "b.md")  # a mixture
    with pytest.raises(ValidationError, match=r"b\.md does not belong to run .* mixes files"):
        read_run(tmp_path / "one")


def test_without_a_manifest_there_is_no_complete_run(tmp_path):
    _write_run(tmp_path, {"a.json": "1"})
    (tmp_path / MANIFEST).unlink()
    with pytest.raises(ValidationError, match="no complete run"):
        read_run(tmp_path)
    with pytest.raises(FileNotFoundError):
        read_run(tmp_path / "nowhere")


DAMAGED = ["{", "[]", '{"kind": "other"}', '{"kind": "mairl.run/1", "files": {"../x": {}}}',
           '{"kind": "mairl.run/1", "files": {"a": {"sha256": 1}}}']  # fmt: skip


@pytest.mark.parametrize("manifest", DAMAGED)
def test_a_damaged_manifest_is_an_error(tmp_path, manifest):
    _write_run(tmp_path, {"a.json": "1"})
    (tmp_path / MANIFEST).write_text(manifest)
    with pytest.raises(ValidationError, match="manifest"):
        read_run(tmp_path)


def test_an_error_keeps_the_previous_run_and_leaves_nothing(tmp_path):
    _write_run(tmp_path, {"a.json": "old"})
    with pytest.raises(KeyboardInterrupt), RunFolder(tmp_path) as run:
        run.path("a.json").write_text("new")
        raise KeyboardInterrupt
    assert read_run(tmp_path)["a.json"].read_text() == "old"
    assert sorted(os.listdir(tmp_path)) == ["a.json", MANIFEST]


def test_a_failed_run_into_a_new_folder_removes_the_folder(tmp_path):
    with pytest.raises(RuntimeError), RunFolder(tmp_path / "new"):
        raise RuntimeError("boom")
    assert not (tmp_path / "new").exists()


def test_foreign_files_and_plain_files_are_refused(tmp_path):
    (tmp_path / "thesis.tex").write_text("mine")
    with pytest.raises(ValidationError, match=r"thesis\.tex"):
        RunFolder(tmp_path, allowed=["a.json"]).__enter__()
    assert (tmp_path / "thesis.tex").read_text() == "mine"
    (tmp_path / "afile").write_text("x")
    with pytest.raises(ValidationError, match="not a folder"):
        RunFolder(tmp_path / "afile").__enter__()
    with RunFolder(tmp_path / "r") as run, pytest.raises(ValidationError, match="plain"):
        run.path("../escape")


def test_leftovers_of_killed_runs_are_swept_by_the_next(tmp_path):
    (tmp_path / ".staging-dead").mkdir()
    (tmp_path / ".staging-dead" / "a.json").write_text("half")
    (tmp_path / ".a.json.x1y2.tmp").write_text("half")
    _write_run(tmp_path, {"a.json": "1"})
    assert sorted(os.listdir(tmp_path)) == ["a.json", MANIFEST]


def test_a_second_writer_is_refused_while_the_first_holds_the_folder(tmp_path):
    holder = python(
        "import sys, time\n"
        "from mairl.data.runs import RunFolder\n"
        f"with RunFolder({str(tmp_path)!r}) as run:\n"
        "    print('locked', flush=True)\n"
        "    sys.stdin.readline()\n",
        tmp_path, stdin=__import__("subprocess").PIPE,
    )  # fmt: skip
    try:
        assert holder.stdout.readline().strip() == "locked"
        with pytest.raises(RunFolderBusy, match=f"process {holder.pid}"):
            RunFolder(tmp_path).__enter__()
    finally:
        holder.communicate("go\n", timeout=60)
    _write_run(tmp_path, {"a.json": "1"})  # released: the next run may write
    assert json.loads(read_run(tmp_path)["a.json"].read_text()) == 1


def test_sweep_keeps_a_live_writers_file(tmp_path):
    live = python(
        "import sys\n"
        "from mairl.data.atomic import atomic_path\n"
        f"with atomic_path({str(tmp_path / 'x.bin')!r}) as tmp:\n"
        "    tmp.write_bytes(b'partial')\n"
        "    print(tmp.name, flush=True)\n"
        "    sys.stdin.readline()\n",
        tmp_path, stdin=__import__("subprocess").PIPE,
    )  # fmt: skip
    try:
        name = live.stdout.readline().strip()
        (tmp_path / ".x.bin.dead.tmp").write_bytes(b"left by a killed writer")
        removed = sweep_stale(tmp_path)
        assert [p.name for p in removed] == [".x.bin.dead.tmp"]
        assert (tmp_path / name).exists()
    finally:
        live.communicate("go\n", timeout=60)
    assert (tmp_path / "x.bin").read_bytes() == b"partial"
    assert os.listdir(tmp_path) == ["x.bin"]
