"""Transfer benchmark: learn a reward under one dynamics, plan under changed dynamics.

Each run is a windy grid world (5 x 5 to 8 x 8) with a known state reward (one or two goal
cells worth 0.5-1, one hazard worth -0.5), a wind of 0.05-0.25, and an expert that acts
average-reward optimally, or uniformly at random with probability 0.2. Every method sees
1,500-5,000 of the expert's tuples (trajectories of 50 steps) and the model estimated from
them. The learned reward is then planned (policy iteration) under *changed* dynamics: a
stronger wind (0.3-0.5) and the four actions relabelled by a random permutation. The score
is the gain gap there, over the span of the true reward; behaviour cloning keeps its policy
(action labels and all), which is what a policy without a reward can do.

    PYTHONPATH=src python benchmarks/irl_transfer.py [--runs 20]

Prints a table (share of runs within 0.05 of optimal, mean and worst gap, median time) and
writes ``benchmarks/results/irl_transfer.json`` atomically.
"""

from __future__ import annotations

import os

# Single-threaded BLAS (as in irl_bench.py): threaded BLAS oversubscribes a shared machine.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import time  # noqa: E402

import numpy as np  # noqa: E402

from mairl.comparison.baselines import behaviour_cloning, maxent_irl  # noqa: E402
from mairl.comparison.demos import trajectories  # noqa: E402
from mairl.comparison.mdps import gridworld  # noqa: E402
from mairl.comparison.runner import write_json  # noqa: E402
from mairl.errors import SolverError  # noqa: E402
from mairl.irl import solve, solve_from_tuples, solve_maxent  # noqa: E402
from mairl.mdp import estimate_transitions, expert_policy, gain_of, policy_iteration  # noqa: E402

RESULTS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "results")
METHODS = ("avg_lp", "avg_lp_free", "avg_lp_cv", "maxent_disc", "avg_maxent", "bc")
WITHIN = 0.05


def make_run(k: int) -> dict:
    """Run ``k``: the learning and planning MDPs, the true reward and the expert's tuples."""
    rng = np.random.default_rng(1000 + k)
    size = int(rng.integers(5, 9))
    n = size * size
    cells = rng.choice(n, size=3, replace=False)
    goals = {int(cells[0]): float(rng.uniform(0.5, 1.0)), int(cells[2]): -0.5}
    if rng.random() < 0.5:
        goals[int(cells[1])] = float(rng.uniform(0.5, 1.0))
    learn = gridworld(size, wind=float(rng.uniform(0.05, 0.25)), goals=goals, sparse=False)
    other = gridworld(size, wind=float(rng.uniform(0.3, 0.5)), goals=goals, sparse=False)
    relabel = rng.permutation(4)
    plan_P = other.P[relabel]  # action a now does what action relabel[a] did
    expert = policy_iteration(learn.P, learn.reward).policy
    n_tuples = int(rng.integers(1500, 5001))
    tuples = trajectories(learn.P, expert, n_tuples, explore=0.2, seed=rng)
    return {
        "k": k,
        "size": size,
        "learn_wind": learn.metadata["wind"],
        "plan_wind": other.metadata["wind"],
        "n_tuples": n_tuples,
        "reward": learn.reward,
        "plan_P": plan_P,
        "tuples": tuples,
    }


def learn(method: str, run: dict) -> tuple[np.ndarray | None, np.ndarray | None, float]:
    """``(learned reward or None, own policy or None, seconds)`` from the run's tuples."""
    s, a, s2 = run["tuples"].as_tuple()
    n = run["size"] ** 2
    start = time.perf_counter()
    reward = policy = None
    if method in ("avg_lp", "avg_lp_free", "maxent_disc", "avg_maxent"):
        P = estimate_transitions(s, a, s2, n_states=n, n_actions=4).P
    if method == "avg_lp":  # solve's defaults
        reward = solve(P, expert_policy(s, a, n_states=n, n_actions=4)).theta
    elif method == "avg_lp_free":  # the family's free-margin member: no sign constraint
        pi = expert_policy(s, a, n_states=n, n_actions=4)
        reward = solve(P, pi, slack_penalty=0.0, lam=0.1).theta
    elif method == "avg_lp_cv":  # settings chosen by cross-validation (solve_from_tuples)
        reward = solve_from_tuples(s, a, s2, n_states=n, n_actions=4)[0].theta
    elif method == "maxent_disc":
        reward = maxent_irl(P, s, a, gamma=0.95, l2=1e-3).reward
    elif method == "avg_maxent":  # solve_maxent's defaults
        reward = solve_maxent(P, s, a).theta
    else:
        policy = behaviour_cloning(s, a, n_states=n, n_actions=4)
    return reward, policy, time.perf_counter() - start


def score(run: dict, reward: np.ndarray | None, policy: np.ndarray | None) -> float:
    """Gain gap under the planning dynamics, over the true reward's span."""
    P, true = run["plan_P"], run["reward"]
    if policy is None:
        policy = policy_iteration(P, reward).policy
    best = policy_iteration(P, true).gain
    return float((best - gain_of(P, policy, true)) / np.ptp(true))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=20)
    args = parser.parse_args()
    rows = []
    for k in range(args.runs):
        run = make_run(k)
        for method in METHODS:
            try:
                reward, policy, seconds = learn(method, run)
                gap, status = score(run, reward, policy), "ok"
            except SolverError as exc:
                gap, seconds, status = float("nan"), float("nan"), exc.status
            rows.append(
                {
                    **{key: run[key] for key in ("k", "size", "learn_wind", "plan_wind")},
                    "n_tuples": run["n_tuples"],
                    "method": method,
                    "gap": gap,
                    "seconds": seconds,
                    "status": status,
                }
            )
    summary = []
    print(f"| method | runs within {WITHIN} | mean gap | worst gap | median time (ms) |")
    print("|---|---:|---:|---:|---:|")
    for method in METHODS:
        gaps = np.array([r["gap"] for r in rows if r["method"] == method])
        secs = np.array([r["seconds"] for r in rows if r["method"] == method])
        ok = int(np.sum(gaps <= WITHIN))  # NaN (a failure) counts as not within
        entry = {
            "method": method,
            "runs": int(gaps.size),
            "within": ok,
            "mean_gap": float(np.nanmean(gaps)),
            "worst_gap": float(np.nanmax(gaps)),
            "median_ms": float(1e3 * np.nanmedian(secs)),
        }
        summary.append(entry)
        print(
            f"| {method} | {ok} of {gaps.size} | {entry['mean_gap']:.3f} | "
            f"{entry['worst_gap']:.3f} | {entry['median_ms']:.0f} |"
        )
    write_json(
        {"within": WITHIN, "rows": rows, "summary": summary},
        os.path.join(RESULTS, "irl_transfer.json"),
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
