"""Built-in traffic-grid simulator with PettingZoo and Gymnasium front ends.

Importing this package registers the Gymnasium ids ``mairl/Intersection-v0`` and
``mairl/TrafficGrid-v0`` (``register_envs`` is idempotent); ``import mairl`` alone
registers nothing.
"""

from __future__ import annotations

from mairl.envs.traffic.config import GridConfig, make_config
from mairl.envs.traffic.gym_envs import IntersectionEnv, TrafficGridEnv
from mairl.envs.traffic.network import TrafficNetwork, build_network
from mairl.envs.traffic.parallel import TrafficParallelEnv, parallel_env
from mairl.envs.traffic.render import record_episode_gif, render_frame, save_gif
from mairl.envs.traffic.rewards import REWARDS
from mairl.envs.traffic.sim import TrafficSim

ENV_IDS = ("mairl/Intersection-v0", "mairl/TrafficGrid-v0")


def register_envs() -> None:
    """Register the Gymnasium ids (entry points are strings, so nothing heavy loads)."""
    from gymnasium.envs.registration import register, registry

    entry = {
        "mairl/Intersection-v0": "mairl.envs.traffic.gym_envs:IntersectionEnv",
        "mairl/TrafficGrid-v0": "mairl.envs.traffic.gym_envs:TrafficGridEnv",
    }
    for env_id, entry_point in entry.items():
        if env_id not in registry:
            register(id=env_id, entry_point=entry_point)


register_envs()

__all__ = [
    "ENV_IDS",
    "REWARDS",
    "GridConfig",
    "IntersectionEnv",
    "TrafficGridEnv",
    "TrafficNetwork",
    "TrafficParallelEnv",
    "TrafficSim",
    "build_network",
    "make_config",
    "parallel_env",
    "record_episode_gif",
    "register_envs",
    "render_frame",
    "save_gif",
]
