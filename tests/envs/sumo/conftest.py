"""Shared fixtures of the SUMO tests: a 2 x 2 scenario generated once per session, and a
stand-in simulation handle that records the signal every light shows each second."""

from __future__ import annotations

import pytest


@pytest.fixture(scope="session")
def grid2x2(tmp_path_factory):
    pytest.importorskip("libsumo")
    from mairl.envs.sumo.scenarios import grid2x2

    return grid2x2(seed=0, cache_dir=tmp_path_factory.mktemp("sumo-cache"), horizon=600)


@pytest.fixture
def make_env(grid2x2):
    """Build envs on the 2 x 2 scenario and close them all after the test."""
    from mairl.envs.sumo import SumoTrafficEnv

    made = []

    def factory(**kwargs):
        env = SumoTrafficEnv(**{**grid2x2.env_kwargs(), "horizon": 120, **kwargs})
        made.append(env)
        return env

    yield factory
    for env in made:
        env.close()


class SignalTrace:
    """Stands in for the simulation handle and records, before every simulated second,
    the signal state every light shows during that second (``trace[light]``)."""

    def __init__(self, sim, agents):
        self._sim, self._agents = sim, agents
        self.trace = {a: [] for a in agents}

    def __getattr__(self, name):
        return getattr(self._sim, name)

    def simulationStep(self, *args):
        for a in self._agents:
            self.trace[a].append(self._sim.trafficlight.getRedYellowGreenState(a))
        return self._sim.simulationStep(*args)


@pytest.fixture
def signal_trace():
    """The :class:`SignalTrace` class (wrap ``env._sim`` after ``reset``)."""
    return SignalTrace
