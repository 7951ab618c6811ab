"""Files of the SUMO pipeline: demonstrations, learned rewards and trained learners.

Lights differ in their number of green phases K (so in their 3^K states), so the
arrays are stored per light under ``<what>/<light>`` keys of one ``.npz``, with a
``kind`` marker that tells the three apart and a JSON metadata string. Every file is
written atomically (temporary file, then rename).

- demonstrations: ``kind = mairl.sumo-demos/1`` (:meth:`pipeline.Demonstrations.save`);
- rewards: ``kind = mairl.sumo-rewards/1``: ``theta/<light>`` (3^K,), ``policy/<light>``;
- learner: ``kind = mairl.sumo-learner/1``: every light's H-learner checkpoint
  (:meth:`mairl.rl.HLearner.state_dict`) under ``<light>/<key>``, the options to rebuild
  the :class:`~mairl.envs.sumo.controllers.HLearningController` in the metadata.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from mairl.errors import ValidationError

DEMOS_KIND = "mairl.sumo-demos/1"
REWARDS_KIND = "mairl.sumo-rewards/1"
LEARNER_KIND = "mairl.sumo-learner/1"


def write_arrays(path: str | os.PathLike[str], kind: str, meta: dict[str, Any],
                 arrays: dict[str, np.ndarray]) -> Path:  # fmt: skip
    """One atomic ``.npz`` with ``kind`` and ``meta`` (JSON) next to ``arrays``."""
    from mairl.data import write_npz
    from mairl.data.atomic import to_json

    return write_npz(path, {"kind": np.array(kind), "meta": np.array(to_json(meta)), **arrays})


def read_arrays(path: str | os.PathLike[str], kind: str) -> tuple[dict[str, Any], dict]:
    """``(meta, arrays)`` of a file written by :func:`write_arrays` with this ``kind``."""
    from mairl.data import read_npz

    arrays = read_npz(path, what=kind)
    found = str(arrays.pop("kind", "")) or "unknown"
    if found != kind:
        raise ValidationError(f"{str(Path(path))!r} holds {found!r}, not {kind!r}")
    meta = json.loads(str(arrays.pop("meta")))
    return meta, arrays


def file_kind(path: str | os.PathLike[str]) -> str | None:
    """The ``kind`` of a mairl SUMO ``.npz``, or None for any other file."""
    target = Path(path)
    if target.suffix != ".npz" or not target.is_file():
        return None
    try:
        with np.load(target, allow_pickle=False) as data:
            return str(data["kind"]) if "kind" in data.files else None
    except (OSError, ValueError):
        return None


def per_light(arrays: dict[str, np.ndarray], what: str, lights: Any) -> dict[str, np.ndarray]:
    missing = [a for a in lights if f"{what}/{a}" not in arrays]
    if missing:
        raise ValidationError(f"the file lacks {what!r} of lights {missing}")
    return {a: arrays[f"{what}/{a}"] for a in lights}


def save_rewards(path: str | os.PathLike[str], rewards: Any, **meta: Any) -> Path:
    """Write a :class:`~mairl.envs.sumo.pipeline.LearnedRewards` (theta, policy and each
    light's solver summary); ``meta`` adds options (regulariser, lam, ...)."""
    arrays: dict[str, np.ndarray] = {}
    for agent, theta in rewards.theta.items():
        arrays[f"theta/{agent}"] = np.asarray(theta, dtype=np.float64)
        arrays[f"policy/{agent}"] = np.asarray(rewards.policy[agent], dtype=np.int64)
    solves = {
        str(a): {"objective": float(r.objective), "solver": str(r.solver)}
        for a, r in rewards.results.items()
    }
    info = {"lights": list(rewards.theta), "solves": solves, **meta}
    return write_arrays(path, REWARDS_KIND, info, arrays)


def load_rewards(path: str | os.PathLike[str]) -> Any:
    """Read rewards written by :func:`save_rewards` (``results`` holds the solver summaries)."""
    from mairl.envs.sumo.pipeline import LearnedRewards

    meta, arrays = read_arrays(path, REWARDS_KIND)
    lights = meta["lights"]
    theta = {a: np.asarray(v, np.float64) for a, v in per_light(arrays, "theta", lights).items()}
    policy = per_light(arrays, "policy", lights)
    return LearnedRewards(theta, policy, meta.get("solves", {}))


def save_learner(path: str | os.PathLike[str], learner: Any, **meta: Any) -> Path:
    """Write an :class:`HLearningController`: every light's checkpoint and its options."""
    arrays: dict[str, np.ndarray] = {}
    states: dict[str, Any] = {}
    for agent, hl in learner.learners.items():
        parts, state_meta = hl.state_dict()
        arrays.update({f"{agent}/{k}": v for k, v in parts.items()})
        arrays[f"theta/{agent}"] = learner.theta[agent]
        if agent in learner.fallback:
            arrays[f"fallback/{agent}"] = learner.fallback[agent]
        states[agent] = state_meta
    info = {
        "n_actions": learner.n_actions,
        "learner_kwargs": learner.learner_kwargs,
        "greedy": bool(learner.greedy),
        "only_free": bool(learner.only_free),
        "smdp": bool(learner.smdp),
        "tie_break": learner.tie_break,
        "states": states,
        **meta,
    }
    return write_arrays(path, LEARNER_KIND, info, arrays)


def load_learner(path: str | os.PathLike[str]) -> Any:
    """Rebuild the controller saved by :func:`save_learner`, exactly (RNG state included)."""
    from mairl.envs.sumo.controllers import HLearningController

    meta, arrays = read_arrays(path, LEARNER_KIND)
    n_actions = {a: int(k) for a, k in meta["n_actions"].items()}
    theta = per_light(arrays, "theta", n_actions)
    learner = HLearningController(n_actions, theta, **meta["learner_kwargs"])
    for agent, hl in learner.learners.items():
        prefix = f"{agent}/"
        parts = {k[len(prefix) :]: v for k, v in arrays.items() if k.startswith(prefix)}
        hl.load_state_dict(parts, meta["states"][agent])
    learner.greedy, learner.only_free = bool(meta["greedy"]), bool(meta["only_free"])
    learner.smdp = bool(meta.get("smdp", False))
    rule = meta.get("tie_break", "random")
    learner.set_tie_break(
        rule, per_light(arrays, "fallback", n_actions) if rule == "policy" else None
    )
    return learner
