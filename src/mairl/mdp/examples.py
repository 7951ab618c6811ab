"""Small example MDPs for tests, documentation and the quick start."""

from __future__ import annotations

import numpy as np

from mairl.errors import ValidationError


def random_mdp(
    n_states: int,
    n_actions: int,
    *,
    seed: int | np.random.Generator | None = None,
    branching: int | None = None,
    restart: float = 0.05,
) -> tuple[np.ndarray, np.ndarray]:
    """A random unichain MDP: ``(P (A, N, N), reward (N, A))``.

    Each row has ``branching`` random successors (all states when ``None``)
    with Dirichlet(1) weights; every row also moves to state 0 with probability
    ``restart``, so every policy has state 0 in its single recurrent class
    and is aperiodic. Rewards are uniform on [0, 1).
    """
    if n_states < 1 or n_actions < 1:
        raise ValidationError(f"need n_states, n_actions >= 1; got {n_states}, {n_actions}")
    if not 0.0 < restart <= 1.0:
        raise ValidationError(f"restart must be in (0, 1]; got {restart}")
    k = n_states if branching is None else branching
    if not 1 <= k <= n_states:
        raise ValidationError(f"branching must be in 1..{n_states}; got {branching}")
    rng = np.random.default_rng(seed)
    P = np.zeros((n_actions, n_states, n_states))
    for a in range(n_actions):
        for s in range(n_states):
            succ = rng.choice(n_states, size=k, replace=False)
            P[a, s, succ] = rng.dirichlet(np.ones(k))
    P *= 1.0 - restart
    P[:, :, 0] += restart
    return P, rng.random((n_states, n_actions))


def cycle_mdp(n_states: int, reward: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """A deterministic cycle ``0 -> 1 -> ... -> 0`` with one action (period ``N``).

    Its gain is the mean reward; plain value iteration oscillates on it.
    """
    P = np.zeros((1, n_states, n_states))
    P[0, np.arange(n_states), (np.arange(n_states) + 1) % n_states] = 1.0
    r = np.arange(n_states, dtype=float) if reward is None else np.asarray(reward, dtype=float)
    return P, r.reshape(n_states, 1)
