"""Learn every agent's reward from demonstrations (the ``mairl irl`` step).

Per agent: the transition model is estimated from *all* of its tuples (expert and
exploration rows; exploratory actions are what show the effect of non-expert
actions), the expert policy from its ``source == "expert"`` rows only (most
frequent action, ``-1`` where the expert was never seen), and eq. (18) is solved
with :func:`mairl.irl.solve`, a chunk of agents per executor task
(:mod:`mairl.irl.tasks`). Agents may differ in size (SUMO lights with K phases have
``3^K`` states): every per-agent array has the agent's own shape. The rewards file is
one ``.npz`` (:mod:`mairl.data.archive`, kind ``mairl.rewards/2``).
"""

from __future__ import annotations

import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from mairl.data import Demonstrations
from mairl.data.archive import per_agent, read_archive, write_archive
from mairl.data.atomic import json_number
from mairl.errors import ValidationError

KIND = "mairl.rewards/2"
UNVISITED = ("keep", "min")
METHODS = ("lp", "maxent")


@dataclass(frozen=True)
class LearnedRewards:
    """Rewards of ``M`` agents; agent ``i`` has ``N_i`` local states and ``A_i`` actions.

    Per agent (tuples of length ``M``, in ``agents`` order): ``theta`` ``(N_i,)`` the learned
    average-adjusted reward; ``expert_policy`` ``(N_i,)`` (``-1`` = never seen); ``visits``
    ``(N_i, A_i)`` tuples per (state, action); ``transitions`` the estimated models (dense
    ``(A_i, N_i, N_i)`` or ``A_i`` CSR matrices; an empty tuple when not kept);
    ``planned_policy`` ``(N_i,)`` (when learned with ``plan=True``): the optimal policy of
    each learned reward under its estimated model. ``objective`` ``(M,)``.
    """

    agents: tuple[str, ...]
    theta: tuple[np.ndarray, ...]
    expert_policy: tuple[np.ndarray, ...]
    visits: tuple[np.ndarray, ...]
    objective: np.ndarray
    transitions: tuple[Any, ...] = ()
    meta: dict[str, Any] = field(default_factory=dict)
    planned_policy: tuple[np.ndarray, ...] | None = None

    def index(self, agent: str) -> int:
        if agent not in self.agents:
            raise ValidationError(f"no rewards for agent {agent!r}; agents are {self.agents}")
        return self.agents.index(agent)

    def of(self, agent: str) -> np.ndarray:
        """``(N_i,)`` reward of one agent."""
        return self.theta[self.index(agent)]

    def sizes(self) -> dict[str, tuple[int, int]]:
        """agent -> ``(n_states, n_actions)``."""
        return {a: (v.shape[0], v.shape[1]) for a, v in zip(self.agents, self.visits, strict=True)}

    def without_models(self) -> LearnedRewards:
        """The same rewards without the estimated models (small to ship to a worker)."""
        from dataclasses import replace

        return replace(self, transitions=())


def _check_expert_rows(demos: Demonstrations, rows: list[np.ndarray], agents: Any) -> None:
    for agent, r in zip(agents, rows, strict=True):
        if not np.any(demos.source_index[r] == 0):
            raise ValidationError(f"agent {agent!r} has no expert rows (source == 'expert')")


def _agent_rows(demos: Demonstrations, examples: int | None) -> list[np.ndarray]:
    """Per agent (``demos.agents`` order) its rows, or, for a table in (episode, step)
    order (as recorded), its first ``examples`` rows: what :meth:`Demonstrations.first`
    keeps, without copying the table."""
    rows = [demos.rows_of(a) for a in demos.agents]
    return rows if examples is None else [r[:examples] for r in rows]


def learn_rewards(
    demos: Demonstrations,
    *,
    method: str = "lp",
    maxent_options: Mapping[str, Any] | None = None,
    regularizer: str = "l1",
    lam: float = 1.0,
    eps: float = 0.01,
    theta_max: float = 1.0,
    slack_penalty: float = math.inf,
    margin_cap: float = math.inf,
    features: Mapping[str, Any] | None = None,
    known_signs: bool = False,
    state_weights: str | None = None,
    prefer_expert: bool = False,
    examples: int | None = None,
    prior: float = 0.0,
    unseen: str = "pool",
    unvisited: str = "keep",
    structures: Mapping[str, Any] | None = None,
    executor: Any = "serial",
    solver: str | None = None,
    keep_models: bool = True,
    plan: bool = False,
    chunk: int = 32,
) -> LearnedRewards:
    """Estimate models and solve the per-agent IRL programs.

    ``method``: ``"lp"`` (the default: the average-reward LP, :func:`mairl.irl.solve`) or
    ``"maxent"``: average-reward maximum-entropy IRL (:func:`mairl.irl.solve_maxent`) on
    the same estimated model from the agent's expert ``(s, a)`` pairs, with its
    ``features``; ``maxent_options`` go to every ``solve_maxent`` call (``l2``,
    ``restart``, ...). The LP's options (``regularizer`` to ``state_weights``) do not apply
    to it; the model, ``unvisited``, ``plan`` and ``prefer_expert`` do.
    ``meta["method"]`` records which; ``objective`` is then the penalised mean
    log-likelihood and ``meta["solver"]`` reads ``"L-BFGS-B"``.

    ``regularizer``, ``lam``, ``eps``, ``theta_max``, ``slack_penalty``, ``margin_cap``:
    the program (:func:`mairl.irl.solve`; the defaults are the paper's eq. 18);
    ``features``: agent -> ``(N, K)`` reward features (``theta = Phi w``) or None;
    ``known_signs``: the weights ``w >= 0`` with sum 1 (:func:`mairl.irl.solve`);
    ``state_weights``: ``None``, ``"visits"`` or ``"sqrt_visits"`` (each constrained
    state weighed by its expert tuples, or their square root). ``prefer_expert``: the
    planned policy's ties go to the expert's action (:func:`mairl.mdp.planning.plan_policy`).

    ``examples``: keep only the first ``examples`` tuples of every agent (in episode
    and step order, both sources) before estimating; ``None`` uses all.
    ``meta["solver"]`` records which backend solved each agent's program (HiGHS, or
    Clarabel where HiGHS failed; see :func:`mairl.irl.solve`). A program no solver
    could solve raises :class:`mairl.irl.PerAgentSolveError` (naming the agents; the
    others' results in ``.results``).

    ``structures``: agent -> :class:`~mairl.mdp.FactorStructure`: estimate factored models
    (each factor moves by its own matrix given a feature of the action; the traffic domain
    declares its factors, :func:`mairl.envs.traffic.state_codec.phase_factors`), far better
    determined by few tuples than a table of ``A N^2`` numbers; ``None``: tabular.
    ``unvisited="min"``: the states the expert never visited get the smallest theta of the
    visited ones (``"keep"``: the solver's values, usually 0 there): a learner is then not
    lured into states the expert never let happen. ``solver``: ``None`` picks per
    regulariser: Clarabel for ``l2`` (its interior point method solves the 81-state QP in
    ~5 ms where HiGHS' QP solver takes ~150 ms, to the same optimum within 1e-5), HiGHS
    otherwise. ``executor``: a name or an open :class:`mairl.parallel.Executor` (kept
    open, so many calls share one pool); each task estimates and solves ``chunk`` agents of
    one size (:mod:`mairl.irl.tasks`). ``keep_models=False`` leaves ``transitions`` empty
    (215 MB fewer on a 32 x 32 grid); ``plan=True`` also plans each agent's policy on the
    learned reward (:func:`mairl.mdp.planning.plan_policy`) into ``planned_policy``.
    """
    from mairl.irl import PerAgentSolveError
    from mairl.irl.tasks import chunk_items, solve_chunk
    from mairl.parallel import Executor, TaskFailures, get_executor

    if unvisited not in UNVISITED:
        raise ValidationError(f"unvisited must be one of {UNVISITED}; got {unvisited!r}")
    if method not in METHODS:
        raise ValidationError(f"method must be one of {METHODS}; got {method!r}")
    if examples is not None and not demos._time_ordered:
        demos = demos.first(examples)
    rows = _agent_rows(demos, examples)
    agents = demos.agents
    _check_expert_rows(demos, rows, agents)
    if solver is None:
        solver = "clarabel" if regularizer == "l2" else "highs"
    options: dict[str, Any] = {
        "regularizer": regularizer, "lam": lam, "eps": eps, "theta_max": theta_max,
        "solver": solver,
    }  # fmt: skip
    if structures is not None:
        missing = [a for a in agents if a not in structures]
        if missing:
            raise ValidationError(f"structures lack agents {missing}")
        for a in agents:
            st = structures[a]
            if (st.n_states, st.n_actions) != (demos.n_states_of(a), demos.n_actions_of(a)):
                raise ValidationError(
                    f"the factors of {a!r} describe {st.n_states} states and {st.n_actions} "
                    f"actions; its demonstrations have {demos.n_states_of(a)} and "
                    f"{demos.n_actions_of(a)}"
                )
    if features is not None:
        missing = [a for a in agents if a not in features]
        if missing:
            raise ValidationError(f"features lack agents {missing}")
    options.update(slack_penalty=float(slack_penalty), margin_cap=float(margin_cap),
                   known_signs=bool(known_signs))  # fmt: skip
    shared = {"solve": options, "prior": float(prior), "unseen": unseen,
              "features": {a: features[a] for a in agents} if features else None,
              "state_weights": state_weights, "prefer": bool(prefer_expert),
              "keep_models": keep_models, "plan": plan,
              "structures": dict(structures) if structures else None,
              "method": method, "maxent": dict(maxent_options or {})}  # fmt: skip
    items = chunk_items(demos, rows, agents, chunk=chunk)
    owned = not isinstance(executor, Executor)
    runner = get_executor("serial" if len(items) <= 1 else executor) if owned else executor
    chunk_errors: dict[Any, str] = {}
    try:
        outs = runner.map(solve_chunk, items, shared=shared, names=list(range(len(items))))
    except TaskFailures as exc:
        outs, chunk_errors = exc.results, dict(exc.failures)
    finally:
        if owned:
            runner.close()
    per: dict[str, dict[str, Any]] = {}
    failures: dict[str, str] = {}
    fallback = [a for out in outs if out is not None for a in out.get("tabular_fallback", [])]
    for k, (item, out) in enumerate(zip(items, outs, strict=True)):
        if out is None:  # the whole task failed (e.g. the estimate): every agent of it
            failures.update(dict.fromkeys(item["names"], chunk_errors.get(k, "task failed")))
            continue
        for j, name in enumerate(item["names"]):
            res, err, planned, conv = out["results"][j]
            if err is not None:
                failures[name] = err
                continue
            per[name] = {"result": res, "planned": planned, "converged": conv,
                         "policy": out["policy"][j], "visits": out["visits"][j],
                         "P": out["P"][j]}  # fmt: skip
    if failures:
        raise PerAgentSolveError({a: v["result"] for a, v in per.items()}, failures)
    theta = tuple(_unvisited(per[a]["result"].theta, per[a]["policy"], unvisited) for a in agents)
    meta = {
        "kind": KIND,
        "method": method,
        "agents": list(agents),
        "n_states": {a: int(demos.n_states_of(a)) for a in agents},
        "n_actions": {a: int(demos.n_actions_of(a)) for a in agents},
        "regularizer": regularizer,
        "lam": lam,
        "eps": eps,
        "theta_max": theta_max,
        "slack_penalty": json_number(slack_penalty),
        "margin_cap": json_number(margin_cap),
        "features": _feature_names(features, agents),
        "known_signs": bool(known_signs),
        "state_weights": state_weights,
        "examples": examples,
        "tuples_per_agent": {a: int(r.size) for a, r in zip(agents, rows, strict=True)},
        "expert_tuples_per_agent": {
            a: int(np.count_nonzero(demos.source_index[r] == 0))
            for a, r in zip(agents, rows, strict=True)
        },
        "prior": prior,
        "unseen": unseen,
        "unvisited": unvisited,
        "model": "factored" if structures else "tabular",
        # the factors' sizes per agent: what a safe learner's nearest-state baseline reads
        "factor_sizes": {a: list(structures[a].sizes) for a in agents} if structures else None,
        "tabular_fallback": fallback,
        "status": {a: per[a]["result"].status for a in agents},
        "solve_seconds": {a: per[a]["result"].solve_time for a in agents},
        "solver": {a: getattr(per[a]["result"], "solver", "L-BFGS-B") for a in agents},
        "demonstrations": {k: v for k, v in demos.extra.items() if _plain(v)},
    }
    if method == "maxent":
        meta["maxent_options"] = {k: v for k, v in (maxent_options or {}).items() if _plain(v)}
        meta["converged"] = {a: bool(per[a]["result"].converged) for a in agents}
    if plan:
        meta["planned_converged_share"] = float(np.mean([per[a]["converged"] for a in agents]))
    return LearnedRewards(
        agents=agents,
        theta=theta,
        expert_policy=tuple(per[a]["policy"] for a in agents),
        visits=tuple(per[a]["visits"] for a in agents),
        objective=np.array([per[a]["result"].objective for a in agents]),
        transitions=tuple(per[a]["P"] for a in agents) if keep_models else (),
        meta=meta,
        planned_policy=tuple(per[a]["planned"] for a in agents) if plan else None,
    )


def _feature_names(features: Mapping[str, Any] | None, agents: Sequence[str]) -> Any:
    """What the metadata says of the reward features: None (table rewards), or the
    number of features per agent."""
    if not features:
        return None
    return {a: None if features[a] is None else int(np.shape(features[a])[1]) for a in agents}


def _plain(value: Any) -> bool:
    """JSON-ready scalars, lists and string-keyed mappings of them (what a demonstration
    table's metadata carries: the simulator, the demonstrator and its options)."""
    if isinstance(value, dict):
        return all(isinstance(k, str) and _plain(v) for k, v in value.items())
    return isinstance(value, (str, int, float, bool, list)) or value is None


def _unvisited(theta: np.ndarray, policy: np.ndarray, rule: str) -> np.ndarray:
    th = np.array(theta, dtype=np.float64)
    visited = policy >= 0
    if rule == "min" and visited.any() and not visited.all():
        th[~visited] = th[visited].min()
    return th


# ---- the rewards file ------------------------------------------------------------------


def _model_arrays(agent: str, P: Any) -> dict[str, np.ndarray]:
    """A dense model as one array; a sparse one as the parts of its stacked CSR matrix."""
    if isinstance(P, np.ndarray):
        return {f"transitions/{agent}": P}
    import scipy.sparse as sp

    stacked = sp.vstack([sp.csr_matrix(m) for m in P]).tocsr()
    return {
        f"transitions/{agent}/data": stacked.data,
        f"transitions/{agent}/indices": stacked.indices,
        f"transitions/{agent}/indptr": stacked.indptr,
    }


def _check_model(P: Any, agent: str, source: Path) -> None:
    """A stored model is a transition model: finite, non-negative rows summing to 1
    (``P`` dense ``(A, N, N)`` or A CSR matrices)."""
    import scipy.sparse as sp

    for a, m in enumerate(P):
        data = m.data if sp.issparse(m) else np.asarray(m)
        if not np.all(np.isfinite(data)) or np.any(data < 0):
            raise ValidationError(f"{source}: transitions of {agent!r} must be finite and >= 0")
        rows = np.asarray(m.sum(axis=1)).ravel()
        bad = np.flatnonzero(~np.isclose(rows, 1.0, rtol=0, atol=1e-6))
        if bad.size:
            raise ValidationError(
                f"{source}: transitions of {agent!r}, action {a}, state {int(bad[0])} sum to "
                f"{rows[bad[0]]:.6g}, not 1"
            )


def _read_model(arrays: dict, agent: str, n: int, na: int, source: Path) -> Any:
    if f"transitions/{agent}" in arrays:
        P = arrays[f"transitions/{agent}"]
        if P.dtype.kind not in "fiu" or P.shape != (na, n, n):
            raise ValidationError(
                f"{source}: transitions of {agent!r} must be ({na}, {n}, {n}) numbers; got "
                f"{P.shape} {P.dtype}"
            )
        P = np.asarray(P, dtype=np.float64)
        _check_model(P, agent, source)
        return P
    import scipy.sparse as sp

    key = f"transitions/{agent}"
    parts = [arrays.get(f"{key}/{name}") for name in ("data", "indices", "indptr")]
    if any(p is None for p in parts):
        raise ValidationError(f"{source}: the file lacks the transitions of {agent!r}")
    data, indices, indptr = parts
    if (data.ndim != 1 or indices.shape != data.shape or indptr.shape != (na * n + 1,)
            or indices.dtype.kind not in "iu" or indptr.dtype.kind not in "iu"
            or data.dtype.kind not in "fiu"):  # fmt: skip
        raise ValidationError(f"{source}: transitions of {agent!r} are not a CSR matrix of "
                              f"{na * n} x {n}")  # fmt: skip
    if (
        (indices.size and (indices.min() < 0 or indices.max() >= n))
        or indptr[0] != 0
        or (indptr[-1] != data.size or np.any(np.diff(indptr) < 0))
    ):
        raise ValidationError(f"{source}: transitions of {agent!r} hold column indices or row "
                              f"pointers out of range (n_states {n})")  # fmt: skip
    stacked = sp.csr_matrix((data.astype(np.float64), indices, indptr), shape=(na * n, n))
    model = [stacked[a * n : (a + 1) * n] for a in range(na)]
    _check_model(model, agent, source)
    return model


def _check_agent_arrays(source: Path, a: str, th: np.ndarray, pi: np.ndarray,
                        vis: np.ndarray) -> None:  # fmt: skip
    """One agent's theta ``(N,)`` real, expert policy ``(N,)`` integers in -1..A-1 and
    visits ``(N, A)`` non-negative integers."""
    n = th.shape[0] if th.ndim == 1 else -1
    if n < 1 or pi.shape != (n,) or vis.ndim != 2 or vis.shape[0] != n or vis.shape[1] < 1:
        raise ValidationError(
            f"{source}: agent {a!r} has theta {th.shape}, expert_policy {pi.shape} and "
            f"visits {vis.shape}; expected (N,), (N,) and (N, A)"
        )
    for what, arr, kinds in (("theta", th, "fiu"), ("expert_policy", pi, "iu"),
                             ("visits", vis, "iu")):  # fmt: skip
        if arr.dtype.kind not in kinds:
            raise ValidationError(f"{source}: {what} of agent {a!r} has dtype {arr.dtype}")
    if not np.all(np.isfinite(th)):
        raise ValidationError(f"{source}: theta of agent {a!r} is not finite")
    if pi.min() < -1 or pi.max() >= vis.shape[1]:
        raise ValidationError(
            f"{source}: expert_policy of {a!r} holds {int(pi.min())}..{int(pi.max())}; "
            f"expected -1 (unseen) or an action 0..{vis.shape[1] - 1}"
        )
    if vis.min() < 0:
        raise ValidationError(f"{source}: visits of agent {a!r} are negative")


def save_rewards(path: str | os.PathLike[str], rewards: LearnedRewards) -> Path:
    """Write the rewards (and the models, when kept) as one ``.npz``, atomically."""
    target = Path(path)
    if target.suffix != ".npz":
        target = target.with_name(target.name + ".npz")
    arrays: dict[str, np.ndarray] = {"objective": np.asarray(rewards.objective)}
    for k, agent in enumerate(rewards.agents):
        arrays[f"theta/{agent}"] = rewards.theta[k]
        arrays[f"expert_policy/{agent}"] = rewards.expert_policy[k]
        arrays[f"visits/{agent}"] = rewards.visits[k]
        if rewards.transitions:
            arrays.update(_model_arrays(agent, rewards.transitions[k]))
    meta = {**rewards.meta, "kind": KIND, "agents": list(rewards.agents),
            "models": bool(rewards.transitions)}  # fmt: skip
    return write_archive(target, KIND, meta, arrays)


def load_rewards(path: str | os.PathLike[str]) -> LearnedRewards:
    """Read rewards written by :func:`save_rewards`, checking every array's shape."""
    source = Path(path)
    if source.suffix != ".npz" and source.with_name(source.name + ".npz").is_file():
        source = source.with_name(source.name + ".npz")
    meta, arrays = read_archive(source, KIND)
    names = meta.get("agents")
    if not isinstance(names, list) or not names or not all(isinstance(a, str) for a in names):
        raise ValidationError(f"{source}: the rewards file must name its agents; got {names!r}")
    agents = tuple(names)
    try:
        theta_raw = per_agent(arrays, "theta", agents)
        policy_raw = per_agent(arrays, "expert_policy", agents)
        visits = [np.asarray(v) for v in per_agent(arrays, "visits", agents)]
    except ValidationError as exc:
        raise ValidationError(f"{source}: {exc}") from None
    for a, th, pi, vis in zip(agents, theta_raw, policy_raw, visits, strict=True):
        _check_agent_arrays(source, a, th, pi, vis)
    theta = [np.asarray(t, dtype=np.float64) for t in theta_raw]
    policy = [np.asarray(p, dtype=np.int64) for p in policy_raw]
    objective = np.asarray(arrays.get("objective", np.full(len(agents), np.nan)))
    if objective.shape != (len(agents),) or objective.dtype.kind not in "fiu":
        raise ValidationError(f"{source}: objective must be {len(agents)} numbers")
    models: tuple[Any, ...] = ()
    if meta.get("models"):
        models = tuple(
            _read_model(arrays, a, th.size, vis.shape[1], source)
            for a, th, vis in zip(agents, theta, visits, strict=True)
        )
    return LearnedRewards(agents=agents, theta=tuple(theta), expert_policy=tuple(policy),
                          visits=tuple(visits), objective=objective.astype(np.float64),
                          transitions=models, meta=meta)  # fmt: skip


def reward_summary(theta: np.ndarray, *, zero_tol: float = 1e-6) -> dict[str, float]:
    """Range (max - min) and sparsity (share of ``|theta| <= zero_tol * max(1, max|theta|)``)."""
    th = np.asarray(theta, dtype=np.float64)
    scale = max(1.0, float(np.max(np.abs(th)))) if th.size else 1.0
    return {
        "range": float(np.ptp(th)) if th.size else 0.0,
        "sparsity": float(np.mean(np.abs(th) <= zero_tol * scale)) if th.size else 1.0,
    }


def format_rewards(rewards: LearnedRewards) -> str:
    """A short table: per agent the size, objective, range, sparsity and expert coverage."""
    if rewards.meta.get("method") == "maxent":
        head = "average-reward maximum-entropy IRL (objective: penalised mean log-likelihood)"
    else:
        head = (
            f"regulariser {rewards.meta.get('regularizer')}, lam {rewards.meta.get('lam')}, "
            f"eps {rewards.meta.get('eps')}, theta_max {rewards.meta.get('theta_max')}"
        )
    shown = rewards.meta.get("demonstrations", {}).get("demonstrator")
    if isinstance(shown, dict) and "label" in shown:  # tables of older versions say nothing
        head += f"; learned from {shown['label']}"
    lines = [
        head,
        f"{'agent':<8}{'states':>8}{'actions':>8}{'objective':>12}{'range':>10}{'zeros':>8}"
        f"{'states with expert':>20}",
    ]
    for k, agent in enumerate(rewards.agents):
        s = reward_summary(rewards.theta[k])
        known = int((rewards.expert_policy[k] >= 0).sum())
        n, na = rewards.visits[k].shape
        lines.append(
            f"{agent:<8}{n:>8}{na:>8}{rewards.objective[k]:>12.4g}{s['range']:>10.3g}"
            f"{100 * s['sparsity']:>7.0f}%{known:>13d} / {n}"
        )
    return "\n".join(lines)
