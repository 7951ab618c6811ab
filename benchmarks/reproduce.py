"""Time and peak memory of ``mairl reproduce`` per grid size, settings and executor.

Usage::

    PYTHONPATH=src python benchmarks/reproduce.py [--grids 2x2,8x8,16x16,32x32]
        [--modes quick,full] [--executor ray] [--small-executor serial]

The default is the built-in default (2 x 2 grid, serial) in both modes, against the
targets < 10 s (``--quick``) and < 30 s (full) on 2 cores. Each run is a fresh
``python -m mairl reproduce`` process (imports, JIT-cache loading and Ray start-up
included in the wall time). Memory: ``main_peak_mib`` is the peak RSS of the main process
(``ru_maxrss``); ``tree_peak_mib`` the largest sum of RSS over the main process and all
its descendants (Ray's raylet, GCS and workers), sampled every 0.25 s (shared
object-store pages count once per process mapping them, so it is an upper bound).
Per-stage seconds come from ``results.json`` (``timing.stages``). Prints a table and
writes ``benchmarks/results/reproduce.json`` atomically.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
TARGET = ROOT / "benchmarks" / "results" / "reproduce.json"
PAGE = os.sysconf("SC_PAGE_SIZE")
TARGET_SECONDS = {"quick": 10.0, "full": 30.0}  # the built-in default (2 x 2) on 2 cores


def _tree_rss(root: int) -> int:
    """Bytes of RSS of ``root`` and every descendant (read from /proc)."""
    parent: dict[int, int] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            try:
                with open(f"/proc/{entry}/stat") as fh:
                    fields = fh.read().rsplit(")", 1)[1].split()
                parent[int(entry)] = int(fields[1])
            except (OSError, IndexError, ValueError):
                continue
    tree, frontier = {root}, [root]
    while frontier:
        pid = frontier.pop()
        kids = [c for c, p in parent.items() if p == pid and c not in tree]
        tree.update(kids)
        frontier.extend(kids)
    total = 0
    for pid in tree:
        try:
            with open(f"/proc/{pid}/statm") as fh:
                total += int(fh.read().split()[1]) * PAGE
        except (OSError, IndexError, ValueError):
            continue
    return total


def _run(grid: str, mode: str, executor: str) -> dict[str, object]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
        args = ["--grid", grid, "--executor", executor] + (["--quick"] if mode == "quick" else [])
        cmd = [sys.executable, "-m", "mairl", "reproduce", "--no-progress", "--out",
               str(out), *args]  # fmt: skip
        t0 = time.perf_counter()
        proc = subprocess.Popen(cmd, env=env, stdout=subprocess.DEVNULL)
        peak = [0]

        def sample() -> None:
            while proc.poll() is None:
                peak[0] = max(peak[0], _tree_rss(proc.pid))
                time.sleep(0.25)

        sampler = threading.Thread(target=sample, daemon=True)
        sampler.start()
        code = proc.wait()
        wall = time.perf_counter() - t0
        sampler.join()
        if code != 0:
            raise SystemExit(f"reproduce {' '.join(args)} failed with exit code {code}")
        results = json.loads((out / "results.json").read_text())
    ctrl = results.get("fig4", {}).get("controllers", {})
    timing = results.get("timing", {})
    config = results.get("config", {})
    return {
        "grid": grid,
        "mode": mode,
        "executor": executor,
        "agents": int(grid.split("x")[0]) * int(grid.split("x")[1]),
        "wall_seconds": round(wall, 1),
        "internal_seconds": timing.get("total_seconds"),
        "stages": timing.get("stages", {}),
        "tree_peak_mib": round(peak[0] / 2**20),
        "config": {k: config.get(k) for k in ("seeds", "examples", "eval_steps")},
        "match_mean": results.get("fig3", {}).get("match_mean"),
        "waiting": {n: c.get("waiting_mean") for n, c in ctrl.items()},
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grids", default="2x2")
    parser.add_argument("--modes", default="quick,full")
    parser.add_argument("--executor", default="ray", help="executor for grids above 2x2")
    parser.add_argument("--small-executor", default="serial", help="executor for 2x2")
    opts = parser.parse_args()
    runs = []
    for grid in opts.grids.split(","):
        for mode in opts.modes.split(","):
            executor = opts.small_executor if grid == "2x2" else opts.executor
            before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            run = _run(grid, mode, executor)
            after = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
            # ru_maxrss of children is a running maximum: exact for the largest run so far
            run["main_peak_mib"] = round(after / 1024) if after > before else None
            runs.append(run)
            target = TARGET_SECONDS.get(mode) if grid == "2x2" else None
            run["target_seconds"] = target
            note = "" if target is None else f"  (target < {target:.0f} s)"
            print(f"{grid:>6} {mode:<6} {executor:<7} {run['wall_seconds']:>7.1f} s  "
                  f"tree peak {run['tree_peak_mib']} MiB{note}", flush=True)  # fmt: skip
    stages = sorted({s for r in runs for s in r["stages"]})
    head = f"{'grid':>6} {'agents':>6} {'mode':<6} {'executor':<8}{'wall s':>8}{'peak MiB':>9}"
    print("\n" + head + "".join(f"{s[:12]:>13}" for s in stages))
    for r in runs:
        print(f"{r['grid']:>6} {r['agents']:>6} {r['mode']:<6} {r['executor']:<8}"
              f"{r['wall_seconds']:>8.1f}{r['tree_peak_mib']:>9}"
              + "".join(f"{r['stages'].get(s, 0):>13.1f}" for s in stages))  # fmt: skip
    TARGET.parent.mkdir(parents=True, exist_ok=True)
    tmp = TARGET.with_name(f".{TARGET.name}.tmp")
    payload = {"machine_cores": os.cpu_count(), "load_average": os.getloadavg()[0], "runs": runs}
    tmp.write_text(json.dumps(payload, indent=2) + "\n")
    os.replace(tmp, TARGET)
    print(f"\nwritten {TARGET}")


if __name__ == "__main__":
    main()
