"""The demonstration table: round trips, CSV import, rejection of bad files, atomic writes."""

from __future__ import annotations

import json

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mairl.data.atomic as atomic
from mairl.data import (
    Demonstrations,
    concat,
    from_arrays,
    from_columns,
    read_demonstrations,
    validate_table,
    write_demonstrations,
    write_json,
)
from mairl.errors import ValidationError

HEADER = "episode,step,agent,state,action,next_state,source,count_1,count_2,count_3,count_4\n"


def _sample(n_steps: int = 5, agents=("S1", "S2"), seed: int = 0) -> Demonstrations:
    rng = np.random.default_rng(seed)
    rows = [(e, t, a) for e in range(2) for t in range(n_steps) for a in agents]
    n = len(rows)
    return from_columns(
        episode=[r[0] for r in rows],
        step=[r[1] for r in rows],
        agent=[r[2] for r in rows],
        state=rng.integers(0, 81, n),
        action=rng.integers(0, 4, n),
        next_state=rng.integers(0, 81, n),
        source=rng.choice(["expert", "exploration"], n),
        counts=rng.integers(0, 30, (n, 4)),
    )


def _assert_same(a: Demonstrations, b: Demonstrations) -> None:
    for name in ("episode", "step", "state", "action", "next_state", "counts"):
        np.testing.assert_array_equal(getattr(a, name), getattr(b, name), err_msg=name)
    assert list(a.agent) == list(b.agent)
    assert list(a.source) == list(b.source)
    assert (a.n_states, a.n_actions) == (b.n_states, b.n_actions)


@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_round_trip(tmp_path, suffix):
    demos = _sample()
    path = write_demonstrations(tmp_path / f"d{suffix}", demos)
    back = read_demonstrations(path)
    _assert_same(demos, back)


def test_metadata_sizes_survive_parquet(tmp_path):
    demos = from_columns(
        episode=[0, 0], step=[0, 1], agent=["a", "a"], state=[6, 0], action=[1, 0],
        next_state=[0, 6], source=["expert", "expert"], n_states=7, n_actions=2,
    )  # fmt: skip
    back = read_demonstrations(write_demonstrations(tmp_path / "d.parquet", demos))
    assert (back.n_states, back.n_actions) == (7, 2)
    assert back.counts.shape == (2, 0)
    with pytest.raises(ValidationError, match=r"row 0, column 'state': 6 is out of range"):
        read_demonstrations(tmp_path / "d.parquet", n_states=5)


@settings(max_examples=25, deadline=None)
@given(
    rows=st.lists(
        st.tuples(st.integers(0, 80), st.integers(0, 3), st.integers(0, 80), st.booleans()),
        min_size=1,
        max_size=30,
    )
)
def test_round_trip_property(tmp_path_factory, rows):
    demos = from_columns(
        episode=[0] * len(rows), step=range(len(rows)), agent=["S1"] * len(rows),
        state=[r[0] for r in rows], action=[r[1] for r in rows], next_state=[r[2] for r in rows],
        source=["expert" if r[3] else "exploration" for r in rows],
    )  # fmt: skip
    path = tmp_path_factory.mktemp("p") / "d.parquet"
    _assert_same(demos, read_demonstrations(write_demonstrations(path, demos)))


def test_csv_import_hand_written(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text(
        HEADER
        + "0,0,S1,80,3,0,expert,1,2,3,4\n"
        + "0,0,S2,0,0,1,exploration,0,0,0,0\n"
        + "0,1,S1,0,1,5,expert,9,9,9,9\n"
    )
    demos = read_demonstrations(path)
    assert len(demos) == 3
    assert demos.agents == ("S1", "S2")
    s, a, ns = demos.tuples("S1", source="expert")
    np.testing.assert_array_equal(s, [80, 0])
    np.testing.assert_array_equal(a, [3, 1])
    np.testing.assert_array_equal(ns, [0, 5])
    np.testing.assert_array_equal(demos.counts[0], [1, 2, 3, 4])


def test_csv_without_counts_and_numeric_agents(tmp_path):
    path = tmp_path / "log.csv"
    path.write_text(
        "episode,step,agent,state,action,next_state,source,extra\n0,0,7,1,2,3,expert,x\n"
    )
    demos = read_demonstrations(path)
    assert demos.agents == ("7",)
    assert demos.counts.shape == (1, 0)


@pytest.mark.parametrize(
    ("body", "pattern"),
    [
        ("0,0,S1,1,1,1,expert,0,0,0,0\n0,1,S1,81,1,1,expert,0,0,0,0\n",
         r"row 1 \(file line 3\), column 'state': 81 is out of range"),
        ("0,0,S1,1,1,1,expert,0,0,0,0\n0,1,S1,1,1,-1,expert,0,0,0,0\n",
         r"row 1 \(file line 3\), column 'next_state': -1 is out of range"),
        ("0,0,S1,1,4,1,expert,0,0,0,0\n", r"row 0 \(file line 2\), column 'action': 4"),
        ("0,0,S1,1,1,1,expert,0,0,0,0\n0,1,S1,abc,1,1,expert,0,0,0,0\n",
         r"row 1 \(file line 3\), column 'state': 'abc' is not an integer"),
        ("0,0,S1,1.5,1,1,expert,0,0,0,0\n", r"row 0 \(file line 2\), column 'state': 1.5"),
        ("0,0,S1,1,1,1,teacher,0,0,0,0\n", r"row 0 \(file line 2\), column 'source': 'teacher'"),
        ("0,0,S1,1,1,1,expert,0,-3,0,0\n", r"row 0 \(file line 2\), column 'count_2': -3"),
        ("0,0,S1,1,1,1,expert,0,0,0,0\n0,,S1,1,1,1,expert,0,0,0,0\n",
         r"row 1 \(file line 3\), column 'step': missing value"),
        ("0,0,S1,1,1,1,expert,0,0,0,0\n0,0,S1,2,1,1,expert,0,0,0,0\n",
         r"row 1 \(file line 3\): duplicate \(episode, agent, step\) = \(0, S1, 0\)"),
    ],
)  # fmt: skip
def test_csv_rejects_bad_rows(tmp_path, body, pattern):
    path = tmp_path / "bad.csv"
    path.write_text(HEADER + body)
    with pytest.raises(ValidationError, match=pattern):
        read_demonstrations(path)


def test_rejects_missing_columns(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("episode,step,agent,state,next_state\n0,0,S1,1,1\n")
    with pytest.raises(ValidationError, match=r"missing column\(s\) \['action'\]; found"):
        read_demonstrations(path)


def test_rejects_count_gap(tmp_path):
    path = tmp_path / "bad.csv"
    path.write_text("episode,step,agent,state,action,next_state,source,count_1,count_3\n"
                    "0,0,S1,1,1,1,expert,0,0\n")  # fmt: skip
    with pytest.raises(ValidationError, match=r"count_1\.\.count_K without gaps"):
        read_demonstrations(path)


@pytest.mark.parametrize("content", ["", HEADER])
def test_rejects_empty_files(tmp_path, content):
    path = tmp_path / "empty.csv"
    path.write_text(content)
    with pytest.raises(ValidationError, match=r"empty|no rows"):
        read_demonstrations(path)


def test_rejects_empty_and_wrongly_typed_parquet(tmp_path):
    empty = _sample().to_table().slice(0, 0)
    pq.write_table(empty, tmp_path / "empty.parquet")
    with pytest.raises(ValidationError, match="no rows"):
        read_demonstrations(tmp_path / "empty.parquet")
    table = _sample().to_table()
    table = table.set_column(
        table.column_names.index("action"), "action", pa.array([True] * table.num_rows)
    )
    pq.write_table(table, tmp_path / "bool.parquet")
    with pytest.raises(ValidationError, match="column 'action' has type bool"):
        read_demonstrations(tmp_path / "bool.parquet")
    (tmp_path / "junk.parquet").write_bytes(b"not parquet at all")
    with pytest.raises(ValidationError, match="not a readable Parquet file"):
        read_demonstrations(tmp_path / "junk.parquet")


def test_float_parquet_column_names_row(tmp_path):
    table = _sample().to_table()
    vals = np.arange(table.num_rows, dtype=np.float64) % 4
    vals[3] = np.nan
    table = table.set_column(table.column_names.index("action"), "action", pa.array(vals))
    pq.write_table(table, tmp_path / "f.parquet")
    with pytest.raises(ValidationError, match=r"row 3, column 'action': nan is not an integer"):
        read_demonstrations(tmp_path / "f.parquet")


def test_missing_file():
    with pytest.raises(FileNotFoundError):
        read_demonstrations("/nonexistent/d.parquet")


def test_select_first_and_concat():
    demos = _sample(n_steps=6)
    expert = demos.select(source="expert")
    assert set(expert.source) <= {"expert"}
    head = demos.first(2, source="expert")
    for name in head.agents:
        part = head.select(agent=name)
        assert len(part) == min(2, len(demos.select(agent=name, source="expert")))
        full = demos.select(agent=name, source="expert")
        order = np.lexsort((full.step, full.episode))
        np.testing.assert_array_equal(part.step, full.step[order][: len(part)])
    anyone = demos.first(3)
    assert all(len(anyone.select(agent=name)) == 3 for name in demos.agents)
    with pytest.raises(ValidationError, match="source must be one of"):
        demos.first(3, source="teacher")
    a = demos.select(agent="S1")
    b = demos.select(agent="S2")
    merged = concat([a, b])
    assert len(merged) == len(demos)
    with pytest.raises(ValidationError, match="duplicate"):
        concat([a, a])
    with pytest.raises(ValidationError, match="source must be one of"):
        demos.select(source="teacher")


def test_natural_agent_order():
    demos = from_columns(
        episode=[0] * 3, step=[0] * 3, agent=["S10", "S2", "S1"], state=[0] * 3,
        action=[0] * 3, next_state=[0] * 3, source=["expert"] * 3,
    )  # fmt: skip
    assert demos.agents == ("S1", "S2", "S10")


@pytest.mark.parametrize("suffix", [".parquet", ".csv"])
def test_interrupted_write_leaves_old_file(tmp_path, monkeypatch, suffix):
    path = tmp_path / f"d{suffix}"
    write_demonstrations(path, _sample(n_steps=2))
    before = path.read_bytes()

    import pyarrow.csv as pacsv

    def broken(table, where, *args, **kwargs):
        with open(where, "wb") as fh:
            fh.write(b"half")
        raise KeyboardInterrupt

    monkeypatch.setattr(pq, "write_table", broken)
    monkeypatch.setattr(pacsv, "write_csv", broken)
    with pytest.raises(KeyboardInterrupt):
        write_demonstrations(path, _sample(n_steps=4))
    assert path.read_bytes() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == [path.name]


def test_interrupted_json_write_leaves_nothing(tmp_path, monkeypatch):
    def broken(path, data):
        raise OSError("disk full")

    monkeypatch.setattr(atomic.Path, "write_bytes", broken)
    with pytest.raises(OSError, match="disk full"):
        write_json(tmp_path / "r.json", {"a": 1})
    assert list(tmp_path.iterdir()) == []


def test_write_json_handles_numpy_and_refuses_nan(tmp_path):
    path = write_json(tmp_path / "r.json", {"a": np.int64(3), "b": np.arange(2.0)})
    assert json.loads(path.read_text()) == {"a": 3, "b": [0.0, 1.0]}
    with pytest.raises(ValueError):
        write_json(tmp_path / "n.json", {"a": float("nan")})
    assert not (tmp_path / "n.json").exists()


def test_integer_codes_and_compact_dtypes_round_trip(tmp_path):
    demos = _sample(n_steps=300, agents=("S10", "S2", "S1"))
    assert demos.agent_names == ("S1", "S2", "S10")  # codes follow natural order
    assert demos.agent_index.dtype == np.uint8 and demos.state.dtype == np.uint8
    assert demos.step.dtype == np.int16 and demos.counts.dtype == np.uint8
    np.testing.assert_array_equal(demos.agent, np.array(demos.agent_names)[demos.agent_index])
    np.testing.assert_array_equal(demos.is_expert, demos.source == "expert")
    for suffix in (".parquet", ".csv"):
        path = write_demonstrations(tmp_path / f"d{suffix}", demos)
        back = read_demonstrations(path)
        _assert_same(demos, back)
        assert back.agent_names == demos.agent_names
        np.testing.assert_array_equal(back.agent_index, demos.agent_index)
    # the file keeps the documented int64 / string columns
    schema = pq.read_schema(tmp_path / "d.parquet")
    assert schema.field("state").type == pa.int64() and schema.field("agent").type == pa.string()


def test_reads_a_plain_string_table_and_strips_names():
    table = pa.table({
        "episode": [0, 0, 0], "step": [0, 0, 1], "agent": [" S1", "S1 ", "S2"],
        "state": [1, 2, 3], "action": [0, 1, 2], "next_state": [3, 2, 1],
        "source": ["expert", "exploration ", "expert"],
    })  # fmt: skip
    with pytest.raises(ValidationError, match=r"row 1: duplicate \(episode, agent, step\)"):
        validate_table(table)
    table = table.set_column(1, "step", pa.array([0, 1, 1]))
    demos = validate_table(table)
    assert demos.agents == ("S1", "S2")
    np.testing.assert_array_equal(demos.agent_index, [0, 0, 1])
    np.testing.assert_array_equal(demos.source_index, [0, 1, 0])


def test_from_arrays_equals_from_columns():
    demos = _sample(n_steps=4, agents=("S1", "S3", "S2"))
    names = ("S3", "S1", "S2")  # any code table: re-coded into natural order
    codes = np.array([names.index(a) for a in demos.agent])
    fast = from_arrays(
        episode=demos.episode, step=demos.step, agent_index=codes, agent_names=names,
        state=demos.state, action=demos.action, next_state=demos.next_state,
        expert=demos.is_expert, counts=demos.counts,
    )  # fmt: skip
    _assert_same(fast, demos)
    with pytest.raises(ValidationError, match="column 'state'"):
        from_arrays(episode=[0], step=[0], agent_index=[0], agent_names=["a"], state=[81],
                    action=[0], next_state=[0], expert=[True])  # fmt: skip


def test_concat_merges_agent_code_tables():
    a = _sample(n_steps=3, agents=("S1", "S3"))
    b = _sample(n_steps=3, agents=("S2",))
    merged = concat([a, b])
    assert merged.agent_names == ("S1", "S2", "S3")
    assert list(merged.agent) == list(a.agent) + list(b.agent)


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 10_000), n=st.integers(0, 8))
def test_first_does_not_depend_on_row_order(seed, n):
    demos = _sample(n_steps=5, agents=("S1", "S2", "S3"), seed=seed)
    shuffled = demos._take(np.random.default_rng(seed).permutation(len(demos)))
    for source in (None, "expert"):
        want, got = demos.first(n, source=source), shuffled.first(n, source=source)
        key = lambda d: sorted(zip(d.episode, d.step, d.agent, d.state, strict=True))  # noqa: E731
        assert key(got) == key(want)
        for name in demos.agents:
            part = want.select(agent=name)
            full = demos.select(agent=name) if source is None else demos.select(
                agent=name, source=source)  # fmt: skip
            assert len(part) == min(n, len(full))


# ---- agents of different sizes (SUMO lights with K phases) and the blocked flag ----


def _ragged():
    from mairl.data import from_arrays

    return from_arrays(
        episode=np.zeros(4, np.int64), step=np.array([0, 0, 1, 1]),
        agent_index=np.array([0, 1, 0, 1]), agent_names=["A0", "B1"],
        state=np.array([8, 26, 3, 0]), action=np.array([1, 2, 0, 1]),
        next_state=np.array([3, 0, 2, 5]), expert=np.array([True, True, False, True]),
        blocked=np.array([False, True, False, False]),
        n_states={"A0": 9, "B1": 27}, n_actions={"A0": 2, "B1": 3},
    )  # fmt: skip


def test_ragged_sizes_are_kept_per_agent_and_round_trip(tmp_path):
    from mairl.data import read_demonstrations, write_demonstrations

    demos = _ragged()
    assert not demos.uniform
    assert demos.sizes() == {"A0": (9, 2), "B1": (27, 3)}
    with pytest.raises(ValidationError, match="differ in their number of states"):
        _ = demos.n_states
    path = write_demonstrations(tmp_path / "d.parquet", demos)
    back = read_demonstrations(path)
    assert back.sizes() == demos.sizes()
    np.testing.assert_array_equal(back.blocked, [False, True, False, False])
    np.testing.assert_array_equal(back.state, demos.state)
    # a CSV carries no metadata: the sizes are given
    csv = write_demonstrations(tmp_path / "d.csv", demos)
    again = read_demonstrations(csv, n_states={"A0": 9, "B1": 27}, n_actions={"A0": 2, "B1": 3})
    np.testing.assert_array_equal(again.blocked, demos.blocked)


def test_ragged_ranges_are_checked_against_the_rows_agent():
    from mairl.data import from_arrays

    with pytest.raises(ValidationError, match=r"column 'state': 9 is out of range \(must be in "
                       r"0\.\.8 for agent 'A0'\)"):  # fmt: skip
        from_arrays(
            episode=np.zeros(2, np.int64), step=np.array([0, 0]), agent_index=np.array([0, 1]),
            agent_names=["A0", "B1"], state=np.array([9, 9]), action=np.array([0, 0]),
            next_state=np.array([0, 0]), expert=np.array([True, True]),
            n_states={"A0": 9, "B1": 27}, n_actions=2,
        )  # fmt: skip
    zero = np.zeros(1, np.int64)
    with pytest.raises(ValidationError, match="n_states lacks agents"):
        from_arrays(
            episode=zero, step=zero, agent_index=zero, agent_names=["A0"], state=zero,
            action=zero, next_state=zero, expert=np.ones(1, bool), n_states={"B": 3},
        )  # fmt: skip


def test_concat_checks_sizes_per_agent():
    from mairl.data import concat

    demos = _ragged()
    both = concat([demos, demos.select(agent="A0")._take(np.arange(0))])
    assert both.sizes() == demos.sizes()


def test_blocked_column_accepts_flags_in_a_csv(tmp_path):
    from mairl.data import read_demonstrations

    path = tmp_path / "d.csv"
    path.write_text(
        "episode,step,agent,state,action,next_state,source,blocked\n"
        "0,0,S1,0,1,2,expert,true\n0,1,S1,2,0,3,exploration,0\n"
    )
    assert read_demonstrations(path).blocked.tolist() == [True, False]
    path.write_text(
        "episode,step,agent,state,action,next_state,source,blocked\n0,0,S1,0,1,2,expert,maybe\n"
    )
    with pytest.raises(ValidationError, match=r"file line 2\), column 'blocked': 'maybe'"):
        read_demonstrations(path)


def test_a_huge_float_state_is_named_not_overflowed(tmp_path):
    from mairl.data import read_demonstrations

    path = tmp_path / "d.csv"
    path.write_text("episode,step,agent,state,action,next_state,source\n0,0,S1,1e30,1,2,expert\n")
    with pytest.raises(ValidationError, match=r"column 'state': 1e\+30 is not an integer"):
        read_demonstrations(path)
