"""``mairl irl``: learn each agent's reward from a demonstration table (any simulator)."""

from __future__ import annotations

import argparse

from mairl.cli.common import (
    REGULARIZERS,
    add_common,
    add_executor,
    executor_session,
    input_file,
    nonnegative_float,
    opt,
    output_file,
)
from mairl.cli.config import open_unit, positive_float, positive_int


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "irl",
        help="learn each agent's reward from a demonstration table",
        description="Estimate every agent's transition model from the demonstrations and solve "
        "its average-reward IRL program; save the rewards as one .npz (metadata inside).",
    )
    add_common(p)
    p.add_argument("--demos", metavar="FILE", required=True, type=input_file("demonstration file"),
                   help="demonstration table (.parquet or .csv)")  # fmt: skip
    opt(p, "--n-states", positive_int, None, "local states per agent (default: file "
        "metadata, else 81)")  # fmt: skip
    opt(p, "--n-actions", positive_int, None, "actions per agent (default: file metadata, "
        "else 4)")  # fmt: skip
    opt(p, "--method", ["lp", "maxent"], "lp", "lp: the average-reward IRL program; maxent: "
        "average-reward maximum-entropy IRL (the LP's options below do not apply)")  # fmt: skip
    opt(p, "--regularizer", REGULARIZERS, "l1", "regulariser")
    opt(p, "--lam", nonnegative_float, 0.1, "regularisation weight")
    opt(p, "--eps", open_unit, 0.01, "conditioning of G = I - (1 - eps) P_pi, in (0, 1)")
    opt(p, "--theta-max", positive_float, 1.0, "bound on every |theta|")
    opt(p, "--examples", positive_int, None, "use the first N tuples per agent (default all)")
    opt(p, "--prior", nonnegative_float, 0.0, "Dirichlet pseudo-count of the model")
    opt(p, "--unseen", ["pool", "uniform", "self"], "pool", "rule for unseen (s, a) pairs")
    opt(p, "--unvisited", ["keep", "min"], "keep", "theta of states the expert never "
        "visited: the solver's, or the smallest of the visited")  # fmt: skip
    add_executor(p, "how the per-agent programs run")
    opt(p, "--out", output_file("--out"), "rewards.npz", "output .npz", metavar="FILE")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from mairl.data import read_demonstrations
    from mairl.irl.learned import format_rewards, learn_rewards, save_rewards

    demos = read_demonstrations(args.demos, n_states=args.n_states, n_actions=args.n_actions)
    with executor_session(args):
        rewards = learn_rewards(
            demos, method=args.method, regularizer=args.regularizer, lam=args.lam, eps=args.eps,
            theta_max=args.theta_max, examples=args.examples, prior=args.prior,
            unseen=args.unseen, unvisited=args.unvisited, executor=args.executor or "serial",
        )  # fmt: skip
    path = save_rewards(args.out, rewards)
    print(format_rewards(rewards))
    print(f"rewards written to {path}")
    return 0
