"""The factored central controller for the traffic domain (the package's one learner).

Each signal i has its own local model ``p_i(s_i' | s_i, a_i)``, bias ``h_i`` and
gain ``rho_i``, learned by H-learning on its own reward ``r_i`` (the IRL
``theta_i`` or the env's per-agent reward). Because state, action and reward
factor per agent, the central controller's weighted argmax

    argmax_a sum_i w_i (r_i(s_i, a_i) + sum_s' p_i(s'|s_i, a_i) h_i(s'))

splits into per-agent argmaxes of ``w_i q_i(s_i, .)``. With ``w_i > 0`` the
greedy choice of agent i does not depend on ``w_i``; under Boltzmann selection
the weight scales that agent's effective temperature (``T / w_i``).

Agents may differ in size (a SUMO light with K green phases has ``3^K`` states and K
actions): agents of one size share one set of kernel arrays (a *group*), so the
compiled kernels see rectangular arrays; a uniform grid is one group. One generator
draws every agent's uniform per step, in agent order, whatever the grouping.

Two interfaces: the ``Controller`` protocol (``reset``, ``act`` over dicts) plus
``observe`` for learning, and an array interface (``act_array``, ``update_array``,
``step_array``, ``update_batch``) straight into the kernels. Greedy ties go to the lowest
action unless ``tie_break`` says otherwise (:meth:`set_tie_break`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from mairl.data.sizes import AgentSizes
from mairl.errors import ValidationError
from mairl.mdp.model import validate_reward
from mairl.rl import kernels as _kernels
from mairl.rl.hlearning import check_weights, model_state_arrays, restore_model_state
from mairl.rl.selection import learner_rng, make_selection
from mairl.rl.tables import TABLE_KEYS, empty_tables, tables_from_transitions

kernels: Any = _kernels  # Numba dispatchers: untyped for mypy

TIE_BREAKS = ("lowest", "random", "policy")
# The reward penalty of an action that is not allowed: beyond any value difference of rewards
# in [-1, 1] (biases span at most span(theta) / (1 - gamma)), and exp(-FORBIDDEN / T) is 0.
FORBIDDEN = 1e6


@dataclass
class _Group:
    """Kernel arrays of the agents ``idx`` (positions in the controller's agent order), all
    with ``n`` states and ``na`` actions; the attribute names are those of
    :func:`mairl.rl.hlearning.model_state_arrays`."""

    idx: np.ndarray
    n: int
    na: int
    _t: dict[str, np.ndarray]
    _rew: np.ndarray
    _visits: np.ndarray
    _h: np.ndarray
    _rho: np.ndarray
    _w: np.ndarray
    _scal: np.ndarray
    _flags: np.ndarray
    _q: np.ndarray
    steps: int = 0
    rng: Any = None  # restore_model_state sets the controller's RNG state through it

    def model(self) -> tuple[np.ndarray, ...]:
        """What the action values need: succ, cnt, nsucc, total, rew, h and the (unit)
        component weights."""
        t = self._t
        return t["succ"], t["cnt"], t["nsucc"], t["total"], self._rew, self._h, _ones(self._rho)

    def learning(self) -> tuple[np.ndarray, ...]:
        """What an update needs, in the kernels' argument order (one reward per agent)."""
        t = self._t
        return (t["succ"], t["cnt"], t["nsucc"], t["total"], self._rew, self._visits, self._h,
                self._rho[:, None], _ones(self._rho), self._scal, self._flags)  # fmt: skip

    def grow(self) -> None:
        cap = self._t["succ"].shape[3]
        new = min(2 * cap, self.n)
        for key in ("succ", "cnt"):
            old = self._t[key]
            wider = np.zeros((*old.shape[:3], new), dtype=old.dtype)
            wider[..., :cap] = old
            self._t[key] = wider


def _sizes(value: int | Sequence[int] | Mapping[str, int], names: list[str], what: str) -> list:
    if isinstance(value, Mapping):
        missing = [a for a in names if a not in value]
        if missing:
            raise ValidationError(f"{what} lacks agents {missing}; has {sorted(value)}")
        out = [value[a] for a in names]
    elif isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        out = [value] * len(names)
    else:
        out = list(value)  # type: ignore[arg-type]
        if len(out) != len(names):
            raise ValidationError(f"{what} must give one size per agent ({len(names)}); got {out}")
    for a, v in zip(names, out, strict=True):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
            raise ValidationError(f"{what} of agent {a!r} must be an integer >= 1; got {v!r}")
    return [int(v) for v in out]


class FactoredController(AgentSizes):
    """One local H-learner per agent; joint action = per-agent argmaxes.

    ``agents``: agent names (e.g. ``["S1", ..., "S4"]``) or their number.
    ``n_states`` / ``n_actions``: one size for every agent, or one per agent (a sequence in
    agent order or a mapping agent -> size).
    ``theta``: None (learn each agent's reward from the env) or a mapping
    agent -> state reward ``(N_i,)`` / state-action reward ``(N_i, A_i)``.
    ``transitions``: None (learn) or a mapping agent -> ``P`` (A_i, N_i, N_i).
    ``weights``: ``(G,)`` positive (default equal). ``reward_scale``: the env rewards given
    to ``observe`` / ``update_*`` are divided by it (so one temperature means the same for
    the env's vehicle counts and for IRL rewards in ``[-1, 1]``). Selection options as for
    :class:`~mairl.rl.hlearning.VectorHLearner`. ``capacity``: initial successor slots per
    (s, a) (default ``min(N, 16)``), doubled when full.
    ``allowed``: None or agent -> ``(N_i, A_i)`` bool, the actions the agent may take (safe
    improvement over the demonstrations, :mod:`mairl.mdp.safe_improvement`). The others get
    reward ``-FORBIDDEN``, so no greedy or Boltzmann choice and no bias update's max takes
    them; it needs ``theta`` (a learned env reward would overwrite the penalty) and is
    refused with epsilon-greedy selection (its random draws would take them).
    """

    def __init__(
        self,
        agents: Sequence[str] | int,
        *,
        n_states: int | Sequence[int] | Mapping[str, int] = 81,
        n_actions: int | Sequence[int] | Mapping[str, int] = 4,
        theta: Mapping[str, object] | None = None,
        transitions: Mapping[str, object] | None = None,
        weights: object | None = None,
        selection: str = "boltzmann",
        temperature: object = 1.0,
        epsilon: object = 0.1,
        gain_step: float = 1.0,
        min_gain_step: float = 0.0,
        initial_reward: float = 0.0,
        reward_scale: float = 1.0,
        capacity: int | None = None,
        seed: int | np.random.Generator | None = None,
        allowed: Mapping[str, object] | None = None,
    ) -> None:
        names = [f"S{i + 1}" for i in range(agents)] if isinstance(agents, int) else list(agents)
        if not names or len(set(names)) != len(names):
            raise ValidationError(f"agents must be distinct and non-empty; got {names}")
        if not (0.0 <= min_gain_step <= gain_step <= 1.0):
            raise ValidationError(
                f"need 0 <= min_gain_step <= gain_step <= 1; got {min_gain_step}, {gain_step}"
            )
        if not (isinstance(reward_scale, (int, float)) and np.isfinite(reward_scale)) or not (
            reward_scale > 0
        ):
            raise ValidationError(f"reward_scale must be a finite number > 0; got {reward_scale}")
        self.agents = names
        self._index = {a: i for i, a in enumerate(names)}
        self.state_counts = _sizes(n_states, names, "n_states")
        self.action_counts = _sizes(n_actions, names, "n_actions")
        self.reward_scale = float(reward_scale)
        self.selection = make_selection(selection, temperature=temperature, epsilon=epsilon)
        self.rng = learner_rng(seed)
        if theta is not None:
            self._check_keys(theta, "theta")
        if transitions is not None:
            self._check_keys(transitions, "transitions")
        if allowed is not None:
            self._check_keys(allowed, "allowed")
            if theta is None or self.selection.mode == "epsilon":
                raise ValidationError(
                    "allowed actions need a given theta and greedy or Boltzmann selection; got "
                    f"theta={'None' if theta is None else 'given'}, selection "
                    f"{self.selection.mode!r}"
                )
        self.fixed_reward = theta is not None
        w = check_weights(np.full(len(names), 1.0 / len(names)) if weights is None else weights,
                          len(names), positive=True)  # fmt: skip
        shapes: dict[tuple[int, int], list[int]] = {}
        for i, key in enumerate(zip(self.state_counts, self.action_counts, strict=True)):
            shapes.setdefault(key, []).append(i)
        options = (theta, transitions, w, gain_step, min_gain_step, initial_reward, capacity,
                   allowed)  # fmt: skip
        self._groups = [
            self._make_group(np.array(idx, dtype=np.int64), n, na, *options)
            for (n, na), idx in shapes.items()
        ]
        self.steps = 0
        self.tie_break = "lowest"
        self._fallback: dict[str, np.ndarray] = {}
        self._last: tuple[np.ndarray, np.ndarray] | None = None

    def _make_group(
        self, idx, n, na, theta, transitions, w, gain_step, min_gain_step, initial_reward,
        capacity, allowed,
    ) -> _Group:  # fmt: skip
        names = [self.agents[i] for i in idx]
        g = len(names)
        if transitions is None:
            cap = min(n, 16) if capacity is None else max(1, min(int(capacity), n))
            base = empty_tables(n, na, cap)
            t = {k: np.repeat(v[None], g, axis=0) for k, v in base.items()}
        else:
            parts = [tables_from_transitions(transitions[a], n_states=n, n_actions=na)
                     for a in names]  # fmt: skip
            width = max(p["succ"].shape[2] for p in parts)
            t = {k: np.stack([_pad(p[k], width) for p in parts]) for k in TABLE_KEYS}
        if theta is None:
            rew = np.full((g, n, na, 1), float(initial_reward))
        else:
            rew = np.stack([validate_reward(theta[a], n, na) for a in names])[..., None]
        if allowed is not None:
            from mairl.mdp.planning import check_allowed

            ok = np.stack([check_allowed(allowed[a], n, na) for a in names])
            rew = np.where(ok[..., None], rew, rew - FORBIDDEN)
        return _Group(
            idx=idx, n=n, na=na, _t=t, _rew=rew, _visits=np.zeros((g, n, na)),
            _h=np.zeros((g, n, 1)), _rho=np.zeros(g), _w=w[idx].copy(),
            _scal=np.tile([float(gain_step), float(min_gain_step)], (g, 1)),
            _flags=np.array([transitions is None, theta is None], dtype=np.bool_),
            _q=np.empty(2 * na), rng=self.rng,
        )  # fmt: skip

    # ---- Controller protocol -------------------------------------------------
    def reset(self, *, seed: int | None = None) -> None:
        """Forget the pending (observation, action); reseed if ``seed`` is given."""
        if seed is not None:
            self.rng = learner_rng(seed)
        self._last = None

    def act(
        self, observations: Mapping[str, Any], infos: Mapping[str, Any] | None = None
    ) -> dict[str, int]:
        obs = self.obs_array(observations)
        acts = self.act_array(obs)
        self._last = (obs, acts)
        return {a: int(acts[i]) for i, a in enumerate(self.agents)}

    def observe(
        self,
        observations: Mapping[str, Any],
        actions: Mapping[str, Any],
        rewards: Mapping[str, float] | None,
        next_observations: Mapping[str, Any],
        infos: Mapping[str, Any] | None = None,
    ) -> None:
        """Learn from one joint transition (dicts keyed by agent). With rewards given as
        ``theta`` the env's rewards are not read."""
        if not next_observations:
            return
        obs, nxt = self.obs_array(observations), self.obs_array(next_observations)
        acts = self._dict_array(actions, "actions")
        given = rewards is not None and not self.fixed_reward
        r = self._dict_array(rewards, "rewards", float) if given else None  # type: ignore[arg-type]
        self.update_array(obs, acts, r, nxt)

    # ---- array interface -----------------------------------------------------
    def obs_array(self, observations: Mapping[str, Any]) -> np.ndarray:
        return self._check_states(self._dict_array(observations, "observations"), "observations")

    def act_array(self, obs: object) -> np.ndarray:
        """``(G,)`` actions for local states ``obs`` (G,)."""
        o = self._check_states(obs, "obs")
        return self._act(o, self.rng.random(len(self.agents)), self.selection.param(self.steps))

    def _act(self, o: np.ndarray, u: np.ndarray, param: float) -> np.ndarray:
        out = np.empty(len(self.agents), dtype=np.int64)
        for grp in self._groups:
            part = np.empty(grp.idx.size, dtype=np.int64)
            kernels.act(o[grp.idx], u[grp.idx], self.selection.code, param, grp._w,
                        *grp.model(), grp._q, part)  # fmt: skip
            out[grp.idx] = part
        if self.tie_break != "lowest" and self.selection.mode == "greedy":
            self._break_ties(o, out)
        return out

    def update_array(
        self, obs: object, actions: object, rewards: object | None, next_obs: object
    ) -> None:
        """Per-agent H-learning step; ``rewards`` (G,) or None when theta is given."""
        o, nx = self._check_states(obs, "obs"), self._check_states(next_obs, "next_obs")
        a = self._check_actions(actions)
        r = self._check_rewards(rewards)
        for grp in self._groups:
            self._observe_group(grp, o[grp.idx], a[grp.idx], r[grp.idx], nx[grp.idx],
                                rewards is not None, 0)  # fmt: skip
        self.steps += 1

    def step_array(
        self, obs: np.ndarray, actions: np.ndarray, rewards: np.ndarray | None, next_obs: np.ndarray
    ) -> np.ndarray:
        """Fused ``update_array`` + ``act_array(next_obs)`` without input checks.

        Expects int64 ``(G,)`` states/actions and float64 ``(G,)`` rewards (the env's: they
        are divided by ``reward_scale`` here) or None; the fast path for a simulator loop.
        """
        has_r = rewards is not None
        r = rewards / self.reward_scale if has_r and self.reward_scale != 1.0 else rewards
        u = self.rng.random(len(self.agents))
        param = self.selection.param(self.steps + 1)
        if self.tie_break != "lowest" and self.selection.mode == "greedy":
            # ties are broken in Python: learn, then act, with the same draws as the kernel
            for grp in self._groups:
                self._observe_group(grp, obs[grp.idx], actions[grp.idx],
                                    r[grp.idx] if has_r else grp._rho, next_obs[grp.idx],
                                    has_r, 0)  # fmt: skip
            self.steps += 1
            return self._act(next_obs, u, param)
        out = np.empty(len(self.agents), dtype=np.int64)
        for grp in self._groups:
            gi = grp.idx
            part = np.empty(gi.size, dtype=np.int64)
            rr = r[gi] if has_r else grp._rho  # type: ignore[index]
            done = kernels.step(obs[gi], actions[gi], rr[:, None], next_obs[gi], has_r, u[gi],
                                self.selection.code, param, grp._w, *grp.learning(), grp._q,
                                part)  # fmt: skip
            if done < gi.size:  # a successor list was full: grow, finish, then act
                grp.grow()
                self._observe_group(grp, obs[gi], actions[gi], rr, next_obs[gi], has_r, done)
                kernels.act(next_obs[gi], u[gi], self.selection.code, param, grp._w,
                            *grp.model(), grp._q, part)  # fmt: skip
            out[gi] = part
        self.steps += 1
        return out

    def update_batch(
        self, obs: object, actions: object, rewards: object | None, next_obs: object
    ) -> None:
        """``update_array`` over ``T`` joint transitions, arrays ``(T, G)``."""
        o = np.asarray(obs, dtype=np.int64)
        g = len(self.agents)
        if o.ndim != 2 or o.shape[1] != g:
            raise ValidationError(f"obs must have shape (T, {g}); got shape {o.shape}")
        nx = np.asarray(next_obs, dtype=np.int64)
        a = np.asarray(actions, dtype=np.int64)
        for name, arr, hi in (("next_obs", nx, self.state_counts), ("actions", a,
                              self.action_counts), ("obs", o, self.state_counts)):  # fmt: skip
            if arr.shape != o.shape:
                raise ValidationError(f"{name} must have shape {o.shape}; got shape {arr.shape}")
            if arr.size and (arr.min() < 0 or np.any(arr.max(axis=0) >= np.asarray(hi))):
                raise ValidationError(f"{name} must be in 0..size - 1 of each agent ({hi})")
        if rewards is None:
            self._check_rewards(None)
            r = np.zeros(o.shape)
        else:
            r = np.asarray(rewards, dtype=np.float64)
            if r.shape != o.shape or not np.all(np.isfinite(r)):
                raise ValidationError(
                    f"rewards must be finite with shape {o.shape}; got shape {r.shape}"
                )
            r = r / self.reward_scale if self.reward_scale != 1.0 else r
        for grp in self._groups:
            cols = grp.idx
            og, ag, rg, ng = (np.ascontiguousarray(x[:, cols]) for x in (o, a, r, nx))
            k = cols.size
            pos, end = 0, og.size
            while True:
                pos = kernels.observe_batch(og, ag, rg[..., None], ng, rewards is not None,
                                            *grp.learning(), pos // k, pos % k)  # fmt: skip
                if pos >= end:
                    break
                grp.grow()
        self.steps += o.shape[0]

    # ---- acting options --------------------------------------------------------
    def set_temperature(self, temperature: float) -> None:
        """Act (and learn) with Boltzmann selection at ``temperature`` from now on."""
        self.selection = make_selection("boltzmann", temperature=temperature, epsilon=0.0)

    def set_greedy(self) -> None:
        """Act greedily from now on (ties as :meth:`set_tie_break` says)."""
        self.selection = make_selection("greedy", temperature=1.0, epsilon=0.0)

    def set_tie_break(self, rule: str, fallback: Mapping[str, object] | None = None) -> None:
        """Greedy ties: ``"lowest"`` action (the kernels' rule), ``"random"`` (a uniform draw
        among the tied actions) or ``"policy"``: ``fallback[agent][s]`` (e.g. the estimated
        expert policy, ``-1`` where unknown) when it is among them, else a uniform draw."""
        if rule not in TIE_BREAKS:
            raise ValidationError(f"tie_break must be one of {TIE_BREAKS}; got {rule!r}")
        if rule == "policy":
            if fallback is None:
                raise ValidationError("tie_break 'policy' needs a fallback policy per agent")
            self._check_keys(fallback, "fallback")
            table = {}
            for a, n in zip(self.agents, self.state_counts, strict=True):
                arr = np.asarray(fallback[a], dtype=np.int64)
                if arr.shape != (n,):
                    raise ValidationError(
                        f"fallback of {a!r} must have shape ({n},); got {arr.shape}"
                    )
                table[a] = arr
            self._fallback = table
        self.tie_break = rule

    def _break_ties(self, o: np.ndarray, out: np.ndarray) -> None:
        for i, agent in enumerate(self.agents):
            q = self.action_values(i, int(o[i]))
            best = np.flatnonzero(q >= q.max() - 1e-9 * (1.0 + abs(q.max())))
            if best.size < 2:
                continue
            guess = int(self._fallback[agent][o[i]]) if self.tie_break == "policy" else -1
            out[i] = guess if guess in best else int(self.rng.choice(best))

    # ---- read-outs -------------------------------------------------------------
    def _locate(self, agent: str | int) -> tuple[_Group, int]:
        g = self._index[agent] if isinstance(agent, str) else int(agent)
        for grp in self._groups:
            hit = np.flatnonzero(grp.idx == g)
            if hit.size:
                return grp, int(hit[0])
        raise ValidationError(f"no agent {agent!r}")

    def action_values(self, agent: str | int, state: int) -> np.ndarray:
        """``(A_i,)`` unweighted ``r_i(s, a) + sum p_i h_i`` of one agent."""
        grp, k = self._locate(agent)
        q = np.empty(2 * grp.na)
        kernels.values(k, int(state), *grp.model(), q)
        return q[: grp.na].copy()

    def greedy_policy(self) -> dict[str, np.ndarray]:
        """agent -> ``(N_i,)`` greedy local policy (lowest action on ties)."""
        out = {}
        for grp in self._groups:
            table = np.empty((grp.idx.size, grp.n), dtype=np.int64)
            kernels.greedy(*grp.model(), table)
            out.update({self.agents[i]: table[k] for k, i in enumerate(grp.idx)})
        return {a: out[a] for a in self.agents}

    def greedy_table(self) -> np.ndarray:
        """``(G, N)`` greedy local policies of agents of one size (lowest action on ties)."""
        n = self.n_states
        policy = self.greedy_policy()
        return np.stack([policy[a] for a in self.agents]).reshape(len(self.agents), n)

    def _per_agent(self, name: str) -> np.ndarray:
        out = np.empty(len(self.agents))
        for grp in self._groups:
            out[grp.idx] = getattr(grp, name)
        return out

    @property
    def gain(self) -> np.ndarray:
        """``(G,)`` per-agent gains rho_i."""
        return self._per_agent("_rho")

    @property
    def weighted_gain(self) -> float:
        return float(self.weights @ self.gain)

    def biases(self) -> dict[str, np.ndarray]:
        """agent -> ``(N_i,)`` bias h_i."""
        out = {}
        for grp in self._groups:
            out.update({self.agents[i]: grp._h[k, :, 0].copy() for k, i in enumerate(grp.idx)})
        return {a: out[a] for a in self.agents}

    @property
    def bias(self) -> np.ndarray:
        """``(G, N)`` per-agent biases of agents of one size (see :meth:`biases`)."""
        n = self.n_states
        return np.stack(list(self.biases().values())).reshape(len(self.agents), n)

    def set_values(self, biases: Mapping[str, object], gains: Mapping[str, float]) -> None:
        """Start from given biases ``h_i`` ``(N_i,)`` and gains ``rho_i`` (e.g. planned on
        the IRL model); learning goes on from there."""
        self._check_keys(biases, "biases")
        self._check_keys(gains, "gains")
        for grp in self._groups:
            for k, i in enumerate(grp.idx):
                agent = self.agents[i]
                h = np.asarray(biases[agent], dtype=np.float64)
                if h.shape != (grp.n,) or not np.all(np.isfinite(h)):
                    raise ValidationError(f"bias of {agent!r} must be {grp.n} finite numbers")
                grp._h[k, :, 0] = h
                grp._rho[k] = float(gains[agent])

    @property
    def weights(self) -> np.ndarray:
        return self._per_agent("_w")

    def set_weights(self, weights: object) -> None:
        w = check_weights(weights, len(self.agents), positive=True)
        for grp in self._groups:
            grp._w = w[grp.idx].copy()

    def options(self) -> dict[str, Any]:
        """What rebuilds an equal controller (with :meth:`load_state_dict`)."""
        return {
            "agents": self.agents, "n_states": self.state_counts,
            "n_actions": self.action_counts, "reward_scale": self.reward_scale,
            "fixed_reward": self.fixed_reward,
        }  # fmt: skip

    def state_dict(self) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        arrays: dict[str, np.ndarray] = {}
        for k, grp in enumerate(self._groups):
            arrays.update({f"g{k}/{name}": v for name, v in model_state_arrays(grp).items()})
        meta = {
            "class": type(self).__name__,
            **self.options(),
            "groups": [grp.idx.tolist() for grp in self._groups],
            "steps": self.steps,
            "selection": self.selection.to_json(),
            "tie_break": self.tie_break,
            "fallback": {a: v.tolist() for a, v in self._fallback.items()},
            "rng": self.rng.bit_generator.state,
        }
        return arrays, meta

    def load_state_dict(self, arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> None:
        """Restore a :meth:`state_dict`, checking every array against this controller's
        shapes and index ranges (the compiled kernels trust what they are given)."""
        if (
            meta.get("class") != type(self).__name__
            or meta.get("agents") != self.agents
            or list(meta.get("n_states", [])) != self.state_counts
            or list(meta.get("n_actions", [])) != self.action_counts
            or meta.get("groups") != [grp.idx.tolist() for grp in self._groups]
        ):
            raise ValidationError(
                f"checkpoint is for {meta.get('class')} with agents {meta.get('agents')}; "
                f"this controller has agents {self.agents} of other sizes"
            )
        from mairl.rl.tables import check_state_arrays

        for k, grp in enumerate(self._groups):
            prefix = f"g{k}/"
            part = {name[len(prefix) :]: v for name, v in arrays.items() if name.startswith(prefix)}
            check_state_arrays(part, grp.idx.size, grp.n, grp.na, where=f"group {k}")
            grp.rng = self.rng
            restore_model_state(grp, part, {"steps": meta["steps"], "rng": meta["rng"]})
        self.steps = int(meta["steps"])
        from mairl.rl.selection import selection_from_json

        self.selection = selection_from_json(meta["selection"])
        rule = meta.get("tie_break", "lowest")
        self.set_tie_break(rule, meta.get("fallback") if rule == "policy" else None)
        self._last = None

    # ---- helpers -----------------------------------------------------------------
    def _observe_group(self, grp, o, a, r, nx, has_r: bool, start: int) -> None:
        k = start
        while True:
            k = kernels.observe(o, a, r[:, None], nx, has_r, *grp.learning(), grp._q, k)
            if k >= grp.idx.size:
                return
            grp.grow()

    def _check_keys(self, mapping: Mapping[str, object], name: str) -> None:
        missing = [a for a in self.agents if a not in mapping]
        if missing:
            raise ValidationError(f"{name} lacks agents {missing}; has {sorted(mapping)}")

    def _dict_array(self, mapping: Mapping[str, Any], name: str, dtype: type = int) -> np.ndarray:
        if not isinstance(mapping, Mapping):
            raise TypeError(f"{name} must be a dict keyed by agent; got {type(mapping).__name__}")
        self._check_keys(mapping, name)
        return np.array(
            [mapping[a] for a in self.agents], dtype=np.float64 if dtype is float else np.int64
        )

    def _check_states(self, obs: object, name: str) -> np.ndarray:
        o = np.asarray(obs)
        g = len(self.agents)
        if o.shape != (g,) or not np.issubdtype(o.dtype, np.integer):
            raise ValidationError(
                f"{name} must be {g} integer states; got {o.tolist()} of shape {o.shape}"
            )
        if o.min() < 0 or np.any(o >= self.state_counts):
            raise ValidationError(
                f"{name} must be in 0..size - 1 of each agent ({self.state_counts}); "
                f"got {o.tolist()}"
            )
        return o.astype(np.int64)

    def _check_actions(self, actions: object) -> np.ndarray:
        a = np.asarray(actions)
        g = len(self.agents)
        if (
            a.shape != (g,)
            or not np.issubdtype(a.dtype, np.integer)
            or a.min() < 0
            or np.any(a >= self.action_counts)
        ):
            raise ValidationError(
                f"actions must be {g} integers below each agent's count {self.action_counts}; "
                f"got {a.tolist()}"
            )
        return a.astype(np.int64)

    def _check_rewards(self, rewards: object | None) -> np.ndarray:
        g = len(self.agents)
        if rewards is None:
            if not self.fixed_reward:
                raise ValidationError("rewards=None needs a controller built with theta")
            return np.zeros(g)
        r = np.asarray(rewards, dtype=np.float64)
        if r.shape != (g,) or not np.all(np.isfinite(r)):
            raise ValidationError(f"rewards must be {g} finite numbers; got {r.tolist()}")
        return r / self.reward_scale if self.reward_scale != 1.0 else r


def _ones(rho: np.ndarray) -> np.ndarray:
    """Unit component weights ``(G, 1)``: each agent has one reward."""
    return np.ones((rho.shape[0], 1))


def _pad(arr: np.ndarray, width: int) -> np.ndarray:
    if arr.ndim < 3 or arr.shape[2] == width:
        return arr
    out = np.zeros((*arr.shape[:2], width), dtype=arr.dtype)
    out[:, :, : arr.shape[2]] = arr
    return out
