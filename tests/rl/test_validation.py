"""Bad input to the H-learners raises clear errors."""

from __future__ import annotations

import numpy as np
import pytest

from mairl.errors import ValidationError
from mairl.mdp import random_mdp
from mairl.rl import HLearner, TabularEnv, VectorHLearner, run_compiled


def test_reward_shapes() -> None:
    with pytest.raises(ValidationError, match=r"shape \(4,\) or \(4, 2\)"):
        HLearner(4, 2, reward=np.zeros(5))
    with pytest.raises(ValidationError, match="component"):
        VectorHLearner(4, 2, 3, reward=[np.zeros(4), np.zeros(4)])
    with pytest.raises(ValidationError, match="not finite"):
        HLearner(4, 2, reward=np.array([0, np.nan, 0, 0]))
    learner = VectorHLearner(4, 2, 2)
    with pytest.raises(ValidationError, match=r"shape \(2,\)"):
        learner.update(0, 0, [1.0, 2.0, 3.0], 1)
    with pytest.raises(ValidationError, match="finite"):
        learner.update(0, 0, [1.0, np.inf], 1)
    with pytest.raises(ValidationError, match="reward=None"):
        learner.update(0, 0, None, 1)
    with pytest.raises(ValidationError, match="rewards"):
        learner.update_batch([0, 1], [0, 0], np.zeros((2, 3)), [1, 0])


def test_weights() -> None:
    with pytest.raises(ValidationError, match=r"weights must have shape \(3,\)"):
        VectorHLearner(4, 2, 3, weights=[0.5, 0.5])
    with pytest.raises(ValidationError, match="finite"):
        VectorHLearner(4, 2, 2, weights=[0.5, np.nan])
    learner = VectorHLearner(4, 2, 2)
    with pytest.raises(ValidationError, match="weights"):
        learner.set_weights([1.0])
    with pytest.raises(TypeError, match="VectorHLearner"):
        HLearner(4, 2).set_weights([1.0])


def test_indices_transitions_and_options() -> None:
    learner = HLearner(4, 2)
    for args in ((4, 0, 0.0, 1), (0, 2, 0.0, 1), (0, 0, 0.0, -1), (0.5, 0, 0.0, 1)):
        with pytest.raises(ValidationError):
            learner.update(*args)
    with pytest.raises(ValidationError, match="transitions"):
        HLearner(4, 2, transitions=random_mdp(5, 2, seed=0)[0])
    with pytest.raises(ValidationError, match="sums to"):
        HLearner(2, 1, transitions=np.array([[[0.5, 0.4], [0, 1]]]))
    with pytest.raises(ValidationError, match="gain_step"):
        HLearner(4, 2, gain_step=1.5)
    with pytest.raises(ValidationError, match="n_states"):
        HLearner(0, 2)
    with pytest.raises(TypeError, match="seed"):
        HLearner(4, 2, seed="abc")
    P, R = random_mdp(5, 2, seed=0)
    with pytest.raises(ValidationError, match=r"\(N, A\)"):
        run_compiled(HLearner(4, 2), TabularEnv(P, R), 10)
