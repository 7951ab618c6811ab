"""Shared helpers of the executor tests: small random per-agent IRL problems."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.mdp import policy_iteration, random_mdp


def _agent_problems(n_agents: int, seed: int = 0) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    rng = np.random.default_rng(seed)
    out = {}
    for i in range(n_agents):
        P, _ = random_mdp(12, 3, seed=rng, branching=4)
        out[f"S{i + 1}"] = (P, policy_iteration(P, rng.normal(size=12)).policy.copy())
    return out


@pytest.fixture
def agent_problems():
    """``agent_problems(n, seed=0) -> {"S1": (P (3, 12, 12), policy (12,)), ...}``."""
    return _agent_problems
