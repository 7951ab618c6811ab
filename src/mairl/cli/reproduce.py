"""``mairl reproduce``: the paper's whole experiment, figures and report, on either simulator."""

from __future__ import annotations

import argparse

from mairl.cli.common import (
    add_common,
    add_executor,
    add_expert,
    add_simulator,
    executor_session,
    nonnegative_float,
    opt,
    output_folder,
    probability,
    progress,
    simulator_from,
)
from mairl.cli.config import nonnegative_int, parse_int_list, positive_float, positive_int


def add_parser(sub: argparse._SubParsersAction) -> None:
    p = sub.add_parser(
        "reproduce",
        help="run the paper's whole experiment and write figures and a report",
        description="Demonstrations, IRL under L1/L2/L-infinity, H-learning and the "
        "comparison with the baselines, on the built-in grid or a SUMO scenario; writes "
        "fig2_rewards.png, fig3_match.png, the Figure 4 plot, results.json, report.md, "
        "report.html, the seed-0 demonstrations and rewards and manifest.json into --out. "
        "Defaults: the recommended form (--program recommended; --program paper for the "
        "paper's exact settings) with the built-in grid's / SUMO's budgets (shown as "
        "built-in / SUMO).",
    )
    add_common(p)
    add_simulator(p)
    add_expert(p)
    p.add_argument("--quick", action="store_true", help="small budgets (seconds, for a check)")
    p.add_argument("--program", choices=("recommended", "paper"), default="recommended",
                   help="recommended: decisions every 5 s, capped margins, phase-blind "
                   "congestion costs with known signs (SUMO: per-phase levels), factored "
                   "models, a planned learner (default); paper: the paper's exact "
                   "settings (decisions every second, eq. 18, a replayed learner)")  # fmt: skip
    opt(p, "--out", output_folder("--out"), "mairl-out", "output folder (a run folder: "
        "locked while written, manifest.json last)", metavar="DIR")  # fmt: skip
    # None: the preset's value (the simulator's settings, or --quick)
    opt(p, "--seeds", positive_int, None, "number of seeds (default 5; quick 3 / 2)")
    opt(p, "--examples", parse_int_list, None, "example counts of Figure 3, decisions per "
        "agent (default 1000,...,16000 / an eighth to all of the decisions)")  # fmt: skip
    opt(p, "--horizon", positive_int, None, "seconds of every run: demonstrations, training "
        "and evaluation (default: built-in max(examples) and 2000 / the scenario's)")  # fmt: skip
    opt(p, "--eval-steps", positive_int, None, "seconds of each Figure 4 run (default 2000 / "
        "the scenario's)", aliases=["--eval-seconds"])  # fmt: skip
    opt(p, "--demo-episodes", positive_int, None, "demonstration runs per seed (default 1 / 8)")
    opt(p, "--train-episodes", nonnegative_int, None, "online training runs of the learners "
        "before Figure 4 (default 0; --program paper: 0, the learner learning while evaluated "
        "/ 4)")  # fmt: skip
    opt(p, "--epsilon", probability, None, "exploration while demonstrating (default 0.2 / 0.3)")
    opt(p, "--lam", nonnegative_float, None, "IRL regularisation weight (default 0.1)")
    opt(p, "--temperature", positive_float, None, "learners' temperature while learning "
        "(default 0.002 / 0.05)")  # fmt: skip
    opt(p, "--act-temperature", positive_float, None, "learners' temperature in Figure 4 "
        "(default 0.1 / 0.01; --program paper: --temperature / 0.005)")  # fmt: skip
    add_executor(p, "how the tasks run")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from mairl.evaluation.compare import format_comparison
    from mairl.experiments.demonstrate import Demonstrator
    from mairl.experiments.reproduce import ReproduceConfig, reproduce

    sim = simulator_from(args)  # checks the simulator options before anything runs
    Demonstrator.of(args.expert).describe(sim)  # and the demonstrator
    overrides = {
        "seeds": args.seeds, "examples": args.examples, "eval_seconds": args.eval_steps,
        "demo_episodes": args.demo_episodes, "train_episodes": args.train_episodes,
        "epsilon": args.epsilon, "lam": args.lam, "temperature": args.temperature,
        "act_temperature": args.act_temperature, "executor": args.executor,
        "expert": args.expert,
    }  # fmt: skip
    if args.horizon is not None:
        overrides.update(demo_seconds=args.horizon, pretrain_seconds=args.horizon)
        overrides.setdefault("eval_seconds", None)
        overrides["eval_seconds"] = args.eval_steps or args.horizon
    place = ({"grid": sim.grid, "green_time": sim.green_time, "min_green": sim.min_green}
             if sim.name == "builtin" else {"scenario": sim.scenario})  # fmt: skip
    config = ReproduceConfig.preset(
        quick=args.quick, simulator=sim.name, program=args.program,
        env_options=dict(sim.options), seed=args.seed,
        **place, **overrides,
    )  # fmt: skip
    with executor_session(args):
        written = reproduce(config, out=args.out, progress=progress(args))
    import json

    results = json.loads(written["results.json"].read_text())
    print(format_comparison(results["fig4"]))
    for name, path in written.items():
        print(f"{name}: {path}")
    return 0
