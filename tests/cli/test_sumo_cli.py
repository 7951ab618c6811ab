"""The one pipeline from the command line on SUMO's 2 x 2 scenario (short horizons): the same
commands, files and results as on the built-in grid."""

from __future__ import annotations

import json

import numpy as np
import pytest

from mairl.cli import main

pytest.importorskip("libsumo")
pytestmark = pytest.mark.sumo


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    folder = tmp_path_factory.mktemp("sumo-cli")
    demos, rewards, learner = folder / "d.parquet", folder / "r.npz", folder / "l.npz"
    assert main(["demonstrate", "--simulator", "sumo", "--scenario", "grid2x2", "--episodes",
                 "2", "--steps", "300", "--seed", "3", "--out", str(demos)]) == 0  # fmt: skip
    assert main(["irl", "--demos", str(demos), "--out", str(rewards)]) == 0
    train = ["train", "--simulator", "sumo", "--rewards", str(rewards), "--demos", str(demos),
             "--steps", "300", "--episodes", "1", "--out", str(learner)]  # fmt: skip
    assert main(train) == 0
    return {"demos": demos, "rewards": rewards, "learner": learner, "folder": folder}


def test_demonstrate_irl_train_write_the_shared_files(files):
    from mairl.data import read_demonstrations
    from mairl.irl.learned import learn_rewards, load_rewards
    from mairl.rl import load_learner

    demos = read_demonstrations(files["demos"])  # the one table format: Parquet
    assert len(demos.rows_of("A0")) == 2 * 300 // 5
    assert set(demos.agents) == {"A0", "A1", "B0", "B1"}
    assert all(n == 3**k for n, k in demos.sizes().values())
    assert demos.blocked.any() and not demos.blocked.all()  # yellow and min green block
    rewards = load_rewards(files["rewards"])
    again = learn_rewards(demos, lam=0.1)  # the CLI's defaults (L1, lam 0.1)
    for k in range(len(rewards.agents)):
        np.testing.assert_allclose(rewards.theta[k], again.theta[k], atol=1e-9)
    learner, _, meta = load_learner(files["learner"])
    assert dict(zip(learner.agents, learner.action_counts, strict=True)) == {
        a: k for a, (_, k) in demos.sizes().items()
    }
    assert meta["summary"]["simulator"]["name"] == "sumo"


def test_evaluate_and_simulate_with_a_saved_learner(files, tmp_path, capsys):
    out = tmp_path / "table.json"
    learner = str(files["learner"])
    assert main(["evaluate", "--simulator", "sumo", "--steps", "200", "--seeds", "2",
                 "--controllers", f"expert,mine:learner={learner},max-pressure,actuated",
                 "--out", str(out)]) == 0  # fmt: skip
    table = capsys.readouterr().out
    assert "mine" in table and "max-pressure" in table and "delay" in table
    result = json.loads(out.read_text())
    assert list(result["controllers"]) == ["expert", "mine", "max-pressure", "actuated"]
    for c in result["controllers"].values():
        assert len(c["delay_per_seed"]) == 2 and c["delay_mean"] > 0
    # a learner re-read for each seed: the same seed twice gives the same run
    twice = tmp_path / "twice.json"
    assert main(["evaluate", "--simulator", "sumo", "--steps", "200", "--seeds", "1",
                 "--controllers", f"a:learner={learner},b:learner={learner}",
                 "--out", str(twice)]) == 0  # fmt: skip
    runs = json.loads(twice.read_text())["controllers"]
    assert runs["a"]["delay_per_seed"] == runs["b"]["delay_per_seed"]
    assert main(["simulate", "--simulator", "sumo", "--controller", "learner", "--learner",
                 learner, "--steps", "100"]) == 0  # fmt: skip


def test_reproduce_on_sumo_writes_the_same_files_as_the_builtin_grid(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["reproduce", "--backend", "sumo", "--scenario", "grid2x2", "--quick",
                 "--horizon", "200", "--seeds", "2", "--out", str(out)]) == 0  # fmt: skip
    printed = capsys.readouterr().out
    for name in ("expert", "learner", "fixed-time", "actuated", "max-pressure"):
        assert name in printed
    assert "the paper's program" in printed  # the paper's exact form beside the recommended
    results = json.loads((out / "results.json").read_text())
    assert results["schema"] == "mairl.reproduce/2"
    assert results["simulator"]["scenario"] == "grid2x2"
    assert results["config"]["eval_seconds"] == 200 and results["config"]["seeds"] == 2
    for name in (
        "report.md",
        "report.html",
        "fig2_rewards.png",
        "fig3_match.png",
        "fig4_vehicles.png",
        "demonstrations_seed0.parquet",
        "rewards_l1_seed0.npz",
    ):
        assert (out / name).stat().st_size > 0, name


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["reproduce", "--simulator", "sumo", "--grid", "3x3"], "--grid is for the built-in"),
        (["reproduce", "--scenario", "grid4x4"], "--scenario needs --simulator sumo"),
        (["simulate", "--simulator", "sumo", "--green-time", "20"], "network's own program"),
        (["evaluate", "--simulator", "sumo", "--controllers", "expert,learner"], "needs a file"),
        (["evaluate", "--simulator", "sumo", "--controllers", "warp"], "'warp'"),
        (["simulate", "--simulator", "sumo", "--controller", "learner"], "--learner FILE"),
        (["simulate", "--simulator", "sumo", "--gif", "x.gif", "--steps", "10"], "renderer"),
        (["reproduce", "--simulator", "sumo", "--scenario", "atlantis"], "'atlantis'"),
        (["simulate", "--controller", "actuated", "--steps", "5"], "'actuated' is not one"),
    ],
)
def test_bad_sumo_arguments_exit_2_naming_the_value(argv, message, capsys):
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_files_of_the_wrong_kind_or_size_are_named(files, tmp_path, capsys):
    assert main(["train", "--simulator", "sumo", "--rewards", str(files["learner"]),
                 "--out", str(tmp_path / "x.npz")]) == 2  # fmt: skip
    err = capsys.readouterr().err
    assert "l.npz" in err and "mairl.learner/2" in err and "mairl.rewards/2" in err
    # a SUMO learner on the built-in grid: its agents and sizes do not fit
    assert main(["simulate", "--controller", "learner", "--learner", str(files["learner"]),
                 "--steps", "5"]) == 2  # fmt: skip
    assert "builtin 2x2" in capsys.readouterr().err
