"""Reading a SUMO network: its traffic lights, their green phases and the lanes they serve.

Pure XML parsing (no SUMO process), so that bad input fails early with a clear
message: a missing or malformed ``.net.xml``, a route file that names edges the
network does not have, an unknown traffic-light id.

A *green phase* of a light is a phase of its program whose signal state has at
least one green (``G``/``g``) and no yellow (``y``/``Y``); the env's action ``k``
selects the ``k``-th distinct green phase in program order.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from mairl.errors import ValidationError

GREEN = frozenset("Gg")
# Approximate space one queued car occupies (length 5 m + min gap 2.5 m).
VEHICLE_SPACE = 7.5


@dataclass(frozen=True)
class TrafficLight:
    """One signal: ``green_states`` (K,) signal strings, ``links`` (in_lane, out_lane) per index.

    ``phase_in_lanes[k]`` / ``phase_links[k]``: the incoming lanes / distinct
    (in, out) lane pairs that green phase ``k`` lets go. ``link_dirs``: SUMO's turn code of
    every link (``s`` straight, ``l``/``L`` left, ``r``/``R`` right, ``t`` U-turn; ``None``
    for unused indices). ``program``: every phase of the program as (state, duration in s),
    ``offset``: the program's offset (s).
    """

    id: str
    program_id: str
    green_states: tuple[str, ...]
    links: tuple[tuple[str, str] | None, ...]
    phase_in_lanes: tuple[tuple[str, ...], ...]
    phase_links: tuple[tuple[tuple[str, str], ...], ...]
    link_dirs: tuple[str | None, ...] = ()
    program: tuple[tuple[str, float], ...] = ()
    offset: float = 0.0

    @property
    def n_phases(self) -> int:
        return len(self.green_states)

    @property
    def in_lanes(self) -> tuple[str, ...]:
        return tuple(sorted({link[0] for link in self.links if link is not None}))

    @property
    def out_lanes(self) -> tuple[str, ...]:
        return tuple(sorted({link[1] for link in self.links if link is not None}))

    def green_order(self, time: float) -> tuple[int, ...]:
        """The green phases (indices into ``green_states``) in the order the program first
        shows them from absolute time ``time`` on. SUMO runs a static program on the clock:
        at time ``t`` it is ``(t - offset) mod cycle`` seconds into its cycle, so a window
        that starts mid-cycle meets the greens rotated. Phases the program never shows
        come last, in program order."""
        durations = [d for _, d in self.program]
        cycle = sum(durations)
        order: list[int] = []
        if cycle > 0:
            into, start = (time - self.offset) % cycle, 0
            while into >= durations[start]:
                into -= durations[start]
                start += 1
            for i in range(len(self.program)):
                state = self.program[(start + i) % len(self.program)][0]
                if state in self.green_states and self.green_states.index(state) not in order:
                    order.append(self.green_states.index(state))
        return tuple(order + [k for k in range(self.n_phases) if k not in order])

    def yellow_state(self, current: int, target: int) -> str:
        """The transition state from green phase ``current`` to ``target``: links green now
        and red next turn yellow; every other link keeps its current signal."""
        now, nxt = self.green_states[current], self.green_states[target]
        return "".join(
            "y" if a in GREEN and b not in GREEN else a for a, b in zip(now, nxt, strict=True)
        )


@dataclass(frozen=True)
class Network:
    """Parsed ``.net.xml``: ``lane_length`` per lane id, ``edges`` (non-internal), lights;
    ``edge_lanes`` edge -> its lanes (rightmost first); ``successors`` edge -> the
    (next edge, turn code) pairs its connections lead to."""

    path: Path
    lane_length: dict[str, float]
    edges: frozenset[str]
    lights: dict[str, TrafficLight]
    edge_lanes: dict[str, tuple[str, ...]] = field(default_factory=dict)
    successors: dict[str, tuple[tuple[str, str], ...]] = field(default_factory=dict)

    def lane_capacity(self, lane: str) -> float:
        """Vehicles that fit on ``lane`` bumper to bumper (at least 1)."""
        return max(1.0, self.lane_length[lane] / VEHICLE_SPACE)


def parse_xml(path: Path, kind: str) -> ET.Element:
    if not path.is_file():
        raise ValidationError(f"{kind} file not found: {str(path)!r}")
    try:
        return ET.parse(path).getroot()
    except ET.ParseError as exc:
        raise ValidationError(f"{kind} file {str(path)!r} is not well-formed XML: {exc}") from exc


def read_network(net_file: str | Path) -> Network:
    """Parse a SUMO ``.net.xml``; raise :class:`ValidationError` if it is missing or malformed."""
    path = Path(net_file)
    root = parse_xml(path, "network")
    if root.tag != "net":
        raise ValidationError(f"{str(path)!r} is not a SUMO network: root element <{root.tag}>")
    lane_length: dict[str, float] = {}
    edge_lanes: dict[str, tuple[str, ...]] = {}
    for edge in root.iter("edge"):
        ids = [lane.get("id", "") for lane in edge.iter("lane")]
        for lane in edge.iter("lane"):
            lane_length[lane.get("id", "")] = float(lane.get("length", "0"))
        if edge.get("function") != "internal":
            edge_lanes[edge.get("id", "")] = tuple(ids)
    links: dict[str, dict[int, tuple[tuple[str, str], str]]] = {}
    successors: dict[str, dict[str, str]] = {}
    for conn in root.iter("connection"):
        src, dst, turn = conn.get("from", ""), conn.get("to", ""), conn.get("dir", "")
        if src in edge_lanes and dst in edge_lanes:
            successors.setdefault(src, {}).setdefault(dst, turn)
        tl = conn.get("tl")
        if tl is None:
            continue
        pair = (f"{src}_{conn.get('fromLane')}", f"{dst}_{conn.get('toLane')}")
        links.setdefault(tl, {})[int(conn.get("linkIndex", "-1"))] = (pair, turn)
    lights: dict[str, TrafficLight] = {}
    for logic in root.iter("tlLogic"):
        light = _light_from_logic(logic, links.get(logic.get("id", ""), {}), path)
        if light is not None:
            lights[light.id] = light  # a later program of the same light wins, as in SUMO
    return Network(
        path=path,
        lane_length=lane_length,
        edges=frozenset(edge_lanes),
        lights=lights,
        edge_lanes=edge_lanes,
        successors={e: tuple(nxt.items()) for e, nxt in successors.items()},
    )


def _light_from_logic(
    logic: ET.Element, links: dict[int, tuple[tuple[str, str], str]], path: Path
) -> TrafficLight | None:
    tl_id = logic.get("id", "")
    phases = list(logic.iter("phase"))
    states = [p.get("state", "") for p in phases]
    if not states:
        raise ValidationError(f"traffic light {tl_id!r} in {str(path)!r} has no phases")
    greens: list[str] = []
    for state in states:
        if set(state) & GREEN and not set(state) & set("yY") and state not in greens:
            greens.append(state)
    if not greens or not links:
        return None  # a light that never shows green or controls nothing is not an agent
    n_links = len(states[0])
    link_list = tuple(links[i][0] if i in links else None for i in range(n_links))
    link_dirs = tuple(links[i][1] if i in links else None for i in range(n_links))
    phase_in, phase_links = [], []
    for state in greens:
        served = {link_list[i] for i, c in enumerate(state) if c in GREEN and link_list[i]}
        phase_links.append(tuple(sorted(p for p in served if p is not None)))
        phase_in.append(tuple(sorted({p[0] for p in served if p is not None})))
    return TrafficLight(
        id=tl_id,
        program_id=logic.get("programID", "0"),
        green_states=tuple(greens),
        links=link_list,
        phase_in_lanes=tuple(phase_in),
        phase_links=tuple(phase_links),
        link_dirs=link_dirs,
        program=tuple((p.get("state", ""), float(p.get("duration", "0"))) for p in phases),
        offset=float(logic.get("offset", "0")),
    )


def select_lights(network: Network, ids: Sequence[str] | None) -> list[str]:
    """The agent ids: all lights (sorted) or the requested ones, each checked to exist."""
    if not network.lights:
        raise ValidationError(f"network {str(network.path)!r} has no controllable traffic lights")
    if ids is None:
        return sorted(network.lights)
    chosen = list(ids)
    unknown = [i for i in chosen if i not in network.lights]
    if unknown:
        raise ValidationError(
            f"traffic light id(s) {unknown} do not exist in {str(network.path)!r}; "
            f"its lights are {sorted(network.lights)}"
        )
    if len(set(chosen)) != len(chosen):
        raise ValidationError(f"traffic light ids must be distinct; got {chosen}")
    return chosen


def route_edges(route_file: str | Path) -> set[str]:
    """Every edge id a route / trip / flow file refers to (routes, from, to, via)."""
    root = parse_xml(Path(route_file), "route")
    found: set[str] = set()
    for elem in root.iter():
        for attr in ("edges", "via"):
            if elem.get(attr):
                found.update(elem.get(attr, "").split())
        if elem.tag in ("trip", "flow", "vehicle"):
            for attr in ("from", "to"):
                if elem.get(attr):
                    found.add(elem.get(attr, ""))
    return found


def check_routes(network: Network, route_files: Sequence[str | Path]) -> None:
    """Raise if a route file names edges that ``network`` lacks (e.g. made for another net)."""
    for route_file in route_files:
        missing = sorted(route_edges(route_file) - network.edges)
        if missing:
            raise ValidationError(
                f"route file {str(route_file)!r} uses {len(missing)} edge(s) not in network "
                f"{str(network.path)!r} (was it made for another net?), e.g. {missing[:5]}"
            )


@dataclass(frozen=True)
class SumoConfig:
    """The parts of a ``.sumocfg`` the env needs; paths resolved against its folder."""

    net_file: Path
    route_files: tuple[Path, ...]
    additional_files: tuple[Path, ...]
    begin: float
    end: float | None


def read_sumocfg(cfg_file: str | Path) -> SumoConfig:
    """Parse a ``.sumocfg``; raise if it is missing, malformed, or names no network."""
    path = Path(cfg_file)
    root = parse_xml(path, "SUMO configuration")
    values: dict[str, str] = {}
    for elem in root.iter():
        if elem.get("value") is not None:
            values[elem.tag] = elem.get("value", "")
    if "net-file" not in values:
        raise ValidationError(f"SUMO configuration {str(path)!r} names no <net-file>")

    def files(key: str) -> tuple[Path, ...]:
        names = values.get(key, "").replace(",", " ").split()
        return tuple((path.parent / n).resolve() for n in names)

    end = values.get("end")
    return SumoConfig(
        net_file=(path.parent / values["net-file"]).resolve(),
        route_files=files("route-files"),
        additional_files=files("additional-files"),
        begin=float(values.get("begin", "0")),
        end=float(end) if end is not None else None,
    )
