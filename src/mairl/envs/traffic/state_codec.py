"""The discrete local state of one signal with K green phases: 3^K states.

Each green phase has a density level ``L`` (0), ``M`` (1) or ``H`` (2) of the vehicles it
would serve; the first phase is the most significant base-3 digit,
``index = sum_k level_k 3^(K-1-k)``. Both simulators use this code: the built-in grid's
signals have K = 4 phases (1 = north-south through, 2 = east-west through, 3 and 4 = the
protected left turns of each opposing pair; ``index = c1*27 + c2*9 + c3*3 + c4``, 81
states), a SUMO light has as many as its program's green phases. Actions are 0-based:
action ``k`` makes phase ``k + 1`` green.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from mairl.errors import ValidationError

if TYPE_CHECKING:
    from mairl.mdp.factored import FactorStructure

N_PHASES = 4
N_LEVELS = 3
N_STATES = N_LEVELS**N_PHASES
LEVEL_NAMES = ("L", "M", "H")


def n_states(n_phases: int = N_PHASES) -> int:
    """Number of local states of a signal with ``n_phases`` green phases (``3^K``)."""
    if isinstance(n_phases, bool) or not isinstance(n_phases, (int, np.integer)) or n_phases < 1:
        raise ValidationError(f"n_phases must be a positive integer; got {n_phases!r}")
    return int(N_LEVELS**n_phases)


def _weights(n_phases: int) -> np.ndarray:
    return N_LEVELS ** np.arange(n_phases - 1, -1, -1, dtype=np.int64)


def encode_levels(levels: object, n_phases: int | None = None) -> int | np.ndarray:
    """Levels ``(..., K)`` with entries in {0, 1, 2} -> state index (int or array ``(...)``).

    ``n_phases`` (default: the last axis's length) is checked against the last axis.
    """
    arr = np.asarray(levels)
    k = arr.shape[-1] if arr.ndim and n_phases is None else n_phases
    if k is None or arr.shape[-1:] != (k,):
        raise ValidationError(
            f"levels must have a last axis of length {k or 'K >= 1'}; got shape {arr.shape}"
        )
    n_states(k)  # validates K
    if arr.size and (not np.issubdtype(arr.dtype, np.integer) or arr.min() < 0 or arr.max() > 2):
        raise ValidationError(f"levels must be integers in 0..{N_LEVELS - 1}; got {arr.tolist()}")
    out = arr.astype(np.int64) @ _weights(k)
    return int(out) if out.ndim == 0 else out


def decode_state(index: object, n_phases: int = N_PHASES) -> np.ndarray:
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


# --- What the traffic domain declares to the tabular tools (mairl.mdp.factored). Their
# imports stay inside the functions so that the simulators do not load scipy.


def phase_factors(n_phases: int = N_PHASES) -> FactorStructure:
    """The factors of a signal with ``K = n_phases`` green phases and ``K`` actions.

    One factor per phase with the 3 density levels (in the state code above); the
    feature of action ``a`` for phase ``k`` is 1 if the action serves the phase
    (``a == k``: action ``a`` makes phase ``a + 1`` green) and 0 otherwise. So each
    phase's level moves by one of two 3 x 3 matrices, served or waiting.
    """
    from mairl.mdp.factored import FactorStructure

    n_states(n_phases)  # validates K
    return FactorStructure.create((N_LEVELS,) * n_phases, np.eye(n_phases, dtype=np.int64))


def level_features(n_phases: int = N_PHASES) -> np.ndarray:
    """Reward features ``(3^K, 3K)``: column ``3 k + l`` is 1 where phase ``k + 1`` has level ``l``.

    One-hot of each phase's level, for rewards linear in them: ``theta = Phi @ w``.
    """
    from mairl.mdp.factored import one_hot_features

    n_states(n_phases)  # validates K
    return one_hot_features((N_LEVELS,) * n_phases)


def congestion_features(n_phases: int = N_PHASES) -> np.ndarray:
    """Reward features ``(3^K, 2)``, the same for every phase and signed as costs.

    Column 0 is minus the number of phases at level M or above, column 1 minus the number
    at level H. With ``known_signs`` (weights ``w >= 0``, ``sum w = 1``, see
    :func:`mairl.irl.solve`) the reward is ``-(w_0 #{phases >= M} + w_1 #{phases = H})``:
    every phase's congestion costs alike and more of it never earns reward. The IRL program
    then learns only how much a heavy queue costs against a medium one, not the expert's
    priorities between phases (which :func:`level_features` can reproduce).
    """
    per_phase = phase_cost_features(n_phases).reshape(-1, n_phases, 2)
    return per_phase.sum(axis=1)  # each level's costs summed over the phases


def phase_cost_features(n_phases: int = N_PHASES) -> np.ndarray:
    """Reward features ``(3^K, 2K)``, each phase's own congestion signed as a cost.

    Column ``2 k`` is minus 1 where phase ``k + 1`` is at level M or above, column ``2 k + 1``
    minus 1 where it is at H. With ``known_signs`` the reward is a weighted sum of the
    phases' costs (weights >= 0, sum 1): more congestion on any phase never earns reward,
    and the program learns how much each phase's queue costs (signals whose phases differ,
    as SUMO's turn phases and lane counts do); :func:`congestion_features` is the sum of
    these columns over the phases.
    """
    lv = decode_state(np.arange(n_states(n_phases)), n_phases)
    costs = np.stack([lv >= 1, lv == 2], axis=2)  # (N, K, 2)
    return -costs.reshape(lv.shape[0], 2 * n_phases).astype(np.float64)


def reward_features(kind: str, n_phases: int = N_PHASES) -> np.ndarray:
    """The named feature set for a signal of ``n_phases`` phases: ``"phase-levels"``
    (:func:`level_features`), ``"congestion"`` (:func:`congestion_features`) or
    ``"phase-costs"`` (:func:`phase_cost_features`)."""
    make = {"phase-levels": level_features, "congestion": congestion_features,
            "phase-costs": phase_cost_features}  # fmt: skip
    if kind not in make:
        raise ValidationError(f"reward features must be one of {tuple(make)}; got {kind!r}")
    return make[kind](n_phases)
