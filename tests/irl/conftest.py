"""Random IRL problems with a planted reward, shared by the IRL tests (fixture ``planted``)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pytest

from mairl.mdp import policy_iteration, random_mdp


@dataclass(frozen=True)
class PlantedCase:
    P: np.ndarray  # (A, N, N)
    reward: np.ndarray  # (N,) planted state reward
    expert: np.ndarray  # (N,) average-reward optimal for `reward` (-1 where hidden)
    lam: float
    eps: float


def planted_case(seed: int, *, partial: bool = False) -> PlantedCase:
    """A random unichain MDP (3..12 states, 2..4 actions) and its optimal policy."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 13))
    n_actions = int(rng.integers(2, 5))
    branching = int(rng.integers(1, n + 1))
    P, _ = random_mdp(n, n_actions, seed=rng, branching=branching)
    reward = rng.normal(size=n)
    expert = policy_iteration(P, reward).policy.copy()
    if partial:
        hidden = rng.random(n) < 0.3
        expert[hidden] = -1
    lam = float(rng.choice([0.0, 0.01, 0.1, 0.5]))
    eps = float(rng.choice([0.01, 0.05, 0.2]))
    return PlantedCase(P, reward, expert, lam, eps)


@pytest.fixture(scope="session")
def planted():
    """The :func:`planted_case` factory."""
    return planted_case
