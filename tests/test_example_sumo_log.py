"""examples/sumo_signal_log.py: a SUMO run recorded through TraCI becomes the demonstration
table mairl itself records from SUMO's own program, row for row."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import numpy as np
import pytest

from mairl.data import read_demonstrations

libsumo = pytest.importorskip("libsumo")
pytestmark = pytest.mark.sumo

SCRIPT = Path(__file__).resolve().parents[1] / "examples" / "sumo_signal_log.py"


def _example():
    spec = importlib.util.spec_from_file_location("sumo_signal_log", SCRIPT)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_a_traci_log_converts_to_the_table_mairl_records(tmp_path):
    from mairl.envs.sumo.backend import sumo_tool
    from mairl.experiments.demonstrate import record_demonstrations
    from mairl.simulators import make_simulator

    example = _example()
    sim = make_simulator("sumo", scenario="grid2x2")
    seconds, seed = 300, 5
    # mairl's own recording of the network's fixed-time program, without exploration
    ours = record_demonstrations(sim, seconds=seconds, epsilon=0.0, seed=seed, expert="fixed-time")
    # the same SUMO command, run outside mairl through the TraCI API (libsumo's)
    env = sim.make_env(seed=seed, seconds=seconds, signal_control="program")
    env.reset(seed=seed)
    command = [sumo_tool("sumo"), *env._sumo_args(env.sumo_seed)]
    lanes = {a: env.lights[a].in_lanes for a in env.possible_agents}
    net_file = env.network.path
    env.close()
    log = example.record(libsumo, command, lanes=lanes, seconds=seconds, every=sim.step_seconds)
    path = example.write_rows(example.to_rows(log, net_file), tmp_path / "log.csv")
    theirs = read_demonstrations(path, n_states=sim.n_states(), n_actions=sim.n_actions())
    assert theirs.agents == ours.agents
    for agent in ours.agents:
        for mine, got in zip(ours.tuples(agent), theirs.tuples(agent), strict=True):
            np.testing.assert_array_equal(got, mine)
    assert len(np.unique(theirs.action)) > 1
