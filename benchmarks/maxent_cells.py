"""One method against another, cell by cell, from ``irl_bench.py``'s results (by default
average-reward MaxEnt against discounted MaxEnt).

A cell is one (MDP, number of demonstrations, seed): both methods saw the same data. Reports
per MDP the share of cells where ``--ours``' gain gap is at most ``--theirs``' + 0.01, the
mean gaps, and the median and total times (wall clock, so load on the machine shows).

    PYTHONPATH=src python benchmarks/irl_bench.py          # writes results/irl_bench.json
    PYTHONPATH=src python benchmarks/maxent_cells.py [--ours avg_lp --theirs maxent]

Writes ``benchmarks/results/maxent_cells.json`` (``maxent_cells_OURS_THEIRS.json`` for another
pair) atomically.
"""

from __future__ import annotations

import json
import os
import sys

import numpy as np

from mairl.comparison.runner import write_json

RESULTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results")
MARGIN = 0.01


def compare(rows: list[dict], ours: str = "avg_maxent", theirs: str = "maxent") -> list[dict]:
    by_cell: dict[tuple, dict[str, dict]] = {}
    for r in rows:
        by_cell.setdefault((r["mdp"], r["n_demos"], r["seed"]), {})[r["method"]] = r
    pairs = [(key, m.get(ours), m.get(theirs)) for key, m in by_cell.items()]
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
                "mean_gap_ours": float(np.mean([gap(o) for o, _ in group])),
                "mean_gap_theirs": float(np.mean([gap(d) for _, d in group])),
                "median_ms_ours": float(1e3 * np.nanmedian(t_ours)),
                "median_ms_theirs": float(1e3 * np.nanmedian(t_disc)),
                "total_s_ours": float(np.nansum(t_ours)),
                "total_s_theirs": float(np.nansum(t_disc)),
                "faster_cells": int(np.sum(t_ours <= t_disc)),
            }
        )
    return out


def main() -> int:
    import argparse

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ours", default="avg_maxent", help="the method compared")
    ap.add_argument("--theirs", default="maxent", help="the method it is compared with")
    args = ap.parse_args()
    path = os.path.join(RESULTS, "irl_bench.json")
    if not os.path.exists(path):
        print(f"no {path}: run benchmarks/irl_bench.py first", file=sys.stderr)
        return 1
    with open(path) as fh:
        rows = json.load(fh)["rows"]
    table = compare(rows, args.ours, args.theirs)
    a, b = args.ours, args.theirs
    print(
        f"| MDP | cells | {a} gap <= {b} + {MARGIN} | mean gap {a} | mean gap {b} | "
        f"median ms {a} | median ms {b} | total s ({a} / {b}) | cells faster |"
    )
    print("|---|---:|---:|---:|---:|---:|---:|---:|---:|")
    for e in table:
        print(
            f"| {e['mdp']} | {e['cells']} | {e['within']} ({e['within'] / e['cells']:.0%}) | "
            f"{e['mean_gap_ours']:.4f} | {e['mean_gap_theirs']:.4f} | "
            f"{e['median_ms_ours']:.0f} | {e['median_ms_theirs']:.0f} | "
            f"{e['total_s_ours']:.1f} / {e['total_s_theirs']:.1f} | {e['faster_cells']} |"
        )
    default = (a, b) == ("avg_maxent", "maxent")
    name = "maxent_cells.json" if default else f"maxent_cells_{a}_{b}.json"
    write_json({"margin": MARGIN, "ours": a, "theirs": b, "summary": table},
               os.path.join(RESULTS, name))  # fmt: skip
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
