"""benchmarks/resco.py: the learner rows' seeds, settings and tasks, the paired differences
and RESCO's RL figures in the summary, and one learner task end to end on SUMO."""

from __future__ import annotations

import importlib.util
import math
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

SCRIPT = Path(__file__).resolve().parents[2] / "benchmarks" / "resco.py"


_LOADED: list = []


def _load():
    """The script as a module (loaded once: it is not a package module)."""
    if not _LOADED:
        spec = importlib.util.spec_from_file_location("resco_benchmark", SCRIPT)
        module = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(module)
        _LOADED.append(module)
    return _LOADED[0]


@pytest.fixture
def resco():
    return _load()


@given(
    seeds=st.lists(st.integers(1, 999), min_size=1, max_size=8, unique=True),
    demo_runs=st.integers(1, 500),
    train_runs=st.integers(0, 500),
)
def test_learner_seeds_never_meet_an_evaluation_seed_or_each_other(seeds, demo_runs, train_runs):
    bench = _load()
    used: list[int] = []
    for seed in seeds:
        demo, train = bench.learner_seeds(seed, demo_runs=demo_runs, train_runs=train_runs)
        assert len(demo) == demo_runs and len(train) == train_runs
        used += demo + train
    # evaluation seeds are below SEED_STRIDE; every run seed of every task is distinct
    assert len(set(used)) == len(used)
    assert not set(used) & set(range(bench.SEED_STRIDE))


def test_learner_seeds_refuse_what_would_overlap(resco):
    with pytest.raises(ValueError, match="demo_runs"):
        resco.learner_seeds(1, demo_runs=resco.SEED_STRIDE // 2 + 1, train_runs=0)
    for seed in (0, resco.SEED_STRIDE):  # seed 0's demonstrations would be evaluation seeds
        with pytest.raises(ValueError, match="seed"):
            resco.learner_seeds(seed, demo_runs=2, train_runs=0)


def test_learner_config_is_the_reproductions_sumo_preset(resco):
    from mairl.experiments.reproduce import ReproduceConfig

    for quick in (False, True):
        got = resco.learner_config("cologne8", backend="libsumo", quick=quick, seconds=None)
        want = ReproduceConfig.preset(quick=quick, simulator="sumo", scenario="cologne8")
        # the benchmark changes only its budget, its executor and the SUMO backend
        changed = {"seeds", "demo_episodes", "executor", "env_options"}
        for name, value in want.to_json().items():
            if name not in changed:
                assert got.to_json()[name] == value, name
        assert got.demo_episodes == resco.LEARNER_DEMO_RUNS
        assert got.env_options == {"backend": "libsumo"}


def test_learner_tasks_come_first_one_per_network_and_seed(resco):
    tasks = resco.make_tasks(["cologne8", "grid4x4"], ["max-pressure", "learner", "learner-greedy"],
                             [1, 2], horizon=None, backend="libsumo", quick=False)  # fmt: skip
    learner = [t for t in tasks if len(t) == 6]
    assert tasks[: len(learner)] == learner
    assert [(t[0], t[1], t[2]) for t in learner] == [
        (n, ("learner", "learner-greedy"), s) for n in ("cologne8", "grid4x4") for s in (1, 2)
    ]
    assert [(t[0], t[1], t[2]) for t in tasks[len(learner) :]] == [
        (n, "max-pressure", s) for n in ("cologne8", "grid4x4") for s in (1, 2)
    ]
    only = resco.make_tasks(["cologne8"], ["fixed-time"], [1], horizon=600, backend="traci",
                            quick=True)  # fmt: skip
    assert only == [("cologne8", "fixed-time", 1, 600, "traci")]


def _run(network, controller, seed, delay):
    return {"network": network, "controller": controller, "seed": seed, "resco_delay": delay,
            "delay": delay + 1.0, "throughput": 10.0, "undeparted": 0.0, "seconds": 1.0,
            "cpu_seconds": 0.5}  # fmt: skip


def test_summary_pairs_the_learner_with_the_baselines_by_seed(resco):
    learner = {1: 30.0, 2: 50.0, 3: 40.0}
    fixed = {1: 45.0, 2: 52.0, 3: 41.0}
    pressure = {1: 20.0, 2: 90.0}  # not run on seed 3: no paired difference
    runs = [_run("cologne8", "learner", s, d) for s, d in learner.items()]
    runs += [_run("cologne8", "fixed-time", s, d) for s, d in reversed(fixed.items())]
    runs += [_run("cologne8", "max-pressure", s, d) for s, d in pressure.items()]
    table = resco.summarise(runs)
    cell = table["cologne8"]["learner"]
    diff = cell["paired"]["fixed-time"]
    assert diff["n"] == 3
    assert math.isclose(diff["difference"][0], np.mean([-15.0, -2.0, -1.0]))
    assert diff["difference"][1] <= diff["difference"][0] <= diff["difference"][2]
    assert "max-pressure" not in cell["paired"]
    assert cell["resco_best_rl"] == {"name": "IPPO", "delay": resco.RESCO_RL_FIGURES["cologne8"][1]}
    assert "resco_best_rl" not in table["cologne8"]["fixed-time"]
    text = resco.format_learner_table(table)
    assert "| cologne8 | learner | 40.0 | -6.0 [" in text
    assert f"{resco.RESCO_RL_FIGURES['cologne8'][1]:.1f} (IPPO)" in text
    assert resco.format_learner_table(resco.summarise(runs[3:])) == ""


def test_every_network_has_a_resco_rl_figure(resco):
    assert set(resco.RESCO_RL_FIGURES) == set(resco.NETWORKS)
    for name, delay in resco.RESCO_RL_FIGURES.values():
        assert name in {"IDQN", "IPPO", "MPLight", "FMA2C"} and delay > 0


@pytest.mark.sumo
def test_one_learner_task_runs_the_pipeline_on_a_resco_network(resco):
    pytest.importorskip("libsumo")
    out = resco.run_learners(("cologne8", ("learner", "learner-greedy"), 3, 600, "libsumo", True))
    prep = out["prep"]
    assert prep["demo_seeds"] == [3000, 3001] and prep["train_seeds"] == []
    assert prep["decisions_per_agent"] == 2 * 600 // 10  # 2 quick runs at 10-s decisions
    assert [r["controller"] for r in out["runs"]] == ["learner", "learner-greedy"]
    for run in out["runs"]:
        assert run["seed"] == 3 and run["network"] == "cologne8"
        assert np.isfinite(run["resco_delay"]) and run["resco_delay"] > 0
        assert run["throughput"] > 0
