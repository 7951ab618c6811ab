"""The RESCO benchmark's networks under RESCO's protocol, with RESCO's own figures beside.

Run from the repository root::

    PYTHONPATH=src python benchmarks/resco.py                 # 4 networks x 5 seeds
    PYTHONPATH=src python benchmarks/resco.py --quick         # 10 simulated minutes, 2 seeds
    PYTHONPATH=src python benchmarks/resco.py --networks cologne8 --controllers max-pressure
    SUMO_HOME=/path/to/sumo-1.9.2 PYTHONPATH=src python benchmarks/resco.py --backend traci \
        --out benchmarks/results/resco_sumo1.9.json   # another SUMO binary, through TraCI

Every (network, controller, seed) is one task on the process executor; each task runs one
simulated hour (RESCO's window) and scores it with RESCO's rule (``resco_delay``) and the
package's (``delay``, every vehicle due counted). Controllers: ``fixed-time`` (the net's
own program), ``actuated`` (SUMO's), ``max-pressure`` (the package's controller on the
env's RESCO pressure), ``greedy`` (RESCO's greedy baseline: the same rule on the env's
``phase_wave``), ``expert`` (the scenario's decision lists), and the IRL learner
``learner`` / ``learner-greedy`` (below). Prints a Markdown table and writes
``benchmarks/results/resco.json`` atomically, with the SUMO version and the machine load
before and after (the cores are shared: timings are noisy, medians are quoted).
``--backend traci`` runs the ``sumo`` binary of ``$SUMO_HOME`` in a child process (RESCO
used SUMO 1.9; the installed libsumo is whatever the wheel is).

The learner rows are ``mairl reproduce --simulator sumo``'s pipeline, one task per (network,
seed) that serves both rows: the settings of ``ReproduceConfig.preset(simulator="sumo",
scenario=network)`` (``quick=True`` with ``--quick``), except a small demonstration budget,
:data:`LEARNER_DEMO_RUNS` runs of the protocol's window (the reproduction's 8 would not fit
the benchmark's time); the scenario's expert demonstrates on seeds ``1000 * seed + e``
(training runs, if the preset trains, ``1000 * seed + 500 + e``), never an evaluation seed;
L1 rewards from every demonstrated decision (``learn_rewards`` with the preset's program);
the learner the reproduction evaluates (its start, temperature, ties); then one run on the
evaluation seed, scored as the baselines are. The learner's CPU column is that run's; the
demonstrations and IRL are counted in the total.
"""

from __future__ import annotations

import os

# Single-threaded BLAS (as in irl_bench.py), set before numpy loads and inherited by the
# workers: on the shared 2 cores threaded OpenBLAS made the learner's planned start's
# 243-state solves 0.14 s each instead of 1 ms.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402

NETWORKS = ("ingolstadt21", "arterial4x4", "cologne8", "grid4x4")  # costliest first
BASELINES = ("fixed-time", "actuated", "max-pressure", "greedy", "expert")
LEARNERS = ("learner", "learner-greedy")  # one task per (network, seed) serves both
CONTROLLERS = (*BASELINES, *LEARNERS)
# demonstration runs per learner task (of the protocol's window; --quick: the quick
# preset's): the reproduction's 8 would take the benchmark past its half hour
LEARNER_DEMO_RUNS = 2
# demonstration run e of evaluation seed s: SEED_STRIDE * s + e; training run e (if the
# preset trains online): SEED_STRIDE * s + SEED_STRIDE // 2 + e; above every evaluation seed
SEED_STRIDE = 1000
# RESCO's figures: the mean over its episodes of each baseline's average delay, from the
# per-episode results RESCO publishes in utils/avg_timeLoss.py (repository
# Pi-Star-Lab/RESCO); its plotting script reports the baselines by that mean. RESCO has
# no fixed-time run on grid4x4 and arterial4x4, and no actuated or expert controller.
RESCO_FIGURES = {
    "grid4x4": {"max-pressure": 52.6, "greedy": 34.3},
    "arterial4x4": {"max-pressure": 952.8, "greedy": 820.8},
    "cologne8": {"max-pressure": 47.7, "greedy": 21.9, "fixed-time": 63.8},
    "ingolstadt21": {"max-pressure": 136.7, "greedy": 76.3, "fixed-time": 133.1},
}
# RESCO's best reinforcement-learning result per network, from the same file: for each
# learner (IDQN, IPPO, MPLight, FMA2C; MPLight* has a run only on ingolstadt1) the lowest
# of its per-episode delays (each the mean over its trials), as RESCO's plotting script
# (utils/graph.py, num_n = -1) reports learners and as the paper's table gives them; then
# the lowest of those (the script prints the paper's table rows the same way). A best
# training episode, not a mean: an optimistic figure beside the baselines' means. The
# other learners' figures in each comment.
RESCO_RL_FIGURES = {
    "grid4x4": ("IDQN", 32.9),  # IPPO 44.0, MPLight 46.9, FMA2C 99.8
    "arterial4x4": ("FMA2C", 654.1),  # IPPO 686.6, MPLight 837.8, IDQN 1168.3
    "cologne8": ("IPPO", 21.6),  # IDQN 22.1, FMA2C 33.9, MPLight 60.4
    "ingolstadt21": ("IDQN", 59.6),  # MPLight 78.2, FMA2C 90.3, IPPO 93.1
}


class Greedy:
    """RESCO's greedy baseline: the package's max-pressure rule on ``phase_wave`` (the
    vehicles within 50 m of the stop line on each phase's movement pair)."""

    def __init__(self) -> None:
        from mairl.controllers import MaxPressureController

        self.rule = MaxPressureController(min_green=0)

    def reset(self, *, seed: int | None = None) -> None:
        """Stateless."""

    def act(self, observations, infos):
        waves = {a: {**infos[a], "phase_pressure": infos[a]["phase_wave"]} for a in observations}
        return self.rule.act(observations, waves)


def measure(sim, controller, *, seed: int, seconds: int | None) -> dict:
    """One run of ``controller`` on ``sim`` for ``seed`` under the env's protocol: the
    episode's trip measures (``env.trip_measures()``: the package's and RESCO's delay) and
    its wall and CPU seconds."""
    import shutil

    from mairl.evaluation.rollout import run_controller

    env = sim.env_for(controller, seed=seed, seconds=seconds)
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        run_controller(env, controller, steps=env.horizon // env.delta_time, seed=seed)
    finally:
        env.close()
    # CPU seconds of the run (libsumo simulates in this process; through TraCI the child
    # process's are not counted): steadier than the wall clock on a shared machine.
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    try:
        out = env.trip_measures()
    finally:
        shutil.rmtree(env.tripinfo_file.parent, ignore_errors=True)
    return {**out, "seconds": wall, "cpu_seconds": cpu}


def run_one(task: tuple[str, str, int, int | None, str]) -> dict:
    """One baseline on one network for one seed under RESCO's protocol."""
    from mairl.simulators import SumoScenario

    network, name, seed, seconds, backend = task
    sim = SumoScenario(network, {"backend": backend})
    controller = Greedy() if name == "greedy" else sim.controller(name, seed=seed)
    run = measure(sim, controller, seed=seed, seconds=seconds)
    return {"network": network, "controller": name, "seed": seed, **run}


def learner_seeds(seed: int, *, demo_runs: int, train_runs: int) -> tuple[list[int], list[int]]:
    """The seeds of evaluation seed ``seed``'s demonstration runs and training runs; both
    disjoint from every evaluation seed below :data:`SEED_STRIDE` and from each other."""
    half = SEED_STRIDE // 2
    if not 1 <= seed < SEED_STRIDE or demo_runs > half or train_runs > half:
        raise ValueError(
            f"seed {seed} must be in [1, {SEED_STRIDE}) and demo_runs {demo_runs}, "
            f"train_runs {train_runs} at most {half}"
        )
    demo, train = SEED_STRIDE * seed, SEED_STRIDE * seed + half
    return list(range(demo, demo + demo_runs)), list(range(train, train + train_runs))


def learner_config(network: str, *, backend: str, quick: bool, seconds: int | None):
    """The reproduction's SUMO settings for ``network`` with the benchmark's demonstration
    budget and evaluation window (``seconds``; None: the scenario's)."""
    from mairl.experiments.reproduce import ReproduceConfig

    return ReproduceConfig.preset(
        quick=quick, simulator="sumo", scenario=network, env_options={"backend": backend},
        seeds=1, demo_episodes=LEARNER_DEMO_RUNS, eval_seconds=seconds, executor="serial",
    )  # fmt: skip


def run_learners(task: tuple[str, tuple[str, ...], int, int | None, str, bool]) -> dict:
    """The IRL learner rows ``names`` on one network for one evaluation seed: the
    reproduction's stages (demonstrations, L1 rewards from all of them, online training if
    the preset trains, the learner Figure 4 evaluates), each learner then measured as the
    baselines are. Returns ``{"runs": [...], "prep": {seconds, cpu_seconds, ...}}``."""
    from mairl.experiments import reproduce as rp
    from mairl.experiments.demonstrate import Demonstrator, record_demonstrations
    from mairl.irl.learned import learn_rewards

    network, names, seed, seconds, backend, quick = task
    cfg = learner_config(network, backend=backend, quick=quick, seconds=seconds)
    sim = cfg.make_simulator()
    plan = rp._plan(cfg, sim)
    demo_seeds, train_seeds = learner_seeds(seed, demo_runs=cfg.demo_episodes,
                                            train_runs=cfg.train_episodes)  # fmt: skip
    t0, c0 = time.perf_counter(), time.process_time()
    expert = Demonstrator.of(cfg.expert)
    demos = record_demonstrations(sim, seed=demo_seeds[0], counts=False, seconds=plan.demo_seconds,
                                  episodes=cfg.demo_episodes, epsilon=cfg.epsilon,
                                  expert=expert)  # fmt: skip
    n = max(plan.examples)
    planned = cfg.learner_start == "plan"
    rewards = learn_rewards(demos, regularizer="l1", examples=n, keep_models=planned,
                            **cfg.irl_options(sim))  # fmt: skip
    state = rp._compact_steps(demos.first(n).aligned_steps(sim.agents))
    train_kw = rp.learner_options(cfg, sim, expert.policy_tables(sim))
    if cfg.train_episodes:
        state = rp._train_seed((train_seeds[0], rewards, state),
                               {**train_kw, "seconds": plan.eval_seconds,
                                "episodes": cfg.train_episodes})  # fmt: skip
    prep = {"seconds": time.perf_counter() - t0, "cpu_seconds": time.process_time() - c0,
            "demo_seeds": demo_seeds, "train_seeds": train_seeds[: cfg.train_episodes],
            "decisions_per_agent": n, "config": cfg.to_json()}  # fmt: skip
    fig4_kw = {**train_kw, "seconds": plan.eval_seconds, "expert": expert, "sim_1s": None}
    runs = []
    for name in names:
        controller = rp._fig4_controller(name, seed, (rewards, state), fig4_kw)
        run = measure(sim, controller, seed=seed, seconds=plan.eval_seconds)
        runs.append({"network": network, "controller": name, "seed": seed, **run})
    return {"runs": runs, "prep": prep}


def run_task(task: tuple) -> dict:
    """An executor task: a baseline run (5 fields) or a learner task (6), with the whole
    task's wall and CPU seconds (the env's set-up and scoring included)."""
    t0, c0 = time.perf_counter(), time.process_time()
    out = run_learners(task) if len(task) == 6 else {"runs": [run_one(task)], "prep": None}
    return {**out, "seconds": time.perf_counter() - t0, "cpu_seconds": time.process_time() - c0}


def summarise(runs: list[dict]) -> dict:
    """Per network and controller: mean [95 % bootstrap] of both delays, the seeds' values,
    RESCO's figure and the relative difference of the RESCO-rule delay from it."""
    from mairl.envs.sumo.measures import bootstrap_ci

    table: dict = {}
    for run in runs:
        cell = table.setdefault(run["network"], {}).setdefault(run["controller"], {"runs": []})
        cell["runs"].append(run)
    for network, row in table.items():
        for name, cell in row.items():
            rs = sorted(cell.pop("runs"), key=lambda r: r["seed"])
            for key in ("resco_delay", "delay", "throughput", "undeparted"):
                cell[key] = bootstrap_ci([r[key] for r in rs])
            cell["seeds"] = [r["seed"] for r in rs]
            cell["per_seed_resco_delay"] = [r["resco_delay"] for r in rs]
            cell["median_resco_delay"] = float(np.median(cell["per_seed_resco_delay"]))
            cell["median_seconds"] = float(np.median([r["seconds"] for r in rs]))
            cell["median_cpu_seconds"] = float(np.median([r["cpu_seconds"] for r in rs]))
            figure = RESCO_FIGURES.get(network, {}).get(name)
            cell["resco_figure"] = figure
            cell["vs_resco_pct"] = (
                None if figure is None else 100 * (cell["resco_delay"][0] / figure - 1)
            )
            if name in LEARNERS and network in RESCO_RL_FIGURES:
                best, delay = RESCO_RL_FIGURES[network]
                cell["resco_best_rl"] = {"name": best, "delay": delay}
        for name in LEARNERS:
            if name in row:
                row[name]["paired"] = paired_differences(row[name], row)
    return table


def paired_differences(cell: dict, row: dict) -> dict:
    """The learner's RESCO-rule delay minus each baseline's on the same evaluation seeds:
    baseline -> mean [95 % bootstrap] of the per-seed differences and the seeds' count
    (baselines not run on every one of the learner's seeds are left out)."""
    from mairl.envs.sumo.measures import bootstrap_ci

    mine = dict(zip(cell["seeds"], cell["per_seed_resco_delay"], strict=True))
    out = {}
    for name in BASELINES:
        other = row.get(name)
        if other is None:
            continue
        theirs = dict(zip(other["seeds"], other["per_seed_resco_delay"], strict=True))
        common = sorted(set(mine) & set(theirs))
        if common and len(common) == len(mine):
            diffs = [mine[s] - theirs[s] for s in common]
            out[name] = {"difference": bootstrap_ci(diffs), "n": len(common)}
    return out


def format_table(table: dict, seeds: int) -> str:
    head = (
        f"| network | controller | delay, RESCO's rule (s), mean [95% bootstrap], {seeds} seeds"
        " | median | RESCO's figure | vs RESCO | RESCO best RL (name) |"
        " delay, every vehicle due (s) | median CPU s/run |"
    )
    lines = [head, "|---|---|---:|---:|---:|---:|---:|---:|---:|"]
    for network, row in table.items():
        for name in CONTROLLERS:
            if name not in row:
                continue
            c = row[name]
            m, lo, hi = c["resco_delay"]
            d = c["delay"]
            fig = "-" if c["resco_figure"] is None else f"{c['resco_figure']:.1f}"
            vs = "-" if c["vs_resco_pct"] is None else f"{c['vs_resco_pct']:+.0f} %"
            rl = c.get("resco_best_rl")
            best = "-" if rl is None else f"{rl['delay']:.1f} ({rl['name']})"
            lines.append(
                f"| {network} | {name} | {m:.1f} [{lo:.1f}, {hi:.1f}] | "
                f"{c['median_resco_delay']:.1f} | {fig} | {vs} | {best} | "
                f"{d[0]:.1f} [{d[1]:.1f}, {d[2]:.1f}] | {c['median_cpu_seconds']:.0f} |"
            )
    return "\n".join(lines)


def format_learner_table(table: dict) -> str:
    """Per network and learner row: its RESCO-rule delay minus fixed-time's and minus
    max-pressure's on the same seeds (mean [95 % bootstrap]; negative: the learner is
    better), and RESCO's best RL figure. Empty without learner rows."""
    lines = [
        "| network | learner | delay (s) | minus fixed-time (s) | minus max-pressure (s) |"
        " RESCO best RL (name) |",
        "|---|---|---:|---:|---:|---:|",
    ]
    for network, row in table.items():
        for name in LEARNERS:
            if name not in row:
                continue
            c = row[name]
            cells = []
            for base in ("fixed-time", "max-pressure"):
                diff = c["paired"].get(base)
                m, lo, hi = diff["difference"] if diff else (None, None, None)
                cells.append("-" if diff is None else f"{m:+.1f} [{lo:+.1f}, {hi:+.1f}]")
            rl = c.get("resco_best_rl")
            best = "-" if rl is None else f"{rl['delay']:.1f} ({rl['name']})"
            lines.append(
                f"| {network} | {name} | {c['resco_delay'][0]:.1f} | {cells[0]} | {cells[1]} |"
                f" {best} |"
            )
    return "\n".join(lines) if len(lines) > 2 else ""


def write_atomically(path: Path, payload: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".json.tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(payload, fh, indent=2, default=float)
    os.replace(tmp, path)


def make_tasks(networks, names, seeds, *, horizon, backend, quick) -> list[tuple]:
    """The learner tasks (one per network and seed, for every learner row asked for) first,
    as they are the longest, then one task per (network, baseline, seed); networks in the
    order given (costliest first by default), one task per chunk so that the two workers
    share the long runs."""
    learners = tuple(n for n in names if n in LEARNERS)
    tasks: list[tuple] = []
    if learners:
        tasks += [(n, learners, s, horizon, backend, quick) for n in networks for s in seeds]
    tasks += [(n, c, s, horizon, backend) for n in networks for c in names if c in BASELINES
              for s in seeds]  # fmt: skip
    return tasks


def task_name(task: tuple) -> str:
    name = "+".join(task[1]) if isinstance(task[1], tuple) else task[1]
    return f"{task[0]}/{name}/{task[2]}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--networks", default=",".join(NETWORKS))
    parser.add_argument("--controllers", default=",".join(CONTROLLERS))
    parser.add_argument("--seeds", type=int, default=5, help="seeds 1..N")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes")
    parser.add_argument("--quick", action="store_true", help="600 simulated s, 2 seeds")
    parser.add_argument("--backend", default="libsumo", choices=("libsumo", "traci"))
    parser.add_argument("--out", default=str(Path(__file__).parent / "results" / "resco.json"))
    opts = parser.parse_args(argv)
    from mairl.envs.sumo.backend import sumo_version
    from mairl.parallel import get_executor

    networks = opts.networks.split(",")
    names = opts.controllers.split(",")
    unknown = sorted(set(names) - set(CONTROLLERS))
    if unknown:
        parser.error(f"unknown controllers {unknown}; known: {list(CONTROLLERS)}")
    seeds = list(range(1, (2 if opts.quick else opts.seeds) + 1))
    horizon = 600 if opts.quick else None
    tasks = make_tasks(networks, names, seeds, horizon=horizon, backend=opts.backend,
                       quick=opts.quick)  # fmt: skip
    version = sumo_version()
    load_before = os.getloadavg()
    t0 = time.perf_counter()
    with get_executor("process", n_jobs=opts.jobs, chunks_per_job=len(tasks)) as ex:
        done = ex.map(run_task, tasks, names=[task_name(t) for t in tasks])
    seconds = time.perf_counter() - t0
    load_after = os.getloadavg()
    runs = [run for d in done for run in d["runs"]]
    preps = [{"network": t[0], "seed": t[2], **d["prep"]}
             for t, d in zip(tasks, done, strict=True) if d["prep"]]  # fmt: skip
    table = summarise(runs)
    text = format_table(table, len(seeds))
    learners = format_learner_table(table)
    print(text)
    if learners:
        print("\n" + learners)
    # CPU of the whole tasks (set-up and scoring included), of which the learner tasks'
    cpu = sum(d["cpu_seconds"] for d in done)
    learner_cpu = sum(d["cpu_seconds"] for d in done if d["prep"])
    task_seconds = [{"task": task_name(t), "seconds": d["seconds"], "cpu_seconds": d["cpu_seconds"]}
                    for t, d in zip(tasks, done, strict=True)]  # fmt: skip
    print(
        f"\n{len(tasks)} tasks ({len(runs)} evaluation runs, {len(preps)} learner pipelines) of"
        f" SUMO {version} ({opts.backend}) in {seconds:.0f} s on {opts.jobs} workers ({cpu:.0f}"
        f" CPU s in the tasks, {learner_cpu:.0f} of them the learner tasks',"
        f" {sum(p['cpu_seconds'] for p in preps):.0f} their demonstrations and IRL); load"
        f" average (1, 5, 15 min) before {load_before}, after {load_after}"
    )
    write_atomically(
        Path(opts.out),
        {
            "protocol": "resco",
            "sumo_version": version,
            "backend": opts.backend,
            "quick": opts.quick,
            "seeds": seeds,
            "jobs": opts.jobs,
            "seconds": seconds,
            "cpu_seconds": cpu,
            "learner_cpu_seconds": learner_cpu,
            "task_seconds": task_seconds,
            "load_before": load_before,
            "load_after": load_after,
            "table": table,
            "runs": runs,
            "learner_pipelines": preps,
            "markdown": text,
            "markdown_learners": learners,
        },
    )
    print(f"wrote {opts.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
