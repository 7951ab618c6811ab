"""SUMO backend: a PettingZoo env over real road networks, scenarios, controllers, measures.

- :class:`SumoTrafficEnv` (``env``): one agent per traffic light, yellow and min green
  enforced, the 3^K density code as observation.
- :func:`get_scenario` (``scenarios``): the generated 2 x 2 grid and the RESCO networks.
- ``controllers``, ``decision_lists``: K-phase experts, max-pressure, SUMO's own control,
  per-light H-learning. ``measures``: delay and trip measures from SUMO's trip info.
- ``pipeline``: ``demonstrate -> irl -> train -> evaluate`` for the CLI.

Needs the ``sumo`` extra (``pip install 'mairl[sumo]'``); importing this package does
not import or start SUMO.
"""

from __future__ import annotations

import importlib
from typing import Any

from mairl.envs.sumo.backend import SumoError, SumoNotInstalledError, sumo_home

# Loaded on first use (PEP 562), so that reading a file with `mairl.envs.sumo.storage` or the
# codec does not pull in the env and its scipy / network parsing.
_LAZY = {
    "SumoTrafficEnv": "env",
    "Scenario": "scenarios",
    "get_scenario": "scenarios",
    "scenario_names": "scenarios",
}


def __getattr__(name: str) -> Any:
    if name in _LAZY:
        value = getattr(importlib.import_module(f"{__name__}.{_LAZY[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


__all__ = [
    "Scenario",
    "SumoError",
    "SumoNotInstalledError",
    "SumoTrafficEnv",
    "get_scenario",
    "scenario_names",
    "sumo_home",
]
