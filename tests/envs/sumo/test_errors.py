"""Bad input fails early with messages that name the problem."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import pytest

pytest.importorskip("libsumo")
pytestmark = pytest.mark.sumo

from mairl.envs.sumo import SumoTrafficEnv  # noqa: E402
from mairl.envs.sumo.scenarios import get_scenario, resco  # noqa: E402
from mairl.errors import ValidationError  # noqa: E402


def test_missing_net_file(tmp_path):
    with pytest.raises(ValidationError, match="network file not found"):
        SumoTrafficEnv(tmp_path / "nope.net.xml")


def test_malformed_net_file(tmp_path):
    bad = tmp_path / "bad.net.xml"
    bad.write_text("<net><edge id='a'>")
    with pytest.raises(ValidationError, match="not well-formed"):
        SumoTrafficEnv(bad)
    other = tmp_path / "routes.net.xml"
    other.write_text("<routes/>")
    with pytest.raises(ValidationError, match="not a SUMO network"):
        SumoTrafficEnv(other)


def test_net_without_lights(tmp_path):
    empty = tmp_path / "empty.net.xml"
    empty.write_text("<net><edge id='a'><lane id='a_0' length='10'/></edge></net>")
    with pytest.raises(ValidationError, match="no controllable traffic lights"):
        SumoTrafficEnv(empty)


def test_route_file_for_another_net(grid2x2):
    grid4x4 = resco("grid4x4")
    with pytest.raises(ValidationError, match="another net"):
        SumoTrafficEnv(grid2x2.net_file, grid4x4.route_files)


def test_unknown_traffic_light(grid2x2):
    with pytest.raises(ValidationError, match=r"\['Z9'\] do not exist.*'A0'"):
        SumoTrafficEnv(**grid2x2.env_kwargs(), tls_ids=["A0", "Z9"])


def test_subset_of_lights(grid2x2):
    env = SumoTrafficEnv(**{**grid2x2.env_kwargs(), "horizon": 20}, tls_ids=["B0"])
    try:
        obs, _ = env.reset(seed=0)
        assert list(obs) == ["B0"]
        env.step({"B0": 1})
    finally:
        env.close()


def test_bad_options(grid2x2):
    kw = grid2x2.env_kwargs()
    for bad, match in [
        ({"signal_control": "magic"}, "signal_control"),
        ({"observation": "pixels"}, "observation"),
        ({"backend": "ray"}, "backend"),
        ({"thresholds": (0.5, 0.2)}, "thresholds"),
        ({"delta_time": 0}, "delta_time"),
        ({"additional_files": ["/no/such.add.xml"]}, "additional file"),
    ]:
        with pytest.raises(ValidationError, match=match):
            SumoTrafficEnv(**{**kw, **bad})


def test_unknown_scenario():
    with pytest.raises(ValidationError, match="grid2x2"):
        get_scenario("manhattan")


def test_missing_sumo_says_what_to_install(tmp_path):
    """With SUMO hidden, importing mairl still works and starting SUMO names the extra."""
    script = textwrap.dedent(
        f"""
        import os, sys
        os.environ.pop("SUMO_HOME", None)
        os.environ["PATH"] = ""
        for name in ("sumo", "libsumo", "traci", "sumolib"):
            sys.modules[name] = None  # makes the import fail
        import mairl, mairl.envs.sumo
        from mairl.envs.sumo import SumoNotInstalledError, backend
        assert "libsumo" not in sys.modules or sys.modules["libsumo"] is None
        try:
            backend.sumo_home()
        except SumoNotInstalledError as exc:
            print("ERR", exc)
        from mairl.envs.sumo.scenarios import grid2x2
        try:
            grid2x2(cache_dir={str(tmp_path)!r})
        except SumoNotInstalledError as exc:
            print("ERR2", exc)
        """
    )
    out = subprocess.run(
        [sys.executable, "-c", script],
        capture_output=True,
        text=True,
        check=True,
        env={"PYTHONPATH": str(__import__("pathlib").Path(__file__).parents[3] / "src")},
    ).stdout
    assert "ERR" in out and "pip install 'mairl[sumo]'" in out
    assert "ERR2" in out
