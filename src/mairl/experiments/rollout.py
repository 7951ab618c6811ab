"""Running controllers on the traffic grid and recording what happens.

One function, :func:`run_controller`, drives a PettingZoo parallel env with any
:class:`mairl.experts.base.Controller` for a number of steps and returns a
:class:`RunRecord` of network measures per step (and, on request, every agent's
``(state, action, next_state)`` tuples). A controller that also has
``observe(observations, actions, rewards, next_observations, infos)`` (an online
learner) is told every transition. Episodes that end (truncation at the env's
horizon) are reset and counted in ``episode``.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from mairl.errors import ValidationError

BACKENDS = ("builtin",)
CONTROLLERS = ("expert", "fixed-time", "max-pressure", "random", "learner")
LABELS = {
    "expert": "expert (decision lists)",
    "fixed-time": "fixed-time",
    "max-pressure": "max-pressure",
    "random": "random",
    "learner": "learner (IRL reward, H-learning)",
    "learner-greedy": "learner, greedy selection",
    "true-reward": "H-learning, true reward",
}


def make_env(
    *,
    grid: tuple[int, int] = (2, 2),
    seed: int | None = None,
    backend: str = "builtin",
    env_options: Mapping[str, Any] | None = None,
    horizon: int | None = None,
    render_mode: str | None = None,
) -> Any:
    """The traffic grid as a PettingZoo ``ParallelEnv``.

    ``env_options`` are keyword options of the simulator (demand, thresholds, ...);
    ``horizon`` (steps per episode) is set unless ``env_options`` already has one.
    """
    if backend not in BACKENDS:
        raise ValidationError(f"backend must be one of {list(BACKENDS)}; got {backend!r}")
    from mairl.envs.traffic import parallel_env

    options = dict(env_options or {})
    if horizon is not None:
        options.setdefault("horizon", int(horizon))
    kwargs: dict[str, Any] = {}
    if render_mode is not None:
        kwargs["render_mode"] = render_mode
    return parallel_env(rows=grid[0], cols=grid[1], seed=seed, **kwargs, **options)


def make_controller(
    name: str,
    *,
    grid: tuple[int, int] = (2, 2),
    seed: int | None = None,
    learner: Any = None,
    green_time: int = 10,
    min_green: int = 5,
) -> Any:
    """A controller by name: ``expert``, ``fixed-time``, ``max-pressure``, ``random`` or
    ``learner`` (``learner`` is then a loaded learner or a path to a saved one).

    ``green_time``: steps per phase of fixed-time; ``min_green``: steps max-pressure holds
    a phase before it may switch (the simulator charges lost time on every switch)."""
    from mairl import experts

    if name == "expert":
        return experts.DecisionListController(experts.paper_experts(*grid))
    if name == "fixed-time":
        return experts.FixedTimeController(green_time)
    if name == "max-pressure":
        return experts.MaxPressureController(min_green=min_green)
    if name == "random":
        return experts.RandomController(seed=seed)
    if name == "learner":
        if learner is None:
            raise ValidationError("controller 'learner' needs a saved learner (--learner FILE)")
        if isinstance(learner, str) or hasattr(learner, "__fspath__"):
            from mairl.experiments.training import load_learner

            return load_learner(learner)
        return learner
    raise ValidationError(f"controller must be one of {list(CONTROLLERS)}; got {name!r}")


@dataclass
class RunRecord:
    """Measures of one run of ``T`` steps on ``M`` agents.

    Per step ``(T,)``: ``waiting`` (vehicles queued at all stop lines),
    ``in_network``, ``throughput`` (vehicles that left). ``agent_waiting`` ``(T, M)``.
    ``travel_time`` / ``delay``: mean over finished trips (seconds; ``None`` if none
    finished). ``tuples`` (when recorded): ``state``, ``action``, ``next_state``
    ``(T, M)`` int, ``counts`` ``(T, M, 4)``, ``random`` ``(T, M)`` bool (the action
    was an exploratory draw), ``episode`` and ``step`` ``(T,)``.
    """

    agents: tuple[str, ...]
    waiting: np.ndarray
    in_network: np.ndarray
    throughput: np.ndarray
    agent_waiting: np.ndarray
    travel_time: float | None
    delay: float | None
    tuples: dict[str, np.ndarray] | None = None

    def summary(self) -> dict[str, Any]:
        """Run means: ``waiting``, ``in_network``, ``throughput``, ``travel_time``, ``delay``."""
        return {
            "waiting": float(self.waiting.mean()),
            "in_network": float(self.in_network.mean()),
            "throughput": float(self.throughput.mean()),
            "travel_time": self.travel_time,
            "delay": self.delay,
        }


def _finite_or_none(value: Any) -> float | None:
    v = float(value)
    return v if math.isfinite(v) else None


def progress_bar(total: int, *, desc: str, enabled: bool) -> Any:
    """A tqdm bar on stderr (hidden when disabled or when stderr is not a terminal)."""
    from tqdm.auto import tqdm

    return tqdm(
        total=total, desc=desc, file=sys.stderr, disable=None if enabled else True,
        leave=False, unit="step", mininterval=0.5,
    )  # fmt: skip


def run_controller(
    env: Any,
    controller: Any,
    *,
    steps: int,
    seed: int | None,
    record_tuples: bool = False,
    bar: Any = None,
    on_frame: Callable[[int], None] | None = None,
) -> RunRecord:
    """Run ``controller`` on ``env`` for ``steps`` steps from ``env.reset(seed=seed)``.

    ``bar``: an optional tqdm bar advanced once per step; ``on_frame(t)`` is called
    after every step (used to grab animation frames).
    """
    if steps < 1:
        raise ValidationError(f"steps must be >= 1; got {steps}")
    obs, infos = env.reset(seed=seed)
    agents = tuple(env.possible_agents)
    controller.reset(seed=seed)
    observe = getattr(controller, "observe", None)
    m = len(agents)
    waiting = np.zeros(steps)
    in_network = np.zeros(steps)
    throughput = np.zeros(steps)
    agent_waiting = np.zeros((steps, m))
    rec: dict[str, np.ndarray] | None = None
    if record_tuples:
        rec = {
            "state": np.zeros((steps, m), np.int64),
            "action": np.zeros((steps, m), np.int64),
            "next_state": np.zeros((steps, m), np.int64),
            "counts": np.zeros((steps, m, 4), np.int64),
            "random": np.zeros((steps, m), bool),
            "episode": np.zeros(steps, np.int64),
            "step": np.zeros(steps, np.int64),
        }
    episode, t_ep = 0, 0
    travel_sum, delay_sum, finished = 0.0, 0.0, 0
    for t in range(steps):
        actions = controller.act(obs, infos)
        if rec is not None:
            rec["state"][t] = [int(obs[a]) for a in agents]
            rec["counts"][t] = [np.asarray(infos[a]["phase_counts"])[:4] for a in agents]
            rec["action"][t] = [int(actions[a]) for a in agents]
            last_random = getattr(controller, "last_random", None) or {}
            rec["random"][t] = [bool(last_random.get(a, False)) for a in agents]
            rec["episode"][t], rec["step"][t] = episode, t_ep
        next_obs, rewards, terms, truncs, next_infos = env.step(actions)
        if observe is not None:
            observe(obs, actions, rewards, next_obs, next_infos)
        info0 = next_infos[agents[0]]
        waiting[t] = info0["waiting"]
        in_network[t] = info0["in_network"]
        throughput[t] = info0["throughput"]
        agent_waiting[t] = [next_infos[a]["agent_waiting"] for a in agents]
        travel_sum += float(info0.get("step_travel_time", 0.0))
        delay_sum += float(info0.get("step_delay", 0.0))
        finished += int(info0["throughput"])
        if rec is not None:
            rec["next_state"][t] = [int(next_obs[a]) for a in agents]
        if on_frame is not None:
            on_frame(t)
        if bar is not None:
            bar.update(1)
        t_ep += 1
        if any(terms.values()) or any(truncs.values()):
            episode, t_ep = episode + 1, 0
            next_obs, next_infos = env.reset()
        obs, infos = next_obs, next_infos
    return RunRecord(
        agents=agents,
        waiting=waiting,
        in_network=in_network,
        throughput=throughput,
        agent_waiting=agent_waiting,
        travel_time=travel_sum / finished if finished else None,
        delay=delay_sum / finished if finished else None,
        tuples=rec,
    )
