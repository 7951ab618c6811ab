"""``mairl train``: the central H-learning controller on learned (or true) rewards."""

from __future__ import annotations

import argparse

from mairl.cli.common import (
    add_common,
    add_simulator,
    input_file,
    opt,
    output_file,
    probability,
    progress,
    simulator_from,
)
from mairl.cli.config import nonnegative_int, positive_float, positive_int

SELECTIONS = ["boltzmann", "greedy", "epsilon"]
# as mairl.experiments.training.SAFE_TESTS (not imported here: the CLI starts light)
SAFE_TESTS = ("planned", "planned-bonferroni", "baseline", "baseline-bonferroni")


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "train",
        help="train the central H-learning controller on learned (or true) rewards",
        description="Vector-based H-learning of the factored central controller (one model "
        "and bias per agent, equal weights), online on the simulator; save the learner.",
    )
    add_common(p)
    add_simulator(p)
    opt(p, "--rewards", input_file("rewards file"), None, "rewards .npz from mairl irl",
        metavar="FILE")  # fmt: skip
    p.add_argument("--true-reward", action="store_true",
                   help="use the environment's reward (minus vehicles waiting)")  # fmt: skip
    opt(p, "--steps", positive_int, None, "simulated seconds per training run (default "
        "20000 on the built-in grid; SUMO: the scenario's run)")  # fmt: skip
    opt(p, "--episodes", positive_int, 1, "training runs (run e uses seed --seed + e)")
    opt(p, "--demos", input_file("demonstration file"), None, "demonstrations to warm-start "
        "from (with --rewards)", metavar="FILE")  # fmt: skip
    opt(p, "--reward-scale", positive_float, 10.0, "--true-reward: env reward divided by")
    opt(p, "--selection", SELECTIONS, "boltzmann", "action selection while learning")
    opt(p, "--temperature", positive_float, 0.002, "Boltzmann temperature while learning")
    opt(p, "--act-temperature", positive_float, None, "temperature the saved learner acts "
        "with (default --temperature)")  # fmt: skip
    opt(p, "--epsilon", probability, 0.1, "exploration probability of --selection epsilon")
    opt(p, "--safe-min-count", nonnegative_int, None, "with --rewards: leave the expert's "
        "action in a state only for actions its demonstrations tried there N times (safe "
        "policy improvement, SPIBB's N_min)", metavar="N")  # fmt: skip
    opt(p, "--safe-baseline", str, None, "with --safe-min-count: the expert's action in "
        "every state from these decision lists ('paper': the simulator's own, or a list "
        "file) instead of where the demonstrations showed it", metavar="LISTS")  # fmt: skip
    opt(p, "--safe-test", list(SAFE_TESTS), "planned", "with --safe-min-count: how another "
        "action is judged better than the expert's at 95%%: in the values of the best "
        "supported policy (planned) or of the expert's own (baseline); -bonferroni: one "
        "family of tests per signal")  # fmt: skip
    opt(p, "--out", output_file("--out"), "learner.npz", "output .npz", metavar="FILE")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from mairl.errors import ValidationError
    from mairl.experiments.training import train_learner
    from mairl.rl import save_learner

    if args.rewards is None and not args.true_reward:
        raise ValidationError("give --rewards FILE (learned rewards) or --true-reward")
    if args.rewards is not None and args.true_reward:
        raise ValidationError("give either --rewards or --true-reward, not both")
    if args.safe_min_count is not None and args.true_reward:
        raise ValidationError("--safe-min-count needs --rewards (their visit counts)")
    if args.safe_test != "planned" and args.safe_min_count is None:
        raise ValidationError("--safe-test needs --safe-min-count")
    if args.safe_baseline is not None and args.safe_min_count is None:
        raise ValidationError("--safe-baseline needs --safe-min-count")
    if args.demos and args.true_reward:
        raise ValidationError("--demos warm-starts learned rewards; not with --true-reward")
    sim = simulator_from(args)
    baseline = None
    if args.safe_baseline is not None:
        from mairl.experiments.demonstrate import Demonstrator

        baseline = Demonstrator.of(args.safe_baseline).policy_tables(sim)
        if baseline is None:
            raise ValidationError(
                f"--safe-baseline {args.safe_baseline!r} is not a decision-list demonstrator "
                "(give 'paper' or a decision-list file)"
            )
    demos = None
    if args.demos:
        from mairl.data import read_demonstrations

        demos = read_demonstrations(args.demos)
    learner, summary = train_learner(
        sim, rewards=args.rewards, seconds=args.steps or sim.default_seconds or 20_000,
        episodes=args.episodes, selection=args.selection, temperature=args.temperature,
        act_temperature=args.act_temperature, epsilon=args.epsilon,
        reward_scale=args.reward_scale, seed=args.seed, demos=demos, progress=progress(args),
        safe_min_count=args.safe_min_count, safe_baseline=baseline, safe_test=args.safe_test,
    )  # fmt: skip
    path = save_learner(args.out, learner, meta={"summary": summary})
    print(
        f"trained {summary['algorithm']} ({summary['reward']} reward) on {sim.label()} for "
        f"{summary['episodes']} x {summary['seconds']} s: mean vehicles waiting "
        f"{summary['waiting_mean']:.2f} (last 20%: {summary['waiting_last']:.2f})"
        + (f"; rewards learned from {summary['demonstrator']['label']}"
           if isinstance(summary.get("demonstrator"), dict) else "")
    )  # fmt: skip
    print(f"learner written to {path}")
    return 0
