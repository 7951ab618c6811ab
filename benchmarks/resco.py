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
``phase_wave``), ``expert`` (the scenario's decision lists). Prints a Markdown table and
writes ``benchmarks/results/resco.json`` atomically, with the SUMO version and the machine
load before and after (the cores are shared: timings are noisy, medians are quoted).
``--backend traci`` runs the ``sumo`` binary of ``$SUMO_HOME`` in a child process (RESCO
used SUMO 1.9; the installed libsumo is whatever the wheel is).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

NETWORKS = ("ingolstadt21", "arterial4x4", "cologne8", "grid4x4")  # costliest first
CONTROLLERS = ("fixed-time", "actuated", "max-pressure", "greedy", "expert")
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


def run_one(task: tuple[str, str, int, int | None, str]) -> dict:
    """One controller on one network for one seed under RESCO's protocol: the episode's
    trip measures (``env.trip_measures()``: the package's and RESCO's delay) and its
    seconds. (The benchmark's only use of the pipeline: the simulator's controllers and
    environment, and ``run_controller``.)"""
    import shutil

    from mairl.evaluation.rollout import run_controller
    from mairl.simulators import SumoScenario

    network, name, seed, seconds, backend = task
    sim = SumoScenario(network, {"backend": backend})
    controller = Greedy() if name == "greedy" else sim.controller(name, seed=seed)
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
    return {"network": network, "controller": name, "seed": seed, **out,
            "seconds": wall, "cpu_seconds": cpu}  # fmt: skip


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
    return table


def format_table(table: dict, seeds: int) -> str:
    head = (
        f"| network | controller | delay, RESCO's rule (s), mean [95% bootstrap], {seeds} seeds"
        " | median | RESCO's figure | vs RESCO | delay, every vehicle due (s) | median CPU s/run |"
    )
    lines = [head, "|---|---|---:|---:|---:|---:|---:|---:|"]
    for network, row in table.items():
        for name in CONTROLLERS:
            if name not in row:
                continue
            c = row[name]
            m, lo, hi = c["resco_delay"]
            d = c["delay"]
            fig = "-" if c["resco_figure"] is None else f"{c['resco_figure']:.1f}"
            vs = "-" if c["vs_resco_pct"] is None else f"{c['vs_resco_pct']:+.0f} %"
            lines.append(
                f"| {network} | {name} | {m:.1f} [{lo:.1f}, {hi:.1f}] | "
                f"{c['median_resco_delay']:.1f} | {fig} | {vs} | "
                f"{d[0]:.1f} [{d[1]:.1f}, {d[2]:.1f}] | {c['median_cpu_seconds']:.0f} |"
            )
    return "\n".join(lines)


def write_atomically(path: Path, payload: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, suffix=".json.tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(payload, fh, indent=2, default=float)
    os.replace(tmp, path)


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
    # One task per (network, controller, seed), costliest networks first, one per chunk so
    # that the two workers share the long runs.
    tasks = [(n, c, s, horizon, opts.backend) for n in networks for c in names for s in seeds]
    version = sumo_version()
    load_before = os.getloadavg()
    t0 = time.perf_counter()
    with get_executor("process", n_jobs=opts.jobs, chunks_per_job=len(tasks)) as ex:
        runs = ex.map(run_one, tasks, names=[f"{n}/{c}/{s}" for n, c, s, _, _ in tasks])
    seconds = time.perf_counter() - t0
    load_after = os.getloadavg()
    table = summarise(runs)
    text = format_table(table, len(seeds))
    print(text)
    cpu = sum(r["cpu_seconds"] for r in runs)
    print(
        f"\n{len(tasks)} runs of SUMO {version} ({opts.backend}) in {seconds:.0f} s on {opts.jobs}"
        f" workers ({cpu:.0f} CPU s in the runs); load average (1, 5, 15 min) before"
        f" {load_before}, after {load_after}"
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
            "load_before": load_before,
            "load_after": load_after,
            "table": table,
            "runs": runs,
            "markdown": text,
        },
    )
    print(f"wrote {opts.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
