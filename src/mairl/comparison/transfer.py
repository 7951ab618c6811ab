"""The transfer task: learn a reward under one dynamics, act under changed dynamics.

A reward is worth learning when it says *what* the expert wants rather than *how* it
moved: planned under new dynamics it should still lead to the goal, which a copied policy
cannot. Each run (deterministic given its seed) draws a windy grid world:

- ``size`` in 5..8; 1-3 goal cells with rewards uniform on ``[0.3, 1]`` and, half of the
  time, one cell with a reward uniform on ``[-1, -0.3]``; 0 elsewhere;
- training wind ``w1`` and test wind ``w2``, each uniform on ``[0.1, 0.4]``, and a
  random non-identity relabelling ``perm`` of the four moves: the test MDP's action ``a``
  is the training MDP's move ``perm[a]`` (under wind ``w2``);
- 1,500-5,000 tuples (trajectories of 50 steps from uniform random starts) of the expert
  (the training MDP's average-reward optimal policy) taking a uniformly random action
  20 % of the time. The methods see only these tuples: the model is estimated from all of
  them, the demonstrated policy is the most frequent action per state.

Score: the gain gap under the *test* dynamics of the policy planned there for the learned
reward (for behaviour cloning: its own policy, in the training labels), divided by the
span of the true reward; a run succeeds when it is at most ``0.05``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from mairl.comparison.demos import DemoData, Tuples, trajectories
from mairl.comparison.mdps import grid_transitions
from mairl.mdp import estimate_transitions, expert_policy, policy_iteration

SUCCESS_GAP = 0.05


@dataclass(frozen=True)
class TransferTask:
    """One run: ``P_train``/``P_test`` ``(4, N, N)``, the true ``reward`` ``(N,)``, the
    training ``expert`` ``(N,)``, the observed ``tuples`` and the draw's parameters."""

    P_train: np.ndarray
    P_test: np.ndarray
    reward: np.ndarray
    expert: np.ndarray
    tuples: Tuples
    size: int
    wind_train: float
    wind_test: float
    relabel: np.ndarray

    @property
    def n_states(self) -> int:
        return self.size * self.size


def transfer_task(seed: int, *, explore: float = 0.2) -> TransferTask:
    """Draw the transfer run ``seed`` (see the module docstring)."""
    rng = np.random.default_rng(10_000 + int(seed))
    size = int(rng.integers(5, 9))
    n = size * size
    reward = np.zeros(n)
    k = int(rng.integers(1, 4))
    cells = rng.choice(n, size=k + 1, replace=False)
    reward[cells[:k]] = rng.uniform(0.3, 1.0, size=k)
    if rng.random() < 0.5:
        reward[cells[k]] = -rng.uniform(0.3, 1.0)
    w1, w2 = (float(w) for w in rng.uniform(0.1, 0.4, size=2))
    perm = rng.permutation(4)
    while np.all(perm == np.arange(4)):
        perm = rng.permutation(4)
    p_train = np.asarray(grid_transitions(size, wind=w1, sparse=False))
    p_test = np.asarray(grid_transitions(size, wind=w2, sparse=False))[perm]
    expert = policy_iteration(p_train, reward).policy
    n_tuples = int(rng.integers(1500, 5001))
    tuples = trajectories(p_train, expert, n_tuples, explore=explore, seed=rng)
    return TransferTask(p_train, p_test, reward, expert, tuples, size, w1, w2, perm)


def task_demo_data(task: TransferTask) -> DemoData:
    """The methods' inputs: every tuple counts as a demonstration (the 20 % random actions
    are not flagged), and the model is estimated from all of them."""
    s, a, s2 = task.tuples.as_tuple()
    n = task.n_states
    model = estimate_transitions(s, a, s2, n_states=n, n_actions=4)
    policy = expert_policy(s, a, n_states=n, n_actions=4)
    empty = np.zeros(0, dtype=np.int64)
    return DemoData(task.tuples, Tuples(empty, empty, empty), model, policy)


def run_transfer(
    methods: tuple[str, ...],
    runs: int,
    learn: Callable[[str, DemoData], tuple[np.ndarray | None, np.ndarray | None, float]],
) -> list[dict]:
    """Every method on ``runs`` transfer runs (seeds ``0 .. runs - 1``); one record per
    (run, method). ``learn(method, data)`` returns ``(reward or None, own policy or None,
    seconds)`` as the benchmark runner's learners do. A ``SolverError`` is a failed run
    (NaN gap, counted as no success)."""
    from mairl.errors import SolverError
    from mairl.evaluation.metrics import gain_gap
    from mairl.mdp.planning import plan_policy

    rows = []
    for run in range(runs):
        task = transfer_task(run)
        data = task_demo_data(task)
        span = float(np.ptp(task.reward))
        base = {"run": run, "size": task.size, "tuples": len(task.tuples),
                "wind_train": task.wind_train, "wind_test": task.wind_test}  # fmt: skip
        for method in methods:
            try:
                reward, policy, seconds = learn(method, data)
            except SolverError as exc:
                failed = {"gap": float("nan"), "success": False, "seconds": float("nan")}
                rows.append({**base, "method": method, **failed, "failed": True,
                             "status": exc.status})  # fmt: skip
                continue
            if policy is None:
                policy = plan_policy(task.P_test, reward)[0]  # labels changed: no preference
            gap = gain_gap(task.P_test, task.reward, policy) / span
            rows.append({**base, "method": method, "gap": float(gap),
                         "success": bool(gap <= SUCCESS_GAP), "seconds": float(seconds),
                         "failed": False, "status": "ok"})  # fmt: skip
    return rows


def summarise_transfer(rows: list[dict]) -> list[dict]:
    """Per method: runs, successes (gap <= 0.05), success rate, mean and max gap, median time."""
    out = []
    for method in dict.fromkeys(r["method"] for r in rows):
        group = [r for r in rows if r["method"] == method]
        gaps = np.array([r["gap"] for r in group], dtype=float)
        ok = gaps[~np.isnan(gaps)]
        times = np.array([r["seconds"] for r in group if not r["failed"]], dtype=float)
        out.append(
            {
                "method": method,
                "runs": len(group),
                "successes": int(sum(r["success"] for r in group)),
                "success_rate": float(np.mean([r["success"] for r in group])),
                "mean_gap": float(ok.mean()) if ok.size else float("nan"),
                "max_gap": float(ok.max()) if ok.size else float("nan"),
                "median_seconds": float(np.median(times)) if times.size else float("nan"),
                "failures": int(sum(r["failed"] for r in group)),
            }
        )
    return out
