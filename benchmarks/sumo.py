"""SUMO backend benchmark: env overhead over raw libsumo, and average delay per controller.

Run from the repository root::

    PYTHONPATH=src python benchmarks/sumo.py            # full (several minutes)
    PYTHONPATH=src python benchmarks/sumo.py --quick    # short horizons, 2 seeds

Prints two tables and writes ``benchmarks/results/sumo.json`` (atomically).

Overhead (RESCO grid4x4): the same simulated hour three ways, lights switched
by the same fixed action sequence every ``delta_time`` seconds:

- ``sumo-only``: raw libsumo stepping, the signal states set directly (the
  simulator's cost for the same traffic);
- ``raw-control``: the same plus reading the lane counts the env reads;
- ``env``: :class:`mairl.envs.sumo.SumoTrafficEnv` (yellow, min green, codec, infos).

Delay: expert (decision lists), learner (IRL + H-learning), fixed-time (the
net's program) and max-pressure, on grid2x2, grid4x4 and cologne8.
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


def _timed(fn, repeats: int) -> float:
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return float(best)


def overhead(horizon: int, repeats: int, delta_time: int = 5) -> dict[str, float]:
    from mairl.envs.sumo import SumoTrafficEnv
    from mairl.envs.sumo.backend import import_backend, sumo_tool
    from mairl.envs.sumo.scenarios import resco

    sc = resco("grid4x4")
    env = SumoTrafficEnv(**{**sc.env_kwargs(), "horizon": horizon}, delta_time=delta_time)
    agents, lights = env.possible_agents, env.lights
    ls = import_backend("libsumo")
    args = [
        sumo_tool("sumo"),
        "-n",
        str(sc.net_file),
        "-r",
        ",".join(map(str, sc.route_files)),
        "--seed",
        "1",
        "--no-step-log",
        "true",
        "--no-warnings",
        "true",
        "--duration-log.disable",
        "true",
    ]
    steps = horizon // delta_time

    def plan(t: int, agent: str) -> int:
        return (t // 4) % lights[agent].n_phases

    def sumo_only() -> None:
        # the same signal plan as the env runs, set straight through libsumo
        ls.start(args)
        for t in range(steps):
            for a in agents:
                ls.trafficlight.setRedYellowGreenState(a, lights[a].green_states[plan(t, a)])
            for _ in range(delta_time):
                ls.simulationStep()
        ls.close()

    def raw_control() -> None:
        # ... and reading the lane counts the env reads at every decision
        ls.start(args)
        lanes = sorted({ln for lt in lights.values() for ln in (*lt.in_lanes, *lt.out_lanes)})
        for t in range(steps):
            for a in agents:
                ls.trafficlight.setRedYellowGreenState(a, lights[a].green_states[plan(t, a)])
            for _ in range(delta_time):
                ls.simulationStep()
            _ = [ls.lane.getLastStepVehicleNumber(ln) for ln in lanes]
            _ = [ls.lane.getLastStepHaltingNumber(ln) for ln in lanes]
        ls.close()

    def env_run() -> None:
        env.reset(seed=1)
        t = 0
        while env.agents:
            env.step({a: plan(t, a) for a in agents})
            t += 1
        env.close()

    out = {
        "sumo-only": _timed(sumo_only, repeats),
        "raw-control": _timed(raw_control, repeats),
        "env": _timed(env_run, repeats),
    }
    out["overhead_vs_sumo_only_pct"] = 100 * (out["env"] / out["sumo-only"] - 1)
    out["overhead_vs_raw_control_pct"] = 100 * (out["env"] / out["raw-control"] - 1)
    out["horizon_s"], out["decisions"] = float(horizon), float(steps)
    return out


def delays(
    name: str, *, horizon: int, seeds: list[int], demo_episodes: int, train_episodes: int
) -> dict:
    from mairl.envs.sumo import pipeline as pl
    from mairl.envs.sumo.scenarios import get_scenario

    sc = get_scenario(name, seed=0)
    t0 = time.perf_counter()
    demos = pl.demonstrate(sc, epsilon=0.3, episodes=demo_episodes, horizon=horizon, seed=100)
    rewards = pl.irl(demos)
    learner = pl.train(sc, rewards, episodes=train_episodes, demos=demos, horizon=horizon, seed=200)
    match = pl.policy_match(learner, rewards)
    table = pl.evaluate(
        sc,
        {
            "expert": "expert",
            "learner": learner,
            "fixed-time": "fixed-time",
            "max-pressure": "max-pressure",
        },
        seeds=seeds,
        horizon=horizon,
    )
    print(table.format(), flush=True)
    tuples = {a: len(s) for a, s in demos.states.items()}
    return {
        "rows": table.rows,
        "runs": table.runs,
        "policy_match": match,
        "tuples_per_light": tuples,
        "horizon_s": horizon,
        "seeds": seeds,
        "seconds": time.perf_counter() - t0,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short horizons, 2 seeds")
    opts = parser.parse_args(argv)
    quick = opts.quick
    results: dict = {"quick": quick}
    ov = overhead(horizon=600 if quick else 3600, repeats=1 if quick else 3)
    results["overhead_grid4x4"] = ov
    print(f"{'grid4x4, 1 simulated run':<28}{'seconds':>10}")
    for key in ("sumo-only", "raw-control", "env"):
        print(f"{key:<28}{ov[key]:>10.3f}")
    print(
        f"env overhead vs sumo-only: {ov['overhead_vs_sumo_only_pct']:.1f} %, "
        f"vs raw-control: {ov['overhead_vs_raw_control_pct']:.1f} %",
        flush=True,
    )
    seeds = [1, 2] if quick else [1, 2, 3, 4, 5]
    for name, horizon in (("grid2x2", 1800), ("grid4x4", 1800), ("cologne8", 1800)):
        h = 300 if quick else horizon
        results[name] = delays(
            name,
            horizon=h,
            seeds=seeds,
            demo_episodes=2 if quick else 8,
            train_episodes=1 if quick else 4,
        )
    out = Path(__file__).parent / "results" / "sumo.json"
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=out.parent, suffix=".json.tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(results, fh, indent=2, default=float)
    os.replace(tmp, out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
