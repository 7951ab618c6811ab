"""``mairl evaluate``: controllers on the same seeds, means and 95% intervals."""

from __future__ import annotations

import argparse

from mairl.cli.common import (
    add_common,
    add_simulator,
    opt,
    output_file,
    progress,
    simulator_from,
    write_result,
)
from mairl.cli.simulate import add_run_options, seconds_of


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "evaluate",
        help="compare controllers over several seeds with confidence intervals",
        description="Run every controller on the same seeds and report the mean of each "
        "measure with a 95% Student-t confidence interval over seeds.",
    )
    add_common(p)
    add_simulator(p)
    opt(p, "--controllers", None, "expert,fixed-time,max-pressure",
        "comma-separated: expert, fixed-time, max-pressure, random, actuated (SUMO), "
        "[NAME:]learner=FILE")  # fmt: skip
    add_run_options(p, seeds=5)
    opt(p, "--out", output_file("--out"), None, "write the comparison as JSON", metavar="FILE")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from mairl.evaluation.compare import compare_controllers, format_comparison

    sim = simulator_from(args)
    result = compare_controllers(
        controllers=args.controllers, sim=sim, seconds=seconds_of(args, sim),
        seeds=[args.seed + k for k in range(args.seeds)], window=args.window,
        progress=progress(args),
    )  # fmt: skip
    print(format_comparison(result))
    write_result(args.out, result, "comparison")
    return 0
