"""Observation spaces and observation extraction shared by the front ends."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from gymnasium import spaces

from mairl.envs.traffic.state_codec import N_LEVELS, N_PHASES, N_STATES

if TYPE_CHECKING:
    from mairl.envs.traffic.sim import TrafficSim


def max_phase_count(sim: TrafficSim) -> int:
    """Upper bound of a phase count: the capacity of the links it draws from."""
    n_in = 4 * sim.net.n_nodes
    return int(2 * sim.net.link_cap[:n_in].max())


def agent_observation_space(sim: TrafficSim) -> spaces.Space[Any]:
    """One agent's observation space for ``sim.config.observation``."""
    mode = sim.config.observation
    if mode == "index":
        return spaces.Discrete(N_STATES)
    if mode == "levels":
        return spaces.MultiDiscrete(np.full(N_PHASES, N_LEVELS, dtype=np.int64))
    return spaces.Box(0, max_phase_count(sim), shape=(N_PHASES,), dtype=np.int64)


def joint_observation_space(sim: TrafficSim, agents: int) -> spaces.Space[Any]:
    """Observation of ``agents`` signals stacked (agent axis first)."""
    mode = sim.config.observation
    if mode == "index":
        return spaces.MultiDiscrete(np.full(agents, N_STATES, dtype=np.int64))
    if mode == "levels":
        return spaces.MultiDiscrete(np.full((agents, N_PHASES), N_LEVELS, dtype=np.int64))
    return spaces.Box(0, max_phase_count(sim), shape=(agents, N_PHASES), dtype=np.int64)


def observation_array(sim: TrafficSim, b: int = 0) -> np.ndarray:
    """Every agent's observation of simulation ``b``: (n,) indices or (n, 4) levels/counts."""
    mode = sim.config.observation
    if mode == "index":
        return sim.obs_index[b].copy()
    if mode == "levels":
        return sim.levels[b].copy()
    return sim.phase_counts[b].copy()
