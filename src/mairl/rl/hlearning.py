"""Model-based average-reward learners: H-learning and vector H-learning.

``VectorHLearner`` implements eqs. (4)-(6) of the seed paper (vector bias
``h[s] in R^M`` and gain ``rho in R^M``, actions chosen by
``argmax_a w . (r^a(s) + sum_s' p(s'|s,a) h(s'))``); ``HLearner`` is its
single-reward case, eqs. (2)-(3) (Tadepalli & Ok 1998). The transition model is
learned from counts unless ``transitions`` (``P[a]`` matrices, dense ``(A, N, N)``
or a list of CSR) is given; rewards are learned as running averages unless
``reward`` is given (state rewards ``(N,)``, e.g. an IRL theta, or ``(N, A)``),
in which case ``update`` may be called with ``reward=None``.

A pair (s, a) never tried counts as a self-loop with reward ``initial_reward``
(or the given reward): with ``initial_reward`` above the gain this is optimism
that makes the greedy learner try it.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from mairl.errors import ValidationError
from mairl.rl import kernels as _kernels
from mairl.rl.selection import learner_rng, make_selection
from mairl.rl.tables import (
    TABLE_KEYS,
    empty_tables,
    grow,
    tables_from_transitions,
    tables_to_dense,
    validate_rewards,
)

STATE_KEYS = (*TABLE_KEYS, "rew", "visits", "h", "rho", "w", "scal", "flags")


def model_state_arrays(learner: Any) -> dict[str, np.ndarray]:
    """Copies of the arrays of :data:`STATE_KEYS` of an H-learner or factored controller
    (what :func:`restore_model_state` reads back)."""
    arrays = {k: v.copy() for k, v in learner._t.items()}
    arrays.update(
        rew=learner._rew.copy(),
        visits=learner._visits.copy(),
        h=learner._h.copy(),
        rho=learner._rho.copy(),
        w=learner._w.copy(),
        scal=learner._scal.copy(),
        flags=learner._flags.copy(),
    )
    return arrays


def restore_model_state(learner: Any, arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> None:
    """Copy the arrays of :data:`STATE_KEYS`, the step count and the RNG state of a
    checkpoint into an H-learner or factored controller (shape already checked)."""
    missing = [k for k in STATE_KEYS if k not in arrays]
    if missing:
        raise ValidationError(f"checkpoint arrays lack {missing}")
    learner._t = {k: np.array(arrays[k]) for k in TABLE_KEYS}
    learner._rew, learner._visits = np.array(arrays["rew"]), np.array(arrays["visits"])
    learner._h, learner._rho = np.array(arrays["h"]), np.array(arrays["rho"])
    learner._w, learner._scal = np.array(arrays["w"]), np.array(arrays["scal"])
    learner._flags = np.array(arrays["flags"], dtype=np.bool_)
    learner.steps = int(meta["steps"])
    learner.rng.bit_generator.state = meta["rng"]


kernels: Any = _kernels  # Numba dispatchers: untyped for mypy


_ONE = np.ones(1)  # the selection weight of a single learner


def check_weights(weights: object, n_rewards: int, *, positive: bool = False) -> np.ndarray:
    w = np.asarray(weights, dtype=np.float64)
    if w.shape != (n_rewards,):
        raise ValidationError(f"weights must have shape ({n_rewards},); got shape {w.shape}")
    if not np.all(np.isfinite(w)):
        raise ValidationError(f"weights must be finite; got {w.tolist()}")
    if positive and np.any(w <= 0):
        raise ValidationError(f"weights must be > 0; got {w.tolist()}")
    return w


def check_index(value: object, size: int, name: str) -> int:
    try:
        i = int(value)  # type: ignore[call-overload]
    except (TypeError, ValueError):
        raise ValidationError(
            f"{name} must be an integer in 0..{size - 1}; got {value!r}"
        ) from None
    if i != value or not 0 <= i < size:
        raise ValidationError(f"{name} must be an integer in 0..{size - 1}; got {value!r}")
    return i


class VectorHLearner:
    """Vector-based H-learning over M reward components (one per agent).

    Parameters: ``n_rewards`` M; ``weights`` (M,) (default equal, 1/M);
    ``reward`` given rewards (M arrays of shape (N,) or (N, A), or an (M, N) /
    (M, N, A) array) or None to learn them; ``transitions`` a given model or None;
    ``selection`` "greedy" | "epsilon" | "boltzmann" with ``temperature`` /
    ``epsilon`` a number, a :class:`~mairl.rl.schedules.Schedule` or a callable
    ``step -> value``; ``gain_step`` the initial gain step size alpha, decayed as
    ``alpha / (1 + alpha)`` on greedy steps down to ``min_gain_step``.
    """

    def __init__(
        self,
        n_states: int,
        n_actions: int,
        n_rewards: int = 1,
        *,
        weights: object | None = None,
        reward: object | None = None,
        transitions: object | None = None,
        selection: str = "boltzmann",
        temperature: object = 1.0,
        epsilon: object = 0.1,
        gain_step: float = 1.0,
        min_gain_step: float = 0.0,
        initial_reward: float = 0.0,
        capacity: int | None = None,
        seed: int | np.random.Generator | None = None,
    ) -> None:
        for name, v in (("n_states", n_states), ("n_actions", n_actions), ("n_rewards", n_rewards)):
            if int(v) != v or v < 1:
                raise ValidationError(f"{name} must be a positive integer; got {v!r}")
        if not (0.0 <= min_gain_step <= gain_step <= 1.0):
            raise ValidationError(
                f"need 0 <= min_gain_step <= gain_step <= 1; got {min_gain_step}, {gain_step}"
            )
        if not np.isfinite(initial_reward):
            raise ValidationError(f"initial_reward must be finite; got {initial_reward}")
        self.n_states, self.n_actions = int(n_states), int(n_actions)
        self.n_rewards = int(n_rewards)
        self.selection = make_selection(selection, temperature=temperature, epsilon=epsilon)
        self.rng = learner_rng(seed)
        n, a, m = self.n_states, self.n_actions, self.n_rewards
        if transitions is None:
            cap = capacity if capacity is not None else min(n, 16)
            self._t = empty_tables(n, a, max(1, min(int(cap), n)))
        else:
            self._t = tables_from_transitions(transitions, n_states=n, n_actions=a)
        self.fixed_reward = reward is not None
        if reward is None:
            self._rew = np.full((n, a, m), float(initial_reward))
        else:
            self._rew = validate_rewards(reward, n, a, m)
        self._visits = np.zeros((n, a))
        self._h = np.zeros((n, m))
        self._rho = np.zeros(m)
        self._w = check_weights(np.full(m, 1.0 / m) if weights is None else weights, m)
        self._scal = np.array([float(gain_step), float(min_gain_step)])
        self._flags = np.array([transitions is None, reward is None], dtype=np.bool_)
        self._ev = np.zeros(m)  # the reward of an update with a given reward (unused)
        self._q = np.empty(a * (1 + m))  # the kernels' scratch: values, then expectations
        self.steps = 0
        self._refresh_views()

    # ---- the online interface -------------------------------------------------
    def action_values(self, state: int) -> np.ndarray:
        """``(A,)`` weighted right-hand sides ``w . (r^a(s) + sum p h)``."""
        s = check_index(state, self.n_states, "state")
        q = np.empty(self.n_actions * (1 + self.n_rewards))
        v = self._views
        kernels.values(0, s, *v[:4], v[4], v[6], v[8], q)
        return q[: self.n_actions]

    def act(self, state: int) -> int:
        """Choose an action in ``state`` (draws one uniform from the learner's RNG)."""
        s = check_index(state, self.n_states, "state")
        sel, u = self.selection, self.rng.random()
        v = self._views
        out = np.empty(1, dtype=np.int64)
        kernels.act(np.array([s]), np.array([u]), sel.code, sel.param(self.steps), _ONE,
                    *v[:4], v[4], v[6], v[8], self._q, out)  # fmt: skip
        return int(out[0])

    def update(self, state: int, action: int, reward: object, next_state: int) -> None:
        """Learn from one transition; ``reward`` (M,) may be None when rewards are given."""
        s = check_index(state, self.n_states, "state")
        a = check_index(action, self.n_actions, "action")
        s2 = check_index(next_state, self.n_states, "next_state")
        r = self._reward_vector(reward)
        self._observe(s, a, r, s2, reward is not None)
        self.steps += 1

    def update_batch(
        self, states: object, actions: object, rewards: object, next_states: object
    ) -> None:
        """Apply ``update`` to arrays of T transitions in one compiled call.

        ``rewards`` is ``(T,)`` / ``(T, M)`` or None (given rewards).
        """
        s = self._index_array(states, self.n_states, "states")
        a = self._index_array(actions, self.n_actions, "actions", s.shape[0])
        s2 = self._index_array(next_states, self.n_states, "next_states", s.shape[0])
        if rewards is None:
            if not self.fixed_reward:
                raise ValidationError("rewards=None needs a learner built with a given reward")
            r = np.zeros((s.shape[0], self.n_rewards))
        else:
            r = np.asarray(rewards, dtype=np.float64).reshape(s.shape[0], -1)
            if r.shape[1] != self.n_rewards or not np.all(np.isfinite(r)):
                raise ValidationError(
                    f"rewards must be finite with shape ({s.shape[0]}, {self.n_rewards}); "
                    f"got shape {np.asarray(rewards).shape}"
                )
        has_r = rewards is not None
        obs, acts, nxt = s[:, None], a[:, None], s2[:, None]
        rs = r[:, None, :]
        pos = 0
        while True:
            pos = kernels.observe_batch(obs, acts, rs, nxt, has_r, *self._views, pos, 0)
            if pos >= s.shape[0]:
                break
            self._grow()
        self.steps += s.shape[0]

    def greedy_policy(self) -> np.ndarray:
        """``(N,)`` int64 greedy action of every state (ties to the lowest index)."""
        return np.array([int(np.argmax(self.action_values(s))) for s in range(self.n_states)])

    @property
    def gain(self) -> np.ndarray:
        """``(M,)`` gain estimate rho, one component per reward."""
        return self._rho.copy()

    @property
    def weighted_gain(self) -> float:
        return float(self._w @ self._rho)

    @property
    def bias(self) -> np.ndarray:
        """``(N, M)`` bias estimate h."""
        return self._h.copy()

    @property
    def weights(self) -> np.ndarray:
        return self._w.copy()

    def set_weights(self, weights: object) -> None:
        """Change the weight vector (e.g. between episodes)."""
        self._w = check_weights(weights, self.n_rewards)
        self._refresh_views()

    def model(self) -> np.ndarray:
        """The current transition model as dense ``(A, N, N)`` (untried pairs self-loop)."""
        return tables_to_dense(self._t)

    @property
    def rewards(self) -> np.ndarray:
        """``(N, A, M)`` reward estimates (or the given rewards)."""
        return self._rew.copy()

    # ---- checkpoints -----------------------------------------------------------
    def state_dict(self) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        """``(arrays, metadata)``: everything needed to resume, JSON-safe metadata."""
        arrays = model_state_arrays(self)
        meta = {
            "class": type(self).__name__,
            "shape": [self.n_states, self.n_actions, self.n_rewards],
            "steps": self.steps,
            "selection": self.selection.to_json(),
            "rng": self.rng.bit_generator.state,
        }
        return arrays, meta

    def load_state_dict(self, arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> None:
        """Restore a state saved by :meth:`state_dict` into a learner of the same shape."""
        shape = [self.n_states, self.n_actions, self.n_rewards]
        if meta.get("class") != type(self).__name__ or list(meta.get("shape", [])) != shape:
            raise ValidationError(
                f"checkpoint is for {meta.get('class')} of shape {meta.get('shape')}; "
                f"this learner is {type(self).__name__} of shape {shape}"
            )
        restore_model_state(self, arrays, meta)
        self._refresh_views()

    # ---- helpers ----------------------------------------------------------------
    def _reward_vector(self, reward: object) -> np.ndarray:
        if self.fixed_reward:
            return self._ev  # the given reward is used; the kernel ignores this
        if reward is None:
            raise ValidationError("reward=None needs a learner built with a given reward")
        r = np.asarray(reward, dtype=np.float64).reshape(-1)
        if r.shape != (self.n_rewards,) or not np.all(np.isfinite(r)):
            raise ValidationError(
                f"reward must be finite with shape ({self.n_rewards},); "
                f"got {np.asarray(reward).tolist()} of shape {np.asarray(reward).shape}"
            )
        return r

    def _index_array(
        self, values: object, size: int, name: str, length: int | None = None
    ) -> np.ndarray:
        arr = np.asarray(values)
        if arr.ndim != 1 or (length is not None and arr.shape[0] != length):
            want = f"({length},)" if length is not None else "(T,)"
            raise ValidationError(f"{name} must have shape {want}; got shape {arr.shape}")
        if arr.size and (arr.min() < 0 or arr.max() >= size):
            raise ValidationError(
                f"{name} must be in 0..{size - 1}; got range {arr.min()}..{arr.max()}"
            )
        return arr.astype(np.int64)

    def _grow(self) -> None:
        cap = self._t["succ"].shape[2]
        self._t = grow(self._t, min(2 * cap, self.n_states))
        self._refresh_views()

    def _model(self) -> tuple[np.ndarray, ...]:
        t = self._t
        return t["succ"], t["cnt"], t["nsucc"], t["total"], self._rew

    def _observe(self, s: int, a: int, r: np.ndarray, s2: int, has_r: bool) -> None:
        """One update through the kernels (growing the successor lists when full)."""
        obs, acts, nxt = np.array([s]), np.array([a]), np.array([s2])
        # observe returns the one agent's index (0) when its successor list was full, else 1.
        while kernels.observe(obs, acts, r[None], nxt, has_r, *self._views, self._q, 0) == 0:
            self._grow()

    def _refresh_views(self) -> None:
        # The kernels take arrays with a leading agent axis: this learner is one agent.
        t = self._t
        self._views = (
            t["succ"][None],
            t["cnt"][None],
            t["nsucc"][None],
            t["total"][None],
            self._rew[None],
            self._visits[None],
            self._h[None],
            self._rho[None],
            self._w[None],
            self._scal[None],
            self._flags,
        )


class HLearner(VectorHLearner):
    """H-learning (eqs. 2-3) with a scalar reward; see :class:`VectorHLearner`.

    ``reward`` may be a state reward ``(N,)`` (e.g. the IRL theta) or ``(N, A)``.
    ``gain`` is a float and ``bias`` an ``(N,)`` array.
    """

    def __init__(
        self, n_states: int, n_actions: int, *, reward: object | None = None, **kwargs: Any
    ) -> None:
        if "weights" in kwargs or "n_rewards" in kwargs:
            raise TypeError("HLearner has a single reward; use VectorHLearner for weights")
        super().__init__(n_states, n_actions, 1, reward=reward, weights=[1.0], **kwargs)

    def update(self, state: int, action: int, reward: object, next_state: int) -> None:
        """Learn from one transition; ``reward`` is a float (or None when given)."""
        s = check_index(state, self.n_states, "state")
        a = check_index(action, self.n_actions, "action")
        s2 = check_index(next_state, self.n_states, "next_state")
        if reward is None:
            if not self.fixed_reward:
                raise ValidationError("reward=None needs a learner built with a given reward")
            r = 0.0
        elif self.fixed_reward:
            r = 0.0  # the given reward is used
        else:
            r = float(reward)  # type: ignore[arg-type]
            if not math.isfinite(r):
                raise ValidationError(f"reward must be finite; got {reward!r}")
        self._observe(s, a, np.array([r]), s2, reward is not None)
        self.steps += 1

    @property
    def gain(self) -> float:  # type: ignore[override]
        return float(self._rho[0])

    @property
    def bias(self) -> np.ndarray:
        return self._h[:, 0].copy()

    def set_weights(self, weights: object) -> None:
        raise TypeError("HLearner has a single reward; use VectorHLearner for weights")
