"""Learn every agent's reward from demonstrations (the ``mairl irl`` step).

Per agent: the transition model is estimated from *all* of its tuples (expert and
exploration rows; exploratory actions are what show the effect of non-expert
actions), the expert policy from its ``source == "expert"`` rows only (most
frequent action, ``-1`` where the expert was never seen), and eq. (18) is solved
with :func:`mairl.irl.solve_per_agent`. Files: ``rewards.npz`` holds the arrays,
``rewards.json`` next to it the options and per-agent solver results.
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from mairl.data import Demonstrations, write_json, write_npz
from mairl.errors import ValidationError

SCHEMA = "mairl.rewards/1"


@dataclass(frozen=True)
class LearnedRewards:
    """Rewards of ``M`` agents over ``N`` local states with ``A`` actions.

    ``theta`` ``(M, N)``: learned average-adjusted reward; ``expert_policy`` ``(M, N)``
    (``-1`` = never seen); ``transitions`` ``(M, A, N, N)``: the estimated models;
    ``visits`` ``(M, N, A)``: tuples per (state, action); ``objective`` ``(M,)``.
    """

    agents: tuple[str, ...]
    theta: np.ndarray
    expert_policy: np.ndarray
    transitions: np.ndarray
    visits: np.ndarray
    objective: np.ndarray
    meta: dict[str, Any] = field(default_factory=dict)

    def of(self, agent: str) -> np.ndarray:
        """``(N,)`` reward of one agent."""
        if agent not in self.agents:
            raise ValidationError(f"no rewards for agent {agent!r}; agents are {self.agents}")
        return self.theta[self.agents.index(agent)]


def estimate_agent_models(
    demos: Demonstrations, *, prior: float = 0.0, unseen: str = "pool"
) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """agent -> ``(P (A, N, N), expert policy (N,), visits (N, A))`` from the demonstrations."""
    from mairl.mdp import estimate_transitions, expert_policy

    out = {}
    n, a = demos.n_states, demos.n_actions
    for agent in demos.agents:
        s, act, s2 = demos.tuples(agent)
        est = estimate_transitions(
            s, act, s2, n_states=n, n_actions=a, prior=prior, unseen=unseen, sparse=False
        )
        es, ea, _ = demos.tuples(agent, source="expert")
        if es.size == 0:
            raise ValidationError(f"agent {agent!r} has no expert rows (source == 'expert')")
        policy = expert_policy(es, ea, n_states=n, n_actions=a)
        out[agent] = (np.asarray(est.P), policy, np.asarray(est.visits))
    return out


def learn_rewards(
    demos: Demonstrations,
    *,
    regularizer: str = "l1",
    lam: float = 1.0,
    eps: float = 0.01,
    theta_max: float = 1.0,
    examples: int | None = None,
    prior: float = 0.0,
    unseen: str = "pool",
    executor: str = "serial",
) -> LearnedRewards:
    """Estimate models and solve the per-agent IRL programs.

    ``examples``: keep only the first ``examples`` tuples of every agent (in episode
    and step order, both sources) before estimating; ``None`` uses all.
    ``meta["solver"]`` records which backend solved each agent's program (HiGHS, or
    Clarabel where HiGHS failed; see :func:`mairl.irl.solve`). A program no solver
    could solve raises :class:`mairl.irl.PerAgentSolveError`.
    """
    from mairl.irl import solve_per_agent

    if examples is not None:
        demos = demos.first(examples)
    models = estimate_agent_models(demos, prior=prior, unseen=unseen)
    options: dict[str, Any] = {
        "regularizer": regularizer, "lam": lam, "eps": eps, "theta_max": theta_max,
    }  # fmt: skip
    problems: dict[Any, tuple[np.ndarray, np.ndarray]] = {
        agent: (P, pi) for agent, (P, pi, _) in models.items()
    }
    results = solve_per_agent(problems, executor=executor, **options)
    agents = tuple(models)
    meta = {
        "schema": SCHEMA,
        "agents": list(agents),
        "n_states": demos.n_states,
        "n_actions": demos.n_actions,
        "regularizer": regularizer,
        "lam": lam,
        "eps": eps,
        "theta_max": theta_max,
        "examples": examples,
        "tuples_per_agent": _rows_per_agent(demos.agent, agents),
        "expert_tuples_per_agent": _rows_per_agent(demos.agent[demos.source == "expert"], agents),
        "prior": prior,
        "unseen": unseen,
        "status": {a: results[a].status for a in agents},
        "solve_seconds": {a: results[a].solve_time for a in agents},
        "solver": {a: results[a].solver for a in agents},
    }
    return LearnedRewards(
        agents=agents,
        theta=np.stack([results[a].theta for a in agents]),
        expert_policy=np.stack([models[a][1] for a in agents]),
        transitions=np.stack([models[a][0] for a in agents]),
        visits=np.stack([models[a][2] for a in agents]),
        objective=np.array([results[a].objective for a in agents]),
        meta=meta,
    )


def _rows_per_agent(column: np.ndarray, agents: tuple[str, ...]) -> dict[str, int]:
    """How many rows of ``column`` name each agent (one pass, not a mask per agent)."""
    names, counts = np.unique(column, return_counts=True)
    found = dict(zip((str(n) for n in names), counts.tolist(), strict=True))
    return {a: int(found.get(a, 0)) for a in agents}


def _paths(path: str | os.PathLike[str]) -> tuple[Path, Path]:
    npz = Path(path)
    if npz.suffix != ".npz":
        npz = npz.with_name(npz.name + ".npz")
    return npz, npz.with_suffix(".json")


def save_rewards(path: str | os.PathLike[str], rewards: LearnedRewards) -> tuple[Path, Path]:
    """Write ``.npz`` arrays and ``.json`` metadata (both atomically); returns both paths."""
    npz, meta = _paths(path)
    write_npz(
        npz,
        {
            "agents": np.array(rewards.agents),
            "theta": rewards.theta,
            "expert_policy": rewards.expert_policy,
            "transitions": rewards.transitions,
            "visits": rewards.visits,
            "objective": rewards.objective,
        },
    )
    write_json(meta, {**rewards.meta, "arrays": npz.name})
    return npz, meta


def load_rewards(path: str | os.PathLike[str]) -> LearnedRewards:
    """Read rewards written by :func:`save_rewards` (the ``.json`` file is optional)."""
    npz, meta_path = _paths(path)
    if not npz.exists():
        raise FileNotFoundError(f"rewards file not found: {npz}")
    try:
        with np.load(npz, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except (OSError, ValueError) as exc:
        raise ValidationError(f"{npz} is not a rewards .npz file: {exc}") from exc
    missing = {"agents", "theta"} - set(arrays)
    if missing:
        raise ValidationError(f"{npz} lacks array(s) {sorted(missing)}")
    meta = json.loads(meta_path.read_text()) if meta_path.exists() else {}
    theta = np.asarray(arrays["theta"], dtype=np.float64)
    agents = tuple(str(a) for a in arrays["agents"])
    if theta.ndim != 2 or theta.shape[0] != len(agents):
        raise ValidationError(
            f"{npz}: theta must have shape ({len(agents)}, N); got shape {theta.shape}"
        )
    m, n = theta.shape
    return LearnedRewards(
        agents=agents,
        theta=theta,
        expert_policy=arrays.get("expert_policy", np.full((m, n), -1)),
        transitions=arrays.get("transitions", np.zeros((m, 0, n, n))),
        visits=arrays.get("visits", np.zeros((m, n, 0))),
        objective=arrays.get("objective", np.full(m, np.nan)),
        meta=meta,
    )


def reward_summary(theta: np.ndarray, *, zero_tol: float = 1e-6) -> dict[str, float]:
    """Range (max - min) and sparsity (share of ``|theta| <= zero_tol * max(1, max|theta|)``)."""
    th = np.asarray(theta, dtype=np.float64)
    scale = max(1.0, float(np.max(np.abs(th)))) if th.size else 1.0
    return {
        "range": float(np.ptp(th)) if th.size else 0.0,
        "sparsity": float(np.mean(np.abs(th) <= zero_tol * scale)) if th.size else 1.0,
    }


def format_rewards(rewards: LearnedRewards) -> str:
    """A short table: per agent the objective, range, sparsity and expert coverage."""
    lines = [
        f"regulariser {rewards.meta.get('regularizer')}, lam {rewards.meta.get('lam')}, "
        f"eps {rewards.meta.get('eps')}, theta_max {rewards.meta.get('theta_max')}",
        f"{'agent':<8}{'objective':>12}{'range':>10}{'zeros':>8}{'states with expert':>20}",
    ]
    for k, agent in enumerate(rewards.agents):
        s = reward_summary(rewards.theta[k])
        known = int((rewards.expert_policy[k] >= 0).sum())
        lines.append(
            f"{agent:<8}{rewards.objective[k]:>12.4g}{s['range']:>10.3g}"
            f"{100 * s['sparsity']:>7.0f}%{known:>13d} / {rewards.theta.shape[1]}"
        )
    return "\n".join(lines)
