"""Gain gap by MDP: average-reward MaxEnt against discounted MaxEnt and the two LPs.

Reads ``irl_bench.py``'s results (``benchmarks/results/irl_bench.json``) and draws, per MDP,
the mean gain gap over its cells (every demonstration count and seed) of each method, with
the standard error over cells as a bar. Writes ``docs/images/maxent_gap.png``.

    PYTHONPATH=src python benchmarks/irl_bench.py      # writes results/irl_bench.json
    PYTHONPATH=src python benchmarks/plot_maxent.py [--results FILE] [--out FILE]
"""

from __future__ import annotations

import argparse
import json
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
RESULTS = os.path.join(HERE, "results", "irl_bench.json")
OUT = os.path.join(HERE, os.pardir, "docs", "images", "maxent_gap.png")
METHODS = {"avg_lp": "average-reward LP", "disc_lp": "discounted LP",
           "maxent": "discounted MaxEnt", "avg_maxent": "average-reward MaxEnt"}  # fmt: skip


def gaps_by_mdp(rows: list[dict]) -> dict[str, dict[str, np.ndarray]]:
    """MDP -> method -> ``(cells,)`` gain gaps (failed cells left out)."""
    out: dict[str, dict[str, list[float]]] = {}
    for r in rows:
        if r["method"] in METHODS and not r.get("failed") and r["gain_gap"] is not None:
            out.setdefault(r["mdp"], {}).setdefault(r["method"], []).append(r["gain_gap"])
    return {m: {k: np.asarray(v) for k, v in per.items()} for m, per in out.items()}


def plot(gaps: dict[str, dict[str, np.ndarray]], path: str) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    mdps = sorted(gaps)
    width = 0.8 / len(METHODS)
    x = np.arange(len(mdps))
    fig, ax = plt.subplots(figsize=(9.0, 3.8))
    for j, (method, label) in enumerate(METHODS.items()):
        values = [gaps[m].get(method, np.array([np.nan])) for m in mdps]
        mean = np.array([v.mean() for v in values])
        sem = np.array([v.std(ddof=1) / np.sqrt(v.size) if v.size > 1 else 0.0 for v in values])
        ax.bar(x + (j - (len(METHODS) - 1) / 2) * width, mean, width, yerr=sem, capsize=2,
               label=label)  # fmt: skip
    ax.set_xticks(x, mdps)
    ax.set_ylabel("mean gain gap (over cells)")
    ax.set_title("Gain gap by MDP (5 demonstration counts x 5 seeds; bars: standard error)")
    ax.legend(fontsize="small")
    fig.tight_layout()
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    tmp = f"{path}.tmp.png"
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    os.replace(tmp, path)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--results", default=RESULTS)
    parser.add_argument("--out", default=OUT)
    args = parser.parse_args()
    with open(args.results) as fh:
        gaps = gaps_by_mdp(json.load(fh)["rows"])
    print(f"{'MDP':<15}" + "".join(f"{m:>12}" for m in METHODS))
    for mdp in sorted(gaps):
        cells = [gaps[mdp].get(m, np.array([np.nan])).mean() for m in METHODS]
        print(f"{mdp:<15}" + "".join(f"{c:>12.4f}" for c in cells))
    plot(gaps, args.out)
    print(f"wrote {os.path.normpath(args.out)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
