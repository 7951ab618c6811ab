"""The RESCO protocol: its settings reach SUMO, its timing, route draws and pressure."""

from __future__ import annotations

import shutil

import numpy as np
import pytest

pytest.importorskip("libsumo")
pytestmark = pytest.mark.sumo

from mairl.envs.sumo import SumoTrafficEnv  # noqa: E402
from mairl.envs.sumo.env import _merge_options  # noqa: E402
from mairl.envs.sumo.pressure import TIE_STEP  # noqa: E402
from mairl.envs.sumo.protocols import get_protocol  # noqa: E402
from mairl.envs.sumo.scenarios import resco  # noqa: E402
from mairl.errors import ValidationError  # noqa: E402


@pytest.fixture
def envs():
    made = []

    def factory(**kwargs):
        env = SumoTrafficEnv(**kwargs)
        made.append(env)
        return env

    yield factory
    for env in made:
        env.close()


@pytest.mark.parametrize(
    "name, delta, yellow, begin",
    [("grid4x4", 10, 3, 0.0), ("arterial4x4", 5, 2, 0.0), ("cologne8", 10, 3, 25200.0)],
)
def test_resco_settings_reach_sumo(envs, name, delta, yellow, begin):
    env = envs(**{**resco(name).env_kwargs(), "horizon": 20})
    assert (env.protocol.name, env.delta_time, env.yellow_time, env.min_green) == (
        "resco",
        delta,
        yellow,
        0,
    )
    assert env.horizon == 20 and env.begin == begin
    env.reset(seed=3)
    opt = env._sim.simulation.getOption
    assert opt("time-to-teleport") == "-1"
    assert opt("seed") == str(env.sumo_seed)
    assert env._sim.simulation.getTime() == begin
    env.step({a: 0 for a in env.possible_agents})
    assert env._sim.simulation.getTime() == begin + delta


def test_explicit_arguments_override_the_protocol(envs):
    env = envs(
        **{**resco("grid4x4").env_kwargs(), "horizon": 20},
        delta_time=5,
        min_green=7,
        sumo_options=["--time-to-teleport", "120"],
    )
    assert (env.delta_time, env.yellow_time, env.min_green) == (5, 3, 7)
    env.reset(seed=0)
    assert env._sim.simulation.getOption("time-to-teleport") == "120"
    env.close()
    own = envs(**{**resco("grid4x4").env_kwargs(), "horizon": 20, "protocol": "mairl"})
    assert (own.delta_time, own.yellow_time, own.min_green) == (5, 3, 10)
    own.reset(seed=0)
    assert own._sim.simulation.getOption("time-to-teleport") == "300"  # SUMO's default


def test_merge_options_drops_only_what_is_given_again():
    base = ["--time-to-teleport", "-1", "--no-internal-links", "--random"]
    assert _merge_options(base, ["--time-to-teleport", "5"]) == [
        "--no-internal-links",
        "--random",
        "--time-to-teleport",
        "5",
    ]
    assert _merge_options(base, []) == base


def test_protocol_names():
    assert get_protocol("resco", network="arterial4x4").delta_time == 5
    assert get_protocol("resco", network="my_net").delta_time == 10
    with pytest.raises(ValidationError, match="protocol must be one of"):
        get_protocol("fast")


def _run_trace(env, plan, trace_class):
    env.reset(seed=1)
    env._sim = trace_class(env._sim, env.possible_agents)
    for phases in plan:
        env.step({a: phases for a in env.possible_agents})
    return env._sim.trace


@pytest.mark.parametrize("name", ["grid4x4", "arterial4x4"])
def test_resco_switch_is_yellow_then_green_inside_one_decision(envs, signal_trace, name):
    env = envs(**{**resco(name).env_kwargs(), "horizon": 40})
    trace = _run_trace(env, [0, 1, 1, 0], signal_trace)
    d, y = env.delta_time, env.yellow_time
    for agent, states in trace.items():
        light = env.lights[agent]
        g0, g1 = light.green_states[0], light.green_states[1]
        assert states[:d] == [g0] * d
        assert states[d : d + y] == [light.yellow_state(0, 1)] * y
        assert states[d + y : 3 * d] == [g1] * (2 * d - y)  # no minimum green holds it back
        assert states[3 * d : 3 * d + y] == [light.yellow_state(1, 0)] * y


def test_resco_switch_without_yellow_waits_the_yellow_slot(envs, signal_trace):
    """cologne8's light 32319828 goes from its left-turn phase to its through phase with
    no link losing its green: RESCO still changes only after the yellow slot."""
    kwargs = {**resco("cologne8").env_kwargs(), "horizon": 30, "tls_ids": ["32319828"]}
    light = envs(**kwargs).lights["32319828"]
    g0, g1 = light.green_states
    assert light.yellow_state(1, 0) == g1  # no yellow is needed from 1 to 0
    resco_env = envs(**kwargs)
    states = _run_trace(resco_env, [1, 1, 0], signal_trace)["32319828"]
    assert states[13:20] == [g1] * 7 and states[20:23] == [g1] * 3 and states[23:] == [g0] * 7
    resco_env.close()
    kwargs.update(protocol="mairl", min_green=0, delta_time=10)
    own = _run_trace(envs(**kwargs), [1, 1, 0], signal_trace)
    assert own["32319828"][20:] == [g0] * 10


def test_route_file_drawn_per_episode_from_the_seed(envs, tmp_path):
    shipped = resco("grid4x4").route_files[0]
    for k in (2, 3, 10):
        shutil.copy(shipped, tmp_path / f"grid4x4_{k}.rou.xml")
    (tmp_path / "grid4x4_x.rou.xml").write_text("<routes/>")  # not a numbered draw
    sc = resco("grid4x4", routes_dir=tmp_path)
    assert [p.name for p in sc.route_choices] == [f"grid4x4_{k}.rou.xml" for k in (1, 2, 3, 10)]
    env = envs(**{**sc.env_kwargs(), "horizon": 10})
    picks = {}
    for seed in range(12):
        env.reset(seed=seed)
        picks[seed] = env.episode_routes[0]
        assert env._sim.simulation.getOption("route-files") == str(picks[seed])
        env.close()
    assert len(set(picks.values())) > 1
    again = envs(**{**sc.env_kwargs(), "horizon": 10})
    for seed in (0, 5, 11):
        again.reset(seed=seed)
        assert again.episode_routes[0] == picks[seed]
        again.close()
    assert resco("cologne8").route_choices == ()  # RESCO draws no route file there


# RESCO's movement pairs of grid4x4, in its movement numbering: index i = 3 * approach +
# turn, approaches in the order vehicles heading south, west, north, east, turns in the
# order right, through, left. Phase k of every light serves the pair GRID_PAIRS[k].
GRID_PAIRS = [(1, 7), (2, 8), (1, 2), (7, 8), (4, 10), (5, 11), (10, 11), (4, 5)]


def _grid_lane(light: str, index: int) -> str:
    col, row = "ABCD".index(light[0]), int(light[1])
    approach, turn = divmod(index, 3)
    # The edge a vehicle heading south / west / north / east enters the light from.
    if approach == 0:
        src = f"{'ABCD'[col]}{row + 1}" if row < 3 else f"top{col}"
    elif approach == 1:
        src = f"{'ABCD'[col + 1]}{row}" if col < 3 else f"right{row}"
    elif approach == 2:
        src = f"{'ABCD'[col]}{row - 1}" if row > 0 else f"bottom{col}"
    else:
        src = f"{'ABCD'[col - 1]}{row}" if col > 0 else f"left{row}"
    return f"{src}{light}_{turn}"  # lane 0 turns right, 1 goes through, 2 turns left


def test_grid4x4_phase_pairs_are_resco_s():
    from mairl.envs.sumo.network import read_network
    from mairl.envs.sumo.pressure import build_resco_pressure

    net = read_network(resco("grid4x4").net_file)
    agents = sorted(net.lights)
    rp = build_resco_pressure(net, agents)
    in_part = rp.pressure.multiply(rp.pressure > 0).tocsr()
    for i, agent in enumerate(agents):
        for k, pair in enumerate(GRID_PAIRS):
            row = in_part[8 * i + k]
            lanes = {rp.lanes[j] for j in row.indices}
            assert lanes == {_grid_lane(agent, m) for m in pair}, (agent, k)


def _add_halted(sim, lane, positions, tag):
    edge, index = lane.rsplit("_", 1)
    sim.route.add(f"r-{tag}", [edge])
    for n, pos in enumerate(positions):
        vid = f"{tag}{n}"
        sim.vehicle.add(vid, f"r-{tag}", departLane=index, departPos=str(pos), departSpeed="0")
        sim.vehicle.setSpeed(vid, 0.0)
        sim.vehicle.setLaneChangeMode(vid, 0)


def test_pressure_of_held_vehicles_on_the_generated_grid(envs, grid2x2):
    """No demand but four vehicles held on A0's eastern through lane: A0's east-west
    through phase scores +4; B0's phases that feed that lane score -4; all else 0."""
    env = envs(net_file=grid2x2.net_file, horizon=40, protocol="resco")
    lane = "B0A0.140.00_1"
    env.reset(seed=0)
    _add_halted(env._sim, lane, [4, 14, 24, 34], "v")
    _, _, _, _, infos = env.step({a: 0 for a in env.possible_agents})
    expected = {a: np.zeros(4) for a in env.possible_agents}
    expected["A0"][2] = 4  # through from B0 (east) and from the west fringe
    expected["B0"][[1, 2]] = -4  # left from the south and through from the east, into B0A0
    for agent in env.possible_agents:
        ties = TIE_STEP * np.arange(4)
        np.testing.assert_allclose(infos[agent]["phase_pressure"] + ties, expected[agent])
        wave = infos[agent]["phase_wave"] + ties  # within 50 m, no downstream term
        np.testing.assert_allclose(wave, np.maximum(expected[agent], 0))


def test_detection_stops_200_m_before_the_stop_line(envs):
    """grid4x4's approach lanes are 272.8 m long: vehicles held 250 m and 225 m before
    the stop line are not counted, those 150 m and 20 m before it are."""
    sc = resco("grid4x4")
    env = envs(net_file=sc.net_file, horizon=20, protocol="resco")
    length = env.network.lane_length["B1A1_1"]
    env.reset(seed=0)
    _add_halted(env._sim, "B1A1_1", [length - d for d in (250, 225, 150, 20)], "w")
    _, _, _, _, infos = env.step({a: 0 for a in env.possible_agents})
    # B1A1_1: A1's through lane from the east, served by phases 4 (both directions) and 7.
    pressure = infos["A1"]["phase_pressure"] + TIE_STEP * np.arange(8)
    np.testing.assert_allclose(pressure, [0, 0, 0, 0, 2, 0, 0, 2])
    # B1 sends into B1A1 its through traffic from the east (phases 4, 7) and its left turn
    # from the south (phases 1, 3); its right turn from the north is no main movement.
    upstream = infos["B1"]["phase_pressure"] + TIE_STEP * np.arange(8)
    np.testing.assert_allclose(upstream, [0, -2, 0, -2, -2, 0, 0, -2])


def test_ties_go_to_the_first_phase(envs):
    from mairl.controllers import MaxPressureController

    env = envs(**{**resco("grid4x4").env_kwargs(), "horizon": 20})
    obs, infos = env.reset(seed=0)  # an empty network: every phase scores 0
    assert all(np.ptp(infos[a]["phase_pressure"]) < 1e-5 for a in env.possible_agents)
    infos = {a: {**infos[a], "phase": 3} for a in env.possible_agents}
    assert set(MaxPressureController().act(obs, infos).values()) == {0}  # not the current phase 3


def test_queue_bookkeeping_follows_resco():
    """A vehicle counts as queued while halted, and from its second observation on it
    stays queued until it leaves; a vehicle first seen halted is forgotten once."""
    from mairl.envs.sumo.pressure import QueueTracker

    tracker = QueueTracker(["a_0", "b_0"], {"a_0": "L", "b_0": "L"}, {"a_0": 300, "b_0": 300})
    q, near = tracker.update([[("x", 10.0, True), ("y", 250.0, True)], []])
    assert q.tolist() == [1, 0] and near.tolist() == [1, 0]  # y is beyond 200 m
    # First observation of the run: nothing is new, so x stays marked.
    q, _ = tracker.update([[("x", 5.0, False)], []])
    assert q.tolist() == [1, 0]
    # z is new and halted: counted now, but its mark is cleared (it was new).
    q, _ = tracker.update([[("x", 3.0, False)], [("z", 60.0, True)]])
    assert q.tolist() == [1, 1]
    q, near = tracker.update([[("x", 1.0, False)], [("z", 55.0, False)]])
    assert q.tolist() == [1, 0] and near.tolist() == [1, 0]
    # z halts again on its second observation: marked for good, even when moving on.
    q, _ = tracker.update([[], [("z", 40.0, True)]])
    assert q.tolist() == [0, 1]
    q, _ = tracker.update([[], [("z", 30.0, False)]])
    assert q.tolist() == [0, 1]
    tracker.reset()
    q, _ = tracker.update([[], [("z", 30.0, False)]])
    assert q.tolist() == [0, 0]
    with pytest.raises(ValidationError, match="must list 2 lanes"):
        tracker.update([[]])
    with pytest.raises(ValidationError, match="distance"):
        QueueTracker(["a_0"], {"a_0": "L"}, {"a_0": 1.0}, distance=0)


def test_the_simulator_steps_at_the_protocol_s_interval():
    from mairl.simulators import SumoScenario

    assert SumoScenario("cologne8").step_seconds == 10
    assert SumoScenario("arterial4x4").step_seconds == 5
    assert SumoScenario("cologne8", {"protocol": "mairl"}).step_seconds == 5
    assert SumoScenario("cologne8", {"delta_time": 20}).step_seconds == 20


def test_green_order_follows_the_program_clock():
    """A 56-s program Gr (20 s), yr (3), rG (30), ry (3): a window that starts inside rG
    meets rG first; one that starts in the yellow after it meets Gr first."""
    from mairl.envs.sumo.network import TrafficLight

    program = (("Gr", 20.0), ("yr", 3.0), ("rG", 30.0), ("ry", 3.0))
    light = TrafficLight(
        id="x",
        program_id="0",
        green_states=("Gr", "rG"),
        links=(("a_0", "b_0"), ("c_0", "d_0")),
        phase_in_lanes=(("a_0",), ("c_0",)),
        phase_links=((("a_0", "b_0"),), (("c_0", "d_0"),)),
        program=program,
    )
    assert light.green_order(0) == (0, 1)
    assert light.green_order(22.5) == (1, 0)  # in yr: rG is next
    assert light.green_order(25) == (1, 0)
    assert light.green_order(54) == (0, 1)
    assert light.green_order(56 * 100 + 25) == (1, 0)  # the program runs on the clock
    # SUMO delays a program by its offset: at t = 5 an offset-10 program is 51 s in (rG).
    shifted = TrafficLight(**{**light.__dict__, "offset": 10.0})
    assert shifted.green_order(5) == (1, 0)


def test_ties_follow_resco_s_phase_order_on_ingolstadt21():
    """RESCO's window starts 55 s into light 243641585's 85-s cycle (in the yellow before
    its third green), so RESCO's first action is that green: RESCO's table maps action 0
    of this light to its movement pair 2 (the southern approach), actions 1, 2 to the
    east-west through and the western left (valid_acts {2: 0, 4: 1, 7: 2})."""
    from mairl.envs.sumo.network import read_network
    from mairl.envs.sumo.pressure import build_resco_pressure

    net = read_network(resco("ingolstadt21").net_file)
    light = net.lights["243641585"]
    assert light.green_order(57600.0) == (2, 0, 1)
    rp = build_resco_pressure(net, ["243641585"], begin=57600.0)
    np.testing.assert_allclose(rp.ties / TIE_STEP, [1, 2, 0])
    in_lanes = [{rp.lanes[j] for j in rp.wave[k].indices} for k in range(3)]
    assert in_lanes[2] == {"23166741#5_2"}  # the southern approach's left turn
    assert build_resco_pressure(net, ["243641585"]).ties.tolist() == [0, TIE_STEP, 2 * TIE_STEP]


# RESCO's cologne8 table (resco_benchmark/config/signal_config.py, "downstream"): the
# lights whose queues each light's max-pressure subtracts.
COLOGNE8_CLUSTER = "cluster_1098574052_1098574061_247379905"
COLOGNE8_DOWNSTREAM = {
    "32319828": {"252017285"},
    "252017285": {COLOGNE8_CLUSTER, "62426694", "32319828"},
    COLOGNE8_CLUSTER: {"252017285"},
    "62426694": {"280120513", "252017285"},
    "280120513": {"26110729", "256201389", "62426694"},
    "256201389": {"280120513"},
    "26110729": {"280120513", "247379907"},
    "247379907": {"26110729"},
}


def _downstream_lights(rp):
    out_part = rp.pressure.multiply(rp.pressure < 0).tocsr()
    found, row = {}, 0
    for agent, pairs in rp.pairs.items():
        rows = range(row, row + len(pairs))
        found[agent] = {rp.owner[rp.lanes[j]] for r in rows for j in out_part[r].indices}
        row += len(pairs)
    return found


def test_cologne8_downstream_lights_are_resco_s():
    """Under the protocol each light subtracts the queues of exactly the lights RESCO's
    table names; the road between 247379907 and the cluster, which the table leaves out,
    would otherwise link them both ways."""
    from mairl.envs.sumo.network import read_network
    from mairl.envs.sumo.pressure import build_resco_pressure

    net = read_network(resco("cologne8").net_file)
    agents = sorted(net.lights)
    protocol = get_protocol("resco", network="cologne8")
    rp = build_resco_pressure(net, agents, begin=25200.0, unlinked=protocol.unlinked)
    assert _downstream_lights(rp) == COLOGNE8_DOWNSTREAM
    derived = _downstream_lights(build_resco_pressure(net, agents))
    assert derived["247379907"] == {"26110729", COLOGNE8_CLUSTER}
    assert derived[COLOGNE8_CLUSTER] == {"252017285", "247379907"}
    # RESCO's movement pairs of 247379907 for its actions 0-2 (valid_acts {4: 0, 5: 1,
    # 0: 2}: pairs W-W + E-E, W-S + E-N, S-S + N-N) and their lanes.
    resco_lanes = [
        {"186623965#15_0", "186623965#15_1", "-186623965#18_0", "-186623965#18_1"},
        {"186623965#15_1", "-186623965#18_1"},
        {"22917421#3_0", "-22917421#14_0"},
    ]
    assert agents[0] == "247379907"  # its phases are the first rows
    for k, lanes in enumerate(resco_lanes):
        assert {rp.lanes[j] for j in rp.wave[k].indices} == lanes
