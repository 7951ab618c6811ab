"""The controllers in the real traffic env (mairl.envs.traffic, branch ``sim``)."""

from __future__ import annotations

import pytest

from mairl.experts import (
    Controller,
    DecisionListController,
    EpsilonNoisy,
    FixedTimeController,
    MaxPressureController,
    RandomController,
    paper_experts,
)

traffic = pytest.importorskip("mairl.envs.traffic")
if not hasattr(traffic, "parallel_env"):  # pragma: no cover - until the simulator lands
    pytest.skip("mairl.envs.traffic.parallel_env is not available", allow_module_level=True)

HEAVY = {"arrival_rate": 0.12, "ramp_rate": 0.3}


def mean_waiting(controller: Controller, *, seed: int, steps: int, **config) -> float:
    """Vehicles waiting at the intersections, summed over agents, averaged over ``steps``."""
    env = traffic.parallel_env(rows=2, cols=2, seed=seed, **config)
    obs, infos = env.reset(seed=seed)
    controller.reset(seed=seed)
    total = 0.0
    for _ in range(steps):
        obs, _rewards, _terms, _truncs, infos = env.step(controller.act(obs, infos))
        total += sum(float(infos[a]["agent_waiting"]) for a in obs)
    env.close()
    return total / steps


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_max_pressure_beats_the_paper_experts_under_heavy_demand(seed: int) -> None:
    expert = mean_waiting(DecisionListController(paper_experts()), seed=seed, steps=400, **HEAVY)
    pressure = mean_waiting(MaxPressureController(), seed=seed, steps=400, **HEAVY)
    assert pressure < expert, (pressure, expert)


def test_every_controller_drives_the_env() -> None:
    expert = DecisionListController(paper_experts())
    tables = expert.policy_tables()
    controllers = [
        expert,
        EpsilonNoisy(expert, 0.3, seed=0),
        RandomController(seed=0),
        FixedTimeController((10, 10, 5, 5), offsets={"S2": 3, "S3": 6}),
        MaxPressureController(min_green=3),
    ]
    for controller in controllers:
        env = traffic.parallel_env(rows=2, cols=2, seed=0)
        obs, infos = env.reset(seed=0)
        controller.reset(seed=0)
        for _ in range(50):
            actions = controller.act(obs, infos)
            assert set(actions) == set(env.agents)
            assert all(0 <= a < 4 for a in actions.values())
            if controller is expert:
                assert actions == {a: int(tables[a][obs[a]]) for a in obs}
            obs, _r, _te, _tr, infos = env.step(actions)
        env.close()


def test_fixed_time_phases_show_up_in_the_env() -> None:
    env = traffic.parallel_env(rows=2, cols=2, seed=0)
    obs, infos = env.reset(seed=0)
    controller = FixedTimeController((3, 3, 3, 3))
    seen = []
    for _ in range(24):
        obs, _r, _te, _tr, infos = env.step(controller.act(obs, infos))
        seen.append(infos["S1"]["phase"])
    env.close()
    assert set(seen) == {0, 1, 2, 3}
