"""The discrete local state of a light with K green phases: 3^K states.

Each green phase has a density level ``L`` (0), ``M`` (1) or ``H`` (2); the first
phase is the most significant base-3 digit, ``index = sum_k level_k 3^(K-1-k)``.
For K = 4 this is exactly :mod:`mairl.envs.traffic.state_codec`.
"""

from __future__ import annotations

import numpy as np

from mairl.errors import ValidationError

N_LEVELS = 3
LEVEL_NAMES = ("L", "M", "H")


def n_states(n_phases: int) -> int:
    """Number of local states of a light with ``n_phases`` green phases."""
    if isinstance(n_phases, bool) or not isinstance(n_phases, (int, np.integer)) or n_phases < 1:
        raise ValidationError(f"n_phases must be a positive integer; got {n_phases!r}")
    return int(N_LEVELS**n_phases)


def _weights(n_phases: int) -> np.ndarray:
    return N_LEVELS ** np.arange(n_phases - 1, -1, -1, dtype=np.int64)


def encode_levels(levels: object, n_phases: int) -> int | np.ndarray:
    """Levels ``(..., K)`` in {0, 1, 2} -> state index in 0..3^K - 1 (int or array ``(...)``)."""
    n_states(n_phases)  # validates n_phases
    arr = np.asarray(levels)
    if arr.shape[-1:] != (n_phases,):
        raise ValidationError(f"levels must have a last axis of length {n_phases}; got {arr.shape}")
    if arr.size and (not np.issubdtype(arr.dtype, np.integer) or arr.min() < 0 or arr.max() > 2):
        raise ValidationError(f"levels must be integers in 0..2; got {arr.tolist()}")
    out = arr.astype(np.int64) @ _weights(n_phases)
    return int(out) if out.ndim == 0 else out


def decode_state(index: object, n_phases: int) -> np.ndarray:
    """State index (or array ``(...)``) -> levels ``(..., K)`` in {0, 1, 2}."""
    total = n_states(n_phases)
    idx = np.asarray(index, dtype=np.int64)
    if idx.size and (idx.min() < 0 or idx.max() >= total):
        raise ValidationError(f"state index must be in 0..{total - 1}; got {idx.tolist()}")
    return (idx[..., None] // _weights(n_phases)) % N_LEVELS


def discretise(values: object, thresholds: tuple[float, float]) -> np.ndarray:
    """Densities ``(..., K)`` -> levels: L below ``thresholds[0]``, H at or above ``[1]``."""
    low, high = float(thresholds[0]), float(thresholds[1])
    if not 0.0 <= low < high:
        raise ValidationError(f"thresholds must satisfy 0 <= low < high; got {thresholds!r}")
    arr = np.asarray(values, dtype=np.float64)
    return (arr >= low).astype(np.int64) + (arr >= high).astype(np.int64)
