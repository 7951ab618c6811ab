"""The documentation names only what exists: every ``mairl.`` dotted name in the README and
docs/ resolves, and every ``mairl`` command line and option they show is accepted by the CLI.

Names the README's "Changes" section lists as removed (its "before" column) may be mentioned
elsewhere as history, provided they really are gone.
"""

from __future__ import annotations

import argparse
import importlib
import re
import shlex
from functools import cache
from pathlib import Path

import pytest

from mairl.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
README = ROOT / "README.md"
DOCS = sorted([README, ROOT / "ARCHITECTURE.md", *(ROOT / "docs").rglob("*.md")])

# a dotted name; not a file kind such as mairl.rewards/2 or a name running on into a word
DOTTED = re.compile(r"(?<![\w./-])mairl(?:\.[A-Za-z_]\w*)+(?![\w/-])")
FLAG = re.compile(r"(?<![\w-])--[a-z][a-z0-9-]*")
FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.M | re.S)
SPAN = re.compile(r"`([^`\n]+)`")


def _rel(path: Path) -> str:
    return str(path.relative_to(ROOT))


def _section(text: str, title: str) -> str:
    """The text of the ``## title`` section (to the next ``## `` heading)."""
    start = text.index(f"## {title}")
    end = text.find("\n## ", start + 1)
    return text[start : end if end >= 0 else len(text)]


def _table_rows(text: str) -> list[list[str]]:
    rows = []
    for line in text.splitlines():
        if line.startswith("|") and not set(line) <= set("|-: "):
            # a cell may hold an escaped bar (\|); split on the others only
            rows.append([c.strip() for c in re.split(r"(?<!\\)\|", line.strip("|"))])
    return rows


@cache
def _removed() -> frozenset[str]:
    """The names the README's Changes table lists as gone (its first column)."""
    rows = _table_rows(_section(README.read_text(), "Changes"))
    return frozenset(n for row in rows[1:] for n in DOTTED.findall(row[0]))


def _resolves(name: str) -> bool:
    parts = name.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ModuleNotFoundError:
            continue
        try:
            for attr in parts[cut:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return False
        return True
    return False


def _names_in(path: Path) -> set[str]:
    text = path.read_text()
    if path == README:  # the Changes table's "before" column names what is gone
        changes = _section(text, "Changes")
        kept = "\n".join(" ".join(row[1:]) for row in _table_rows(changes))
        text = text.replace(changes, kept)
    return set(DOTTED.findall(text))


def _listed_as_removed(name: str) -> bool:
    """``name`` is a removed name, inside one (``mairl.benchmarks.mdps``) or holds one."""
    return any(name == r or name.startswith(r + ".") or r.startswith(name + ".")
               for r in _removed())  # fmt: skip


@pytest.mark.parametrize("path", DOCS, ids=_rel)
def test_every_dotted_name_resolves(path):
    missing = sorted(n for n in _names_in(path) if not _listed_as_removed(n) and not _resolves(n))
    assert not missing, f"{_rel(path)} names what does not exist: {missing}"


def test_what_the_changes_list_as_removed_is_gone():
    assert _removed(), "the README's Changes table lists no removed names"
    # a "before" name that still resolves is either a package kept under the same name
    # (mairl.cli, now a package) or a module whose content changed (mairl.rl.kernels)
    still = sorted(n for n in _removed() if _resolves(n))
    assert set(still) <= {"mairl.cli", "mairl.rl.kernels"}, still


# ---- the command line --------------------------------------------------------------------


@cache
def _commands() -> dict[tuple[str, ...], argparse.ArgumentParser]:
    """(command words) -> its parser, nested sub-commands included (``bench irl``)."""
    out: dict[tuple[str, ...], argparse.ArgumentParser] = {}

    def walk(parser: argparse.ArgumentParser, words: tuple[str, ...]) -> None:
        out[words] = parser
        for action in parser._actions:
            if isinstance(action, argparse._SubParsersAction):
                for name, sub in action.choices.items():
                    walk(sub, (*words, name))

    walk(build_parser(), ())
    return out


def _flags(parser: argparse.ArgumentParser) -> set[str]:
    return {s for a in parser._actions for s in a.option_strings}


def _command_of(words: list[str]) -> tuple[str, ...]:
    """The longest known command at the start of ``words`` (after ``mairl``)."""
    known = _commands()
    cmd: tuple[str, ...] = ()
    for word in words:
        if (*cmd, word) not in known:
            break
        cmd = (*cmd, word)
    return cmd


def _shell_commands(path: Path) -> list[str]:
    """Every ``mairl ...`` command of the file's bash blocks (continuations joined, comments
    and ``&&`` chains split off)."""
    out = []
    for lang, body in FENCE.findall(path.read_text()):
        if lang not in ("bash", "sh", "shell", "console"):
            continue
        for line in body.replace("\\\n", " ").splitlines():
            for part in line.split("#", 1)[0].split("&&"):
                part = part.strip().removeprefix("$ ")
                if part.startswith("mairl "):
                    out.append(part)
    return out


SHELL = [(p, c) for p in DOCS for c in _shell_commands(p)]


@pytest.mark.parametrize(("path", "line"), SHELL, ids=[f"{_rel(p)}: {c}" for p, c in SHELL])
def test_every_shown_command_parses(path, line, tmp_path, monkeypatch):
    argv = shlex.split(line)[1:]
    # the CLI checks that input files exist while parsing: give the example's inputs
    monkeypatch.chdir(tmp_path)
    for word in argv:
        if not word.startswith("-") and Path(word).suffix in {".parquet", ".npz", ".csv", ".toml"}:
            target = tmp_path / word
            target.parent.mkdir(parents=True, exist_ok=True)
            target.touch()
    try:
        build_parser().parse_args(argv)
    except SystemExit as exc:  # argparse exits 2 on an unknown command, option or value
        pytest.fail(f"{_rel(path)}: `{line}` is rejected by the CLI (exit {exc.code})")


def _inline_commands(text: str) -> list[tuple[tuple[str, ...], list[str]]]:
    """(command, flags) of every inline code span that starts with ``mairl``."""
    out = []
    for span in SPAN.findall(text):
        if span.startswith("mairl "):
            words = span.replace("\\|", " ").split()[1:]
            out.append((_command_of(words), FLAG.findall(span)))
    return out


@pytest.mark.parametrize("path", DOCS, ids=_rel)
def test_every_inline_command_takes_its_options(path):
    bad = []
    for cmd, flags in _inline_commands(path.read_text()):
        if not cmd:
            continue
        known = _flags(_commands()[cmd])
        bad += [f"mairl {' '.join(cmd)} {f}" for f in flags if f not in known]
    assert not bad, f"{_rel(path)} shows options the CLI does not take: {bad}"


def test_the_readme_cli_reference_lists_real_options():
    section = _section(README.read_text(), "CLI reference")
    rows = _table_rows(section)
    assert len(rows) > 5, "the CLI reference table is missing"
    every = set().union(*(_flags(p) for p in _commands().values()))
    # the table: each row's options belong to its command
    for row in rows[1:]:
        cmd = _command_of(row[0].strip("`").split()[1:])
        assert cmd, f"unknown command in the CLI reference: {row[0]}"
        known = _flags(_commands()[cmd])
        takes_simulator = "--simulator" in known
        for flag in FLAG.findall(" | ".join(row[1:])):
            assert flag in known, f"`mairl {' '.join(cmd)}` has no option {flag}"
        if "simulator options" in row[1]:
            assert takes_simulator, f"`mairl {' '.join(cmd)}` takes no simulator options"
    # the prose around it: every option it names exists on some command
    prose = "\n".join(line for line in section.splitlines() if not line.startswith("|"))
    unknown = sorted(set(FLAG.findall(prose)) - every)
    assert not unknown, f"the CLI reference names options no command takes: {unknown}"


def test_the_shared_simulator_options_are_on_every_simulator_command():
    section = _section(README.read_text(), "CLI reference")
    shared = section.split("Simulator options", 1)[1].split("Durations", 1)[0]
    listed = set(FLAG.findall(shared))
    assert {"--simulator", "--backend", "--decision-interval", "--min-green"} <= listed
    for words in [("simulate",), ("demonstrate",), ("train",), ("evaluate",), ("reproduce",)]:
        missing = sorted(listed - _flags(_commands()[words]))
        assert not missing, f"`mairl {words[0]}` lacks the simulator options {missing}"
