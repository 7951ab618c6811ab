"""tables_from_transitions: the successor lists of a given model, against a row-by-row
reading of the same model and against the matrices they describe."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from mairl.rl.tables import tables_from_transitions, tables_to_dense


def _row_by_row(P, n_states, n_actions):
    """Each (s, a)'s positive entries read one row at a time (dense: by column; CSR: as
    stored), probabilities normalised, padded to the widest row."""
    rows = {}
    for a in range(n_actions):
        mat = P[a]
        for s in range(n_states):
            if isinstance(mat, np.ndarray):
                idx = np.flatnonzero(mat[s] > 0)
                val = mat[s, idx]
            else:
                lo, hi = mat.indptr[s], mat.indptr[s + 1]
                keep = mat.data[lo:hi] > 0
                idx, val = mat.indices[lo:hi][keep], mat.data[lo:hi][keep]
            rows[s, a] = (idx, val / val.sum())
    width = max(1, max(idx.size for idx, _ in rows.values()))
    succ = np.zeros((n_states, n_actions, width), dtype=np.int32)
    cnt = np.zeros((n_states, n_actions, width))
    nsucc = np.zeros((n_states, n_actions), dtype=np.int32)
    for (s, a), (idx, val) in rows.items():
        succ[s, a, : idx.size], cnt[s, a, : idx.size], nsucc[s, a] = idx, val, idx.size
    return succ, cnt, nsucc


@st.composite
def models(draw):
    n = draw(st.integers(1, 7))
    n_actions = draw(st.integers(1, 3))
    rng = np.random.default_rng(draw(st.integers(0, 2**31)))
    P = rng.random((n_actions, n, n)) * (rng.random((n_actions, n, n)) < draw(st.floats(0.1, 1)))
    P[:, np.arange(n), rng.integers(n, size=n)] += 0.5  # every row has a successor
    P /= P.sum(axis=2, keepdims=True)
    return P


@settings(max_examples=60, deadline=None)
@given(P=models(), sparse=st.booleans(), shuffle=st.booleans())
def test_tables_match_a_row_by_row_reading(P, sparse, shuffle):
    n_actions, n, _ = P.shape
    given_model = P
    if sparse:
        mats = [sp.csr_matrix(m) for m in P]
        if shuffle:  # CSR rows whose column indices are not sorted
            for m in mats:
                for s in range(n):
                    lo, hi = m.indptr[s], m.indptr[s + 1]
                    m.indices[lo:hi], m.data[lo:hi] = m.indices[lo:hi][::-1], m.data[lo:hi][::-1]
        given_model = mats
    out = tables_from_transitions(given_model, n_states=n, n_actions=n_actions)
    canon = given_model if sparse else P
    succ, cnt, nsucc = _row_by_row(canon, n, n_actions)
    np.testing.assert_array_equal(out["succ"], succ)
    np.testing.assert_allclose(out["cnt"], cnt, rtol=0, atol=1e-15)
    np.testing.assert_array_equal(out["nsucc"], nsucc)
    np.testing.assert_array_equal(out["total"], 1.0)
    np.testing.assert_allclose(tables_to_dense(out), P, atol=1e-12)


def test_a_deterministic_model_has_one_successor_each():
    P = np.zeros((2, 3, 3))
    P[0, [0, 1, 2], [1, 2, 0]] = 1.0
    P[1, [0, 1, 2], [0, 0, 0]] = 1.0
    out = tables_from_transitions(P, n_states=3, n_actions=2)
    assert out["succ"].shape == (3, 2, 1)
    np.testing.assert_array_equal(out["succ"][:, 0, 0], [1, 2, 0])
    np.testing.assert_array_equal(out["succ"][:, 1, 0], [0, 0, 0])
    np.testing.assert_array_equal(out["cnt"], 1.0)
    np.testing.assert_array_equal(out["nsucc"], 1)
