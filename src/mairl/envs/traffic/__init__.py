"""Built-in traffic-grid simulator with PettingZoo and Gymnasium front ends.

Importing this package registers the Gymnasium ids ``mairl/Intersection-v0`` and
``mairl/TrafficGrid-v0`` (``register_envs`` is idempotent); ``import mairl`` alone
registers nothing.
"""

from __future__ import annotations

from mairl.envs.lazy import lazy_attributes

# Public names and the submodule each lives in; loaded on first use (PEP 562) so that
# `from mairl.envs.traffic.state_codec import ...` does not pull in Numba and the front ends.
_LAZY = {
    "GridConfig": "config",
    "make_config": "config",
    "IntersectionEnv": "gym_envs",
    "TrafficGridEnv": "gym_envs",
    "TrafficNetwork": "network",
    "build_network": "network",
    "TrafficParallelEnv": "parallel",
    "parallel_env": "parallel",
    "record_episode_gif": "render",
    "render_frame": "render",
    "save_gif": "render",
    "REWARDS": "rewards",
    "TrafficSim": "sim",
}


__getattr__ = lazy_attributes(__name__, _LAZY)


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
