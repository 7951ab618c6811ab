"""The whole pipeline from the command line on SUMO's 2 x 2 scenario (short horizons)."""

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
    demos, rewards, learner = folder / "d.npz", folder / "r.npz", folder / "l.npz"
    assert main(["demonstrate", "--backend", "sumo", "--scenario", "grid2x2", "--episodes", "2",
                 "--steps", "300", "--seed", "3", "--out", str(demos)]) == 0  # fmt: skip
    assert main(["irl", "--demos", str(demos), "--out", str(rewards)]) == 0
    assert main(["train", "--backend", "sumo", "--rewards", str(rewards), "--demos", str(demos),
                 "--steps", "300", "--episodes", "1", "--out", str(learner)]) == 0  # fmt: skip
    return {"demos": demos, "rewards": rewards, "learner": learner, "folder": folder}


def test_demonstrate_irl_train_write_their_files(files, capsys):
    from mairl.envs.sumo import pipeline as pl
    from mairl.envs.sumo.storage import load_learner, load_rewards

    demos = pl.Demonstrations.load(files["demos"])
    assert len(demos) == 2 * 300 // 5 and set(demos.n_actions) == {"A0", "A1", "B0", "B1"}
    rewards = load_rewards(files["rewards"])
    again = pl.irl(demos)  # the CLI's defaults are the pipeline's (L1, lam 0.1)
    for agent in demos.n_actions:
        np.testing.assert_allclose(rewards.theta[agent], again.theta[agent], atol=1e-9)
    learner = load_learner(files["learner"])
    assert learner.n_actions == demos.n_actions and not learner.greedy


def test_irl_examples_uses_the_first_decisions(files, tmp_path):
    from mairl.envs.sumo import pipeline as pl
    from mairl.envs.sumo.storage import load_rewards

    out = tmp_path / "r20.npz"
    assert main(["irl", "--demos", str(files["demos"]), "--examples", "20",
                 "--regularizer", "l2", "--out", str(out)]) == 0  # fmt: skip
    expected = pl.irl(pl.Demonstrations.load(files["demos"]).first(20), regularizer="l2")
    got = load_rewards(out)
    for agent, theta in expected.theta.items():
        np.testing.assert_allclose(got.theta[agent], theta, atol=1e-6)


def test_evaluate_and_simulate_with_a_saved_learner(files, tmp_path, capsys):
    out = tmp_path / "table.json"
    learner = str(files["learner"])
    assert main(["evaluate", "--backend", "sumo", "--steps", "200", "--seeds", "2",
                 "--controllers", f"expert,mine:learner={learner},max-pressure",
                 "--out", str(out)]) == 0  # fmt: skip
    table = capsys.readouterr().out
    assert "mine" in table and "max-pressure" in table
    result = json.loads(out.read_text())
    assert list(result["controllers"]) == ["expert", "mine", "max-pressure"]
    # a learner re-read for each seed: the same seed twice gives the same run
    twice = tmp_path / "twice.json"
    assert main(["evaluate", "--backend", "sumo", "--steps", "200", "--seeds", "1",
                 "--controllers", f"a:learner={learner},b:learner={learner}",
                 "--out", str(twice)]) == 0  # fmt: skip
    runs = json.loads(twice.read_text())["controllers"]
    assert runs["a"]["delay_per_seed"] == runs["b"]["delay_per_seed"]
    assert main(["simulate", "--backend", "sumo", "--controller", "learner", "--learner", learner,
                 "--steps", "100"]) == 0  # fmt: skip


def test_reproduce_on_sumo_writes_results_and_prints_the_table(tmp_path, capsys):
    out = tmp_path / "rep"
    assert main(["reproduce", "--backend", "sumo", "--scenario", "grid2x2", "--quick",
                 "--horizon", "200", "--seeds", "2", "--out", str(out)]) == 0  # fmt: skip
    printed = capsys.readouterr().out
    for name in ("expert", "learner", "fixed-time", "actuated", "max-pressure"):
        assert name in printed
    results = json.loads((out / "results.json").read_text())
    assert results["schema"] == "mairl.sumo-reproduce/1"
    assert results["config"]["horizon"] == 200 and results["config"]["seeds"] == 2
    for name in ("report.md", "fig3_match.png", "fig4_delay.png"):
        assert (out / name).stat().st_size > 0


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["reproduce", "--backend", "sumo", "--eval-steps", "100"], "--horizon"),
        (["reproduce", "--horizon", "100"], "--horizon is for --backend sumo"),
        (["train", "--backend", "sumo", "--true-reward"], "--true-reward is for the builtin"),
        (["evaluate", "--backend", "sumo", "--controllers", "expert,learner"], "needs a file"),
        (["evaluate", "--backend", "sumo", "--controllers", "warp"], "'warp'"),
        (["simulate", "--backend", "sumo", "--controller", "learner"], "--learner FILE"),
        (["reproduce", "--backend", "sumo", "--scenario", "atlantis"], "'atlantis'"),
    ],
)
def test_bad_sumo_arguments_exit_2_naming_the_value(argv, message, capsys):
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_a_file_of_the_wrong_kind_is_named(files, tmp_path, capsys):
    assert main(["train", "--backend", "sumo", "--rewards", str(files["demos"]),
                 "--out", str(tmp_path / "x.npz")]) == 2  # fmt: skip
    err = capsys.readouterr().err
    assert "d.npz" in err and "mairl.sumo-demos/1" in err and "mairl.sumo-rewards/1" in err
    assert main(["irl", "--demos", str(files["demos"]), "--prior", "1"]) == 2
    assert "--prior" in capsys.readouterr().err
