"""Configuration errors are rejected with messages that name them."""

from __future__ import annotations

import pytest

from mairl.envs.traffic import GridConfig, TrafficSim, make_config, parallel_env
from mairl.errors import ValidationError


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"rows": 0}, "rows"),
        ({"cols": -2}, "cols"),
        ({"arrival_rate": -0.1}, "arrival_rate"),
        ({"arrival_rate": [0.1] * 3}, r"arrival_rate.*\(8,\)"),
        ({"ramp_rate": -1.0}, "ramp_rate"),
        ({"thresholds": (5.0, 2.0)}, "thresholds"),
        ({"thresholds": (0.0, 2.0)}, "thresholds"),
        ({"thresholds": (1.0,)}, "thresholds"),
        ({"speed": 0.0}, "speed"),
        ({"link_length": -5.0}, "link_length"),
        ({"lost_time": -1.0}, "lost_time"),
        ({"saturation_flow": float("nan")}, "saturation_flow"),
        ({"jam_spacing": 500.0}, "holds no vehicle"),
        ({"observation": "pixels"}, "observation"),
        ({"count_mode": "area"}, "count_mode"),
        ({"reward": "happiness"}, "reward"),
        ({"arrival_process": "uniform"}, "arrival_process"),
        ({"arrival_process": "bernoulli", "arrival_rate": 1.5}, "Bernoulli"),
        ({"horizon": 0}, "horizon"),
        ({"arrival_rate": 500.0}, "implausible"),
        ({"entry_buffer": 0}, "entry_buffer"),
        ({"destination_weights": "north"}, "destination_weights"),
    ],
)
def test_bad_values_are_named(kwargs: dict, match: str) -> None:
    with pytest.raises(ValidationError, match=match):
        GridConfig(**kwargs)


def test_wrong_types() -> None:
    with pytest.raises(TypeError, match="rows"):
        GridConfig(rows=2.5)  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="ramp_rate"):
        GridConfig(ramp_rate="high")  # type: ignore[arg-type]
    with pytest.raises(TypeError, match="lanes"):
        GridConfig(lanes=True)  # type: ignore[arg-type]


def test_unknown_keys_are_named() -> None:
    with pytest.raises(ValidationError, match="arival_rate"):
        parallel_env(2, 2, arival_rate=0.1)
    with pytest.raises(ValidationError, match="colour"):
        make_config(1, 1, colour="red")


def test_destination_weights_are_checked() -> None:
    with pytest.raises(ValidationError, match=r"shape \(8,\) or \(8, 8\)"):
        GridConfig(destination_weights=[1.0, 2.0])
    with pytest.raises(ValidationError, match="no possible exit"):
        GridConfig(destination_weights=[1.0] + [0.0] * 7)
    diag = [[1.0 if i == j else 0.5 for j in range(8)] for i in range(8)]
    with pytest.raises(ValidationError, match="diagonal"):
        GridConfig(destination_weights=diag)


def test_bad_actions_and_batch() -> None:
    sim = TrafficSim(GridConfig(rows=1, cols=2), seed=0)
    with pytest.raises(ValidationError, match=r"shape \(1, 2\)"):
        sim.step([0, 1, 2])
    with pytest.raises(ValidationError, match=r"0\.\.3"):
        sim.step([0, 4])
    with pytest.raises(TypeError, match="integers"):
        sim.step([0.5, 1.0])
    with pytest.raises(ValidationError, match="batch_size"):
        TrafficSim(GridConfig(), batch_size=0)
