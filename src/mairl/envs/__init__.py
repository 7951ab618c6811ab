"""Environments: the built-in traffic grid (``mairl.envs.traffic``) and, with the
``sumo`` extra, SUMO networks (``mairl.envs.sumo``).

Importing this package loads nothing; ``register_envs()`` (or ``import
mairl.envs.traffic``) registers the Gymnasium ids ``mairl/Intersection-v0`` and
``mairl/TrafficGrid-v0``.
"""


def register_envs() -> None:
    """Register mairl's Gymnasium environment ids (idempotent)."""
    from mairl.envs.traffic import register_envs as _register

    _register()


__all__ = ["register_envs"]
