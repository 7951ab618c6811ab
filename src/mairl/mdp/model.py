"""Validated containers for tabular MDPs.

Array convention (used everywhere in mairl): a transition model is a stack of
``A`` row-stochastic ``(N, N)`` matrices, ``P[a][s, s'] = p(s' | s, a)``. It is
either a dense ``ndarray`` of shape ``(A, N, N)`` or a sequence of ``A``
``scipy.sparse`` CSR matrices. Rewards are state rewards ``(N,)`` or
state-action rewards ``(N, A)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TypeAlias

import numpy as np
import scipy.sparse as sp

from mairl.errors import ValidationError

Transitions: TypeAlias = np.ndarray | Sequence[sp.csr_matrix]

ROW_SUM_ATOL = 1e-8


def _check_rows(name: str, a: int, row_sums: np.ndarray, min_entry: float) -> None:
    if min_entry < -ROW_SUM_ATOL:
        raise ValidationError(f"{name}[{a}] has a negative probability ({min_entry:.3g})")
    bad = np.flatnonzero(np.abs(row_sums - 1.0) > ROW_SUM_ATOL * max(1, row_sums.size) ** 0.5)
    if bad.size:
        s = int(bad[0])
        raise ValidationError(
            f"{name}[{a}] row {s} sums to {row_sums[s]:.12g}, not 1 "
            f"({bad.size} bad row(s) in action {a})"
        )


def validate_transitions(P: object, *, name: str = "P") -> Transitions:
    """Check a transition model and return it in canonical form.

    Returns a float64 ``ndarray`` ``(A, N, N)`` for dense input, or a list of
    float64 CSR matrices for sparse input. Raises ``ValidationError`` naming the
    bad shape, entry or row (NaN, negative, rows not summing to one).
    """
    if isinstance(P, np.ndarray) or (
        isinstance(P, Sequence) and not isinstance(P, str) and len(P) > 0 and not sp.issparse(P[0])
    ):
        try:
            arr = np.asarray(P, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise ValidationError(f"{name} must be numeric; could not convert it: {exc}") from exc
        if arr.ndim != 3 or arr.shape[1] != arr.shape[2] or arr.shape[0] == 0 or arr.shape[1] == 0:
            raise ValidationError(
                f"{name} must have shape (A, N, N) with A, N >= 1; got shape {arr.shape}"
            )
        if not np.all(np.isfinite(arr)):
            a, s, t = np.argwhere(~np.isfinite(arr))[0]
            raise ValidationError(f"{name}[{a}, {s}, {t}] is not finite ({arr[a, s, t]})")
        for a in range(arr.shape[0]):
            _check_rows(name, a, arr[a].sum(axis=1), float(arr[a].min()))
        return arr
    if isinstance(P, Sequence) and len(P) > 0 and all(sp.issparse(m) for m in P):
        mats = [sp.csr_matrix(m, dtype=np.float64) for m in P]
        n = mats[0].shape[0]
        for a, m in enumerate(mats):
            if m.shape != (n, n):
                raise ValidationError(
                    f"{name}[{a}] has shape {m.shape}; every action needs shape ({n}, {n})"
                )
            if not np.all(np.isfinite(m.data)):
                raise ValidationError(f"{name}[{a}] has a non-finite entry")
            min_entry = float(m.data.min()) if m.nnz else 0.0
            _check_rows(name, a, np.asarray(m.sum(axis=1)).ravel(), min_entry)
        return mats
    raise ValidationError(
        f"{name} must be an (A, N, N) array or a non-empty sequence of sparse (N, N) "
        f"matrices; got {type(P).__name__}"
    )


def shape_of(P: Transitions) -> tuple[int, int]:
    """``(n_actions, n_states)`` of a canonical transition model."""
    if isinstance(P, np.ndarray):
        return int(P.shape[0]), int(P.shape[1])
    return len(P), int(P[0].shape[0])


def is_sparse(P: Transitions) -> bool:
    return not isinstance(P, np.ndarray)


def action_matrix(P: Transitions, a: int) -> np.ndarray | sp.csr_matrix:
    """The ``(N, N)`` matrix of action ``a``."""
    return P[a]


def validate_policy(
    policy: object, n_states: int, n_actions: int, *, allow_missing: bool = False
) -> np.ndarray:
    """Return ``policy`` as an int64 array ``(N,)``.

    ``-1`` marks a state without a known action and is accepted only when
    ``allow_missing`` is true.
    """
    try:
        arr = np.asarray(policy)
    except ValueError:  # ragged nesting
        raise ValidationError(f"policy must be ({n_states},) integer actions") from None
    if arr.shape != (n_states,):
        raise ValidationError(f"policy must have shape ({n_states},); got shape {arr.shape}")
    if arr.dtype.kind not in "iuf":  # text, objects, booleans: not action numbers
        first = repr(arr.tolist()[0]) if arr.size else "nothing"
        raise ValidationError(
            f"policy must hold integer actions; got dtype {arr.dtype} (policy[0] = {first})"
        )
    if arr.size and not np.issubdtype(arr.dtype, np.integer):
        if not np.all(np.isfinite(arr)) or np.any(arr != np.round(arr)):
            first = int(np.flatnonzero(~np.isfinite(arr) | (arr != np.round(arr)))[0])
            raise ValidationError(f"policy[{first}] = {arr[first]} is not an integer action")
    arr = arr.astype(np.int64)
    low = -1 if allow_missing else 0
    bad = np.flatnonzero((arr < low) | (arr >= n_actions))
    if bad.size:
        s = int(bad[0])
        allowed = f"-1 or 0..{n_actions - 1}" if allow_missing else f"0..{n_actions - 1}"
        raise ValidationError(f"policy[{s}] = {arr[s]} is out of range ({allowed})")
    return arr


def validate_reward(reward: object, n_states: int, n_actions: int) -> np.ndarray:
    """Return rewards as a float64 ``(N, A)`` array (state rewards are broadcast)."""
    arr = np.asarray(reward, dtype=np.float64)
    if arr.shape == (n_states,):
        arr = np.repeat(arr[:, None], n_actions, axis=1)
    elif arr.shape != (n_states, n_actions):
        raise ValidationError(
            f"reward must have shape ({n_states},) or ({n_states}, {n_actions}); "
            f"got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        s = int(np.argwhere(~np.isfinite(arr))[0][0])
        raise ValidationError(f"reward of state {s} is not finite")
    return arr


def policy_matrix(P: Transitions, policy: np.ndarray) -> np.ndarray | sp.csr_matrix:
    """``P_pi``: row ``s`` taken from ``P[policy[s]]`` (policy must be complete)."""
    n_actions, n = shape_of(P)
    if isinstance(P, np.ndarray):
        return P[policy, np.arange(n), :]
    rows = []
    for a in range(n_actions):
        mask = sp.diags((policy == a).astype(np.float64))
        rows.append(mask @ P[a])
    out = rows[0]
    for m in rows[1:]:
        out = out + m
    return sp.csr_matrix(out)


def expected_next(P: Transitions, h: np.ndarray) -> np.ndarray:
    """``(N, A)`` array of ``sum_s' P[a][s, s'] h[s']``."""
    if isinstance(P, np.ndarray):
        return np.einsum("asn,n->sa", P, h)
    return np.stack([m @ h for m in P], axis=1)


class ModelSizes:
    """``n_states`` and ``n_actions`` of a class holding transitions ``P`` (``(A, N, N)``
    or ``A`` matrices)."""

    P: Transitions

    @property
    def n_states(self) -> int:
        return shape_of(self.P)[1]

    @property
    def n_actions(self) -> int:
        return shape_of(self.P)[0]


@dataclass(frozen=True)
class TabularMDP(ModelSizes):
    """A validated tabular MDP: transitions and (optionally) rewards.

    ``P`` is canonical (see :func:`validate_transitions`); ``reward`` is ``(N, A)``
    or ``None`` when the reward is what IRL is asked to find.
    """

    P: Transitions
    reward: np.ndarray | None = None

    @classmethod
    def create(cls, P: object, reward: object | None = None) -> TabularMDP:
        canon = validate_transitions(P)
        n_actions, n_states = shape_of(canon)
        r = None if reward is None else validate_reward(reward, n_states, n_actions)
        return cls(canon, r)

    @property
    def sparse(self) -> bool:
        return is_sparse(self.P)
