"""Maximal end components of a tabular MDP.

An *end component* is a set of states ``E`` with, for each of its states, a non-empty set of
actions whose successors all lie in ``E``, such that ``E`` is strongly connected using only
those actions: a set where some policy can keep the chain forever, visiting all of it. Every
recurrent class of every policy lies inside a maximal one. An MDP with a single maximal end
component is weakly communicating: its optimal gain (hard or soft) is the same from every
state, so the average-reward Bellman equations with one gain have a solution.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from mairl.mdp.model import Transitions, shape_of


def maximal_end_components(P: Transitions) -> tuple[np.ndarray, ...]:
    """The maximal end components of a canonical model ``P``, as sorted state-index arrays.

    The standard refinement: take the strongly connected components of the graph of the
    allowed actions, disallow every action that can leave its state's component, drop states
    with no allowed action left, and repeat until nothing changes. ``O(passes * nnz(P))``.
    """
    n_actions, n = shape_of(P)
    mats = [sp.csr_matrix(P[a]) for a in range(n_actions)]
    for m in mats:
        m.eliminate_zeros()
    rows = [np.repeat(np.arange(n), np.diff(m.indptr)) for m in mats]
    allowed = np.ones((n, n_actions), dtype=bool)
    alive = np.ones(n, dtype=bool)
    while True:
        graph = sum(sp.diags(allowed[:, a].astype(np.float64)) @ mats[a] for a in range(n_actions))
        _, labels = connected_components(sp.csr_matrix(graph), directed=True, connection="strong")
        labels = np.where(alive, labels, -1 - np.arange(n))  # a dropped state is nobody's
        changed = False
        for a, m in enumerate(mats):
            leaves = np.zeros(n, dtype=bool)
            leaves[rows[a][labels[m.indices] != labels[rows[a]]]] = True
            newly = allowed[:, a] & leaves
            if newly.any():
                allowed[newly, a] = False
                changed = True
        dropped = alive & ~allowed.any(axis=1)
        if dropped.any():
            alive[dropped] = False
            changed = True
        if not changed:
            break
    kept = np.flatnonzero(alive)
    return tuple(kept[labels[kept] == c] for c in np.unique(labels[kept]))
