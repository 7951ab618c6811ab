"""Demonstration data: the table of observed (state, action, next state) tuples.

Schema (one row per agent per time step; Parquet via pyarrow, CSV accepted on import):

=============  =======  ===================================================================
column         type     meaning
=============  =======  ===================================================================
``episode``    int64    optional: episode (simulation run) index, >= 0; absent = 0
``step``       int64    optional: time step within the episode, >= 0; absent = the row's
                        place among its agent's rows of the episode (0, 1, 2, ...)
``agent``      string   agent name, e.g. ``S1`` (integers in a CSV are read as names)
``state``      int64    local state index before acting, ``0 <= state < n_states`` (of
                        the row's agent)
``action``     int64    0-based action taken (action ``k`` = phase ``k + 1``), ``< n_actions``
``next_state`` int64    local state index after the step, ``0 <= next_state < n_states``
``source``     string   optional: ``expert`` (the demonstrator's own choice) or
                        ``exploration`` (an exploratory action, recorded only to estimate
                        transitions); absent = every row ``expert``
``blocked``    bool     optional: the agent could not act on its choice at this decision
                        (a SUMO light in yellow or within its minimum green); absent = never
``count_1``..  int64    optional raw counts: vehicles each phase would serve, >= 0,
``count_K``             consecutive from ``count_1`` (the traffic domain writes K = 4)
=============  =======  ===================================================================

So the minimal table, e.g. a log recorded outside mairl, is ``agent, state, action,
next_state`` in the order the decisions were taken (``docs/guide/experts.md``, "Recorded
logs"); mairl writes every column. Other columns are ignored. Agents may differ in size
(a SUMO light with K green phases has ``3^K`` states and K actions): ``n_states`` /
``n_actions`` are one number for every agent (default 81 / 4, the built-in grid) or a
mapping agent -> number. They are stored in
the Parquet schema metadata under ``mairl.demonstrations`` (a number, or an object keyed by
agent) and can be given when reading (a CSV has no metadata). Validation stops at the first
problem and names the 0-based data row and the column (for CSV also the file line, the
header being line 1). Every ``(episode, agent, step)`` must be unique. Writing is atomic.

In memory the table is compact: agents and sources are integer codes
(``agent_index`` into ``agent_names``, ``source_index`` into :data:`SOURCES`), and each
integer column has the smallest dtype that holds its range (``uint8`` states on the
traffic grid), so a 32 x 32 grid's 16 M rows per run take ~17 bytes each, not ~100.
Cast to ``int64`` before arithmetic that can leave that range (:meth:`Demonstrations.tuples`
already returns ``int64``). The file format is unchanged (int64 and string columns).
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from functools import cached_property

import numpy as np
import pyarrow as pa

from mairl.data.columns import (
    agent_key,
    bool_column,
    check_unique_keys,
    code_column,
    compact_int,
    count_columns,
    int_column,
    where,
)
from mairl.data.sizes import AgentSizes
from mairl.errors import ValidationError

INT_COLUMNS = ("episode", "step", "state", "action", "next_state")
REQUIRED_COLUMNS = ("episode", "step", "agent", "state", "action", "next_state", "source")
# what a table must have; the other columns of REQUIRED_COLUMNS take their defaults
MINIMAL_COLUMNS = ("agent", "state", "action", "next_state")
SOURCES = ("expert", "exploration")
METADATA_KEY = b"mairl.demonstrations"
SCHEMA_VERSION = 1
DEFAULT_N_STATES = 81
DEFAULT_N_ACTIONS = 4
MAX_SIZE = 2**31 - 1  # states and actions are indexed by int32 in the learners' tables
_EMPTY_ROWS = np.zeros(0, dtype=np.int64)

Sizes = int | Mapping[str, int]
"""Per-agent sizes: one number for every agent, or a mapping agent -> number."""


def sizes_for(
    names: Sequence[str], sizes: Sizes | None, default: int, what: str
) -> tuple[int, ...]:
    """``sizes`` (one number, a mapping agent -> number, or None for ``default``) as one
    positive int per name, in the order of ``names``."""
    if sizes is None:
        sizes = default
    if isinstance(sizes, Mapping):
        missing = [n for n in names if n not in sizes]
        if missing:
            raise ValidationError(
                f"{what} lacks agents {missing[:10]}; it has {sorted(sizes)[:10]}"
            )
        values = [sizes[n] for n in names]
    else:
        values = [sizes] * len(names)
    for name, v in zip(names, values, strict=True):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or not 1 <= v <= MAX_SIZE:
            raise ValidationError(
                f"{what} of agent {name!r} must be an integer in 1..{MAX_SIZE}; got {v!r}"
            )
    return tuple(int(v) for v in values)


@dataclass(frozen=True, eq=False)
class Demonstrations(AgentSizes):
    """A validated demonstration table held as numpy columns, all of length ``T``.

    ``agent_index`` ``(T,)`` codes into ``agent_names`` (unique, natural order);
    ``source_index`` ``(T,)`` codes into :data:`SOURCES` (0 expert, 1 exploration);
    ``blocked`` ``(T,)`` bool; ``counts`` has shape ``(T, K)`` (``K = 0`` when the log has
    no count columns); ``state_counts`` / ``action_counts`` one size per name of
    ``agent_names``. Build one with :func:`from_columns`, :func:`from_arrays`,
    :func:`read_demonstrations` or :func:`validate_table`; the constructor does not validate.
    """

    episode: np.ndarray
    step: np.ndarray
    agent_index: np.ndarray
    state: np.ndarray
    action: np.ndarray
    next_state: np.ndarray
    source_index: np.ndarray
    counts: np.ndarray
    agent_names: tuple[str, ...]
    state_counts: tuple[int, ...]
    action_counts: tuple[int, ...]
    blocked: np.ndarray
    extra: dict[str, object] = field(default_factory=dict)

    def __len__(self) -> int:
        return int(self.state.shape[0])

    def n_states_of(self, agent: str) -> int:
        return self.state_counts[self._known(agent)]

    def n_actions_of(self, agent: str) -> int:
        return self.action_counts[self._known(agent)]

    def sizes(self) -> dict[str, tuple[int, int]]:
        """agent -> ``(n_states, n_actions)`` for the agents present (``agents`` order)."""
        return {a: (self.n_states_of(a), self.n_actions_of(a)) for a in self.agents}

    def _known(self, agent: str) -> int:
        code = self._code(agent)
        if code is None:
            raise ValidationError(f"no agent {agent!r}; agents are {list(self.agent_names)[:10]}")
        return code

    @property
    def agent(self) -> np.ndarray:
        """``(T,)`` agent names (object array, built on each access: prefer ``agent_index``)."""
        return np.asarray(self.agent_names, dtype=object)[self.agent_index]

    @property
    def source(self) -> np.ndarray:
        """``(T,)`` source names (object array, built on each access: prefer ``is_expert``)."""
        return np.asarray(SOURCES, dtype=object)[self.source_index]

    @property
    def is_expert(self) -> np.ndarray:
        """``(T,)`` bool: the row is the demonstrator's own choice."""
        return self.source_index == 0

    @cached_property
    def agents(self) -> tuple[str, ...]:
        """Distinct agent names in natural order (``S1, S2, ..., S10``)."""
        present = np.bincount(self.agent_index, minlength=len(self.agent_names)) > 0
        return tuple(n for n, p in zip(self.agent_names, present, strict=True) if p)

    def _take(self, idx: np.ndarray) -> Demonstrations:
        return Demonstrations(
            self.episode[idx], self.step[idx], self.agent_index[idx], self.state[idx],
            self.action[idx], self.next_state[idx], self.source_index[idx], self.counts[idx],
            self.agent_names, self.state_counts, self.action_counts, self.blocked[idx],
            dict(self.extra),
        )  # fmt: skip

    @cached_property
    def _grouped(self) -> tuple[np.ndarray, np.ndarray]:
        """Rows grouped by agent code (table order within each) and the group bounds
        ``(len(agent_names) + 1,)``: built once, a mask per agent is quadratic on big grids."""
        order = np.argsort(self.agent_index, kind="stable")
        if order.size < 2**31:
            order = order.astype(np.int32)
        sizes = np.bincount(self.agent_index, minlength=len(self.agent_names))
        return order, np.concatenate([[0], np.cumsum(sizes)])

    @cached_property
    def _time_ordered(self) -> bool:
        """Rows are in (episode, step) order (as recorded), so table order is time order."""
        e = self.episode.astype(np.int64)
        s = self.step.astype(np.int64)
        de, ds = np.diff(e), np.diff(s)
        return bool(np.all((de > 0) | ((de == 0) & (ds >= 0))))

    @cached_property
    def _rank_in_agent(self) -> np.ndarray:
        """``(T,)`` each row's position among its agent's rows, in table order."""
        order, bounds = self._grouped
        sizes = np.diff(bounds)
        rank = np.empty(len(self), dtype=compact_int(sizes, None).dtype)
        rank[order] = np.arange(order.size) - np.repeat(bounds[:-1], sizes)
        return rank

    def _code(self, agent: str) -> int | None:
        try:
            return self.agent_names.index(str(agent))
        except ValueError:
            return None

    def rows_of(self, agent: str, *, source: str | None = None) -> np.ndarray:
        """Row indices of one agent (optionally one source), in table order."""
        if source is not None and source not in SOURCES:
            raise ValidationError(f"source must be one of {SOURCES}; got {source!r}")
        code = self._code(agent)
        if code is None:
            return _EMPTY_ROWS
        order, bounds = self._grouped
        idx = order[bounds[code] : bounds[code + 1]]
        if source is not None:
            idx = idx[self.source_index[idx] == SOURCES.index(source)]
        return idx

    def select(self, *, agent: str | None = None, source: str | None = None) -> Demonstrations:
        """Rows of one agent and/or one source, in table order."""
        if source is not None and source not in SOURCES:
            raise ValidationError(f"source must be one of {SOURCES}; got {source!r}")
        if agent is not None:
            return self._take(self.rows_of(agent, source=source))
        if source is None:
            return self._take(np.arange(len(self)))
        return self._take(np.flatnonzero(self.source_index == SOURCES.index(source)))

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
        if source is None and self._time_ordered:
            # table order is time order: each row's rank within its agent, built once
            rank = self._rank_in_agent
            if n > rank.max():
                return self  # every row is kept: no copy (the table is immutable)
            return self._take(np.flatnonzero(rank < n))
        if source is None:
            rows = np.arange(len(self))
        else:
            rows = np.flatnonzero(self.source_index == SOURCES.index(source))
        codes = self.agent_index[rows]
        sizes = np.bincount(codes, minlength=len(self.agent_names))
        if self._time_ordered:
            # table order is time order: one stable grouping gives each row's rank
            order = np.argsort(codes, kind="stable")
        else:
            order = np.lexsort((self.step[rows], self.episode[rows], codes))
        starts = np.concatenate([[0], np.cumsum(sizes)[:-1]])
        rank_sorted = np.arange(order.size) - starts[codes[order]]
        return self._take(np.sort(rows[order[rank_sorted < n]]))

    def tuples(
        self, agent: str, *, source: str | None = None
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(states, actions, next_states)`` int64 arrays ``(T_i,)`` of one agent."""
        idx = self.rows_of(agent, source=source)
        return (
            self.state[idx].astype(np.int64),
            self.action[idx].astype(np.int64),
            self.next_state[idx].astype(np.int64),
        )

    def aligned_steps(self, agents: Sequence[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Joint steps of ``agents``: ``(state, action, next_state)``, each ``(T, G)`` (in the
        table's compact integer dtypes; cast before arithmetic).

        Rows are aligned by (episode, step); steps some agent lacks are dropped; steps come
        in (episode, step) order. One pass over the table (no per-agent key sets).
        """
        codes = []
        for agent in agents:
            code = self.agent_names.index(agent) if agent in self.agent_names else -1
            if code < 0 or self.rows_of(agent).size == 0:
                raise ValidationError(f"no demonstrations of agent {agent!r} to warm-start from")
            codes.append(code)
        column = np.full(len(self.agent_names), -1, dtype=np.int64)
        column[codes] = np.arange(len(codes))
        col = column[self.agent_index]
        mine = np.flatnonzero(col >= 0)
        key = self.episode[mine].astype(np.int64) * (int(self.step.max()) + 1) + self.step[mine]
        if self._time_ordered:
            fresh = np.r_[True, key[1:] != key[:-1]]  # keys already sorted: no np.unique sort
            slot, n_keys = np.cumsum(fresh) - 1, int(fresh.sum())
        else:
            uniq, slot = np.unique(key, return_inverse=True)
            n_keys = uniq.size
        rows = np.full((n_keys, len(codes)), -1, dtype=np.int64)
        rows[slot, col[mine]] = mine
        rows = rows[np.all(rows >= 0, axis=1)]
        return self.state[rows], self.action[rows], self.next_state[rows]

    def to_table(self) -> pa.Table:
        """The Arrow table of this data (int64 and string columns), schema metadata included."""
        names = pa.array(list(self.agent_names), pa.string())
        agent = pa.DictionaryArray.from_arrays(pa.array(self.agent_index.astype(np.int32)), names)
        source = pa.DictionaryArray.from_arrays(
            pa.array(self.source_index.astype(np.int32)), pa.array(list(SOURCES), pa.string())
        )
        cols: dict[str, pa.Array] = {
            "episode": pa.array(self.episode.astype(np.int64), pa.int64()),
            "step": pa.array(self.step.astype(np.int64), pa.int64()),
            "agent": agent.dictionary_decode(),
            "state": pa.array(self.state.astype(np.int64), pa.int64()),
            "action": pa.array(self.action.astype(np.int64), pa.int64()),
            "next_state": pa.array(self.next_state.astype(np.int64), pa.int64()),
            "source": source.dictionary_decode(),
        }
        if self.blocked.any():
            cols["blocked"] = pa.array(self.blocked, pa.bool_())
        for k in range(self.counts.shape[1]):
            cols[f"count_{k + 1}"] = pa.array(self.counts[:, k].astype(np.int64), pa.int64())
        meta: dict[str, object] = {
            "version": SCHEMA_VERSION,
            "n_states": self._sizes_json(self.state_counts),
            "n_actions": self._sizes_json(self.action_counts),
        }
        meta.update({k: v for k, v in self.extra.items() if k not in meta})
        return pa.table(cols).replace_schema_metadata({METADATA_KEY: json.dumps(meta).encode()})

    def _sizes_json(self, counts: tuple[int, ...]) -> int | dict[str, int]:
        """One number when every agent shares it (the built-in grid), else agent -> number."""
        if len(set(counts)) == 1:
            return counts[0]
        return dict(zip(self.agent_names, counts, strict=True))


def _natural_names(names: Iterable[str]) -> tuple[str, ...]:
    return tuple(sorted(set(names), key=agent_key))


def from_arrays(
    *,
    episode: np.ndarray,
    step: np.ndarray,
    agent_index: np.ndarray,
    agent_names: Sequence[str],
    state: np.ndarray,
    action: np.ndarray,
    next_state: np.ndarray,
    expert: np.ndarray,
    counts: np.ndarray | None = None,
    blocked: np.ndarray | None = None,
    n_states: Sizes = DEFAULT_N_STATES,
    n_actions: Sizes = DEFAULT_N_ACTIONS,
    extra: dict[str, object] | None = None,
) -> Demonstrations:
    """Validated :class:`Demonstrations` from integer arrays ``(T,)`` (the fast constructor).

    ``agent_index`` codes into ``agent_names``; ``expert`` is bool (``False`` =
    exploration); ``blocked`` bool or None (never); ``counts`` ``(T, K)`` or ``None``;
    ``n_states`` / ``n_actions`` one number or a mapping over ``agent_names``. Names are
    re-coded into natural order.
    """
    names = [str(a) for a in agent_names]
    if len(set(names)) != len(names) or not names:
        raise ValidationError(f"agent_names must be unique and non-empty; got {names[:10]}")
    cols = {
        "episode": np.asarray(episode), "step": np.asarray(step), "state": np.asarray(state),
        "action": np.asarray(action), "next_state": np.asarray(next_state),
    }  # fmt: skip
    codes = np.asarray(agent_index)
    flags = np.asarray(expert)
    t = codes.shape[0] if codes.ndim == 1 else -1
    shapes = {k: v.shape for k, v in {**cols, "agent_index": codes, "expert": flags}.items()}
    if t < 1 or any(s != (t,) for s in shapes.values()):
        raise ValidationError(f"columns must be non-empty with equal shapes (T,); got {shapes}")
    for name, arr in {**cols, "agent_index": codes}.items():
        if arr.dtype.kind not in "iu":
            raise ValidationError(f"column '{name}' must hold integers; got dtype {arr.dtype}")
    if flags.dtype != np.bool_:
        raise ValidationError(f"expert must be a bool array; got dtype {flags.dtype}")
    stuck = np.zeros(t, dtype=bool) if blocked is None else np.asarray(blocked)
    if stuck.shape != (t,) or stuck.dtype != np.bool_:
        raise ValidationError(
            f"blocked must be a bool array of shape ({t},); got {stuck.dtype}, shape {stuck.shape}"
        )
    c = np.zeros((t, 0), dtype=np.uint8) if counts is None else np.asarray(counts)
    if c.ndim != 2 or c.shape[0] != t or (c.size and c.dtype.kind not in "iu"):
        raise ValidationError(f"counts must be integers of shape ({t}, K); got shape {c.shape}")
    _check_range(codes, "agent_index", 0, len(names), None)
    natural = _natural_names(names)
    remap = np.array([natural.index(n) for n in names], dtype=np.int64)
    n_s = sizes_for(natural, _keyed(n_states, names), DEFAULT_N_STATES, "n_states")
    n_a = sizes_for(natural, _keyed(n_actions, names), DEFAULT_N_ACTIONS, "n_actions")
    agent = remap[codes]
    _check_columns(cols, agent, natural, n_s, n_a, None)
    for k in range(c.shape[1]):
        _check_range(c[:, k], f"count_{k + 1}", 0, None, None)
    out = {name: compact_int(arr, _bound(name, n_s, n_a)) for name, arr in cols.items()}
    demos = Demonstrations(
        **out, agent_index=compact_int(agent, len(natural)),
        source_index=(~flags).astype(np.uint8), counts=compact_int(c, None),
        agent_names=natural, state_counts=n_s, action_counts=n_a, blocked=stuck,
        extra=dict(extra or {}),
    )  # fmt: skip
    check_unique_keys(demos.episode, demos.step, demos.agent_index, demos.agent_names, None)
    return demos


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
    blocked: Iterable[bool] | None = None,
    n_states: Sizes = DEFAULT_N_STATES,
    n_actions: Sizes = DEFAULT_N_ACTIONS,
    extra: dict[str, object] | None = None,
) -> Demonstrations:
    """Build validated :class:`Demonstrations` from per-column sequences.

    ``counts`` is ``(T, K)`` or ``None`` for no count columns; ``blocked`` flags or None.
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
    if blocked is not None:
        cols["blocked"] = [bool(b) for b in blocked]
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
    """Concatenate demonstration tables whose shared agents have the same sizes and whose
    count columns agree."""
    if not parts:
        raise ValidationError("concat needs at least one Demonstrations table")
    first = parts[0]
    sizes: dict[str, tuple[int, int]] = {}
    for p in parts:
        if p.counts.shape[1] != first.counts.shape[1]:
            raise ValidationError(
                f"cannot concatenate demonstrations with {first.counts.shape[1]} and "
                f"{p.counts.shape[1]} count columns"
            )
        for name, n, a in zip(p.agent_names, p.state_counts, p.action_counts, strict=True):
            if sizes.setdefault(name, (n, a)) != (n, a):
                raise ValidationError(
                    f"cannot concatenate demonstrations where agent {name!r} has "
                    f"(n_states, n_actions) {sizes[name]} and {(n, a)}"
                )
    names = _natural_names(n for p in parts for n in p.agent_names)
    codes = []
    for p in parts:
        remap = np.array([names.index(n) for n in p.agent_names], dtype=np.int64)
        codes.append(remap[p.agent_index])
    cat = {
        name: np.concatenate([getattr(p, name) for p in parts])
        for name in ("episode", "step", "state", "action", "next_state", "source_index")
    }
    counts = np.concatenate([p.counts for p in parts], axis=0)
    merged = Demonstrations(**cat, agent_index=compact_int(np.concatenate(codes), len(names)),
                            counts=counts, agent_names=names,
                            state_counts=tuple(sizes[n][0] for n in names),
                            action_counts=tuple(sizes[n][1] for n in names),
                            blocked=np.concatenate([p.blocked for p in parts]),
                            extra=dict(first.extra))  # fmt: skip
    check_unique_keys(merged.episode, merged.step, merged.agent_index, merged.agent_names, None)
    return merged


# --- validation -------------------------------------------------------------------------


def _check_range(
    values: np.ndarray, name: str, low: int, high: int | None, line_offset: int | None
) -> None:
    if values.size == 0:
        return
    lo, hi = values.min(), values.max()
    if lo >= low and (high is None or hi < high):
        return  # the common case: two reductions instead of a full boolean mask
    bad = values < low if high is None else (values < low) | (values >= high)
    row = int(np.flatnonzero(bad)[0])
    allowed = f">= {low}" if high is None else f"in {low}..{high - 1}"
    raise ValidationError(
        f"{where(row, line_offset)}, column '{name}': {int(values[row])} is out of range "
        f"(must be {allowed})"
    )


def _keyed(sizes: Sizes | None, names: Sequence[str]) -> Sizes | None:
    """A mapping's keys as the names' text (names may have been given as numbers)."""
    if isinstance(sizes, Mapping):
        return {str(k): v for k, v in sizes.items()}
    return sizes


def _bound(name: str, n_s: tuple[int, ...], n_a: tuple[int, ...]) -> int | None:
    """The exclusive upper bound of an integer column over every agent (for its dtype)."""
    return {"state": max(n_s), "next_state": max(n_s), "action": max(n_a)}.get(name)


def _check_columns(
    ints: Mapping[str, np.ndarray],
    agent: np.ndarray,
    names: Sequence[str],
    n_s: tuple[int, ...],
    n_a: tuple[int, ...],
    line_offset: int | None,
) -> None:
    """Range checks of the integer columns; states and actions against the row's agent."""
    _check_range(ints["episode"], "episode", 0, None, line_offset)
    _check_range(ints["step"], "step", 0, None, line_offset)
    for name, sizes in (("state", n_s), ("action", n_a), ("next_state", n_s)):
        _check_range(ints[name], name, 0, max(sizes), line_offset)
        if len(set(sizes)) > 1:  # ragged: each row against its own agent's size
            high = np.asarray(sizes, dtype=np.int64)[agent]
            bad = np.flatnonzero(ints[name] >= high)
            if bad.size:
                row = int(bad[0])
                raise ValidationError(
                    f"{where(row, line_offset)}, column '{name}': {int(ints[name][row])} is out "
                    f"of range (must be in 0..{int(high[row]) - 1} for agent "
                    f"{names[int(agent[row])]!r})"
                )


def _meta_sizes(value: object, what: str) -> Sizes | None:
    """A size from the file metadata: a number or an object agent -> number."""
    if value is None:
        return None
    if isinstance(value, Mapping):
        return {str(k): v for k, v in value.items()}  # type: ignore[misc]
    if isinstance(value, bool) or not isinstance(value, int):
        raise ValidationError(f"metadata {what} must be a number or an object; got {value!r}")
    return value


def _check_against_metadata(
    given: Mapping[str, Sizes | None],
    meta: Mapping[str, object],
    names: Sequence[str],
    sizes: Mapping[str, tuple[int, ...]],
) -> None:
    """A size the caller gives may not exceed what the table's own metadata records: the
    states beyond it cannot occur, and would only make every program larger (a smaller
    size is caught by the rows' ranges, naming the first row beyond it)."""
    for what, value in given.items():
        recorded = _meta_sizes(meta.get(what), what)
        if value is None or recorded is None:
            continue
        own = sizes_for(names, recorded, 1, f"metadata {what}")
        for name, mine, theirs in zip(names, sizes[what], own, strict=True):
            if mine > theirs:
                raise ValidationError(
                    f"{what} {mine} of agent {name!r} exceeds the {theirs} the file's "
                    f"metadata records; omit it to use the file's own"
                )


def _with_defaults(table: pa.Table, line_offset: int | None) -> pa.Table:
    """The optional columns filled in: episode 0, source ``expert``, and step the row's
    place among its agent's rows of the episode (the rows in the order decided)."""
    n = table.num_rows
    if "episode" not in table.column_names:
        table = table.append_column("episode", pa.array(np.zeros(n, np.int64)))
    if "source" not in table.column_names:
        table = table.append_column("source", pa.array(np.repeat("expert", n)))
    if "step" not in table.column_names:
        episode = int_column(table, "episode", line_offset)
        codes, names = code_column(table, "agent", line_offset)
        _check_range(episode, "episode", 0, None, line_offset)
        group = episode * len(names) + codes
        order = np.argsort(group, kind="stable")
        sorted_group = group[order]
        starts = np.flatnonzero(np.r_[True, sorted_group[1:] != sorted_group[:-1]])
        place = np.arange(n) - np.repeat(starts, np.diff(np.r_[starts, n]))
        step = np.empty(n, np.int64)
        step[order] = place
        table = table.append_column("step", pa.array(step))
    return table


def validate_table(
    table: pa.Table,
    *,
    n_states: Sizes | None = None,
    n_actions: Sizes | None = None,
    line_offset: int | None = None,
) -> Demonstrations:
    """Check an Arrow table against the schema and return :class:`Demonstrations`.

    ``n_states`` / ``n_actions`` (one number or agent -> number) default to the table's
    metadata, then to 81 / 4.
    ``line_offset`` (2 for a CSV with a header) adds file lines to error messages.
    Raises ``ValidationError`` naming the first bad row and column.
    """
    meta: dict[str, object] = {}
    raw_meta = (table.schema.metadata or {}).get(METADATA_KEY)
    if raw_meta:
        try:
            meta = json.loads(raw_meta)
        except (ValueError, RecursionError) as exc:
            raise ValidationError(f"unreadable {METADATA_KEY.decode()} metadata: {exc}") from None
        if not isinstance(meta, dict):
            raise ValidationError(
                f"{METADATA_KEY.decode()} metadata must be a JSON object; got {type(meta).__name__}"
            )
    given = {"n_states": n_states, "n_actions": n_actions}
    if n_states is None:
        n_states = _meta_sizes(meta.get("n_states"), "n_states")
    if n_actions is None:
        n_actions = _meta_sizes(meta.get("n_actions"), "n_actions")
    missing = [c for c in MINIMAL_COLUMNS if c not in table.column_names]
    if missing:
        raise ValidationError(
            f"missing column(s) {missing}; found columns {table.column_names} (a table needs "
            f"{list(MINIMAL_COLUMNS)}; episode, step, source and blocked are optional)"
        )
    if table.num_rows == 0:
        raise ValidationError("the demonstration table has no rows")
    table = _with_defaults(table, line_offset)
    ints = {name: int_column(table, name, line_offset) for name in INT_COLUMNS}
    raw_codes, raw_names = code_column(table, "agent", line_offset)
    src_codes, src_names = code_column(table, "source", line_offset)
    bad = [k for k, s in enumerate(src_names) if s not in SOURCES]
    if bad:
        row = int(np.flatnonzero(np.isin(src_codes, bad))[0])
        raise ValidationError(
            f"{where(row, line_offset)}, column 'source': {src_names[src_codes[row]]!r} "
            f"is not one of {SOURCES}"
        )
    count_names = count_columns(table.column_names)
    counts = np.zeros((table.num_rows, len(count_names)), dtype=np.int64)
    for k, name in enumerate(count_names):
        counts[:, k] = int_column(table, name, line_offset)
    names = _natural_names(raw_names)
    remap = np.array([names.index(n) for n in raw_names], dtype=np.int64)
    agent = remap[raw_codes]
    n_s = sizes_for(names, n_states, DEFAULT_N_STATES, "n_states")
    n_a = sizes_for(names, n_actions, DEFAULT_N_ACTIONS, "n_actions")
    _check_against_metadata(given, meta, names, {"n_states": n_s, "n_actions": n_a})
    _check_columns(ints, agent, names, n_s, n_a, line_offset)
    for k, name in enumerate(count_names):
        _check_range(counts[:, k], name, 0, None, line_offset)
    blocked = (
        bool_column(table, "blocked", line_offset)
        if "blocked" in table.column_names
        else np.zeros(table.num_rows, dtype=bool)
    )
    src_remap = np.array([SOURCES.index(s) for s in src_names], dtype=np.uint8)
    extra = {k: v for k, v in meta.items() if k not in ("version", "n_states", "n_actions")}
    demos = Demonstrations(
        **{k: compact_int(v, _bound(k, n_s, n_a)) for k, v in ints.items()},
        agent_index=compact_int(agent, len(names)), source_index=src_remap[src_codes],
        counts=compact_int(counts, None), agent_names=names, state_counts=n_s,
        action_counts=n_a, blocked=blocked, extra=extra,
    )  # fmt: skip
    check_unique_keys(demos.episode, demos.step, demos.agent_index, demos.agent_names, line_offset)
    return demos
