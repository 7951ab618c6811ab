"""Throughput of the average-reward learners (mairl.rl).

Run from a worktree:  PYTHONPATH=src python benchmarks/rl.py [--quick]

Prints a table and writes benchmarks/results/rl.json (atomically). Rates are the
best of three repeats after a warm-up (which triggers Numba compilation); the
machine is shared, so expect noise.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numba
import numpy as np

from mairl.mdp import random_mdp
from mairl.rl import (
    DifferentialQLearner,
    FactoredController,
    HLearner,
    RLearner,
    TabularEnv,
    run_compiled,
)

N, A = 81, 4


def best_rate(fn: Callable[[], int], repeats: int = 3) -> float:
    """Items per second of ``fn`` (which returns how many items it processed)."""
    fn()
    best = 0.0
    for _ in range(repeats):
        t0 = time.perf_counter()
        count = fn()
        best = max(best, count / (time.perf_counter() - t0))
    return best


def sampled_transitions(P: np.ndarray, R: np.ndarray, count: int, seed: int):
    """``count`` transitions under a uniform random policy (vectorised sampling)."""
    rng = np.random.default_rng(seed)
    cum = np.cumsum(P, axis=2)
    s = np.empty(count, np.int64)
    a = rng.integers(0, P.shape[0], count)
    u = rng.random(count)
    cur = 0
    for t in range(count):
        s[t] = cur
        cur = min(int(np.searchsorted(cum[a[t], cur], u[t], side="right")), P.shape[1] - 1)
    s2 = np.append(s[1:], cur)
    return s, a, R[s, a], s2


def bench_hlearning(n_updates: int, n_python: int) -> dict[str, float]:
    out: dict[str, float] = {}
    P, R = random_mdp(N, A, seed=0, branching=8)
    s, a, r, s2 = sampled_transitions(P, R, n_updates, seed=1)

    def batch() -> int:
        learner = HLearner(N, A, seed=0)
        learner.update_batch(s, a, r, s2)
        return n_updates

    out["h_batch_updates_per_s (branching 8)"] = best_rate(batch)

    rng = np.random.default_rng(2)
    s_w, a_w, s2_w = (
        rng.integers(0, N, n_updates),
        rng.integers(0, A, n_updates),
        rng.integers(0, N, n_updates),
    )

    def batch_worst() -> int:
        learner = HLearner(N, A, seed=0)
        learner.update_batch(s_w, a_w, rng.random(n_updates), s2_w)
        return n_updates

    out["h_batch_updates_per_s (uniform next state: 81 successors)"] = best_rate(batch_worst)

    for selection in ("greedy", "boltzmann"):

        def compiled(selection: str = selection) -> int:
            learner = HLearner(N, A, seed=0, selection=selection, temperature=0.5)
            env = TabularEnv(P, R, seed=1)
            env.reset()
            run_compiled(learner, env, n_updates)
            return n_updates

        out[f"h_compiled_act_sim_learn_per_s ({selection})"] = best_rate(compiled)

    def python_update() -> int:
        learner = HLearner(N, A, seed=0)
        for i in range(n_python):
            learner.update(int(s[i]), int(a[i]), float(r[i]), int(s2[i]))
        return n_python

    out["h_python_update_per_s"] = best_rate(python_update)

    def python_loop() -> int:
        learner = HLearner(N, A, seed=0)
        env = TabularEnv(P, R, seed=1)
        st, _ = env.reset()
        for _ in range(n_python):
            act = learner.act(st)
            nxt, rew, *_ = env.step(act)
            learner.update(st, act, rew, nxt)
            st = nxt
        return n_python

    out["h_python_act_step_update_per_s"] = best_rate(python_loop)
    for cls in (RLearner, DifferentialQLearner):

        def model_free(cls: type = cls) -> int:
            learner = cls(N, A, seed=0)
            for i in range(n_python):
                learner.update(int(s[i]), int(a[i]), float(r[i]), int(s2[i]))
            return n_python

        out[f"{cls.__name__}_python_update_per_s"] = best_rate(model_free)
    return out


def bench_factored(n_agents: int, n_joint: int, n_python: int) -> dict[str, float]:
    out: dict[str, float] = {}
    mdps = [random_mdp(N, A, seed=g, branching=8) for g in range(n_agents)]
    cols = [sampled_transitions(P, R, n_joint, seed=g) for g, (P, R) in enumerate(mdps)]
    s, a, r, s2 = (np.stack([c[k] for c in cols], axis=1) for k in range(4))
    names = [f"S{i + 1}" for i in range(n_agents)]

    def batch() -> int:
        ctrl = FactoredController(names, seed=0)
        ctrl.update_batch(s, a, r, s2)
        return n_joint

    out[f"factored_{n_agents}_batch_joint_updates_per_s"] = best_rate(batch)

    def fused() -> int:
        ctrl = FactoredController(names, seed=0)
        for t in range(n_python):
            ctrl.step_array(s[t], a[t], r[t], s2[t])
        return n_python

    out[f"factored_{n_agents}_step_array_joint_steps_per_s (update + act)"] = best_rate(fused)

    def checked() -> int:
        ctrl = FactoredController(names, seed=0)
        for t in range(n_python):
            ctrl.update_array(s[t], a[t], r[t], s2[t])
            ctrl.act_array(s2[t])
        return n_python

    out[f"factored_{n_agents}_checked_update_act_arrays_per_s"] = best_rate(checked)

    obs = [dict(zip(names, row.tolist(), strict=True)) for row in s[:n_python]]
    nxt = [dict(zip(names, row.tolist(), strict=True)) for row in s2[:n_python]]
    rew = [dict(zip(names, row.tolist(), strict=True)) for row in r[:n_python]]

    def dicts() -> int:
        ctrl = FactoredController(names, seed=0)
        for t in range(n_python):
            acts = ctrl.act(obs[t], {})
            ctrl.observe(obs[t], acts, rew[t], nxt[t])
        return n_python

    out[f"factored_{n_agents}_controller_dict_act_observe_per_s"] = best_rate(dicts)
    return out


def write_json(path: Path, payload: dict) -> None:
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=".rl.", suffix=".json")
    with os.fdopen(fd, "w") as fh:
        json.dump(payload, fh, indent=2)
    os.replace(tmp, path)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--quick", action="store_true", help="smaller workloads")
    args = parser.parse_args()
    scale = 10 if args.quick else 1
    results = bench_hlearning(2_000_000 // scale, 50_000 // scale)
    results.update(bench_factored(16, 400_000 // scale, 40_000 // scale))
    width = max(len(k) for k in results)
    print(f"{'measure (81 states, 4 actions)':<{width}}  rate")
    for key, value in results.items():
        print(f"{key:<{width}}  {value:>12,.0f}")
    payload = {
        "benchmark": "rl",
        "machine": {
            "python": platform.python_version(),
            "numpy": np.__version__,
            "numba": numba.__version__,
            "cpus": os.cpu_count(),
            "platform": platform.platform(),
        },
        "quick": args.quick,
        "rates_per_second": results,
    }
    write_json(Path(__file__).parent / "results" / "rl.json", payload)


if __name__ == "__main__":
    main()
