"""Running controllers on either simulator and recording what happens.

:func:`run_controller` drives a PettingZoo parallel env (the built-in grid or SUMO) with
any :class:`mairl.controllers.base.Controller` for a number of steps and returns a
:class:`RunRecord` of network measures per step (and, on request, every agent's
``(state, action, next_state)`` tuples and whether its decision was blocked). A
controller that also has ``observe(observations, actions, rewards, next_observations,
infos)`` (an online learner) is told every transition. Episodes that end (truncation at
the env's horizon) are reset and counted in ``episode``. :func:`run` is the same for a
:class:`~mairl.simulators.Simulator`: it makes the environment the controller needs, runs
it for a number of simulated seconds and adds the simulator's end-of-run measures (SUMO's
trip info).

Fast path: on the built-in grid (index observations) a controller with an array form
(every built-in one: experts, baselines, the learners; see
:func:`mairl.controllers.arrays.array_policy`) is stepped on the simulator's arrays
directly, without a dict per agent per step, with the same result as the dict loop
(tested); other controllers take the dict loop. ``fast=False`` forces the dict loop.
"""

from __future__ import annotations

import math
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from mairl.errors import ValidationError

LABELS = {
    "expert": "expert (decision lists)",
    "fixed-time": "fixed-time",
    "max-pressure": "max-pressure",
    "actuated": "actuated (SUMO)",
    "random": "random",
    "learner": "learner (IRL reward, H-learning)",
    "learner-greedy": "learner, greedy selection",
    "true-reward": "H-learning, true reward",
}


def make_controller_for(
    sim: Any, name: str, *, seed: int | None = None, learner: Any = None
) -> Any:
    """A controller by name on ``sim``: one of ``sim.controller_names`` or ``learner``
    (``learner`` is then a loaded learner or a path to a saved one)."""
    if name == "learner":
        if learner is None:
            raise ValidationError("controller 'learner' needs a saved learner (--learner FILE)")
        if isinstance(learner, str) or hasattr(learner, "__fspath__"):
            from mairl.rl import load_learner

            loaded = load_learner(learner)[0]
            sizes = sim.sizes
            mine = dict(zip(loaded.agents, zip(loaded.state_counts, loaded.action_counts,
                                               strict=True), strict=True))  # fmt: skip
            if mine != sizes:
                raise ValidationError(
                    f"the learner {str(learner)!r} is for agents {mine}, but {sim.label()} has "
                    f"{sizes}"
                )
            return loaded
        return learner
    return sim.controller(name, seed=seed)


@dataclass
class RunRecord:
    """Measures of one run of ``T`` steps on ``M`` agents.

    Per step ``(T,)``: ``waiting`` (vehicles queued at all stop lines),
    ``in_network``, ``throughput`` (vehicles that left). ``agent_waiting`` ``(T, M)``.
    ``travel_time`` / ``delay``: mean over finished trips (seconds; ``None`` if none
    finished). ``tuples`` (when recorded): ``state``, ``action``, ``next_state``
    ``(T, M)`` int (an agent the controller left to the simulator's own program: the
    green phase it showed at the end of the step), ``counts`` ``(T, M, K)`` (``K = 0``
    when agents differ in their phases), ``random`` ``(T, M)`` bool (the action was an
    exploratory draw), ``blocked`` ``(T, M)`` bool (the decision could not take effect),
    ``episode`` and ``step`` ``(T,)``.
    ``trips``: the simulator's end-of-run measures (SUMO: delay, trip time, waiting time,
    undeparted vehicles, from its trip info; empty on the built-in grid), which replace
    ``travel_time`` and ``delay`` in :meth:`summary`.
    """

    agents: tuple[str, ...]
    waiting: np.ndarray
    in_network: np.ndarray
    throughput: np.ndarray
    agent_waiting: np.ndarray
    travel_time: float | None
    delay: float | None
    tuples: dict[str, np.ndarray] | None = None
    trips: dict[str, float] | None = None

    def summary(self) -> dict[str, Any]:
        """Run means: ``waiting``, ``in_network``, ``throughput``, ``travel_time``, ``delay``
        (and, where the simulator gives trip info, ``waiting_time``, ``depart_delay``,
        ``undeparted`` and ``trips``: completed trips)."""
        out: dict[str, Any] = {
            "waiting": float(self.waiting.mean()),
            "in_network": float(self.in_network.mean()),
            "throughput": float(self.throughput.mean()),
            "travel_time": self.travel_time,
            "delay": self.delay,
        }
        if self.trips:
            t = self.trips
            out.update(travel_time=_finite_or_none(t["trip_time"]),
                       delay=_finite_or_none(t["delay"]),
                       waiting_time=_finite_or_none(t["waiting_time"]),
                       depart_delay=_finite_or_none(t["depart_delay"]),
                       undeparted=t["undeparted"], trips=t["throughput"])  # fmt: skip
        return out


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
    fast: bool = True,
) -> RunRecord:
    """Run ``controller`` on ``env`` for ``steps`` steps from ``env.reset(seed=seed)``.

    ``bar``: an optional tqdm bar advanced once per step; ``on_frame(t)`` is called
    after every step (used to grab animation frames). ``fast``: use the array path when
    the env and the controller allow it (same result; see the module docstring).
    """
    if steps < 1:
        raise ValidationError(f"steps must be >= 1; got {steps}")
    obs, infos = env.reset(seed=seed)
    agents = tuple(env.possible_agents)
    controller.reset(seed=seed)
    policy = _array_form(env, controller) if fast else None
    if policy is not None:
        return _run_arrays(env, policy, steps=steps, record_tuples=record_tuples, bar=bar,
                           on_frame=on_frame)  # fmt: skip
    observe = getattr(controller, "observe", None)
    m = len(agents)
    waiting = np.zeros(steps)
    in_network = np.zeros(steps)
    throughput = np.zeros(steps)
    agent_waiting = np.zeros((steps, m))
    rec = _tuple_buffers(env, steps) if record_tuples else None
    episode, t_ep = 0, 0
    travel_sum, delay_sum, finished = 0.0, 0.0, 0
    for t in range(steps):
        actions = controller.act(obs, infos)
        if rec is not None:
            rec["state"][t] = [int(obs[a]) for a in agents]
            if rec["counts"].shape[2]:
                k = rec["counts"].shape[2]
                rec["counts"][t] = [np.asarray(infos[a]["phase_counts"])[:k] for a in agents]
            rec["blocked"][t] = [bool(infos[a].get("blocked", False)) for a in agents]
            # an agent left to the simulator's own program: the green it shows after the step
            rec["action"][t] = [int(actions.get(a, 0)) for a in agents]
            shown = [i for i, a in enumerate(agents) if a not in actions]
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
            for i in shown:
                rec["action"][t, i] = int(next_infos[agents[i]]["phase"])
        if on_frame is not None:
            on_frame(t)
        if bar is not None:
            bar.update(1)
        t_ep += 1
        if (any(terms.values()) or any(truncs.values())) and t < steps - 1:
            episode, t_ep = episode + 1, 0  # (after the last step no new episode is begun)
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


def _tuple_buffers(env: Any, steps: int) -> dict[str, np.ndarray]:
    """Record arrays for ``steps`` steps: the smallest dtypes that hold the values (a
    32 x 32 grid records 16 M agent-steps per run), the same on both paths."""
    m = len(env.possible_agents)
    n_states = max(getattr(env.observation_space(a), "n", 2**31) for a in env.possible_agents)
    state_t = np.uint8 if n_states <= 256 else np.int32
    phases = {getattr(env.action_space(a), "n", 0) for a in env.possible_agents}
    k = phases.pop() if len(phases) == 1 else 0  # raw counts only where agents agree in K
    cap = getattr(getattr(getattr(env, "sim", None), "net", None), "link_cap", None)
    # a phase serves at most the vehicles on the 4 approaches of its intersection
    bound = 4 * int(np.max(cap)) if cap is not None else 2**31
    count_t = np.int16 if bound < 2**15 else np.int32
    return {
        "state": np.zeros((steps, m), state_t),
        "action": np.zeros((steps, m), np.uint8),
        "next_state": np.zeros((steps, m), state_t),
        "counts": np.zeros((steps, m, k), count_t),
        "random": np.zeros((steps, m), bool),
        "blocked": np.zeros((steps, m), bool),
        "episode": np.zeros(steps, np.int64),
        "step": np.zeros(steps, np.int64),
    }


def _array_form(env: Any, controller: Any) -> Any:
    """The controller's array form when ``env`` is the built-in grid with index
    observations, else ``None``."""
    from mairl.envs.traffic.parallel import TrafficParallelEnv

    if type(env) is not TrafficParallelEnv or env.config.observation != "index":
        return None
    from mairl.controllers.arrays import array_policy

    return array_policy(controller, list(env.possible_agents))


def _run_arrays(
    env: Any,
    policy: Any,
    *,
    steps: int,
    record_tuples: bool,
    bar: Any,
    on_frame: Callable[[int], None] | None,
) -> RunRecord:
    """The dict loop of :func:`run_controller` on the simulator's arrays (env already reset)."""
    from mairl.envs.traffic import kernel as K
    from mairl.envs.traffic.rewards import queue_reward

    sim = env.sim
    agents = tuple(env.possible_agents)
    stats = np.zeros((steps, K.N_STATS))
    hold, horizon = env.config.decision_interval, env.config.horizon
    agent_waiting = np.zeros((steps, len(agents)))
    rec = _tuple_buffers(env, steps) if record_tuples else None
    default_reward = env._reward is queue_reward
    episode, t_ep = 0, 0
    obs = sim.obs_index[0].copy()
    acts = policy.act(sim)
    for t in range(steps):
        if rec is not None:
            rec["state"][t] = obs
            rec["counts"][t] = sim.phase_counts[0][:, :4]
            rec["action"][t] = acts
            if policy.random is not None:
                rec["random"][t] = policy.random
            rec["episode"][t], rec["step"][t] = episode, t_ep
        sim.step(acts, hold=max(1, min(hold, horizon - int(sim.clock[0]))))
        nxt = sim.obs_index[0].copy()
        stats[t] = sim.held_stats[0]
        agent_waiting[t] = sim.held_waiting[0]
        if rec is not None:
            rec["next_state"][t] = nxt
        rewards = None
        if policy.needs_rewards:
            rewards = (-sim.held_waiting[0] if default_reward else env._custom_reward()).astype(
                float
            )
        if on_frame is not None:
            on_frame(t)
        if bar is not None:
            bar.update(1)
        t_ep += 1
        done = int(sim.clock[0]) >= env.config.horizon
        if t == steps - 1 and not done:
            if policy.learns:
                policy.learn(obs, acts, rewards, nxt)
            break
        if done:
            if policy.learns:
                policy.learn(obs, acts, rewards, nxt)
            if t == steps - 1:
                break  # as the dict loop: no new episode after the last step
            episode, t_ep = episode + 1, 0
            env.reset()  # as the dict loop: new episode, random streams continue
            obs = sim.obs_index[0].copy()
            if t < steps - 1:
                acts = policy.act(sim)
        elif policy.learns:
            acts = policy.learn_act(obs, acts, rewards, nxt, sim)
            obs = nxt
        else:
            obs = nxt
            acts = policy.act(sim)
    policy.finish()
    dt = env.config.step_seconds
    finished = int(stats[:, K.STEP_EXITED].sum())
    travel_sum = delay_sum = 0.0
    # summed step by step in float, as the dict loop does (bit-identical means)
    for tr, de in zip((stats[:, K.STEP_TRAVEL] * dt).tolist(),
                      (stats[:, K.STEP_DELAY] * dt).tolist(), strict=True):  # fmt: skip
        travel_sum += tr
        delay_sum += de
    return RunRecord(
        agents=agents,
        waiting=stats[:, K.WAITING].astype(float),
        in_network=stats[:, K.IN_NETWORK].astype(float),
        throughput=stats[:, K.STEP_EXITED].astype(float),
        agent_waiting=agent_waiting,
        travel_time=travel_sum / finished if finished else None,
        delay=delay_sum / finished if finished else None,
        tuples=rec,
    )


def run(
    sim: Any,
    controller: Any,
    *,
    seed: int | None,
    seconds: int,
    record_tuples: bool = False,
    env: Any = None,
    bar: Any = None,
    on_frame: Callable[[int], None] | None = None,
) -> RunRecord:
    """Run ``controller`` on ``sim`` for ``seconds`` simulated seconds from seed ``seed``.

    ``env``: an environment of ``sim`` to reuse (the built-in grid's ``reset(seed)`` restores
    exactly a fresh env's start; a simulator that needs its own env per run, SUMO, ignores
    it). The record carries the simulator's end-of-run measures (``trips``).
    """
    steps = sim.steps(seconds)
    own = env is None or sim.name != "builtin"
    run_env = sim.env_for(controller, seed=seed, seconds=seconds) if own else env
    try:
        record = run_controller(
            run_env, controller, steps=steps, seed=seed, record_tuples=record_tuples, bar=bar,
            on_frame=on_frame,
        )  # fmt: skip
        trips = sim.finish(run_env)
    finally:
        if own:
            run_env.close()
    if trips:
        record.trips = trips
    return record
