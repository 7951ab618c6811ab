"""``mairl reproduce`` end to end, the results schema, figures and interrupted runs."""

from __future__ import annotations

import json

import numpy as np
import pytest
from PIL import Image

import mairl.experiments.plots
from mairl.cli import main
from mairl.errors import SolverError
from mairl.experiments.reproduce import ReproduceConfig, check_results, run, write_outputs

FILES = ["results.json", "fig2_rewards.png", "fig3_match.png", "fig4_vehicles.png",
         "report.md", "report.html"]  # fmt: skip


def _check_png(path):
    with Image.open(path) as img:
        img.verify()
    with Image.open(path) as img:
        assert img.format == "PNG"
        assert img.size[0] >= 400 and img.size[1] >= 300
        pixels = np.asarray(img.convert("RGB"))
    packed = pixels.astype(np.int64) @ np.array([1 << 16, 1 << 8, 1])
    assert np.unique(packed).size > 20  # lines, text, bands: far from a blank image


@pytest.fixture(scope="module")
def quick_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("repro") / "out"
    assert main(["reproduce", "--quick", "--out", str(out)]) == 0
    return out


def test_quick_writes_everything(quick_run):
    names = {p.name for p in quick_run.iterdir()}
    assert set(FILES) <= names
    assert not [n for n in names if n.endswith(".tmp")]
    for name in FILES:
        if name.endswith(".png"):
            _check_png(quick_run / name)


def test_results_schema(quick_run):
    results = json.loads((quick_run / "results.json").read_text())
    check_results(results)
    assert results["schema"] == "mairl.reproduce/2"
    assert results["simulator"]["name"] == "builtin" and results["simulator"]["grid"] == "2x2"
    cfg = results["config"]
    assert cfg["quick"] is True
    fig3 = results["fig3"]
    assert fig3["examples"] == cfg["examples"] == sorted(fig3["examples"])
    assert len(fig3["match_mean"]) == len(fig3["examples"])
    assert np.asarray(fig3["match_per_seed"]).shape == (cfg["seeds"], len(fig3["examples"]))
    for m, lo, hi in zip(fig3["match_mean"], fig3["match_low"], fig3["match_high"],
                         strict=True):  # fmt: skip
        assert 0.0 <= m <= 1.0 and lo <= m <= hi
    np.testing.assert_allclose(np.mean(fig3["match_per_seed"], axis=0), fig3["match_mean"])
    fig4 = results["fig4"]
    assert list(fig4["controllers"]) == [
        "expert", "expert-1s", "learner", "learner-greedy", "learner-paper", "learner-maxent",
        "fixed-time", "max-pressure", "true-reward",
    ]  # fmt: skip
    assert fig4["controllers"]["learner-maxent"]["label"] == (
        "learner on average-reward MaxEnt rewards"
    )
    maxent = results["comparisons"]["learner_vs_maxent_learner"]
    mw = np.asarray(fig4["controllers"]["learner-maxent"]["waiting_per_seed"])
    lw = np.asarray(fig4["controllers"]["learner"]["waiting_per_seed"])
    assert np.isclose(maxent["difference"], np.mean(lw - mw))
    assert any("the learner on average-reward MaxEnt rewards" in f for f in results["findings"])
    assert cfg["program"] == "recommended" and cfg["decision_interval"] == 5
    assert results["simulator"]["step_seconds"] == 5
    for c in fig4["controllers"].values():
        lo, hi = c["waiting_ci"]
        assert lo <= c["waiting_mean"] <= hi
        assert len(c["waiting_per_seed"]) == cfg["seeds"]
        assert np.isclose(np.mean(c["waiting_per_seed"]), c["waiting_mean"])
        assert len(c["series_mean"]) == cfg["eval_seconds"] // cfg["window"] == len(fig4["time"])
    cmp = results["comparisons"]["learner_vs_expert"]
    lw = np.asarray(fig4["controllers"]["learner"]["waiting_per_seed"])
    ew = np.asarray(fig4["controllers"]["expert"]["waiting_per_seed"])
    assert np.isclose(cmp["difference"], np.mean(lw - ew))
    assert set(results["fig2"]["summary"]) == {"l1", "l2", "linf"}
    assert results["versions"]["numpy"] == np.__version__
    assert results["timing"]["total_seconds"] > 0


def test_report_is_generated_from_numbers(quick_run):
    results = json.loads((quick_run / "results.json").read_text())
    md = (quick_run / "report.md").read_text()
    html = (quick_run / "report.html").read_text()
    cmp = results["comparisons"]["learner_vs_expert"]
    assert f"{cmp['difference']:+.2f}" in md
    if cmp["high"] < 0:
        assert "the learner beats the expert" in md
    elif cmp["low"] > 0:
        assert "the learner does worse than the expert" in md
    else:
        assert "cannot be told apart" in md
    for finding in results["findings"]:
        assert finding in md
    # self-contained: every image is embedded, nothing is fetched
    assert html.count('src="data:image/png;base64,') == 3
    assert "http://" not in html and "https://" not in html


def _tiny() -> ReproduceConfig:
    return ReproduceConfig.preset(quick=True, seeds=2, examples=(60, 120), eval_seconds=40).replace(
        window=10, pretrain_seconds=20
    )


def test_interrupted_run_leaves_no_half_written_file(tmp_path, monkeypatch):
    results = run(_tiny())
    previous = tmp_path / "previous"
    write_outputs(dict(results), previous)
    before = {p.name: p.read_bytes() for p in previous.iterdir()}
    calls = {"n": 0}
    real = mairl.experiments.plots.plot_match

    def broken(section):
        calls["n"] += 1
        real(section)
        raise KeyboardInterrupt  # e.g. Ctrl-C while the figure is being written

    monkeypatch.setattr(mairl.experiments.plots, "plot_match", broken)
    monkeypatch.setitem(mairl.experiments.plots.FIGURES, "fig3_match.png", ("fig3", broken))
    out = tmp_path / "out"
    with pytest.raises(KeyboardInterrupt):
        write_outputs(results, out)
    assert calls["n"] == 1
    # the run was staged: nothing of it reached the (new) folder, which is removed again
    assert not out.exists()
    with pytest.raises(KeyboardInterrupt):  # a previous run stays whole when the next stops
        write_outputs(results, previous)
    assert {p.name: p.read_bytes() for p in previous.iterdir()} == before
    json.loads((previous / "results.json").read_text())
    _check_png(previous / "fig2_rewards.png")


def test_config_presets_and_validation():
    full = ReproduceConfig.preset()
    assert full.examples == (1000, 2000, 4000, 8000, 16000) and full.seeds == 5
    quick = ReproduceConfig.preset(quick=True, seeds=4)
    assert quick.seeds == 4 and quick.quick
    with pytest.raises(ValueError, match="window"):
        ReproduceConfig.preset(eval_seconds=10)
    with pytest.raises(ValueError, match="fig2_agent 'S2' is not an agent of builtin 1x1"):
        run(ReproduceConfig.preset(quick=True).replace(grid=(1, 1), fig2_agent="S2"))
    with pytest.raises(ValueError, match="examples go up to 700 decisions"):
        run(ReproduceConfig.preset(examples=(700,), demo_seconds=600))
    sumo = ReproduceConfig.preset(simulator="sumo", quick=True)
    assert (sumo.demo_episodes, sumo.train_episodes, sumo.examples) == (2, 0, None)
    assert sumo.learner_start == "plan"
    assert (sumo.reward_features, sumo.known_signs, sumo.safe_min_count) == ("table", False, 100)
    assert (sumo.safe_baseline, sumo.safe_test) == ("known", "baseline-bonferroni")
    old_sumo = ReproduceConfig.preset(simulator="sumo", quick=True, program="paper")
    assert (old_sumo.train_episodes, old_sumo.learner_start) == (1, "replay")
    assert full.make_simulator().step_seconds == 5 and full.learner_start == "plan"
    irl = full.irl_options(full.make_simulator())
    assert irl["margin_cap"] == 0.05 and irl["slack_penalty"] == 0.0
    assert irl["features"]["S1"].shape == (81, 2) and irl["structures"] is not None
    assert irl["known_signs"] and np.all(irl["features"]["S1"] <= 0)
    levels = full.replace(reward_features="phase-levels", known_signs=False)
    assert levels.irl_options(levels.make_simulator())["features"]["S1"].shape == (81, 12)
    # results written before named feature sets said True / False
    assert full.replace(reward_features=True, known_signs=False).reward_features == "phase-levels"
    with pytest.raises(ValueError, match="reward_features must be one of"):
        full.replace(reward_features="counts")
    with pytest.raises(ValueError, match="known_signs needs reward features"):
        full.replace(reward_features="table")
    paper = ReproduceConfig.preset(program="paper")
    assert paper.make_simulator().step_seconds == 1 and paper.learner_start == "replay"
    irl = paper.irl_options(paper.make_simulator())
    assert irl["features"] is None and irl["structures"] is None and not irl["known_signs"]
    assert irl["margin_cap"] == irl["slack_penalty"] == float("inf")
    # an interval given with the simulator's options wins over the preset's
    given = ReproduceConfig.preset(env_options={"decision_interval": 3})
    assert given.make_simulator().step_seconds == 3
    with pytest.raises(ValueError, match="program must be one of"):
        ReproduceConfig.preset(program="mine")
    assert full.safe_min_count is None  # the built-in learner may take any action
    for bad in (-1, 2.5, True):
        with pytest.raises(ValueError, match="safe_min_count must be None or an integer"):
            full.replace(safe_min_count=bad)
    with pytest.raises(ValueError, match="safe_baseline must be one of"):
        full.replace(safe_baseline="guessed")
    with pytest.raises(ValueError, match="safe_test must be one of"):
        full.replace(safe_test="planned-holm")


def test_one_second_run_in_coarse_steps_keeps_vehicles_and_time():
    """The expert deciding every second, reported in 5-s steps: the same mean waiting and
    the same vehicles out over the run (the coarse steps average and sum the seconds)."""
    from mairl.evaluation.rollout import run as run_sim
    from mairl.experiments.reproduce import _coarsen

    sim = ReproduceConfig.preset(program="paper").make_simulator()
    record = run_sim(sim, sim.expert(), seed=3, seconds=200)
    coarse = _coarsen(record, 5)
    assert coarse.waiting.shape == (40,) and coarse.agent_waiting.shape == (40, 4)
    assert np.isclose(coarse.waiting.mean(), record.waiting.mean())
    assert np.isclose(coarse.throughput.sum(), record.throughput.sum())
    assert np.isclose(coarse.in_network.mean(), record.in_network.mean())


def test_without_matplotlib_the_report_is_still_written(tmp_path, monkeypatch, capsys):
    results = run(_tiny())

    def missing(*args, **kwargs):
        raise ImportError("figures need matplotlib: pip install 'mairl[plot]'")

    monkeypatch.setattr(mairl.experiments.plots, "_figure", missing)
    written = write_outputs(results, tmp_path)
    assert "report.md" in written and "fig3_match.png" not in written
    assert "mairl[plot]" in capsys.readouterr().err
    assert "![Figure" not in (tmp_path / "report.md").read_text()


def test_failed_programs_without_a_second_solver_are_reported(monkeypatch):
    import mairl.irl

    real = mairl.irl.solve

    def failing(P, policy, **kwargs):
        # each agent's program fails on the worker (the serial executor runs it here)
        if kwargs.get("regularizer") != "l2":
            return real(P, policy, **kwargs)
        raise SolverError("Solve error")

    monkeypatch.setattr(mairl.irl, "solve", failing)
    results = run(_tiny())
    fig2 = results["fig2"]
    assert "l2" not in fig2["regularizers"] and "linf" in fig2["regularizers"]
    assert [f["regularizer"] for f in fig2["failed"]] == ["l2", "l2"]
    assert any("left out of Figure 2" in f for f in results["findings"])
    json.dumps({k: v for k, v in results.items() if not k.startswith("_")}, allow_nan=False)


def test_the_process_executor_gives_the_serial_results():
    # demonstrations, IRL, planning and pre-training run as pool tasks: the same numbers
    cfg = _tiny().replace(seeds=2)
    serial = run(cfg)
    pooled = run(cfg.replace(executor="process"))
    for key in ("fig2", "fig3", "fig4", "comparisons", "findings"):
        assert pooled[key] == serial[key], key
    np.testing.assert_array_equal(pooled["_rewards_seed0"].theta, serial["_rewards_seed0"].theta)


def test_learner_options_carry_the_lists_as_the_safe_baseline_only_when_asked():
    from mairl.experiments.demonstrate import Demonstrator
    from mairl.experiments.reproduce import learner_options

    cfg = ReproduceConfig.preset(quick=True).replace(safe_min_count=5, safe_baseline="known")
    sim = cfg.make_simulator()
    tables = Demonstrator.of("paper").policy_tables(sim)
    assert learner_options(cfg, sim, tables)["baseline"] is tables
    # a baseline controller has no tables: the demonstrated policy stays the baseline
    assert Demonstrator.of("fixed-time").policy_tables(sim) is None
    assert learner_options(cfg, sim, None)["baseline"] is None
    assert (
        learner_options(cfg.replace(safe_baseline="demonstrated"), sim, tables)["baseline"] is None
    )
    assert learner_options(cfg.replace(safe_min_count=None), sim, tables)["baseline"] is None
    assert learner_options(cfg, sim, tables)["safe_test"] == "planned"
