"""Hypothesis fuzzing of every reader: CSV, Parquet, ``.npz`` (rewards, learners), JSON (the
run manifest, the table metadata), TOML and the decision-list language.

The property is the same for each: a reader returns a valid result (its invariants hold, a
learner can act) or raises mairl's own error naming the problem, never anything else.
"""

from __future__ import annotations

import argparse
import io
import json
import shutil
import zipfile

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp

from mairl.errors import ValidationError

FUZZ = settings(max_examples=60, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.function_scoped_fixture])  # fmt: skip
JSON = st.recursive(
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner,
                                                                max_size=4),
    max_leaves=12,
)  # fmt: skip
ODD_CELLS = ["", "nan", "inf", "1e30", "9" * 400, "true", "expert", "S1", '"']
CELLS = (st.integers(-(2**70), 2**70).map(str) | st.floats().map(repr) | st.text(max_size=6)
         | st.sampled_from(ODD_CELLS))  # fmt: skip


def _demos_ok(d) -> None:
    """The invariants of a demonstration table that validated."""
    assert len(d) > 0
    for name in ("state", "next_state"):
        high = np.asarray(d.state_counts)[d.agent_index]
        col = getattr(d, name).astype(np.int64)
        assert np.all((col >= 0) & (col < high))
    assert np.all(d.action.astype(np.int64) < np.asarray(d.action_counts)[d.agent_index])
    assert np.all(d.episode.astype(np.int64) >= 0) and np.all(d.step.astype(np.int64) >= 0)


def _read_demos(path):
    from mairl.data import read_demonstrations

    try:
        _demos_ok(read_demonstrations(path))
    except ValidationError:
        pass


def _mutate_bytes(data: bytes, edits) -> bytes:
    out = bytearray(data)
    for kind, where, value in edits:
        at = int(where * (len(out) - 1)) if out else 0
        if kind == "flip" and out:
            out[at] ^= value or 1
        elif kind == "cut":
            del out[at:]
        elif kind == "insert":
            out[at:at] = bytes([value]) * 3
    return bytes(out)


EDIT = st.tuples(st.sampled_from(["flip", "cut", "insert"]), st.floats(0, 1), st.integers(0, 255))
EDITS = st.lists(EDIT, min_size=1, max_size=3)


# ---- CSV and Parquet ----------------------------------------------------------------------


@FUZZ
@given(edits=st.lists(st.tuples(st.integers(0, 40), st.integers(0, 12), CELLS), min_size=1,
                      max_size=4), drop=st.none() | st.integers(0, 40))  # fmt: skip
def test_csv_with_bad_cells(files, tmp_path, edits, drop):
    lines = files.csv.read_text().splitlines()[:42]
    for row, col, value in edits:
        cells = lines[row].split(",")
        cells[col % len(cells)] = value.replace("\n", " ")
        lines[row] = ",".join(cells)
    if drop is not None:
        del lines[drop]
    path = tmp_path / "fuzz.csv"
    path.write_text("\n".join(lines) + "\n")
    _read_demos(path)


@FUZZ
@given(edits=EDITS)
def test_csv_bytes(files, tmp_path, edits):
    path = tmp_path / "fuzz.csv"
    path.write_bytes(_mutate_bytes(files.csv.read_bytes()[:4000], edits))
    _read_demos(path)


@FUZZ
@given(edits=EDITS)
def test_parquet_bytes(files, tmp_path, edits):
    path = tmp_path / "fuzz.parquet"
    path.write_bytes(_mutate_bytes(files.demos.read_bytes(), edits))
    _read_demos(path)


COLUMN_VALUES = st.lists(st.none() | st.integers(-(2**63), 2**63 - 1), min_size=1, max_size=5) | \
    st.lists(st.floats(), min_size=1, max_size=5) | st.lists(st.text(max_size=4), min_size=1,
                                                               max_size=5)  # fmt: skip


@FUZZ
@given(column=st.sampled_from(["episode", "step", "agent", "state", "action", "next_state",
                               "source", "count_1"]), values=COLUMN_VALUES,
       meta=st.none() | JSON)  # fmt: skip
def test_parquet_columns_and_metadata(files, tmp_path, column, values, meta):
    table = pq.read_table(files.demos).slice(0, 5)
    arr = pa.array((values * 5)[:5])
    table = table.set_column(table.schema.get_field_index(column), column, arr)
    if meta is not None:
        table = table.replace_schema_metadata({b"mairl.demonstrations": json.dumps(meta)})
    path = tmp_path / "fuzz.parquet"
    pq.write_table(table, path)
    _read_demos(path)


# ---- .npz archives -------------------------------------------------------------------------


def _load_rewards(path):
    from mairl.irl.learned import load_rewards

    try:
        r = load_rewards(path)
    except ValidationError:
        return
    for th, pi, vis in zip(r.theta, r.expert_policy, r.visits, strict=True):
        assert np.all(np.isfinite(th)) and th.shape == pi.shape == vis.shape[:1]
        assert np.all((pi >= -1) & (pi < vis.shape[1]))


def _load_learner(path):
    from mairl.rl import load_learner

    try:
        learner = load_learner(path)[0]
    except ValidationError:
        return
    rng = np.random.default_rng(0)
    obs = {a: int(rng.integers(n)) for a, n in zip(learner.agents, learner.state_counts,
                                                    strict=True)}  # fmt: skip
    actions = learner.act(obs)  # the compiled kernels run on what was loaded
    assert all(0 <= actions[a] < k for a, k in zip(learner.agents, learner.action_counts,
                                                    strict=True))  # fmt: skip


def _arrays(path):
    with np.load(path) as data:
        return {k: data[k] for k in data.files}


def _save(path, arrays):
    with open(path, "wb") as fh:
        np.savez(fh, **arrays)


@FUZZ
@given(edits=EDITS, which=st.sampled_from(["rewards", "learner"]))
def test_npz_bytes(files, tmp_path, edits, which):
    source = files.rewards if which == "rewards" else files.learner
    path = tmp_path / "fuzz.npz"
    path.write_bytes(_mutate_bytes(source.read_bytes(), edits))
    (_load_rewards if which == "rewards" else _load_learner)(path)


ARRAYS = hnp.arrays(
    dtype=st.sampled_from([np.int32, np.int64, np.float64, np.bool_, np.uint8, "U3"]),
    shape=hnp.array_shapes(min_dims=0, max_dims=4, max_side=5),
    elements=None,
)


@FUZZ
@given(data=st.data(), which=st.sampled_from(["rewards", "learner"]))
def test_npz_arrays_replaced(files, tmp_path, data, which):
    source = files.rewards if which == "rewards" else files.learner
    arrays = _arrays(source)
    key = data.draw(st.sampled_from(sorted(arrays)))
    arrays[key] = data.draw(ARRAYS)
    path = tmp_path / "fuzz.npz"
    _save(path, arrays)
    (_load_rewards if which == "rewards" else _load_learner)(path)


@FUZZ
@given(data=st.data(), scale=st.sampled_from([0, -1, 1e300, np.nan]))
def test_learner_arrays_with_bad_values(files, tmp_path, data, scale):
    arrays = _arrays(files.learner)
    key = data.draw(st.sampled_from([k for k in arrays if k.startswith("learner/")]))
    arr = arrays[key].copy()
    if arr.size:
        index = data.draw(st.integers(0, arr.size - 1))
        big = np.iinfo(arr.dtype).max if arr.dtype.kind in "iu" else scale
        arr.flat[index] = big if arr.dtype.kind != "b" else not arr.flat[index]
    arrays[key] = arr
    path = tmp_path / "fuzz.npz"
    _save(path, arrays)
    _load_learner(path)


@FUZZ
@given(meta=JSON, which=st.sampled_from(["rewards", "learner"]), part=st.sampled_from(
    ["all", "learner", "agents", "steps", "rng", "selection", "n_states", "models"]))  # fmt: skip
def test_npz_metadata(files, tmp_path, meta, which, part):
    source = files.rewards if which == "rewards" else files.learner
    arrays = _arrays(source)
    old = json.loads(str(arrays["meta"]))
    if part == "all":
        new = meta
    elif which == "learner" and part != "learner":
        new = {**old, "learner": {**old["learner"], part: meta}}
    else:
        new = {**old, part: meta}
    arrays["meta"] = np.array(json.dumps(new))
    path = tmp_path / "fuzz.npz"
    _save(path, arrays)
    (_load_rewards if which == "rewards" else _load_learner)(path)


def test_a_pickled_array_is_refused(files, tmp_path):
    from mairl.irl.learned import load_rewards

    buf = io.BytesIO()
    np.save(buf, np.array([{"x": 1}], dtype=object), allow_pickle=True)
    shutil.copy(files.rewards, tmp_path / "p.npz")
    with zipfile.ZipFile(tmp_path / "p.npz", "a") as archive:
        archive.writestr("theta/S9.npy", buf.getvalue())
    with pytest.raises(ValidationError, match=r"p\.npz is not a readable rewards"):
        load_rewards(tmp_path / "p.npz")


# ---- JSON: the run manifest ------------------------------------------------------------------


@FUZZ
@given(manifest=JSON, files_part=st.dictionaries(st.text(max_size=8), JSON, max_size=3))
def test_run_manifest(tmp_path_factory, manifest, files_part):
    from mairl.data.runs import MANIFEST, RunFolder, read_run

    folder = tmp_path_factory.mktemp("run")
    with RunFolder(folder) as run:
        run.path("a.json").write_text("{}")
        run.commit()
    if isinstance(manifest, dict):
        manifest = {**manifest, "kind": "mairl.run/1", "files": files_part}
    (folder / MANIFEST).write_text(json.dumps(manifest))
    try:
        found = read_run(folder)
    except ValidationError:
        return
    assert all(p.is_file() and p.parent == folder for p in found.values())


# ---- TOML ------------------------------------------------------------------------------------

KEYS = st.sampled_from(["seed", "grid", "steps", "lam", "regularizer", "no-progress", "env",
                        "example", "irl", "simulate", "x", "arrival_rate", "out"])  # fmt: skip
TOML_VALUES = st.recursive(
    st.booleans() | st.integers(-(2**70), 2**70) | st.floats(allow_nan=False, allow_infinity=False)
    | st.text(max_size=8),
    lambda inner: st.lists(inner, max_size=3) | st.dictionaries(KEYS, inner, max_size=3),
    max_leaves=8,
)  # fmt: skip


def _toml_text(value) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, (int, float)):
        return repr(value)
    if isinstance(value, str):
        return json.dumps(value)  # a JSON string is a TOML basic string
    if isinstance(value, list):
        return "[" + ", ".join(_toml_text(v) for v in value) + "]"
    return "{" + ", ".join(f'"{k}" = {_toml_text(v)}' for k, v in value.items()) + "}"


@FUZZ
@given(config=st.dictionaries(KEYS, TOML_VALUES, max_size=5),
       command=st.sampled_from(["example", "simulate", "irl"]))  # fmt: skip
def test_toml_configs(tmp_path_factory, config, command):
    from mairl.cli import _option_names, _subparsers, build_parser
    from mairl.cli.config import apply_config, load_toml

    path = tmp_path_factory.mktemp("toml") / "c.toml"
    path.write_text("".join(f'"{k}" = {_toml_text(v)}\n' for k, v in config.items()))
    try:
        loaded = load_toml(path)
        subs = _subparsers(build_parser())
        known = set().union(*(_option_names(p) for p in subs.values()))
        env = apply_config(subs[command], loaded, command=command, known=known,
                           commands=set(subs))  # fmt: skip
    except ValidationError:
        return
    assert isinstance(env, dict)


@FUZZ
@given(data=st.binary(max_size=200) | st.text(max_size=200).map(str.encode))
def test_toml_bytes(tmp_path_factory, data):
    from mairl.cli.config import load_toml

    path = tmp_path_factory.mktemp("toml") / "c.toml"
    path.write_bytes(data)
    try:
        assert isinstance(load_toml(path), dict)
    except ValidationError:
        pass


def test_argparse_types_refuse_without_foreign_errors():
    from mairl.cli.config import open_unit, positive_int, seed_int

    for parse, text in ((seed_int, "9" * 5000), (positive_int, "1e3"), (open_unit, "nan"),
                        (open_unit, "1"), (seed_int, "-0x5")):  # fmt: skip
        with pytest.raises(argparse.ArgumentTypeError):
            parse(text)


# ---- the decision-list language --------------------------------------------------------------

WORDS = ["if", "then", "elif", "else", "and", "or", "not", "(", ")", ";", ",", "action", "=",
         "==", "!=", ">=", "<=", ">", "<", "c1", "c4", "c9", "config2", "L", "M", "H", "low",
         "1", "2", "4", "5", "0", "9" * 60, "x", "@", "\n", "é"]  # fmt: skip


@settings(max_examples=300, deadline=None, derandomize=True)
@given(tokens=st.lists(st.sampled_from(WORDS), max_size=40) | st.text(max_size=80).map(
    lambda t: [t]))  # fmt: skip
def test_decision_lists(tokens):
    from mairl.controllers.parser import DecisionListSyntaxError, parse_decision_list

    text = " ".join(tokens)
    try:
        dl = parse_decision_list(text)
    except DecisionListSyntaxError:
        return
    assert np.all((dl.actions(np.arange(81)) >= 0) & (dl.actions(np.arange(81)) < 4))


@pytest.mark.parametrize("depth", [1, 50, 100, 101, 330, 5000])
def test_nesting_is_limited_by_a_syntax_error(depth):
    from mairl.controllers.parser import MAX_DEPTH, DecisionListSyntaxError, parse_decision_list

    for text in ("if " + "(" * depth + "c1=H" + ")" * depth + " then 1 else 2",
                 "if " + "not " * depth + "c1=H then 1 else 2"):  # fmt: skip
        if depth <= MAX_DEPTH:
            parse_decision_list(text)
        else:
            with pytest.raises(DecisionListSyntaxError, match="nested more than"):
                parse_decision_list(text)
