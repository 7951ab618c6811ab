"""A Gymnasium-style simulator of a tabular MDP, and a compiled learn-while-acting loop.

``TabularEnv(P, reward, seed=...)`` steps the chain ``P[a][s, s']`` with rewards
``reward`` ((N,) state or (N, A) state-action; for a vector learner a sequence
of M such arrays). Each step draws exactly one uniform from the env's
generator, which lets :func:`run_compiled` reproduce a Python loop exactly.
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np

from mairl.errors import ValidationError
from mairl.mdp.model import shape_of, validate_transitions
from mairl.rl import kernels as _kernels
from mairl.rl.hlearning import VectorHLearner
from mairl.rl.tables import tables_from_transitions, validate_rewards

kernels: Any = _kernels  # Numba dispatchers: untyped for mypy


class TabularEnv(gym.Env):
    """Simulator of a tabular MDP with the Gymnasium ``reset`` / ``step`` API.

    ``start`` is the initial state (an int) or a distribution ``(N,)``; default
    uniform. ``max_steps`` truncates an episode (None: never). Rewards are
    scalar unless ``n_rewards > 1``, then ``step`` returns an ``(M,)`` array.
    """

    def __init__(
        self,
        P: object,
        reward: object,
        *,
        n_rewards: int = 1,
        start: int | object | None = None,
        max_steps: int | None = None,
        seed: int | None = None,
    ) -> None:
        super().__init__()
        self.P = validate_transitions(P)
        self.n_actions, self.n_states = shape_of(self.P)
        self.n_rewards = int(n_rewards)
        self.reward = validate_rewards(reward, self.n_states, self.n_actions, self.n_rewards)
        tab = tables_from_transitions(self.P, n_states=self.n_states, n_actions=self.n_actions)
        self._succ, self._nsucc = tab["succ"], tab["nsucc"]
        self._cum = np.cumsum(tab["cnt"], axis=2)
        if start is None:
            self._start = np.full(self.n_states, 1.0 / self.n_states)
        elif np.ndim(start) == 0:  # type: ignore[arg-type]
            self._start = np.zeros(self.n_states)
            self._start[int(start)] = 1.0  # type: ignore[call-overload]
        else:
            self._start = np.asarray(start, dtype=np.float64)
            if self._start.shape != (self.n_states,) or abs(self._start.sum() - 1) > 1e-8:
                raise ValidationError(f"start must be a distribution of shape ({self.n_states},)")
        if max_steps is not None and max_steps < 1:
            raise ValidationError(f"max_steps must be >= 1 or None; got {max_steps}")
        self.max_steps = max_steps
        self.observation_space = gym.spaces.Discrete(self.n_states)
        self.action_space = gym.spaces.Discrete(self.n_actions)
        self.rng = np.random.default_rng(seed)
        self.state = 0
        self.elapsed = 0

    def reset(
        self, *, seed: int | None = None, options: dict | None = None
    ) -> tuple[int, dict[str, Any]]:
        super().reset(seed=seed)
        if seed is not None:
            self.rng = np.random.default_rng(seed)
        self.state = int(np.searchsorted(np.cumsum(self._start), self.rng.random(), side="right"))
        self.state = min(self.state, self.n_states - 1)
        self.elapsed = 0
        return self.state, {}

    def step(self, action: int) -> tuple[int, Any, bool, bool, dict[str, Any]]:
        a = int(action)
        if not 0 <= a < self.n_actions:
            raise ValidationError(f"action must be in 0..{self.n_actions - 1}; got {action!r}")
        s = self.state
        k = int(
            np.searchsorted(self._cum[s, a, : self._nsucc[s, a]], self.rng.random(), side="right")
        )
        nxt = int(self._succ[s, a, min(k, self._nsucc[s, a] - 1)])
        r = self.reward[s, a]
        self.state = nxt
        self.elapsed += 1
        truncated = self.max_steps is not None and self.elapsed >= self.max_steps
        reward = float(r[0]) if self.n_rewards == 1 else r.copy()
        return nxt, reward, False, truncated, {}

    def state_dict(self) -> dict[str, Any]:
        return {"state": self.state, "elapsed": self.elapsed, "rng": self.rng.bit_generator.state}

    def load_state_dict(self, data: dict[str, Any]) -> None:
        self.state, self.elapsed = int(data["state"]), int(data["elapsed"])
        self.rng.bit_generator.state = data["rng"]


def run_compiled(learner: VectorHLearner, env: TabularEnv, steps: int) -> dict[str, np.ndarray]:
    """Act and learn for ``steps`` steps inside one compiled loop (no truncation).

    Equivalent, draw for draw, to ``a = learner.act(s); s, r, ... = env.step(a);
    learner.update(s_old, a, r, s)`` in Python. Returns ``states``, ``actions``
    and the weighted ``rewards`` ``w . r`` of each step (length ``steps``).
    """
    if learner.n_states != env.n_states or learner.n_actions != env.n_actions:
        raise ValidationError(
            f"learner is for (N, A) = ({learner.n_states}, {learner.n_actions}); "
            f"env has ({env.n_states}, {env.n_actions})"
        )
    if env.n_rewards != learner.n_rewards and not learner.fixed_reward:
        raise ValidationError(
            f"env has {env.n_rewards} reward component(s); learner needs {learner.n_rewards}"
        )
    env_rew = (
        env.reward
        if env.n_rewards == learner.n_rewards
        else np.zeros((env.n_states, env.n_actions, learner.n_rewards))
    )
    out = {
        "states": np.empty(steps, np.int64),
        "actions": np.empty(steps, np.int64),
        "rewards": np.empty(steps),
    }
    done = 0
    while done < steps:
        count = steps - done
        params = learner.selection.params(learner.steps, count)
        # Draw from copies, then advance the real generators by what was used.
        u_act = _peek(learner.rng, count)
        u_env = _peek(env.rng, count)
        env_part = (
            env.state,
            u_act,
            u_env,
            learner.selection.code,
            params,
            env._succ,
            env._cum,
            env._nsucc,
        )
        outs = (out["states"][done:], out["actions"][done:], out["rewards"][done:])
        ran, state = kernels.run_tabular(*env_part, env_rew, *learner._views, *outs)
        learner.rng.random(ran)
        env.rng.random(ran)
        learner.steps += ran
        env.state, env.elapsed = int(state), env.elapsed + ran
        done += ran
        if done < steps:
            learner._grow()
    if env_rew is not env.reward:
        out["rewards"] = env.reward[out["states"], out["actions"], 0]
    return out


def _peek(rng: np.random.Generator, count: int) -> np.ndarray:
    clone = np.random.Generator(type(rng.bit_generator)())
    clone.bit_generator.state = rng.bit_generator.state
    return clone.random(count)
