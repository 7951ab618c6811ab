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
from mairl.cli.config import (
    nonnegative_float_or_inf,
    open_unit,
    positive_float,
    positive_float_or_inf,
    positive_int,
)
from mairl.experiments.reproduce import PROGRAMS, REWARD_FEATURES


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
    opt(p, "--program", list(PROGRAMS), "paper", "paper: eq. 18 on tabular "
        "models; recommended: the built-in reproduction's member (free margins capped at "
        "0.05, phase-blind congestion costs with known signs, factored models; traffic "
        "tables of 3^K states only, best recorded with --decision-interval 5); the four "
        "options below override it")  # fmt: skip
    opt(p, "--slack-penalty", nonnegative_float_or_inf, None, "penalty per unit of negative "
        "margin (inf: hard constraints; 0: no sign constraint)")  # fmt: skip
    opt(p, "--margin-cap", positive_float_or_inf, None, "count each state's margin up to this")
    opt(p, "--features", list(REWARD_FEATURES), None, "reward form: table, or traffic features "
        "(phase-levels: one-hot of each phase's level; congestion: phase-blind costs; "
        "phase-costs: each phase's own costs)")  # fmt: skip
    opt(p, "--known-signs", ["yes", "no"], None, "feature weights >= 0 summing to 1")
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
    program = program_options(args, demos)
    with executor_session(args):
        rewards = learn_rewards(
            demos, method=args.method, regularizer=args.regularizer, lam=args.lam, eps=args.eps,
            theta_max=args.theta_max, examples=args.examples, prior=args.prior,
            unseen=args.unseen, unvisited=args.unvisited, executor=args.executor or "serial",
            **program,
        )  # fmt: skip
    path = save_rewards(args.out, rewards)
    print(format_rewards(rewards))
    print(f"rewards written to {path}")
    return 0


def program_options(args: argparse.Namespace, demos) -> dict:
    """``learn_rewards``' program options: the reproduction's program ``--program``
    (:data:`mairl.experiments.reproduce.PROGRAM_SETTINGS`) with the four options that
    override it; traffic features and factors need every agent's table to have 3^K states
    for K actions."""
    from mairl.envs.traffic import state_codec
    from mairl.errors import ValidationError
    from mairl.experiments.reproduce import PROGRAM_SETTINGS

    chosen = PROGRAM_SETTINGS[args.program]

    def given(name: str, default):
        value = getattr(args, name)
        return default if value is None else value

    features = given("features", chosen["reward_features"])
    signs = given("known_signs", "yes" if chosen["known_signs"] else "no") == "yes"
    out = {"slack_penalty": given("slack_penalty", chosen["slack_penalty"]),
           "margin_cap": given("margin_cap", chosen["margin_cap"]),
           "known_signs": signs}  # fmt: skip
    if signs and features == "table":
        raise ValidationError(
            "--known-signs yes needs --features phase-levels, congestion or phase-costs"
        )
    if features == "table" and not chosen["factored"]:
        return out
    sizes = demos.sizes()
    bad = {a: s for a, s in sizes.items() if s[0] != 3 ** s[1]}
    if bad:
        a, (n, k) = next(iter(bad.items()))
        raise ValidationError(
            f"traffic features and factors need 3^K states for K phases; agent {a!r} has {n} "
            f"states and {k} actions (use --program paper --features table)"
        )
    phases = {a: k for a, (_, k) in sizes.items()}
    if features != "table":
        out["features"] = {a: state_codec.reward_features(features, k) for a, k in phases.items()}
    if chosen["factored"]:
        out["structures"] = {a: state_codec.phase_factors(k) for a, k in phases.items()}
        out["prefer_expert"] = True
    return out
