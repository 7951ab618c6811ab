"""``--expert``: any demonstrator on the built-in grid (SUMO's in tests/cli/test_sumo_cli.py)."""

from __future__ import annotations

import numpy as np
import pytest

from mairl import controllers
from mairl.cli import main
from mairl.data import read_demonstrations
from mairl.evaluation.rollout import run
from mairl.experiments.demonstrate import Demonstrator, _to_demos, record_demonstrations
from mairl.irl.learned import load_rewards
from mairl.simulators import BuiltinGrid

LISTS = (
    "# my lists\n[S1 S4]\nif c1=H then 1; elif c4=H then 4\nelse 1\n[*]\nif c2>=M then 2 else 3\n"
)
COLUMNS = ("episode", "step", "agent_index", "state", "action", "next_state", "source_index")


def _rows(demos):
    return {k: np.asarray(getattr(demos, k)).tolist() for k in COLUMNS}


def test_the_default_records_what_the_paper_lists_recorded_before():
    sim = BuiltinGrid()
    demos = record_demonstrations(sim, seconds=300, epsilon=0.3, seed=4)
    # the recording as it was written before demonstrators had names
    noisy = controllers.EpsilonNoisy(sim.expert(), 0.3, seed=4, n_actions=4)
    rec = run(sim, noisy, seed=4, seconds=300, record_tuples=True)
    before = _to_demos(rec, sim.sizes, episode_offset=0, all_exploration=False)
    assert _rows(demos) == _rows(before)
    np.testing.assert_array_equal(demos.counts, before.counts)
    assert demos.extra["demonstrator"] == {"name": "paper", "label": "the paper's decision lists",
                                           "options": {}}  # fmt: skip
    assert _rows(
        record_demonstrations(sim, seconds=300, epsilon=0.3, seed=4, expert="paper")
    ) == _rows(demos)


@pytest.mark.parametrize("name", ["paper", "fixed-time", "max-pressure"])
def test_each_name_drives_the_recording(name, tmp_path):
    out = tmp_path / "d.parquet"
    assert main(["demonstrate", "--steps", "200", "--expert", name, "--epsilon", "0.25",
                 "--seed", "2", "--no-progress", "--out", str(out)]) == 0  # fmt: skip
    demos = read_demonstrations(out)
    assert demos.extra["demonstrator"]["name"] == name
    sim = BuiltinGrid()
    # the expert rows are the named controller's own actions, run on the same seed
    noisy = controllers.EpsilonNoisy(Demonstrator(name).controller(sim), 0.25, seed=2, n_actions=4)
    rec = run(sim, noisy, seed=2, seconds=200, record_tuples=True)
    np.testing.assert_array_equal(demos.action, rec.tuples["action"].ravel())
    share = 1 - demos.is_expert.mean()
    assert 0.15 < share < 0.35  # epsilon exploration, whoever demonstrates


def test_fixed_time_expert_rows_follow_the_cycle():
    demos = record_demonstrations(BuiltinGrid(), seconds=120, epsilon=0.2, seed=0,
                                  expert="fixed-time")  # fmt: skip
    cycle = np.repeat(np.arange(4), 10)  # 10-second greens, decisions every second
    step = np.asarray(demos.step)
    expert = demos.is_expert
    np.testing.assert_array_equal(np.asarray(demos.action)[expert], cycle[step[expert] % 40])
    assert demos.extra["demonstrator"]["options"] == {"green_seconds": 10}


def test_actuated_on_the_builtin_grid_is_refused_with_status_2(tmp_path, capsys):
    out = tmp_path / "d.parquet"
    assert main(["demonstrate", "--steps", "50", "--expert", "actuated", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "needs SUMO" in err and "fixed-time" in err and not out.exists()


def test_an_unknown_name_is_refused_with_status_2(tmp_path, capsys):
    assert main(["demonstrate", "--steps", "50", "--expert", "greedy",
                 "--out", str(tmp_path / "d.parquet")]) == 2  # fmt: skip
    assert "'greedy' is neither" in capsys.readouterr().err


def test_a_bad_list_file_names_line_and_token_with_status_2(tmp_path, capsys):
    bad = tmp_path / "bad.txt"
    bad.write_text("[S1]\nif c1=H then 1 else 1\n[*]\nif c2=X then 2 else 2\n")
    out = tmp_path / "d.parquet"
    assert main(["demonstrate", "--steps", "50", "--expert", str(bad), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "bad.txt" in err and "'X', line 4, column 7" in err and not out.exists()


def test_a_custom_list_file_is_learned_from_and_named_downstream(tmp_path, capsys):
    lists = tmp_path / "mine.txt"
    lists.write_text(LISTS)
    demos_file, rewards_file = tmp_path / "d.parquet", tmp_path / "r.npz"
    assert main(["demonstrate", "--steps", "600", "--expert", str(lists), "--seed", "1",
                 "--no-progress", "--out", str(demos_file)]) == 0  # fmt: skip
    assert "by decision lists of mine.txt" in capsys.readouterr().out
    demos = read_demonstrations(demos_file)
    meta = demos.extra["demonstrator"]
    assert meta["name"] == "file" and meta["options"]["file"] == str(lists)
    assert meta["options"]["lists"]["S2"] == "if c2>=M then 2; else 3"
    # expert rows act as the file's lists say
    tables = Demonstrator.of(str(lists)).policy_tables(BuiltinGrid())
    for agent in demos.agents:
        s, a, _ = demos.tuples(agent, source="expert")
        np.testing.assert_array_equal(a, tables[agent][s])
    assert main(["irl", "--demos", str(demos_file), "--out", str(rewards_file)]) == 0
    assert "learned from decision lists of mine.txt" in capsys.readouterr().out
    rewards = load_rewards(rewards_file)
    assert rewards.meta["demonstrations"]["demonstrator"] == meta
    learner_file = tmp_path / "l.npz"
    assert main(["train", "--rewards", str(rewards_file), "--steps", "60", "--no-progress",
                 "--out", str(learner_file)]) == 0  # fmt: skip
    assert "rewards learned from decision lists of mine.txt" in capsys.readouterr().out
    from mairl.rl import load_learner

    assert load_learner(learner_file)[2]["summary"]["demonstrator"] == meta
    # the learned expert policy is the file's list on every state the expert visited
    for k, agent in enumerate(rewards.agents):
        seen = rewards.expert_policy[k] >= 0
        assert seen.sum() > 0
        np.testing.assert_array_equal(rewards.expert_policy[k][seen], tables[agent][seen])


SMALL = {"quick": True, "seeds": 2, "examples": (200, 400), "eval_seconds": 200,
         "regularizers": ("l1",)}  # fmt: skip


def test_reproduce_compares_the_learner_with_the_chosen_demonstrator():
    from mairl.experiments.reproduce import ReproduceConfig, run

    cfg = ReproduceConfig.preset(expert="max-pressure", **SMALL,
                                 controllers=("expert", "learner", "max-pressure"))  # fmt: skip
    results = run(cfg)
    ctrl = results["fig4"]["controllers"]
    # Figure 4's expert is the demonstrator: the same runs as the max-pressure baseline's
    assert ctrl["expert"]["waiting_per_seed"] == ctrl["max-pressure"]["waiting_per_seed"]
    assert ctrl["expert"]["label"] == "expert: max-pressure"
    assert results["demonstrator"]["name"] == "max-pressure"
    assert results["config"]["expert"] == "max-pressure"
    assert results["findings"][0].endswith("is max-pressure.")
    demos = results["_demos_seed0"]
    assert demos.extra["demonstrator"] == results["demonstrator"]
    assert (
        results["_rewards_seed0"].meta["demonstrations"]["demonstrator"]["name"] == "max-pressure"
    )
    # Figure 3's match is against the policy max-pressure showed (its most frequent action)
    policy = Demonstrator("max-pressure").policy(BuiltinGrid(), [demos])
    s, a, _ = demos.tuples("S1", source="expert")
    visited = np.unique(s)
    counts = np.zeros((81, 4), int)
    np.add.at(counts, (s, a), 1)
    np.testing.assert_array_equal(policy["S1"][visited], counts[visited].argmax(axis=1))


def test_reproduce_learns_from_a_list_file_and_the_report_says_so(tmp_path):
    lists = tmp_path / "mine.txt"
    lists.write_text(LISTS)
    out = tmp_path / "run"
    assert main(["reproduce", "--quick", "--expert", str(lists), "--seeds", "2", "--examples",
                 "200,400", "--eval-steps", "200", "--no-progress",
                 "--out", str(out)]) == 0  # fmt: skip
    import json

    results = json.loads((out / "results.json").read_text())
    assert results["demonstrator"]["label"] == "decision lists of mine.txt"
    assert results["fig4"]["controllers"]["expert"]["label"] == "expert: decision lists of mine.txt"
    report = (out / "report.md").read_text()
    assert "of decision lists of mine.txt (file" in report
    assert read_demonstrations(out / "demonstrations_seed0.parquet").extra["demonstrator"][
        "options"]["lists"]["S1"] == "if c1=H then 1; elif c4=H then 4; else 1"  # fmt: skip


def test_reproduce_refuses_actuated_on_the_builtin_grid(tmp_path, capsys):
    assert main(["reproduce", "--quick", "--expert", "actuated",
                 "--out", str(tmp_path / "run")]) == 2  # fmt: skip
    assert "needs SUMO" in capsys.readouterr().err


def test_the_config_refuses_an_unknown_demonstrator():
    from mairl.errors import ValidationError
    from mairl.experiments.reproduce import ReproduceConfig

    with pytest.raises(ValidationError, match="expert must be one of"):
        ReproduceConfig.preset(expert="nobody")
