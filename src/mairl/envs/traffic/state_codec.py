"""The discrete local state of one signalised intersection.

Each of the four phases (1 = north-south through, 2 = east-west through,
3 and 4 = the protected left turns of each opposing pair) has a density level
``L`` (0), ``M`` (1) or ``H`` (2). The 81 states are numbered with phase 1 as the
most significant base-3 digit: ``index = c1*27 + c2*9 + c3*3 + c4``.
Actions are 0-based: action ``k`` makes phase ``k + 1`` green.
"""

from __future__ import annotations

import numpy as np

N_PHASES = 4
N_LEVELS = 3
N_STATES = N_LEVELS**N_PHASES
LEVEL_NAMES = ("L", "M", "H")
_WEIGHTS = N_LEVELS ** np.arange(N_PHASES - 1, -1, -1)


def encode_levels(levels: object) -> int | np.ndarray:
    """Levels ``(..., 4)`` with entries in {0, 1, 2} -> state index (or array of them)."""
    arr = np.asarray(levels)
    if arr.shape[-1:] != (N_PHASES,):
        raise ValueError(
            f"levels must have a last axis of length {N_PHASES}; got shape {arr.shape}"
        )
    if np.any((arr < 0) | (arr >= N_LEVELS)):
        raise ValueError(f"levels must be in 0..{N_LEVELS - 1}; got {arr.tolist()}")
    out = arr.astype(np.int64) @ _WEIGHTS
    return int(out) if out.ndim == 0 else out


def decode_state(index: object) -> np.ndarray:
    """State index (or array of them) -> levels ``(..., 4)`` in {0, 1, 2}."""
    idx = np.asarray(index, dtype=np.int64)
    if np.any((idx < 0) | (idx >= N_STATES)):
        raise ValueError(f"state index must be in 0..{N_STATES - 1}; got {idx.tolist()}")
    return (idx[..., None] // _WEIGHTS) % N_LEVELS
