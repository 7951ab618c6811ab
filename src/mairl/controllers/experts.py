"""Controllers acting on the local state: decision lists, uniform random, an epsilon-noisy wrapper.

All implement :class:`mairl.controllers.base.Controller`; actions are 0-based phases.
Signals may differ in their number of green phases K (SUMO lights): ``n_actions`` is one
number for every agent or a mapping agent -> K.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from mairl.controllers.base import Controller
from mairl.controllers.decision_list import DecisionList
from mairl.controllers.parser import parse_decision_list
from mairl.envs.traffic.state_codec import N_LEVELS, N_PHASES, encode_levels, n_states
from mairl.errors import ValidationError


def state_index(agent: str, observation: Any, n_phases: int = N_PHASES) -> int:
    """An agent's observation -> state index in ``0 .. 3^K - 1`` (K = ``n_phases``).

    Accepts the ``Discrete(3^K)`` index or the ``MultiDiscrete([3]*K)`` levels ``(K,)``.
    """
    total = n_states(n_phases)
    if type(observation) is int and 0 <= observation < total:  # the env's usual case, fast
        return observation
    arr = np.asarray(observation)
    if not np.issubdtype(arr.dtype, np.integer):
        raise ValidationError(
            f"observation of {agent} must be a state index or {n_phases} levels; "
            f"got {observation!r} with dtype {arr.dtype}, shape {arr.shape}"
        )
    if arr.shape == ():
        index = int(arr)
        if not 0 <= index < total:
            raise ValidationError(f"observation of {agent} must be in 0..{total - 1}; got {index}")
        return index
    if arr.shape == (n_phases,):
        if arr.min() < 0 or arr.max() >= N_LEVELS:
            raise ValidationError(
                f"levels observed by {agent} must be in 0..{N_LEVELS - 1}; got {arr.tolist()}"
            )
        return int(encode_levels(arr))
    raise ValidationError(
        f"observation of {agent} must be a state index or {n_phases} levels; got shape {arr.shape}"
    )


def make_rng(seed: int | np.random.Generator | None) -> np.random.Generator:
    if isinstance(seed, np.random.Generator):
        return seed
    if seed is None or (isinstance(seed, (int, np.integer)) and not isinstance(seed, bool)):
        return np.random.default_rng(seed)
    raise TypeError(f"seed must be an int, a numpy Generator or None; got {seed!r}")


def check_n_actions(n_actions: object) -> int | dict[str, int]:
    """One positive action count for every agent, or a mapping agent -> positive count."""
    if isinstance(n_actions, Mapping):
        if not n_actions:
            raise ValidationError("n_actions must not be an empty mapping")
        return {str(a): int(check_n_actions(k)) for a, k in n_actions.items()}  # type: ignore[call-overload]
    if isinstance(n_actions, bool) or not isinstance(n_actions, (int, np.integer)) or n_actions < 1:
        raise ValidationError(f"n_actions must be a positive integer; got {n_actions!r}")
    return int(n_actions)


def actions_of(n_actions: int | Mapping[str, int], agents: Any) -> np.ndarray:
    """``(G,)`` action counts of ``agents`` (in order) from one count or a mapping."""
    names = list(agents)
    if isinstance(n_actions, Mapping):
        missing = [a for a in names if a not in n_actions]
        if missing:
            raise ValidationError(f"n_actions lacks agents {missing}; has {sorted(n_actions)}")
        return np.array([n_actions[a] for a in names], dtype=np.int64)
    return np.full(len(names), int(n_actions), dtype=np.int64)


def uniform_actions(uniforms: np.ndarray, n_actions: np.ndarray | int) -> np.ndarray:
    """Uniforms in [0, 1) -> uniform integers in ``0 .. n_actions - 1`` (per agent when
    ``n_actions`` is an array; the guard covers rounding)."""
    return np.minimum((uniforms * n_actions).astype(np.int64), np.asarray(n_actions) - 1)


class DecisionListController:
    """Each agent follows its own decision list (parsed text or :class:`DecisionList`).

    ``lists`` maps agent name -> list. Text is parsed for ``n_phases`` phases (one K for
    every agent, or a mapping agent -> K; default 4). ``act`` looks the state up in the
    list's precomputed ``3^K``-entry table; an agent without a list is an error.
    """

    def __init__(
        self,
        lists: Mapping[str, DecisionList | str],
        *,
        n_phases: int | Mapping[str, int] = N_PHASES,
    ) -> None:
        if not isinstance(lists, Mapping) or not lists:
            raise ValidationError(f"lists must be a non-empty mapping agent -> list; got {lists!r}")
        phases = check_n_actions(n_phases)
        parsed: dict[str, DecisionList] = {}
        for agent, rule in lists.items():
            if isinstance(rule, str):
                k = phases.get(agent, N_PHASES) if isinstance(phases, dict) else phases
                rule = parse_decision_list(rule, k)
            if not isinstance(rule, DecisionList):
                raise TypeError(
                    f"decision list of {agent!r} must be text or a DecisionList; got {rule!r}"
                )
            parsed[agent] = rule
        self.lists: dict[str, DecisionList] = parsed
        self._tables = {agent: rule.policy_table() for agent, rule in parsed.items()}
        self._phases = {agent: rule.n_phases for agent, rule in parsed.items()}

    def policy_tables(self) -> dict[str, np.ndarray]:
        """Agent -> 0-based phase per state, shape ``(3^K,)`` (copies): the expert policy."""
        return {agent: table.copy() for agent, table in self._tables.items()}

    def reset(self, *, seed: int | None = None) -> None:
        """Stateless; nothing to forget."""

    def act(
        self, observations: Mapping[str, Any], infos: Mapping[str, Mapping[str, Any]] | None = None
    ) -> dict[str, int]:
        actions = {}
        for agent, obs in observations.items():
            table = self._tables.get(agent)
            if table is None:
                raise ValidationError(
                    f"unknown agent {agent!r}: decision lists exist for {sorted(self._tables)}"
                )
            actions[agent] = int(table[state_index(agent, obs, self._phases[agent])])
        return actions


class RandomController:
    """Uniformly random phase for every agent, from a seeded ``np.random.Generator``;
    ``n_actions``: one count or a mapping agent -> count."""

    def __init__(
        self,
        *,
        n_actions: int | Mapping[str, int] = N_PHASES,
        seed: int | np.random.Generator | None = None,
    ) -> None:
        self.n_actions = check_n_actions(n_actions)
        self.rng = make_rng(seed)

    def reset(self, *, seed: int | None = None) -> None:
        """Reseed when ``seed`` is given; otherwise keep the random stream going."""
        if seed is not None:
            self.rng = make_rng(seed)

    def act(
        self, observations: Mapping[str, Any], infos: Mapping[str, Mapping[str, Any]] | None = None
    ) -> dict[str, int]:
        counts = actions_of(self.n_actions, observations)
        draws = uniform_actions(self.rng.random(len(observations)), counts).tolist()
        return dict(zip(observations, draws, strict=True))


class EpsilonNoisy:
    """With probability ``epsilon`` per agent and step, a uniformly random action replaces the
    wrapped controller's (the random action may coincide with it).

    Used to record demonstrations that also show what non-expert actions do.
    After each ``act``, ``last_random`` maps agent -> whether its action was drawn at random.
    An agent the wrapped controller gives no action (left to the simulator's own program,
    :class:`~mairl.controllers.baselines.SimulatorProgram`) gets one only when it explores.
    """

    def __init__(
        self,
        controller: Controller,
        epsilon: float,
        seed: int | np.random.Generator | None = None,
        *,
        n_actions: int | Mapping[str, int] = N_PHASES,
    ) -> None:
        if not isinstance(controller, Controller):
            raise TypeError(f"controller must implement reset() and act(); got {controller!r}")
        if isinstance(epsilon, bool) or not isinstance(epsilon, (int, float, np.floating)):
            raise TypeError(f"epsilon must be a number in [0, 1]; got {epsilon!r}")
        if not 0.0 <= float(epsilon) <= 1.0:  # also rejects NaN
            raise ValidationError(f"epsilon must be in [0, 1]; got {epsilon!r}")
        self.controller = controller
        self.epsilon = float(epsilon)
        self.n_actions = check_n_actions(n_actions)
        self.rng = make_rng(seed)
        self.last_random: dict[str, bool] = {}

    @property
    def signal_control(self) -> str:
        """Who sets the signals: the wrapped controller's answer (``"agents"`` by default)."""
        return getattr(self.controller, "signal_control", "agents")

    def reset(self, *, seed: int | None = None) -> None:
        """Reset the wrapped controller; reseed this wrapper's noise when ``seed`` is given."""
        if seed is not None:
            self.rng = make_rng(seed)
        self.controller.reset(seed=seed)
        self.last_random = {}

    def act(
        self, observations: Mapping[str, Any], infos: Mapping[str, Mapping[str, Any]] | None = None
    ) -> dict[str, int]:
        chosen = self.controller.act(observations, infos if infos is not None else {})
        # agents the wrapped controller leaves to the simulator (SUMO's own program) get
        # an action only when the draw explores: the env then switches to it
        agents = list(chosen) + [a for a in observations if a not in chosen]
        n = len(agents)
        # Two uniforms per agent every step (explore?, which action), in one call, so that
        # the noise stream does not depend on the wrapped controller's choices.
        u = self.rng.random(2 * n)
        explore = (u[:n] < self.epsilon).tolist()
        random_actions = uniform_actions(u[n:], actions_of(self.n_actions, agents)).tolist()
        self.last_random = dict(zip(agents, explore, strict=True))
        return {
            agent: r if e else int(chosen[agent])
            for agent, e, r in zip(agents, explore, random_actions, strict=True)
            if e or agent in chosen
        }
