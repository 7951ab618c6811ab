"""Speed of the traffic-grid simulator, with SUMO (libsumo) beside it when installed.

Run: ``PYTHONPATH=src python benchmarks/sim.py [--quick]``. Prints a table and writes
``benchmarks/results/sim.json`` (atomically). Measures intersection-steps per second
(signals x simulated steps / wall second) after a warm-up that loads the network:

- the core kernel on a 32 x 32 grid with the default (moderate) demand, one simulation
  and a batch of B simulations stepped serially and on threads;
- the PettingZoo ``ParallelEnv`` on the 2 x 2 grid, one environment, random actions
  (pre-drawn with NumPy), dictionaries built every step as a user would see them;
- SUMO via libsumo on ``netgenerate --grid`` networks of the same size and link length,
  random trips between fringe edges at the same total demand, its own fixed-time
  signal programs, 1 s steps (the pure simulation, no per-step control calls).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

import numpy as np

from mairl.envs.traffic import GridConfig, TrafficSim, parallel_env

RESULTS = Path(__file__).resolve().parent / "results" / "sim.json"


class _Timer:
    """Wall and process-CPU seconds of a block (CPU time is less hurt by other load)."""

    def __enter__(self) -> _Timer:
        self.wall, self.cpu = time.perf_counter(), time.process_time()
        return self

    def __exit__(self, *exc: object) -> None:
        self.wall = time.perf_counter() - self.wall
        self.cpu = time.process_time() - self.cpu


def _row(case: str, grid: str, signals: int, steps: int, timer: _Timer, vehicles: int,
         **extra: Any) -> dict[str, Any]:  # fmt: skip
    return {
        "case": case,
        "grid": grid,
        "steps": steps,
        "seconds": timer.wall,
        "cpu_seconds": timer.cpu,
        "intersection_steps_per_s": signals * steps / timer.wall,
        "intersection_steps_per_cpu_s": signals * steps / timer.cpu,
        "env_steps_per_s": steps / timer.wall,
        "vehicles_in_network": vehicles,
        **extra,
    }


def _rotation(t: int, shape: tuple[int, ...]) -> np.ndarray:
    return np.full(shape, (t // 15) % 4, np.int64)


def bench_core(rows: int, cols: int, *, batch: int, parallel: bool, steps: int) -> dict[str, Any]:
    sim = TrafficSim(GridConfig(rows=rows, cols=cols), batch_size=batch, seed=0,
                     parallel=parallel)  # fmt: skip
    shape = (batch, rows * cols)
    for t in range(300):  # compile and load the network
        sim.step(_rotation(t, shape))
    acts = [_rotation(t, shape) for t in range(300, 300 + steps)]
    with _Timer() as timer:
        for a in acts:
            sim.step(a)
    sim.close()
    case = f"core kernel, B={batch}" + (" threaded" if parallel else "")
    return _row(case, f"{rows}x{cols}", rows * cols, steps * batch, timer,
                sim.measures(0)["in_network"])  # fmt: skip


def bench_pettingzoo(steps: int) -> dict[str, Any]:
    env = parallel_env(2, 2, seed=0)
    env.reset(seed=0)
    agents = env.possible_agents
    draws = np.random.default_rng(0).integers(0, 4, size=(steps + 300, 4)).tolist()
    for k in range(300):
        env.step(dict(zip(agents, draws[k], strict=True)))
    in_network = 0
    with _Timer() as timer:
        for k in range(300, 300 + steps):
            _obs, _rew, _te, _tr, infos = env.step(dict(zip(agents, draws[k], strict=True)))
            if not env.agents:
                in_network = infos["S1"]["in_network"]
                env.reset()
    vehicles = in_network or env.sim.measures(0)["in_network"]
    return _row("PettingZoo ParallelEnv, random policy", "2x2", 4, steps, timer, vehicles)


def bench_sumo(rows: int, cols: int, *, steps: int, warmup: int) -> dict[str, Any]:
    row: dict[str, Any] = {"case": "SUMO (libsumo), fixed-time programs", "grid": f"{rows}x{cols}"}
    try:
        import libsumo
        import sumo
    except ImportError:
        return {**row, "note": "SUMO not installed: pip install eclipse-sumo libsumo"}
    home = Path(sumo.SUMO_HOME)
    cfg = GridConfig(rows=rows, cols=cols)
    total_rate = float(cfg.entry_rates().sum())
    with tempfile.TemporaryDirectory() as tmp:
        net, trips = Path(tmp) / "grid.net.xml", Path(tmp) / "trips.rou.xml"
        subprocess.run(
            [str(home / "bin" / "netgenerate"), "--grid", f"--grid.x-number={cols}",
             f"--grid.y-number={rows}", f"--grid.length={cfg.link_length}",
             f"--grid.attach-length={cfg.boundary_length}", "--default-junction-type",
             "traffic_light", f"--default.lanenumber={cfg.lanes}",
             f"--default.speed={cfg.speed}", "--no-turnarounds", "-o", str(net)],
            check=True, capture_output=True,
        )  # fmt: skip
        subprocess.run(
            [sys.executable, str(home / "tools" / "randomTrips.py"), "-n", str(net), "-o",
             str(trips), "--fringe-factor", "max", "--period", f"{1.0 / total_rate:.6f}",
             "--begin", "0", "--end", str(warmup + steps), "--seed", "1", "--validate",
             "--min-distance", "100", "--route-file", str(Path(tmp) / "routes.rou.xml")],
            check=True, capture_output=True, cwd=tmp,
        )  # fmt: skip
        libsumo.start(["sumo", "-n", str(net), "-r", str(trips), "--no-step-log", "true",
                       "--no-warnings", "true", "--step-length", "1"])  # fmt: skip
        try:
            for _ in range(warmup):
                libsumo.simulationStep()
            with _Timer() as timer:
                for _ in range(steps):
                    libsumo.simulationStep()
            in_network = libsumo.vehicle.getIDCount()
            n_tls = len(libsumo.trafficlight.getIDList())
        finally:
            libsumo.close()
    note = f"{n_tls} signals, demand {total_rate:.2f} veh/s"
    return _row(row["case"], row["grid"], n_tls, steps, timer, in_network, note=note)


def _safe(fn: Any, *args: Any, **kwargs: Any) -> dict[str, Any]:
    try:
        return fn(*args, **kwargs)
    except Exception as exc:  # a benchmark row, never a crash, when SUMO misbehaves
        return {"case": "SUMO (libsumo)", "grid": "-", "note": f"failed: {exc!r}"[:200]}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer steps (a smoke run)")
    args = parser.parse_args()
    scale = 0.1 if args.quick else 1.0
    big = max(20, int(600 * scale))
    load_before = os.getloadavg()
    rows = [
        bench_core(32, 32, batch=1, parallel=False, steps=big),
        bench_core(32, 32, batch=4, parallel=False, steps=big // 2),
        bench_core(32, 32, batch=4, parallel=True, steps=big // 2),
        bench_core(2, 2, batch=1, parallel=False, steps=int(100_000 * scale)),
        bench_pettingzoo(int(100_000 * scale)),
        _safe(bench_sumo, 32, 32, steps=max(10, int(200 * scale)), warmup=300),
        _safe(bench_sumo, 2, 2, steps=int(20_000 * scale), warmup=300),
    ]
    header = (f"{'case':40s} {'grid':6s} {'int.-steps/s':>13s} {'per CPU s':>13s} "
              f"{'env steps/s':>12s} {'veh.':>6s}")  # fmt: skip
    print(header)
    print("-" * len(header))
    for r in rows:
        if "intersection_steps_per_s" in r:
            print(f"{r['case']:40s} {r['grid']:6s} {r['intersection_steps_per_s']:13,.0f} "
                  f"{r['intersection_steps_per_cpu_s']:13,.0f} {r['env_steps_per_s']:12,.0f} "
                  f"{r['vehicles_in_network']:6d}")  # fmt: skip
        else:
            print(f"{r['case']:40s} {r['grid']:6s} {r.get('note', '')}")
    print(
        f"load average before / after: {load_before[0]:.1f} / {os.getloadavg()[0]:.1f} "
        f"on {os.cpu_count()} CPUs ('per CPU s' counts this process's CPU time, all threads)"
    )
    payload = {
        "machine": {
            "python": platform.python_version(),
            "cpus": os.cpu_count(),
            "platform": platform.platform(),
        },
        "load_average_before": load_before,
        "load_average_after": os.getloadavg(),
        "quick": args.quick,
        "rows": rows,
    }
    RESULTS.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=RESULTS.parent, suffix=".json.tmp")
    with os.fdopen(fd, "w") as fh:
        json.dump(payload, fh, indent=2)
    os.replace(tmp, RESULTS)
    print(f"wrote {RESULTS}")


if __name__ == "__main__":
    main()
