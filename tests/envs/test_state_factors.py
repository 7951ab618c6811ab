"""The traffic domain's declarations for the tabular tools: phase factors and level features."""

import numpy as np
import pytest

from mairl.envs.traffic.state_codec import (
    N_STATES,
    congestion_features,
    decode_state,
    encode_levels,
    level_features,
    n_states,
    phase_factors,
)
from mairl.errors import ValidationError
from mairl.mdp import (
    FactoredModel,
    decode_factors,
    encode_factors,
    estimate_factored,
    estimate_transitions,
    factored_transitions,
)


def test_four_phase_factors_use_the_existing_state_code():
    structure = phase_factors()
    assert structure.sizes == (3, 3, 3, 3)
    assert structure.n_states == N_STATES and structure.n_actions == 4
    idx = np.arange(N_STATES)
    np.testing.assert_array_equal(decode_factors(idx, structure.sizes), decode_state(idx))
    np.testing.assert_array_equal(encode_factors(decode_state(idx), structure.sizes), idx)
    # action a makes phase a + 1 green: it serves that phase and no other
    np.testing.assert_array_equal(structure.features, np.eye(4, dtype=np.int64))
    assert structure.feature_sizes == (2, 2, 2, 2)


@pytest.mark.parametrize("k", range(1, 9))
def test_k_phase_factors_use_the_k_phase_state_code(k):
    structure = phase_factors(k)
    idx = np.arange(3**k)
    assert structure.n_states == n_states(k) and structure.n_actions == k
    np.testing.assert_array_equal(decode_factors(idx, structure.sizes), decode_state(idx, k))


def test_four_phase_level_features_are_one_hot_of_decode_state():
    phi = level_features()
    assert phi.shape == (N_STATES, 12)
    levels = decode_state(np.arange(N_STATES))
    for phase in range(4):
        block = phi[:, 3 * phase : 3 * phase + 3]
        np.testing.assert_array_equal(block.sum(axis=1), 1.0)
        np.testing.assert_array_equal(block.argmax(axis=1), levels[:, phase])
    # a reward that counts the phases at level H is linear in them
    w = np.tile([0.0, 0.0, 1.0], 4)
    np.testing.assert_array_equal(phi @ w, (levels == 2).sum(axis=1))
    state = encode_levels([2, 0, 1, 2])
    np.testing.assert_array_equal(np.flatnonzero(phi[state]), [2, 3, 7, 11])


@pytest.mark.parametrize("k", [2, 3, 6])
def test_k_phase_level_features_shape_and_blocks(k):
    phi = level_features(k)
    assert phi.shape == (3**k, 3 * k)
    levels = decode_state(np.arange(3**k), k)
    np.testing.assert_array_equal(phi.reshape(-1, k, 3).argmax(axis=2), levels)


@pytest.mark.parametrize("k", [1, 2, 4, 5])
def test_congestion_features_count_crowded_phases_whatever_the_phase(k):
    phi = congestion_features(k)
    assert phi.shape == (3**k, 2)
    levels = decode_state(np.arange(3**k), k)
    for s in range(0, 3**k, max(1, 3**k // 17)):
        lv = levels[s]
        assert phi[s].tolist() == [-float(np.sum(lv >= 1)), -float(np.sum(lv == 2))]
    # phase-blind: permuting the phases' levels leaves the features as they were
    rng = np.random.default_rng(k)
    perm = rng.permutation(k)
    np.testing.assert_array_equal(phi[encode_levels(levels[:, perm], k)], phi)
    # signed as costs: a state one level worse in any phase never scores higher
    assert np.all(phi <= 0) and phi[0].tolist() == [0.0, 0.0]


def test_simulator_names_its_feature_sets():
    from mairl.simulators import make_simulator

    sim = make_simulator("builtin", grid=(1, 1))
    assert sim.reward_features("congestion")["S1"].shape == (81, 2)
    assert sim.reward_features()["S1"].shape == (81, 12)
    with pytest.raises(ValidationError, match=r"reward features must be one of .* got 'counts'"):
        sim.reward_features("counts")


def test_served_or_waiting_model_on_the_four_phase_light():
    # served phases drain, waiting phases fill: two 3 x 3 matrices shared by all phases
    waiting = [[0.6, 0.4, 0.0], [0.0, 0.7, 0.3], [0.0, 0.0, 1.0]]
    served = [[1.0, 0.0, 0.0], [0.5, 0.5, 0.0], [0.1, 0.5, 0.4]]
    structure = phase_factors()
    model = FactoredModel.create(structure, [[waiting, served]] * 4)
    P = factored_transitions(model, sparse=False)
    s = encode_levels([2, 1, 0, 0])
    # action 0 serves phase 1 (level H): it can fall to L; phase 2 (M) waits and can rise to H
    assert P[0, s, encode_levels([0, 2, 1, 0])] == pytest.approx(0.1 * 0.3 * 0.4 * 0.6)
    assert P[1, s, encode_levels([1, 1, 0, 0])] == 0.0  # under action 1, phase 1 waits at H
    # from 60,000 tuples (185 per pair) the factored estimate is far closer to the model
    rng = np.random.default_rng(0)
    n = 60_000
    states, actions = rng.integers(N_STATES, size=n), rng.integers(4, size=n)
    cdf = np.cumsum(P[actions, states], axis=1)
    nexts = np.minimum((cdf < rng.random((n, 1))).sum(axis=1), N_STATES - 1)
    fac = factored_transitions(estimate_factored(states, actions, nexts, structure=structure).model)
    tab = estimate_transitions(states, actions, nexts, n_states=N_STATES, n_actions=4).P
    assert np.abs(fac - P).max() < 0.03 < np.abs(tab - P).max()


@pytest.mark.parametrize("bad", [0, -1, True, 2.0, "4"])
def test_bad_phase_counts_are_named(bad):
    with pytest.raises(ValidationError, match="n_phases must be a positive integer"):
        phase_factors(bad)
    with pytest.raises(ValidationError, match="n_phases must be a positive integer"):
        level_features(bad)


@pytest.mark.parametrize("k", [1, 2, 4])
def test_phase_cost_features_are_each_phases_own_congestion(k):
    from mairl.envs.traffic.state_codec import phase_cost_features, reward_features

    phi = phase_cost_features(k)
    assert phi.shape == (3**k, 2 * k)
    levels = decode_state(np.arange(3**k), k)
    for j in range(k):
        np.testing.assert_array_equal(phi[:, 2 * j], -(levels[:, j] >= 1).astype(float))
        np.testing.assert_array_equal(phi[:, 2 * j + 1], -(levels[:, j] == 2).astype(float))
    # summed over the phases: the phase-blind costs
    np.testing.assert_array_equal(phi[:, 0::2].sum(axis=1), congestion_features(k)[:, 0])
    np.testing.assert_array_equal(phi[:, 1::2].sum(axis=1), congestion_features(k)[:, 1])
    np.testing.assert_array_equal(reward_features("phase-costs", k), phi)
