"""Reliability audit of the ``mairl`` command line: bad files, bad arguments, interruptions
and concurrent runs, as a hostile but realistic user would try them.

Run: ``PYTHONPATH=src python benchmarks/reliability_audit.py [--jobs 2] [--only WORD]``
(``--kills-only``: the interruptions and concurrent runs alone).
Every case runs ``python -m mairl ...`` in a fresh folder and is classified:

- ``clear``: the expected failure, exit 2 (bad input) or 1 (failure of the run), one line
  ``mairl: error: ...`` on stderr naming what the case expects it to name;
- ``ok``: a case that should succeed did, and its output checks out;
- ``unclear``: a failure with the wrong exit status, several lines, or a message that does
  not name the bad file / option / value; or a valid input refused;
- ``traceback``: a Python traceback (or an "internal error") on stderr;
- ``crash``: killed by a signal (e.g. a segmentation fault), another exit status, or a hang;
- ``wrong``: exit 0 although the input was bad, or an output that does not check out
  (e.g. a reproduction folder that mixes two runs).

``leftover`` counts cases that leave temporary files (``.NAME.XXXX.tmp``, staging folders)
or a partial output behind; for kill -9 cases, after the next run into the same place
(a killed process cannot clean up; the next run must). Prints a table and writes
``benchmarks/results/reliability_audit.json`` (atomically).
"""

from __future__ import annotations

import argparse
import concurrent.futures as cf
import json
import os
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

REPO = Path(__file__).resolve().parents[1]
RESULTS = REPO / "benchmarks" / "results" / "reliability_audit.json"
SRC = REPO / "src"  # --src: audit another copy of the package (e.g. an older commit's)
CATEGORIES = ("clear", "ok", "unclear", "traceback", "crash", "wrong")
NO_DAC = ["setpriv", "--bounding-set", "-dac_override,-dac_read_search", "--inh-caps",
          "-dac_override,-dac_read_search"]  # fmt: skip
TMP_RE = re.compile(r"(^\..+\.tmp$)|(\.tmp$)|(^\.staging)")


@dataclass
class Case:
    """One command line; ``expect`` is ``"2"``, ``"1"``, ``"error"`` (1 or 2) or ``"ok"``."""

    name: str
    group: str
    argv: list[str]
    expect: str
    needle: str | None = None  # the error message must contain it (case-insensitive)
    setup: Callable[[Path], None] | None = None
    check: Callable[[Path, str], str | None] | None = None  # ok cases: None = fine
    prefix: list[str] = field(default_factory=list)
    preexec: Callable[[], None] | None = None
    timeout: float = 150.0
    outputs: tuple[str, ...] = ()  # files an error case must not leave behind


# ---- fixtures ---------------------------------------------------------------------------


def run_mairl(argv: list[str], cwd: Path, **kwargs: Any) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(SRC), "PYTHONWARNINGS": "default"}
    return subprocess.run([sys.executable, "-m", "mairl", *argv], cwd=cwd, env=env,
                          capture_output=True, text=True, **kwargs)  # fmt: skip


def _default_signals() -> None:
    # a shell starts background jobs with SIGINT ignored, and an ignored signal is
    # inherited: the child must see Ctrl-C as a user's terminal would deliver it
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def popen_mairl(argv: list[str], cwd: Path, **kwargs: Any) -> subprocess.Popen:
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    return subprocess.Popen([sys.executable, "-m", "mairl", *argv], cwd=cwd, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=_default_signals, **kwargs)  # fmt: skip


def build_fixtures(root: Path) -> None:
    """A small valid demonstration table (Parquet and CSV), rewards, a learner, and two
    reference reproductions (seeds 0 and 5) into ``root``."""
    steps = [
        ["demonstrate", "--steps", "300", "--out", "demos.parquet", "--no-progress"],
        ["demonstrate", "--steps", "300", "--out", "demos.csv", "--no-progress"],
        ["irl", "--demos", "demos.parquet", "--out", "rewards.npz"],
        [
            "train",
            "--rewards",
            "rewards.npz",
            "--steps",
            "200",
            "--out",
            "learner.npz",
            "--no-progress",
        ],
        ["reproduce", "--quick", "--seed", "0", "--out", "ref0", "--no-progress"],
        ["reproduce", "--quick", "--seed", "5", "--out", "ref5", "--no-progress"],
    ]
    for argv in steps:
        proc = run_mairl(argv, root)
        if proc.returncode != 0:
            raise SystemExit(f"fixture {' '.join(argv)} failed:\n{proc.stderr}")
    (root / "config.toml").write_text('seed = 1\n[example]\nregularizer = "l2"\n')


def edit_npz(path: Path, change: Callable[[dict[str, np.ndarray], dict], None]) -> None:
    """Rewrite an archive with ``change(arrays, meta)`` applied (meta is the JSON object)."""
    with np.load(path, allow_pickle=False) as data:
        arrays = {k: data[k] for k in data.files}
    original = arrays["meta"]
    meta = json.loads(str(original))
    change(arrays, meta)
    if arrays.get("meta") is original:  # not replaced by the change itself
        arrays["meta"] = np.array(json.dumps(meta))
    with open(path, "wb") as fh:
        np.savez(fh, **arrays)


def edit_csv(path: Path, change: Callable[[list[str]], list[str]]) -> None:
    lines = path.read_text().splitlines()
    path.write_text("\n".join(change(lines)) + "\n")


def csv_cell(column: str, value: str, row: int = 3) -> Callable[[list[str]], list[str]]:
    """Set one cell of data row ``row`` (0-based) of the CSV to ``value`` (raw text)."""

    def change(lines: list[str]) -> list[str]:
        header = [h.strip('"') for h in lines[0].split(",")]
        if column not in header:  # an optional column: add it, valid everywhere else
            default = "false" if column == "blocked" else "0"
            lines = [lines[0] + f',"{column}"', *(x + f",{default}" for x in lines[1:])]
            header.append(column)
        cells = lines[row + 1].split(",")
        cells[header.index(column)] = value
        lines[row + 1] = ",".join(cells)
        return lines

    return change


def _drop_column(column: str) -> Callable[[list[str]], list[str]]:
    def change(lines: list[str]) -> list[str]:
        k = [h.strip('"') for h in lines[0].split(",")].index(column)
        return [",".join(c for j, c in enumerate(x.split(",")) if j != k) for x in lines]

    return change


def parquet_edit(path: Path, change: Callable[[Any], Any]) -> None:
    import pyarrow.parquet as pq

    table = change(pq.read_table(path))
    pq.write_table(table, path)


# ---- bad files ---------------------------------------------------------------------------

READERS = {
    # name: (argv with {F}, the fixture it reads, a fixture of another kind)
    "irl --demos": (["irl", "--demos", "{F}", "--out", "out.npz"], "demos.parquet",
                    "rewards.npz"),
    "train --demos": (["train", "--rewards", "rewards.npz", "--demos", "{F}", "--steps", "30",
                       "--out", "out.npz", "--no-progress"], "demos.parquet", "learner.npz"),
    "train --rewards": (["train", "--rewards", "{F}", "--steps", "30", "--out", "out.npz",
                         "--no-progress"], "rewards.npz", "learner.npz"),
    "simulate --learner": (["simulate", "--controller", "learner", "--learner", "{F}",
                            "--steps", "30", "--no-progress"], "learner.npz", "rewards.npz"),
    "evaluate learner=": (["evaluate", "--controllers", "expert,learner={F}", "--steps", "30",
                           "--seeds", "1", "--no-progress"], "learner.npz", "demos.parquet"),
    "example --config": (["example", "--config", "{F}"], "config.toml", "learner.npz"),
    "demonstrate --config": (["demonstrate", "--config", "{F}", "--steps", "20", "--out",
                              "out.parquet"], "config.toml", "demos.csv"),
}  # fmt: skip


def _argv(template: list[str], name: str) -> list[str]:
    return [t.replace("{F}", name) for t in template]


def _truncate(name: str, fraction: float) -> Callable[[Path], None]:
    def setup(d: Path) -> None:
        data = (d / name).read_bytes()
        (d / name).write_bytes(data[: int(len(data) * fraction)])

    return setup


def _flip(name: str, fraction: float) -> Callable[[Path], None]:
    def setup(d: Path) -> None:
        data = bytearray((d / name).read_bytes())
        at = min(len(data) - 1, int(len(data) * fraction))
        data[at] ^= 0xFF
        (d / name).write_bytes(bytes(data))

    return setup


def _file_variants(good: str, other: str, bad: str) -> list[tuple[str, Any, list[str]]]:
    """Ways a file given to a reader can be bad: ``(name, setup(folder), command prefix)``."""

    def copy_as(src: str) -> Callable[[Path], None]:
        return lambda d: shutil.copy(d / src, d / bad)

    def write(data: bytes) -> Callable[[Path], None]:
        return lambda d: (d / bad).write_bytes(data)

    def chain(*fns: Callable[[Path], None]) -> Callable[[Path], None]:
        def setup(d: Path) -> None:
            for fn in fns:
                fn(d)

        return setup

    return [
        ("missing", None, []),
        ("directory", lambda d: (d / bad).mkdir(), []),
        ("empty", write(b""), []),
        ("garbage", write(np.random.default_rng(1).bytes(3000)), []),
        ("binary-non-utf8", write(b"\xff\xfe\x00\x81" * 500), []),
        ("truncated-half", chain(copy_as(good), _truncate(bad, 0.5)), []),
        ("truncated-end", chain(copy_as(good), _truncate(bad, 0.98)), []),
        ("flipped-start", chain(copy_as(good), _flip(bad, 0.001)), []),
        ("flipped-middle", chain(copy_as(good), _flip(bad, 0.5)), []),
        ("flipped-end", chain(copy_as(good), _flip(bad, 0.999)), []),
        ("other-kind", copy_as(other), []),
        ("dangling-symlink", lambda d: os.symlink(d / "nowhere", d / bad), []),
        ("fifo", lambda d: os.mkfifo(d / bad), []),
        ("unreadable", chain(copy_as(good), lambda d: os.chmod(d / bad, 0)), NO_DAC),
    ]


def generic_file_cases() -> list[Case]:
    cases = []
    for reader, (template, good, other) in READERS.items():
        bad = f"bad{Path(good).suffix}"
        for variant, setup, prefix in _file_variants(good, other, bad):
            # a flipped byte may hit a part no reader checks (a zip time stamp), and a text
            # file cut short may still be valid: then success is right ("either")
            text = Path(good).suffix in (".csv", ".toml")
            lenient = variant.startswith("flipped") or (text and variant.startswith("truncated"))
            expect = "either" if lenient else "2"
            if Path(good).suffix == ".toml" and variant == "empty":
                expect = "ok"  # an empty TOML document is valid: it sets no option
            cases.append(Case(f"{reader} {variant}", "bad file", _argv(template, bad), expect,
                              needle=bad, setup=setup, prefix=prefix,
                              outputs=("out.npz", "out.parquet")))  # fmt: skip
    return cases


def _rewards_edit(fn: Callable[[dict, dict], None]) -> Callable[[Path], None]:
    def setup(d: Path) -> None:
        shutil.copy(d / "rewards.npz", d / "bad.npz")
        edit_npz(d / "bad.npz", fn)

    return setup


def _learner_edit(fn: Callable[[dict, dict], None]) -> Callable[[Path], None]:
    def setup(d: Path) -> None:
        shutil.copy(d / "learner.npz", d / "bad.npz")
        edit_npz(d / "bad.npz", fn)

    return setup


def _set(key: str, fn: Callable[[np.ndarray], np.ndarray]) -> Callable[[dict, dict], None]:
    def change(arrays: dict, meta: dict) -> None:
        arrays[key] = fn(arrays[key].copy())

    return change


def _at(value: float, index: Any = 0) -> Callable[[np.ndarray], np.ndarray]:
    def fn(a: np.ndarray) -> np.ndarray:
        a.flat[index] = value
        return a

    return fn


def _sparse_model(arrays: dict, meta: dict) -> None:
    P = arrays.pop("transitions/S1")
    stacked = P.reshape(-1, P.shape[2])
    rows, cols = np.nonzero(stacked)
    arrays["transitions/S1/data"] = stacked[rows, cols]
    arrays["transitions/S1/indices"] = (cols + 10**6).astype(np.int32)  # out of range
    arrays["transitions/S1/indptr"] = np.searchsorted(rows, np.arange(stacked.shape[0] + 1))


def rewards_cases() -> list[Case]:
    template = READERS["train --rewards"][0]
    m = {
        "theta-nan": _set("theta/S1", _at(np.nan)),
        "theta-inf": _set("theta/S2", _at(np.inf, 5)),
        "theta-short": _set("theta/S1", lambda a: a[:80]),
        "theta-2d": _set("theta/S1", lambda a: a[:, None]),
        "theta-text": _set("theta/S1", lambda a: a.astype(str)),
        "policy-99": _set("expert_policy/S1", _at(99)),
        "policy-float": _set("expert_policy/S1", lambda a: a + 0.5),
        "visits-negative": _set("visits/S1", _at(-3)),
        "visits-shape": _set("visits/S1", lambda a: a[:, :3]),
        "visits-float-nan": _set("visits/S1", lambda a: np.full(a.shape, np.nan)),
        "objective-shape": _set("objective", lambda a: a[:2]),
        "no-theta": lambda ar, me: ar.pop("theta/S3"),
        "no-kind": lambda ar, me: ar.pop("kind"),
        "kind-learner": lambda ar, me: ar.__setitem__("kind", np.array("mairl.learner/2")),
        "kind-future": lambda ar, me: ar.__setitem__("kind", np.array("mairl.rewards/9")),
        "meta-not-json": lambda ar, me: ar.__setitem__("meta", np.array("{oops")),
        "meta-list": lambda ar, me: ar.__setitem__("meta", np.array("[1, 2]")),
        "meta-agents-empty": lambda ar, me: me.__setitem__("agents", []),
        "meta-agents-renamed": lambda ar, me: me.__setitem__("agents", ["X1", "X2", "X3",
                                                                       "X4"]),
        "meta-agents-number": lambda ar, me: me.__setitem__("agents", 7),
        "models-missing": lambda ar, me: ar.pop("transitions/S2"),
        "model-nan": _set("transitions/S1", _at(np.nan, 7)),
        "model-negative": _set("transitions/S1", lambda a: a - 0.5),
        "model-rows-not-1": _set("transitions/S1", lambda a: a * 2),
        "model-shape": _set("transitions/S1", lambda a: a[:, :80, :80]),
        "model-sparse-bad-index": _sparse_model,
        "object-array": lambda ar, me: ar.__setitem__("theta/S1", np.array([{}], dtype=object)),
    }  # fmt: skip
    cases = []
    for name, change in m.items():
        setup = (_rewards_edit(change) if name != "object-array"
                 else _object_npz("rewards.npz"))  # fmt: skip
        cases.append(Case(f"rewards {name}", "bad file content", _argv(template, "bad.npz"),
                          "2", needle="bad.npz", setup=setup, outputs=("out.npz",)))  # fmt: skip
    # sizes that do not fit the simulator
    argv = ["train", "--rewards", "rewards.npz", "--grid", "3x3", "--steps", "20",
            "--out", "out.npz"]  # fmt: skip
    cases.append(Case("rewards for 2x2 on a 3x3 grid", "bad file content", argv, "2",
                      needle="rewards", outputs=("out.npz",)))  # fmt: skip
    return cases


def _object_npz(src: str) -> Callable[[Path], None]:
    def setup(d: Path) -> None:
        with np.load(d / src) as data:
            arrays = {k: data[k] for k in data.files}
        arrays["theta/S1"] = np.array([{"x": 1}], dtype=object)
        with open(d / "bad.npz", "wb") as fh:
            np.savez(fh, **arrays, allow_pickle=True)

    return setup


def learner_cases() -> list[Case]:
    g = "learner/g0/"
    m = {
        "succ-huge": _set(g + "succ", _at(2**31 - 1)),
        "succ-negative": _set(g + "succ", _at(-7)),
        "succ-float": _set(g + "succ", lambda a: a.astype(np.float64)),
        "succ-int64": _set(g + "succ", lambda a: a.astype(np.int64)),
        "nsucc-too-big": _set(g + "nsucc", _at(10**6)),
        "nsucc-negative": _set(g + "nsucc", _at(-1)),
        "cnt-negative": _set(g + "cnt", lambda a: -np.abs(a) - 1),
        "cnt-shape": _set(g + "cnt", lambda a: a[..., :3]),
        "total-zero-with-successors": _set(g + "total", lambda a: np.zeros_like(a)),
        "h-nan": _set(g + "h", _at(np.nan, 11)),
        "h-shape": _set(g + "h", lambda a: a[:, :80]),
        "h-int": _set(g + "h", lambda a: a.astype(np.int32)),
        "rho-inf": _set(g + "rho", _at(np.inf)),
        "w-nan": _set(g + "w", _at(np.nan)),
        "rew-nan": _set(g + "rew", _at(np.nan, 3)),
        "rew-components": _set(g + "rew", lambda a: np.concatenate([a, a], axis=3)),
        "visits-negative": _set(g + "visits", _at(-4)),
        "scal-nan": _set(g + "scal", _at(np.nan)),
        "flags-shape": _set(g + "flags", lambda a: np.ones(5, bool)),
        "no-h": lambda ar, me: ar.pop(g + "h"),
        "no-kind": lambda ar, me: ar.pop("kind"),
        "kind-rewards": lambda ar, me: ar.__setitem__("kind", np.array("mairl.rewards/2")),
        "meta-not-json": lambda ar, me: ar.__setitem__("meta", np.array("not json")),
        "meta-no-learner": lambda ar, me: me.pop("learner"),
        "meta-class": lambda ar, me: me["learner"].__setitem__("class", "HLearner"),
        "meta-agents-3x3": lambda ar, me: me["learner"].__setitem__(
            "agents", [f"S{i}" for i in range(1, 10)]),
        "meta-n-states-80": lambda ar, me: me["learner"].__setitem__("n_states", [80] * 4),
        "meta-n-states-text": lambda ar, me: me["learner"].__setitem__("n_states", "81"),
        "meta-groups-bad": lambda ar, me: me["learner"].__setitem__("groups", [[0, 1, 2, 9]]),
        "meta-steps-text": lambda ar, me: me["learner"].__setitem__("steps", "many"),
        "meta-steps-negative": lambda ar, me: me["learner"].__setitem__("steps", -5),
        "meta-rng-garbage": lambda ar, me: me["learner"].__setitem__("rng", {"a": 1}),
        "meta-rng-string": lambda ar, me: me["learner"].__setitem__("rng", "PCG64"),
        "meta-selection-mode": lambda ar, me: me["learner"]["selection"].__setitem__(
            "mode", "softmax"),
        "meta-temperature-negative": lambda ar, me: me["learner"]["selection"]["schedule"]
        .update(start=-1.0, end=-1.0),
        "meta-temperature-nan-text": lambda ar, me: me["learner"]["selection"]["schedule"]
        .update(start="nan"),
        "meta-tie-break": lambda ar, me: me["learner"].__setitem__("tie_break", "coin"),
        "meta-reward-scale-zero": lambda ar, me: me["learner"].__setitem__("reward_scale", 0),
    }  # fmt: skip
    cases = []
    for name, change in m.items():
        for reader in ("simulate --learner", "evaluate learner="):
            if reader == "evaluate learner=" and name not in (
                "succ-huge",
                "h-nan",
                "meta-agents-3x3",
                "kind-rewards",
                "meta-rng-garbage",
            ):
                continue
            cases.append(Case(f"learner {name} ({reader.split()[0]})", "bad file content",
                              _argv(READERS[reader][0], "bad.npz"), "2", needle="bad.npz",
                              setup=_learner_edit(change)))  # fmt: skip
    cases.append(Case("learner object array", "bad file content",
                      _argv(READERS["simulate --learner"][0], "bad.npz"), "2",
                      needle="bad.npz", setup=_object_npz("learner.npz")))  # fmt: skip
    cases.append(Case("learner of 2x2 on a 3x3 grid", "bad file content",
                      ["simulate", "--controller", "learner", "--learner", "learner.npz",
                       "--grid", "3x3", "--steps", "20"], "2", needle="learner.npz"))  # fmt: skip
    return cases


def demos_cases() -> list[Case]:
    irl = READERS["irl --demos"][0]
    csv_edits: dict[str, tuple[Callable[[list[str]], list[str]], str]] = {
        "state-1e30": (csv_cell("state", "1e30"), "state"),
        "state-negative": (csv_cell("state", "-1"), "state"),
        "state-81": (csv_cell("state", "81"), "state"),
        "state-text": (csv_cell("state", "abc"), "state"),
        "state-5000-digits": (csv_cell("state", "9" * 5000), "state"),
        "state-empty": (csv_cell("state", ""), "state"),
        "state-nan": (csv_cell("state", "nan"), "state"),
        "state-1.5": (csv_cell("state", "1.5"), "state"),
        "action-4": (csv_cell("action", "4"), "action"),
        "next-state-inf": (csv_cell("next_state", "inf"), "next_state"),
        "episode-negative": (csv_cell("episode", "-2"), "episode"),
        "step-huge": (csv_cell("step", str(2**70)), "step"),
        "agent-empty": (csv_cell("agent", ""), "agent"),
        "source-teacher": (csv_cell("source", "teacher"), "source"),
        "blocked-maybe": (csv_cell("blocked", "maybe"), "blocked"),
        "count-negative": (csv_cell("count_1", "-5"), "count_1"),
        "duplicate-row": (lambda ls: [*ls[:5], ls[3], *ls[5:]], "duplicate"),
        "header-only": (lambda ls: ls[:1], "rows"),
        "missing-column": (_drop_column("action"), "action"),
        "ragged-row": (lambda ls: [*ls[:3], ls[3] + ",1,2", *ls[4:]], "bad.csv"),
        "quote-unclosed": (lambda ls: [*ls[:3], '"' + ls[3], *ls[4:]], "bad.csv"),
        "only-header-garbage": (lambda ls: ["a,b,c", "1,2,3"], "missing column"),
    }  # fmt: skip
    cases = []
    for name, (change, needle) in csv_edits.items():

        def setup(d: Path, change: Callable = change) -> None:
            shutil.copy(d / "demos.csv", d / "bad.csv")
            edit_csv(d / "bad.csv", change)

        cases.append(Case(f"csv {name}", "bad file content", _argv(irl, "bad.csv"), "2",
                          needle=needle, setup=setup, outputs=("out.npz",)))  # fmt: skip

    def bom(d: Path) -> None:
        (d / "bad.csv").write_bytes(b"\xef\xbb\xbf" + (d / "demos.csv").read_bytes())

    def crlf(d: Path) -> None:
        (d / "bad.csv").write_bytes((d / "demos.csv").read_bytes().replace(b"\n", b"\r\n"))

    def agent_latin1(d: Path) -> None:
        shutil.copy(d / "demos.csv", d / "bad.csv")
        data = (d / "bad.csv").read_bytes().replace(b'"S1"', b'"S\xe91"', 1)
        (d / "bad.csv").write_bytes(data)

    def no_expert_rows(d: Path) -> None:
        lines = (d / "demos.csv").read_text().splitlines()
        keep = [lines[0]] + [x for x in lines[1:] if not ('"S2"' in x and "expert" in x)]
        (d / "bad.csv").write_text("\n".join(keep) + "\n")

    for name, setup, expect, needle in (
        ("utf8-bom", bom, "ok", None),
        ("crlf", crlf, "ok", None),
        ("agent-latin1", agent_latin1, "2", "bad.csv"),
        ("agent-without-expert-rows", no_expert_rows, "2", "S2"),
    ):
        cases.append(Case(f"csv {name}", "bad file content", _argv(irl, "bad.csv"), expect,
                          needle=needle, setup=setup, check=_rewards_ok if expect == "ok"
                          else None, outputs=() if expect == "ok" else ("out.npz",)))  # fmt: skip
    cases.append(Case("csv states beyond --n-states", "bad file content",
                      ["irl", "--demos", "demos.csv", "--n-states", "3", "--out", "out.npz"],
                      "2", needle="state", outputs=("out.npz",)))  # fmt: skip

    import pyarrow as pa
    import pyarrow.compute as pc

    def meta(value: bytes) -> Callable[[Any], Any]:
        return lambda t: t.replace_schema_metadata({b"mairl.demonstrations": value})

    def column(name: str, fn: Callable[[Any], Any]) -> Callable[[Any], Any]:
        return lambda t: t.set_column(t.schema.get_field_index(name), name, fn(t[name]))

    pq_edits = {
        "state-float-nan": column("state", lambda c: pa.array(
            np.where(np.arange(len(c)) == 4, np.nan, c.to_numpy().astype(float)))),
        "state-as-list": column("state", lambda c: pa.array([[int(v)] for v in c.to_pylist()])),
        "state-null": column("state", lambda c: pa.array(
            [None if k == 2 else v for k, v in enumerate(c.to_pylist())], pa.int64())),
        "agent-as-float": column("agent", lambda c: pa.array(np.arange(len(c)) % 4 + 0.5)),
        "meta-not-json": meta(b"{oops"),
        "meta-list": meta(b"[1, 2]"),
        "meta-n-states-negative": meta(b'{"n_states": -1}'),
        "meta-n-states-text": meta(b'{"n_states": "x"}'),
        "meta-n-states-1e30": meta(b'{"n_states": 1000000000000000000000000000000}'),
        "meta-n-states-float": meta(b'{"n_states": 81.5}'),
        "meta-n-states-missing-agent": meta(b'{"n_states": {"S1": 81}}'),
        "meta-n-actions-zero": meta(b'{"n_actions": 0}'),
        "zero-rows": lambda t: t.slice(0, 0),
    }  # fmt: skip
    for name, change in pq_edits.items():

        def setup(d: Path, change: Callable = change) -> None:
            shutil.copy(d / "demos.parquet", d / "bad.parquet")
            parquet_edit(d / "bad.parquet", change)

        cases.append(Case(f"parquet {name}", "bad file content", _argv(irl, "bad.parquet"), "2",
                          needle="bad.parquet", setup=setup, outputs=("out.npz",)))  # fmt: skip
    # integers stored as text are read as the numbers they spell (the table's documented
    # leniency): the rewards must be those of the original table
    text_state = column("state", lambda c: pc.cast(c, pa.string()))
    cases.append(Case("parquet state-as-text (read as numbers)", "bad file content",
                      _argv(irl, "bad.parquet"), "ok", check=_same_rewards_as_fixture,
                      setup=lambda d: (shutil.copy(d / "demos.parquet", d / "bad.parquet"),
                                       parquet_edit(d / "bad.parquet", text_state))))  # fmt: skip
    cases.append(Case("parquet given as --rewards", "bad file content",
                      ["train", "--rewards", "demos.parquet", "--steps", "20"], "2",
                      needle="demos.parquet"))  # fmt: skip
    cases.append(Case("demos for 2x2 warm-starting a 3x3 learner", "bad file content",
                      ["train", "--rewards", "rewards.npz", "--grid", "3x3", "--demos",
                       "demos.parquet", "--steps", "20"], "2", needle="rewards"))  # fmt: skip
    cases.append(Case("irl --n-states 10**6 (beyond the file's 81 states)", "resource",
                      ["irl", "--demos", "demos.parquet", "--n-states", "1000000", "--out",
                       "out.npz"], "2", needle="n_states", timeout=120,
                      outputs=("out.npz",)))  # fmt: skip
    return cases


ENV_NEEDLES = {"env-bad-value": "arrival_rate", "env-wrong-type": "thresholds"}


def toml_cases() -> list[Case]:
    tomls = {
        "invalid-syntax": ("seed = = 3\n", "2", "bad.toml"),
        "unknown-top-level": ("sed = 3\n", "2", "sed"),
        "unknown-in-table": ("[example]\nregularise = 'l2'\n", "2", "regularise"),
        "unknown-table": ("[exmaple]\nregularizer = 'l2'\n", "2", "exmaple"),
        "seed-text": ("seed = 'abc'\n", "2", "seed"),
        "seed-negative": ("seed = -5\n", "2", "seed"),
        "seed-huge": (f"seed = {'9' * 400}\n", "2", "seed"),
        "seed-float": ("seed = 1.5\n", "2", "seed"),
        "seed-date": ("seed = 1979-05-27\n", "2", "seed"),
        "seed-table": ("[seed]\nx = 1\n", "2", "seed"),
        "table-not-table": ("example = 3\n", "2", "example"),
        "choice-bad": ("[example]\nregularizer = 'l3'\n", "2", "regularizer"),
        "flag-not-bool": ("[example]\nno-progress = 'yes'\n", "2", "no-progress"),
        "env-not-table": ("env = 3\n", "2", "env"),
        "deep-nesting": ("x = " + "[" * 5000 + "]" * 5000 + "\n", "2", "bad.toml"),
        "deep-inline-tables": (
            "x = " + "{a=" * 2000 + "1" + "}" * 2000 + "\n",
            "2",
            "bad.toml",
        ),
        "top-level-of-other-command": ("lam = 0.5\n", "ok", None),
    }
    cases = []
    for name, (text, expect, needle) in tomls.items():
        cases.append(Case(f"toml {name}", "bad config", ["example", "--config", "bad.toml"],
                          expect, needle=needle,
                          setup=lambda d, t=text: (d / "bad.toml").write_text(t)))  # fmt: skip
    envs = {
        "env-unknown-key": "[env]\narival_rate = 0.1\n",
        "env-seed": "[env]\nseed = 3\n",
        "env-rows": "[env]\nrows = 5\n",
        "env-bad-value": "[env]\narrival_rate = -1\n",
        "env-wrong-type": "[env]\nthresholds = 'high'\n",
    }
    for name, text in envs.items():  # the needle: the option the message must name
        needle = ENV_NEEDLES.get(name, name.split("-")[1])
        cases.append(Case(f"toml {name}", "bad config",
                          ["demonstrate", "--config", "bad.toml", "--steps", "20", "--out",
                           "out.parquet"], "2", needle=needle,
                          setup=lambda d, t=text: (d / "bad.toml").write_text(t),
                          outputs=("out.parquet",)))  # fmt: skip
    return cases


# ---- bad arguments -----------------------------------------------------------------------


def _same_rewards_as_fixture(d: Path, out: str) -> str | None:
    """None when out.npz holds the thetas of the fixture's rewards.npz (same table)."""
    if not (d / "out.npz").is_file():
        return "no out.npz written"
    with np.load(d / "out.npz") as new, np.load(d / "rewards.npz") as old:
        keys = sorted(k for k in old.files if k.startswith("theta/"))
        if sorted(k for k in new.files if k.startswith("theta/")) != keys:
            return "other agents than the original table's"
        if not all(np.allclose(new[k], old[k], atol=1e-9) for k in keys):
            return "other rewards than the original table's"
    return None


def _rewards_ok(d: Path, out: str) -> str | None:
    return None if (d / "out.npz").is_file() else "no out.npz written"


def argument_cases() -> list[Case]:
    demo = ["demonstrate", "--steps", "20", "--out", "out.parquet"]
    sim = ["simulate", "--steps", "20"]
    irl = ["irl", "--demos", "demos.parquet", "--out", "out.npz"]
    train = ["train", "--rewards", "rewards.npz", "--steps", "20", "--out", "out.npz"]
    ev = ["evaluate", "--steps", "20", "--seeds", "1"]
    rep = ["reproduce", "--quick", "--out", "rep"]
    bad: list[tuple[str, list[str], str, str | None]] = [
        ("no command", [], "ok", None),
        ("unknown command", ["fly"], "2", "fly"),
        ("example --no-progress", ["example", "--no-progress"], "ok", None),
        ("--seed -5", ["example", "--seed", "-5"], "2", "--seed"),
        ("--seed abc", ["example", "--seed", "abc"], "2", "--seed"),
        ("--seed 1e3", ["example", "--seed", "1e3"], "2", "--seed"),
        ("--seed 2**200", ["example", "--seed", str(2**200)], "2", "--seed"),
        ("--regularizer l3", ["example", "--regularizer", "l3"], "2", "--regularizer"),
        ("--grid 1000x1000", [*sim, "--grid", "1000x1000"], "2", "GiB"),
        ("--grid 0x2", [*sim, "--grid", "0x2"], "2", "--grid"),
        ("--grid 2x", [*sim, "--grid", "2x"], "2", "--grid"),
        ("--grid 2x2x2", [*sim, "--grid", "2x2x2"], "2", "--grid"),
        ("--grid -1x3", [*sim, "--grid", "-1x3"], "2", "--grid"),
        ("--steps 0", [*sim, "--steps", "0"], "2", "--steps"),
        ("--steps 1e9 text", [*sim, "--steps", "1e9"], "2", "--steps"),
        ("--window 0", [*sim, "--window", "0"], "2", "--window"),
        ("--seeds 0", [*sim, "--seeds", "0"], "2", "--seeds"),
        ("--gif-steps 0", [*sim, "--gif-steps", "0"], "2", "--gif-steps"),
        ("--decision-interval 0", [*sim, "--decision-interval", "0"], "2",
         "--decision-interval"),
        ("--controller unknown", [*sim, "--controller", "genius"], "2", "--controller"),
        ("--controller learner without file", [*sim, "--controller", "learner"], "2",
         "--learner"),
        ("--controller actuated on builtin", [*sim, "--controller", "actuated"], "2",
         "actuated"),
        ("--scenario on builtin", [*sim, "--scenario", "grid2x2"], "2", "--scenario"),
        ("--grid with sumo", [*sim, "--simulator", "sumo", "--grid", "2x2"], "2", "--grid"),
        ("--simulator bogus", [*sim, "--simulator", "bogus"], "2", "--simulator"),
        ("--env seed=3", [*demo, "--env", "seed=3"], "2", "seed"),
        ("--env rows=5", [*demo, "--env", "rows=5"], "2", "rows"),
        ("--env observation=counts", [*demo, "--env", "observation=counts"], "2",
         "observation"),
        ("--env unknown=1", [*demo, "--env", "unknown=1"], "2", "unknown"),
        ("--env noequals", [*demo, "--env", "noequals"], "2", "noequals"),
        ("--env =3", [*demo, "--env", "=3"], "2", "=3"),
        ("--env arrival_rate=-1", [*demo, "--env", "arrival_rate=-1"], "2", "arrival_rate"),
        ("--env arrival_rate=abc", [*demo, "--env", "arrival_rate=abc"], "2", "arrival_rate"),
        ("--env arrival_rate=1e400", [*demo, "--env", "arrival_rate=1e400"], "2",
         "arrival_rate"),
        ("--env thresholds=[1]", [*demo, "--env", "thresholds=[1]"], "2", "thresholds"),
        ("--env horizon=0", [*demo, "--env", "horizon=0"], "2", "horizon"),
        ("--env entry_buffer=10**12", [*demo, "--env", "entry_buffer=1000000000000"], "2",
         "GiB"),
        ("--env link_length=1e9", [*demo, "--env", "link_length=1e9"], "2", "GiB"),
        ("--env reward=pressure (fine)", [*sim, "--env", "reward=pressure"], "ok", None),
        ("--env decision_interval=0", [*demo, "--env", "decision_interval=0"], "2",
         "decision_interval"),
        ("--epsilon 1.5", [*demo, "--epsilon", "1.5"], "2", "--epsilon"),
        ("--epsilon nan", [*demo, "--epsilon", "nan"], "2", "--epsilon"),
        ("--episodes 0", [*demo, "--episodes", "0"], "2", "--episodes"),
        ("demonstrate --steps 10**12 (table would not fit)",
         ["demonstrate", "--steps", str(10**12), "--out", "out.parquet"], "2", "GiB"),
        ("--eps 2", [*irl, "--eps", "2"], "2", "--eps"),
        ("--eps 0", [*irl, "--eps", "0"], "2", "--eps"),
        ("--lam nan", [*irl, "--lam", "nan"], "2", "--lam"),
        ("--lam inf", [*irl, "--lam", "inf"], "2", "--lam"),
        ("--theta-max -1", [*irl, "--theta-max", "-1"], "2", "--theta-max"),
        ("--examples 0", [*irl, "--examples", "0"], "2", "--examples"),
        ("--n-states 0", [*irl, "--n-states", "0"], "2", "--n-states"),
        ("--prior -1", [*irl, "--prior", "-1"], "2", "--prior"),
        ("--unseen magic", [*irl, "--unseen", "magic"], "2", "--unseen"),
        ("irl without --demos", ["irl"], "2", "--demos"),
        ("train without rewards", ["train", "--steps", "20"], "2", "--rewards"),
        ("train --rewards and --true-reward", [*train, "--true-reward"], "2", "--true-reward"),
        ("train --temperature 0", [*train, "--temperature", "0"], "2", "--temperature"),
        ("train --temperature nan", [*train, "--temperature", "nan"], "2", "--temperature"),
        ("train --temperature inf", [*train, "--temperature", "inf"], "2", "--temperature"),
        ("train --reward-scale 0", ["train", "--true-reward", "--reward-scale", "0"], "2",
         "--reward-scale"),
        ("train --selection magic", [*train, "--selection", "magic"], "2", "--selection"),
        ("evaluate --controllers empty", [*ev, "--controllers", ""], "2", "controllers"),
        ("evaluate --controllers unknown", [*ev, "--controllers", "expert,genius"], "2",
         "genius"),
        ("evaluate --controllers ,,", [*ev, "--controllers", ",,"], "2", "controllers"),
        ("evaluate duplicate names", [*ev, "--controllers", "expert,expert"], "2", "expert"),
        ("evaluate learner= missing", [*ev, "--controllers", "learner=nope.npz"], "2",
         "nope.npz"),
        ("evaluate name:learner without file", [*ev, "--controllers", "mine:learner"], "2",
         "learner"),
        ("reproduce --examples a,b", [*rep, "--examples", "a,b"], "2", "--examples"),
        ("reproduce --examples 0", [*rep, "--examples", "0"], "2", "--examples"),
        ("reproduce --seeds 0", [*rep, "--seeds", "0"], "2", "--seeds"),
        ("reproduce --temperature -1", [*rep, "--temperature", "-1"], "2", "--temperature"),
        ("reproduce --epsilon 2", [*rep, "--epsilon", "2"], "2", "--epsilon"),
        ("reproduce --executor magic", [*rep, "--executor", "magic"], "2", "--executor"),
        ("bench --seeds 0", ["bench", "irl", "--quick", "--seeds", "0"], "2", "--seeds"),
        ("--debug shows a traceback on demand", ["example", "--seed", "-5", "--debug"], "2",
         "--seed"),
    ]  # fmt: skip
    cases = []
    for name, argv, expect, needle in bad:
        check = _rewards_ok if (expect == "ok" and "out.npz" in argv) else None
        outputs = ("out.parquet", "out.npz", "rep/results.json") if expect != "ok" else ()
        cases.append(Case(name, "bad argument", argv, expect, needle=needle, check=check,
                          outputs=outputs))  # fmt: skip
    return cases


# ---- outputs and the file system ----------------------------------------------------------


def _fsize_limit(limit: int) -> Callable[[], None]:
    def pre() -> None:  # a full disk: writes beyond ``limit`` bytes fail with EFBIG
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
        resource.setrlimit(resource.RLIMIT_FSIZE, (limit, limit))

    return pre


def output_cases() -> list[Case]:
    demo = ["demonstrate", "--steps", "20"]
    rows = [
        ("demonstrate --out directory", [*demo, "--out", "adir"], "2", "adir", "adir"),
        ("demonstrate --out under a file", [*demo, "--out", "afile/x.parquet"], "2", "afile",
         "afile"),
        ("demonstrate --out .txt", [*demo, "--out", "x.txt"], "2", "x.txt", None),
        ("demonstrate --out unwritable folder", [*demo, "--out", "ro/x.parquet"], "2", "ro",
         "ro"),
        ("irl --out directory", ["irl", "--demos", "demos.parquet", "--out", "adir"], "2",
         "adir", "adir"),
        ("train --out directory", ["train", "--rewards", "rewards.npz", "--steps", "20",
                                   "--out", "adir"], "2", "adir", "adir"),
        ("simulate --out directory", ["simulate", "--steps", "20", "--out", "adir"], "2",
         "adir", "adir"),
        ("simulate --gif directory", ["simulate", "--steps", "20", "--gif", "adir",
                                      "--gif-steps", "5"], "2", "adir", "adir"),
        ("simulate --gif .txt", ["simulate", "--steps", "20", "--gif", "anim.txt",
                                 "--gif-steps", "5"], "2", "anim.txt", None),
        ("evaluate --out directory", ["evaluate", "--steps", "20", "--seeds", "1", "--out",
                                      "adir"], "2", "adir", "adir"),
        ("reproduce --out existing file", ["reproduce", "--quick", "--out", "afile"], "2",
         "afile", "afile"),
        ("reproduce --out unwritable folder", ["reproduce", "--quick", "--out", "ro/run"], "2",
         "ro", "ro"),
        ("bench --out existing file", ["bench", "irl", "--quick", "--seeds", "1", "--out",
                                       "afile"], "2", "afile", "afile"),
        ("demonstrate --out new/deep/folder (fine)", [*demo, "--out", "n/e/w/x.parquet"], "ok",
         None, None),
        ("demonstrate --out csv (fine)", [*demo, "--out", "x.csv"], "ok", None, None),
    ]  # fmt: skip
    cases = []
    for name, argv, expect, needle, thing in rows:

        def setup(d: Path, thing: str | None = thing) -> None:
            (d / "adir").mkdir()
            (d / "afile").write_text("keep me\n")
            (d / "ro").mkdir()
            os.chmod(d / "ro", 0o555)

        prefix = NO_DAC if "unwritable" in name else []
        check = _check_file(argv[argv.index("--out") + 1]) if expect == "ok" else None
        cases.append(Case(name, "output", argv, expect, needle=needle, setup=setup,
                          prefix=prefix, check=check,
                          outputs=("x.txt", "anim.txt", "adir/x.parquet")))  # fmt: skip
    full = [
        # each limit is below the size of the file the command writes (fixtures: ~10 KB
        # demonstrations, ~12 KB rewards, ~6 KB learner)
        ("demonstrate, disk full", ["demonstrate", "--steps", "300", "--out", "x.parquet"],
         3_000, "x.parquet"),
        ("irl, disk full", ["irl", "--demos", "demos.parquet", "--out", "x.npz"], 3_000,
         "x.npz"),
        ("train, disk full", ["train", "--rewards", "rewards.npz", "--steps", "50", "--out",
                              "x.npz"], 2_000, "x.npz"),
        ("simulate --out, disk full", ["simulate", "--steps", "50", "--out", "x.json"], 500,
         "x.json"),
        ("reproduce, disk full", ["reproduce", "--quick", "--out", "run"], 60_000, "run"),
    ]  # fmt: skip
    for name, argv, limit, target in full:
        cases.append(Case(name, "output", argv, "1", needle=target.split("/")[0],
                          preexec=_fsize_limit(limit), outputs=(target,)))  # fmt: skip
    return cases


def _check_file(name: str) -> Callable[[Path, str], str | None]:
    def check(d: Path, out: str) -> str | None:
        sys.path.insert(0, str(SRC))
        from mairl.data import read_demonstrations

        try:
            read_demonstrations(d / name)
        except Exception as exc:
            return f"{name}: {exc}"
        return None

    return check


# ---- running ------------------------------------------------------------------------------


def leftovers(d: Path, before: set[str], outputs: tuple[str, ...]) -> list[str]:
    """Temporary files and partial outputs in ``d`` that were not there before."""
    found = []
    for p in d.rglob("*"):
        rel = str(p.relative_to(d))
        if rel in before:
            continue
        if TMP_RE.search(p.name) or any(rel == o or rel.startswith(o + "/") for o in outputs):
            found.append(rel)
    return sorted(found)


def classify(case: Case, rc: int | None, err: str, ok_note: str | None) -> tuple[str, str]:
    lines = [x for x in err.strip().splitlines() if x.strip()]
    if rc is None:
        return "crash", "hang (timeout)"
    if rc < 0 or rc not in (0, 1, 2):
        return "crash", f"exit {rc}"
    if "Traceback" in err or "internal error" in err:
        if case.argv[-1:] == ["--debug"] and rc == 2:
            return "clear", "traceback shown with --debug"
        return "traceback", lines[-1] if lines else ""
    if case.expect == "ok":
        if rc != 0:
            return "unclear", f"refused a valid input: {lines[-1] if lines else rc}"
        if ok_note:
            return "wrong", ok_note
        return "ok", ""
    if rc == 0:
        if case.expect == "either":
            return "ok", "accepted (the flipped byte changed nothing a reader checks)"
        return "wrong", "exit 0 on a bad input"
    msg = lines[-1] if lines else ""
    want = "2" if case.expect == "either" else case.expect
    if want in ("1", "2") and str(rc) != want:
        return "unclear", f"exit {rc}, expected {want}: {msg}"
    if len(lines) != 1 or not lines[0].startswith("mairl: error:"):
        return "unclear", f"{len(lines)} lines: {msg[:200]}"
    if case.needle and case.needle.lower() not in msg.lower():
        return "unclear", f"message does not name {case.needle!r}: {msg[:200]}"
    return "clear", msg[:200]


def run_case(case: Case, fixtures: Path, scratch: Path) -> dict[str, Any]:
    d = Path(tempfile.mkdtemp(dir=scratch, prefix="case-"))
    for name in ("demos.parquet", "demos.csv", "rewards.npz", "learner.npz", "config.toml"):
        shutil.copy(fixtures / name, d / name)
    try:
        if case.setup:
            case.setup(d)
    except Exception as exc:  # the audit's own mistake: say so, do not stop
        return {"name": case.name, "group": case.group, "argv": case.argv, "expect": case.expect,
                "exit": None, "category": "audit error", "detail": repr(exc), "leftover": [],
                "seconds": 0.0}  # fmt: skip
    before = {str(p.relative_to(d)) for p in d.rglob("*")}
    env = {**os.environ, "PYTHONPATH": str(SRC)}
    cmd = [*case.prefix, sys.executable, "-m", "mairl", *case.argv]
    start = time.perf_counter()
    for _attempt in range(2):  # a shared machine can be slow: a hang must happen twice
        try:
            proc = subprocess.run(cmd, cwd=d, env=env, capture_output=True, text=True,
                                  timeout=case.timeout, preexec_fn=case.preexec,
                                  stdin=subprocess.DEVNULL)  # fmt: skip
            rc, out, err = proc.returncode, proc.stdout, proc.stderr
            break
        except subprocess.TimeoutExpired as exc:
            rc, out = None, ""
            err = exc.stderr.decode() if isinstance(exc.stderr, bytes) else (exc.stderr or "")
    seconds = time.perf_counter() - start
    note = case.check(d, out) if (case.check and rc == 0) else None
    category, detail = classify(case, rc, err, note)
    left = leftovers(d, before, case.outputs if rc not in (0, None) else ())
    os.system(f"chmod -R u+rwx {d} 2>/dev/null")
    shutil.rmtree(d, ignore_errors=True)
    return {"name": case.name, "group": case.group, "argv": case.argv, "expect": case.expect,
            "exit": rc, "category": category, "detail": detail, "leftover": left,
            "seconds": round(seconds, 2)}  # fmt: skip


# ---- interruptions and concurrency ---------------------------------------------------------


def _without_timing(lines: list[str]) -> list[str]:
    """A report's lines without what differs between two runs of one seed: the "Generated
    by ... in N s" line and the settings' "timing" block."""
    out, depth = [], 0
    for line in lines:
        if depth == 0 and "timing" in line and line.rstrip().endswith("{"):
            depth = 1
            continue
        if depth:
            depth += line.count("{") - line.count("}")
            continue
        if "Generated by" not in line:
            out.append(line)
    return out


def fingerprint(path: Path) -> Any:
    """What a file holds, without timings: equal for two runs with the same seed."""
    if path.suffix == ".json":
        data = json.loads(path.read_text())
        data.pop("timing", None)
        return json.dumps(data, sort_keys=True)
    if path.suffix in (".md", ".html"):
        return "\n".join(_without_timing(path.read_text().splitlines()))
    if path.suffix == ".npz":
        with np.load(path, allow_pickle=False) as data:
            return tuple(data[k].tobytes() for k in sorted(data.files) if k not in ("meta",))
    return path.read_bytes()


def read_whole(kind: str, path: Path) -> tuple[str, Any]:
    """Read an output as its reader would: ``("value", fingerprint)`` or ``("error", text)``.
    A reader that raises anything but mairl's own errors is a traceback for the CLI."""
    sys.path.insert(0, str(SRC))
    from mairl.errors import MairlError

    try:
        if kind == "demos":
            from mairl.data import read_demonstrations

            demos = read_demonstrations(path)
            return "value", (len(demos), demos.state.tobytes())
        if kind == "rewards":
            from mairl.irl.learned import load_rewards

            return "value", b"".join(t.tobytes() for t in load_rewards(path).theta)
        if kind == "learner":
            from mairl.rl import load_learner

            learner = load_learner(path)[0]
            return "value", learner.state_dict()[0]["g0/h"].tobytes()
        if kind == "run":
            return "value", read_run_folder(path)
    except (MairlError, FileNotFoundError) as exc:
        return "error", str(exc)
    except Exception as exc:
        return "traceback", f"{type(exc).__name__}: {exc}"
    raise ValueError(kind)


def read_run_folder(folder: Path) -> dict[str, Any]:
    """The reproduction folder as a reader sees it: through ``mairl.data.runs`` when the
    package has it (it checks the manifest), else every file as it lies."""
    try:
        from mairl.data.runs import read_run
    except ImportError:
        files = {p.name: p for p in folder.iterdir() if not p.name.startswith(".")}
        if "results.json" not in files:
            from mairl.errors import ValidationError

            raise ValidationError(f"{folder}: no results.json") from None
    else:
        files = read_run(folder)
    return {name: fingerprint(path) for name, path in sorted(files.items())}


def which_run(found: dict[str, Any], refs: dict[str, dict[str, Any]]) -> str:
    """``seed0`` / ``seed5`` when every file matches that reference run, else ``mixture``."""
    for label, ref in refs.items():
        if found and all(ref.get(name) == fp for name, fp in found.items()):
            return label
    return "mixture"


def catches_sigterm(pid: int) -> bool:
    """True once process ``pid`` has a SIGTERM handler (Linux ``/proc``; elsewhere True)."""
    try:
        status = Path(f"/proc/{pid}/status").read_text()
    except FileNotFoundError:
        return not Path("/proc/self/status").exists()
    except OSError:
        return True
    caught = re.search(r"SigCgt:\s*([0-9a-f]+)", status)
    return caught is None or bool(int(caught.group(1), 16) >> (signal.SIGTERM - 1) & 1)


def kill_cases(fixtures: Path, scratch: Path, points: int) -> list[dict[str, Any]]:
    """kill -9 / SIGINT / SIGTERM each writer at ``points`` moments (spread over its run,
    and the moment its temporary file appears); then every reader must get a whole old
    result, a whole new one, or a clear error; the next run must leave no temporary file."""
    writers = [
        ("demonstrate", ["demonstrate", "--steps", "400", "--seed", "3", "--out",
                         "demos.parquet", "--no-progress"], "demos", "demos.parquet"),
        ("demonstrate csv", ["demonstrate", "--steps", "400", "--seed", "3", "--out",
                             "demos.csv", "--no-progress"], "demos", "demos.csv"),
        ("irl", ["irl", "--demos", "demos.csv", "--out", "rewards.npz"], "rewards",
         "rewards.npz"),
        ("train", ["train", "--rewards", "rewards.npz", "--steps", "300", "--seed", "3",
                   "--out", "learner.npz", "--no-progress"], "learner", "learner.npz"),
        ("reproduce", ["reproduce", "--quick", "--seed", "0", "--out", "run",
                       "--no-progress"], "run", "run"),
    ]  # fmt: skip
    refs = {
        "seed0": read_run_folder(fixtures / "ref0"),
        "seed5": read_run_folder(fixtures / "ref5"),
    }
    rows = []
    for name, argv, kind, target in writers:
        d = Path(tempfile.mkdtemp(dir=scratch, prefix="kill-"))
        for f in ("demos.parquet", "demos.csv", "rewards.npz", "learner.npz"):
            shutil.copy(fixtures / f, d / f)
        if kind == "run":
            shutil.copytree(fixtures / "ref5", d / "run")
        t0 = time.perf_counter()
        full = run_mairl(argv, d)
        duration = time.perf_counter() - t0
        if full.returncode != 0:
            rows.append(
                {
                    "name": f"kill {name}: uninterrupted run",
                    "group": "interrupt",
                    "category": "traceback",
                    "detail": full.stderr[-300:],
                    "leftover": [],
                }
            )
            continue
        _, old_value = read_whole(kind, d / target)
        new_value = old_value
        if kind == "run":
            new_value = refs["seed0"]
        shutil.rmtree(d)
        moments: list[Any] = [duration * (k + 1) / (points + 1) for k in range(points)]
        moments.append("tmp")
        for sig in (signal.SIGKILL, signal.SIGINT, signal.SIGTERM):
            # Ctrl-C / SIGTERM also while the program starts (its imports take ~0.5 s)
            for when in moments if sig == signal.SIGKILL else ["start", *moments[-2:]]:
                rows.append(_kill_once(name, argv, kind, target, fixtures, scratch, sig, when,
                                       refs, old_value, new_value))  # fmt: skip
    return rows


def _kill_once(name, argv, kind, target, fixtures, scratch, sig, when, refs, old_value,
               new_value) -> dict[str, Any]:  # fmt: skip
    d = Path(tempfile.mkdtemp(dir=scratch, prefix="kill-"))
    for f in ("demos.parquet", "demos.csv", "rewards.npz", "learner.npz"):
        shutil.copy(fixtures / f, d / f)
    if kind == "run":
        shutil.copytree(fixtures / "ref5", d / "run")
    before = read_whole(kind, d / target)
    old_value = before[1]
    proc = popen_mairl(argv, d)
    moment = {"tmp": "at its first temporary file", "start": "as soon as it catches signals"}
    label = f"{signal.Signals(sig).name} {name} " + (
        moment[when] if isinstance(when, str) else f"at {when:.1f} s"
    )
    start = time.perf_counter()
    started = time.time()  # (file times are wall-clock times)
    if when == "tmp":
        where = d / target if kind == "run" else d
        while proc.poll() is None and time.perf_counter() - start < 240:
            if where.is_dir() and any(TMP_RE.search(p.name) for p in where.iterdir()):
                break
            results = d / "run" / "results.json"
            if kind == "run" and (not results.is_file() or results.stat().st_mtime > started):
                break
            time.sleep(0.002)
    elif when == "start":  # the interpreter's own start-up comes first: no program can act
        while proc.poll() is None and not catches_sigterm(proc.pid):
            time.sleep(0.0005)
    else:
        while proc.poll() is None and time.perf_counter() - start < when:
            time.sleep(0.01)
    finished = proc.poll() is not None
    if not finished:
        proc.send_signal(sig)
    try:
        _, err = proc.communicate(timeout=60)
    except subprocess.TimeoutExpired:
        proc.kill()
        _, err = proc.communicate()
        return {
            "name": label,
            "group": "interrupt",
            "category": "crash",
            "detail": "did not stop on the signal",
            "leftover": [],
        }
    state, value = read_whole(kind, d / target)
    tmp_after_kill = [str(p.relative_to(d)) for p in d.rglob("*") if TMP_RE.search(p.name)]
    if state == "traceback":
        category, detail = "traceback", f"reader: {value}"
    elif state == "error":
        category, detail = "clear", f"reader: {value[:160]}"
    elif kind == "run":
        which = which_run(value, refs)
        category = "wrong" if which == "mixture" else "clear"
        detail = f"the folder holds {which}"
    else:
        whole = value == old_value or value == new_value or finished
        category, detail = ("clear", "a whole result") if whole else ("wrong", "unexpected")
    if sig != signal.SIGKILL and not finished:
        lines = [x for x in err.strip().splitlines() if x.strip()]
        if "Traceback" in err:
            category, detail = "traceback", lines[-1] if lines else ""
        elif proc.returncode in (0, -sig) and state == "value" and value == new_value:
            # the command had done its work when the signal came (between the poll and
            # the signal, or while the interpreter shut down): the new result is whole
            detail = f"exit {proc.returncode}: the signal came after the work; {detail}"
        elif proc.returncode not in (1, 2, 130, 143) or len(lines) > 1:
            category, detail = "unclear", f"exit {proc.returncode}: {' | '.join(lines)[:200]}"
    left = []
    if sig == signal.SIGKILL:
        # a killed process cannot clean up: the next run into the same place must
        run_mairl(argv, d)
        left = [str(p.relative_to(d)) for p in d.rglob("*") if TMP_RE.search(p.name)]
    else:
        left = tmp_after_kill
    shutil.rmtree(d, ignore_errors=True)
    return {
        "name": label,
        "group": "interrupt",
        "category": category,
        "detail": detail,
        "leftover": left,
        "tmp_after_kill": tmp_after_kill,
    }


def _children(pid: int) -> list[int]:
    """The processes whose parent is ``pid`` (Linux ``/proc``)."""
    found = []
    for stat in Path("/proc").glob("[0-9]*/stat"):
        try:
            fields = stat.read_text().rsplit(")", 1)[1].split()
        except (OSError, IndexError):
            continue
        if int(fields[1]) == pid:
            found.append(int(stat.parent.name))
    return found


def _group_alive(pgid: int) -> bool:
    try:
        os.killpg(pgid, 0)
    except ProcessLookupError:
        return False
    return True


def group_signal_cases(fixtures: Path, scratch: Path) -> list[dict[str, Any]]:
    """Ctrl-C at a terminal signals the whole process group: the command and the workers
    of its process pool (``--executor process``). One line, 130 / 143, no process left
    behind, the old result whole."""
    if not Path("/proc/self/stat").exists():
        return []
    rows = []
    # 36 agents: two chunks of the per-agent programs, so the pool starts
    demos = scratch / "demos6x6.csv"
    made = run_mairl(["demonstrate", "--grid", "6x6", "--steps", "200", "--out", str(demos),
                      "--no-progress"], scratch)  # fmt: skip
    if made.returncode != 0:
        raise SystemExit(f"fixture demos6x6.csv failed:\n{made.stderr}")
    argv = ["irl", "--demos", "demos6x6.csv", "--executor", "process", "--out", "rewards.npz"]
    for sig in (signal.SIGINT, signal.SIGTERM):
        for extra in (0.0, 2.0):
            d = Path(tempfile.mkdtemp(dir=scratch, prefix="group-"))
            shutil.copy(demos, d / demos.name)
            shutil.copy(fixtures / "rewards.npz", d / "rewards.npz")
            _, old = read_whole("rewards", d / "rewards.npz")
            proc = popen_mairl(argv, d, start_new_session=True)
            start = time.perf_counter()
            # the resource tracker and at least one worker
            while proc.poll() is None and len(_children(proc.pid)) < 2:
                if time.perf_counter() - start > 240:
                    break
                time.sleep(0.01)
            time.sleep(extra)
            finished = proc.poll() is not None
            if not finished:
                os.killpg(proc.pid, sig)
            try:
                _, err = proc.communicate(timeout=120)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                _, err = proc.communicate()
                err += "\n(did not stop on the signal)"
            deadline = time.monotonic() + 60
            while _group_alive(proc.pid) and time.monotonic() < deadline:
                time.sleep(0.1)
            alive = _group_alive(proc.pid)
            if alive:
                os.killpg(proc.pid, signal.SIGKILL)
            state, value = read_whole("rewards", d / "rewards.npz")
            lines = [x for x in err.strip().splitlines() if x.strip()]
            status = {signal.SIGINT: 130, signal.SIGTERM: 143}[sig]
            if "Traceback" in err:
                cat, detail = "traceback", " | ".join(lines)[-200:]
            elif alive or "did not stop" in err:
                cat, detail = "crash", "a process of the group outlived the command"
            elif state != "value" or (value != old and not finished):
                cat, detail = "wrong", f"rewards.npz: {state}"
            elif finished:
                cat, detail = "clear", f"exit {proc.returncode}: the run ended before the signal"
            elif proc.returncode != status or len(lines) != 1:
                cat, detail = "unclear", f"exit {proc.returncode}: {' | '.join(lines)[:200]}"
            else:
                cat, detail = "clear", lines[0]
            left = [str(p.relative_to(d)) for p in d.rglob("*") if TMP_RE.search(p.name)]
            rows.append({"name": f"{signal.Signals(sig).name} to the process group of irl "
                         f"--executor process, {extra:.0f} s after its workers start",
                         "group": "interrupt", "category": cat, "detail": detail,
                         "leftover": left})  # fmt: skip
            shutil.rmtree(d, ignore_errors=True)
    return rows


def concurrency_cases(fixtures: Path, scratch: Path) -> list[dict[str, Any]]:
    """Two runs into one output at once; the result must be one whole run (and the other
    refused with a clear error), or each its own run folder: never a mixture."""
    refs = {
        "seed0": read_run_folder(fixtures / "ref0"),
        "seed5": read_run_folder(fixtures / "ref5"),
    }
    rows = []
    for label, delay in (("together", 0.0), ("second 2 s later", 2.0)):
        d = Path(tempfile.mkdtemp(dir=scratch, prefix="conc-"))
        a = popen_mairl(["reproduce", "--quick", "--seed", "0", "--out", "run",
                         "--no-progress"], d)  # fmt: skip
        time.sleep(delay)
        b = popen_mairl(["reproduce", "--quick", "--seed", "5", "--out", "run",
                         "--no-progress"], d)  # fmt: skip
        _, err_a = a.communicate()
        _, err_b = b.communicate()
        state, value = read_whole("run", d / "run")
        codes = (a.returncode, b.returncode)
        if "Traceback" in err_a + err_b:
            cat, detail = "traceback", (err_a + err_b)[-200:]
        elif state == "traceback":
            cat, detail = "traceback", value
        elif state == "error":
            cat, detail = "wrong", f"no whole run left: {value[:150]}"
        else:
            which = which_run(value, refs)
            refused = [e for e, c in zip((err_a, err_b), codes, strict=True) if c != 0]
            if which == "mixture":
                cat, detail = "wrong", f"exits {codes}: the folder mixes the two runs"
            elif codes == (0, 0):
                cat, detail = "wrong", f"both exit 0 but the folder holds only {which}"
            elif len(refused) == 1 and refused[0].strip().startswith("mairl: error:"):
                cat, detail = "clear", f"exits {codes}, folder holds {which}: {refused[0][:120]}"
            else:
                cat, detail = "unclear", f"exits {codes}: {(err_a + err_b)[-200:]}"
        left = [str(p.relative_to(d)) for p in d.rglob("*") if TMP_RE.search(p.name)]
        rows.append({"name": f"two reproduce runs into one folder, {label}",
                     "group": "concurrency", "category": cat, "detail": detail,
                     "leftover": left})  # fmt: skip
        shutil.rmtree(d, ignore_errors=True)
    # two demonstrate runs into one file: atomic writes leave one whole table
    d = Path(tempfile.mkdtemp(dir=scratch, prefix="conc-"))
    procs = [popen_mairl(["demonstrate", "--steps", "300", "--seed", str(s), "--out",
                          "same.parquet", "--no-progress"], d) for s in (1, 2)]  # fmt: skip
    errs = [p.communicate()[1] for p in procs]
    state, value = read_whole("demos", d / "same.parquet")
    cat = "clear" if state == "value" and all(p.returncode == 0 for p in procs) else "wrong"
    left = [str(p.relative_to(d)) for p in d.rglob("*") if TMP_RE.search(p.name)]
    rows.append({"name": "two demonstrate runs into one file", "group": "concurrency",
                 "category": cat, "detail": f"{state}: {' '.join(errs)[-150:]}",
                 "leftover": left})  # fmt: skip
    shutil.rmtree(d, ignore_errors=True)
    return rows


# ---- main ---------------------------------------------------------------------------------


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--jobs", type=int, default=2, help="cases run at once")
    parser.add_argument("--only", default=None, help="run the cases whose name has WORD")
    parser.add_argument("--kill-points", type=int, default=3, help="kill moments per writer")
    parser.add_argument("--skip-kills", action="store_true", help="no interrupt/concurrency")
    parser.add_argument("--kills-only", action="store_true", help="interrupt/concurrency only")
    parser.add_argument("--fixtures", type=Path, default=None,
                        help="reuse (or build once into) this fixture folder")  # fmt: skip
    parser.add_argument("--src", type=Path, default=None, help="the package's src folder")
    parser.add_argument("--out", type=Path, default=RESULTS, help="the JSON written")
    args = parser.parse_args()
    global SRC
    SRC = (args.src or SRC).resolve()
    scratch = Path(tempfile.mkdtemp(prefix="mairl-audit-"))
    fixtures = args.fixtures or scratch / "fixtures"
    t0 = time.perf_counter()
    if not (fixtures / "ref5" / "results.json").is_file():
        fixtures.mkdir(parents=True, exist_ok=True)
        print(f"building fixtures in {fixtures} ...", flush=True)
        build_fixtures(fixtures)
    cases = [*generic_file_cases(), *rewards_cases(), *learner_cases(), *demos_cases(),
             *toml_cases(), *argument_cases(), *output_cases()]  # fmt: skip
    if args.only:
        cases = [c for c in cases if args.only.lower() in c.name.lower()]
    if args.kills_only:
        cases = []
    print(f"{len(cases)} command cases ...", flush=True)
    rows: list[dict[str, Any]] = []
    with cf.ThreadPoolExecutor(args.jobs) as pool:
        for row in pool.map(lambda c: run_case(c, fixtures, scratch), cases):
            rows.append(row)
            if row["category"] not in ("clear", "ok") or row["leftover"]:
                print(
                    f"  {row['category']:<9} {row['name']}: {row['detail'][:150]}"
                    + (f" LEFTOVER {row['leftover']}" if row["leftover"] else ""),
                    flush=True,
                )
    if not args.skip_kills and not args.only:
        print("interruptions and concurrent runs ...", flush=True)
        for row in [*kill_cases(fixtures, scratch, args.kill_points),
                    *group_signal_cases(fixtures, scratch),
                    *concurrency_cases(fixtures, scratch)]:  # fmt: skip
            rows.append(row)
            if row["category"] not in ("clear", "ok") or row["leftover"]:
                print(
                    f"  {row['category']:<9} {row['name']}: {row['detail'][:150]}"
                    + (f" LEFTOVER {row['leftover']}" if row["leftover"] else ""),
                    flush=True,
                )
    shutil.rmtree(scratch, ignore_errors=True)
    groups = sorted({r["group"] for r in rows}, key=[r["group"] for r in rows].index)
    table = {g: Counter(r["category"] for r in rows if r["group"] == g) for g in groups}
    left = {g: sum(bool(r["leftover"]) for r in rows if r["group"] == g) for g in groups}
    header = f"{'group':<18}{'cases':>7}" + "".join(f"{c:>11}" for c in CATEGORIES)
    print("\n" + header + f"{'leftover':>10}")
    for g in groups:
        n = sum(table[g].values())
        print(f"{g:<18}{n:>7}" + "".join(f"{table[g][c]:>11}" for c in CATEGORIES)
              + f"{left[g]:>10}")  # fmt: skip
    total = Counter(r["category"] for r in rows)
    n_left = sum(left.values())
    print(f"{'total':<18}{len(rows):>7}" + "".join(f"{total[c]:>11}" for c in CATEGORIES)
          + f"{n_left:>10}")  # fmt: skip
    print(f"({time.perf_counter() - t0:.0f} s)")
    summary = {"cases": len(rows), **{c: total[c] for c in CATEGORIES}, "leftover": n_left}
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_name(args.out.name + ".tmp")
    tmp.write_text(json.dumps({"summary": summary, "rows": rows}, indent=1, default=str))
    os.replace(tmp, args.out)
    print(f"written to {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
