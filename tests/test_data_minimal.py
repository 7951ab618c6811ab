"""The minimal demonstration table (a log recorded outside mairl): agent, state, action,
next_state; episode, step, source and blocked optional, with clear errors."""

from __future__ import annotations

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from mairl.data import read_demonstrations
from mairl.errors import ValidationError


def _csv(tmp_path, text, name="log.csv"):
    path = tmp_path / name
    path.write_text(text)
    return path


def test_the_minimal_form_takes_episode_0_expert_rows_and_steps_in_row_order(tmp_path):
    path = _csv(tmp_path, "agent,state,action,next_state\nS1,0,1,3\nS2,5,0,5\nS1,3,2,4\n"
                          "S2,5,3,7\nS1,4,0,0\n")  # fmt: skip
    demos = read_demonstrations(path)
    assert demos.agents == ("S1", "S2")
    assert demos.episode.tolist() == [0] * 5
    assert demos.is_expert.all() and not demos.blocked.any()
    s, a, s2 = demos.tuples("S1")
    assert s.tolist() == [0, 3, 4] and a.tolist() == [1, 2, 0] and s2.tolist() == [3, 4, 0]
    rows = demos.rows_of("S1")
    assert demos.step[rows].tolist() == [0, 1, 2]
    assert demos.step[demos.rows_of("S2")].tolist() == [0, 1]


def test_steps_restart_in_each_episode(tmp_path):
    path = _csv(tmp_path, "episode,agent,state,action,next_state\n1,A,0,0,1\n0,A,2,1,0\n"
                          "1,A,1,1,2\n0,A,0,0,0\n")  # fmt: skip
    demos = read_demonstrations(path, n_states=3, n_actions=2)
    got = sorted(
        zip(demos.episode.tolist(), demos.step.tolist(), demos.state.tolist(), strict=True)
    )
    assert got == [(0, 0, 2), (0, 1, 0), (1, 0, 0), (1, 1, 1)]


def test_the_minimal_form_learns_like_the_full_one(tmp_path):
    from mairl.irl.learned import learn_rewards

    rng = np.random.default_rng(0)
    s = rng.integers(0, 81, 400)
    a = rng.integers(0, 4, 400)
    s2 = rng.integers(0, 81, 400)
    minimal = _csv(
        tmp_path,
        "agent,state,action,next_state\n"
        + "".join(f"S1,{x},{y},{z}\n" for x, y, z in zip(s, a, s2, strict=True)),
    )
    full = _csv(
        tmp_path,
        "episode,step,agent,state,action,next_state,source\n"
        + "".join(
            f"0,{t},S1,{x},{y},{z},expert\n"
            for t, (x, y, z) in enumerate(zip(s, a, s2, strict=True))
        ),
        "full.csv",
    )
    one, two = (learn_rewards(read_demonstrations(p)) for p in (minimal, full))
    np.testing.assert_array_equal(one.theta[0], two.theta[0])


def test_parquet_in_the_minimal_form(tmp_path):
    table = pa.table({"agent": ["A0", "A0"], "state": [0, 8], "action": [1, 0],
                      "next_state": [8, 0]})  # fmt: skip
    pq.write_table(table, tmp_path / "log.parquet")
    demos = read_demonstrations(tmp_path / "log.parquet", n_states=9, n_actions=2)
    assert demos.step.tolist() == [0, 1] and demos.is_expert.all()


@pytest.mark.parametrize(
    ("text", "match"),
    [
        (
            "agent,state,action\nS1,0,1\n",
            r"missing column\(s\) \['next_state'\].*needs \['agent', 'state', 'action', "
            r"'next_state'\]; episode, step, source and blocked are optional",
        ),
        ("agent,state,action,next_state\nS1,0,1,3\nS1,x,1,3\n", r"line 3.*column 'state'"),
        (
            "agent,state,action,next_state\nS1,0,1,3\nS1,81,1,3\n",
            r"line 3\), column 'state': 81 is out of range \(must be in 0..80\)",
        ),
        ("agent,state,action,next_state\nS1,0,4,3\n", r"line 2\), column 'action': 4"),
        ("episode,agent,state,action,next_state\n-1,S1,0,1,3\n", r"line 2\), column 'episode': -1"),
        (
            "step,agent,state,action,next_state\n0,S1,0,1,3\n0,S1,1,1,3\n",
            r"line 3\): duplicate \(episode, agent, step\) = \(0, S1, 0\)",
        ),
        ("agent,state,action,next_state,source\nS1,0,1,3,teacher\n", r"'teacher' is not one of"),
        ("agent,state,action,next_state\n", r"no rows"),
    ],
)
def test_bad_forms_name_the_problem(tmp_path, text, match):
    with pytest.raises(ValidationError, match=match):
        read_demonstrations(_csv(tmp_path, text))
