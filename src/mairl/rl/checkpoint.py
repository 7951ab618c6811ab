"""The learner file: every learner's state as one self-describing ``.npz``, without pickle.

One format serves ``mairl train``'s output, the reproduction's pre-trained learners and
the resumable checkpoints of :func:`mairl.rl.train`: kind ``mairl.learner/2``
(:mod:`mairl.data.archive`), the learner's arrays under ``learner/``, caller arrays under
``extra/``, and in the JSON metadata the learner's own (class, options, steps, RNG state
from ``Generator.bit_generator.state``) beside the caller's. The file is written atomically,
so a crash mid-save leaves the previous one whole. A :class:`~mairl.rl.FactoredController`
is rebuilt from the file alone; other learners are restored into an instance the caller
made (``into=``). Every array is checked before a compiled kernel reads it.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np

from mairl.data.archive import read_archive, write_archive
from mairl.errors import ValidationError

KIND = "mairl.learner/2"


def save_learner(
    path: str | os.PathLike[str],
    learner: Any,
    *,
    meta: dict[str, Any] | None = None,
    arrays: dict[str, np.ndarray] | None = None,
) -> Path:
    """Write ``learner.state_dict()`` plus optional caller ``arrays`` / ``meta`` to ``path``
    (``.npz`` is appended when missing); returns the path."""
    target = Path(path)
    if target.suffix != ".npz":
        target = target.with_name(target.name + ".npz")
    l_arrays, l_meta = learner.state_dict()
    payload = {f"learner/{k}": v for k, v in l_arrays.items()}
    payload.update({f"extra/{k}": np.asarray(v) for k, v in (arrays or {}).items()})
    return write_archive(target, KIND, {"learner": l_meta, "extra": meta or {}}, payload)


def load_learner(
    path: str | os.PathLike[str], *, into: Any | None = None
) -> tuple[Any, dict[str, np.ndarray], dict[str, Any]]:
    """Read a learner file; returns ``(learner, extra arrays, extra meta)``.

    With ``into`` the state is restored into that learner (its shapes must match); without,
    the file must hold a :class:`~mairl.rl.FactoredController`, which is rebuilt exactly
    (it continues learning, and acting, from the saved state).
    """
    source = Path(path)
    if source.suffix != ".npz" and source.with_name(source.name + ".npz").is_file():
        source = source.with_name(source.name + ".npz")
    meta, everything = read_archive(source, KIND)
    l_meta = meta.get("learner")
    if not isinstance(l_meta, dict):
        raise ValidationError(f"{source}: the learner file has no learner metadata")
    l_arrays = {k[8:]: v for k, v in everything.items() if k.startswith("learner/")}
    extra = {k[6:]: v for k, v in everything.items() if k.startswith("extra/")}
    _check_meta(l_meta, source)
    learner = into if into is not None else _rebuild(l_meta, source)
    try:
        _check_single_learner(learner, l_arrays, l_meta)
        learner.load_state_dict(l_arrays, l_meta)
    except ValidationError as exc:
        raise ValidationError(f"{source}: {exc}") from None
    except (KeyError, TypeError, ValueError, OverflowError, AttributeError, IndexError) as exc:
        # metadata of the right names but wrong shapes, e.g. a damaged RNG state
        raise ValidationError(f"{source}: the learner state is incomplete or damaged: "
                              f"{type(exc).__name__}: {exc}") from None  # fmt: skip
    extra_meta = meta.get("extra", {})
    return learner, extra, extra_meta if isinstance(extra_meta, dict) else {}


def _check_single_learner(learner: Any, arrays: dict[str, np.ndarray], meta: dict) -> None:
    """The arrays of a single (not factored) learner restored with ``into=``, checked
    against that learner before any kernel reads them (the factored controller checks its
    own groups)."""
    from mairl.rl.hlearning import VectorHLearner
    from mairl.rl.model_free import _TabularQ
    from mairl.rl.tables import check_single_state_arrays

    if meta.get("class") != type(learner).__name__ or not isinstance(
        learner, (VectorHLearner, _TabularQ)
    ):
        return  # load_state_dict refuses a mismatch of class and names both
    shape = [learner.n_states, learner.n_actions]
    if isinstance(learner, VectorHLearner):
        shape.append(learner.n_rewards)
    if meta.get("shape") != shape:
        return  # so does it a mismatch of shape
    if isinstance(learner, VectorHLearner):
        check_single_state_arrays(arrays, learner.n_states, learner.n_actions,
                                  learner.n_rewards, where="learner")  # fmt: skip
    elif isinstance(learner, _TabularQ):
        for key, shape in (("q", (learner.n_states, learner.n_actions)), ("rho", (1,))):
            arr = np.asarray(arrays.get(key))
            if arr.shape != shape or arr.dtype.kind != "f" or not np.all(np.isfinite(arr)):
                raise ValidationError(
                    f"learner array {key!r} must be {shape} finite numbers; got {arr.shape} "
                    f"{arr.dtype}"
                )


def _is_count(value: Any, low: int) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and value >= low


def _check_meta(meta: dict[str, Any], source: Path) -> None:
    """The learner metadata's fields that size arrays or seed the RNG, checked by type."""
    steps = meta.get("steps")
    if not _is_count(steps, 0):
        raise ValidationError(f"{source}: learner steps must be an integer >= 0; got {steps!r}")
    for key in ("rng", "selection"):
        if not isinstance(meta.get(key), dict):
            raise ValidationError(
                f"{source}: the learner's {key} must be an object; got {meta.get(key)!r}"
            )
    _check_selection(meta["selection"], source)
    if meta.get("class") != "FactoredController":
        return  # restored into a caller's learner, which checks its own fields
    agents, sizes = meta.get("agents"), (meta.get("n_states"), meta.get("n_actions"))
    if not isinstance(agents, list) or not agents or not all(isinstance(a, str) for a in agents):
        raise ValidationError(f"{source}: learner agents must be a list of names; got {agents!r}")
    for what, values in zip(("n_states", "n_actions"), sizes, strict=True):
        if not (isinstance(values, list) and len(values) == len(agents)
                and all(_is_count(v, 1) for v in values)):  # fmt: skip
            raise ValidationError(
                f"{source}: learner {what} must be {len(agents)} integers >= 1; got {values!r}"
            )
    scale = meta.get("reward_scale")
    if isinstance(scale, bool) or not isinstance(scale, (int, float)) or not 0 < scale < np.inf:
        raise ValidationError(f"{source}: reward_scale must be a number > 0; got {scale!r}")


def _check_selection(data: dict[str, Any], source: Path) -> None:
    """The stored action selection: a known mode and a schedule the named constructors
    accept (decay, steps, scale), whose values are in range now and far ahead."""
    from mairl.rl.schedules import Schedule
    from mairl.rl.selection import selection_from_json

    try:
        sched = selection_from_json(data).schedule
        remake = {
            "constant": lambda: Schedule.constant(sched.start),
            "exponential": lambda: Schedule.exponential(sched.start, decay=sched.rate,
                                                        end=sched.end),
            "linear": lambda: Schedule.linear(sched.start, sched.end, steps=sched.rate),
            "inverse": lambda: Schedule.inverse(sched.start, scale=sched.rate, end=sched.end),
        }  # fmt: skip
        if sched.kind in remake:
            remake[sched.kind]().with_bound(sched.upper, sched.name)
    except ValidationError as exc:
        raise ValidationError(f"{source}: the learner's action selection: {exc}") from None
    except (KeyError, TypeError, ValueError, OverflowError) as exc:
        raise ValidationError(
            f"{source}: the learner's action selection is damaged: {type(exc).__name__}: {exc}"
        ) from None


def _rebuild(meta: dict[str, Any], source: Path) -> Any:
    from mairl.rl.factored import FactoredController

    if meta.get("class") != "FactoredController":
        raise ValidationError(
            f"{source} holds a {meta.get('class')!r}; only a FactoredController can be rebuilt "
            "from its file alone (pass into= for other learners)"
        )
    try:
        return FactoredController(
            list(meta["agents"]), n_states=list(meta["n_states"]),
            n_actions=list(meta["n_actions"]), reward_scale=float(meta["reward_scale"]),
            # a placeholder theta marks the rewards as given; the saved arrays replace it
            theta={a: np.zeros(int(n)) for a, n in zip(meta["agents"], meta["n_states"],
                                                       strict=True)}
            if meta["fixed_reward"] else None,
        )  # fmt: skip
    except (KeyError, TypeError, ValueError) as exc:
        raise ValidationError(f"{source}: cannot rebuild the learner: {exc}") from exc
