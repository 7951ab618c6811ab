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

from mairl.envs.sumo.backend import SumoError, SumoNotInstalledError, sumo_home
from mairl.envs.sumo.env import SumoTrafficEnv
from mairl.envs.sumo.scenarios import Scenario, get_scenario, scenario_names

__all__ = [
    "Scenario",
    "SumoError",
    "SumoNotInstalledError",
    "SumoTrafficEnv",
    "get_scenario",
    "scenario_names",
    "sumo_home",
]
