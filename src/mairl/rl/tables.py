"""Successor-list tables: the array form of a learned or given transition model.

See :mod:`mairl.rl.kernels` for the meaning of ``succ``, ``cnt``, ``nsucc`` and
``total``. A given model (``P[a]`` matrices, dense or CSR) is stored with its
probabilities in ``cnt`` and ``total = 1``; a learned model starts empty.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mairl.errors import ValidationError
from mairl.mdp.model import shape_of, validate_transitions

TABLE_KEYS = ("succ", "cnt", "nsucc", "total")


def empty_tables(n_states: int, n_actions: int, capacity: int) -> dict[str, np.ndarray]:
    """Empty successor lists with ``capacity`` slots per (s, a)."""
    return {
        "succ": np.zeros((n_states, n_actions, capacity), dtype=np.int32),
        "cnt": np.zeros((n_states, n_actions, capacity)),
        "nsucc": np.zeros((n_states, n_actions), dtype=np.int32),
        "total": np.zeros((n_states, n_actions)),
    }


def tables_from_transitions(P: object, *, n_states: int, n_actions: int) -> dict[str, np.ndarray]:
    """Successor lists holding the probabilities of a given model ``P``."""
    canon = validate_transitions(P)
    if shape_of(canon) != (n_actions, n_states):
        raise ValidationError(
            f"transitions must have {n_actions} actions over {n_states} states; "
            f"got shape (A, N) = {shape_of(canon)}"
        )
    # each action's positive entries in row order (a dense row's by column, a CSR row's as
    # stored), found with array operations: a loop over rows took minutes on 6561-state models
    entries = []
    for a in range(n_actions):
        mat = canon[a]
        if isinstance(mat, np.ndarray):
            src, dst = np.nonzero(mat > 0)
            val = mat[src, dst]
        else:
            src = np.repeat(np.arange(n_states), np.diff(mat.indptr))
            keep = mat.data > 0
            src, dst, val = src[keep], mat.indices[keep], mat.data[keep]
        counts = np.bincount(src, minlength=n_states)
        slot = np.arange(src.size) - (np.cumsum(counts) - counts)[src]
        entries.append((src, dst, val, counts, slot))
    width = max([1, *(int(e[3].max(initial=0)) for e in entries)])
    out = empty_tables(n_states, n_actions, width)
    for a, (src, dst, val, counts, slot) in enumerate(entries):
        out["succ"][src, a, slot] = dst
        out["cnt"][src, a, slot] = val / np.bincount(src, weights=val, minlength=n_states)[src]
        out["nsucc"][:, a] = counts
    out["total"][:] = 1.0
    return out


def grow(tables: dict[str, np.ndarray], capacity: int) -> dict[str, np.ndarray]:
    """A copy of ``tables`` with ``capacity`` successor slots per (s, a)."""
    n, a, old = tables["succ"].shape
    out = empty_tables(n, a, capacity)
    out["succ"][:, :, :old] = tables["succ"]
    out["cnt"][:, :, :old] = tables["cnt"]
    out["nsucc"][:] = tables["nsucc"]
    out["total"][:] = tables["total"]
    return out


def tables_to_dense(tables: dict[str, np.ndarray]) -> np.ndarray:
    """The ``(A, N, N)`` matrices the tables describe (untried pairs as self-loops)."""
    n, n_actions, _ = tables["succ"].shape
    P = np.zeros((n_actions, n, n))
    for s in range(n):
        for a in range(n_actions):
            k = int(tables["nsucc"][s, a])
            tot = float(tables["total"][s, a])
            if tot <= 0:
                P[a, s, s] = 1.0
                continue
            np.add.at(P[a, s], tables["succ"][s, a, :k], tables["cnt"][s, a, :k] / tot)
    return P


def validate_rewards(reward: object, n_states: int, n_actions: int, n_rewards: int) -> np.ndarray:
    """Rewards for M components -> ``(N, A, M)``.

    Accepts, for M = 1, one ``(N,)`` or ``(N, A)`` array; for any M, a sequence
    of M such arrays (component first), or an ``(M, N)`` / ``(M, N, A)`` array.
    """
    from mairl.mdp.model import validate_reward

    if n_rewards == 1 and not isinstance(reward, Sequence | np.ndarray):
        raise TypeError(f"reward must be an array; got {type(reward).__name__}")
    arr = reward if isinstance(reward, np.ndarray) else None
    if n_rewards == 1 and (arr is None or arr.ndim in (1, 2)) and not _is_list_of_arrays(reward):
        return validate_reward(reward, n_states, n_actions)[:, :, None]
    parts = list(reward) if arr is None else [arr[m] for m in range(arr.shape[0])]  # type: ignore[call-overload]
    if len(parts) != n_rewards:
        raise ValidationError(
            f"reward must hold {n_rewards} component(s) of shape ({n_states},) or "
            f"({n_states}, {n_actions}); got {len(parts)} component(s)"
        )
    return np.stack([validate_reward(p, n_states, n_actions) for p in parts], axis=2)


def _is_list_of_arrays(obj: object) -> bool:
    return isinstance(obj, Sequence) and len(obj) > 0 and np.ndim(obj[0]) >= 1


STATE_DTYPES = {"succ": np.int32, "nsucc": np.int32, "flags": np.bool_}  # the rest float64


def check_state_arrays(
    arrays: dict[str, np.ndarray], n_agents: int, n_states: int, n_actions: int, *, where: str
) -> None:
    """Check a learner's saved arrays (leading agent axis) before any kernel reads them:
    keys, shapes, exact dtypes (the compiled kernels' own), successor indices in range,
    finite and non-negative counts whose totals agree, naming the bad array."""
    shapes = {
        "nsucc": (n_agents, n_states, n_actions), "total": (n_agents, n_states, n_actions),
        "rew": (n_agents, n_states, n_actions, None), "visits": (n_agents, n_states, n_actions),
        "h": (n_agents, n_states, None), "rho": (n_agents,), "w": (n_agents,),
        "scal": (n_agents, 2), "flags": (2,),
        "succ": (n_agents, n_states, n_actions, None), "cnt": (n_agents, n_states, n_actions, None),
    }  # fmt: skip
    for key, want in shapes.items():
        if key not in arrays:
            raise ValidationError(f"{where}: the learner lacks array {key!r}")
        arr = arrays[key]
        got = np.shape(arr)
        if len(got) != len(want) or any(
            w is not None and g != w for g, w in zip(got, want, strict=True)
        ):
            shown = tuple("any" if w is None else w for w in want)
            raise ValidationError(f"{where}: array {key!r} has shape {got}; expected {shown}")
        dtype = np.dtype(STATE_DTYPES.get(key, np.float64))
        if np.asarray(arr).dtype != dtype:
            raise ValidationError(
                f"{where}: array {key!r} has dtype {np.asarray(arr).dtype}; expected {dtype}"
            )
        if dtype.kind == "f" and not np.all(np.isfinite(arr)):
            raise ValidationError(f"{where}: array {key!r} holds non-finite values")
    succ, cnt, nsucc = arrays["succ"], arrays["cnt"], arrays["nsucc"]
    if succ.shape != cnt.shape or succ.shape[3] < 1 or succ.shape[3] > n_states:
        raise ValidationError(f"{where}: succ {succ.shape} and cnt {cnt.shape} do not agree")
    if nsucc.min(initial=0) < 0 or nsucc.max(initial=0) > succ.shape[3]:
        raise ValidationError(f"{where}: nsucc must be in 0..{succ.shape[3]}")
    used = np.arange(succ.shape[3]) < nsucc[..., None]
    if np.any(used & ((succ < 0) | (succ >= n_states))):
        raise ValidationError(f"{where}: successor indices must be in 0..{n_states - 1}")
    for key in ("cnt", "total", "visits", "scal"):
        if np.any(arrays[key] < 0):
            raise ValidationError(f"{where}: array {key!r} holds negative values")
    # the total of each (s, a) is its successors' counts (or 1 for given probabilities)
    sums = np.where(used, cnt, 0.0).sum(axis=3)
    total = arrays["total"]
    if not np.allclose(sums, total, rtol=1e-6, atol=1e-9):
        bad = np.argwhere(~np.isclose(sums, total, rtol=1e-6, atol=1e-9))[0]
        raise ValidationError(
            f"{where}: total{tuple(int(i) for i in bad)} = {float(total[tuple(bad)])} is not the "
            f"sum of its successor counts ({float(sums[tuple(bad)])})"
        )
    if arrays["rew"].shape[3] != arrays["h"].shape[2]:
        raise ValidationError(f"{where}: rew and h differ in their number of reward components")


def check_single_state_arrays(
    arrays: dict[str, np.ndarray], n_states: int, n_actions: int, n_rewards: int, *, where: str
) -> None:
    """:func:`check_state_arrays` for one learner's arrays (no agent axis; ``rho`` and ``w``
    of shape ``(n_rewards,)``, as an :class:`~mairl.rl.HLearner` saves them)."""
    for key in ("rho", "w"):
        arr = np.asarray(arrays.get(key))
        if arr.shape != (n_rewards,) or arr.dtype != np.float64 or not np.all(np.isfinite(arr)):
            raise ValidationError(
                f"{where}: array {key!r} must be {n_rewards} finite float64; got {arr.shape} "
                f"{arr.dtype}"
            )
    stacked = {k: np.asarray(v)[None] for k, v in arrays.items() if k not in ("rho", "w", "flags")}
    stacked.update(rho=np.zeros(1), w=np.zeros(1), flags=arrays.get("flags"))
    if stacked["flags"] is None:
        raise ValidationError(f"{where}: the learner lacks array 'flags'")
    check_state_arrays(stacked, 1, n_states, n_actions, where=where)
    if np.shape(arrays["rew"])[-1] != n_rewards:
        raise ValidationError(f"{where}: array 'rew' must hold {n_rewards} reward components")
