"""SUMO backend benchmark: env overhead over raw libsumo, and average delay per controller.

Run from the repository root::

    PYTHONPATH=src python benchmarks/sumo_bench.py            # full (several minutes)
    PYTHONPATH=src python benchmarks/sumo_bench.py --quick    # short horizons, 2 seeds

Prints two tables and writes ``benchmarks/results/sumo.json`` (atomically).

Overhead (RESCO grid4x4): the same simulated hour three ways, the env's agents
asking for a fixed phase sequence every ``delta_time`` seconds:

- ``sumo-only``: raw libsumo stepping that replays, second by second, exactly the
  signal states the env set (same seed, so the same traffic): the simulator's cost;
- ``raw-control``: the same plus reading the lane counts the env reads;
- ``env``: :class:`mairl.envs.sumo.SumoTrafficEnv` (yellow, min green, codec, infos).

Delay: the SUMO reproduction (:mod:`mairl.experiments.reproduce` on SUMO: expert decision
lists, the IRL learner acting by Boltzmann and greedily, H-learning on the true reward,
fixed-time, actuated, max-pressure) on grid2x2, grid4x4 and cologne8, 1800 s horizons.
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


class _Recorder:
    """Stands in for the env's simulation handle and logs every signal state it sets,
    with the simulated second, so that raw loops can replay exactly the same control."""

    def __init__(self, sim):
        self._sim, self.second, self.sets = sim, 0, []
        self.trafficlight = self

    def __getattr__(self, name):
        return getattr(self._sim, name)

    def setRedYellowGreenState(self, tl, state):
        self.sets.append((self.second, tl, state))
        self._sim.trafficlight.setRedYellowGreenState(tl, state)

    def getRedYellowGreenState(self, tl):
        return self._sim.trafficlight.getRedYellowGreenState(tl)

    def simulationStep(self, *args):
        self.second += 1
        return self._sim.simulationStep(*args)


def overhead(horizon: int, repeats: int, delta_time: int = 5) -> dict[str, float]:
    from mairl.envs.sumo import SumoTrafficEnv
    from mairl.envs.sumo.backend import import_backend, sumo_tool
    from mairl.envs.sumo.scenarios import resco

    sc = resco("grid4x4")
    env = SumoTrafficEnv(**{**sc.env_kwargs(), "horizon": horizon}, delta_time=delta_time)
    agents, lights = env.possible_agents, env.lights
    ls = import_backend("libsumo")
    steps = horizon // delta_time
    arrived: dict[str, int] = {}

    def plan(t: int, agent: str) -> int:
        return (t // 4) % lights[agent].n_phases

    def env_run(record: bool = False) -> list:
        env.reset(seed=1)
        if record:
            env._sim = _Recorder(env._sim)
        t = 0
        while env.agents:
            env.step({a: plan(t, a) for a in agents})
            t += 1
        sets = env._sim.sets if record else []
        arrived["env"] = env._exited
        env.close()
        return sets

    # The exact per-second signal states the env set (yellows and min green included).
    schedule: dict[int, list] = {}
    for second, tl, state in env_run(record=True):
        schedule.setdefault(second, []).append((tl, state))
    args = [sumo_tool("sumo"), *env._sumo_args(env.sumo_seed)]

    def replay(read_lanes: bool) -> None:
        ls.start(args)
        done = 0
        lanes = env._lanes
        n_in = env._n_in
        for second in range(horizon):
            for tl, state in schedule.get(second, ()):
                ls.trafficlight.setRedYellowGreenState(tl, state)
            ls.simulationStep()
            done += ls.simulation.getArrivedNumber()
            if read_lanes and (second + 1) % delta_time == 0:
                _ = [ls.lane.getLastStepVehicleNumber(x) for x in lanes]
                _ = [ls.lane.getLastStepHaltingNumber(x) for x in lanes[:n_in]]
        arrived["replay"] = done
        ls.close()

    # Time inside SUMO's step during the env run: with other jobs sharing the cores,
    # the split of one run is steadier than comparing separate runs.
    in_sumo = [0.0]
    step = ls.simulationStep

    def timed_step(*a):
        t0 = time.perf_counter()
        step(*a)
        in_sumo[0] += time.perf_counter() - t0

    splits = []
    for _ in range(repeats):
        in_sumo[0] = 0.0
        ls.simulationStep = timed_step
        try:
            total = _timed(env_run, 1)
        finally:
            ls.simulationStep = step
        splits.append((total - in_sumo[0]) / in_sumo[0])
    out = {
        "sumo-only": _timed(lambda: replay(False), repeats),
        "raw-control": _timed(lambda: replay(True), repeats),
        "env": _timed(env_run, repeats),
        "env_python_over_sumo_step_pct": 100 * float(min(splits)),
    }
    out["overhead_vs_sumo_only_pct"] = 100 * (out["env"] / out["sumo-only"] - 1)
    out["overhead_vs_raw_control_pct"] = 100 * (out["env"] / out["raw-control"] - 1)
    out["horizon_s"], out["decisions"] = float(horizon), float(steps)
    # The replays must have simulated the same traffic as the env.
    out["same_traffic"] = float(arrived["env"] == arrived["replay"])
    out["arrived"] = float(arrived["env"])
    return out


def delays(name: str, *, quick: bool, horizon: int, seeds: int, executor: str) -> dict:
    """The SUMO reproduction (``mairl reproduce --simulator sumo``) on one scenario."""
    from mairl.evaluation.compare import format_comparison
    from mairl.experiments.reproduce import ReproduceConfig, run

    cfg = ReproduceConfig.preset(quick=quick, simulator="sumo", scenario=name, seeds=seeds,
                                 executor=executor, demo_seconds=horizon or None,
                                 eval_seconds=horizon or None,
                                 pretrain_seconds=horizon or None)  # fmt: skip
    t0 = time.perf_counter()
    results = run(cfg)
    print(format_comparison(results["fig4"]), flush=True)
    return {
        "fig4": {k: v for k, v in results["fig4"].items() if k != "controllers"}
        | {
            "controllers": {
                n: {k: v for k, v in c.items() if not k.startswith("series")}
                for n, c in results["fig4"]["controllers"].items()
            }
        },
        "comparisons": results["comparisons"],
        "fig3": results["fig3"],
        "config": results["config"],
        "seconds": time.perf_counter() - t0,
        "executor": executor,
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="short horizons, 2 seeds")
    parser.add_argument("--parts", default="overhead,delay", help="overhead and/or delay")
    parser.add_argument("--executor", default="serial", help="serial, process or ray (seeds)")
    opts = parser.parse_args(argv)
    quick, parts = opts.quick, set(opts.parts.split(","))
    out = Path(__file__).parent / "results" / "sumo.json"
    results: dict = (
        json.loads(out.read_text()) if out.is_file() and parts != {"overhead", "delay"} else {}
    )
    results["quick"] = quick
    if "overhead" in parts:
        ov = overhead(horizon=600 if quick else 3600, repeats=1 if quick else 3)
        results["overhead_grid4x4"] = ov
        print(f"{'grid4x4, 1 simulated run':<28}{'seconds':>10}")
        for key in ("sumo-only", "raw-control", "env"):
            print(f"{key:<28}{ov[key]:>10.3f}")
        print(
            f"env overhead vs sumo-only: {ov['overhead_vs_sumo_only_pct']:.1f} %, "
            f"vs raw-control: {ov['overhead_vs_raw_control_pct']:.1f} %; within one env run, "
            f"time outside SUMO's step / inside: {ov['env_python_over_sumo_step_pct']:.1f} %",
            flush=True,
        )
    scenarios = (("grid2x2", 1800), ("grid4x4", 1800), ("cologne8", 1800))
    for name, horizon in scenarios if "delay" in parts else ():
        results[name] = delays(name, quick=quick, horizon=300 if quick else horizon,
                               seeds=2 if quick else 5, executor=opts.executor)  # fmt: skip
    out.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=out.parent, suffix=".json.tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(results, fh, indent=2, default=float)
    os.replace(tmp, out)
    print(f"wrote {out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
