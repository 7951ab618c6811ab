"""SUMO's own programs as demonstrators: the recorded action is the green SUMO shows, and an
exploratory action switches the light (through the yellow) before the program runs on."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.cli import main
from mairl.data import read_demonstrations

pytest.importorskip("libsumo")
pytestmark = pytest.mark.sumo


@pytest.fixture(scope="module")
def sim():
    from mairl.simulators import make_simulator

    return make_simulator("sumo", scenario="grid2x2")


def test_an_action_under_sumos_control_switches_the_light_and_the_program_runs_on(sim):
    env = sim.make_env(seed=0, seconds=300, signal_control="actuated")
    try:
        _, infos = env.reset(seed=0)
        agent = env.possible_agents[0]
        switched = 0
        for _ in range(40):
            info = infos[agent]
            target = (info["phase"] + 1) % env.n_phases(agent)
            request = {} if info["blocked"] else {agent: target}
            _obs, _, _, _, infos = env.step(request)
            if request:  # yellow (3 s) fits in the step (5 s): the new green is up
                assert infos[agent]["phase"] == target
                state = env._sim.trafficlight.getRedYellowGreenState(agent)
                assert state == env.lights[agent].green_states[target]
                assert env._sim.trafficlight.getProgram(agent) == "mairl-actuated"
                switched += 1
        assert switched >= 3
    finally:
        env.close()


@pytest.mark.parametrize("name", ["actuated", "fixed-time", "max-pressure"])
def test_sumo_demonstrators_record_with_exploration(name, tmp_path, sim):
    out = tmp_path / "d.parquet"
    assert main(["demonstrate", "--simulator", "sumo", "--scenario", "grid2x2", "--steps",
                 "300", "--expert", name, "--epsilon", "0.3", "--seed", "1", "--no-progress",
                 "--out", str(out)]) == 0  # fmt: skip
    demos = read_demonstrations(out)
    assert demos.extra["demonstrator"]["name"] == name
    assert 0.1 < 1 - demos.is_expert.mean() < 0.5
    for agent in demos.agents:
        _, actions, _ = demos.tuples(agent, source="expert")
        k = demos.n_actions_of(agent)
        assert actions.min() >= 0 and actions.max() < k
        assert len(np.unique(actions)) > 1  # the program cycles through its greens


def test_a_list_file_serves_every_sumo_light_at_its_own_phase_count(tmp_path, sim):
    from mairl.experiments.demonstrate import Demonstrator

    lists = tmp_path / "lights.txt"
    lists.write_text("# every light\nif c1=H then 1\nelif c2>=M then 2\nelse 1\n")
    out = tmp_path / "d.parquet"
    assert main(["demonstrate", "--simulator", "sumo", "--scenario", "grid2x2", "--steps",
                 "200", "--expert", str(lists), "--no-progress",
                 "--out", str(out)]) == 0  # fmt: skip
    demos = read_demonstrations(out)
    tables = Demonstrator.of(str(lists)).policy_tables(sim)
    for agent in demos.agents:
        assert tables[agent].shape == (demos.n_states_of(agent),)
        s, a, _ = demos.tuples(agent, source="expert")  # the list's request, blocked or not
        np.testing.assert_array_equal(a, tables[agent][s])
