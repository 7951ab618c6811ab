"""SUMO as a traffic simulator: a PettingZoo env over real road networks, its scenarios and
measures (an environment only: demonstrations, IRL, learners and evaluation are the package's
one pipeline, reached through :class:`mairl.simulators.SumoScenario`).

- :class:`SumoTrafficEnv` (``env``): one agent per traffic light, yellow and min green
  enforced, the 3^K density code of :mod:`mairl.envs.traffic.state_codec` as observation.
- :func:`get_scenario` (``scenarios``): the generated 2 x 2 grid and the RESCO networks,
  each with its decision-list experts.
- ``measures``: delay and trip measures from SUMO's trip info.

Needs the ``sumo`` extra (``pip install 'mairl[sumo]'``); importing this package does
not import or start SUMO.
"""

from __future__ import annotations

from mairl.envs.lazy import lazy_attributes
from mairl.envs.sumo.backend import SumoError, SumoNotInstalledError, sumo_home

# Loaded on first use (PEP 562), so that importing the package (its errors, sumo_home)
# does not pull in the env and its scipy / network parsing.
_LAZY = {
    "SumoTrafficEnv": "env",
    "Scenario": "scenarios",
    "get_scenario": "scenarios",
    "scenario_names": "scenarios",
}


__getattr__ = lazy_attributes(__name__, _LAZY)


__all__ = [
    "Scenario",
    "SumoError",
    "SumoNotInstalledError",
    "SumoTrafficEnv",
    "get_scenario",
    "scenario_names",
    "sumo_home",
]
