"""The numbers behind the paper's Figures 2-4, computed from demonstrations.

Pure functions: demonstrations and options in, a JSON-ready section out (the
``fig2`` / ``fig3`` / ``fig4`` entries of ``results.json``; schema in
:mod:`mairl.experiments.reproduce`).

*The learner's policy* in Figure 3 is the average-reward optimal policy of the
learned reward under the estimated model (per agent; computed by near-1 discounted
policy iteration, see :func:`mairl.mdp.planning.plan_policy`), the policy H-learning converges to on
that model. ``hlearner_match_*`` also reports the greedy policy of the H-learner
warm-started from the same tuples (the learner as it starts acting). The expert's action
is the decision list's own (exact, not estimated), and the states compared are
those the expert visited in the seed's full demonstration run.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from mairl.data import Demonstrations
from mairl.evaluation.stats import mean_ci, paired_difference
from mairl.irl.learned import LearnedRewards, learn_rewards, reward_summary
from mairl.mdp.planning import plan_policy


def state_label(index: int, n_phases: int = 4) -> str:
    """State index -> density letters of phases 1..K, e.g. ``"HLMM"``."""
    from mairl.envs.traffic.state_codec import LEVEL_NAMES, decode_state

    return "".join(LEVEL_NAMES[int(v)] for v in decode_state(int(index), n_phases))


def learner_policies(rewards: LearnedRewards) -> tuple[list[np.ndarray], float]:
    """Planned policies ``(N_i,)`` of every agent and the share of converged plans."""
    plans = [
        plan_policy(rewards.transitions[k], rewards.theta[k]) for k in range(len(rewards.agents))
    ]
    return [p for p, _ in plans], float(np.mean([c for _, c in plans]))


def match_fraction(
    policies: Sequence[np.ndarray],
    expert_tables: Sequence[np.ndarray],
    visited: Sequence[np.ndarray],
) -> tuple[float, list[float | None]]:
    """Share of visited (agent, state) pairs where ``policies`` equals the expert's.

    One array ``(N_i,)`` per agent in each argument (or ``(M, N)`` arrays); ``visited``
    bool. Returns the pooled fraction and one per agent (``None`` for an agent without
    visited states).
    """
    agree = [(p == e) & v for p, e, v in zip(policies, expert_tables, visited, strict=True)]
    hits = [int(a.sum()) for a in agree]
    seen = [int(np.sum(v)) for v in visited]
    per_agent = [h / n if n else None for h, n in zip(hits, seen, strict=True)]
    return float(sum(hits) / max(1, sum(seen))), per_agent


def expert_visits(demos: Demonstrations) -> list[np.ndarray]:
    """Per agent (``demos.agents`` order) the expert rows per state, ``(N_i,)``."""
    return [
        np.bincount(demos.state[demos.rows_of(a, source="expert")], minlength=demos.n_states_of(a))
        for a in demos.agents
    ]


def _ci_pair(values: Sequence[float]) -> tuple[float, list[float]]:
    ci = mean_ci(values)
    return float(ci["mean"]), [float(ci["low"]), float(ci["high"])]


def fig3_section(
    demos_by_seed: Sequence[Demonstrations],
    expert_tables: Mapping[str, np.ndarray],
    *,
    examples: Sequence[int],
    irl_options: Mapping[str, Any],
    tick: Callable[[], None] | None = None,
    keep: int | None = None,
    keep_all_models: bool = False,
) -> tuple[dict[str, Any], list[LearnedRewards]]:
    """Policy match vs number of examples (L1 rewards) for every seed.

    Returns the section and, per seed, the rewards learned from ``keep`` examples
    (default the largest count), reused by Figures 2 and 4 (with their models for the
    first seed only, or for every seed with ``keep_all_models``, as a learner planning on
    them needs: otherwise they are not read again, and weigh 215 MB on a 32 x 32 grid).
    """
    from mairl.irl.tasks import warm_greedy_tables
    from mairl.parallel import Executor, get_executor

    keep = max(examples) if keep is None else keep
    given = irl_options.get("executor", "serial")
    runner = given if isinstance(given, Executor) else get_executor("serial")

    per_seed, per_agent, kept, n_visited, converged = [], [], [], [], []
    h_seed = []
    for k_seed, demos in enumerate(demos_by_seed):
        agents = demos.agents
        tables = [np.asarray(expert_tables[a]) for a in agents]
        visited = [v > 0 for v in expert_visits(demos)]
        n_visited.append(int(sum(v.sum() for v in visited)))
        row, row_agents, h_row = [], [], []
        for n in examples:
            # planned on the workers; only seed 0's kept models are read again (saved)
            rewards = learn_rewards(demos, regularizer="l1", examples=n, plan=True,
                                    keep_models=n == keep and (k_seed == 0 or keep_all_models),
                                    **irl_options)  # fmt: skip
            policies = rewards.planned_policy
            conv = rewards.meta["planned_converged_share"]
            converged.append(conv)
            frac, by_agent = match_fraction(policies, tables, visited)
            # the H-learner itself, warm-started from the same n tuples: its greedy policy
            # (per agent chunk on the executor: each agent's learner reads its own tuples)
            greedy = warm_greedy_tables(
                runner, list(agents), rewards.theta, demos.first(n).aligned_steps(agents),
                sizes=demos.sizes(),
            )  # fmt: skip
            h_row.append(match_fraction(greedy, tables, visited)[0])
            row.append(frac)
            row_agents.append(by_agent)
            if n == keep:
                kept.append(rewards)
            if tick:
                tick()
        per_seed.append(row)
        h_seed.append(h_row)
        per_agent.append(row_agents)
    arr = np.asarray(per_seed)
    ci = mean_ci(arr)
    section: dict[str, Any] = {
        "examples": list(examples),
        "regularizer": "l1",
        "n_seeds": len(demos_by_seed),
        "match_mean": ci["mean"].tolist(),
        "match_low": ci["low"].tolist(),
        "match_high": ci["high"].tolist(),
        "match_per_seed": arr.tolist(),
        "match_per_agent": per_agent,
        "agents": list(demos_by_seed[0].agents),
        "visited_states_per_seed": n_visited,
        "hlearner_match_mean": mean_ci(np.asarray(h_seed))["mean"].tolist(),
        "hlearner_match_low": mean_ci(np.asarray(h_seed))["low"].tolist(),
        "hlearner_match_high": mean_ci(np.asarray(h_seed))["high"].tolist(),
        "hlearner_match_per_seed": h_seed,
        "planner_converged_share": float(np.mean(converged)),
    }
    if len(examples) >= 2:
        section["growth"] = paired_difference(arr[:, -1], arr[:, 0])
        peak = int(np.argmax(ci["mean"]))
        section["peak_examples"] = int(examples[peak])
        section["after_peak"] = paired_difference(arr[:, -1], arr[:, peak])
    return section, kept


def fig2_section(
    rewards_by_reg: Mapping[str, Sequence[LearnedRewards]],
    demos_by_seed: Sequence[Demonstrations],
    *,
    agent: str = "S1",
    n_states: int = 8,
) -> dict[str, Any]:
    """Rewards of the ``n_states`` states ``agent``'s expert visited most, per regulariser.

    ``rewards_by_reg``: regulariser -> one :class:`LearnedRewards` per seed.
    """
    visits = np.zeros(demos_by_seed[0].n_states_of(agent))
    for demos in demos_by_seed:
        s = demos.select(agent=agent, source="expert").state
        visits += np.bincount(s, minlength=visits.size)
    states = [int(s) for s in np.argsort(-visits, kind="stable")[:n_states] if visits[s] > 0]
    section: dict[str, Any] = {
        "agent": agent,
        "states": states,
        "state_labels": [f"{state_label(s, demos_by_seed[0].n_actions_of(agent))} (#{s})"
                         for s in states],
        "state_visits": [int(visits[s]) for s in states],
        "regularizers": list(rewards_by_reg),
        "n_seeds": len(demos_by_seed),
        "reward_mean": {}, "reward_low": {}, "reward_high": {}, "reward_per_seed": {},
        "summary": {},
    }  # fmt: skip
    for reg, runs in rewards_by_reg.items():
        theta = np.stack([r.of(agent)[states] for r in runs])  # (S, K)
        ci = mean_ci(theta)
        section["reward_mean"][reg] = ci["mean"].tolist()
        section["reward_low"][reg] = ci["low"].tolist()
        section["reward_high"][reg] = ci["high"].tolist()
        section["reward_per_seed"][reg] = theta.tolist()
        # range and sparsity per seed: averaged over agents, then CI over seeds
        ranges = [float(np.mean([reward_summary(t)["range"] for t in r.theta])) for r in runs]
        sparsity = [float(np.mean([reward_summary(t)["sparsity"] for t in r.theta])) for r in runs]
        r_mean, r_ci = _ci_pair(ranges)
        s_mean, s_ci = _ci_pair(sparsity)
        section["summary"][reg] = {
            "n_seeds": len(runs), "range_mean": r_mean, "range_ci": r_ci, "sparsity_mean": s_mean,
            "sparsity_ci": s_ci, "range_per_seed": [float(v) for v in ranges],
            "sparsity_per_seed": [float(v) for v in sparsity],
        }  # fmt: skip
    return section


def fig4_comparisons(fig4: Mapping[str, Any], *, fraction: float = 0.1) -> dict[str, Any]:
    """Paired (same seeds) differences of mean vehicles waiting, learner minus others,
    over the whole run and over its first / last ``fraction`` of windows."""
    ctrl = fig4["controllers"]
    out: dict[str, Any] = {}
    if "learner" not in ctrl:
        return out
    learner = ctrl["learner"]["waiting_per_seed"]
    pairs = {
        "expert": "learner_vs_expert", "fixed-time": "learner_vs_fixed_time",
        "max-pressure": "learner_vs_max_pressure", "true-reward": "learner_vs_true_reward",
        "expert-1s": "learner_vs_expert_every_second",
        "learner-paper": "learner_vs_paper_program_learner",
        "learner-maxent": "learner_vs_maxent_learner",
    }  # fmt: skip
    for name, key in pairs.items():
        if name in ctrl:
            out[key] = paired_difference(learner, ctrl[name]["waiting_per_seed"])
    if "learner-greedy" in ctrl and "expert" in ctrl:
        out["greedy_learner_vs_expert"] = paired_difference(
            ctrl["learner-greedy"]["waiting_per_seed"], ctrl["expert"]["waiting_per_seed"]
        )
    if "expert" in ctrl and "series_per_seed" in ctrl["learner"]:
        lrn = np.asarray(ctrl["learner"]["series_per_seed"])
        exp = np.asarray(ctrl["expert"]["series_per_seed"])
        k = max(1, round(fraction * lrn.shape[1]))
        for label, sl in (("early", slice(0, k)), ("late", slice(-k, None))):
            d = paired_difference(lrn[:, sl].mean(axis=1), exp[:, sl].mean(axis=1))
            out[f"learner_vs_expert_{label}"] = {**d, "fraction": k / lrn.shape[1]}
    return out
