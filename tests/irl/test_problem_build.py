"""The dense and the sparse routes of ``build_problem`` give the same program, entry for entry.

A dense ``(A, N, N)`` model is turned into the problem's pieces by dense row gathers (fast
for the small programs solved by the thousand); a list of CSR matrices goes the sparse
route. Both must give the same HiGHS program, so that a model's solution does not depend
on how it was stored.
"""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import scipy.sparse as sp

from mairl.irl.highs_backend import build_program
from mairl.irl.problem import UninformativeProblemWarning, build_problem
from mairl.mdp import random_mdp


def canonical(m: sp.spmatrix) -> sp.csr_matrix:
    out = sp.csr_matrix(m, copy=True)
    out.sum_duplicates()
    out.sort_indices()
    return out


def assert_same_matrix(a: sp.spmatrix, b: sp.spmatrix) -> None:
    a, b = canonical(a), canonical(b)
    assert a.shape == b.shape
    np.testing.assert_array_equal(a.indptr, b.indptr)
    np.testing.assert_array_equal(a.indices, b.indices)
    np.testing.assert_array_equal(a.data, b.data)  # bit for bit, not approximately


@pytest.mark.parametrize("seed", range(12))
def test_dense_and_sparse_models_build_the_same_program(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 30))
    n_actions = int(rng.integers(2, 5))
    P, _ = random_mdp(n, n_actions, seed=rng, branching=int(rng.integers(1, n + 1)))
    policy = rng.integers(0, n_actions, size=n)
    if seed % 3:
        policy[rng.random(n) < 0.4] = -1  # mixture rows in P_pi for the hidden states
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UninformativeProblemWarning)
        dense = build_problem(P, policy)
        sparse = build_problem([sp.csr_matrix(m) for m in P], policy)
    np.testing.assert_array_equal(dense.constrained, sparse.constrained)
    np.testing.assert_array_equal(dense.policy, sparse.policy)
    assert_same_matrix(dense.p_pi, sparse.p_pi)
    assert_same_matrix(dense.diff, sparse.diff)
    for regularizer in ("l1", "l2", "linf"):
        kw = dict(regularizer=regularizer, lam=0.3, eps=0.05, theta_max=1.0)
        a, b = build_program(dense, **kw), build_program(sparse, **kw)
        assert_same_matrix(a.matrix, b.matrix)
        np.testing.assert_array_equal(a.matrix.indices, b.matrix.indices)
        np.testing.assert_array_equal(a.matrix.data, b.matrix.data)


def test_dense_route_checks_what_the_sparse_route_checks() -> None:
    P, _ = random_mdp(5, 3, seed=0)
    P[1, 2, 0] += 0.5  # a row that no longer sums to one
    with pytest.raises(ValueError, match="row 2"):
        build_problem(P, np.zeros(5, dtype=int))
