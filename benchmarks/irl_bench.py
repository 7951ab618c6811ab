"""Full IRL benchmark run: prints the markdown tables and writes
``benchmarks/results/irl_bench.json`` (atomically) and ``irl_bench_gain_gap.png``.

    PYTHONPATH=src python benchmarks/irl_bench.py [--seeds N] [--quick]
"""

from __future__ import annotations

import argparse
import os
import sys

from mairl.benchmarks.runner import (
    format_table,
    full_config,
    plot_gain_gap,
    quick_config,
    run_benchmark,
    write_json,
)

RESULTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    cfg = quick_config(args.seeds) if args.quick else full_config(args.seeds)
    results = run_benchmark(cfg, progress=lambda m: print(m, file=sys.stderr, flush=True))
    print(format_table(results))
    print(f"\ntotal {results['total_seconds']:.1f} s")
    write_json(results, os.path.join(RESULTS, "irl_bench.json"))
    plot_gain_gap(results, os.path.join(RESULTS, "irl_bench_gain_gap.png"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
