"""Model-free average-reward references: R-learning and Differential Q-learning.

- R-learning (Schwartz 1993): ``Q(s,a) += beta (r - rho + max Q(s') - Q(s,a))``;
  on greedy steps ``rho += alpha (r - rho + max Q(s') - max Q(s))``.
- Differential Q-learning (Wan, Naik & Sutton 2021):
  ``delta = r - rbar + max Q(s') - Q(s,a)``, ``Q(s,a) += alpha delta``,
  ``rbar += eta alpha delta``.

Both share the online interface of the H-learners (``act``, ``update``,
``greedy_policy``, ``gain``, ``bias`` = ``max_a Q``) and its action selection.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mairl.errors import ValidationError
from mairl.mdp.model import validate_reward
from mairl.rl import kernels as _kernels
from mairl.rl.hlearning import check_index
from mairl.rl.selection import learner_rng, make_selection

kernels: Any = _kernels  # Numba dispatchers: untyped for mypy


class _TabularQ:
    """Shared state: Q table, gain estimate, selection, RNG, optional fixed reward."""

    def __init__(
        self,
        n_states: int,
        n_actions: int,
        *,
        reward: object | None,
        selection: str,
        temperature: object,
        epsilon: object,
        seed: int | np.random.Generator | None,
    ) -> None:
        if (
            int(n_states) != n_states
            or n_states < 1
            or int(n_actions) != n_actions
            or (n_actions < 1)
        ):
            raise ValidationError(
                f"need positive integer n_states, n_actions; got {n_states!r}, {n_actions!r}"
            )
        self.n_states, self.n_actions = int(n_states), int(n_actions)
        self.selection = make_selection(selection, temperature=temperature, epsilon=epsilon)
        self.rng = learner_rng(seed)
        self.fixed_reward = reward is not None
        self._reward = None if reward is None else validate_reward(reward, n_states, n_actions)
        self._q = np.zeros((self.n_states, self.n_actions))
        self._rho = np.zeros(1)
        self.steps = 0

    def act(self, state: int) -> int:
        s = check_index(state, self.n_states, "state")
        return int(
            kernels.select_action(
                self._q[s], self.selection.code, self.selection.param(self.steps), self.rng.random()
            )
        )

    def _prepare(
        self, state: int, action: int, reward: object, next_state: int
    ) -> tuple[int, int, float, int]:
        s = check_index(state, self.n_states, "state")
        a = check_index(action, self.n_actions, "action")
        s2 = check_index(next_state, self.n_states, "next_state")
        if self._reward is not None:
            return s, a, float(self._reward[s, a]), s2
        if reward is None:
            raise ValidationError("reward=None needs a learner built with a given reward")
        r = float(reward)  # type: ignore[arg-type]
        if not np.isfinite(r):
            raise ValidationError(f"reward must be finite; got {reward!r}")
        return s, a, r, s2

    def greedy_policy(self) -> np.ndarray:
        return np.argmax(self._q, axis=1).astype(np.int64)

    def action_values(self, state: int) -> np.ndarray:
        return self._q[check_index(state, self.n_states, "state")].copy()

    @property
    def gain(self) -> float:
        return float(self._rho[0])

    @property
    def bias(self) -> np.ndarray:
        return self._q.max(axis=1)

    def state_dict(self) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
        meta = {
            "class": type(self).__name__,
            "shape": [self.n_states, self.n_actions],
            "steps": self.steps,
            "selection": self.selection.to_json(),
            "rng": self.rng.bit_generator.state,
        }
        return {"q": self._q.copy(), "rho": self._rho.copy()}, meta

    def load_state_dict(self, arrays: dict[str, np.ndarray], meta: dict[str, Any]) -> None:
        if meta.get("class") != type(self).__name__ or list(meta.get("shape", [])) != [
            self.n_states,
            self.n_actions,
        ]:
            raise ValidationError(f"checkpoint is for {meta.get('class')} {meta.get('shape')}")
        self._q, self._rho = np.array(arrays["q"]), np.array(arrays["rho"])
        self.steps = int(meta["steps"])
        self.rng.bit_generator.state = meta["rng"]


class RLearner(_TabularQ):
    """R-learning with step sizes ``beta`` (values) and ``alpha`` (gain)."""

    def __init__(
        self,
        n_states: int,
        n_actions: int,
        *,
        beta: float = 0.1,
        alpha: float = 0.01,
        reward: object | None = None,
        selection: str = "epsilon",
        temperature: object = 1.0,
        epsilon: object = 0.1,
        seed: int | np.random.Generator | None = None,
    ) -> None:
        for name, v in (("beta", beta), ("alpha", alpha)):
            if not 0.0 < v <= 1.0:
                raise ValidationError(f"{name} must be in (0, 1]; got {v}")
        super().__init__(
            n_states,
            n_actions,
            reward=reward,
            selection=selection,
            temperature=temperature,
            epsilon=epsilon,
            seed=seed,
        )
        self.beta, self.alpha = float(beta), float(alpha)

    def update(self, state: int, action: int, reward: object, next_state: int) -> None:
        s, a, r, s2 = self._prepare(state, action, reward, next_state)
        q = self._q
        max_here = q[s].max()
        greedy = q[s, a] >= max_here
        max_next = q[s2].max()
        q[s, a] += self.beta * (r - self._rho[0] + max_next - q[s, a])
        if greedy:
            self._rho[0] += self.alpha * (r - self._rho[0] + max_next - max_here)
        self.steps += 1


class DifferentialQLearner(_TabularQ):
    """Differential Q-learning with step size ``alpha`` and gain ratio ``eta``."""

    def __init__(
        self,
        n_states: int,
        n_actions: int,
        *,
        alpha: float = 0.1,
        eta: float = 0.1,
        reward: object | None = None,
        selection: str = "epsilon",
        temperature: object = 1.0,
        epsilon: object = 0.1,
        seed: int | np.random.Generator | None = None,
    ) -> None:
        if not 0.0 < alpha <= 1.0:
            raise ValidationError(f"alpha must be in (0, 1]; got {alpha}")
        if not 0.0 < eta or not np.isfinite(eta):
            raise ValidationError(f"eta must be finite and > 0; got {eta}")
        super().__init__(
            n_states,
            n_actions,
            reward=reward,
            selection=selection,
            temperature=temperature,
            epsilon=epsilon,
            seed=seed,
        )
        self.alpha, self.eta = float(alpha), float(eta)

    def update(self, state: int, action: int, reward: object, next_state: int) -> None:
        s, a, r, s2 = self._prepare(state, action, reward, next_state)
        delta = r - self._rho[0] + self._q[s2].max() - self._q[s, a]
        self._q[s, a] += self.alpha * delta
        self._rho[0] += self.eta * self.alpha * delta
        self.steps += 1
