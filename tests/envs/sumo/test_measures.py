"""Delay and trip measures agree with SUMO's own statistics."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np
import pytest

pytest.importorskip("libsumo")
pytestmark = pytest.mark.sumo

from mairl.envs.sumo.measures import (  # noqa: E402
    read_tripinfo,
    step_measures,
    trip_measures,
)
from mairl.errors import ValidationError  # noqa: E402


@pytest.fixture
def congested_run(make_env, tmp_path):
    """A short run where the east-west left turns hog the green, so queues back up
    to the entries and some vehicles never depart."""
    trips, stats = tmp_path / "trips.xml", tmp_path / "stats.xml"
    env = make_env(horizon=400, tripinfo_file=trips, sumo_options=["--statistic-output", stats])
    env.reset(seed=5)
    history = []
    while env.agents:
        *_, infos = env.step({a: 3 for a in env.possible_agents})
        history.append(infos)
    env.close()
    return trips, stats, history


def test_delay_equals_sumo_statistics(congested_run):
    trips, stats, history = congested_run
    root = ET.parse(stats).getroot()
    vehicles = root.find("vehicles").attrib
    trip_stats = root.find("vehicleTripStatistics").attrib
    table = read_tripinfo(trips)
    m = trip_measures(table)
    inserted, waiting = int(vehicles["inserted"]), int(vehicles["waiting"])
    assert waiting > 0, "the scenario should leave vehicles waiting to depart"
    assert len(table) == inserted + waiting
    assert m["undeparted"] == waiting
    # SUMO's totals: time lost by inserted vehicles + insertion delay of everyone.
    count = int(trip_stats["count"])
    total = float(trip_stats["timeLoss"]) * count + float(trip_stats["totalDepartDelay"])
    assert m["delay"] * len(table) == pytest.approx(total, abs=0.005 * count + 1e-6)
    assert m["depart_delay"] * len(table) == pytest.approx(
        float(trip_stats["totalDepartDelay"]), abs=1e-6
    )
    departed = table.departed
    assert table.time_loss[departed].mean() == pytest.approx(
        float(trip_stats["timeLoss"]), abs=0.005
    )
    # Completed trips are the env's own arrival count.
    assert m["throughput"] == history[-1]["A0"]["exited"]


def test_step_measures_average_the_queue(congested_run):
    _, _, history = congested_run
    out = step_measures(history)
    assert out["queue"] == pytest.approx(np.mean([h["B1"]["waiting"] for h in history]))
    with pytest.raises(ValidationError):
        step_measures([])


ROUTES = """<routes>
    <vType id="car"/>
    <vehicle id="v1" depart="0.00"><route edges="e"/></vehicle>
    <vehicle id="v2" depart="10.00"><route edges="e"/></vehicle>
    <vehicle id="v3" depart="20.00"><route edges="e"/></vehicle>
    <vehicle id="v4" depart="30.00"><route edges="e"/></vehicle>
    <vehicle id="v5" depart="40.00"><route edges="e"/></vehicle>
    <vehicle id="v6" depart="triggered"><route edges="e"/></vehicle>
</routes>
"""
# v1, v2, v4 departed (v4 last, at 35 s); v3 and v5 never got in.
TRIPS = """<tripinfos>
    <tripinfo id="v1" depart="1.00" departDelay="1.00" arrival="50.00" duration="49.00"
        timeLoss="5.00" waitingTime="2.00"/>
    <tripinfo id="v2" depart="12.00" departDelay="2.00" arrival="-1" duration="88.00"
        timeLoss="7.00" waitingTime="3.00"/>
    <tripinfo id="v4" depart="35.00" departDelay="5.00" arrival="-1" duration="65.00"
        timeLoss="1.00" waitingTime="0.00"/>
    <tripinfo id="v3" depart="-1" departDelay="80.00" arrival="-1" duration="-1"
        timeLoss="0" waitingTime="0"/>
    <tripinfo id="v5" depart="-1" departDelay="60.00" arrival="-1" duration="-1"
        timeLoss="0" waitingTime="0"/>
</tripinfos>
"""


def test_resco_scoring_rule_by_hand(tmp_path):
    from mairl.envs.sumo.measures import read_schedule, resco_delay

    (tmp_path / "r.xml").write_text(ROUTES)
    (tmp_path / "t.xml").write_text(TRIPS)
    schedule = read_schedule([tmp_path / "r.xml"])
    assert schedule.depart == {"v1": 0, "v2": 10, "v3": 20, "v4": 30, "v5": 40}
    trips = read_tripinfo(tmp_path / "t.xml")
    # Departed: (1 + 5) + (2 + 7) + (5 + 1) = 21; v4 was scheduled at 30, so only v5
    # (scheduled at 40) is added, with 100 - 40 = 60; v3 is not counted at all.
    assert resco_delay(trips, schedule, end=100.0) == pytest.approx((21 + 60) / 4)
    # The package's delay counts every row, undeparted ones with their insertion wait.
    assert trip_measures(trips)["delay"] == pytest.approx((21 + 80 + 60) / 5)


def test_resco_scoring_ties_trip_files_and_errors(tmp_path):
    from mairl.envs.sumo.measures import read_schedule, resco_delay

    (tmp_path / "t.xml").write_text(TRIPS.replace('depart="35.00"', 'depart="12.00"'))
    trips = read_tripinfo(tmp_path / "t.xml")
    (tmp_path / "r.xml").write_text(ROUTES)
    # v2 and v4 entered at 12 s: the first row (v2, scheduled at 10) decides, so every
    # vehicle scheduled after 10 s counts as late, v4 too although it departed (RESCO
    # counts it twice): v3, v4, v5 add 100 - 20, 100 - 30, 100 - 40.
    expected = (21 + 80 + 70 + 60) / 6
    assert resco_delay(trips, read_schedule([tmp_path / "r.xml"]), end=100.0) == pytest.approx(
        expected
    )
    # <trip> files add no late vehicles: the mean over departed vehicles.
    (tmp_path / "trips.xml").write_text(
        ROUTES.replace("<vehicle", "<trip").replace("</vehicle>", "</trip>")
    )
    schedule = read_schedule([tmp_path / "trips.xml"])
    assert schedule.vehicles.size == 0
    assert resco_delay(trips, schedule, end=100.0) == pytest.approx(21 / 3)
    with pytest.raises(ValidationError, match="not in the route files"):
        resco_delay(trips, read_schedule([]), end=100.0)
    with pytest.raises(ValidationError, match="route file not found"):
        read_schedule([tmp_path / "missing.xml"])


def test_resco_delay_from_an_env_run(tmp_path):
    """Under the RESCO protocol the env's measures carry resco_delay, computed from the
    episode's own trip file and route file."""
    from mairl.envs.sumo import SumoTrafficEnv
    from mairl.envs.sumo.measures import read_schedule, resco_delay
    from mairl.envs.sumo.scenarios import resco

    env = SumoTrafficEnv(
        **{**resco("arterial4x4").env_kwargs(), "horizon": 300}, tripinfo_file=tmp_path / "t.xml"
    )
    env.reset(seed=2)
    while env.agents:  # north-south green only: the east-west entries back up
        env.step({a: 0 for a in env.possible_agents})
    with pytest.raises(ValidationError, match="close"):
        env.trip_measures()
    env.close()
    m = env.trip_measures()
    trips = read_tripinfo(tmp_path / "t.xml")
    assert m["resco_delay"] == resco_delay(trips, read_schedule(env.episode_routes), end=300.0)
    assert m["delay"] == trip_measures(trips)["delay"]
    assert m["undeparted"] > 0 and m["resco_delay"] != pytest.approx(m["delay"])


def test_bootstrap_interval_respects_the_range_and_the_seed():
    from mairl.envs.sumo.measures import bootstrap_ci

    delays = [29.4, 31.0, 296.4, 30.2, 28.8]  # one gridlock among five runs
    m, lo, hi = bootstrap_ci(delays)
    assert m == pytest.approx(np.mean(delays))
    assert min(delays) <= lo < m < hi <= max(delays)
    from mairl.evaluation.stats import mean_ci

    assert mean_ci(delays)["low"] < 0 < lo  # the t-interval would reach below zero
    assert bootstrap_ci(delays, seed=3) == bootstrap_ci(delays, seed=3)
    assert bootstrap_ci([5.0]) == (5.0, 5.0, 5.0)
    # Resampling a constant sample gives the constant.
    assert bootstrap_ci([2.0] * 4) == pytest.approx((2.0, 2.0, 2.0))
    with pytest.raises(ValidationError):
        bootstrap_ci([])


def test_resco_scoring_in_a_window_shorter_than_the_routes(tmp_path):
    from mairl.envs.sumo.measures import read_schedule, resco_delay

    (tmp_path / "r.xml").write_text(ROUTES)
    (tmp_path / "t.xml").write_text(TRIPS)
    trips, schedule = read_tripinfo(tmp_path / "t.xml"), read_schedule([tmp_path / "r.xml"])
    # Ending at 38 s, v5 (due at 40 s) is not due yet: the departed vehicles only.
    assert resco_delay(trips, schedule, end=38.0) == pytest.approx(21 / 3)
