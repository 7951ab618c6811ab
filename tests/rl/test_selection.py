"""Action selection and schedules."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats

from mairl.errors import ValidationError
from mairl.rl import HLearner, Schedule
from mairl.rl.kernels import BOLTZMANN, EPSILON, GREEDY, select_action
from mairl.rl.selection import boltzmann_probabilities

VALUES = np.array([0.3, 1.2, -0.5, 1.1])


def draw(mode: int, param: float, n: int, seed: int = 0, q: np.ndarray = VALUES) -> np.ndarray:
    rng = np.random.default_rng(seed)
    acts = [select_action(q, mode, param, u) for u in rng.random(n)]
    return np.bincount(acts, minlength=q.size)


@pytest.mark.parametrize("temperature", [0.0, 1e-12, 1e-6, 1e-3])
def test_boltzmann_at_zero_temperature_is_greedy(temperature: float) -> None:
    counts = draw(BOLTZMANN, temperature, 2000)
    assert counts[1] == 2000


def test_boltzmann_at_high_temperature_is_near_uniform() -> None:
    counts = draw(BOLTZMANN, 1e6, 20_000)
    _, p = stats.chisquare(counts)
    assert p > 0.01


def test_boltzmann_frequencies_follow_softmax() -> None:
    temperature = 0.5
    counts = draw(BOLTZMANN, temperature, 40_000, seed=3)
    expected = boltzmann_probabilities(VALUES, temperature) * counts.sum()
    _, p = stats.chisquare(counts, expected)
    assert p > 0.01
    # and the test has power: a wrong temperature is rejected
    _, p_wrong = stats.chisquare(counts, boltzmann_probabilities(VALUES, 0.7) * counts.sum())
    assert p_wrong < 1e-6


def test_epsilon_greedy_frequencies() -> None:
    eps = 0.2
    counts = draw(EPSILON, eps, 40_000, seed=1)
    expected = np.full(4, eps / 4)
    expected[1] += 1 - eps
    _, p = stats.chisquare(counts, expected * counts.sum())
    assert p > 0.01


def test_greedy_ties_go_to_lowest_index() -> None:
    q = np.array([1.0, 2.0, 2.0, 0.0])
    assert draw(GREEDY, 0.0, 10, q=q)[1] == 10


@settings(max_examples=50, deadline=None)
@given(
    st.lists(st.floats(-1e3, 1e3), min_size=1, max_size=6),
    st.floats(0.0, 1e3),
    st.floats(0.0, 0.999999),
)
def test_selection_always_returns_a_valid_action(
    values: list[float], temp: float, u: float
) -> None:
    q = np.array(values)
    for mode in (GREEDY, EPSILON, BOLTZMANN):
        a = select_action(q, mode, min(temp, 1.0) if mode == EPSILON else temp, u)
        assert 0 <= a < q.size
    if temp == 0.0:
        assert select_action(q, BOLTZMANN, 0.0, u) == int(np.argmax(q))


def test_learner_temperature_schedule_is_followed() -> None:
    # A learner whose values are fixed (given model and reward) samples with the
    # schedule's temperature at its step counter.
    sched = Schedule.exponential(5.0, decay=0.5, end=0.0)
    assert sched.at(0) == 5.0 and sched.at(3) == pytest.approx(0.625)
    learner = HLearner(
        1,
        2,
        reward=np.array([[0.0, 1.0]]),
        transitions=np.ones((2, 1, 1)),
        temperature=sched,
        seed=0,
    )
    learner.steps = 60  # temperature ~ 5e-18: greedy
    assert all(learner.act(0) == 1 for _ in range(200))


def test_schedule_kinds_values() -> None:
    np.testing.assert_allclose(
        Schedule.linear(1.0, 0.0, steps=4).values(np.arange(6)), [1, 0.75, 0.5, 0.25, 0, 0]
    )
    np.testing.assert_allclose(Schedule.inverse(2.0, scale=1.0).values(np.arange(3)), [2, 1, 2 / 3])
    np.testing.assert_allclose(
        Schedule.from_callable(lambda t: 1 / (t + 1)).values(np.arange(3)), [1, 0.5, 1 / 3]
    )
    for sched in (
        Schedule.linear(1.0, 0.2, steps=7),
        Schedule.exponential(3, decay=0.9),
        Schedule.inverse(2.0, scale=3.0, end=0.1),
    ):
        steps = np.arange(20)
        np.testing.assert_allclose([sched.at(int(t)) for t in steps], sched.values(steps))


def test_negative_schedules_are_rejected() -> None:
    with pytest.raises(ValidationError, match="start"):
        Schedule.constant(-1.0)
    with pytest.raises(ValidationError, match="temperature"):
        HLearner(3, 2, temperature=-0.5)
    # a callable that goes negative later raises when it gets there, naming the step
    learner = HLearner(3, 2, temperature=lambda t: 1.0 - t / 10, seed=0)
    learner.act(0)
    learner.steps = 11
    with pytest.raises(ValidationError, match="step 11"):
        learner.act(0)
    with pytest.raises(ValidationError, match="epsilon"):
        HLearner(3, 2, selection="epsilon", epsilon=1.5)
    with pytest.raises(ValidationError, match="temperature"):
        HLearner(3, 2, temperature=float("nan"))
    with pytest.raises(ValidationError, match="selection"):
        HLearner(3, 2, selection="softmax")
    with pytest.raises(ValidationError, match="end"):
        Schedule.linear(1.0, -0.5, steps=5)  # would cross zero
    with pytest.raises(ValidationError, match="decay"):
        Schedule.exponential(1.0, decay=1.5)
