"""``mairl simulate``: one controller's traffic measures (and an animation)."""

from __future__ import annotations

import argparse

from mairl.cli.common import (
    add_common,
    add_simulator,
    input_file,
    opt,
    output_file,
    progress,
    simulator_from,
    write_result,
)
from mairl.cli.config import positive_int

CONTROLLERS = ["expert", "fixed-time", "max-pressure", "actuated", "random", "learner"]


def add_run_options(p: argparse.ArgumentParser, *, seeds: int) -> None:
    """The options ``simulate`` and ``evaluate`` share."""
    opt(p, "--steps", positive_int, None, "simulated seconds per run (the built-in grid's "
        "steps; default 1000, SUMO: the scenario's run)")  # fmt: skip
    opt(p, "--window", positive_int, 20, "window (seconds) for averaging vehicles waiting")
    opt(p, "--seeds", positive_int, seeds, "number of seeds, starting at --seed")


def seconds_of(args: argparse.Namespace, sim) -> int:
    """``--steps``, else the simulator's own run length, else 1000 s."""
    return args.steps or sim.default_seconds or 1000


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "simulate",
        help="run one controller on the traffic network and report its measures",
        description="Run a controller over one or more seeds and print the traffic measures "
        "(vehicles waiting, in the network, throughput, travel time, delay).",
    )
    add_common(p)
    add_simulator(p)
    opt(p, "--controller", CONTROLLERS, "expert", "controller to run (actuated: SUMO only)")
    opt(p, "--learner", input_file("learner file"), None, "saved learner (.npz of mairl train)",
        metavar="FILE")  # fmt: skip
    add_run_options(p, seeds=1)
    opt(p, "--gif", output_file("--gif", [".gif"]), None, "write an animation of the first "
        "seed (built-in grid)", metavar="FILE")  # fmt: skip
    opt(p, "--gif-steps", positive_int, 200, "steps shown in the animation")
    opt(p, "--out", output_file("--out"), None, "write the measures as JSON", metavar="FILE")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from mairl.errors import ValidationError
    from mairl.experiments.simulate import format_measures, simulate

    sim = simulator_from(args)
    if args.controller not in (*sim.controller_names, "learner"):
        raise ValidationError(
            f"controller {args.controller!r} is not one of {sim.label()}'s: "
            f"{[*sim.controller_names, 'learner']}"
        )
    result = simulate(
        sim, controller=args.controller, learner=args.learner, seconds=seconds_of(args, sim),
        seeds=[args.seed + k for k in range(args.seeds)], window=args.window, gif=args.gif,
        gif_steps=args.gif_steps, progress=progress(args),
    )  # fmt: skip
    print(format_measures(result))
    write_result(args.out, result, "measures")
    return 0
