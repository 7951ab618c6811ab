"""Every command through ``main(argv)`` in-process, with tiny budgets."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

from mairl.cli import main
from mairl.data import read_demonstrations
from mairl.irl.learned import load_rewards
from mairl.rl import load_learner

COMMANDS = ["example", "simulate", "demonstrate", "irl", "train", "evaluate", "reproduce", "bench"]


@pytest.fixture(scope="module")
def workdir(tmp_path_factory):
    """A demonstration file, rewards learned from it and a trained learner."""
    root = tmp_path_factory.mktemp("cli")
    demos = root / "demos.parquet"
    assert main(["demonstrate", "--steps", "300", "--epsilon", "0.3", "--seed", "3",
                 "--out", str(demos)]) == 0  # fmt: skip
    rewards = root / "rewards.npz"
    assert main(["irl", "--demos", str(demos), "--out", str(rewards)]) == 0
    learner = root / "learner.npz"
    assert main(["train", "--rewards", str(rewards), "--demos", str(demos), "--steps", "60",
                 "--out", str(learner)]) == 0  # fmt: skip
    return root


@pytest.mark.parametrize("command", COMMANDS)
def test_help(command, capsys):
    assert main([command, "--help"]) == 0
    assert f"usage: mairl {command}" in capsys.readouterr().out


def test_no_command_prints_help(capsys):
    assert main([]) == 0
    assert "COMMAND" in capsys.readouterr().out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["simulate", "--grid", "2y2"], "grid must look like ROWSxCOLS"),
        (["simulate", "--controller", "psychic"], "invalid choice: 'psychic'"),
        (["simulate", "--steps", "0"], "expected an integer >= 1; got 0"),
        (["demonstrate", "--epsilon", "1.5"], "expected a number in [0, 1]"),
        (["irl"], "the following arguments are required: --demos"),
        (["irl", "--demos", "/nonexistent/d.parquet"], "demonstration file not found"),
        (["reproduce", "--examples", "10,x"], "comma-separated integers"),
        (["evaluate", "--controllers", "expert,oracle", "--steps", "5"], "unknown controller"),
        (["simulate", "--controller", "learner", "--steps", "5"], "needs a saved learner"),
        (["train", "--steps", "5"], "give --rewards FILE"),
        (["simulate", "--env", "no_such_option=1", "--steps", "5"], "no_such_option"),
        (["simulate", "--config", "/nonexistent.toml"], "config file not found"),
    ],
)
def test_bad_arguments_exit_2(argv, message, capsys):
    assert main(argv) == 2
    assert message in capsys.readouterr().err


def test_config_file_sets_options_and_env(tmp_path, capsys):
    cfg = tmp_path / "run.toml"
    cfg.write_text(
        'seed = 4\n[simulate]\ncontroller = "fixed-time"\nsteps = 40\nwindow = 10\n'
        "[env]\nhorizon = 1000\narrival_rate = 0.02\n"
    )
    out = tmp_path / "m.json"
    assert main(["simulate", "--config", str(cfg), "--out", str(out)]) == 0
    result = json.loads(out.read_text())
    assert result["seeds"] == [4]
    assert list(result["controllers"]) == ["fixed-time"]
    assert result["steps"] == 40
    bad = tmp_path / "bad.toml"
    bad.write_text("[simulate]\nstepz = 3\n")
    assert main(["simulate", "--config", str(bad)]) == 2
    assert "unknown option 'stepz'" in capsys.readouterr().err


def test_example(capsys):
    assert main(["example", "--seed", "1"]) == 0
    assert capsys.readouterr().out.strip()


def test_demonstrate_output(workdir):
    demos = read_demonstrations(workdir / "demos.parquet")
    assert demos.agents == ("S1", "S2", "S3", "S4")
    assert len(demos) == 4 * 300
    share = float(np.mean(demos.source == "exploration"))
    assert 0.15 < share < 0.45  # epsilon 0.3
    assert demos.counts.shape == (1200, 4)


def test_demonstrate_csv(tmp_path, capsys):
    out = tmp_path / "d.csv"
    assert main(["demonstrate", "--steps", "20", "--exploration-steps", "10",
                 "--out", str(out)]) == 0  # fmt: skip
    demos = read_demonstrations(out)
    assert len(demos) == 4 * 30
    assert set(demos.select(source="expert").episode.tolist()) == {0}
    assert "120 tuples" in capsys.readouterr().out


def test_irl_output(workdir):
    rewards = load_rewards(workdir / "rewards.npz")
    meta = rewards.meta  # one file: the metadata travels inside the .npz
    assert not (workdir / "rewards.json").exists()
    assert np.stack(rewards.theta).shape == (4, 81)
    assert np.all(np.abs(rewards.theta) <= 1.0 + 1e-9)
    assert set(meta["status"].values()) == {"optimal"}
    assert meta["regularizer"] == "l1" and meta["lam"] == 0.1


def test_irl_examples_and_regularizer(workdir, tmp_path):
    out = tmp_path / "r2.npz"
    assert main(["irl", "--demos", str(workdir / "demos.parquet"), "--regularizer", "l2",
                 "--examples", "100", "--out", str(out)]) == 0  # fmt: skip
    meta = load_rewards(out).meta
    assert meta["regularizer"] == "l2"
    assert set(meta["tuples_per_agent"].values()) == {100}


def test_irl_method_maxent(workdir, capsys):
    from mairl.irl.learned import learn_rewards

    out = workdir / "maxent.npz"
    demos = workdir / "demos.parquet"
    assert main(["irl", "--demos", str(demos), "--method", "maxent", "--examples", "100",
                 "--out", str(out)]) == 0  # fmt: skip
    assert "maximum-entropy" in capsys.readouterr().out
    got = load_rewards(out)
    assert got.meta["method"] == "maxent"
    want = learn_rewards(read_demonstrations(demos), method="maxent", examples=100)
    np.testing.assert_allclose(np.concatenate(got.theta), np.concatenate(want.theta))
    assert main(["irl", "--demos", str(demos), "--method", "gail"]) == 2


def test_train_and_reload(workdir):
    learner, _, meta = load_learner(workdir / "learner.npz")
    assert not (workdir / "learner.json").exists()  # one file
    assert learner.fixed_reward
    assert meta["summary"]["steps"] == 60
    # warm start (300 replayed steps) + 60 online steps
    assert learner.steps == 300 + 60


def test_train_safe_min_count_keeps_to_the_demonstrated_actions(workdir, tmp_path):
    from mairl.experiments.training import safe_actions

    out = tmp_path / "safe.npz"
    rewards = workdir / "rewards.npz"
    assert main(["train", "--rewards", str(rewards), "--steps", "40", "--safe-min-count",
                 "5", "--selection", "greedy", "--out", str(out)]) == 0  # fmt: skip
    learner, _, meta = load_learner(out)
    assert meta["summary"]["safe_min_count"] == 5
    allowed = safe_actions(load_rewards(rewards), 5)
    for agent, policy in learner.greedy_policy().items():
        assert allowed[agent][np.arange(policy.size), policy].all()
    assert main(["train", "--true-reward", "--safe-min-count", "5"]) == 2


def test_train_safe_baseline_takes_the_lists_action_where_no_tuple_shows_one(workdir, tmp_path):
    from mairl.experiments.training import safe_actions
    from mairl.simulators import BuiltinGrid

    out = tmp_path / "known.npz"
    rewards = load_rewards(workdir / "rewards.npz")
    assert main(["train", "--rewards", str(workdir / "rewards.npz"), "--steps", "40",
                 "--safe-min-count", "5", "--safe-baseline", "paper", "--selection", "greedy",
                 "--out", str(out)])  == 0  # fmt: skip
    learner, _, meta = load_learner(out)
    assert meta["summary"]["safe_baseline"] == "known"
    tables = BuiltinGrid().expert().policy_tables()
    allowed = safe_actions(rewards, 5, baseline=tables)
    unseen = {a: rewards.visits[k].sum(axis=1) == 0 for k, a in enumerate(rewards.agents)}
    assert any(u.any() for u in unseen.values())
    for agent, policy in learner.greedy_policy().items():
        assert allowed[agent][np.arange(policy.size), policy].all()
        # no tuple in the state: nothing but the lists' action is supported there
        np.testing.assert_array_equal(policy[unseen[agent]], tables[agent][unseen[agent]])
    assert main(["train", "--rewards", str(workdir / "rewards.npz"),
                 "--safe-baseline", "paper"]) == 2  # fmt: skip
    assert main(["train", "--rewards", str(workdir / "rewards.npz"), "--safe-min-count", "5",
                 "--safe-baseline", "fixed-time"]) == 2  # fmt: skip


def test_train_safe_test_judges_alternatives_as_safe_actions_does(workdir, tmp_path):
    from mairl.cli.train import SAFE_TESTS as CLI_TESTS
    from mairl.experiments.training import SAFE_TESTS, safe_actions

    assert CLI_TESTS == SAFE_TESTS
    out = tmp_path / "one_step.npz"
    rewards = load_rewards(workdir / "rewards.npz")
    assert main(["train", "--rewards", str(workdir / "rewards.npz"), "--steps", "40",
                 "--safe-min-count", "2", "--safe-test", "baseline-bonferroni",
                 "--selection", "greedy", "--out", str(out)]) == 0  # fmt: skip
    learner, _, meta = load_learner(out)
    assert meta["summary"]["safe_test"] == "baseline-bonferroni"
    allowed = safe_actions(rewards, 2, test_values="baseline", family_wise=True)
    for agent, policy in learner.greedy_policy().items():
        assert allowed[agent][np.arange(policy.size), policy].all()
    assert main(["train", "--rewards", str(workdir / "rewards.npz"),
                 "--safe-test", "baseline"]) == 2  # fmt: skip


def test_train_true_reward(tmp_path):
    out = tmp_path / "t.npz"
    assert main(["train", "--true-reward", "--steps", "50", "--out", str(out)]) == 0
    assert not load_learner(out)[0].fixed_reward


def test_simulate_with_learner_and_gif(workdir, tmp_path, capsys):
    gif = tmp_path / "run.gif"
    out = tmp_path / "m.json"
    assert main(["simulate", "--controller", "learner", "--learner",
                 str(workdir / "learner.npz"), "--steps", "30", "--window", "10",
                 "--gif", str(gif), "--gif-steps", "5", "--out", str(out)]) == 0  # fmt: skip
    with Image.open(gif) as img:
        assert 2 <= img.n_frames <= 5  # Pillow merges identical consecutive frames
    result = json.loads(out.read_text())
    assert "vehicles waiting" in capsys.readouterr().out
    assert len(result["controllers"]["learner"]["series_mean"]) == 3


@pytest.mark.parametrize("controller", ["expert", "fixed-time", "max-pressure", "random"])
def test_simulate_controllers(controller, capsys):
    assert main(["simulate", "--controller", controller, "--steps", "25", "--window", "5",
                 "--seeds", "2"]) == 0  # fmt: skip
    assert "[" in capsys.readouterr().out


def test_evaluate(workdir, tmp_path, capsys):
    out = tmp_path / "cmp.json"
    spec = f"expert,random,mine:learner={workdir / 'learner.npz'}"
    assert main(["evaluate", "--controllers", spec, "--steps", "30", "--window", "10",
                 "--seeds", "2", "--out", str(out)]) == 0  # fmt: skip
    result = json.loads(out.read_text())
    assert list(result["controllers"]) == ["expert", "random", "mine"]
    for c in result["controllers"].values():
        lo, hi = c["waiting_ci"]
        assert lo <= c["waiting_mean"] <= hi
        assert len(c["waiting_per_seed"]) == 2
    assert "mine" in capsys.readouterr().out


def test_reproduce_other_grid_and_config(tmp_path):
    cfg = tmp_path / "r.toml"
    cfg.write_text("[reproduce]\nquick = true\nseeds = 2\nexamples = [100, 200]\neval-steps = 40\n")
    out = tmp_path / "out"
    assert main(["reproduce", "--config", str(cfg), "--grid", "1x2", "--out", str(out),
                 "--no-progress"]) == 0  # fmt: skip
    results = json.loads((out / "results.json").read_text())
    assert results["config"]["grid"] == "1x2"
    assert results["fig3"]["examples"] == [100, 200]
    assert results["fig3"]["agents"] == ["S1", "S2"]
    assert results["fig4"]["seconds"] == 40 and results["fig4"]["n_seeds"] == 2
    assert results["fig4"]["steps"] == 40 // results["simulator"]["step_seconds"]


def test_irl_on_a_user_log_with_other_sizes(tmp_path, capsys):
    # a hand-written CSV of a 3-state, 2-action agent
    rng = np.random.default_rng(0)
    lines = ["episode,step,agent,state,action,next_state,source"]
    s = 0
    for t in range(300):
        a = int(rng.integers(2)) if t % 3 == 0 else s % 2
        s2 = (s + 1 + a) % 3
        lines.append(f"0,{t},robot,{s},{a},{s2},{'exploration' if t % 3 == 0 else 'expert'}")
        s = s2
    log = tmp_path / "log.csv"
    log.write_text("\n".join(lines) + "\n")
    out = tmp_path / "r.npz"
    assert main(["irl", "--demos", str(log), "--n-states", "3", "--n-actions", "2",
                 "--out", str(out)]) == 0  # fmt: skip
    rewards = load_rewards(out)
    assert rewards.agents == ("robot",) and np.stack(rewards.theta).shape == (1, 3)
    assert main(["irl", "--demos", str(log), "--n-states", "2", "--out", str(out)]) == 2
    assert "column 'state': 2 is out of range" in capsys.readouterr().err


@pytest.mark.sumo
def test_evaluate_on_sumo(tmp_path, capsys):
    pytest.importorskip("libsumo")
    pytest.importorskip("sumolib")
    out = tmp_path / "sumo.json"
    assert main(["evaluate", "--backend", "sumo", "--scenario", "grid2x2", "--controllers",
                 "expert,max-pressure", "--seeds", "2", "--steps", "120",
                 "--out", str(out)]) == 0  # fmt: skip
    result = json.loads(out.read_text())
    assert result["simulator"]["name"] == "sumo" and result["n_seeds"] == 2
    for c in result["controllers"].values():
        lo, hi = c["delay_ci"]
        assert lo <= c["delay_mean"] <= hi and len(c["delay_per_seed"]) == 2
    assert main(["evaluate", "--backend", "sumo", "--controllers", "learner=x.npz"]) == 2
    # --backend is the old name of --simulator
    assert main(["evaluate", "--simulator", "sumo", "--grid", "2x2"]) == 2


@pytest.mark.ray
def test_irl_on_ray_equals_serial(workdir, tmp_path):
    pytest.importorskip("ray")
    demos = str(workdir / "demos.parquet")
    serial, ray_out = tmp_path / "serial.npz", tmp_path / "ray.npz"
    assert main(["irl", "--demos", demos, "--out", str(serial)]) == 0
    assert main(["irl", "--demos", demos, "--executor", "ray", "--out", str(ray_out)]) == 0
    np.testing.assert_array_equal(load_rewards(ray_out).theta, load_rewards(serial).theta)
    import ray

    assert not ray.is_initialized()  # the command shut down the Ray it started
