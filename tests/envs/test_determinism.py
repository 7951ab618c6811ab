"""Seeds fix trajectories; batches and threads do not change them."""

from __future__ import annotations

import numpy as np

from mairl.envs.traffic import GridConfig, TrafficSim, parallel_env
from mairl.envs.traffic.sim import destination_cdf


def _trajectory(seed: int | None, steps: int = 300) -> list:
    env = parallel_env(rows=2, cols=2, seed=seed)
    obs, _ = env.reset()
    out = [tuple(obs.values())]
    for t in range(steps):
        obs, rew, _te, _tr, infos = env.step({a: (t // 13) % 4 for a in env.agents})
        out.append((tuple(obs.values()), tuple(rew.values()), infos["S1"]["entered"]))
    return out


def test_same_seed_same_trajectory_different_seeds_differ() -> None:
    assert _trajectory(7) == _trajectory(7)
    assert _trajectory(7) != _trajectory(8)
    assert _trajectory(None) != _trajectory(None)


def test_reset_with_seed_repeats_and_without_continues() -> None:
    env = parallel_env(seed=3)
    first = [env.reset()[0]] + [env.step(dict.fromkeys(env.agents, 1))[0] for _ in range(100)]
    again = [env.reset(seed=3)[0]] + [env.step(dict.fromkeys(env.agents, 1))[0] for _ in range(100)]
    fresh = [env.reset()[0]] + [env.step(dict.fromkeys(env.agents, 1))[0] for _ in range(100)]
    assert first == again and fresh != first


def test_batch_members_match_single_runs_and_threads() -> None:
    cfg = GridConfig(rows=3, cols=2, arrival_rate=0.12)
    rng = np.random.default_rng(0)
    actions = rng.integers(0, 4, size=(200, 3, 6))
    serial = TrafficSim(cfg, batch_size=3, seed=21, parallel=False)
    threaded = TrafficSim(cfg, batch_size=3, seed=21, parallel=True)
    single = TrafficSim(cfg, batch_size=1, seed=21)
    for a in actions:
        serial.step(a)
        threaded.step(a)
        single.step(a[:1])
        assert np.array_equal(serial.stats, threaded.stats)
        assert np.array_equal(serial.obs_index, threaded.obs_index)
        assert np.array_equal(serial.stats[:1], single.stats)
        assert np.array_equal(serial.phase_counts[:1], single.phase_counts)
    assert not np.array_equal(serial.stats[0], serial.stats[1])  # members are independent


def test_destinations_never_u_turn_and_follow_weights() -> None:
    cdf = destination_cdf(GridConfig())
    probs = np.diff(np.concatenate([np.zeros((8, 1)), cdf], axis=1), axis=1)
    np.testing.assert_allclose(np.diag(probs), 0.0)
    np.testing.assert_allclose(probs[~np.eye(8, dtype=bool)], 1 / 7)
    weights = np.zeros((8, 8))
    weights[:, 5] = 1.0
    weights[5, 5], weights[5, 6] = 0.0, 1.0
    sim = TrafficSim(GridConfig(destination_weights=weights, arrival_rate=0.2), seed=0)
    for _ in range(200):
        sim.step(np.zeros(4, np.int64))
        live = np.setdiff1d(np.arange(sim._pool), sim._free_stack[0, : sim._free_top[0]])
        orig, dest = sim.v_orig[0, live], sim.v_dest[0, live]
        assert np.all(dest == np.where(orig == 5, 6, 5))
    assert len(live) > 10
