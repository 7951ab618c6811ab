"""Configuration of the traffic grid: one validated, frozen dataclass.

Units: lengths in metres, speeds in m/s, rates in vehicles per second, times in
seconds. The simulator converts them to steps of ``step_seconds``.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from mairl.envs.traffic.geometry import ramp_entries
from mairl.errors import ValidationError

OBSERVATION_MODES = ("index", "levels", "counts")
COUNT_MODES = ("link", "queue")
ARRIVAL_PROCESSES = ("poisson", "bernoulli")
BUILTIN_REWARDS = ("queue", "pressure", "delay")

# Default demand per boundary entry and on the two highway ramps (S1 north, last signal south).
DEFAULT_ARRIVAL_RATE = 0.05
DEFAULT_RAMP_RATE = 0.15


def _positive(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a number; got {value!r} of type {type(value).__name__}")
    if not math.isfinite(float(value)) or float(value) <= 0:
        raise ValidationError(f"{name} must be a finite number > 0; got {value!r}")
    return float(value)


def _count(name: str, value: object, *, minimum: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise TypeError(f"{name} must be an int; got {value!r} of type {type(value).__name__}")
    if int(value) < minimum:
        raise ValidationError(f"{name} must be >= {minimum}; got {value!r}")
    return int(value)


def _choice(name: str, value: object, options: Sequence[str]) -> str:
    if value not in options:
        raise ValidationError(f"{name} must be one of {list(options)}; got {value!r}")
    return str(value)


@dataclass(frozen=True)
class GridConfig:
    """Every parameter of the grid simulator (all validated in ``__post_init__``).

    Geometry: ``rows`` x ``cols`` intersections, agents ``S1``.. numbered row by row;
    ``link_length`` between neighbours, ``boundary_length`` for entry and exit links;
    ``lanes`` per link and ``jam_spacing`` give the capacity
    ``floor(lanes * length / jam_spacing)`` vehicles of a link. Vehicles drive at
    ``speed``, so a link's free-flow time is ``ceil(length / speed / step_seconds)`` steps.

    Signals: ``saturation_flow`` vehicles/s leave each green movement queue (left,
    through or right of one approach); ``lost_time`` seconds after every switch serve
    nobody.

    Demand: ``arrival_rate`` vehicles/s per boundary entry (a number, or one per entry
    in the order of ``TrafficNetwork.entry_names``); ``ramp_rate`` replaces it at the
    highway ramps (north entry of S1, south entry of the last signal) and defaults to
    0.15 veh/s when ``arrival_rate`` is a number (no ramps when it is a sequence, unless
    given). ``arrival_process`` is ``"poisson"`` or ``"bernoulli"``. Destinations are
    drawn among the exits by ``destination_weights`` (None: uniform over every exit
    except the one at the entry's own boundary point; or shape (n_exits,), or
    (n_entries, n_exits)). ``entry_buffer`` bounds each entry's waiting buffer;
    arrivals beyond it are counted as ``dropped``.

    Observation: per phase, the vehicles it would serve (``count_mode="link"``: all
    vehicles on the approach links bound for its movements; ``"queue"``: only those
    queued at the stop line), discretised by ``thresholds=(t1, t2)`` to low
    (< t1), medium (< t2) and high. ``observation`` is ``"index"`` (Discrete(81)),
    ``"levels"`` (MultiDiscrete([3]*4)) or ``"counts"``. ``reward`` is ``"queue"``,
    ``"pressure"``, ``"delay"`` or a callable ``f(sim) -> array (B, n_agents)``
    (see ``mairl.envs.traffic.rewards``).
    ``horizon`` steps end an episode by truncation. ``decision_interval``: steps an
    environment step lasts, the signals holding their phases (1: a decision every step, as
    in the paper); its measures are the interval's means (queues, vehicles) and sums (exits).
    """

    rows: int = 2
    cols: int = 2
    step_seconds: float = 1.0
    link_length: float = 100.0
    boundary_length: float = 100.0
    speed: float = 10.0
    lanes: int = 2
    jam_spacing: float = 7.5
    saturation_flow: float = 0.5
    lost_time: float = 2.0
    arrival_rate: float | tuple[float, ...] = DEFAULT_ARRIVAL_RATE
    ramp_rate: float | None = None
    arrival_process: str = "poisson"
    destination_weights: Any = None
    entry_buffer: int = 1000
    thresholds: tuple[float, float] = (2.0, 5.0)
    count_mode: str = "link"
    observation: str = "index"
    reward: str | Callable[..., Any] = "queue"
    horizon: int = 1000
    decision_interval: int = 1

    def __post_init__(self) -> None:
        _count("rows", self.rows, minimum=1)
        _count("cols", self.cols, minimum=1)
        for name in (
            "step_seconds",
            "link_length",
            "boundary_length",
            "speed",
            "jam_spacing",
            "saturation_flow",
        ):
            _positive(name, getattr(self, name))
        _count("lanes", self.lanes, minimum=1)
        _count("entry_buffer", self.entry_buffer, minimum=1)
        _count("horizon", self.horizon, minimum=1)
        _count("decision_interval", self.decision_interval, minimum=1)
        if isinstance(self.lost_time, bool) or not isinstance(self.lost_time, (int, float)):
            raise TypeError(f"lost_time must be a number; got {self.lost_time!r}")
        if not math.isfinite(self.lost_time) or self.lost_time < 0:
            raise ValidationError(f"lost_time must be a finite number >= 0; got {self.lost_time!r}")
        for name, length in (
            ("link_length", self.link_length),
            ("boundary_length", self.boundary_length),
        ):
            if self.lanes * length / self.jam_spacing < 1:
                raise ValidationError(
                    f"{name}={length} with lanes={self.lanes} and jam_spacing={self.jam_spacing}"
                    " holds no vehicle; make the link longer or the spacing smaller"
                )
        _choice("arrival_process", self.arrival_process, ARRIVAL_PROCESSES)
        _choice("count_mode", self.count_mode, COUNT_MODES)
        _choice("observation", self.observation, OBSERVATION_MODES)
        if not callable(self.reward):
            _choice("reward", self.reward, BUILTIN_REWARDS)
        self._check_thresholds()
        self._check_rates()
        self.destination_matrix()  # raises on bad destination_weights
        if self.saturation_flow * self.step_seconds > 16:
            raise ValidationError(
                f"saturation_flow * step_seconds = {self.saturation_flow * self.step_seconds}"
                " vehicles per movement and step is implausible (> 16); lower step_seconds"
            )
        self._check_memory()

    def table_bytes(self, batch_size: int = 1) -> tuple[int, str]:
        """Bytes of the network's tables and of ``batch_size`` simulations' state arrays
        (the dominant ones, as :mod:`mairl.envs.traffic.sim` allocates them) and which
        table dominates; computed from the sizes alone, before anything is built."""
        n, k = self.n_agents, 2 * (self.rows + self.cols)
        links = 4 * n + k
        capacity = math.floor(self.lanes * max(self.link_length, self.boundary_length)
                              / self.jam_spacing + 1e-9)  # fmt: skip
        exit_steps = max(1, math.ceil(self.boundary_length / self.speed / self.step_seconds))
        exit_width = (
            3 * math.ceil(max(1.0, self.saturation_flow * self.step_seconds)) * (exit_steps + 1)
        )
        travel = max(capacity, exit_width)
        pool = 4 * n * capacity + exit_width * k
        routes = links * k * 8  # the next movement of every link towards every exit
        network = routes + links * 3 * 8 + k * k * 8
        state = (links * (3 * 8 + travel * 4 + 3 * capacity * 4 + 3 * 3 * 8 + 4 * 8)
                 + pool * 5 * 8 + k * self.entry_buffer * 2 * 8 + n * 40 * 8)  # fmt: skip
        parts = {
            f"route table: {links:,} links x {k:,} exits": routes,
            f"link queues: {links:,} links x {capacity:,} vehicles": batch_size * links
            * 4 * (travel + 3 * capacity),
            f"entry buffers: {k:,} entries x {self.entry_buffer:,}": batch_size * k
            * self.entry_buffer * 16,
        }  # fmt: skip
        return network + batch_size * state, max(parts, key=parts.__getitem__)

    def _check_memory(self) -> None:
        from mairl.data.limits import check_memory

        need, largest = self.table_bytes()
        check_memory(need, f"a {self.rows} x {self.cols} grid", detail=largest)

    def _check_thresholds(self) -> None:
        th = np.asarray(self.thresholds, dtype=float) if _is_numeric_seq(self.thresholds) else None
        if th is None or th.shape != (2,):
            raise ValidationError(
                f"thresholds must be two numbers (t1, t2); got {self.thresholds!r}"
            )
        if not np.all(np.isfinite(th)) or th[0] <= 0 or th[1] <= th[0]:
            raise ValidationError(
                "thresholds must satisfy 0 < t1 < t2 (low below t1, high from t2); "
                f"got {tuple(th.tolist())}"
            )

    def _check_rates(self) -> None:
        rate = self.arrival_rate
        arr = np.asarray(rate, dtype=float) if _is_numeric_seq(rate, scalar_ok=True) else None
        if arr is None or arr.ndim > 1:
            raise ValidationError(
                f"arrival_rate must be a number or a 1-d sequence of numbers; got {rate!r}"
            )
        n_entries = 2 * (self.rows + self.cols)
        if arr.ndim == 1 and arr.shape != (n_entries,):
            raise ValidationError(
                f"arrival_rate has shape {arr.shape}; a {self.rows} x {self.cols} grid has "
                f"{n_entries} entries, so it needs shape ({n_entries},)"
            )
        if not np.all(np.isfinite(arr)) or np.any(arr < 0):
            raise ValidationError(f"arrival_rate must be finite and >= 0; got {arr.tolist()}")
        if self.ramp_rate is not None:
            if isinstance(self.ramp_rate, bool) or not isinstance(
                self.ramp_rate, (int, float, np.integer, np.floating)
            ):
                raise TypeError(f"ramp_rate must be a number or None; got {self.ramp_rate!r}")
            ramp = float(self.ramp_rate)
            if not math.isfinite(ramp) or ramp < 0:
                raise ValidationError(f"ramp_rate must be finite and >= 0; got {self.ramp_rate!r}")
        per_step = self.entry_rates() * self.step_seconds
        if np.any(per_step > 100):
            raise ValidationError(
                "arrival rates above 100 vehicles per entry and step are implausible; got"
                f" rate * step_seconds = {per_step.max()}"
            )
        if self.arrival_process == "bernoulli":
            if np.any(per_step > 1):
                bad = per_step[per_step > 1].tolist()
                raise ValidationError(
                    "a Bernoulli arrival process needs rate * step_seconds <= 1 at every entry;"
                    f" got {bad}"
                )

    # ----- derived quantities -------------------------------------------------------------
    @property
    def n_agents(self) -> int:
        return self.rows * self.cols

    @property
    def agents(self) -> list[str]:
        return [f"S{i + 1}" for i in range(self.n_agents)]

    @property
    def lost_steps(self) -> int:
        return math.ceil(self.lost_time / self.step_seconds - 1e-9)

    def entry_rates(self) -> np.ndarray:
        """Arrival rate (veh/s) of every entry, shape (n_entries,), ramps applied."""
        n_entries = 2 * (self.rows + self.cols)
        rates = np.broadcast_to(np.asarray(self.arrival_rate, dtype=float), (n_entries,)).copy()
        ramp = self.ramp_rate
        if ramp is None and np.ndim(self.arrival_rate) == 0:
            ramp = DEFAULT_RAMP_RATE
        if ramp is not None:
            rates[ramp_entries(self.rows, self.cols)] = float(ramp)
        return rates

    def destination_matrix(self) -> np.ndarray:
        """Destination weights, shape (n_entries, n_exits), zero on the diagonal.

        Row e weighs the exits for vehicles from entry e; exit e is entry e's own boundary
        point, which is never a destination.
        """
        k = 2 * (self.rows + self.cols)
        weights = self.destination_weights
        if weights is None:
            w = np.ones((k, k))
        else:
            try:
                w = np.array(weights, dtype=float)
            except (TypeError, ValueError):
                raise ValidationError(
                    f"destination_weights must be numbers; got {weights!r}"
                ) from None
            if w.shape == (k,):
                w = np.broadcast_to(w, (k, k)).copy()
            elif w.shape == (k, k):
                if np.any(np.diag(w) != 0):
                    raise ValidationError(
                        "destination_weights[e, e] must be 0 (a vehicle cannot leave where it"
                        f" entered); got diagonal {np.diag(w).tolist()}"
                    )
            else:
                raise ValidationError(
                    f"destination_weights must have shape ({k},) or ({k}, {k}); got {w.shape}"
                )
            if not np.all(np.isfinite(w)) or np.any(w < 0):
                raise ValidationError(
                    f"destination_weights must be finite and >= 0; got {w.tolist()}"
                )
        np.fill_diagonal(w, 0.0)
        totals = w.sum(axis=1)
        if np.any(totals <= 0):
            bad = np.flatnonzero(totals <= 0).tolist()
            raise ValidationError(f"destination_weights give entries {bad} no possible exit")
        return w

    def replace(self, **changes: Any) -> GridConfig:
        return dataclasses.replace(self, **changes)


def _is_numeric_seq(value: object, *, scalar_ok: bool = False) -> bool:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return False
    return scalar_ok or arr.ndim >= 1


_FIELDS = {f.name for f in dataclasses.fields(GridConfig)}


def make_config(rows: int = 2, cols: int = 2, **config: Any) -> GridConfig:
    """Build a ``GridConfig``; unknown keys are rejected by name."""
    unknown = sorted(set(config) - _FIELDS)
    if unknown:
        raise ValidationError(
            f"unknown traffic-grid config key(s) {unknown}; valid keys: {sorted(_FIELDS)}"
        )
    for key in ("thresholds", "arrival_rate"):
        if key in config and not np.isscalar(config[key]) and config[key] is not None:
            try:
                config[key] = tuple(float(x) for x in config[key])
            except (TypeError, ValueError):
                pass  # left as is; __post_init__ names the bad value
    return GridConfig(rows=rows, cols=cols, **config)
