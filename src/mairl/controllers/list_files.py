"""Decision lists from a file: one list for every agent, or one per agent.

The layout (plain text, UTF-8)::

    # a comment runs from '#' to the end of the line
    [S1, S4]            # a section: the list of the agents named in the brackets
    if c1=H then 1; elif c4=H then 4; else 1
    [S2 S3]             # names separated by commas or spaces
    if c2=H then 2
    else 2
    [*]                 # the list of every agent no other section names
    if c1>=M then 1; else 2

A file without any ``[...]`` header is one list for every agent. A list may span lines;
its grammar is :mod:`mairl.controllers.parser`'s. A list is parsed for each agent's own
number of phases K (SUMO lights differ), so ``c3`` is refused for a 2-phase light.

Errors are :class:`~mairl.controllers.parser.DecisionListSyntaxError` (a
``ValidationError``) naming the file, the section and the token with its line and
column in the file; an agent named by two sections, a section naming an agent the
simulator does not have, or an agent left without a list (no ``[*]``) are
``ValidationError`` naming them.
"""

from __future__ import annotations

import os
import re
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from mairl.controllers.decision_list import DecisionList
from mairl.controllers.parser import DecisionListSyntaxError, parse_decision_list
from mairl.errors import ValidationError

ALL_AGENTS = "*"
_HEADER = re.compile(r"^\s*\[([^\]]*)\]\s*$")
_NAME = re.compile(r"[^\s,\[\]#]+")


@dataclass(frozen=True)
class _Section:
    names: tuple[str, ...]  # agent names, or ("*",)
    text: str  # the file's text with every other line blanked: file line numbers hold
    header_line: int  # 0: the file has no headers


def _strip_comment(line: str) -> str:
    cut = line.find("#")
    return line if cut < 0 else line[:cut] + " " * (len(line) - cut)


def _sections(text: str, source: str) -> list[_Section]:
    lines = [_strip_comment(line) for line in text.split("\n")]
    starts = [(i, _HEADER.match(line)) for i, line in enumerate(lines)]
    headers = [(i, m) for i, m in starts if m is not None]
    if not headers:
        return [_Section((ALL_AGENTS,), "\n".join(lines), 0)]
    first = headers[0][0]
    stray = [i for i in range(first) if lines[i].strip()]
    if stray:
        raise ValidationError(
            f"{source}: line {stray[0] + 1} holds text before the first [AGENT] header; "
            "a file with headers gives every list a header"
        )
    out = []
    for k, (i, match) in enumerate(headers):
        end = headers[k + 1][0] if k + 1 < len(headers) else len(lines)
        names = tuple(_NAME.findall(match.group(1)))
        if not names:
            raise ValidationError(f"{source}: line {i + 1}: the header [] names no agent")
        # blank every line outside the section, so that errors give the file's lines
        body = ["" if j <= i or j >= end else lines[j] for j in range(end)]
        out.append(_Section(names, "\n".join(body), i + 1))
    return out


def parse_list_file(
    text: str, n_phases: Mapping[str, int], *, source: str = "<text>"
) -> dict[str, DecisionList]:
    """Decision lists of every agent of ``n_phases`` (agent -> K, in the simulator's order)
    from the text of a list file (layout in the module docstring); ``source`` names the
    file in errors."""
    if not isinstance(text, str):
        raise TypeError(f"list-file text must be a str; got {type(text).__name__}")
    if not n_phases:
        raise ValidationError("n_phases must name at least one agent")
    agents = list(n_phases)
    owner: dict[str, _Section] = {}
    fallback: _Section | None = None
    for section in _sections(text, source):
        for name in section.names:
            if name == ALL_AGENTS:
                if fallback is not None:
                    raise ValidationError(
                        f"{source}: line {section.header_line}: a second [*] section "
                        f"(the first is at line {fallback.header_line})"
                    )
                fallback = section
                continue
            if name not in n_phases:
                raise ValidationError(
                    f"{source}: line {section.header_line}: unknown agent {name!r}; the "
                    f"simulator's agents are {agents}"
                )
            if name in owner:
                raise ValidationError(
                    f"{source}: line {section.header_line}: agent {name!r} already has the "
                    f"list of line {owner[name].header_line}"
                )
            owner[name] = section
    missing = [a for a in agents if a not in owner and fallback is None]
    if missing:
        raise ValidationError(
            f"{source}: no list for agents {missing} (name them in a section, or add a [*] "
            "section for every other agent)"
        )
    parsed: dict[tuple[int, int], DecisionList] = {}
    lists = {}
    for agent in agents:
        section: _Section = owner.get(agent) or fallback  # type: ignore[assignment]
        key = (id(section), int(n_phases[agent]))
        if key not in parsed:
            parsed[key] = _parse(section, int(n_phases[agent]), source, agent)
        lists[agent] = parsed[key]
    return lists


def _parse(section: _Section, k: int, source: str, agent: str) -> DecisionList:
    try:
        return parse_decision_list(section.text, k)
    except DecisionListSyntaxError as exc:
        where = f"{source}" + (f", section [{', '.join(section.names)}]" if section.header_line
                               else "")  # fmt: skip
        for_agent = f" (agent {agent}, {k} phases)" if section.names == (ALL_AGENTS,) else ""
        raise DecisionListSyntaxError(
            f"{where}{for_agent}: {exc.reason}", text=exc.text, token=exc.token,
            line=exc.line, column=exc.column,
        ) from None  # fmt: skip


def read_list_text(path: str | os.PathLike[str]) -> str:
    """The text of the list file at ``path`` (a missing or unreadable file is a
    ``ValidationError`` naming it)."""
    file = Path(path)
    try:
        return file.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise ValidationError(f"cannot read the decision-list file {str(file)!r}: {exc}") from exc


def read_list_file(
    path: str | os.PathLike[str], n_phases: Mapping[str, int]
) -> dict[str, DecisionList]:
    """:func:`parse_list_file` of the file at ``path``."""
    return parse_list_file(read_list_text(path), n_phases, source=str(path))
