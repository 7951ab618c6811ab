import numpy as np
import pytest
import scipy.sparse as sp

from mairl.errors import ValidationError
from mairl.mdp import TabularMDP, policy_matrix, random_mdp, validate_reward, validate_transitions


def test_dense_and_sparse_canonical_forms():
    P, _ = random_mdp(6, 2, seed=1)
    assert validate_transitions(P).shape == (2, 6, 6)
    mats = validate_transitions([sp.csr_matrix(m) for m in P])
    assert isinstance(mats, list) and all(sp.isspmatrix_csr(m) for m in mats)


@pytest.mark.parametrize(
    ("P", "message"),
    [
        (np.ones((2, 3)), r"shape \(A, N, N\).*\(2, 3\)"),
        (np.ones((1, 2, 3)) / 3, r"\(1, 2, 3\)"),
        (np.array([[[0.5, 0.6], [0.5, 0.5]]]), r"P\[0\] row 0 sums to 1.1"),
        (np.array([[[1.0, 0.0], [np.nan, 1.0]]]), r"P\[0, 1, 0\] is not finite"),
        (np.array([[[1.5, -0.5], [0.5, 0.5]]]), "negative probability"),
        ("not a matrix", "must be an"),
        ([[["a", "b"]]], "must be numeric"),
    ],
)
def test_bad_transitions_are_named(P, message):
    with pytest.raises(ValidationError, match=message):
        validate_transitions(P)


def test_sparse_shape_mismatch_and_bad_row():
    good = sp.identity(3, format="csr")
    with pytest.raises(ValidationError, match=r"P\[1\] has shape \(2, 2\)"):
        validate_transitions([good, sp.identity(2, format="csr")])
    bad = sp.csr_matrix(np.array([[1.0, 0, 0], [0, 0.5, 0], [0, 0, 1]]))
    with pytest.raises(ValidationError, match=r"P\[1\] row 1 sums to 0.5"):
        validate_transitions([good, bad])


def test_policy_matrix_dense_and_sparse_agree():
    P, _ = random_mdp(5, 3, seed=2)
    pi = np.array([0, 2, 1, 1, 0])
    dense = policy_matrix(P, pi)
    sparse = policy_matrix([sp.csr_matrix(m) for m in P], pi)
    np.testing.assert_allclose(sparse.toarray(), dense)
    np.testing.assert_allclose(dense[1], P[2, 1])


def test_rewards_broadcast_and_checked():
    assert validate_reward([1.0, 2.0], 2, 3).shape == (2, 3)
    with pytest.raises(ValidationError, match=r"shape \(2,\) or \(2, 3\).*\(3,\)"):
        validate_reward([1.0, 2.0, 3.0], 2, 3)
    with pytest.raises(ValidationError, match="not finite"):
        validate_reward([1.0, np.nan], 2, 3)


def test_tabular_mdp_properties():
    P, R = random_mdp(4, 2, seed=0)
    mdp = TabularMDP.create(P, R)
    assert (mdp.n_states, mdp.n_actions, mdp.sparse) == (4, 2, False)
