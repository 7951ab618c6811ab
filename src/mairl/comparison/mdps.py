"""Benchmark MDPs with known rewards: Ng & Russell's windy grid world, Levine et
al.'s objectworld and random Garnet MDPs.

Every generator returns a :class:`BenchmarkMDP`: canonical transitions ``P``
(see :mod:`mairl.mdp.model`), the true state reward ``(N,)`` and metadata. Grid
cells are numbered row by row from the top-left corner, ``cell = row * size + col``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from mairl.errors import ValidationError
from mairl.mdp.gridworld import windy_gridworld
from mairl.mdp.model import ModelSizes, Transitions, validate_transitions

ACTION_NAMES = ("up", "down", "left", "right", "stay")
# Above this many states generators return CSR matrices.
DENSE_LIMIT = 400


@dataclass(frozen=True)
class BenchmarkMDP(ModelSizes):
    """An MDP with a known reward.

    ``P``: canonical transitions, ``(A, N, N)`` ndarray or list of ``A`` CSR
    ``(N, N)``; ``reward``: ``(N,)`` true state reward; ``features``: optional
    ``(N, K)`` state features of the reward family; ``metadata``: generator
    parameters and anything else a benchmark needs (JSON-friendly values).
    """

    name: str
    P: Transitions
    reward: np.ndarray
    features: np.ndarray | None = None
    metadata: dict = field(default_factory=dict)


def _finish(mats: list[sp.csr_matrix], sparse: bool | None) -> Transitions:
    n = mats[0].shape[0]
    use_sparse = n > DENSE_LIMIT if sparse is None else sparse
    if use_sparse:
        return validate_transitions([sp.csr_matrix(m) for m in mats])
    return validate_transitions(np.stack([m.toarray() for m in mats]))


def _check_size(name: str, value: int, low: int) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < low:
        raise ValidationError(f"{name} must be an integer >= {low}; got {value!r}")
    return int(value)


def _check_prob(name: str, value: float) -> float:
    if not 0.0 <= float(value) <= 1.0:
        raise ValidationError(f"{name} must be a probability in [0, 1]; got {value!r}")
    return float(value)


def grid_transitions(
    size: int, *, wind: float = 0.3, stay_action: bool = False, sparse: bool | None = None
) -> Transitions:
    """Transitions of a ``size x size`` windy grid (wraps ``mairl.mdp.gridworld``).

    With probability ``1 - wind`` the intended move happens; with probability
    ``wind`` the agent moves in one of the four directions chosen uniformly (Ng
    & Russell 2000). A move into a wall leaves the agent where it is. Actions
    are those of ``windy_gridworld`` (0 up, 1 down, 2 left, 3 right) and, when
    ``stay_action``, 4 stay (intended: no move; the wind still blows). Returns
    ``A`` matrices of shape ``(N, N)``, ``N = size**2``.
    """
    size = _check_size("size", size, 2)
    wind = _check_prob("wind", wind)
    mats = list(windy_gridworld(size, size, wind=wind).P)
    if stay_action:
        # The mean of the four actions is the uniform random move, whatever the wind.
        uniform = (mats[0] + mats[1] + mats[2] + mats[3]) * 0.25
        mats.append(sp.csr_matrix((1.0 - wind) * sp.identity(size * size) + wind * uniform))
    return _finish(mats, sparse)


def gridworld(
    size: int = 5,
    *,
    wind: float = 0.3,
    goals: dict[int, float] | None = None,
    sparse: bool | None = None,
) -> BenchmarkMDP:
    """Ng & Russell's grid world: reward 1 in the top-right cell, 0 elsewhere.

    ``goals`` maps cells to rewards and replaces the default goal. Every policy
    is unichain and aperiodic when ``wind > 0`` (the wind reaches every
    neighbour), so gains are well defined.
    """
    P = grid_transitions(size, wind=wind, sparse=sparse)
    n = size * size
    goals = {size - 1: 1.0} if goals is None else dict(goals)
    reward = np.zeros(n)
    for cell, value in goals.items():
        if not 0 <= int(cell) < n:
            raise ValidationError(f"goal cell {cell} is out of range 0..{n - 1}")
        reward[int(cell)] = float(value)
    meta = {
        "family": "gridworld",
        "size": size,
        "wind": wind,
        "goals": {int(k): float(v) for k, v in goals.items()},
    }
    return BenchmarkMDP(f"gridworld{size}", P, reward, np.eye(n), meta)


def objectworld(
    size: int = 10,
    *,
    n_objects: int = 8,
    n_colours: int = 2,
    wind: float = 0.3,
    seed: int | np.random.Generator | None = None,
    sparse: bool | None = None,
) -> BenchmarkMDP:
    """Levine, Popović & Koltun's (2011) objectworld on a ``size x size`` grid.

    ``n_objects`` objects sit on distinct random cells, each with a random
    outer and inner colour out of ``n_colours``. Reward (Euclidean distances
    between cells): ``+1`` within distance 3 of an object of outer colour 0 and
    within distance 2 of one of outer colour 1; ``-1`` within distance 3 of
    outer colour 0 only; ``0`` otherwise. Five actions (four moves and stay).

    ``features`` are the ``2 * n_colours * size`` binary features "within
    distance ``d`` of an object whose outer (then inner) colour is ``c``",
    ``d = 1..size``; the reward is a (non-linear) function of them.
    """
    size = _check_size("size", size, 2)
    n_colours = _check_size("n_colours", n_colours, 2)
    n = size * size
    n_objects = _check_size("n_objects", n_objects, 1)
    if n_objects > n:
        raise ValidationError(f"n_objects = {n_objects} exceeds the number of cells {n}")
    rng = np.random.default_rng(seed)
    cells = rng.choice(n, size=n_objects, replace=False)
    outer = rng.integers(n_colours, size=n_objects)
    inner = rng.integers(n_colours, size=n_objects)
    rows, cols = np.divmod(np.arange(n), size)
    obj_r, obj_c = np.divmod(cells, size)
    dist = np.hypot(rows[:, None] - obj_r[None, :], cols[:, None] - obj_c[None, :])  # (N, O)

    def nearest(colours: np.ndarray, c: int) -> np.ndarray:
        mask = colours == c
        return dist[:, mask].min(axis=1) if mask.any() else np.full(n, np.inf)

    near0, near1 = nearest(outer, 0), nearest(outer, 1)
    reward = np.where(near0 <= 3, np.where(near1 <= 2, 1.0, -1.0), 0.0)
    feats = []
    for colours in (outer, inner):
        for c in range(n_colours):
            d = nearest(colours, c)
            feats.append((d[:, None] <= np.arange(1, size + 1)[None, :]).astype(np.float64))
    P = grid_transitions(size, wind=wind, stay_action=True, sparse=sparse)
    meta = {
        "family": "objectworld",
        "size": size,
        "wind": wind,
        "n_objects": n_objects,
        "n_colours": n_colours,
        "object_cells": cells.tolist(),
        "outer": outer.tolist(),
        "inner": inner.tolist(),
    }
    return BenchmarkMDP(f"objectworld{size}", P, reward, np.hstack(feats), meta)


def garnet(
    n_states: int = 50,
    n_actions: int = 4,
    *,
    branching: int = 3,
    restart: float = 0.05,
    reward_density: float = 0.2,
    seed: int | np.random.Generator | None = None,
    sparse: bool | None = None,
) -> BenchmarkMDP:
    """A random Garnet MDP (Archibald et al. 1995; Bhatnagar et al. 2009).

    Each ``(s, a)`` moves to ``branching`` distinct random states with
    probabilities given by the gaps of ``branching - 1`` sorted uniform cut
    points. With probability ``restart`` every transition instead goes to
    state 0, which makes every policy unichain and aperiodic (needed for a
    well-defined gain; set ``restart=0`` for the plain Garnet). The reward is
    sparse: a random ``reward_density`` fraction of the states (at least one)
    gets a reward uniform on ``[0, 1)``, the rest 0.
    """
    n_states = _check_size("n_states", n_states, 1)
    n_actions = _check_size("n_actions", n_actions, 1)
    branching = _check_size("branching", branching, 1)
    if branching > n_states:
        raise ValidationError(f"branching = {branching} exceeds n_states = {n_states}")
    restart = _check_prob("restart", restart)
    reward_density = _check_prob("reward_density", reward_density)
    rng = np.random.default_rng(seed)
    mats = []
    for _ in range(n_actions):
        succ = np.argsort(rng.random((n_states, n_states)), axis=1)[:, :branching]
        cuts = np.sort(rng.random((n_states, branching - 1)), axis=1)
        probs = np.diff(
            np.concatenate([np.zeros((n_states, 1)), cuts, np.ones((n_states, 1))], axis=1), axis=1
        )
        m = sp.csr_matrix(
            (probs.ravel(), (np.repeat(np.arange(n_states), branching), succ.ravel())),
            shape=(n_states, n_states),
        )
        jump = sp.csr_matrix(
            (np.ones(n_states), (np.arange(n_states), np.zeros(n_states, int))),
            shape=(n_states, n_states),
        )
        mats.append((1.0 - restart) * m + restart * jump)
    reward = np.zeros(n_states)
    k = max(1, round(reward_density * n_states))
    reward[rng.choice(n_states, size=k, replace=False)] = rng.random(k)
    meta = {
        "family": "garnet",
        "n_states": n_states,
        "n_actions": n_actions,
        "branching": branching,
        "restart": restart,
        "reward_density": reward_density,
    }
    return BenchmarkMDP(f"garnet{n_states}", _finish(mats, sparse), reward, np.eye(n_states), meta)
