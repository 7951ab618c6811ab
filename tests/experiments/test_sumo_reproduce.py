"""``mairl reproduce --backend sumo``: the sparse planner, the options, the whole run."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse as sp

from mairl.errors import ValidationError
from mairl.experiments.paper import plan_policy
from mairl.experiments.sumo_reproduce import SumoReproduceConfig


@pytest.mark.parametrize("seed", range(8))
def test_sparse_planner_equals_the_dense_one(seed):
    from mairl.mdp import random_mdp

    rng = np.random.default_rng(seed)
    P, _ = random_mdp(30, 3, seed=seed, branching=4)  # sparse rows, like an estimated model
    theta = rng.normal(size=30)
    dense, ok = plan_policy(P, theta)
    sparse, ok_sparse = plan_policy([sp.csr_matrix(m) for m in P], theta)
    assert ok and ok_sparse
    np.testing.assert_array_equal(sparse, dense)


def test_sparse_planner_follows_the_reward_on_a_chain():
    # two actions: stay, or step right (the last state loops); reward only at the end
    n = 6
    stay = sp.identity(n, format="csr")
    right = sp.csr_matrix((np.ones(n), (np.arange(n), np.minimum(np.arange(n) + 1, n - 1))))
    theta = np.zeros(n)
    theta[-1] = 1.0
    policy, ok = plan_policy([stay, right], theta)
    assert ok and policy[:-1].tolist() == [1] * (n - 1)


@pytest.mark.parametrize(
    ("options", "message"),
    [
        ({"seeds": 0}, "seeds must be >= 1"),
        ({"horizon": 0}, "horizon must be >= 1"),
        ({"controllers": ("expert", "oracle")}, "'oracle'"),
        ({"examples": (0, 10)}, "examples must be positive"),
        ({"epsilon": 1.5}, "epsilon must be in"),
        ({"seeds": 200, "demo_episodes": 8}, "seeds x demo_episodes must be <= 1000"),
    ],
)
def test_bad_options_are_named(options, message):
    with pytest.raises(ValidationError, match=message):
        SumoReproduceConfig.preset(**options)


@pytest.mark.sumo
def test_process_pool_gives_the_serial_results(tmp_path):
    pytest.importorskip("libsumo")
    from mairl.experiments.sumo_reproduce import run

    options = {"quick": True, "horizon": 150, "seeds": 2, "controllers": ("expert", "learner")}
    serial = run(SumoReproduceConfig.preset(**options))
    pooled = run(SumoReproduceConfig.preset(executor="process", **options))
    assert serial["evaluation"] == pooled["evaluation"]
    assert serial["fig3"] == pooled["fig3"]
    match = serial["fig3"]["match_per_seed"]
    assert all(0.0 <= m <= 1.0 for row in match for m in row)


@pytest.mark.sumo
def test_examples_beyond_the_demonstrations_are_refused():
    pytest.importorskip("libsumo")
    from mairl.experiments.sumo_reproduce import run

    cfg = SumoReproduceConfig.preset(quick=True, horizon=100, seeds=1, examples=(10, 500))
    with pytest.raises(ValidationError, match=r"up to 500 decisions.*hold 40"):
        run(cfg)


def test_seed_indices_never_share_a_run():
    from mairl.experiments.sumo_reproduce import demo_seed, train_seed

    cfg = SumoReproduceConfig.preset(seeds=5, demo_episodes=8, train_episodes=4)
    demo_runs = [demo_seed(cfg, k) + e for k in range(5) for e in range(8)]
    train_runs = [train_seed(cfg, k) + 1000 + e for k in range(5) for e in range(4)]
    evaluation = [cfg.seed + 1000 + k for k in range(5)]
    everything = demo_runs + train_runs + evaluation
    assert len(set(everything)) == len(everything)
