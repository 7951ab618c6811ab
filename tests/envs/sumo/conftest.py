"""Shared fixtures of the SUMO tests: a 2 x 2 scenario generated once per session."""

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
