"""The simulator is chosen once, here: the built-in traffic grid or a SUMO scenario.

Everything above this module (demonstrations, IRL, learners, evaluation, the reproduction,
the CLI) works on a :class:`Simulator` and never asks which one it is. A simulator knows
how to make its PettingZoo environment, its agents and their sizes (a signal with K green
phases has ``3^K`` local states and K actions), its experts (the decision lists it
demonstrates with), its baselines by name, which decisions were blocked, and the measures
only it can give at the end of a run (SUMO's trip info).

- :class:`BuiltinGrid`: the Numba grid of :mod:`mairl.envs.traffic` (one step = one
  second; the paper's experts; fixed-time and max-pressure baselines).
- :class:`SumoScenario`: a network of :mod:`mairl.envs.sumo.scenarios` (one step =
  ``delta_time`` seconds; the scenario's decision lists; the network's own fixed-time
  program, SUMO's actuated control and max-pressure). Needs the ``sumo`` extra.

Durations given to a simulator are simulated seconds; :meth:`Simulator.steps` turns them
into environment steps (decisions).
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from mairl.errors import ValidationError

SIMULATORS = ("builtin", "sumo")
# What every simulator runs by name; "learner" needs a file and is built by the caller.
BASE_CONTROLLERS = ("expert", "fixed-time", "max-pressure", "random")


class Simulator:
    """What the pipeline needs of a simulator (see the module docstring)."""

    name: str
    controller_names: tuple[str, ...] = BASE_CONTROLLERS

    @property
    def step_seconds(self) -> int:
        """Simulated seconds of one environment step (one decision)."""
        raise NotImplementedError

    @property
    def default_seconds(self) -> int | None:
        """The scenario's own run length (None: the caller must say)."""
        return None

    def steps(self, seconds: int) -> int:
        """Environment steps in ``seconds`` simulated seconds (at least one)."""
        if isinstance(seconds, bool) or not isinstance(seconds, (int, np.integer)) or seconds < 1:
            raise ValidationError(f"seconds must be a positive integer; got {seconds!r}")
        return max(1, int(seconds) // self.step_seconds)

    @cached_property
    def sizes(self) -> dict[str, tuple[int, int]]:
        """agent -> ``(n_states, n_actions)``, agents in environment order."""
        env = self.make_env(seed=0, seconds=None)
        try:
            return {a: (int(env.observation_space(a).n), int(env.action_space(a).n))
                    for a in env.possible_agents}  # fmt: skip
        finally:
            env.close()

    @property
    def agents(self) -> list[str]:
        return list(self.sizes)

    def n_states(self) -> dict[str, int]:
        return {a: n for a, (n, _) in self.sizes.items()}

    def n_actions(self) -> dict[str, int]:
        return {a: k for a, (_, k) in self.sizes.items()}

    def make_env(self, *, seed: int | None, seconds: int | None, **extra: Any) -> Any:
        raise NotImplementedError

    def expert(self) -> Any:
        """The demonstrator: a decision list per agent."""
        raise NotImplementedError

    def controller(self, name: str, *, seed: int | None = None) -> Any:
        """A baseline or the expert by name (one of :attr:`controller_names`)."""
        raise NotImplementedError

    def env_for(self, controller: Any, *, seed: int | None, seconds: int | None) -> Any:
        """An environment fit for ``controller`` (the simulator's own signal control for
        :class:`~mairl.controllers.baselines.SimulatorProgram`)."""
        return self.make_env(seed=seed, seconds=seconds)

    def factor_structures(self) -> dict[str, Any]:
        """agent -> its factored-state structure: one factor per green phase (L/M/H), the
        action serving that phase or not (:func:`mairl.envs.traffic.state_codec.phase_factors`)."""
        from mairl.envs.traffic.state_codec import phase_factors

        return {a: phase_factors(k) for a, k in self.n_actions().items()}

    def reward_features(self, kind: str = "phase-levels") -> dict[str, np.ndarray]:
        """agent -> its reward features (``theta = Phi w``): ``"phase-levels"``, the
        ``(N, 3K)`` one-hot of each phase's level
        (:func:`~mairl.envs.traffic.state_codec.level_features`), or ``"congestion"``, the
        ``(N, 2)`` phase-blind congestion costs
        (:func:`~mairl.envs.traffic.state_codec.congestion_features`)."""
        from mairl.envs.traffic.state_codec import reward_features

        return {a: reward_features(kind, k) for a, k in self.n_actions().items()}

    def blocked(self, infos: Mapping[str, Mapping[str, Any]]) -> dict[str, bool]:
        """Per agent: its choice at this decision cannot take effect."""
        return {a: bool(info.get("blocked", False)) for a, info in infos.items()}

    def finish(self, env: Any) -> dict[str, float]:
        """End a run; the measures only the simulator has (none by default)."""
        return {}

    def describe(self) -> dict[str, Any]:
        """A JSON-ready description (the ``simulator`` field of results)."""
        raise NotImplementedError

    def label(self) -> str:
        """A short name for tables, e.g. ``builtin 2x2`` or ``sumo grid4x4``."""
        raise NotImplementedError


@dataclass(frozen=True, eq=False)
class BuiltinGrid(Simulator):
    """The built-in R x C grid; ``options`` are simulator options (demand, thresholds, ...);
    ``green_time`` / ``min_green`` (steps) configure the fixed-time and max-pressure
    baselines."""

    grid: tuple[int, int] = (2, 2)
    options: Mapping[str, Any] = field(default_factory=dict)
    green_time: int = 10
    min_green: int = 5
    name: str = "builtin"

    def __post_init__(self) -> None:
        rows, cols = self.grid
        for what, v in (("rows", rows), ("cols", cols)):
            if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 1:
                raise ValidationError(f"grid {what} must be a positive integer; got {v!r}")
        clash = sorted({"rows", "cols", "seed"} & set(self.options))
        if clash:
            raise ValidationError(
                f"simulator options {clash} are set by the command (--grid, --seed)"
            )

    @property
    def step_seconds(self) -> int:
        return int(self.options.get("decision_interval", 1))

    @cached_property
    def sizes(self) -> dict[str, tuple[int, int]]:
        from mairl.envs.traffic.state_codec import N_PHASES, N_STATES

        rows, cols = self.grid
        return {f"S{i + 1}": (N_STATES, N_PHASES) for i in range(rows * cols)}

    def make_env(self, *, seed: int | None, seconds: int | None, **extra: Any) -> Any:
        from mairl.envs.traffic import parallel_env

        options = dict(self.options)
        if seconds is not None:
            options.setdefault("horizon", int(seconds))
        return parallel_env(rows=self.grid[0], cols=self.grid[1], seed=seed, **extra, **options)

    def expert(self) -> Any:
        from mairl.controllers import DecisionListController, paper_experts

        return DecisionListController(paper_experts(*self.grid))

    def controller(self, name: str, *, seed: int | None = None) -> Any:
        from mairl import controllers

        if name == "expert":
            return self.expert()
        if name == "fixed-time":  # green_time is in seconds; the controller counts decisions
            return controllers.FixedTimeController(
                max(1, round(self.green_time / self.step_seconds))
            )
        if name == "max-pressure":
            return controllers.MaxPressureController(min_green=self.min_green)
        if name == "random":
            return controllers.RandomController(seed=seed)
        raise ValidationError(
            f"controller must be one of {list(self.controller_names)}; got {name!r}"
        )

    def describe(self) -> dict[str, Any]:
        return {"name": self.name, "grid": f"{self.grid[0]}x{self.grid[1]}",
                "options": dict(self.options), "step_seconds": self.step_seconds}  # fmt: skip

    def label(self) -> str:
        return f"builtin {self.grid[0]}x{self.grid[1]}"


@dataclass(frozen=True, eq=False)
class SumoScenario(Simulator):
    """A SUMO scenario by name (built with ``scenario_seed``); ``options`` override the
    env's defaults (``delta_time``, ``yellow_time``, ``min_green``, ``thresholds``, ...)."""

    scenario: str = "grid2x2"
    options: Mapping[str, Any] = field(default_factory=dict)
    scenario_seed: int = 0
    name: str = "sumo"
    controller_names: tuple[str, ...] = (*BASE_CONTROLLERS, "actuated")

    def __post_init__(self) -> None:
        clash = sorted({"seed", "signal_control", "tripinfo_file"} & set(self.options))
        if clash:
            raise ValidationError(f"simulator options {clash} are set by the command")

    @cached_property
    def _scenario(self) -> Any:
        try:
            from mairl.envs.sumo.scenarios import get_scenario
        except ImportError as exc:  # pragma: no cover - depends on the environment
            raise ImportError(
                f"SUMO needs the sumo extra: pip install 'mairl[sumo]' ({exc})"
            ) from exc
        return get_scenario(self.scenario, seed=self.scenario_seed)

    @cached_property
    def _env_kwargs(self) -> dict[str, Any]:
        return {**self._scenario.env_kwargs(), **dict(self.options)}

    @property
    def step_seconds(self) -> int:
        from mairl.envs.sumo.protocols import get_protocol, network_name

        kwargs = self._env_kwargs  # no delta_time given: the env's protocol decides
        network = network_name(kwargs["net_file"])
        protocol = get_protocol(kwargs.get("protocol", "mairl"), network=network)
        return int(kwargs.get("delta_time") or protocol.delta_time)

    @property
    def default_seconds(self) -> int | None:
        return int(self._env_kwargs["horizon"])

    def make_env(self, *, seed: int | None, seconds: int | None, **extra: Any) -> Any:
        from mairl.envs.sumo import SumoTrafficEnv

        kwargs = dict(self._env_kwargs)
        if seconds is not None:
            kwargs["horizon"] = int(seconds)
        return SumoTrafficEnv(**kwargs, seed=seed, **extra)

    def env_for(self, controller: Any, *, seed: int | None, seconds: int | None) -> Any:
        # trip info is what SUMO reports delay from; each run writes its own file
        folder = tempfile.mkdtemp(prefix="mairl-sumo-run-")
        mode = getattr(controller, "signal_control", "agents")
        return self.make_env(seed=seed, seconds=seconds, signal_control=mode,
                             tripinfo_file=Path(folder) / "trips.xml")  # fmt: skip

    def finish(self, env: Any) -> dict[str, float]:
        import shutil

        from mairl.envs.sumo.measures import read_tripinfo, trip_measures

        env.close()  # SUMO writes the trip info when the simulation ends
        path = getattr(env, "tripinfo_file", None)
        if path is None:
            return {}
        try:
            return trip_measures(read_tripinfo(path))
        finally:
            shutil.rmtree(Path(path).parent, ignore_errors=True)

    def expert(self) -> Any:
        from mairl.controllers import DecisionListController
        from mairl.envs.sumo.scenarios import priority_list_text

        phases = self.n_actions()
        lists = {a: self._scenario.experts.get(a) or priority_list_text(list(range(k)))
                 for a, k in phases.items()}  # fmt: skip
        return DecisionListController(lists, n_phases=phases)

    def controller(self, name: str, *, seed: int | None = None) -> Any:
        from mairl import controllers

        if name == "expert":
            return self.expert()
        if name == "fixed-time":
            return controllers.SimulatorProgram("program")
        if name == "actuated":
            return controllers.SimulatorProgram("actuated")
        if name == "max-pressure":  # the env holds the minimum green itself
            return controllers.MaxPressureController(min_green=0)
        if name == "random":
            return controllers.RandomController(n_actions=self.n_actions(), seed=seed)
        raise ValidationError(
            f"controller must be one of {list(self.controller_names)}; got {name!r}"
        )

    def describe(self) -> dict[str, Any]:
        return {"name": self.name, "scenario": self.scenario, "options": dict(self.options),
                "scenario_seed": self.scenario_seed, "step_seconds": self.step_seconds}  # fmt: skip

    def label(self) -> str:
        return f"sumo {self.scenario}"


def make_simulator(
    name: str = "builtin",
    *,
    grid: tuple[int, int] = (2, 2),
    scenario: str = "grid2x2",
    options: Mapping[str, Any] | None = None,
    seed: int = 0,
    green_time: int = 10,
    min_green: int = 5,
) -> Simulator:
    """The simulator by name: ``builtin`` (``grid``, baselines' ``green_time`` /
    ``min_green``) or ``sumo`` (``scenario``, generated with ``seed``)."""
    if name == "builtin":
        return BuiltinGrid(tuple(grid), dict(options or {}), green_time, min_green)  # type: ignore[arg-type]
    if name == "sumo":
        return SumoScenario(scenario, dict(options or {}), int(seed))
    raise ValidationError(f"simulator must be one of {list(SIMULATORS)}; got {name!r}")


def window_steps(sim: Simulator, seconds: int) -> int:
    """A window of ``seconds`` in environment steps (at least one)."""
    return max(1, math.floor(seconds / sim.step_seconds + 1e-9))
