"""``mairl simulate`` / ``mairl evaluate`` with ``--backend sumo``.

A thin adapter over :mod:`mairl.envs.sumo.pipeline` (the ``sumo`` extra): named
controllers on a named scenario over seeds, reported with SUMO's own measures
(delay, trip time, waiting time, queue, throughput, undeparted) as mean and 95%
interval over seeds. ``steps`` is the simulated horizon in seconds. The other
commands run on the built-in simulator only; the SUMO pipeline's
``demonstrate / irl / train`` are available from Python.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from mairl.errors import ValidationError

SUMO_CONTROLLERS = ("expert", "fixed-time", "max-pressure", "random", "actuated")


def evaluate_sumo(
    *,
    scenario: str,
    controllers: Sequence[str],
    seeds: Sequence[int],
    steps: int,
    env_options: Mapping[str, Any] | None = None,
) -> tuple[dict[str, Any], str]:
    """Run the named controllers on ``scenario``; returns (JSON-ready result, text table)."""
    bad = [c for c in controllers if c not in SUMO_CONTROLLERS]
    if bad:
        raise ValidationError(
            f"with --backend sumo the controllers are {list(SUMO_CONTROLLERS)}; got {bad}"
        )
    try:
        from mairl.envs.sumo import pipeline
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            f"--backend sumo needs the sumo extra: pip install 'mairl[sumo]' ({exc})"
        ) from exc
    options = {"horizon": int(steps), **dict(env_options or {})}
    table = pipeline.evaluate(scenario, {c: c for c in controllers}, list(seeds), **options)
    result = {
        "backend": "sumo",
        "scenario": table.scenario,
        "steps": int(steps),
        "seeds": list(table.seeds),
        "n_seeds": len(table.seeds),
        "controllers": {
            name: {
                **{f"{m}_mean": v[0] for m, v in row.items()},
                **{f"{m}_ci": [v[1], v[2]] for m, v in row.items()},
                **{f"{m}_per_seed": [r[m] for r in table.runs[name]] for m in row},
            }
            for name, row in table.rows.items()
        },
    }
    return result, table.format()
