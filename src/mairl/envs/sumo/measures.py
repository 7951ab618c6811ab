"""Traffic measures as the field reports them, from SUMO's trip-info output.

Average delay per vehicle = mean over *every* vehicle that was due to depart of
``timeLoss + departDelay``: ``timeLoss`` is the time lost driving below the
desired speed (SUMO's own measure), ``departDelay`` the time spent waiting to be
inserted. The env runs SUMO with ``--tripinfo-output.write-unfinished`` and
``--tripinfo-output.write-undeparted``, so vehicles still driving at the end, and
vehicles that never got into the network (their whole wait is ``departDelay``),
are counted too; leaving them out would reward a controller for blocking entries. (SUMO 1.9
cannot write the vehicles that never got in, :func:`mairl.envs.sumo.backend.writes_undeparted`:
run on it, ``delay`` misses them.)

:func:`resco_delay` is the RESCO benchmark's scoring rule, reported beside it under the
``resco`` protocol: the same ``timeLoss + departDelay`` averaged over the vehicles that
departed (SUMO 1.9, which RESCO used, wrote no rows for the others), plus, for route files
that list ``<vehicle>`` elements, one term ``end - scheduled depart`` for every vehicle
scheduled later than the scheduled depart of the vehicle that entered last (and not after
the end of the window). Vehicles
scheduled earlier that never got in are not counted at all (the package's ``delay`` counts
them), and ``<trip>`` files (cologne, ingolstadt) get no such term.
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from mairl.errors import ValidationError


@dataclass(frozen=True)
class TripTable:
    """One row per vehicle, arrays of shape (n,): seconds, and flags."""

    ids: tuple[str, ...]
    depart: np.ndarray  # -1 for vehicles never inserted
    depart_delay: np.ndarray
    duration: np.ndarray
    time_loss: np.ndarray
    waiting_time: np.ndarray
    arrived: np.ndarray  # bool: reached the destination before the end
    departed: np.ndarray  # bool: got into the network

    def __len__(self) -> int:
        return len(self.ids)


def read_tripinfo(path: str | Path) -> TripTable:
    """Parse a ``--tripinfo-output`` file (with or without unfinished/undeparted rows)."""
    file = Path(path)
    if not file.is_file():
        raise ValidationError(f"trip-info file not found: {str(file)!r}")
    try:
        root = ET.parse(file).getroot()
    except ET.ParseError as exc:
        raise ValidationError(
            f"trip-info file {str(file)!r} is not well-formed XML: {exc}"
        ) from exc
    rows = list(root.iter("tripinfo"))

    def col(name: str) -> np.ndarray:
        return np.array([float(r.get(name, "0")) for r in rows], dtype=np.float64)

    depart, arrival = col("depart"), col("arrival")
    return TripTable(
        ids=tuple(r.get("id", "") for r in rows),
        depart=depart,
        depart_delay=col("departDelay"),
        duration=col("duration"),
        time_loss=col("timeLoss"),
        waiting_time=col("waitingTime"),
        arrived=arrival >= 0,
        departed=depart >= 0,
    )


def trip_measures(trips: TripTable) -> dict[str, float]:
    """Per-vehicle averages (seconds) and counts of one run.

    ``delay``: mean ``timeLoss + departDelay`` over all vehicles (see module doc);
    ``trip_time``: mean duration of completed trips; ``waiting_time``: mean time
    spent halted, over vehicles that departed; ``depart_delay``: mean insertion wait;
    ``throughput``: completed trips; ``vehicles``: all rows; ``undeparted``.
    """
    n = len(trips)
    delay = trips.time_loss + trips.depart_delay

    def mean(values: np.ndarray) -> float:
        return float(values.mean()) if values.size else float("nan")

    return {
        "delay": mean(delay),
        "trip_time": mean(trips.duration[trips.arrived]),
        "waiting_time": mean(trips.waiting_time[trips.departed]),
        "depart_delay": mean(trips.depart_delay),
        "throughput": float(trips.arrived.sum()),
        "vehicles": float(n),
        "undeparted": float((~trips.departed).sum()),
    }


@dataclass(frozen=True)
class RouteSchedule:
    """The top-level entries of route files: ``depart`` maps every id with a numeric
    ``depart`` to it (s); ``vehicles`` (n,) the departs of the ``<vehicle>`` entries."""

    depart: dict[str, float]
    vehicles: np.ndarray


def read_schedule(route_files: Sequence[str | Path]) -> RouteSchedule:
    """Scheduled departures of the ``<vehicle>`` / ``<trip>`` entries of route files."""
    depart: dict[str, float] = {}
    vehicles: list[float] = []
    from mairl.envs.sumo.network import parse_xml

    for route_file in route_files:
        for elem in parse_xml(Path(route_file), "route"):
            try:
                t = float(elem.get("depart", ""))
            except ValueError:
                continue  # vTypes, routes, "triggered" departures
            depart[elem.get("id", "")] = t
            if elem.tag == "vehicle":
                vehicles.append(t)
    return RouteSchedule(depart, np.asarray(vehicles, dtype=np.float64))


def resco_delay(trips: TripTable, schedule: RouteSchedule, *, end: float) -> float:
    """RESCO's average delay (s) of one run (see the module doc); ``end``: the absolute
    end of the window. Raises if no vehicle departed after time 0 or the last one is not
    in ``schedule`` (the trip file belongs to other route files)."""
    if not np.isfinite(end):
        raise ValidationError(f"end must be a finite time; got {end!r}")
    rows = np.flatnonzero(trips.departed)
    if rows.size == 0 or trips.depart[rows].max() <= 0:
        raise ValidationError("no vehicle departed after time 0: nothing to score")
    last = trips.ids[rows[np.argmax(trips.depart[rows])]]  # the first row on ties, as RESCO
    if last not in schedule.depart:
        raise ValidationError(f"vehicle {last!r} of the trip file is not in the route files")
    # RESCO's windows hold every scheduled vehicle; in a shorter window the vehicles due
    # after its end are not due yet (RESCO's code would add negative delays for them).
    due = schedule.vehicles[schedule.vehicles <= end]
    late = due[due > schedule.depart[last]]
    total = float((trips.time_loss[rows] + trips.depart_delay[rows]).sum() + (end - late).sum())
    return total / (rows.size + late.size)


def step_measures(infos_per_step: Sequence[Mapping[str, Mapping[str, object]]]) -> dict[str, float]:
    """Time averages from the env's infos: ``queue`` (vehicles halted at the lights, the
    paper's "waiting at the intersections") and ``in_network``, over the steps given."""
    if not infos_per_step:
        raise ValidationError("step_measures needs at least one step of infos")
    queue, inside = [], []
    for infos in infos_per_step:
        first = next(iter(infos.values()))
        queue.append(float(first["waiting"]))  # type: ignore[arg-type]
        inside.append(float(first["in_network"]))  # type: ignore[arg-type]
    return {"queue": float(np.mean(queue)), "in_network": float(np.mean(inside))}


def bootstrap_ci(
    values: Sequence[float], *, level: float = 0.95, n_resamples: int = 10_000, seed: int = 0
) -> tuple[float, float, float]:
    """Mean and a percentile-bootstrap interval of the mean ``(mean, low, high)`` over
    independent runs (resampled with a generator seeded by ``seed``). The interval stays
    within the range of the values, so an interval of delays never reaches below zero;
    with few runs it is narrower than it should be -- report the runs too."""
    arr = np.asarray(values, dtype=np.float64)
    if arr.ndim != 1 or arr.size == 0:
        raise ValidationError(f"values must be a non-empty 1-D sequence; got shape {arr.shape}")
    if not 0.0 < level < 1.0:
        raise ValidationError(f"level must be in (0, 1); got {level!r}")
    m = float(arr.mean())
    if arr.size < 2:
        return m, m, m
    rng = np.random.default_rng(seed)
    means = arr[rng.integers(arr.size, size=(n_resamples, arr.size))].mean(axis=1)
    low, high = np.quantile(means, [(1 - level) / 2, (1 + level) / 2])
    return m, float(low), float(high)
