"""Max-pressure as the RESCO benchmark defines it, derived from the network file.

RESCO (Ault & Sharon 2021) scores each green phase of a light by its *movement pair*: the
two traffic movements the phase is meant to serve (both through movements of an axis, or
the through and left movement of one approach, ...). A movement's pressure is its
*queue* -- vehicles on the lanes that carry it, within a detection range of the stop line,
that have been seen halted -- minus the queue on the lanes it feeds at the next controlled
light downstream. RESCO lists the pairs and lanes by hand per network; here they are
derived from the ``.net.xml``:

- a movement of light A is a distinct (incoming edge, outgoing edge) pair among its
  links; its lanes are the incoming lanes of those links;
- the main movements of a green phase are those with a priority green (``G``) link,
  not a U-turn, and not a right turn -- except the right turn of an approach that has
  no straight movement (a side road of a T-junction), which RESCO pairs with its left;
  a phase with none of those falls back to all its green movements;
- the lanes a movement feeds downstream: from its outgoing edge, follow the road (the
  only continuation, else the straight one) until an edge whose lanes another agent
  light controls; those lanes, counted by that light. None if the road branches first.

On RESCO's grid4x4 and arterial4x4 this reproduces RESCO's own phase pairs exactly (see
``docs/guide/sumo.md``). :class:`QueueTracker` keeps RESCO's "queue" bookkeeping per light.

RESCO's controller takes the first phase on ties (a plain argmax), where the package's
max-pressure keeps the current green; with integer queue counts ties are common, and the
two rules give very different traffic. RESCO's first phase is the first green its probe
of the program meets from the window's start (program order, rotated when the window
starts mid-cycle: :meth:`TrafficLight.green_order`). The scores therefore carry
``-TIE_STEP * r`` for the phase of rank ``r`` in that order: smaller than any difference
of counts, it makes every argmax pick RESCO's phase.

Where RESCO's hand-made tables list no downstream light for a road the network says feeds
one, the protocol names the pair in ``unlinked`` (:mod:`mairl.envs.sumo.protocols`), and
that movement's downstream queue is not subtracted.
"""

from __future__ import annotations

from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import scipy.sparse as sp

from mairl.envs.sumo.network import Network, TrafficLight
from mairl.errors import ValidationError

RIGHT = frozenset("rR")
UTURN = frozenset("tT")
PRIORITY_GREEN = "G"
# Stop following a road after this many edges without meeting a controlled light.
MAX_HOPS = 16
# Per rank in RESCO's phase order, subtracted from the (integer) scores: ties go to its first.
TIE_STEP = 1e-6


@dataclass(frozen=True)
class Movement:
    """One (incoming edge, outgoing edge) movement of a light: ``in_lanes`` carry it,
    ``out_lanes`` are the downstream light's lanes it feeds (empty when none)."""

    in_edge: str
    out_edge: str
    turn: str
    in_lanes: tuple[str, ...]
    out_lanes: tuple[str, ...]


def _edge(lane: str) -> str:
    return lane.rsplit("_", 1)[0]


def downstream_lanes(
    network: Network,
    edge: str,
    watched: Mapping[str, str],
    own: str,
    unlinked: Collection[tuple[str, str]] = (),
) -> tuple[str, ...]:
    """The lanes of the first edge along the road from ``edge`` that an agent light other
    than ``own`` watches (``watched``: lane -> light); ``()`` if the road branches first
    or if ``(own, that light)`` is in ``unlinked``."""
    seen = set()
    for _ in range(MAX_HOPS):
        if edge in seen:
            return ()
        seen.add(edge)
        lanes = [lane for lane in network.edge_lanes.get(edge, ()) if watched.get(lane, own) != own]
        if lanes:
            return () if (own, watched[lanes[0]]) in unlinked else tuple(lanes)
        nxt = [(e, turn) for e, turn in network.successors.get(edge, ()) if turn not in UTURN]
        straight = [e for e, turn in nxt if turn == "s"]
        if len(nxt) == 1:
            edge = nxt[0][0]
        elif len(straight) == 1:
            edge = straight[0]
        else:
            return ()
    return ()


def light_movements(
    light: TrafficLight,
    network: Network,
    watched: Mapping[str, str],
    unlinked: Collection[tuple[str, str]] = (),
) -> dict[tuple[str, str], Movement]:
    """The movements of ``light`` keyed by (incoming edge, outgoing edge); no downstream
    lanes towards the lights ``unlinked`` pairs it with (see :func:`downstream_lanes`)."""
    lanes: dict[tuple[str, str], list[str]] = {}
    turns: dict[tuple[str, str], str] = {}
    for link, turn in zip(light.links, light.link_dirs, strict=False):
        if link is None:
            continue
        key = (_edge(link[0]), _edge(link[1]))
        if link[0] not in lanes.setdefault(key, []):
            lanes[key].append(link[0])
        turns.setdefault(key, turn or "")
    return {
        key: Movement(
            key[0],
            key[1],
            turns[key],
            tuple(sorted(in_lanes)),
            downstream_lanes(network, key[1], watched, light.id, unlinked),
        )
        for key, in_lanes in lanes.items()
    }


def phase_movements(
    light: TrafficLight, movements: Mapping[tuple[str, str], Movement]
) -> list[tuple[tuple[str, str], ...]]:
    """Per green phase of ``light``, the keys of its main movements (see module doc)."""
    with_straight = {m.in_edge for m in movements.values() if m.turn == "s"}
    out = []
    for state in light.green_states:
        priority: set[tuple[str, str]] = set()
        green: set[tuple[str, str]] = set()
        for i, link in enumerate(light.links):
            if link is None or state[i] not in "Gg":
                continue
            key = (_edge(link[0]), _edge(link[1]))
            green.add(key)
            if state[i] == PRIORITY_GREEN:
                priority.add(key)
        main = {
            k
            for k in priority
            if movements[k].turn not in UTURN
            and (movements[k].turn not in RIGHT or movements[k].in_edge not in with_straight)
        }
        out.append(tuple(sorted(main or priority or green)))
    return out


@dataclass(frozen=True)
class RescoPressure:
    """Sparse maps from per-lane counts to every (agent, phase) score, rows in agent order
    then phase order: ``pressure @ queue`` gives RESCO's max-pressure, ``wave @ near`` its
    greedy score (queued plus approaching vehicles of the pair, no downstream term).
    ``lanes``: the column order (every agent's incoming lanes); ``owner``: lane -> light;
    ``ties``: (rows,) ``TIE_STEP * rank`` to subtract from both (see the module doc)."""

    lanes: tuple[str, ...]
    owner: dict[str, str]
    pressure: sp.csr_matrix
    wave: sp.csr_matrix
    pairs: dict[str, list[tuple[tuple[str, str], ...]]]
    ties: np.ndarray


def build_resco_pressure(
    network: Network,
    agents: Sequence[str],
    *,
    begin: float = 0.0,
    unlinked: Collection[tuple[str, str]] = (),
) -> RescoPressure:
    """:class:`RescoPressure` for the ``agents`` lights of ``network`` in a window that
    starts at absolute time ``begin`` (ties go to the green RESCO's probe of the program
    meets first from then on: :meth:`TrafficLight.green_order`); ``unlinked``: (light,
    downstream light) pairs whose downstream queue is not subtracted."""
    owner: dict[str, str] = {}
    for agent in agents:
        for lane in network.lights[agent].in_lanes:
            owner.setdefault(lane, agent)
    lanes = tuple(owner)
    col = {lane: j for j, lane in enumerate(lanes)}
    rows, cols, vals, wrows, wcols = [], [], [], [], []
    pairs: dict[str, list[tuple[tuple[str, str], ...]]] = {}
    row = 0
    for agent in agents:
        light = network.lights[agent]
        movements = light_movements(light, network, owner, unlinked)
        pairs[agent] = phase_movements(light, movements)
        for keys in pairs[agent]:
            for key in keys:
                m = movements[key]
                ins = [col[lane] for lane in m.in_lanes if lane in col]
                outs = [col[lane] for lane in m.out_lanes if lane in col]
                rows += [row] * (len(ins) + len(outs))
                cols += ins + outs
                vals += [1.0] * len(ins) + [-1.0] * len(outs)
                wrows += [row] * len(ins)
                wcols += ins
            row += 1
    shape = (row, len(lanes))
    ranks = []
    for agent in agents:
        rank = np.empty(len(pairs[agent]))
        rank[list(network.lights[agent].green_order(begin))] = np.arange(len(pairs[agent]))
        ranks.append(rank)
    ties = np.concatenate(ranks) * TIE_STEP
    return RescoPressure(
        lanes=lanes,
        owner=owner,
        pressure=sp.csr_matrix((vals, (rows, cols)), shape=shape),
        wave=sp.csr_matrix((np.ones(len(wrows)), (wrows, wcols)), shape=shape),
        pairs=pairs,
        ties=ties,
    )


class QueueTracker:
    """RESCO's per-lane vehicle counts near the stop line, observed at each decision.

    A vehicle is *detected* on a lane if it is within ``distance`` m of the lane's end.
    A detected vehicle is *queued* if its waiting time (seconds spent halted, SUMO's
    ``getWaitingTime``) is positive now, or if its light has marked it as having waited:
    a light marks the queued vehicles it sees and clears the mark of every vehicle that
    is new to its lanes since its previous observation (so a vehicle first seen halted
    counts then, and stays counted from its second observation on until it leaves).
    This is RESCO's bookkeeping, kept as is. ``near`` also counts every vehicle within
    ``wave_distance`` m (RESCO's greedy controller looks 50 m far).
    """

    def __init__(
        self,
        lanes: Sequence[str],
        owner: Mapping[str, str],
        lane_length: Mapping[str, float],
        *,
        distance: float = 200.0,
        wave_distance: float = 50.0,
    ) -> None:
        for name, value in (("distance", distance), ("wave_distance", wave_distance)):
            if not np.isfinite(value) or value <= 0:
                raise ValidationError(f"{name} must be a positive number of metres; got {value!r}")
        self.lanes = tuple(lanes)
        self.owner = {lane: owner[lane] for lane in self.lanes}
        self.length = np.array([float(lane_length[lane]) for lane in self.lanes])
        self.distance, self.wave_distance = float(distance), float(wave_distance)
        self.reset()

    def reset(self) -> None:
        self._marked: dict[str, set[str]] = {light: set() for light in set(self.owner.values())}
        self._last: dict[str, set[str] | None] = dict.fromkeys(self._marked)

    def update(
        self, seen: Sequence[Sequence[tuple[str, float, bool]]]
    ) -> tuple[np.ndarray, np.ndarray]:
        """One observation: ``seen[j]`` lists (vehicle, distance to the stop line in m,
        halted now) for lane ``lanes[j]``. Returns ``queue`` and ``near`` counts, (n_lanes,)."""
        if len(seen) != len(self.lanes):
            raise ValidationError(f"seen must list {len(self.lanes)} lanes; got {len(seen)}")
        queue = np.zeros(len(self.lanes))
        near = np.zeros(len(self.lanes))
        present: dict[str, set[str]] = {light: set() for light in self._marked}
        for j, vehicles in enumerate(seen):
            light = self.owner[self.lanes[j]]
            marked = self._marked[light]
            for vehicle, dist, halted in vehicles:
                if dist > self.distance:
                    continue
                present[light].add(vehicle)
                near[j] += dist <= self.wave_distance
                if vehicle in marked or halted:
                    marked.add(vehicle)
                    queue[j] += 1
        for light, now in present.items():
            last = self._last[light]
            if last is not None:
                self._marked[light] -= now - last  # new arrivals start unmarked
            self._last[light] = now
        return queue, near

    def observe(self, sim: Any) -> tuple[np.ndarray, np.ndarray]:
        """Read every lane's vehicles from a running simulation and :meth:`update`."""
        lane_api, vehicle_api = sim.lane, sim.vehicle
        seen = []
        for j, lane in enumerate(self.lanes):
            rows = []
            for vehicle in lane_api.getLastStepVehicleIDs(lane):
                dist = self.length[j] - vehicle_api.getLanePosition(vehicle)
                if dist <= self.distance:
                    rows.append((vehicle, dist, vehicle_api.getWaitingTime(vehicle) > 0))
            seen.append(rows)
        return self.update(seen)
