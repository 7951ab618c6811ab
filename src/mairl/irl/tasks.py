"""Per-agent IRL as executor tasks: a worker estimates, solves (and plans) a chunk of agents.

A task gets the raw ``(s, a, s')`` tuples of a few dozen agents of one size (a few MB of
``uint8``), not their models: estimating the models is as costly as solving the programs,
so it runs on the workers too, and tuples are ~50x smaller to ship than dense
``(A, N, N)`` models. Every executor (serial included) runs the same :func:`solve_chunk`
on the same inputs, so the results do not depend on the executor. A failing agent is
caught inside the task and reported by name; the chunk's other agents keep their results.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

# Agents up to this many states get a dense batched model estimate (one bincount for the
# chunk); larger ones (SUMO lights with 3^7+ states) a sparse model each.
BATCH_STATES = 729
# A chunk's dense count tensor stays under about this many bytes.
BATCH_BYTES = 64 * 2**20


def chunk_size(n_states: int, n_actions: int, requested: int) -> int:
    """Agents per task: ``requested``, fewer when the chunk's dense models would be large."""
    per_agent = 8 * n_actions * n_states * n_states
    return max(1, min(requested, BATCH_BYTES // max(per_agent, 1)))


def chunk_items(
    demos: Any, rows: Sequence[np.ndarray], names: Sequence[str], *, chunk: int = 32
) -> list[dict[str, Any]]:
    """Executor items: agents grouped by size, then ``chunk`` agents (fewer for large models)
    per item with their tuples (``rows[k]`` of ``names[k]``) and their common size."""
    groups: dict[tuple[int, int], list[int]] = {}
    for k, name in enumerate(names):
        groups.setdefault((demos.n_states_of(name), demos.n_actions_of(name)), []).append(k)
    items = []
    for (n, na), members in groups.items():
        step = chunk_size(n, na, chunk)
        for lo in range(0, len(members), step):
            part = members[lo : lo + step]
            idx = np.concatenate([rows[k] for k in part]) if part else np.zeros(0, np.int64)
            items.append({
                "names": [names[k] for k in part], "sizes": [int(rows[k].size) for k in part],
                "n_states": n, "n_actions": na,
                "s": demos.state[idx], "a": demos.action[idx], "s2": demos.next_state[idx],
                "expert": demos.source_index[idx] == 0,
            })  # fmt: skip
    return items


def solve_chunk(item: dict[str, Any], shared: dict[str, Any]) -> dict[str, Any]:
    """Estimate, solve and (``shared["plan"]``) plan every agent of one item.

    ``shared``: ``solve`` (keyword options of :func:`mairl.irl.solve`), ``prior``,
    ``unseen``, ``keep_models``, ``plan``, optionally ``features`` and ``state_weights``
    (see :func:`_agent_options`) and ``prefer`` (plan ties go to the expert's action).
    With ``shared["method"] == "maxent"`` each agent's reward is fitted by
    :func:`mairl.irl.solve_maxent` instead (options ``shared["maxent"]``, see
    :func:`_solve_maxent`). Returns ``results`` (per agent ``(IRLResult | MaxEntIRLResult |
    None, error | None, planned policy | None, converged)``), and per agent lists
    ``policy`` (N,), ``visits`` (N, A) and ``P`` (the model, or None unless kept).
    """
    from mairl.irl import solve
    from mairl.mdp.planning import plan_policy

    g = len(item["names"])
    local = np.repeat(np.arange(g), item["sizes"])
    Ps, visits, policies = _estimate(item, local, shared)
    out: list[tuple[Any, str | None, np.ndarray | None, bool]] = []
    for k in range(g):
        try:
            if shared.get("method", "lp") == "maxent":
                res = _solve_maxent(item, local, k, Ps[k], shared)
            else:
                options = _agent_options(item, local, k, shared)
                res = _solve_with_fallback(solve, Ps[k], policies[k], options)
        except Exception as exc:  # reported under the agent's name, the others kept
            out.append((None, f"{type(exc).__name__}: {exc}", None, False))
            continue
        planned, converged = None, False
        if shared["plan"]:
            prefer = policies[k] if shared.get("prefer") else None
            planned, converged = plan_policy(Ps[k], res.theta, prefer=prefer)
        out.append((res, None, planned, converged))
    return {
        "results": out, "policy": policies, "visits": visits,
        "P": list(Ps) if shared["keep_models"] else [None] * g,
        "tabular_fallback": item.get("tabular_fallback", []),
    }  # fmt: skip


def _agent_options(
    item: dict[str, Any], local: np.ndarray, k: int, shared: dict[str, Any]
) -> dict[str, Any]:
    """``solve``'s options for the item's agent ``k``: the shared ones, plus its reward
    features (``shared["features"]``: agent -> ``(N, K)`` or None) and its state weights
    from its expert visits (``shared["state_weights"]``: a weighting name of
    :data:`mairl.irl.selection.WEIGHTINGS`)."""
    options = dict(shared["solve"])
    features = shared.get("features")
    if features:
        options["features"] = features[item["names"][k]]
    weighting = shared.get("state_weights")
    if weighting is not None:
        from mairl.irl.selection import visit_weights

        mine = (local == k) & item["expert"]
        counts = np.bincount(np.asarray(item["s"][mine], dtype=np.int64),
                             minlength=item["n_states"])  # fmt: skip
        options["state_weights"] = visit_weights(weighting, counts)
    return options


def _estimate(
    item: dict[str, Any], local: np.ndarray, shared: dict[str, Any]
) -> tuple[Sequence[Any], list[np.ndarray], list[np.ndarray]]:
    """Per agent of the item: its model, visits ``(N, A)`` and expert policy ``(N,)``;
    ``shared["force"]`` takes the per-agent estimator where the batched one applies (tests).
    With ``shared["structures"]`` (agent -> :class:`~mairl.mdp.FactorStructure`) the models
    are factored (:func:`_factored`)."""
    from mairl.mdp import estimate_transitions, expert_policy
    from mairl.mdp.estimation import estimate_batch

    g, n, na = len(item["names"]), item["n_states"], item["n_actions"]
    if shared.get("structures"):
        return _factored(item, local, shared)
    batch = shared["prior"] == 0.0 and shared["unseen"] == "pool" and n <= BATCH_STATES
    if batch and not shared.get("force"):
        P, visits, policy = estimate_batch(
            item["s"], item["a"], item["s2"], item["expert"], local,
            n_agents=g, n_states=n, n_actions=na,
        )  # fmt: skip
        return P, list(visits), list(policy)
    Ps, visit_list, policies = [], [], []
    for k in range(g):
        mine = local == k
        s, a, s2 = (np.asarray(item[c][mine], dtype=np.int64) for c in ("s", "a", "s2"))
        est = estimate_transitions(s, a, s2, n_states=n, n_actions=na, prior=shared["prior"],
                                   unseen=shared["unseen"],
                                   sparse=None if n > BATCH_STATES else False)  # fmt: skip
        ex = item["expert"][mine]
        Ps.append(est.P if isinstance(est.P, list) else np.asarray(est.P))
        visit_list.append(np.asarray(est.visits))
        policies.append(expert_policy(s[ex], a[ex], n_states=n, n_actions=na))
    return Ps, visit_list, policies


def _factored(
    item: dict[str, Any], local: np.ndarray, shared: dict[str, Any]
) -> tuple[list[Any], list[np.ndarray], list[np.ndarray]]:
    """Factored models (:func:`mairl.mdp.estimate_factored`, the same unseen rules and prior
    per factor), converted to the ``P[a]`` convention: dense up to :data:`BATCH_STATES`
    states, sparse above; where the product is too large to store (a 3^8-state light), the
    agent gets the tabular estimate (counted in the result's ``tabular_fallback``)."""
    from mairl.errors import ValidationError
    from mairl.mdp import estimate_factored, estimate_transitions, expert_policy
    from mairl.mdp.factored import factored_transitions

    n, na = item["n_states"], item["n_actions"]
    Ps, visit_list, policies = [], [], []
    for k, name in enumerate(item["names"]):
        mine = local == k
        s, a, s2 = (np.asarray(item[c][mine], dtype=np.int64) for c in ("s", "a", "s2"))
        est = estimate_factored(s, a, s2, structure=shared["structures"][name],
                                prior=shared["prior"], unseen=shared["unseen"])  # fmt: skip
        try:
            P: Any = factored_transitions(est.model, sparse=n > BATCH_STATES)
        except ValidationError:  # too many entries to store: the tabular model instead
            P = estimate_transitions(s, a, s2, n_states=n, n_actions=na, unseen=shared["unseen"],
                                     sparse=True).P  # fmt: skip
            item.setdefault("tabular_fallback", []).append(name)
        ex = item["expert"][mine]
        Ps.append(P)
        visit_list.append(np.bincount(s * na + a, minlength=n * na).reshape(n, na))
        policies.append(expert_policy(s[ex], a[ex], n_states=n, n_actions=na))
    return Ps, visit_list, policies


def _solve_maxent(
    item: dict[str, Any], local: np.ndarray, k: int, P: Any, shared: dict[str, Any]
) -> Any:
    """Average-reward MaxEnt IRL (:func:`mairl.irl.solve_maxent`) of the item's agent ``k``
    on its estimated model ``P`` from its demonstrated expert ``(s, a)`` pairs, with its
    reward features (``shared["features"]``) and the options ``shared["maxent"]``."""
    from mairl.irl import solve_maxent

    mine = (local == k) & item["expert"]
    states = np.asarray(item["s"][mine], dtype=np.int64)
    actions = np.asarray(item["a"][mine], dtype=np.int64)
    features = shared.get("features")
    phi = features[item["names"][k]] if features else None
    return solve_maxent(P, states, actions, features=phi, **shared.get("maxent", {}))


def _solve_with_fallback(solve: Any, P: Any, policy: np.ndarray, options: dict) -> Any:
    """``solve`` with ``options``; when Clarabel was asked for first and fails, HiGHS
    (which itself falls back to Clarabel the other way round)."""
    from dataclasses import replace

    from mairl.errors import SolverError

    try:
        return solve(P, policy, **options)
    except SolverError as exc:
        if options.get("solver") != "clarabel":
            raise
        res = solve(P, policy, **{**options, "solver": "highs"})
        return replace(res, solver=f"{res.solver} (after Clarabel: {exc})")


def greedy_chunk(item: tuple[list[str], list[np.ndarray], np.ndarray], shared: dict[str, Any]):
    """Greedy policies (one ``(N_i,)`` array per agent) of H-learners on rewards ``theta``
    (g arrays) warm-started by replaying ``steps`` ``(3, T, g)`` (state, action, next
    state) of g agents (``shared["sizes"]``: agent -> (n_states, n_actions)).

    Each agent's H-learner only reads its own tuples, so a chunk's tables equal those of one
    controller over every agent (tested).
    """
    from mairl.rl import FactoredController

    names, theta, steps = item
    sizes = shared["sizes"]
    ctrl = FactoredController(
        names, n_states={a: sizes[a][0] for a in names},
        n_actions={a: sizes[a][1] for a in names},
        theta={a: theta[i] for i, a in enumerate(names)}, weights=np.ones(len(names)),
        selection="greedy",
    )  # fmt: skip
    ctrl.update_batch(steps[0], steps[1], None, steps[2])
    return list(ctrl.greedy_policy().values())


def warm_greedy_tables(
    executor: Any,
    agents: Sequence[str],
    theta: Sequence[np.ndarray],
    steps: tuple[np.ndarray, np.ndarray, np.ndarray],
    *,
    sizes: dict[str, tuple[int, int]],
    chunk: int = 64,
) -> list[np.ndarray]:
    """Greedy policies ``(N_i,)`` of the H-learners of ``agents`` (``sizes``: agent ->
    (n_states, n_actions)) on ``theta`` (one array per agent), warm-started from the aligned
    joint steps ``steps`` (each ``(T, G)``), computed in chunks of agents on ``executor``."""
    stacked = np.stack(steps)
    if stacked.max(initial=0) < 256:
        stacked = stacked.astype(np.uint8)  # ship a third of the bytes
    items = [
        (list(agents[lo : lo + chunk]), list(theta[lo : lo + chunk]),
         np.ascontiguousarray(stacked[:, :, lo : lo + chunk]))
        for lo in range(0, len(agents), chunk)
    ]  # fmt: skip
    tables = executor.map(greedy_chunk, items, shared={"sizes": dict(sizes)})
    return [table for part in tables for table in part]
