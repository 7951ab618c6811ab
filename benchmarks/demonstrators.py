"""Learning from any demonstrator: does the IRL learner keep up with whom it learned from?

For each demonstrator (the paper's decision lists, fixed-time, max-pressure; on SUMO
grid2x2 also SUMO's actuated control) the whole reproduction runs with ``--expert`` set to
it (the recommended settings of ``ReproduceConfig.preset``, untouched here; 5 seeds;
Figure 2's L2 / L-infinity programs left out, they do not enter Figure 4), and on the
same evaluation seeds it reports

- the demonstrator's and the learner's mean vehicles waiting (built-in grid) or mean
  trip delay in seconds (SUMO), the ratio learner / demonstrator of the seed means and
  the paired difference with its 95% interval;
- the learner's policy match at the largest example count (Figure 3: the learned reward's
  planned policy against the demonstrator's action, in the states it visited);
- the learner against fixed-time, and against the paper's lists (the ``paper`` run's
  expert on the same evaluation seeds).

The goal (issue 18): the learner never worse than its demonstrator by more than 5%
(ratio <= 1.05), and better than fixed-time and the paper's lists. Prints a table and
writes ``benchmarks/results/demonstrators.json`` atomically.

    PYTHONPATH=src python benchmarks/demonstrators.py [--simulators builtin,sumo] [--seeds 5]
        [--quick] [--experts paper,fixed-time,max-pressure,actuated]

``--quick`` takes the preset's small budgets (on SUMO: 600-s runs, 2 demonstration runs per
seed); the seeds stay 5 unless ``--seeds`` says otherwise.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path
from typing import Any

import numpy as np

from mairl.evaluation.stats import paired_difference
from mairl.experiments.reproduce import ReproduceConfig, run

ROOT = Path(__file__).resolve().parents[1]
TARGET = ROOT / "benchmarks" / "results" / "demonstrators.json"
EXPERTS = {"builtin": ("paper", "fixed-time", "max-pressure"),
           "sumo": ("paper", "fixed-time", "max-pressure", "actuated")}  # fmt: skip
MEASURE = {"builtin": "waiting", "sumo": "delay"}
TOLERANCE = 1.05  # the learner may be at most 5% worse than its demonstrator


def one_run(simulator: str, expert: str, *, seeds: int, quick: bool) -> dict[str, Any]:
    """The reproduction with ``expert`` demonstrating; what the table needs of it."""
    config = ReproduceConfig.preset(
        simulator=simulator, quick=quick, seeds=seeds, expert=expert, regularizers=("l1",),
        controllers=("expert", "learner", "fixed-time"),
    )  # fmt: skip
    t0 = time.perf_counter()
    results = run(config)
    seconds = time.perf_counter() - t0
    m = MEASURE[simulator]
    ctrl = results["fig4"]["controllers"]
    return {
        "simulator": simulator, "expert": expert, "measure": m,
        "demonstrator": results["demonstrator"],
        "per_seed": {n: ctrl[n][f"{m}_per_seed"] for n in ctrl},
        "match": results["fig3"]["match_mean"][-1],
        "match_examples": results["fig3"]["examples"][-1],
        "evaluation_seeds": results["seeds"]["evaluation"],
        "config": {k: results["config"].get(k) for k in
                   ("program", "seeds", "examples", "demo_seconds", "eval_seconds",
                    "decision_interval", "learner_start", "act_temperature")},
        "seconds": round(seconds, 1),
    }  # fmt: skip


def summarize(row: dict[str, Any], paper: list[float] | None) -> dict[str, Any]:
    """Ratio, paired differences and the goal's verdicts of one run."""
    learner = np.asarray(row["per_seed"]["learner"], float)
    demo = np.asarray(row["per_seed"]["expert"], float)
    fixed = np.asarray(row["per_seed"]["fixed-time"], float)
    out = {
        "learner": float(learner.mean()), "demonstrator_value": float(demo.mean()),
        "fixed_time": float(fixed.mean()), "ratio": float(learner.mean() / demo.mean()),
        "vs_demonstrator": paired_difference(learner, demo),
        "vs_fixed_time": paired_difference(learner, fixed),
    }  # fmt: skip
    out["within_5_percent"] = out["ratio"] <= TOLERANCE
    out["beats_fixed_time"] = out["learner"] < out["fixed_time"]
    if paper is not None:
        out["paper_lists"] = float(np.mean(paper))
        out["vs_paper_lists"] = paired_difference(learner, np.asarray(paper, float))
        out["beats_paper_lists"] = out["learner"] < out["paper_lists"]
    return out


def _ci(d: dict[str, float]) -> str:
    return f"{d['difference']:+.2f} [{d['low']:+.2f}, {d['high']:+.2f}]"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--simulators", default="builtin")
    parser.add_argument("--experts", default=None, help="default: every one the simulator has")
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--quick", action="store_true")
    opts = parser.parse_args()
    rows = []
    for simulator in opts.simulators.split(","):
        names = EXPERTS[simulator] if opts.experts is None else tuple(opts.experts.split(","))
        names = tuple(n for n in names if n in EXPERTS[simulator])
        runs = [one_run(simulator, n, seeds=opts.seeds, quick=opts.quick) for n in names]
        # the paper's lists on the same evaluation seeds: the paper run's expert
        paper = next((r["per_seed"]["expert"] for r in runs if r["expert"] == "paper"), None)
        for r in runs:
            r.update(summarize(r, paper))
            rows.append(r)
            print(f"done {simulator} {r['expert']} in {r['seconds']:.0f} s", flush=True)
    head = (f"{'simulator':<9} {'demonstrator':<13} {'measure':<8} {'demo':>7} {'learner':>8} "
            f"{'ratio':>6} {'<=5%':>5} {'match':>6}  {'learner - demonstrator':<24}"
            f"{'learner - fixed-time':<24}{'learner - paper lists':<24}")  # fmt: skip
    print("\n" + head)
    for r in rows:
        paper = _ci(r["vs_paper_lists"]) if "vs_paper_lists" in r else "n/a"
        print(f"{r['simulator']:<9} {r['expert']:<13} {r['measure']:<8} "
              f"{r['demonstrator_value']:>7.2f} {r['learner']:>8.2f} {r['ratio']:>6.3f} "
              f"{'yes' if r['within_5_percent'] else 'NO':>5} {r['match']:>6.3f}  "
              f"{_ci(r['vs_demonstrator']):<24}{_ci(r['vs_fixed_time']):<24}"
              f"{paper:<24}")  # fmt: skip
    TARGET.parent.mkdir(parents=True, exist_ok=True)
    tmp = TARGET.with_name(f".{TARGET.name}.tmp")
    payload = {"machine_cores": os.cpu_count(), "load_average": os.getloadavg()[0],
               "quick": opts.quick, "tolerance": TOLERANCE, "runs": rows}  # fmt: skip
    previous = json.loads(TARGET.read_text()) if TARGET.exists() else {}
    # runs of other simulators kept from an earlier call (each call replaces its own)
    kept = [r for r in previous.get("runs", []) if r["simulator"] not in
            {row["simulator"] for row in rows}]  # fmt: skip
    payload["runs"] = kept + rows
    tmp.write_text(json.dumps(payload, indent=2) + "\n")
    os.replace(tmp, TARGET)
    print(f"\nwritten {TARGET.relative_to(ROOT)}")


if __name__ == "__main__":
    main()
