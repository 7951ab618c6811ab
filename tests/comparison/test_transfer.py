"""The transfer task and the target summaries of the IRL benchmark."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mairl.comparison.mdps import grid_transitions
from mairl.comparison.targets import cell_wins
from mairl.comparison.transfer import (
    run_transfer,
    summarise_transfer,
    task_demo_data,
    transfer_task,
)
from mairl.evaluation.metrics import gain_gap
from mairl.mdp import policy_iteration


@pytest.mark.parametrize("seed", range(4))
def test_transfer_task_is_what_it_says(seed: int) -> None:
    task = transfer_task(seed)
    again = transfer_task(seed)
    np.testing.assert_array_equal(task.tuples.states, again.tuples.states)
    assert 5 <= task.size <= 8 and 1500 <= len(task.tuples) <= 5000
    assert 0.1 <= task.wind_train <= 0.4 and 0.1 <= task.wind_test <= 0.4
    assert not np.array_equal(task.relabel, np.arange(4))
    test = np.asarray(grid_transitions(task.size, wind=task.wind_test, sparse=False))
    for a in range(4):
        np.testing.assert_array_equal(task.P_test[a], test[task.relabel[a]])
    best = policy_iteration(task.P_train, task.reward)
    assert gain_gap(task.P_train, task.reward, task.expert) == pytest.approx(0.0, abs=1e-9)
    assert best.gain > 0  # a goal worth reaching
    # about 20 % of the actions are random (a quarter of those agree with the expert)
    agree = np.mean(task.expert[task.tuples.states] == task.tuples.actions)
    assert 0.75 < agree < 0.9


def test_the_true_reward_transfers_and_the_copied_policy_does_not() -> None:
    runs = 6
    tasks = {len(t.tuples): t for t in map(transfer_task, range(runs))}
    assert len(tasks) == runs  # the tuple counts tell the runs apart

    def learn(method, data):
        task = tasks[len(data.expert)]
        if method == "true":
            return task.reward, None, 0.0
        return None, task.expert, 0.0  # the training policy, copied

    rows = run_transfer(("true", "copy"), runs, learn)
    true = [r for r in rows if r["method"] == "true"]
    copy = [r for r in rows if r["method"] == "copy"]
    # planned at gamma 0.999, the true reward's policy is optimal up to ~1e-5
    assert all(r["gap"] == pytest.approx(0.0, abs=1e-4) and r["success"] for r in true)
    assert sum(not r["success"] for r in copy) >= runs // 2
    summary = {e["method"]: e for e in summarise_transfer(rows)}
    assert summary["true"]["successes"] == runs and summary["true"]["success_rate"] == 1.0


def test_task_demo_data_treats_every_tuple_as_a_demonstration() -> None:
    task = transfer_task(1)
    data = task_demo_data(task)
    assert len(data.expert) == len(task.tuples) and len(data.explore) == 0
    visited = data.policy >= 0
    assert visited.mean() > 0.8


def test_cell_wins_counts_cells_within_the_tolerance() -> None:
    summary = [
        {"mdp": "m", "n_demos": 10, "method": "ours", "gain_gap": 0.015},
        {"mdp": "m", "n_demos": 10, "method": "maxent", "gain_gap": 0.01},
        {"mdp": "m", "n_demos": 20, "method": "ours", "gain_gap": 0.5},
        {"mdp": "m", "n_demos": 20, "method": "maxent", "gain_gap": 0.0},
        {"mdp": "m", "n_demos": 30, "method": "ours", "gain_gap": math.nan},
        {"mdp": "m", "n_demos": 30, "method": "maxent", "gain_gap": 0.0},
    ]
    w = cell_wins(summary, "ours", "maxent")
    assert (w["wins"], w["cells"]) == (1, 3)
    assert [loss[:2] for loss in w["losses"]] == [["m", 20], ["m", 30]]
