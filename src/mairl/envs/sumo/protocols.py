"""Evaluation protocols of the SUMO env: the package's own (``"mairl"``) and RESCO's.

A protocol fixes what a number means: the decision interval, yellow and minimum green,
SUMO's options, the simulated window, the max-pressure definition the env reports in
``infos[agent]["phase_pressure"]`` and which scoring rule the episode's measures add to
the package's delay. Explicit env arguments override the protocol's values.

- ``"mairl"``: 5-s decisions, 3-s yellow, 10-s minimum green, SUMO's defaults (including
  its 300-s teleport of stuck vehicles), whole-lane pressure over a phase's links.
- ``"resco"``: the RESCO benchmark (Ault & Sharon 2021) per network -- 10-s decisions
  with 3-s yellow (5 s / 2 s on arterial4x4), no minimum green beyond the decision
  interval, teleporting off, RESCO's windows, its movement-pair max-pressure
  (:mod:`mairl.envs.sumo.pressure`) and its scoring rule
  (:func:`mairl.envs.sumo.measures.resco_delay`). Where each value comes from is in
  ``docs/guide/sumo.md``.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from mairl.errors import ValidationError

PRESSURES = ("lanes", "resco")


@dataclass(frozen=True)
class Protocol:
    """Settings the env applies unless given explicitly (see the module doc).

    ``pressure``: ``"lanes"`` (vehicles in minus out over a phase's (in, out) lanes) or
    ``"resco"``; ``detection_m``: RESCO's detection range; ``hold_without_yellow``: a switch
    that needs no yellow still waits ``yellow_time`` s before the new green (RESCO changes
    phase only after its yellow slot); ``resco_scoring``: the measures add ``resco_delay``;
    ``begin`` / ``end``: the simulated window (absolute seconds; None: the scenario's);
    ``unlinked``: (light, downstream light) pairs whose downstream queue the RESCO pressure
    does not subtract (links RESCO's tables leave out).
    """

    name: str
    delta_time: int
    yellow_time: int
    min_green: int
    sumo_options: tuple[str, ...] = ()
    pressure: str = "lanes"
    detection_m: float = 200.0
    hold_without_yellow: bool = False
    resco_scoring: bool = False
    begin: float | None = None
    end: float | None = None
    unlinked: frozenset[tuple[str, str]] = frozenset()

    def __post_init__(self) -> None:
        if self.pressure not in PRESSURES:
            raise ValidationError(f"pressure must be one of {PRESSURES}; got {self.pressure!r}")


MAIRL = Protocol("mairl", delta_time=5, yellow_time=3, min_green=10)

# RESCO's per-network timing and window (its map configuration): decision interval and
# yellow in seconds, and the simulated [begin, end) in absolute seconds.
RESCO_TIMING = {"arterial4x4": (5, 2)}
RESCO_DEFAULT_TIMING = (10, 3)
RESCO_WINDOWS = {
    "grid4x4": (0.0, 3600.0),
    "arterial4x4": (0.0, 3600.0),
    "ingolstadt1": (57600.0, 61200.0),
    "ingolstadt7": (57600.0, 61200.0),
    "ingolstadt21": (57600.0, 61200.0),
    "cologne1": (25200.0, 28800.0),
    "cologne3": (25200.0, 28800.0),
    "cologne8": (25200.0, 28800.0),
}
# Downstream links the network has (a road from one light straight to another) and RESCO's
# per-network tables (resco_benchmark/config/signal_config.py, "downstream") do not list:
# RESCO's max-pressure subtracts no queue there. (light, downstream light) pairs.
_COLOGNE_CLUSTER = "cluster_1098574052_1098574061_247379905"
_INGOLSTADT_BIG = (
    "cluster_306484187_cluster_1200363791_1200363826_1200363834_1200363898_1200363927_"
    "1200363938_1200363947_1200364074_1200364103_1507566554_1507566556_255882157_306484190"
)
_INGOLSTADT_C1863 = "cluster_1863241547_1863241548_1976170214"
RESCO_UNLINKED = {
    "cologne8": (("247379907", _COLOGNE_CLUSTER), (_COLOGNE_CLUSTER, "247379907")),
    "ingolstadt21": (
        ("gneJ207", _INGOLSTADT_BIG),
        ("gneJ255", "30503246"),
        ("30503246", "gneJ255"),
        ("89173808", "89173763"),
        ("89173763", "89173808"),
        (_INGOLSTADT_C1863, "gneJ257"),
        ("1863241632", "gneJ208"),
        ("gneJ208", "1863241632"),
        ("243749571", "243641585"),
        ("243641585", "243749571"),
        ("243641585", _INGOLSTADT_C1863),
        ("30624898", "243641585"),
    ),
}
# RESCO runs SUMO with teleporting off (and a random seed per run, which the env's seeded
# --seed replaces so that runs repeat).
RESCO_SUMO_OPTIONS = ("--time-to-teleport", "-1")
PROTOCOL_NAMES = ("mairl", "resco")


def resco_protocol(network: str | None = None) -> Protocol:
    """RESCO's protocol for ``network`` (a RESCO name; other names get its 10 s / 3 s)."""
    delta, yellow = RESCO_TIMING.get(network or "", RESCO_DEFAULT_TIMING)
    begin, end = RESCO_WINDOWS.get(network or "", (None, None))
    return Protocol(
        "resco",
        delta_time=delta,
        yellow_time=yellow,
        min_green=0,
        sumo_options=RESCO_SUMO_OPTIONS,
        pressure="resco",
        hold_without_yellow=True,
        resco_scoring=True,
        begin=begin,
        end=end,
        unlinked=frozenset(RESCO_UNLINKED.get(network or "", ())),
    )


def network_name(net_file: str | Path) -> str:
    """``grid4x4`` for ``.../grid4x4.net.xml``: the name RESCO's tables use."""
    return Path(net_file).name.split(".")[0]


def get_protocol(spec: str | Protocol, *, network: str | None = None) -> Protocol:
    """A protocol by name (``"mairl"``, ``"resco"``, for ``network``) or as given."""
    if isinstance(spec, Protocol):
        return spec
    if spec == "mairl":
        return MAIRL
    if spec == "resco":
        return resco_protocol(network)
    raise ValidationError(f"protocol must be one of {PROTOCOL_NAMES} or a Protocol; got {spec!r}")
