"""Time ``mairl reproduce`` (quick and full settings) and the main stages.

Usage: ``PYTHONPATH=src python benchmarks/reproduce.py [--skip-full]``. Prints a
table and writes ``benchmarks/results/reproduce.json`` (atomically). Each run is
a fresh process, so import and JIT-cache loading are included in the wall time.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _run(args: list[str]) -> dict[str, object]:
    with tempfile.TemporaryDirectory() as tmp:
        out = Path(tmp) / "out"
        env = dict(os.environ, PYTHONPATH=str(ROOT / "src"))
        t0 = time.perf_counter()
        cpu0 = os.times()
        subprocess.run(
            [sys.executable, "-m", "mairl.cli", "reproduce", "--no-progress", "--out", str(out),
             *args],
            check=True, env=env, stdout=subprocess.DEVNULL,
        )  # fmt: skip
        wall = time.perf_counter() - t0
        cpu1 = os.times()
        results = json.loads((out / "results.json").read_text())
    ctrl = results["fig4"]["controllers"]
    return {
        "args": args,
        "wall_seconds": round(wall, 2),
        "cpu_seconds": round(
            (cpu1.children_user - cpu0.children_user)
            + (cpu1.children_system - cpu0.children_system),
            2,
        ),
        "internal_seconds": results["timing"]["total_seconds"],
        "stages": results["timing"]["stages"],
        "examples": results["fig3"]["examples"],
        "match_mean": results["fig3"]["match_mean"],
        "match_low": results["fig3"]["match_low"],
        "match_high": results["fig3"]["match_high"],
        "waiting": {n: [c["waiting_mean"], *c["waiting_ci"]] for n, c in ctrl.items()},
        "learner_vs_expert": results["comparisons"].get("learner_vs_expert"),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--skip-full", action="store_true", help="time --quick only")
    opts = parser.parse_args()
    runs = {"quick": _run(["--quick"])}
    if not opts.skip_full:
        runs["full"] = _run([])
    print(f"{'run':<8}{'wall s':>9}{'cpu s':>9}{'internal s':>12}  stages")
    for name, r in runs.items():
        stages = ", ".join(f"{k} {v:.1f}" for k, v in r["stages"].items())
        print(f"{name:<8}{r['wall_seconds']:>9.1f}{r['cpu_seconds']:>9.1f}"
              f"{r['internal_seconds']:>12.1f}  {stages}")  # fmt: skip
    for name, r in runs.items():
        print(f"\n{name}: policy match by examples")
        for n, m, lo, hi in zip(r["examples"], r["match_mean"], r["match_low"], r["match_high"],
                                strict=True):  # fmt: skip
            print(f"  {n:>6}: {m:.3f} [{lo:.3f}, {hi:.3f}]")
        print(f"{name}: mean vehicles waiting [95% CI]")
        for c, (m, lo, hi) in r["waiting"].items():
            print(f"  {c:<14}{m:8.2f} [{lo:.2f}, {hi:.2f}]")
    target = ROOT / "benchmarks" / "results" / "reproduce.json"
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = target.with_name(f".{target.name}.tmp")
    tmp.write_text(json.dumps({"machine_cores": os.cpu_count(), "runs": runs}, indent=2) + "\n")
    os.replace(tmp, target)
    print(f"\nwritten {target}")


if __name__ == "__main__":
    main()
