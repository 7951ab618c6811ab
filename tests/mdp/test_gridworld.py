"""mairl.mdp.gridworld: the sparse windy grid world."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.errors import ValidationError
from mairl.irl import solve
from mairl.mdp import evaluate_policy, relative_value_iteration, validate_transitions
from mairl.mdp.gridworld import LEFT, RIGHT, UP, windy_gridworld


def test_transitions_are_stochastic_and_sparse() -> None:
    g = windy_gridworld(7, 5, wind=0.3)
    validate_transitions(g.P)
    assert len(g.P) == 4 and g.P[0].shape == (35, 35)
    for m in g.P:
        assert np.diff(m.indptr).max() <= 5


def test_entries_closed_form() -> None:
    g = windy_gridworld(4, 4, wind=0.2)
    s = 1 * 4 + 1  # interior cell (1, 1)
    up = g.P[UP].toarray()[s]
    assert up[s - 4] == pytest.approx(0.8 + 0.05)
    for other in (s + 4, s - 1, s + 1):
        assert up[other] == pytest.approx(0.05)
    corner = g.P[LEFT].toarray()[0]  # (0, 0): left and up both bump into walls
    assert corner[0] == pytest.approx(0.8 + 0.05 + 0.05)
    assert corner[1] == pytest.approx(0.05) and corner[4] == pytest.approx(0.05)


def test_no_wind_is_deterministic() -> None:
    g = windy_gridworld(1, 3, wind=0.0)
    np.testing.assert_array_equal(g.P[RIGHT].toarray(), [[0, 1, 0], [0, 0, 1], [0, 0, 1]])


@pytest.mark.parametrize(("rows", "cols", "goal"), [(3, 4, None), (5, 5, (0, 0)), (4, 6, (0, 5))])
def test_expert_walks_shortest_paths_and_is_near_optimal(rows, cols, goal) -> None:
    calm = windy_gridworld(rows, cols, wind=0.0, goal=goal)
    gr, gc = calm.goal
    target = gr * cols + gc
    moves = [m.toarray().argmax(axis=1) for m in calm.P]
    for s in range(rows * cols):
        r, c = divmod(s, cols)
        here = s
        for _ in range(abs(r - gr) + abs(c - gc)):
            here = moves[calm.expert[here]][here]
        assert here == target  # reached in exactly the Manhattan distance
    assert moves[calm.expert[target]][target] == target  # and stays there
    g = windy_gridworld(rows, cols, wind=0.3, goal=goal)
    best = relative_value_iteration(g.P, g.reward)
    own = evaluate_policy(g.P, g.expert, g.reward).gain
    assert best.gain - 1e-3 * best.gain <= own <= best.gain + 1e-9
    assert g.reward.sum() == 1.0 and g.reward[target] == 1.0


def test_irl_on_the_sparse_grid_matches_the_dense_reference() -> None:
    g = windy_gridworld(4, 4, wind=0.3)
    ours = solve(g.P, g.expert, lam=0.1, eps=0.05)
    ref = solve(g.P, g.expert, lam=0.1, eps=0.05, solver="cvxpy")
    assert ours.objective == pytest.approx(ref.objective, rel=1e-6)
    assert ours.objective > 0


@pytest.mark.parametrize(
    ("args", "kwargs", "match"),
    [
        ((0, 3), {}, "rows must be a positive int"),
        ((3, 2.5), {}, "cols must be a positive int"),
        ((1, 1), {}, "at least 2 cells"),
        ((3, 3), {"wind": 1.5}, "wind must be a probability"),
        ((3, 3), {"goal": (3, 0)}, "outside the 3 x 3 grid"),
    ],
)
def test_bad_arguments(args, kwargs, match) -> None:
    with pytest.raises(ValidationError, match=match):
        windy_gridworld(*args, **kwargs)
