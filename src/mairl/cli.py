"""The ``mairl`` command line.

Each sub-command lives in a ``_cmd_*`` function; ``main(argv)`` is the entry
point used by the console script and by in-process tests. Every option can also
come from a TOML file (``--config FILE``, see :mod:`mairl.config`). Bad arguments
exit with status 2 and a message that names the bad value; a solver failure
exits with status 1.

Commands: ``example``, ``simulate``, ``demonstrate``, ``irl``, ``train``,
``evaluate``, ``reproduce``.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence
from typing import Any

from mairl import __version__
from mairl.config import (
    apply_config,
    load_toml,
    nonnegative_int,
    parse_assignments,
    parse_grid,
    parse_int_list,
    positive_float,
    positive_int,
)
from mairl.errors import MairlError, ValidationError

REGULARIZERS = ["l1", "l2", "linf", "l1+linf"]
CONTROLLER_CHOICES = ["expert", "fixed-time", "max-pressure", "random", "learner"]
BACKENDS = ["builtin"]  # later: "sumo"
EXECUTORS = ["serial", "process"]  # later: "ray"
SELECTIONS = ["boltzmann", "greedy", "epsilon"]


def _probability(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number in [0, 1]; got {text!r}") from None
    if not 0.0 <= value <= 1.0:
        raise argparse.ArgumentTypeError(f"expected a number in [0, 1]; got {text!r}")
    return value


def _nonnegative_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number >= 0; got {text!r}") from None
    if not value >= 0 or value == float("inf"):
        raise argparse.ArgumentTypeError(f"expected a finite number >= 0; got {text!r}")
    return value


def _env_options(args: argparse.Namespace) -> dict[str, Any]:
    options = dict(getattr(args, "env_config", {}) or {})
    options.update(parse_assignments(getattr(args, "env", []) or []))
    return options


def _progress(args: argparse.Namespace) -> bool:
    return not getattr(args, "no_progress", False)


# --- commands ---------------------------------------------------------------------------


def _cmd_example(args: argparse.Namespace) -> int:
    from mairl.experiments.example import run_example

    print(run_example(seed=args.seed, regularizer=args.regularizer))
    return 0


def _cmd_simulate(args: argparse.Namespace) -> int:
    from mairl.experiments.simulate import format_measures, simulate

    result = simulate(
        controller=args.controller,
        learner=args.learner,
        grid=args.grid,
        steps=args.steps,
        seeds=[args.seed + k for k in range(args.seeds)],
        window=args.window,
        backend=args.backend,
        env_options=_env_options(args),
        green_time=args.green_time,
        min_green=args.min_green,
        gif=args.gif,
        gif_steps=args.gif_steps,
        progress=_progress(args),
    )
    print(format_measures(result))
    if args.out:
        from mairl.data import write_json

        write_json(args.out, result)
        print(f"measures written to {args.out}")
    return 0


def _cmd_demonstrate(args: argparse.Namespace) -> int:
    from mairl.data import write_demonstrations
    from mairl.experiments.demonstrate import record_demonstrations

    demos = record_demonstrations(
        grid=args.grid,
        steps=args.steps,
        episodes=args.episodes,
        epsilon=args.epsilon,
        exploration_steps=args.exploration_steps,
        seed=args.seed,
        backend=args.backend,
        env_options=_env_options(args),
        progress=_progress(args),
    )
    write_demonstrations(args.out, demos)
    n_expert = int((demos.source == "expert").sum())
    print(
        f"{len(demos)} tuples ({n_expert} expert, {len(demos) - n_expert} exploration) "
        f"for {len(demos.agents)} agents written to {args.out}"
    )
    return 0


def _cmd_irl(args: argparse.Namespace) -> int:
    from mairl.data import read_demonstrations
    from mairl.experiments.rewards import format_rewards, learn_rewards, save_rewards

    demos = read_demonstrations(args.demos, n_states=args.n_states, n_actions=args.n_actions)
    rewards = learn_rewards(
        demos,
        regularizer=args.regularizer,
        lam=args.lam,
        eps=args.eps,
        theta_max=args.theta_max,
        examples=args.examples,
        prior=args.prior,
        unseen=args.unseen,
        executor=args.executor,
    )
    paths = save_rewards(args.out, rewards)
    print(format_rewards(rewards))
    print(f"rewards written to {paths[0]} (metadata {paths[1]})")
    return 0


def _cmd_train(args: argparse.Namespace) -> int:
    from mairl.experiments.training import save_learner, train_learner

    if args.rewards is None and not args.true_reward:
        raise ValidationError("give --rewards FILE (learned rewards) or --true-reward")
    if args.rewards is not None and args.true_reward:
        raise ValidationError("give either --rewards or --true-reward, not both")
    demos = None
    if args.demos:
        from mairl.data import read_demonstrations

        demos = read_demonstrations(args.demos)
    learner, summary = train_learner(
        rewards=args.rewards,
        grid=args.grid,
        steps=args.steps,
        selection=args.selection,
        temperature=args.temperature,
        epsilon=args.epsilon,
        reward_scale=args.reward_scale,
        seed=args.seed,
        demos=demos,
        backend=args.backend,
        env_options=_env_options(args),
        progress=_progress(args),
    )
    paths = save_learner(args.out, learner, summary)
    print(
        f"trained {summary['algorithm']} ({summary['reward']} reward) for {summary['steps']} "
        "steps: mean vehicles waiting "
        f"{summary['waiting_mean']:.2f} (last 20%: {summary['waiting_last']:.2f})"
    )
    print(f"learner written to {paths[0]} (metadata {paths[1]})")
    return 0


def _cmd_evaluate(args: argparse.Namespace) -> int:
    from mairl.experiments.evaluation import compare_controllers, format_comparison

    result = compare_controllers(
        controllers=args.controllers,
        grid=args.grid,
        steps=args.steps,
        seeds=[args.seed + k for k in range(args.seeds)],
        window=args.window,
        backend=args.backend,
        env_options=_env_options(args),
        green_time=args.green_time,
        min_green=args.min_green,
        progress=_progress(args),
    )
    print(format_comparison(result))
    if args.out:
        from mairl.data import write_json

        write_json(args.out, result)
        print(f"comparison written to {args.out}")
    return 0


def _cmd_reproduce(args: argparse.Namespace) -> int:
    from mairl.experiments.reproduce import ReproduceConfig, reproduce

    overrides = {
        key: getattr(args, key)
        for key in ReproduceConfig.option_names()
        if getattr(args, key, None) is not None
    }
    config = ReproduceConfig.preset(quick=args.quick, **overrides)
    config = config.replace(
        grid=args.grid, backend=args.backend, env_options=_env_options(args), seed=args.seed
    )
    written = reproduce(config, out=args.out, progress=_progress(args))
    for name, path in written.items():
        print(f"{name}: {path}")
    return 0


# --- parser -----------------------------------------------------------------------------


def _add_common(p: argparse.ArgumentParser, *, env: bool = True) -> None:
    p.add_argument("--config", metavar="FILE", help="TOML file with option values")
    p.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    p.add_argument("--no-progress", action="store_true", help="hide progress bars")
    if env:
        p.add_argument(
            "--grid",
            type=parse_grid,
            default="2x2",
            metavar="RxC",
            help="rows x columns of intersections (default 2x2)",
        )
        p.add_argument(
            "--backend",
            choices=BACKENDS,
            default="builtin",
            help="traffic simulator (default builtin)",
        )
        p.add_argument(
            "--env",
            action="append",
            default=[],
            metavar="KEY=VALUE",
            help="environment / demand option, e.g. --env arrival_rate=0.08 (repeatable; "
            "also the [env] table of --config)",
        )


def _add_run_options(p: argparse.ArgumentParser, *, steps: int) -> None:
    p.add_argument("--steps", type=positive_int, default=steps, help=f"steps per run ({steps})")
    p.add_argument(
        "--window",
        type=positive_int,
        default=20,
        help="window (steps) for averaging vehicles waiting (default 20)",
    )
    p.add_argument(
        "--green-time",
        type=positive_int,
        default=10,
        help="green time (steps) per phase of the fixed-time baseline (default 10)",
    )
    p.add_argument(
        "--min-green",
        type=nonnegative_int,
        default=5,
        help="steps max-pressure holds a phase before switching (default 5)",
    )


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
    ex.add_argument("--config", metavar="FILE", help="TOML file with option values")
    ex.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    ex.add_argument(
        "--regularizer",
        choices=REGULARIZERS,
        default="l1",
        help="regulariser of the IRL program (default l1)",
    )
    ex.set_defaults(func=_cmd_example)

    sim = sub.add_parser(
        "simulate",
        help="run one controller on the traffic grid and report its measures",
        description="Run a controller on the grid over one or more seeds and print the traffic "
        "measures (vehicles waiting, in the network, throughput, travel time, delay).",
    )
    _add_common(sim)
    sim.add_argument(
        "--controller",
        choices=CONTROLLER_CHOICES,
        default="expert",
        help="controller to run (default expert)",
    )
    sim.add_argument(
        "--learner",
        metavar="FILE",
        help="saved learner (.npz from mairl train) for --controller learner",
    )
    _add_run_options(sim, steps=1000)
    sim.add_argument(
        "--seeds",
        type=positive_int,
        default=1,
        help="number of seeds, starting at --seed (default 1)",
    )
    sim.add_argument("--gif", metavar="FILE", help="write an animation of the first seed")
    sim.add_argument(
        "--gif-steps",
        type=positive_int,
        default=200,
        help="steps shown in the animation (default 200)",
    )
    sim.add_argument("--out", metavar="FILE", help="write the measures as JSON")
    sim.set_defaults(func=_cmd_simulate)

    demo = sub.add_parser(
        "demonstrate",
        help="record expert (and exploratory) tuples as a demonstration table",
        description="Run the paper's decision-list experts with epsilon-random exploration "
        "and record (state, action, next state) tuples of every agent. Rows where a random "
        "action was drawn are marked source=exploration.",
    )
    _add_common(demo)
    demo.add_argument(
        "--steps",
        type=positive_int,
        default=16_000,
        help="steps per episode = tuples per agent (default 16000)",
    )
    demo.add_argument("--episodes", type=positive_int, default=1, help="episodes (default 1)")
    demo.add_argument(
        "--epsilon",
        type=_probability,
        default=0.2,
        help="probability of a random action per agent and step (default 0.2)",
    )
    demo.add_argument(
        "--exploration-steps",
        type=nonnegative_int,
        default=0,
        help="extra steps of a uniformly random controller (default 0)",
    )
    demo.add_argument(
        "--out",
        metavar="FILE",
        default="demonstrations.parquet",
        help="output file, .parquet or .csv (default demonstrations.parquet)",
    )
    demo.set_defaults(func=_cmd_demonstrate)

    irl = sub.add_parser(
        "irl",
        help="learn each agent's reward from a demonstration table",
        description="Estimate every agent's transition model from the demonstrations and solve "
        "its average-reward IRL program; save the rewards as .npz with JSON metadata.",
    )
    irl.add_argument("--config", metavar="FILE", help="TOML file with option values")
    irl.add_argument("--seed", type=int, default=0, help="random seed (unused; default 0)")
    irl.add_argument("--no-progress", action="store_true", help="hide progress bars")
    irl.add_argument(
        "--demos", metavar="FILE", required=True, help="demonstration table (.parquet or .csv)"
    )
    irl.add_argument(
        "--n-states",
        type=positive_int,
        default=None,
        help="number of local states (default: the file's metadata, else 81)",
    )
    irl.add_argument(
        "--n-actions",
        type=positive_int,
        default=None,
        help="number of actions (default: the file's metadata, else 4)",
    )
    irl.add_argument(
        "--regularizer", choices=REGULARIZERS, default="l1", help="regulariser (default l1)"
    )
    irl.add_argument(
        "--lam", type=_nonnegative_float, default=1.0, help="regularisation weight (default 1)"
    )
    irl.add_argument(
        "--eps",
        type=positive_float,
        default=0.01,
        help="conditioning of G = I - (1 - eps) P_pi (default 0.01)",
    )
    irl.add_argument(
        "--theta-max", type=positive_float, default=1.0, help="bound on every |theta| (default 1)"
    )
    irl.add_argument(
        "--examples",
        type=positive_int,
        default=None,
        help="use only the first N tuples of every agent (default all)",
    )
    irl.add_argument(
        "--prior",
        type=_nonnegative_float,
        default=0.0,
        help="Dirichlet pseudo-count of the transition estimate (default 0)",
    )
    irl.add_argument(
        "--unseen",
        choices=["pool", "uniform", "self"],
        default="pool",
        help="rule for (state, action) pairs never seen (default pool)",
    )
    irl.add_argument(
        "--executor",
        choices=EXECUTORS,
        default="serial",
        help="run the per-agent programs serially or in processes",
    )
    irl.add_argument(
        "--out",
        metavar="FILE",
        default="rewards.npz",
        help="output .npz; metadata goes to the same name with .json",
    )
    irl.set_defaults(func=_cmd_irl)

    train = sub.add_parser(
        "train",
        help="train the central H-learning controller on learned (or true) rewards",
        description="Vector-based H-learning of the factored central controller (one model "
        "and bias per agent, equal weights) on the traffic grid; save the learner.",
    )
    _add_common(train)
    train.add_argument("--rewards", metavar="FILE", help="rewards .npz from mairl irl")
    train.add_argument(
        "--true-reward",
        action="store_true",
        help="use the environment's reward (minus vehicles waiting)",
    )
    train.add_argument(
        "--steps", type=positive_int, default=20_000, help="training steps (default 20000)"
    )
    train.add_argument(
        "--demos",
        metavar="FILE",
        help="demonstrations to warm-start the learner's models from (with --rewards)",
    )
    train.add_argument(
        "--reward-scale",
        type=positive_float,
        default=10.0,
        help="with --true-reward: divide the env reward by this (default 10 vehicles)",
    )
    train.add_argument(
        "--selection",
        choices=SELECTIONS,
        default="boltzmann",
        help="action selection (default boltzmann)",
    )
    train.add_argument(
        "--temperature",
        type=positive_float,
        default=0.002,
        help="Boltzmann temperature (default 0.002)",
    )
    train.add_argument(
        "--epsilon",
        type=_probability,
        default=0.1,
        help="exploration probability of --selection epsilon (default 0.1)",
    )
    train.add_argument(
        "--out",
        metavar="FILE",
        default="learner.npz",
        help="output .npz; metadata goes to the same name with .json",
    )
    train.set_defaults(func=_cmd_train)

    ev = sub.add_parser(
        "evaluate",
        help="compare controllers over several seeds with confidence intervals",
        description="Run every controller on the same seeds and report the mean of each "
        "measure with a 95%% Student-t confidence interval over seeds.",
    )
    _add_common(ev)
    ev.add_argument(
        "--controllers",
        default="expert,fixed-time,max-pressure",
        help="comma-separated: expert, fixed-time, max-pressure, random, learner=FILE "
        "(default expert,fixed-time,max-pressure)",
    )
    _add_run_options(ev, steps=1000)
    ev.add_argument("--seeds", type=positive_int, default=5, help="number of seeds (default 5)")
    ev.add_argument("--out", metavar="FILE", help="write the comparison as JSON")
    ev.set_defaults(func=_cmd_evaluate)

    rep = sub.add_parser(
        "reproduce",
        help="run the paper's whole experiment and write figures and a report",
        description="Demonstrations, IRL under L1/L2/L-infinity, H-learning and the "
        "comparison with the baselines; writes fig2_rewards.png, fig3_match.png, "
        "fig4_vehicles.png, results.json, report.md and report.html into --out.",
    )
    _add_common(rep)
    rep.add_argument("--quick", action="store_true", help="small budgets (seconds, for a check)")
    rep.add_argument(
        "--out", metavar="DIR", default="mairl-out", help="output folder (default mairl-out)"
    )
    rep.add_argument(
        "--seeds", type=positive_int, default=None, help="number of seeds (default 5; quick 3)"
    )
    rep.add_argument(
        "--examples",
        type=parse_int_list,
        default=None,
        help="example counts of Figure 3, e.g. 1000,2000,4000,8000,16000",
    )
    rep.add_argument(
        "--eval-steps", type=positive_int, default=None, help="steps of each Figure 4 run"
    )
    rep.add_argument(
        "--epsilon",
        type=_probability,
        default=None,
        help="exploration probability while demonstrating (default 0.2)",
    )
    rep.add_argument(
        "--lam",
        type=_nonnegative_float,
        default=None,
        help="IRL regularisation weight (default 0.1)",
    )
    rep.add_argument(
        "--temperature",
        type=positive_float,
        default=None,
        help="Boltzmann temperature of the learner",
    )
    rep.add_argument(
        "--executor",
        choices=EXECUTORS,
        default=None,
        help="how the per-agent IRL programs run (default serial)",
    )
    rep.set_defaults(func=_cmd_reproduce)
    return parser


def _subparser(parser: argparse.ArgumentParser, command: str) -> argparse.ArgumentParser:
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            return action.choices[command]
    raise KeyError(command)  # pragma: no cover - the parser always has sub-commands


def _parse(parser: argparse.ArgumentParser, argv: Sequence[str] | None) -> argparse.Namespace:
    args = parser.parse_args(argv)
    if getattr(args, "config", None):
        config = load_toml(args.config)
        sub = _subparser(parser, args.command)
        env = apply_config(sub, config, command=args.command, source=str(args.config))
        args = parser.parse_args(argv)  # again, now with the file's values as defaults
        args.env_config = env
    return args


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    try:
        args = _parse(parser, argv)
    except SystemExit as exc:  # argparse: --help (0) or a bad argument (2)
        return int(exc.code) if isinstance(exc.code, int) else 2
    except ValidationError as exc:
        print(f"mairl: error: {exc}", file=sys.stderr)
        return 2
    if getattr(args, "func", None) is None:
        parser.print_help()
        return 0
    try:
        return int(args.func(args))
    except (ValueError, FileNotFoundError) as exc:  # validation errors name the bad value
        print(f"mairl: error: {exc}", file=sys.stderr)
        return 2
    except MairlError as exc:  # e.g. a solver that did not reach an optimum
        print(f"mairl: error: {exc}", file=sys.stderr)
        return 1
    except ImportError as exc:  # a missing optional extra names what to install
        print(f"mairl: error: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":  # pragma: no cover
    raise SystemExit(main())
