"""A sparse windy grid world, for IRL tests and benchmarks at sizes where dense fails.

``rows x cols`` cells, state ``s = row * cols + col``; actions 0 up, 1 down, 2 left,
3 right. The intended move happens with probability ``1 - wind``; with probability
``wind`` the wind picks one of the four moves uniformly instead. A move off the grid
leaves the agent in place. Every row has at most 5 non-zeros, so ``P`` is a list of
four CSR matrices with ``O(N)`` storage.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from mairl.errors import ValidationError

UP, DOWN, LEFT, RIGHT = 0, 1, 2, 3
_MOVES = ((-1, 0), (1, 0), (0, -1), (0, 1))


@dataclass(frozen=True)
class GridWorld:
    """A windy grid world.

    Attributes:
        P: list of 4 CSR matrices ``(N, N)``, ``N = rows * cols``.
        reward: ``(N,)``, 1 at the goal cell and 0 elsewhere.
        expert: ``(N,)`` a shortest-path policy to the goal, along the longer axis first; at
            the goal it pushes into a wall when there is one. Near-optimal for ``reward``, not
            exactly optimal (the optimum also uses walls as shelter from the wind).
        rows, cols, wind, goal: the parameters.
    """

    P: list[sp.csr_matrix]
    reward: np.ndarray
    expert: np.ndarray
    rows: int
    cols: int
    wind: float
    goal: tuple[int, int]

    @property
    def n_states(self) -> int:
        return self.rows * self.cols


def _move_matrix(rows: int, cols: int, d: int) -> sp.csr_matrix:
    r, c = np.divmod(np.arange(rows * cols), cols)
    dr, dc = _MOVES[d]
    nr = np.clip(r + dr, 0, rows - 1)
    nc = np.clip(c + dc, 0, cols - 1)
    n = rows * cols
    return sp.csr_matrix((np.ones(n), (np.arange(n), nr * cols + nc)), shape=(n, n))


def windy_gridworld(
    rows: int, cols: int, *, wind: float = 0.3, goal: tuple[int, int] | None = None
) -> GridWorld:
    """Build a :class:`GridWorld`; ``goal`` defaults to the bottom-right corner."""
    for name, value in (("rows", rows), ("cols", cols)):
        if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
            raise ValidationError(f"{name} must be a positive int; got {value!r}")
    if not (isinstance(wind, (int, float)) and 0.0 <= float(wind) <= 1.0):
        raise ValidationError(f"wind must be a probability in [0, 1]; got {wind!r}")
    if rows * cols < 2:
        raise ValidationError(f"the grid needs at least 2 cells; got {rows} x {cols}")
    gr, gc = (rows - 1, cols - 1) if goal is None else goal
    if not (0 <= gr < rows and 0 <= gc < cols):
        raise ValidationError(f"goal {goal} is outside the {rows} x {cols} grid")
    moves = [_move_matrix(rows, cols, d) for d in range(4)]
    drift = (float(wind) / 4.0) * (moves[0] + moves[1] + moves[2] + moves[3])
    P = [sp.csr_matrix((1.0 - float(wind)) * m + drift) for m in moves]
    for m in P:
        m.sum_duplicates()
        m.eliminate_zeros()

    n = rows * cols
    r, c = np.divmod(np.arange(n), cols)
    # Move along the axis with the larger remaining distance: staying off the walls
    # lets the wind push towards the goal as often as away from it.
    vertical = np.abs(gr - r) >= np.abs(gc - c)
    expert = np.select(
        [vertical & (r < gr), vertical & (r > gr), c < gc, c > gc],
        [DOWN, UP, RIGHT, LEFT],
        default=-1,
    ).astype(np.int64)
    at_goal = gr * cols + gc
    wall = [
        a
        for a, hit in (
            (DOWN, gr == rows - 1),
            (UP, gr == 0),
            (RIGHT, gc == cols - 1),
            (LEFT, gc == 0),
        )
        if hit
    ]
    expert[at_goal] = wall[0] if wall else UP
    reward = np.zeros(n)
    reward[at_goal] = 1.0
    return GridWorld(P, reward, expert, int(rows), int(cols), float(wind), (int(gr), int(gc)))
