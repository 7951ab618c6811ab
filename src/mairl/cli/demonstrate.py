"""``mairl demonstrate``: record the experts' (and exploratory) tuples as a table."""

from __future__ import annotations

import argparse

from mairl.cli.common import (
    add_common,
    add_expert,
    add_simulator,
    opt,
    output_file,
    probability,
    progress,
    simulator_from,
)
from mairl.cli.config import nonnegative_int, positive_int


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "demonstrate",
        help="record expert (and exploratory) tuples as a demonstration table",
        description="Run a demonstrator (by default the simulator's decision-list experts; "
        "--expert for a baseline or your own decision lists) with epsilon-random exploration "
        "and record (state, action, next state) tuples of every agent. Rows where a random "
        "action was drawn are marked source=exploration; decisions a signal could not act on "
        "(SUMO: yellow or minimum green) are marked blocked.",
    )
    add_common(p)
    add_simulator(p)
    add_expert(p)
    opt(p, "--steps", positive_int, None, "simulated seconds per episode (default 16000 on "
        "the built-in grid, where a step is a second; SUMO: the scenario's run)")  # fmt: skip
    opt(p, "--episodes", positive_int, 1, "episodes")
    opt(p, "--epsilon", probability, 0.2, "probability of a random action per agent/decision")
    opt(p, "--exploration-steps", nonnegative_int, 0, "extra seconds of a random controller")
    opt(p, "--out", output_file("--out", [".parquet", ".csv"]), "demonstrations.parquet",
        "output, .parquet or .csv", metavar="FILE")  # fmt: skip
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from mairl.data import write_demonstrations
    from mairl.experiments.demonstrate import Demonstrator, record_demonstrations

    sim = simulator_from(args)
    expert = Demonstrator.of(args.expert)
    expert.describe(sim)  # a bad name or list file is refused before anything runs
    seconds = args.steps or sim.default_seconds or 16_000
    _check_table_memory(sim, seconds, args)
    demos = record_demonstrations(
        sim, seconds=seconds, episodes=args.episodes,
        epsilon=args.epsilon, exploration_seconds=args.exploration_steps, seed=args.seed,
        progress=progress(args), expert=expert,
    )  # fmt: skip
    write_demonstrations(args.out, demos)
    n_expert = int(demos.is_expert.sum())
    blocked = int(demos.blocked.sum())
    by = "" if expert.name == "paper" else f" by {demos.extra['demonstrator']['label']}"
    print(
        f"{len(demos)} tuples ({n_expert} expert, {len(demos) - n_expert} exploration, "
        f"{blocked} blocked) for {len(demos.agents)} agents of {sim.label()}{by} written to "
        f"{args.out}"
    )
    return 0


# recording holds per row and agent states, actions, next states and 4 counts as int64,
# then the compact table and its file: about this many bytes at the peak
BYTES_PER_ROW = 120


def _check_table_memory(sim, seconds: int, args: argparse.Namespace) -> None:
    """Refuse, before recording, a table that would not fit in memory."""
    from mairl.data.limits import check_memory

    decisions = sim.steps(seconds) * args.episodes
    if args.exploration_steps:
        decisions += sim.steps(args.exploration_steps)
    rows = decisions * len(sim.sizes)
    check_memory(rows * BYTES_PER_ROW, f"a demonstration table of {rows:,} rows",
                 detail=f"{len(sim.sizes)} agents x {decisions:,} decisions")  # fmt: skip
