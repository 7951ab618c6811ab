"""Demonstration data: the table of observed (state, action, next state) tuples.

Schema (one row per agent per time step; Parquet via pyarrow, CSV accepted on import):

=============  =======  ===================================================================
column         type     meaning
=============  =======  ===================================================================
``episode``    int64    episode (simulation run) index, >= 0
``step``       int64    time step within the episode, >= 0
``agent``      string   agent name, e.g. ``S1`` (integers in a CSV are read as names)
``state``      int64    local state index before acting, ``0 <= state < n_states``
``action``     int64    0-based action taken (action ``k`` = phase ``k + 1``), ``< n_actions``
``next_state`` int64    local state index after the step, ``0 <= next_state < n_states``
``source``     string   ``expert`` (the demonstrator's own choice) or ``exploration``
                        (an exploratory action, recorded only to estimate transitions)
``count_1``..  int64    optional raw counts: vehicles each phase would serve, >= 0,
``count_K``             consecutive from ``count_1`` (the traffic domain writes K = 4)
=============  =======  ===================================================================

Other columns are ignored. ``n_states`` / ``n_actions`` (default 81 / 4, the traffic
domain) are stored in the Parquet schema metadata under ``mairl.demonstrations`` and
can be overridden when reading. Validation stops at the first problem and names the
0-based data row and the column (for CSV also the file line, the header being line 1).
Every ``(episode, agent, step)`` must be unique. Writing is atomic.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path

import numpy as np
import pyarrow as pa

from mairl.data.atomic import atomic_path
from mairl.errors import ValidationError

INT_COLUMNS = ("episode", "step", "state", "action", "next_state")
REQUIRED_COLUMNS = ("episode", "step", "agent", "state", "action", "next_state", "source")
SOURCES = ("expert", "exploration")
METADATA_KEY = b"mairl.demonstrations"
SCHEMA_VERSION = 1
DEFAULT_N_STATES = 81
DEFAULT_N_ACTIONS = 4
_COUNT_RE = re.compile(r"^count_(\d+)$")


def _agent_key(name: str) -> tuple[str, int, str]:
    # natural order: S2 before S10
    m = re.match(r"^(\D*)(\d+)(.*)$", name)
    return (m.group(1), int(m.group(2)), m.group(3)) if m else (name, -1, "")


@dataclass(frozen=True)
class Demonstrations:
    """A validated demonstration table held as numpy columns, all of length ``T``.

    ``counts`` has shape ``(T, K)`` (``K = 0`` when the log has no count columns).
    Build one with :func:`from_columns`, :func:`read_demonstrations` or
    :func:`validate_table`; the constructor itself does not validate.
    """

    episode: np.ndarray
    step: np.ndarray
    agent: np.ndarray
    state: np.ndarray
    action: np.ndarray
    next_state: np.ndarray
    source: np.ndarray
    counts: np.ndarray
    n_states: int = DEFAULT_N_STATES
    n_actions: int = DEFAULT_N_ACTIONS
    extra: dict[str, object] = field(default_factory=dict, compare=False)

    def __len__(self) -> int:
        return int(self.state.shape[0])

    @property
    def agents(self) -> tuple[str, ...]:
        """Distinct agent names in natural order (``S1, S2, ..., S10``)."""
        return tuple(sorted((str(a) for a in np.unique(self.agent)), key=_agent_key))

    def _take(self, idx: np.ndarray) -> Demonstrations:
        return Demonstrations(
            self.episode[idx], self.step[idx], self.agent[idx], self.state[idx],
            self.action[idx], self.next_state[idx], self.source[idx], self.counts[idx],
            self.n_states, self.n_actions, dict(self.extra),
        )  # fmt: skip

    @cached_property
    def _rows_by_agent(self) -> dict[str, np.ndarray]:
        """Row indices of each agent, in table order (built once: a mask over the whole
        table per agent is quadratic on large grids)."""
        names, codes = np.unique(self.agent, return_inverse=True)
        order = np.argsort(codes, kind="stable")
        bounds = np.searchsorted(codes[order], np.arange(names.size + 1))
        return {str(n): order[bounds[i] : bounds[i + 1]] for i, n in enumerate(names)}

    def select(self, *, agent: str | None = None, source: str | None = None) -> Demonstrations:
        """Rows of one agent and/or one source, in table order."""
        if source is not None and source not in SOURCES:
            raise ValidationError(f"source must be one of {SOURCES}; got {source!r}")
        if agent is None:
            idx = np.arange(len(self))
        else:
            idx = self._rows_by_agent.get(str(agent), np.zeros(0, dtype=np.int64))
        if source is not None:
            idx = idx[self.source[idx] == source]
        return self._take(idx)

    def first(self, n: int, *, source: str | None = None) -> Demonstrations:
        """The first ``n`` rows of every agent (of ``source``, or of any source when
        ``None``), in (episode, step) order; the result keeps table order.

        An agent with fewer rows keeps all of them. Used to study how results
        change with the number of examples.
        """
        if n < 0:
            raise ValidationError(f"n must be >= 0; got {n}")
        if source is not None and source not in SOURCES:
            raise ValidationError(f"source must be one of {SOURCES}; got {source!r}")
        rows = np.arange(len(self)) if source is None else np.flatnonzero(self.source == source)
        # one stable sort by (agent, episode, step), then each row's rank within its agent
        # (a loop over agents with a full-table mask each was quadratic on large grids)
        _, codes = np.unique(self.agent[rows], return_inverse=True)
        order = np.lexsort((self.step[rows], self.episode[rows], codes))
        sorted_codes = codes[order]
        starts = np.flatnonzero(np.r_[True, sorted_codes[1:] != sorted_codes[:-1]])
        rank = np.arange(order.size) - np.repeat(starts, np.diff(np.r_[starts, order.size]))
        idx = np.sort(rows[order[rank < n]])
        return self._take(idx)

    def tuples(
        self, agent: str, *, source: str | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(states, actions, next_states)`` int64 arrays ``(T_i,)`` of one agent."""
        part = self.select(agent=agent, source=source)
        return part.state, part.action, part.next_state

    def to_table(self) -> pa.Table:
        """The Arrow table of this data, schema metadata included."""
        cols: dict[str, pa.Array] = {
            "episode": pa.array(self.episode, pa.int64()),
            "step": pa.array(self.step, pa.int64()),
            "agent": pa.array([str(a) for a in self.agent], pa.string()),
            "state": pa.array(self.state, pa.int64()),
            "action": pa.array(self.action, pa.int64()),
            "next_state": pa.array(self.next_state, pa.int64()),
            "source": pa.array([str(s) for s in self.source], pa.string()),
        }
        for k in range(self.counts.shape[1]):
            cols[f"count_{k + 1}"] = pa.array(self.counts[:, k], pa.int64())
        meta: dict[str, object] = {
            "version": SCHEMA_VERSION, "n_states": self.n_states, "n_actions": self.n_actions,
        }  # fmt: skip
        meta.update({k: v for k, v in self.extra.items() if k not in meta})
        return pa.table(cols).replace_schema_metadata({METADATA_KEY: json.dumps(meta).encode()})


def from_columns(
    *,
    episode: Iterable[int],
    step: Iterable[int],
    agent: Iterable[str],
    state: Iterable[int],
    action: Iterable[int],
    next_state: Iterable[int],
    source: Iterable[str],
    counts: np.ndarray | Sequence[Sequence[int]] | None = None,
    n_states: int = DEFAULT_N_STATES,
    n_actions: int = DEFAULT_N_ACTIONS,
    extra: dict[str, object] | None = None,
) -> Demonstrations:
    """Build validated :class:`Demonstrations` from per-column sequences.

    ``counts`` is ``(T, K)`` or ``None`` for no count columns.
    """
    cols: dict[str, object] = {
        "episode": list(episode), "step": list(step), "agent": [str(a) for a in agent],
        "state": list(state), "action": list(action), "next_state": list(next_state),
        "source": list(source),
    }  # fmt: skip
    if counts is not None:
        c = np.asarray(counts)
        if c.ndim != 2 or c.shape[0] != len(cols["state"]):  # type: ignore[arg-type]
            raise ValidationError(
                f"counts must have shape (T, K) with T = {len(cols['state'])}; "  # type: ignore[arg-type]
                f"got shape {c.shape}"
            )
        for k in range(c.shape[1]):
            cols[f"count_{k + 1}"] = c[:, k].tolist()
    lengths = {name: len(v) for name, v in cols.items()}  # type: ignore[arg-type]
    if len(set(lengths.values())) > 1:
        raise ValidationError(f"columns must have equal lengths; got {lengths}")
    try:
        table = pa.table(cols)
    except (pa.ArrowInvalid, pa.ArrowTypeError) as exc:
        raise ValidationError(f"cannot build the demonstration table: {exc}") from exc
    demos = validate_table(table, n_states=n_states, n_actions=n_actions)
    if extra:
        demos.extra.update(extra)
    return demos


def concat(parts: Sequence[Demonstrations]) -> Demonstrations:
    """Concatenate demonstration tables with the same sizes and count columns."""
    if not parts:
        raise ValidationError("concat needs at least one Demonstrations table")
    first = parts[0]
    for p in parts[1:]:
        if (p.n_states, p.n_actions, p.counts.shape[1]) != (
            first.n_states, first.n_actions, first.counts.shape[1],
        ):  # fmt: skip
            raise ValidationError(
                "cannot concatenate demonstrations with different (n_states, n_actions, K): "
                f"{(first.n_states, first.n_actions, first.counts.shape[1])} vs "
                f"{(p.n_states, p.n_actions, p.counts.shape[1])}"
            )
    cat = {
        name: np.concatenate([getattr(p, name) for p in parts])
        for name in ("episode", "step", "agent", "state", "action", "next_state", "source")
    }
    counts = np.concatenate([p.counts for p in parts], axis=0)
    merged = Demonstrations(**cat, counts=counts, n_states=first.n_states,
                            n_actions=first.n_actions, extra=dict(first.extra))  # fmt: skip
    _check_unique_keys(merged, line_offset=None)
    return merged


# --- validation -------------------------------------------------------------------------


def _where(row: int, line_offset: int | None) -> str:
    return f"row {row}" + (f" (file line {row + line_offset})" if line_offset is not None else "")


def _int_column(table: pa.Table, name: str, line_offset: int | None) -> np.ndarray:
    col = table.column(name).combine_chunks()
    typ = col.type
    if col.null_count:
        row = int(np.flatnonzero(np.asarray(col.is_null()))[0])
        raise ValidationError(f"{_where(row, line_offset)}, column '{name}': missing value")
    if pa.types.is_integer(typ):
        return np.asarray(col.to_numpy(), dtype=np.int64)
    if pa.types.is_floating(typ):
        vals = np.asarray(col.to_numpy(), dtype=np.float64)
        bad = np.flatnonzero(~np.isfinite(vals) | (vals != np.round(vals)))
        if bad.size:
            row = int(bad[0])
            value = float(vals[row])
            raise ValidationError(
                f"{_where(row, line_offset)}, column '{name}': {value!r} is not an integer"
            )
        return vals.astype(np.int64)
    if pa.types.is_string(typ) or pa.types.is_large_string(typ):
        out = np.empty(len(col), dtype=np.int64)
        for row, text in enumerate(col.to_pylist()):
            try:
                out[row] = int(text.strip())
            except ValueError:
                raise ValidationError(
                    f"{_where(row, line_offset)}, column '{name}': {text!r} is not an integer"
                ) from None
        return out
    raise ValidationError(f"column '{name}' has type {typ}; expected integers")


def _str_column(table: pa.Table, name: str, line_offset: int | None) -> np.ndarray:
    col = table.column(name).combine_chunks()
    if not (pa.types.is_string(col.type) or pa.types.is_large_string(col.type)
            or pa.types.is_integer(col.type)):  # fmt: skip
        raise ValidationError(f"column '{name}' has type {col.type}; expected strings")
    values = col.to_pylist()
    for row, v in enumerate(values):
        if v is None or str(v).strip() == "":
            raise ValidationError(f"{_where(row, line_offset)}, column '{name}': missing value")
    return np.array([str(v).strip() for v in values], dtype=object)


def _check_range(
    values: np.ndarray, name: str, low: int, high: int | None, line_offset: int | None
) -> None:
    bad = values < low if high is None else (values < low) | (values >= high)
    if np.any(bad):
        row = int(np.flatnonzero(bad)[0])
        allowed = f">= {low}" if high is None else f"in {low}..{high - 1}"
        raise ValidationError(
            f"{_where(row, line_offset)}, column '{name}': {int(values[row])} is out of range "
            f"(must be {allowed})"
        )


def _check_unique_keys(demos: Demonstrations, line_offset: int | None) -> None:
    if len(demos) < 2:
        return
    _, agent_codes = np.unique(demos.agent.astype(str), return_inverse=True)
    order = np.lexsort((demos.step, agent_codes, demos.episode))
    keys = np.stack([demos.episode[order], agent_codes[order], demos.step[order]], axis=1)
    dup = np.flatnonzero(np.all(keys[1:] == keys[:-1], axis=1))
    if dup.size:
        row = int(max(order[dup[0]], order[dup[0] + 1]))
        raise ValidationError(
            f"{_where(row, line_offset)}: duplicate (episode, agent, step) = "
            f"({demos.episode[row]}, {demos.agent[row]}, {demos.step[row]})"
        )


def _count_columns(names: Sequence[str]) -> list[str]:
    numbers = sorted(int(m.group(1)) for n in names if (m := _COUNT_RE.match(n)))
    if numbers != list(range(1, len(numbers) + 1)):
        raise ValidationError(
            f"count columns must be count_1..count_K without gaps; got "
            f"{['count_' + str(k) for k in numbers]}"
        )
    return [f"count_{k}" for k in numbers]


def validate_table(
    table: pa.Table,
    *,
    n_states: int | None = None,
    n_actions: int | None = None,
    line_offset: int | None = None,
) -> Demonstrations:
    """Check an Arrow table against the schema and return :class:`Demonstrations`.

    ``n_states`` / ``n_actions`` default to the table's metadata, then to 81 / 4.
    ``line_offset`` (2 for a CSV with a header) adds file lines to error messages.
    Raises ``ValidationError`` naming the first bad row and column.
    """
    meta: dict[str, object] = {}
    raw_meta = (table.schema.metadata or {}).get(METADATA_KEY)
    if raw_meta:
        try:
            meta = json.loads(raw_meta)
        except ValueError as exc:
            raise ValidationError(f"unreadable {METADATA_KEY.decode()} metadata: {exc}") from exc
    if n_states is None:
        n_states = int(meta.get("n_states", DEFAULT_N_STATES))  # type: ignore[call-overload]
    if n_actions is None:
        n_actions = int(meta.get("n_actions", DEFAULT_N_ACTIONS))  # type: ignore[call-overload]
    if n_states < 1 or n_actions < 1:
        raise ValidationError(f"n_states and n_actions must be >= 1; got {n_states}, {n_actions}")
    missing = [c for c in REQUIRED_COLUMNS if c not in table.column_names]
    if missing:
        raise ValidationError(f"missing column(s) {missing}; found columns {table.column_names}")
    if table.num_rows == 0:
        raise ValidationError("the demonstration table has no rows")
    ints = {name: _int_column(table, name, line_offset) for name in INT_COLUMNS}
    agent = _str_column(table, "agent", line_offset)
    source = _str_column(table, "source", line_offset)
    count_names = _count_columns(table.column_names)
    counts = np.zeros((table.num_rows, len(count_names)), dtype=np.int64)
    for k, name in enumerate(count_names):
        counts[:, k] = _int_column(table, name, line_offset)
    _check_range(ints["episode"], "episode", 0, None, line_offset)
    _check_range(ints["step"], "step", 0, None, line_offset)
    _check_range(ints["state"], "state", 0, n_states, line_offset)
    _check_range(ints["action"], "action", 0, n_actions, line_offset)
    _check_range(ints["next_state"], "next_state", 0, n_states, line_offset)
    for k, name in enumerate(count_names):
        _check_range(counts[:, k], name, 0, None, line_offset)
    bad_source = np.flatnonzero(~np.isin(source.astype(str), SOURCES))
    if bad_source.size:
        row = int(bad_source[0])
        raise ValidationError(
            f"{_where(row, line_offset)}, column 'source': {source[row]!r} is not one of {SOURCES}"
        )
    extra = {k: v for k, v in meta.items() if k not in ("version", "n_states", "n_actions")}
    demos = Demonstrations(
        **ints, agent=agent, source=source, counts=counts,
        n_states=n_states, n_actions=n_actions, extra=extra,
    )  # fmt: skip
    _check_unique_keys(demos, line_offset)
    return demos


# --- files ------------------------------------------------------------------------------


def write_demonstrations(path: str | os.PathLike[str], demos: Demonstrations) -> Path:
    """Write ``demos`` to ``path`` atomically: Parquet, or CSV if the name ends in ``.csv``."""
    target = Path(path)
    table = demos.to_table()
    with atomic_path(target) as tmp:
        if target.suffix.lower() == ".csv":
            import pyarrow.csv as pacsv

            pacsv.write_csv(table, tmp)
        else:
            import pyarrow.parquet as pq

            pq.write_table(table, tmp)
    return target


def read_demonstrations(
    path: str | os.PathLike[str], *, n_states: int | None = None, n_actions: int | None = None
) -> Demonstrations:
    """Read and validate a Parquet or CSV (``.csv``) demonstration file.

    Raises ``ValidationError`` for an empty, unreadable or invalid file, naming the
    first bad row and column; ``FileNotFoundError`` if ``path`` does not exist.
    """
    source = Path(path)
    if not source.exists():
        raise FileNotFoundError(f"demonstration file not found: {source}")
    if source.stat().st_size == 0:
        raise ValidationError(f"{source} is empty")
    if source.suffix.lower() == ".csv":
        return read_csv(source, n_states=n_states, n_actions=n_actions)
    import pyarrow.parquet as pq

    try:
        table = pq.read_table(source)
    except (pa.ArrowInvalid, OSError) as exc:
        raise ValidationError(f"{source} is not a readable Parquet file: {exc}") from exc
    try:
        return validate_table(table, n_states=n_states, n_actions=n_actions)
    except ValidationError as exc:
        raise ValidationError(f"{source}: {exc}") from exc


def read_csv(
    path: str | os.PathLike[str], *, n_states: int | None = None, n_actions: int | None = None
) -> Demonstrations:
    """Import a CSV log with a header row in the schema above (see module docstring)."""
    import pyarrow.csv as pacsv

    source = Path(path)
    if source.stat().st_size == 0:
        raise ValidationError(f"{source} is empty")
    # agent and source stay text even when they look numeric
    convert = pacsv.ConvertOptions(column_types={"agent": pa.string(), "source": pa.string()})
    try:
        table = pacsv.read_csv(source, convert_options=convert)
    except pa.ArrowInvalid as exc:
        raise ValidationError(f"{source} is not a readable CSV file: {exc}") from exc
    try:
        return validate_table(table, n_states=n_states, n_actions=n_actions, line_offset=2)
    except ValidationError as exc:
        raise ValidationError(f"{source}: {exc}") from exc
