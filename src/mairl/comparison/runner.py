"""The IRL benchmark: every method on every benchmark MDP at several numbers of
demonstrations and seeds (``mairl bench irl``).

For one cell (MDP, seed, number of demonstrations) the expert is the exact
average-reward optimal policy of the true reward (policy iteration). We sample
``n`` expert tuples (trajectories of 50 steps) and ``n`` uniformly random-action
tuples; every method sees the model estimated from all of them and the
expert's demonstrated policy (``-1`` where unvisited) or its ``(s, a)`` pairs:

- ``avg_lp_paper``: :func:`mairl.irl.solve` with the paper's program (eq. 18, L1, ``lam``,
  ``eps``);
- ``avg_lp``: the recommended average-reward IRL, :func:`mairl.irl.solve_from_tuples`
  (settings chosen from the tuples by cross-validation, then eq. 18's family member);
- ``disc_lp``: Ng & Russell's LP, the paper's program with ``eps = 1 - gamma``;
- ``maxent``: maximum causal entropy IRL on state rewards (discount ``gamma``);
- ``bc``: behaviour cloning (unseen states: the most common action);
- ``avg_maxent``: average-reward maximum-entropy IRL, :func:`mairl.irl.solve_maxent`'s defaults.

Measured on the true MDP: the policy match with the expert on the visited
states, the gain gap ``rho* - rho(pi_hat)`` of the policy optimal for the
learned reward (planned on the true MDP, ties to the demonstrated action; for
``bc``, its own policy), the reward correlation with the true reward (NaN for
``bc`` or a constant reward) and the method's time. The transfer task
(:mod:`mairl.comparison.transfer`) plans the learned rewards under changed
dynamics instead.
A solver failure (``SolverError``) is recorded as a failed run (NaN metrics),
counted in the table's last column and left out of the means.
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field

import numpy as np

from mairl.comparison.baselines import behaviour_cloning, discounted_lp_irl, maxent_irl
from mairl.comparison.demos import DemoData, make_demo_data
from mairl.comparison.mdps import BenchmarkMDP, garnet, gridworld, objectworld
from mairl.comparison.multiagent import multiagent_gridworld, planted_goal_agents
from mairl.comparison.targets import format_targets
from mairl.comparison.transfer import run_transfer, summarise_transfer
from mairl.errors import SolverError, ValidationError

METHODS = ("avg_lp_paper", "avg_lp", "disc_lp", "maxent", "bc", "avg_maxent")

MDP_FACTORIES: dict[str, Callable[[int], BenchmarkMDP]] = {
    "gridworld5": lambda seed: gridworld(5, wind=0.3),
    "gridworld10": lambda seed: gridworld(10, wind=0.3),
    "gridworld20": lambda seed: gridworld(20, wind=0.3),
    "objectworld10": lambda seed: objectworld(10, seed=seed),
    "garnet50": lambda seed: garnet(50, 4, branching=3, seed=seed),
    "garnet20": lambda seed: garnet(20, 3, branching=3, seed=seed),
    "attention2x4": lambda seed: multiagent_gridworld(2, 4, seed=seed),
    "attention2x3": lambda seed: multiagent_gridworld(2, 3, seed=seed),
}


@dataclass(frozen=True)
class BenchConfig:
    """What to run. ``lam`` is used by both LPs; ``gamma`` by ``disc_lp`` and ``maxent``."""

    mdps: tuple[str, ...]
    demos: tuple[int, ...]
    seeds: int = 3
    methods: tuple[str, ...] = METHODS
    lam: float = 0.1
    eps: float = 0.01
    gamma: float = 0.9
    maxent_l2: float = 1e-3
    weight_seeds: int = 5
    weight_grid: int = 4
    weight_goals: tuple[int, ...] = (1, 2)
    weight_demos: int = 20_000
    transfer_runs: int = 20
    cv_folds: int = 5
    extra: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name in self.mdps:
            if name not in MDP_FACTORIES:
                raise ValidationError(f"unknown MDP {name!r}; known: {', '.join(MDP_FACTORIES)}")
        for m in self.methods:
            if m not in METHODS:
                raise ValidationError(f"unknown method {m!r}; known: {', '.join(METHODS)}")
        if self.seeds < 1 or any(n < 1 for n in self.demos) or not self.demos:
            raise ValidationError(
                f"need seeds >= 1 and demos >= 1; got seeds={self.seeds}, demos={self.demos}"
            )


def quick_config(seeds: int = 2) -> BenchConfig:
    """A run of a few seconds: small MDPs, two demonstration counts."""
    return BenchConfig(
        mdps=("gridworld5", "garnet20", "attention2x3"),
        demos=(200, 2000),
        seeds=seeds,
        weight_seeds=2,
        weight_grid=3,
        weight_goals=(1,),
        weight_demos=5000,
        transfer_runs=4,
    )


def full_config(seeds: int = 5) -> BenchConfig:
    """The run reported in the notes."""
    return BenchConfig(
        mdps=(
            "gridworld5",
            "gridworld10",
            "gridworld20",
            "objectworld10",
            "garnet50",
            "attention2x4",
        ),
        demos=(100, 300, 1000, 3000, 10000),
        seeds=seeds,
    )


def _learn(
    method: str, data: DemoData, cfg: BenchConfig
) -> tuple[np.ndarray | None, np.ndarray | None, float]:
    """``(learned reward or None, own policy or None, seconds)``."""
    from mairl.irl import solve, solve_from_tuples

    P, pi = data.model.P, data.policy
    n_actions, n = len(P), P[0].shape[0]
    start = time.perf_counter()
    if method == "avg_lp_paper":
        reward, policy = solve(P, pi, regularizer="l1", lam=cfg.lam, eps=cfg.eps).theta, None
    elif method == "avg_lp":
        both = data.expert.concat(data.explore)
        flags = np.r_[np.ones(len(data.expert), bool), np.zeros(len(data.explore), bool)]
        res, _ = solve_from_tuples(
            *both.as_tuple(), flags, n_states=n, n_actions=n_actions, folds=cfg.cv_folds
        )
        reward, policy = res.theta, None
    elif method == "disc_lp":
        reward, policy = discounted_lp_irl(P, pi, gamma=cfg.gamma, lam=cfg.lam).reward, None
    elif method == "maxent":
        res = maxent_irl(
            P, data.expert.states, data.expert.actions, gamma=cfg.gamma, l2=cfg.maxent_l2
        )
        reward, policy = res.reward, None
    elif method == "avg_maxent":
        from mairl.irl import solve_maxent

        reward = solve_maxent(P, data.expert.states, data.expert.actions).theta
        policy = None
    else:
        reward = None
        policy = behaviour_cloning(
            data.expert.states, data.expert.actions, n_states=n, n_actions=n_actions
        )
    return reward, policy, time.perf_counter() - start


def planned_policy(P: object, reward: np.ndarray, prefer: np.ndarray | None) -> np.ndarray:
    """The policy a learned reward stands for: optimal under ``P``, ties to ``prefer``
    (the demonstrated action; ``None`` or ``-1``: lowest action), the same rule for every
    method."""
    from mairl.mdp.planning import plan_policy

    return plan_policy(P, reward, prefer=prefer)[0]


def run_cell(
    mdp: BenchmarkMDP, expert: np.ndarray, n_demos: int, seed: int, cfg: BenchConfig
) -> list[dict]:
    """All methods on one sampled demonstration set; one record per method."""
    from mairl.evaluation.metrics import gain_gap, policy_match, reward_correlation

    data = make_demo_data(mdp.P, expert, n_demos, seed=seed)
    visited = data.policy >= 0
    rows = []
    nan = float("nan")
    for method in cfg.methods:
        base = {
            "mdp": mdp.name,
            "method": method,
            "n_demos": int(n_demos),
            "seed": int(seed),
            "coverage": float(visited.mean()),
        }
        try:
            reward, policy, seconds = _learn(method, data, cfg)
        except SolverError as exc:
            # Reported, not hidden: the cell counts as a failure of the method.
            rows.append(
                {
                    **base,
                    "policy_match": nan,
                    "gain_gap": nan,
                    "reward_corr": nan,
                    "seconds": nan,
                    "failed": True,
                    "status": exc.status,
                }
            )
            continue
        if policy is None:
            policy = planned_policy(mdp.P, reward, data.policy)
            corr = reward_correlation(reward, mdp.reward)
        else:
            corr = float("nan")
        rows.append(
            {
                **base,
                "policy_match": policy_match(policy, expert, mask=visited),
                "gain_gap": gain_gap(mdp.P, mdp.reward, policy),
                "reward_corr": corr,
                "seconds": seconds,
                "failed": False,
                "status": "ok",
            }
        )
    return rows


def _stats(values: Sequence[float]) -> tuple[float, float]:
    arr = np.array([v for v in values if not math.isnan(v)])
    if arr.size == 0:
        return float("nan"), float("nan")
    return float(arr.mean()), float(arr.std(ddof=1)) if arr.size > 1 else 0.0


def summarise(rows: list[dict]) -> list[dict]:
    """Mean and sample standard deviation over seeds per (mdp, method, n_demos)."""
    keys = sorted(
        {(r["mdp"], r["method"], r["n_demos"]) for r in rows},
        key=lambda k: (k[0], k[2], METHODS.index(k[1])),
    )
    out = []
    for mdp, method, n in keys:
        group = [r for r in rows if (r["mdp"], r["method"], r["n_demos"]) == (mdp, method, n)]
        entry = {
            "mdp": mdp,
            "method": method,
            "n_demos": n,
            "runs": len(group),
            "failures": sum(bool(r.get("failed")) for r in group),
        }
        for metric in ("coverage", "policy_match", "gain_gap", "reward_corr", "seconds"):
            entry[metric], entry[metric + "_std"] = _stats([r[metric] for r in group])
        out.append(entry)
    return out


def run_weights(cfg: BenchConfig) -> list[dict]:
    """Weight recovery on planted problems, from the exact model and policy and
    from demonstrations (estimated model, demonstrated policy)."""
    from mairl.comparison.weights import recover_weights
    from mairl.mdp import gain_of, policy_iteration

    rows = []
    for n_goals in cfg.weight_goals:
        for seed in range(cfg.weight_seeds):
            mdp, feats, w, _ = planted_goal_agents(
                2, cfg.weight_grid, n_goals=n_goals, seed=1000 + seed
            )
            expert = policy_iteration(mdp.P, mdp.reward).policy
            data = make_demo_data(mdp.P, expert, cfg.weight_demos, seed=seed)
            for source, P, pi in (("exact", mdp.P, expert), ("demos", data.model.P, data.policy)):
                try:
                    rec = recover_weights(P, pi, feats, method="lifted")
                    alt = recover_weights(P, pi, feats, method="alternating", n_starts=3, seed=seed)
                except SolverError as exc:
                    rows.append(
                        {
                            "n_goals": n_goals,
                            "seed": seed,
                            "source": source,
                            "planted": w.tolist(),
                            "failed": True,
                            "status": exc.status,
                        }
                    )
                    continue
                best = policy_iteration(mdp.P, rec.reward).gain
                rows.append(
                    {
                        "n_goals": n_goals,
                        "seed": seed,
                        "source": source,
                        "planted": w.tolist(),
                        "recovered": rec.weights.tolist(),
                        "l1_error": float(np.abs(rec.weights - w).sum()),
                        "expert_gain_gap": float(best - gain_of(mdp.P, expert, rec.reward)),
                        "objective": rec.objective,
                        "seconds": rec.solve_time,
                        "alternating_objective": alt.objective,
                        "alternating_l1_error": float(np.abs(alt.weights - w).sum()),
                        "alternating_seconds": alt.solve_time,
                    }
                )
    return rows


def run_benchmark(cfg: BenchConfig, *, progress: Callable[[str], None] | None = None) -> dict:
    """Run ``cfg``; returns ``{"config", "rows", "summary", "weights", "transfer_rows",
    "transfer_summary", "total_seconds"}`` (JSON-ready)."""
    from mairl.mdp import policy_iteration

    rows: list[dict] = []
    started = time.perf_counter()
    for name in cfg.mdps:
        for seed in range(cfg.seeds):
            mdp = MDP_FACTORIES[name](seed)
            expert = policy_iteration(mdp.P, mdp.reward).policy
            for n in cfg.demos:
                rows.extend(run_cell(mdp, expert, n, seed, cfg))
        if progress is not None:
            progress(f"{name}: done after {time.perf_counter() - started:.1f} s")
    weights = run_weights(cfg) if cfg.weight_seeds > 0 else []
    transfer = run_transfer(
        cfg.methods, cfg.transfer_runs, lambda method, data: _learn(method, data, cfg)
    )
    if progress is not None and cfg.transfer_runs:
        progress(f"transfer: done after {time.perf_counter() - started:.1f} s")
    return {
        "config": asdict(cfg),
        "rows": rows,
        "summary": summarise(rows),
        "weights": weights,
        "transfer_rows": transfer,
        "transfer_summary": summarise_transfer(transfer),
        "total_seconds": time.perf_counter() - started,
    }


def _fmt(mean: float, std: float, digits: int = 3) -> str:
    if math.isnan(mean):
        return "n/a"
    return f"{mean:.{digits}f} ± {std:.{digits}f}"


def format_table(results: dict) -> str:
    """The targets, the summary (and the weight recovery) as markdown tables."""
    targets = format_targets(results)
    lines = [targets, ""] if targets else []
    lines += [
        "| MDP | method | demos | coverage | policy match | gain gap | reward corr | time (ms) "
        "| failed |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for e in results["summary"]:
        lines.append(
            f"| {e['mdp']} | {e['method']} | {e['n_demos']} | {e['coverage']:.2f} | "
            f"{_fmt(e['policy_match'], e['policy_match_std'], 2)} | "
            f"{_fmt(e['gain_gap'], e['gain_gap_std'], 4)} | "
            f"{_fmt(e['reward_corr'], e['reward_corr_std'], 2)} | "
            f"{_fmt(1e3 * e['seconds'], 1e3 * e['seconds_std'], 1)} | "
            f"{e['failures']}/{e['runs']} |"
        )
    if results.get("weights"):
        lines += [
            "",
            "| goals per agent | source | seed | planted w | recovered w | L1 error | "
            "expert gain gap | lifted objective | alternating objective (L1 error) |",
            "|---:|---|---:|---|---|---:|---:|---:|---:|",
        ]
        for r in results["weights"]:
            if r.get("failed"):
                lines.append(
                    f"| {r['n_goals']} | {r['source']} | {r['seed']} | "
                    f"{np.round(r['planted'], 3).tolist()} | solver failed: "
                    f"{r['status']} | | | | |"
                )
                continue
            lines.append(
                f"| {r['n_goals']} | {r['source']} | {r['seed']} | "
                f"{np.round(r['planted'], 3).tolist()} | {np.round(r['recovered'], 3).tolist()} | "
                f"{r['l1_error']:.3f} | {r['expert_gain_gap']:.2e} | "
                f"{r['objective']:.4f} | {r['alternating_objective']:.4f} "
                f"({r['alternating_l1_error']:.3f}) |"
            )
    return "\n".join(lines)


def _clean(obj: object) -> object:
    """NaN and infinities become ``None`` (strict JSON)."""
    if isinstance(obj, float):
        return obj if math.isfinite(obj) else None
    if isinstance(obj, dict):
        return {k: _clean(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_clean(v) for v in obj]
    return obj


def write_json(results: dict, path: str | os.PathLike) -> None:
    """Write ``results`` atomically (temporary file in the same folder, then rename)."""
    from mairl.data.atomic import write_text

    write_text(path, json.dumps(_clean(results), indent=1, allow_nan=False))


def plot_gain_gap(results: dict, path: str | os.PathLike) -> None:
    """Gain gap versus demonstrations (mean ± one std band over seeds), one panel per MDP."""
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError("plotting needs matplotlib: pip install 'mairl[plot]'") from exc
    summary = results["summary"]
    mdps = list(dict.fromkeys(e["mdp"] for e in summary))
    cols = min(3, len(mdps))
    rows = math.ceil(len(mdps) / cols)
    fig, axes = plt.subplots(rows, cols, figsize=(4.2 * cols, 3.4 * rows), squeeze=False)
    for ax, mdp in zip(axes.ravel(), mdps, strict=False):
        for method in METHODS:
            pts = [e for e in summary if e["mdp"] == mdp and e["method"] == method]
            if not pts:
                continue
            x = np.array([e["n_demos"] for e in pts])
            y = np.array([e["gain_gap"] for e in pts])
            s = np.array([e["gain_gap_std"] for e in pts])
            ax.plot(x, y, marker="o", label=method)
            ax.fill_between(x, np.maximum(y - s, 0.0), y + s, alpha=0.2)
        ax.set_xscale("log")
        ax.set_title(mdp)
        ax.set_xlabel("expert tuples")
        ax.set_ylabel("gain gap")
    for ax in axes.ravel()[len(mdps) :]:
        ax.set_visible(False)
    axes.ravel()[0].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
