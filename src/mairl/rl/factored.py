"""The factored central controller for the traffic domain.

Each signal i has its own local model ``p_i(s_i' | s_i, a_i)``, bias ``h_i`` and
gain ``rho_i``, learned by H-learning on its own reward ``r_i`` (the IRL
``theta_i`` or the env's per-agent reward). Because state, action and reward
factor per agent, the central controller's weighted argmax

    argmax_a sum_i w_i (r_i(s_i, a_i) + sum_s' p_i(s'|s_i, a_i) h_i(s'))

splits into per-agent argmaxes of ``w_i q_i(s_i, .)``. With ``w_i > 0`` the
greedy choice of agent i does not depend on ``w_i``; under Boltzmann selection
the weight scales that agent's effective temperature (``T / w_i``).

Two interfaces: the ``Controller`` protocol (``reset``, ``act`` over dicts) plus
``observe`` for learning, and an array interface (``act_array``,
``update_array``, ``step_array``, ``update_batch``) straight into the kernels.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from mairl.errors import ValidationError
from mairl.mdp.model import validate_reward
from mairl.rl import kernels as _kernels
from mairl.rl import scalar_kernels as _scalar
from mairl.rl.hlearning import check_weights, model_state_arrays, restore_model_state
from mairl.rl.selection import learner_rng, make_selection
from mairl.rl.tables import TABLE_KEYS, empty_tables, tables_from_transitions

kernels: Any = _kernels  # Numba dispatchers: untyped for mypy
scalar: Any = _scalar


class FactoredController:
    """One local H-learner per agent; joint action = per-agent argmaxes.

    ``agents``: agent names (e.g. ``["S1", ..., "S4"]``) or their number.
    ``theta``: None (learn each agent's reward from the env) or a mapping
    agent -> state reward ``(N,)`` / state-action reward ``(N, A)``.
    ``transitions``: None (learn) or a mapping agent -> ``P`` (A, N, N).
    ``weights``: ``(G,)`` positive (default equal). Selection options as for
    :class:`~mairl.rl.hlearning.VectorHLearner`. ``capacity``: initial successor
    slots per (s, a) (default ``min(N, 16)``), doubled when full.
    """

    def __init__(
        self,
        agents: Sequence[str] | int,
        *,
        n_states: int = 81,
        n_actions: int = 4,
        theta: Mapping[str, object] | None = None,
        transitions: Mapping[str, object] | None = None,
        weights: object | None = None,
        selection: str = "boltzmann",
        temperature: object = 1.0,
        epsilon: object = 0.1,
        gain_step: float = 1.0,
        min_gain_step: float = 0.0,
        initial_reward: float = 0.0,
        capacity: int | None = None,
        seed: int | np.random.Generator | None = None,
    ) -> None:
        names = [f"S{i + 1}" for i in range(agents)] if isinstance(agents, int) else list(agents)
        if not names or len(set(names)) != len(names):
            raise ValidationError(f"agents must be distinct and non-empty; got {names}")
        if not (0.0 <= min_gain_step <= gain_step <= 1.0):
            raise ValidationError(
                f"need 0 <= min_gain_step <= gain_step <= 1; got {min_gain_step}, {gain_step}"
            )
        self.agents = names
        self._index = {a: i for i, a in enumerate(names)}
        g, n, na = len(names), int(n_states), int(n_actions)
        self.n_states, self.n_actions = n, na
        self.selection = make_selection(selection, temperature=temperature, epsilon=epsilon)
        self.rng = learner_rng(seed)
        if transitions is None:
            cap = min(n, 16) if capacity is None else max(1, min(int(capacity), n))
            base = empty_tables(n, na, cap)
            self._t = {k: np.repeat(v[None], g, axis=0) for k, v in base.items()}
        else:
            self._check_keys(transitions, "transitions")
            parts = [
                tables_from_transitions(transitions[a], n_states=n, n_actions=na) for a in names
            ]
            width = max(p["succ"].shape[2] for p in parts)
            self._t = {k: np.stack([_pad(p[k], width) for p in parts]) for k in TABLE_KEYS}
        self.fixed_reward = theta is not None
        if theta is None:
            self._rew = np.full((g, n, na, 1), float(initial_reward))
        else:
            self._check_keys(theta, "theta")
            self._rew = np.stack([validate_reward(theta[a], n, na) for a in names])[..., None]
        self._visits = np.zeros((g, n, na))
        self._h = np.zeros((g, n, 1))
        self._rho = np.zeros(g)
        self._w = check_weights(
            np.full(g, 1.0 / g) if weights is None else weights, g, positive=True
        )
        self._scal = np.tile([float(gain_step), float(min_gain_step)], (g, 1))
        self._flags = np.array([transitions is None, theta is None], dtype=np.bool_)
        self._q = np.empty(2 * na)  # values, then expectations (scalar kernels)
        self.steps = 0
        self._last: tuple[np.ndarray, np.ndarray] | None = None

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
        """Learn from one joint transition (dicts keyed by agent)."""
        obs, nxt = self.obs_array(observations), self.obs_array(next_observations)
        acts = self._dict_array(actions, "actions")
        r = None if rewards is None else self._dict_array(rewards, "rewards", float)
        self.update_array(obs, acts, r, nxt)

    # ---- array interface -----------------------------------------------------
    def obs_array(self, observations: Mapping[str, Any]) -> np.ndarray:
        return self._check_states(self._dict_array(observations, "observations"), "observations")

    def act_array(self, obs: object) -> np.ndarray:
        """``(G,)`` actions for local states ``obs`` (G,)."""
        o = self._check_states(obs, "obs")
        out = np.empty(len(self.agents), dtype=np.int64)
        scalar.f_act(
            o,
            self.rng.random(len(self.agents)),
            self.selection.code,
            self.selection.param(self.steps),
            self._w,
            *self._model(),
            self._q,
            out,
        )
        return out

    def update_array(
        self, obs: object, actions: object, rewards: object | None, next_obs: object
    ) -> None:
        """Per-agent H-learning step; ``rewards`` (G,) or None when theta is given."""
        o, nx = self._check_states(obs, "obs"), self._check_states(next_obs, "next_obs")
        a = self._check_actions(actions)
        r = self._check_rewards(rewards)
        self._observe_from(o, a, r, nx, rewards is not None, 0)
        self.steps += 1

    def step_array(
        self, obs: np.ndarray, actions: np.ndarray, rewards: np.ndarray | None, next_obs: np.ndarray
    ) -> np.ndarray:
        """Fused ``update_array`` + ``act_array(next_obs)`` without input checks.

        Expects int64 ``(G,)`` states/actions and float64 ``(G,)`` rewards (or
        None); this is the fast path for a simulator loop.
        """
        out = np.empty(len(self.agents), dtype=np.int64)
        has_r = rewards is not None
        r: np.ndarray = rewards if rewards is not None else self._rho
        u = self.rng.random(len(self.agents))
        param = self.selection.param(self.steps + 1)
        done = scalar.f_step(
            obs,
            actions,
            r,
            next_obs,
            has_r,
            u,
            self.selection.code,
            param,
            self._w,
            *self._learning(),
            self._q,
            out,
        )
        if done < len(self.agents):  # a successor list was full: grow, finish, then act
            self._grow()
            self._observe_from(obs, actions, r, next_obs, has_r, done)
            scalar.f_act(
                next_obs, u, self.selection.code, param, self._w, *self._model(), self._q, out
            )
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
        for name, arr, hi in (
            ("next_obs", nx, self.n_states),
            ("actions", a, self.n_actions),
            ("obs", o, self.n_states),
        ):
            if arr.shape != o.shape:
                raise ValidationError(f"{name} must have shape {o.shape}; got shape {arr.shape}")
            if arr.size and (arr.min() < 0 or arr.max() >= hi):
                raise ValidationError(f"{name} must be in 0..{hi - 1}")
        if rewards is None:
            self._check_rewards(None)
            r = np.zeros(o.shape)
        else:
            r = np.asarray(rewards, dtype=np.float64)
            if r.shape != o.shape or not np.all(np.isfinite(r)):
                raise ValidationError(
                    f"rewards must be finite with shape {o.shape}; got shape {r.shape}"
                )
        pos, end = 0, o.size
        while True:
            pos = scalar.f_observe_batch(
                o, a, r, nx, rewards is not None, *self._learning(), pos // g, pos % g
            )
            if pos >= end:
                break
            self._grow()
        self.steps += o.shape[0]

    # ---- read-outs -------------------------------------------------------------
    def action_values(self, agent: str | int, state: int) -> np.ndarray:
        """``(A,)`` unweighted ``r_i(s, a) + sum p_i h_i`` of one agent."""
        g = self._index[agent] if isinstance(agent, str) else int(agent)
        q = np.empty(2 * self.n_actions)
        scalar.h1_q(g, int(state), *self._model(), q)
        return q[: self.n_actions].copy()

    def greedy_policy(self) -> dict[str, np.ndarray]:
        """agent -> ``(N,)`` greedy local policy."""
        table = self.greedy_table()
        return {a: table[i] for i, a in enumerate(self.agents)}

    def greedy_table(self) -> np.ndarray:
        """``(G, N)`` greedy local policies, one compiled pass (lowest action on ties)."""
        out = np.empty((len(self.agents), self.n_states), dtype=np.int64)
        scalar.f_greedy(*self._model(), np.empty(2 * self.n_actions), out)
        return out

    @property
    def gain(self) -> np.ndarray:
        """``(G,)`` per-agent gains rho_i."""
        return self._rho.copy()

    @property
    def weighted_gain(self) -> float:
        return float(self._w @ self._rho)

    @property
    def bias(self) -> np.ndarray:
        """``(G, N)`` per-agent biases h_i."""
        return self._h[:, :, 0].copy()

    @property
    def weights(self) -> np.ndarray:
        return self._w.copy()

    def set_weights(self, weights: object) -> None:
        self._w = check_weights(weights, len(self.agents), positive=True)

    def state_dict(self) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        arrays = model_state_arrays(self)
        meta = {
            "class": type(self).__name__,
            "agents": self.agents,
            "shape": [self.n_states, self.n_actions],
            "steps": self.steps,
            "selection": self.selection.to_json(),
            "rng": self.rng.bit_generator.state,
        }
        return arrays, meta

    def load_state_dict(self, arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> None:
        if (
            meta.get("class") != type(self).__name__
            or meta.get("agents") != self.agents
            or list(meta.get("shape", [])) != [self.n_states, self.n_actions]
        ):
            raise ValidationError(
                f"checkpoint is for {meta.get('class')} with agents {meta.get('agents')}; "
                f"this controller has agents {self.agents}"
            )
        restore_model_state(self, arrays, meta)
        self._last = None

    # ---- helpers -----------------------------------------------------------------
    def _observe_from(
        self, o: np.ndarray, a: np.ndarray, r: np.ndarray, nx: np.ndarray, has_r: bool, start: int
    ) -> None:
        g = start
        while True:
            g = scalar.f_observe(o, a, r, nx, has_r, *self._learning(), self._q, g)
            if g >= len(self.agents):
                return
            self._grow()

    def _grow(self) -> None:
        cap = self._t["succ"].shape[3]
        new = min(2 * cap, self.n_states)
        for key in ("succ", "cnt"):
            old = self._t[key]
            wider = np.zeros((*old.shape[:3], new), dtype=old.dtype)
            wider[..., :cap] = old
            self._t[key] = wider

    def _model(self) -> tuple[np.ndarray, ...]:
        """Arrays the action values need: succ, cnt, nsucc, total, rew, h."""
        t = self._t
        return t["succ"], t["cnt"], t["nsucc"], t["total"], self._rew, self._h

    def _learning(self) -> tuple[np.ndarray, ...]:
        """Arrays an update needs, in the kernels' argument order."""
        t = self._t
        return (
            t["succ"],
            t["cnt"],
            t["nsucc"],
            t["total"],
            self._rew,
            self._visits,
            self._h,
            self._rho,
            self._scal,
            self._flags,
        )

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
        if o.min() < 0 or o.max() >= self.n_states:
            raise ValidationError(f"{name} must be in 0..{self.n_states - 1}; got {o.tolist()}")
        return o.astype(np.int64)

    def _check_actions(self, actions: object) -> np.ndarray:
        a = np.asarray(actions)
        g = len(self.agents)
        if (
            a.shape != (g,)
            or not np.issubdtype(a.dtype, np.integer)
            or a.min() < 0
            or (a.max() >= self.n_actions)
        ):
            raise ValidationError(
                f"actions must be {g} integers in 0..{self.n_actions - 1}; got {a.tolist()}"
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
        return r


def _pad(arr: np.ndarray, width: int) -> np.ndarray:
    if arr.ndim < 3 or arr.shape[2] == width:
        return arr
    out = np.zeros((*arr.shape[:2], width), dtype=arr.dtype)
    out[:, :, : arr.shape[2]] = arr
    return out
