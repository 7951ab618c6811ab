"""The ``mairl`` command line.

Each sub-command lives in a ``_cmd_*`` function; ``main(argv)`` is the entry
point used by the console script and by in-process tests. Bad arguments exit
with status 2 and a message that names the bad value.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from mairl import __version__


def _cmd_example(args: argparse.Namespace) -> int:
    from mairl.experiments.example import run_example

    print(run_example(seed=args.seed, regularizer=args.regularizer))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="mairl",
        description="Multi-agent inverse reinforcement learning in the average-reward setting.",
    )
    parser.add_argument("--version", action="version", version=f"mairl {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    ex = sub.add_parser(
        "example",
        help="IRL on a built-in example MDP; prints the recovered reward and checks",
        description="Solve the average-reward IRL program on a built-in example MDP.",
    )
    ex.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    ex.add_argument(
        "--regularizer",
        choices=["l1", "l2", "linf", "l1+linf"],
        default="l1",
        help="regulariser of the IRL program (default l1)",
    )
    ex.set_defaults(func=_cmd_example)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if getattr(args, "func", None) is None:
        parser.print_help()
        return 0
    try:
        return int(args.func(args))
    except ValueError as exc:  # validation errors name the bad value
        print(f"mairl: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
