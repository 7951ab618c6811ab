"""SUMO backend: PettingZoo env over real road networks, scenarios, controllers, measures.

Needs the ``sumo`` extra (``pip install 'mairl[sumo]'``); importing this package
does not start or import SUMO.
"""

from mairl.envs.sumo.backend import SumoError, SumoNotInstalledError, sumo_home
from mairl.envs.sumo.env import SumoTrafficEnv

__all__ = ["SumoError", "SumoNotInstalledError", "SumoTrafficEnv", "sumo_home"]
