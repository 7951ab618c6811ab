"""Scenario generation is deterministic and cached; RESCO networks load by name."""

from __future__ import annotations

import pytest

pytest.importorskip("libsumo")
pytestmark = pytest.mark.sumo

from mairl.envs.sumo.network import read_network, route_edges  # noqa: E402
from mairl.envs.sumo.scenarios import (  # noqa: E402
    HIGHWAY_LIGHTS,
    RESCO_NAMES,
    flows_xml,
    get_scenario,
    grid2x2,
    resco,
)


def test_grid2x2_is_deterministic_and_cached(tmp_path):
    a = grid2x2(seed=4, cache_dir=tmp_path / "one", horizon=300)
    b = grid2x2(seed=4, cache_dir=tmp_path / "two", horizon=300)
    assert (
        a.route_files[0].read_text().split("-->", 1)[1]
        == b.route_files[0].read_text().split("-->", 1)[1]
    )  # identical apart from duarouter's time-stamped header
    stamp = a.net_file.stat().st_mtime_ns
    again = grid2x2(seed=4, cache_dir=tmp_path / "one", horizon=300)
    assert again.net_file == a.net_file and again.net_file.stat().st_mtime_ns == stamp
    other = grid2x2(seed=5, cache_dir=tmp_path / "one", horizon=300)
    assert other.net_file.parent != a.net_file.parent


def test_grid2x2_layout_and_heavier_highway_flows(grid2x2):
    net = read_network(grid2x2.net_file)
    assert sorted(net.lights) == ["A0", "A1", "B0", "B1"]
    for light in net.lights.values():
        assert light.n_phases == 4
    assert route_edges(grid2x2.route_files[0]) <= net.edges
    params = grid2x2.meta["params"]
    text = flows_xml(params)
    assert text == flows_xml(params)
    assert text != flows_xml({**params, "seed": params["seed"] + 1})

    def entering(edge):
        import re

        probs = re.findall(rf'from="{edge}" to="[^"]+" probability="([0-9.]+)"', text)
        return sum(float(p) for p in probs)

    # The ramps north of S1 (A1) and south of S4 (B0) carry ramp_rate; others base_rate.
    assert entering("top0A1") == pytest.approx(params["ramp"], rel=1e-3)
    assert entering("bottom1B0") == pytest.approx(params["ramp"], rel=1e-3)
    assert entering("left0A0") == pytest.approx(params["base"], rel=1e-3)
    assert HIGHWAY_LIGHTS == ("A1", "B0")


@pytest.mark.parametrize("name", RESCO_NAMES)
def test_resco_networks_load(name):
    sc = get_scenario(name)
    assert sc.net_file.is_file() and all(r.is_file() for r in sc.route_files)
    net = read_network(sc.net_file)
    assert net.lights
    for route in sc.route_files:
        assert route_edges(route) <= net.edges


def test_resco_cologne8_times_from_its_config():
    sc = resco("cologne8")
    assert sc.begin == 25200 and sc.horizon == 3600
