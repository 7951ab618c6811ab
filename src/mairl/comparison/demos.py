"""Sampled demonstrations: expert trajectories and exploratory transitions.

A demonstration set is three int64 arrays ``states, actions, next_states`` of
equal length (one ``(s, a, s')`` tuple per entry), the input of
:func:`mairl.mdp.estimate_transitions` and :func:`mairl.mdp.expert_policy`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from mairl.errors import ValidationError
from mairl.mdp.estimation import TransitionEstimate, estimate_transitions, expert_policy
from mairl.mdp.model import Transitions, shape_of, validate_policy, validate_transitions


@dataclass(frozen=True)
class Tuples:
    """``(T,)`` int64 arrays of observed transitions."""

    states: np.ndarray
    actions: np.ndarray
    next_states: np.ndarray

    def __len__(self) -> int:
        return int(self.states.size)

    def concat(self, other: Tuples) -> Tuples:
        return Tuples(
            *(
                np.concatenate([x, y])
                for x, y in zip(self.as_tuple(), other.as_tuple(), strict=True)
            )
        )

    def as_tuple(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self.states, self.actions, self.next_states


def _stacked(P: Transitions) -> sp.csr_matrix:
    mats = list(P) if isinstance(P, np.ndarray) else P
    return sp.csr_matrix(sp.vstack([sp.csr_matrix(m) for m in mats]))


def _sample(
    stack: sp.csr_matrix,
    n: int,
    n_actions: int,
    pi: np.ndarray,
    lengths: list[int],
    explore: float,
    rng: np.random.Generator,
) -> Tuples:
    """Trajectories of the given lengths from uniformly random starts."""
    indptr, indices, cums = stack.indptr, stack.indices, np.cumsum(stack.data)
    total = int(sum(lengths))
    s = np.empty(total, dtype=np.int64)
    a = np.empty(total, dtype=np.int64)
    s2 = np.empty(total, dtype=np.int64)
    explore_draw = rng.random(total)
    random_action = rng.integers(n_actions, size=total)
    u = rng.random(total)
    starts = rng.integers(n, size=len(lengths))
    t = 0
    for episode, length in enumerate(lengths):
        state = int(starts[episode])
        for _ in range(length):
            act = int(random_action[t]) if explore_draw[t] < explore else int(pi[state])
            row = act * n + state
            lo, hi = indptr[row], indptr[row + 1]
            base = cums[lo - 1] if lo > 0 else 0.0
            target = base + u[t] * (cums[hi - 1] - base)
            k = int(np.searchsorted(cums[lo:hi], target, side="right"))
            nxt = int(indices[lo + min(k, hi - lo - 1)])
            s[t], a[t], s2[t] = state, act, nxt
            state = nxt
            t += 1
    return Tuples(s, a, s2)


def trajectories(
    P: object,
    policy: object,
    n_tuples: int,
    *,
    length: int = 50,
    explore: float = 0.0,
    seed: int | np.random.Generator | None = None,
) -> Tuples:
    """``n_tuples`` transitions as trajectories of ``length`` steps (the last one
    shorter) from uniformly random start states.

    The action in ``s`` is ``policy[s]``, or with probability ``explore`` a
    uniformly random action. Dense and sparse ``P`` give the same draws for the
    same seed.
    """
    canon = validate_transitions(P)
    n_actions, n = shape_of(canon)
    pi = validate_policy(policy, n, n_actions)
    if not 0.0 <= explore <= 1.0:
        raise ValidationError(f"explore must be a probability in [0, 1]; got {explore}")
    if n_tuples < 1 or length < 1:
        raise ValidationError(f"n_tuples and length must be >= 1; got {n_tuples}, {length}")
    lengths = [min(length, n_tuples - k) for k in range(0, int(n_tuples), length)]
    rng = np.random.default_rng(seed)
    return _sample(_stacked(canon), n, n_actions, pi, lengths, explore, rng)


@dataclass(frozen=True)
class DemoData:
    """What every IRL method gets: expert tuples, all tuples, and derived inputs.

    ``expert``: the expert's tuples; ``model``: transitions estimated from
    the expert's and the exploratory tuples; ``policy``: ``(N,)`` most frequent
    demonstrated action, ``-1`` where never visited.
    """

    expert: Tuples
    explore: Tuples
    model: TransitionEstimate
    policy: np.ndarray


def make_demo_data(
    P: Transitions,
    expert: np.ndarray,
    n_demos: int,
    *,
    n_explore: int | None = None,
    length: int = 50,
    seed: int | np.random.Generator | None = None,
) -> DemoData:
    """Sample ``n_demos`` expert tuples and ``n_explore`` (default ``n_demos``)
    uniformly random-action tuples, and estimate the model from both.

    The exploratory tuples are needed because a deterministic expert never shows
    what its other actions do (docs/theory.md, section 3). Unseen pairs use the
    estimator's default ``"pool"`` rule.
    """
    rng = np.random.default_rng(seed)
    n_actions, n = shape_of(P)
    demo = trajectories(P, expert, n_demos, length=length, seed=rng)
    n_explore = n_demos if n_explore is None else n_explore
    explore = trajectories(P, expert, n_explore, length=length, explore=1.0, seed=rng)
    both = demo.concat(explore)
    model = estimate_transitions(*both.as_tuple(), n_states=n, n_actions=n_actions)
    policy = expert_policy(demo.states, demo.actions, n_states=n, n_actions=n_actions)
    return DemoData(demo, explore, model, policy)
