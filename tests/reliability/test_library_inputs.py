"""The library's own entry points refuse what they cannot use with mairl's error, and say
so when an input makes the answer trivial (``mairl.irl.solve``, ``load_learner(into=)``)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

from mairl.errors import ValidationError
from mairl.irl import solve
from mairl.irl.problem import UninformativeProblemWarning

P = np.array([[[0.9, 0.1, 0.0], [0.0, 0.9, 0.1], [0.1, 0.0, 0.9]],
              [[0.1, 0.9, 0.0], [0.0, 0.1, 0.9], [0.9, 0.0, 0.1]]])  # fmt: skip


NOT_NUMBERS = [["a", "b", "a"], np.array(["0", "1", "0"]), [None, 1, 0], [True, False, True],
               [[0], [1, 0], [0]]]  # fmt: skip


@pytest.mark.parametrize("policy", NOT_NUMBERS)
def test_a_policy_of_non_numbers_is_a_validation_error(policy):
    with pytest.raises(ValidationError, match="policy"):
        solve(P, policy)


def test_an_all_unknown_policy_warns_that_theta_is_zero():
    with pytest.warns(UninformativeProblemWarning, match="unknown .* in all 3 states"):
        result = solve(P, [-1, -1, -1])
    np.testing.assert_array_equal(result.theta, 0.0)


def test_one_state_warns_that_theta_is_zero():
    with pytest.warns(UninformativeProblemWarning, match="1 state"):
        result = solve(np.ones((2, 1, 1)), [0])
    np.testing.assert_array_equal(result.theta, 0.0)


def test_an_informative_policy_does_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error", UninformativeProblemWarning)
        result = solve(P, [0, 1, -1])
    assert np.any(result.theta != 0)


def _trained(learner):
    rng = np.random.default_rng(0)
    for _ in range(60):
        learner.update(int(rng.integers(3)), int(rng.integers(2)), float(rng.random()),
                       int(rng.integers(3)))  # fmt: skip
    return learner


DAMAGE = [("HLearner", "succ", 10**6, "successor indices"), ("HLearner", "h", np.nan, "'h'"),
          ("HLearner", "rho", np.inf, "'rho'"), ("RLearner", "q", np.nan, "'q'"),
          ("DifferentialQLearner", "rho", np.nan, "'rho'")]  # fmt: skip


@pytest.mark.parametrize(("make", "key", "value", "needle"), DAMAGE)
def test_a_damaged_single_learner_is_refused_before_restoring(tmp_path, make, key, value, needle):
    import mairl.rl as rl
    from mairl.data.archive import read_archive, write_archive
    from mairl.rl import load_learner, save_learner

    cls = getattr(rl, make)
    path = save_learner(tmp_path / "l.npz", _trained(cls(3, 2)))
    load_learner(path, into=cls(3, 2))  # the undamaged file restores
    meta, arrays = read_archive(path, "mairl.learner/2")
    arr = arrays[f"learner/{key}"].copy()
    arr[...] = value
    arrays[f"learner/{key}"] = arr
    write_archive(path, "mairl.learner/2", meta, arrays)
    fresh = cls(3, 2)
    with pytest.raises(ValidationError, match=needle):
        load_learner(path, into=fresh)
