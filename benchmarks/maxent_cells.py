"""Average-reward against discounted MaxEnt, cell by cell, from ``irl_bench.py``'s results.

A cell is one (MDP, number of demonstrations, seed): both methods saw the same data. Reports
per MDP the share of cells where ``avg_maxent``'s gain gap is at most ``maxent``'s + 0.01, the
mean gaps, and the median and total times (wall clock, so load on the machine shows).

    PYTHONPATH=src python benchmarks/irl_bench.py          # writes results/irl_bench.json
    PYTHONPATH=src python benchmarks/maxent_cells.py

Writes ``benchmarks/results/maxent_cells.json`` atomically.
"""

from __future__ import annotations

import json
import os
import sys

import numpy as np

from mairl.comparison.runner import write_json

RESULTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results")
MARGIN = 0.01


def compare(rows: list[dict]) -> list[dict]:
    by_cell: dict[tuple, dict[str, dict]] = {}
    for r in rows:
        by_cell.setdefault((r["mdp"], r["n_demos"], r["seed"]), {})[r["method"]] = r
    pairs = [(key, m["avg_maxent"], m["maxent"]) for key, m in by_cell.items()]
    pairs = [p for p in pairs if p[1] is not None and p[2] is not None]
    out = []
    for mdp in [*dict.fromkeys(k[0] for k, _, _ in pairs), "all"]:
        group = [(ours, disc) for key, ours, disc in pairs if mdp in ("all", key[0])]

        def gap(r: dict) -> float:
            return np.inf if r.get("failed") or r["gain_gap"] is None else r["gain_gap"]

        ok = sum(gap(ours) <= gap(disc) + MARGIN for ours, disc in group)
        t_ours = np.array([o["seconds"] or np.nan for o, _ in group], dtype=float)
        t_disc = np.array([d["seconds"] or np.nan for _, d in group], dtype=float)
        out.append(
            {
                "mdp": mdp,
                "cells": len(group),
                "within": int(ok),
                "failed": sum(bool(o.get("failed")) for o, _ in group),
                "mean_gap_avg_maxent": float(np.mean([gap(o) for o, _ in group])),
                "mean_gap_maxent": float(np.mean([gap(d) for _, d in group])),
                "median_ms_avg_maxent": float(1e3 * np.nanmedian(t_ours)),
                "median_ms_maxent": float(1e3 * np.nanmedian(t_disc)),
                "total_s_avg_maxent": float(np.nansum(t_ours)),
                "total_s_maxent": float(np.nansum(t_disc)),
                "faster_cells": int(np.sum(t_ours <= t_disc)),
            }
        )
    return out


def main() -> int:
    path = os.path.join(RESULTS, "irl_bench.json")
    if not os.path.exists(path):
        print(f"no {path}: run benchmarks/irl_bench.py first", file=sys.stderr)
        return 1
    with open(path) as fh:
        rows = json.load(fh)["rows"]
    table = compare(rows)
    print(
        f"| MDP | cells | avg_maxent gap <= maxent + {MARGIN} | mean gap avg_maxent | "
        "mean gap maxent | median ms avg_maxent | median ms maxent | total s (avg / disc) | "
        "cells faster |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for e in table:
        print(
            f"| {e['mdp']} | {e['cells']} | {e['within']} ({e['within'] / e['cells']:.0%}) | "
            f"{e['mean_gap_avg_maxent']:.4f} | {e['mean_gap_maxent']:.4f} | "
            f"{e['median_ms_avg_maxent']:.0f} | {e['median_ms_maxent']:.0f} | "
            f"{e['total_s_avg_maxent']:.1f} / {e['total_s_maxent']:.1f} | {e['faster_cells']} |"
        )
    write_json({"margin": MARGIN, "summary": table}, os.path.join(RESULTS, "maxent_cells.json"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
