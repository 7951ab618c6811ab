"""Issue 13's targets: does the IRL learner beat the experts it learned from?

Runs the reproduction (``mairl reproduce``'s experiment, :mod:`mairl.experiments.reproduce`)
on the built-in 2 x 2 grid with the recommended settings and with the paper's exact ones,
then at higher demands (``arrival_rate``), and prints, per run, the mean vehicles waiting of
each controller over the evaluation seeds (1000 + k: disjoint from the demonstration seeds
k and the training seeds 2000 + k, and from every seed the settings were studied on) with
the ratios the targets name:

- learner / expert at the same decision interval (target <= 0.85, lower on every seed);
- learner / expert deciding every second (target <= 0.65);
- H-learning on the true reward / expert (target <= 0.8);
- the learned reward's greedy policy / expert (goal <= 0.9);
- queue growth: the mean waiting of the last quarter of the run over the first quarter's
  (above 1: the queues grow over the run).

Writes ``benchmarks/results/rewards.json`` (atomically).

    PYTHONPATH=src python benchmarks/rewards.py [--seeds 5] [--rates 0.05,0.08,0.1] [--quick]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path
from typing import Any

import numpy as np

from mairl.data import write_json
from mairl.experiments.reproduce import ReproduceConfig, run

OUT = Path(__file__).resolve().parent / "results" / "rewards.json"


def growth(series: list[float]) -> float:
    """Last quarter's mean over the first quarter's (of a Figure 4 series)."""
    s = np.asarray(series, dtype=float)
    q = max(1, s.size // 4)
    first = s[:q].mean()
    return float(s[-q:].mean() / first) if first > 0 else float("nan")


def measure(cfg: ReproduceConfig) -> dict[str, Any]:
    t0 = time.perf_counter()
    results = run(cfg)
    ctrl = results["fig4"]["controllers"]
    out: dict[str, Any] = {"seconds": round(time.perf_counter() - t0, 1), "controllers": {}}
    for name, c in ctrl.items():
        per_seed = [float(np.mean(s)) for s in c["series_per_seed"]]
        out["controllers"][name] = {
            "waiting_mean": c["waiting_mean"], "waiting_ci": c["waiting_ci"],
            "per_seed": per_seed, "growth": growth(c["series_mean"]),
        }  # fmt: skip
    expert = np.asarray(out["controllers"]["expert"]["per_seed"])

    def ratio(name: str, base: str = "expert") -> dict[str, Any] | None:
        if name not in ctrl or base not in ctrl:
            return None
        a = np.asarray(out["controllers"][name]["per_seed"])
        b = np.asarray(out["controllers"][base]["per_seed"])
        return {"ratio": float(a.mean() / b.mean()), "lower_every_seed": bool((a < b).all()),
                "seeds_lower": int((a < b).sum()), "n": int(a.size)}  # fmt: skip

    out["ratios"] = {
        "learner/expert": ratio("learner"),
        "learner/expert-1s": ratio("learner", "expert-1s"),
        "true-reward/expert": ratio("true-reward"),
        "learner-greedy/expert": ratio("learner-greedy"),
        "learner-paper/expert": ratio("learner-paper"),
    }
    out["expert_per_seed"] = expert.tolist()
    out["fig3_match"] = results["fig3"]["match_mean"]
    out["fig3_examples"] = results["fig3"]["examples"]
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--rates", default="0.08,0.1", help="higher arrival rates to sweep")
    ap.add_argument("--quick", action="store_true", help="the reproduction's quick budgets")
    ap.add_argument(
        "--seed",
        type=int,
        default=0,
        help="first seed (demonstrations seed + k, "
        "evaluation seed + 1000 + k, training seed + 2000 + k)",
    )
    ap.add_argument("--only", default="", help="comma-separated run labels to keep")
    args = ap.parse_args()
    runs: dict[str, Any] = {}
    configs = {
        "recommended": ReproduceConfig.preset(quick=args.quick, seeds=args.seeds, seed=args.seed),
        # the previous recommendation: per-phase level features, free signs (reproduces the
        # experts' priorities between phases)
        "phase-levels": ReproduceConfig.preset(quick=args.quick, seeds=args.seeds, seed=args.seed,
                                               reward_features="phase-levels", known_signs=False),
        "paper": ReproduceConfig.preset(quick=args.quick, seeds=args.seeds, seed=args.seed,
                                        program="paper"),
    }  # fmt: skip
    for rate in [float(r) for r in args.rates.split(",") if r]:
        configs[f"recommended, arrival_rate {rate}"] = ReproduceConfig.preset(
            quick=args.quick, seeds=args.seeds, seed=args.seed, env_options={"arrival_rate": rate}
        )
    if args.only:
        keep = {s.strip() for s in args.only.split(",")}
        configs = {k: v for k, v in configs.items() if k in keep}
    for label, cfg in configs.items():
        runs[label] = measure(cfg)
        r = runs[label]
        print(f"\n## {label} ({r['seconds']} s)")
        print("| controller | waiting (mean of seeds) | per seed | last/first quarter |")
        print("|---|---:|---|---:|")
        for name, c in r["controllers"].items():
            seeds = " ".join(f"{v:.1f}" for v in c["per_seed"])
            print(f"| {name} | {c['waiting_mean']:.2f} | {seeds} | {c['growth']:.2f} |")
        for key, v in r["ratios"].items():
            if v is not None:
                print(f"- {key}: {v['ratio']:.3f} (lower on {v['seeds_lower']}/{v['n']} seeds)")
        print(f"- Figure 3 match {np.round(r['fig3_match'], 3).tolist()} at {r['fig3_examples']}")
    out = (
        OUT if not args.only and args.seed == 0 else OUT.with_name(f"rewards_seed{args.seed}.json")
    )
    write_json(out, {"seeds": args.seeds, "seed": args.seed, "quick": args.quick, "runs": runs})
    print(f"\nwrote {out}")


if __name__ == "__main__":
    main()
