"""Writers killed at random moments (``kill -9``): afterwards every reader gets a whole old
result, a whole new one, or a clear error, and the next write leaves no temporary file.

Each writer runs in a child process that writes two versions of its result in turns, as
fast as it can, and is killed after a random delay (seeded, so a failure can be replayed);
the target holds the old version before the child starts.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from mairl.errors import ValidationError

from .helpers import mairl_process, subprocess_env

KILLS_PER_WRITER = 3

# the child: load the two versions once, then write them in turns until killed
CHILD = """
import json, sys
from pathlib import Path
kind, target, first, second = sys.argv[1:]
{load}
versions = [load(first), load(second)]
print("ready", flush=True)
k = 1
while True:
    write(target, versions[k % 2])
    k += 1
"""

LOADERS = {
    "parquet": "from mairl.data import read_demonstrations as load, write_demonstrations as write",
    "csv": "from mairl.data import read_demonstrations as load, write_demonstrations as write",
    "rewards": "from mairl.irl.learned import load_rewards as load, save_rewards as write",
    "learner": (
        "from mairl.rl import load_learner, save_learner\n"
        "def load(p):\n    learner, _, meta = load_learner(p)\n    return learner, meta\n"
        "def write(t, v):\n    save_learner(t, v[0], meta=v[1])"
    ),
    "json": (
        "from mairl.data import write_json as write\n"
        "def load(p):\n    return json.loads(Path(p).read_text())"
    ),
    "run": (
        "from mairl.data.runs import RunFolder, read_run\n"
        "def load(p):\n    return {n: f.read_bytes() for n, f in read_run(p).items()}\n"
        "def write(t, files):\n"
        "    with RunFolder(t) as run:\n"
        "        for n, data in files.items():\n            run.path(n).write_bytes(data)\n"
        "        run.commit()"
    ),
}


def fingerprint(kind: str, path: Path):
    """What a reader makes of ``path`` (raises on an unreadable result)."""
    if kind in ("parquet", "csv"):
        from mairl.data import read_demonstrations

        d = read_demonstrations(path)
        return len(d), d.state.tobytes(), d.next_state.tobytes()
    if kind == "rewards":
        from mairl.irl.learned import load_rewards

        return b"".join(t.tobytes() for t in load_rewards(path).theta)
    if kind == "learner":
        from mairl.rl import load_learner

        return load_learner(path)[2]["version"]
    if kind == "json":
        import json

        return json.loads(path.read_text())
    from mairl.data.runs import read_run

    return {n: f.read_bytes() for n, f in read_run(path).items()}


SUFFIX = {"parquet": ".parquet", "csv": ".csv", "rewards": ".npz", "learner": ".npz",
          "json": ".json", "run": ""}  # fmt: skip


def _versions(kind: str, files, root: Path) -> tuple[Path, Path]:
    """Two different valid results of ``kind``: (old, new)."""
    a, b = root / f"a{SUFFIX[kind]}", root / f"b{SUFFIX[kind]}"
    if kind in ("parquet", "csv"):
        from mairl.data import read_demonstrations, write_demonstrations

        demos = read_demonstrations(files.demos)
        write_demonstrations(a, demos)
        write_demonstrations(b, demos.first(60))
    elif kind == "rewards":
        from dataclasses import replace

        from mairl.irl.learned import load_rewards, save_rewards

        old = load_rewards(files.rewards)
        save_rewards(a, old)
        save_rewards(b, replace(old, theta=tuple(-t for t in old.theta)))
    elif kind == "learner":
        from mairl.rl import load_learner, save_learner

        learner = load_learner(files.learner)[0]
        save_learner(a, learner, meta={"version": 1})
        save_learner(b, learner, meta={"version": 2})
    elif kind == "json":
        from mairl.data import write_json

        write_json(a, {"version": 1, "values": list(range(2000))})
        write_json(b, {"version": 2, "values": list(range(3000))})
    else:
        from mairl.data.runs import RunFolder

        rng = np.random.default_rng(0)
        for path, version in ((a, 1), (b, 2)):
            with RunFolder(path) as run:
                for name in ("results.json", "report.md", "fig.png"):
                    size = int(rng.integers(10_000, 200_000))
                    run.path(name).write_bytes(bytes([version]) * size)
                run.commit()
    return a, b


def _copy(kind: str, src: Path, dst: Path) -> None:
    import shutil

    if kind == "run":
        shutil.copytree(src, dst)
    else:
        shutil.copy(src, dst)


def _leftovers(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*")
                  if p.name.endswith(".tmp") or p.name.startswith(".staging"))  # fmt: skip


@pytest.mark.parametrize("kind", list(LOADERS))
def test_a_killed_writer_leaves_a_whole_result(kind, files, tmp_path):
    rng = np.random.default_rng(sum(map(ord, kind)))
    first, second = _versions(kind, files, tmp_path)
    old, new = fingerprint(kind, first), fingerprint(kind, second)
    assert old != new
    code = CHILD.format(load=LOADERS[kind])
    name = f"target{SUFFIX[kind]}"
    children = []
    for k in range(KILLS_PER_WRITER):  # all at once: the start-up costs overlap
        folder = tmp_path / f"kill{k}"
        folder.mkdir()
        _copy(kind, first, folder / name)
        args = [kind, str(folder / name), str(first), str(second)]
        children.append((folder, args, _start(code, folder, args)))
    for folder, _, proc in children:
        line = proc.stdout.readline()
        assert line.strip() == "ready", proc.stderr.read()
        time.sleep(float(rng.uniform(0.0, 0.4)))
        os.kill(proc.pid, signal.SIGKILL)
        proc.communicate()
        try:
            assert fingerprint(kind, folder / name) in (old, new)  # whole, old or new
        except ValidationError as exc:  # or a clear error: a run killed while committing
            assert kind == "run" and "holds no complete run" in str(exc)
    # the next write into each folder (here, in-process) sweeps what the killed one left
    namespace: dict = {"json": json, "Path": Path}
    exec(LOADERS[kind], namespace)  # the child's own load and write
    for folder, _, _ in children:
        namespace["write"](folder / name, namespace["load"](second))
        assert _leftovers(folder) == []
        assert fingerprint(kind, folder / name) == new


def _start(code: str, folder: Path, args: list[str]) -> subprocess.Popen:
    return subprocess.Popen([sys.executable, "-c", code, *args], cwd=folder,
                            env=subprocess_env(), stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)  # fmt: skip


def _wait_for_temporary(proc: subprocess.Popen, folder: Path, timeout: float = 120) -> bool:
    start = time.monotonic()
    while proc.poll() is None and time.monotonic() - start < timeout:
        if any(p.name.endswith(".tmp") for p in folder.iterdir()):
            return True
        time.sleep(0.002)
    return False


def test_kill_9_of_the_command_while_it_writes(files, tmp_path):
    """``mairl demonstrate`` killed when its temporary file appears: the old table is whole;
    the next run sweeps the temporary file away."""
    import shutil

    shutil.copy(files.demos, tmp_path / "demos.parquet")
    old = fingerprint("parquet", tmp_path / "demos.parquet")
    argv = ["demonstrate", "--steps", "300", "--seed", "9", "--out", "demos.parquet",
            "--no-progress"]  # fmt: skip
    proc = mairl_process(argv, tmp_path)
    hit = _wait_for_temporary(proc, tmp_path)
    proc.kill()
    proc.communicate()
    found = fingerprint("parquet", tmp_path / "demos.parquet")
    assert found == old or not hit  # (if the run ended first, the new table is whole)
    again = mairl_process(argv, tmp_path)
    assert again.wait(timeout=300) == 0
    assert _leftovers(tmp_path) == []


def test_sigterm_exits_143_and_cleans_up(tmp_path):
    proc = mairl_process(["demonstrate", "--steps", "100000", "--out", "d.parquet",
                          "--no-progress"], tmp_path)  # fmt: skip
    time.sleep(4.0)  # well inside the run: imports done, simulating
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 143, err
    assert err.strip().splitlines() == ["mairl: error: terminated"]
    assert os.listdir(tmp_path) == []
