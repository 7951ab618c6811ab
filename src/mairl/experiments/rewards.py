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
    demos: Demonstrations, *, prior: float = 0.0, unseen: str = "pool", chunk: int = 128
) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """agent -> ``(P (A, N, N), expert policy (N,), visits (N, A))`` from the demonstrations.

    Equal to :func:`mairl.mdp.estimate_transitions` and :func:`mairl.mdp.expert_policy`
    per agent (bit for bit; tested), but for the default ``unseen="pool"``, ``prior=0``
    computed for ``chunk`` agents at a time with one ``bincount`` instead of sparse
    matrices per agent (the per-agent route cost ~5 ms an agent). The models are views
    into one ``(M, A, N, N)`` array.
    """
    agents = demos.agents
    for agent in agents:
        if demos.rows_of(agent, source="expert").size == 0:
            raise ValidationError(f"agent {agent!r} has no expert rows (source == 'expert')")
    if prior != 0.0 or unseen != "pool":
        return _models_one_by_one(demos, prior=prior, unseen=unseen)
    n, na = demos.n_states, demos.n_actions
    P = np.empty((len(agents), na, n, n))
    visits = np.empty((len(agents), n, na), dtype=np.int64)
    policy = np.empty((len(agents), n), dtype=np.int64)
    order, bounds = demos._grouped
    codes = [demos.agent_names.index(a) for a in agents]
    for lo in range(0, len(agents), chunk):
        part = codes[lo : lo + chunk]
        rows = np.concatenate([order[bounds[c] : bounds[c + 1]] for c in part])
        local = np.repeat(np.arange(len(part)), [bounds[c + 1] - bounds[c] for c in part])
        _estimate_chunk(demos, rows, local, P[lo : lo + chunk], visits[lo : lo + chunk],
                        policy[lo : lo + chunk])  # fmt: skip
    return {a: (P[i], policy[i], visits[i]) for i, a in enumerate(agents)}


def _estimate_chunk(
    demos: Demonstrations,
    rows: np.ndarray,
    local: np.ndarray,
    P: np.ndarray,
    visits: np.ndarray,
    policy: np.ndarray,
) -> None:
    """Fill ``P`` (g, A, N, N), ``visits`` (g, N, A), ``policy`` (g, N) of g agents whose
    rows are ``rows`` (agent ``local[k]`` owns ``rows[k]``)."""
    g, na, n = P.shape[0], P.shape[1], P.shape[2]
    s = demos.state[rows].astype(np.int64)
    a = demos.action[rows].astype(np.int64)
    s2 = demos.next_state[rows].astype(np.int64)
    flat = ((local * na + a) * n + s) * n + s2
    counts = np.bincount(flat, minlength=g * na * n * n).reshape(g, na, n, n).astype(np.float64)
    tried = counts.sum(axis=3)  # (g, A, N), exact integers
    visits[:] = tried.transpose(0, 2, 1).astype(np.int64)
    # ML rows: count * (1 / visits), the same product the sparse estimator forms
    recip = np.divide(1.0, tried, out=np.zeros_like(tried), where=tried > 0)
    np.multiply(counts, recip[..., None], out=P)
    # unseen (s, a): the pooled distribution of s over the actions seen; a self-loop if none
    pooled = counts.sum(axis=1)  # (g, N, N)
    tot = pooled.sum(axis=2)
    fill = pooled * np.divide(1.0, tot, out=np.zeros_like(tot), where=tot > 0)[..., None]
    gi, si = np.nonzero(tot == 0)
    fill[gi, si, si] = 1.0
    gm, am, sm = np.nonzero(tried == 0)
    P[gm, am, sm] = fill[gm, sm]
    expert = demos.source_index[rows] == 0
    freq = np.bincount((local[expert] * n + s[expert]) * na + a[expert], minlength=g * n * na)
    freq = freq.reshape(g, n, na)
    policy[:] = np.argmax(freq, axis=2)  # the first maximum, as expert_policy
    policy[freq.sum(axis=2) == 0] = -1


def _models_one_by_one(
    demos: Demonstrations, *, prior: float, unseen: str
) -> dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    from mairl.mdp import estimate_transitions, expert_policy

    out = {}
    n, a = demos.n_states, demos.n_actions
    for agent in demos.agents:
        s, act, s2 = demos.tuples(agent)
        est = estimate_transitions(
            s, act, s2, n_states=n, n_actions=a, prior=prior, unseen=unseen, sparse=False
        )
        es, ea, _ = demos.tuples(agent, source="expert")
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
    executor: Any = "serial",
    solver: str | None = None,
) -> LearnedRewards:
    """Estimate models and solve the per-agent IRL programs.

    ``examples``: keep only the first ``examples`` tuples of every agent (in episode
    and step order, both sources) before estimating; ``None`` uses all.
    ``meta["solver"]`` records which backend solved each agent's program (HiGHS, or
    Clarabel where HiGHS failed; see :func:`mairl.irl.solve`). A program no solver
    could solve raises :class:`mairl.irl.PerAgentSolveError`.

    ``solver``: ``None`` picks per regulariser: Clarabel for ``l2`` (its interior point
    method solves the 81-state QP in ~5 ms where HiGHS' QP solver takes ~150 ms, to the
    same optimum within 1e-5), HiGHS otherwise. ``executor``: a name or an open
    :class:`mairl.parallel.Executor` (kept open, so many calls share one pool).
    """
    from mairl.irl import solve_per_agent

    if examples is not None:
        demos = demos.first(examples)
    models = estimate_agent_models(demos, prior=prior, unseen=unseen)
    if solver is None:
        solver = "clarabel" if regularizer == "l2" else "highs"
    options: dict[str, Any] = {
        "regularizer": regularizer, "lam": lam, "eps": eps, "theta_max": theta_max,
        "solver": solver,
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
        "tuples_per_agent": _rows_per_agent(demos, agents),
        "expert_tuples_per_agent": _rows_per_agent(demos, agents, expert=True),
        "prior": prior,
        "unseen": unseen,
        "status": {a: results[a].status for a in agents},
        "solve_seconds": {a: results[a].solve_time for a in agents},
        "solver": {a: results[a].solver for a in agents},
    }
    return LearnedRewards(
        agents=agents,
        theta=np.stack([results[a].theta for a in agents]),
        expert_policy=_stacked([models[a][1] for a in agents]),
        transitions=_stacked([models[a][0] for a in agents]),
        visits=_stacked([models[a][2] for a in agents]),
        objective=np.array([results[a].objective for a in agents]),
        meta=meta,
    )


def _stacked(parts: list[np.ndarray]) -> np.ndarray:
    """``np.stack(parts)``, without a copy when the parts are consecutive views of one array
    (as :func:`estimate_agent_models` returns them; the models of a 32 x 32 grid are 215 MB)."""
    base = parts[0].base
    if (
        base is not None
        and all(p.base is base for p in parts)
        and base.shape == (len(parts), *parts[0].shape)
        and all(p.ctypes.data == base[i].ctypes.data for i, p in enumerate(parts))
    ):
        return base
    return np.stack(parts)


def _rows_per_agent(
    demos: Demonstrations, agents: tuple[str, ...], *, expert: bool = False
) -> dict[str, int]:
    """How many rows (expert rows) each agent has: one bincount over the agent codes."""
    codes = demos.agent_index[demos.is_expert] if expert else demos.agent_index
    found = np.bincount(codes, minlength=len(demos.agent_names))
    return {a: int(found[demos.agent_names.index(a)]) for a in agents}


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
