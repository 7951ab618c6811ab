"""``mairl bench irl``: the lead hooks :func:`add_bench_parser` into ``mairl.cli``."""

from __future__ import annotations

import argparse
import os
import sys


def add_bench_parser(subparsers: argparse._SubParsersAction) -> argparse.ArgumentParser:
    """Add ``bench`` (with its ``irl`` sub-command) to a sub-parser collection."""
    bench = subparsers.add_parser(
        "bench", help="benchmarks", description="Benchmarks of mairl's methods."
    )
    sub = bench.add_subparsers(dest="bench_command", metavar="BENCHMARK")
    irl = sub.add_parser(
        "irl",
        help="IRL methods on MDPs with known rewards: policy match, gain gap, time",
        description=(
            "Compare the paper's average-reward LP and the recommended average-reward IRL "
            "(settings chosen by cross-validation) with the discounted LP (Ng & Russell), "
            "maximum causal entropy IRL and behaviour cloning on grid worlds, objectworld, "
            "Garnets and a multi-agent MDP, on a transfer task (learn under one dynamics, "
            "act under another), and recover planted agent weights. Prints markdown tables; "
            "with --out also writes results.json and gain_gap.png."
        ),
    )
    irl.add_argument("--quick", action="store_true", help="small MDPs, a few seconds")
    from mairl.cli.common import output_folder

    irl.add_argument(
        "--out",
        metavar="DIR",
        type=output_folder("--out"),  # checked before the benchmark runs
        default=None,
        help="folder for results.json and gain_gap.png (default: print only)",
    )
    irl.add_argument(
        "--seeds",
        metavar="N",
        type=_positive_int,
        default=None,
        help="seeds per cell (default 2 with --quick, else 5)",
    )
    irl.add_argument("--no-plot", action="store_true", help="skip the matplotlib figure")
    irl.set_defaults(func=run_bench)
    bench.set_defaults(func=lambda args: (bench.print_help(), 0)[1])
    return bench


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError as exc:
        raise argparse.ArgumentTypeError(f"expected a positive integer; got {text!r}") from exc
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a positive integer; got {value}")
    return value


def run_bench(args: argparse.Namespace) -> int:
    """Run the benchmark chosen by ``args``; returns the exit status."""
    from mairl.comparison.runner import (
        format_table,
        full_config,
        plot_gain_gap,
        quick_config,
        run_benchmark,
        write_json,
    )

    if getattr(args, "quick", False):
        cfg = quick_config(args.seeds or 2)
    else:
        cfg = full_config(args.seeds or 5)

    def progress(msg: str) -> None:
        print(msg, file=sys.stderr, flush=True)

    results = run_benchmark(cfg, progress=progress)
    print(format_table(results))
    print(f"\ntotal {results['total_seconds']:.1f} s")
    if args.out:
        os.makedirs(args.out, exist_ok=True)
        write_json(results, os.path.join(args.out, "results.json"))
        if not args.no_plot:
            plot_gain_gap(results, os.path.join(args.out, "gain_gap.png"))
        print(f"wrote {args.out}")
    return 0
