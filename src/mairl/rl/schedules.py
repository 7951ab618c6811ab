"""Schedules for exploration parameters (temperature, epsilon) indexed by step.

A schedule maps the learner's step counter ``t = 0, 1, 2, ...`` to a value.
Every value is checked when it is produced, so a schedule that goes negative
(or NaN) raises ``ValidationError`` naming the step and the value instead of
silently selecting nonsense actions.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from mairl.errors import ValidationError

_KINDS = ("constant", "exponential", "linear", "inverse", "callable")


@dataclass(frozen=True)
class Schedule:
    """A step-indexed non-negative schedule.

    Build one with :meth:`constant`, :meth:`exponential` (``start * decay**t``
    floored at ``end``), :meth:`linear` (``start`` to ``end`` over ``steps``, then
    ``end``), :meth:`inverse` (``start / (1 + t / scale)`` floored at ``end``) or
    :meth:`from_callable`. ``upper`` bounds the values (1 for an epsilon).
    """

    kind: str
    start: float
    end: float = 0.0
    rate: float = 1.0
    fn: Callable[[int], float] | None = None
    name: str = "schedule"
    upper: float = np.inf

    @classmethod
    def constant(cls, value: float, *, name: str = "schedule") -> Schedule:
        return cls._checked("constant", value, value, 1.0, None, name)

    @classmethod
    def exponential(
        cls, start: float, *, decay: float, end: float = 0.0, name: str = "schedule"
    ) -> Schedule:
        if not 0.0 < decay <= 1.0:
            raise ValidationError(f"{name}: decay must be in (0, 1]; got {decay}")
        return cls._checked("exponential", start, end, decay, None, name)

    @classmethod
    def linear(cls, start: float, end: float, *, steps: int, name: str = "schedule") -> Schedule:
        if steps < 1:
            raise ValidationError(f"{name}: steps must be >= 1; got {steps}")
        return cls._checked("linear", start, end, float(steps), None, name)

    @classmethod
    def inverse(
        cls, start: float, *, scale: float, end: float = 0.0, name: str = "schedule"
    ) -> Schedule:
        if not scale > 0:
            raise ValidationError(f"{name}: scale must be > 0; got {scale}")
        return cls._checked("inverse", start, end, float(scale), None, name)

    @classmethod
    def from_callable(cls, fn: Callable[[int], float], *, name: str = "schedule") -> Schedule:
        if not callable(fn):
            raise TypeError(f"{name}: expected a callable step -> value; got {type(fn).__name__}")
        sched = cls("callable", float("nan"), float("nan"), 1.0, fn, name)
        sched.at(0)
        return sched

    @classmethod
    def _checked(
        cls, kind: str, start: float, end: float, rate: float, fn: object, name: str
    ) -> Schedule:
        for label, v in (("start", start), ("end", end)):
            if not np.isfinite(v) or v < 0:
                raise ValidationError(f"{name}: {label} must be finite and >= 0; got {v}")
        return cls(kind, float(start), float(end), float(rate), None, name)

    def with_bound(self, upper: float, name: str) -> Schedule:
        """The same schedule, checked against ``0 <= value <= upper`` under ``name``."""
        sched = Schedule(self.kind, self.start, self.end, self.rate, self.fn, name, upper)
        sched.at(0)
        if self.kind != "callable":
            sched.at(10**9)
        return sched

    def values(self, steps: np.ndarray) -> np.ndarray:
        """Schedule values at integer ``steps`` (any shape), validated."""
        t = np.asarray(steps, dtype=np.float64)
        if self.kind == "constant":
            out = np.full(t.shape, self.start)
        elif self.kind == "exponential":
            out = np.maximum(self.start * self.rate**t, self.end)
        elif self.kind == "linear":
            frac = np.minimum(t / self.rate, 1.0)
            out = self.start + (self.end - self.start) * frac
        elif self.kind == "inverse":
            out = np.maximum(self.start / (1.0 + t / self.rate), self.end)
        else:
            fn = self.fn
            out = np.array([float(fn(int(k))) for k in t.ravel()]).reshape(t.shape)  # type: ignore[misc]
        bad = ~np.isfinite(out) | (out < 0) | (out > self.upper)
        if np.any(bad):
            i = int(np.flatnonzero(bad.ravel())[0])
            raise ValidationError(
                f"{self.name} at step {int(t.ravel()[i])} is {out.ravel()[i]}; "
                f"it must be finite and in [0, {self.upper}]"
            )
        return out

    def at(self, step: int) -> float:
        """The validated value at one step."""
        if self.kind == "constant":
            v = self.start
        elif self.kind == "exponential":
            v = max(self.start * self.rate**step, self.end)
        elif self.kind == "linear":
            v = self.start + (self.end - self.start) * min(step / self.rate, 1.0)
        elif self.kind == "inverse":
            v = max(self.start / (1.0 + step / self.rate), self.end)
        else:
            return float(self.values(np.array([step]))[0])
        if not (0.0 <= v <= self.upper):
            return float(self.values(np.array([step]))[0])  # raises with the message
        return float(v)

    def to_json(self) -> dict[str, object]:
        if self.kind == "callable":
            raise ValidationError(f"{self.name}: a callable schedule cannot be written to JSON")
        return {"kind": self.kind, "start": self.start, "end": self.end, "rate": self.rate}

    @classmethod
    def from_json(cls, data: dict[str, object], *, name: str, upper: float) -> Schedule:
        kind = str(data["kind"])
        if kind not in _KINDS[:-1]:
            raise ValidationError(f"{name}: unknown schedule kind {kind!r}")
        return cls(
            kind,
            float(data["start"]),  # type: ignore[arg-type]
            float(data["end"]),  # type: ignore[arg-type]
            float(data["rate"]),  # type: ignore[arg-type]
            None,
            name,
            upper,
        )


def as_schedule(value: object, *, name: str, upper: float = np.inf) -> Schedule:
    """Accept a number, a :class:`Schedule` or a callable ``step -> value``."""
    if isinstance(value, Schedule):
        sched = value
    elif callable(value):
        sched = Schedule.from_callable(value, name=name)
    elif isinstance(value, (int, float, np.floating, np.integer)) and not isinstance(value, bool):
        sched = Schedule.constant(float(value), name=name)
    else:
        raise TypeError(f"{name} must be a number, a Schedule or a callable; got {value!r}")
    return sched.with_bound(upper, name)
