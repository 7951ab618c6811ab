"""The central controller on learned or true rewards (the ``mairl train`` step).

The learner is :class:`mairl.rl.FactoredController` (one local model, bias and gain per
signal; because state, action and reward factor per agent, the vector H-learner's
weighted argmax splits into per-agent argmaxes), in one of two reward modes:

- learned: agent ``i`` is rewarded ``theta_i(s_i)`` from IRL (the env's reward is
  ignored);
- true (``rewards=None``): agent ``i`` is rewarded the env's reward (minus the vehicles
  queued at its intersection) divided by ``reward_scale``, so that one Boltzmann
  temperature means the same for both modes (IRL rewards lie in ``[-theta_max, theta_max]``).

All weights are 1 (equal), so the temperature is each agent's own. A learner may be
warm-started from demonstration tuples (model counts and bias updates by replay of the
aligned joint steps), which is how the IRL learner starts out close to the expert. The
learner keeps learning while it acts. Its file is one ``.npz``
(:func:`mairl.rl.save_learner`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from mairl.data import Demonstrations
from mairl.errors import ValidationError


def warm_start_learner(learner: Any, demos: Demonstrations) -> int:
    """Replay the aligned joint steps of ``demos`` into a learner with given rewards;
    returns the steps replayed (steps some agent lacks are skipped)."""
    if not learner.fixed_reward:
        raise ValidationError("warm_start needs learned rewards (the logs hold no env reward)")
    s, a, s2 = demos.aligned_steps(learner.agents)
    if s.shape[0] == 0:
        return 0
    learner.update_batch(s, a, None, s2)
    return int(s.shape[0])


# the values an alternative's advantage is judged in (safe_actions' test_values)
TEST_VALUES = ("planned", "baseline")
# build_learner's safe_test: the values, and "-bonferroni" for one family per agent
SAFE_TESTS = ("planned", "planned-bonferroni", "baseline", "baseline-bonferroni")


def safe_actions(
    rewards: Any,
    min_count: int,
    *,
    gamma: float = 0.999,
    baseline: Mapping[str, Any] | None = None,
    test_values: str = "planned",
    family_wise: bool = False,
) -> dict[str, np.ndarray]:
    """agent -> ``(N_i, A_i)`` bool: the actions a safe improvement over the demonstrations
    may take (:mod:`mairl.mdp.safe_improvement`): the expert's action, and an action tried
    ``min_count`` times in the state (SPIBB's N_min,
    :func:`~mairl.mdp.safe_improvement.bootstrapped_actions`) that, with the rewards'
    models kept, is also better than the expert's at 95% under the model
    (:func:`~mairl.mdp.safe_improvement.significant_improvements`, in the values of the
    best policy among the SPIBB actions). Rewards learned on factored models extend the
    expert policy to the states the demonstrations never reached by the nearest
    demonstrated state (:func:`~mairl.mdp.safe_improvement.nearest_baseline`).

    ``baseline`` (agent -> ``(N_i,)`` actions): the incumbent controller's policy where it is
    known (a decision list is a table over the states), used for those agents instead of the
    demonstrated one, so the baseline is defined in every state, also where the
    demonstrations never went (SPIBB's setting: the behaviour policy is known).

    ``test_values``: the values the 95% test measures an alternative's advantage in:
    ``"planned"``, the best policy's among the SPIBB actions, or ``"baseline"``, the
    baseline policy's own (a one-step improvement: only the baseline's values, which its
    data supports, are trusted). ``family_wise``: each agent's tests are one family
    (Bonferroni, :func:`~mairl.mdp.safe_improvement.significant_improvements`)."""
    if test_values not in TEST_VALUES:
        raise ValidationError(f"test_values must be one of {TEST_VALUES}; got {test_values!r}")
    from mairl.mdp.safe_improvement import (
        bootstrapped_actions,
        nearest_baseline,
        significant_improvements,
    )

    sizes = rewards.meta.get("factor_sizes") or {}
    out = {}
    for k, (a, n, pi) in enumerate(
        zip(rewards.agents, rewards.visits, rewards.expert_policy, strict=True)
    ):
        if baseline is not None and a in baseline:
            pi = _known_baseline(a, baseline[a], np.shape(n))
        elif a in sizes:
            pi = nearest_baseline(pi, np.asarray(n).sum(axis=1), sizes[a])
        ok = bootstrapped_actions(n, pi, min_count=min_count)
        if rewards.transitions:
            P = rewards.transitions[k]
            # "baseline": no count is reached, so only the baseline's action stays
            judged = (
                ok
                if test_values == "planned"
                else bootstrapped_actions(n, pi, min_count=np.iinfo(np.int64).max)
            )
            v = _planned_values(P, rewards.theta[k], gamma, judged)
            ok = significant_improvements(P, v, pi, n, ok, family_wise=family_wise)
        out[a] = ok
    return out


def _known_baseline(agent: str, table: Any, shape: tuple[int, ...]) -> np.ndarray:
    """``table`` checked as agent ``agent``'s ``(N,)`` actions in ``0..A-1``."""
    pi = np.asarray(table)
    n_states, n_actions = shape
    if (
        pi.shape != (n_states,)
        or not np.issubdtype(pi.dtype, np.integer)
        or (pi.size and (pi.min() < 0 or pi.max() >= n_actions))
    ):
        raise ValidationError(
            f"baseline of {agent!r} must be ({n_states},) actions in 0..{n_actions - 1}; "
            f"got dtype {pi.dtype}, shape {pi.shape}"
        )
    return pi


def _planned_values(P: Any, theta: np.ndarray, gamma: float, allowed: Any) -> np.ndarray:
    """``(N,)`` discounted values of the optimal policy of ``theta`` under ``P`` (among
    ``allowed`` actions when given)."""
    from mairl.mdp.planning import discounted_values, plan_policy

    policy, _ = plan_policy(P, theta, gamma=gamma, allowed=allowed)
    return discounted_values(P, policy, theta, gamma=gamma)


def planned_start(
    rewards: Any, *, gamma: float = 0.999, allowed: Mapping[str, Any] | None = None
) -> tuple[dict, dict, dict]:
    """Per agent the IRL model, and the bias and gain of the learned reward's optimal policy
    on it: ``(transitions, biases, gains)``, where an H-learner on that model converges to.
    With ``allowed`` (agent -> ``(N_i, A_i)`` bool, :func:`safe_actions`) the optimal
    policy among those actions.

    The bias is the discounted value with ``gamma`` near 1, centred (an H-learner's ``h``
    matters only up to a constant); the gain ``(1 - gamma)`` times its mean.
    """
    if not rewards.transitions:
        raise ValidationError("a planned start needs the rewards' models (keep_models=True)")
    models, biases, gains = {}, {}, {}
    for k, agent in enumerate(rewards.agents):
        P = rewards.transitions[k]
        v = _planned_values(P, rewards.theta[k], gamma, None if allowed is None else allowed[agent])
        models[agent], biases[agent], gains[agent] = P, v - v.mean(), (1 - gamma) * v.mean()
    return models, biases, gains


def fit_temperature(
    learner: Any, demos: Demonstrations, *, bounds: tuple[float, float] = (1e-4, 10.0)
) -> float:
    """The Boltzmann temperature under which the learner's action values explain the
    demonstrated expert actions best (maximum likelihood over the expert rows, one
    temperature for every agent, as the controller acts with one).

    A temperature that reproduces how decided the expert is where the values are close: not
    a free knob to tune on the evaluation. Bounded search over ``log T`` in ``bounds``.
    """
    from scipy.optimize import minimize_scalar

    from mairl.mdp.soft_average_reward import logsumexp_rows

    gaps, chosen = [], []
    for agent in learner.agents:
        s, a, _ = demos.tuples(agent, source="expert")
        if s.size == 0:
            continue
        states, inverse = np.unique(s, return_inverse=True)
        q = np.stack([learner.action_values(agent, int(x)) for x in states])[inverse]
        gaps.append(q - q.max(axis=1, keepdims=True))  # <= 0, the best action at 0
        chosen.append(a)
    if not gaps:
        raise ValidationError("fit_temperature needs expert rows of the learner's agents")
    width = max(g.shape[1] for g in gaps)
    gap = np.concatenate([np.pad(g, ((0, 0), (0, width - g.shape[1])),
                                 constant_values=-np.inf) for g in gaps])  # fmt: skip
    act = np.concatenate(chosen)
    rows = np.arange(act.size)

    def nll(log_t: float) -> float:
        z = gap / np.exp(log_t)
        return float(np.mean(logsumexp_rows(z) - z[rows, act]))

    lo, hi = np.log(bounds[0]), np.log(bounds[1])
    res = minimize_scalar(nll, bounds=(lo, hi), method="bounded", options={"xatol": 1e-3})
    return float(np.exp(res.x))


def build_learner(
    *,
    agents: Sequence[str],
    rewards: Any = None,
    n_states: int | Mapping[str, int] = 81,
    n_actions: int | Mapping[str, int] = 4,
    selection: str = "boltzmann",
    temperature: float = 0.002,
    epsilon: float = 0.1,
    reward_scale: float = 10.0,
    seed: int | None = None,
    warm_start: Demonstrations | None = None,
    start: str = "replay",
    safe_min_count: int | None = None,
    safe_baseline: Mapping[str, Any] | None = None,
    safe_test: str = "planned",
) -> Any:
    """A :class:`~mairl.rl.FactoredController` on ``rewards`` (a
    :class:`~mairl.irl.learned.LearnedRewards`, a path to one, or ``None`` for the true
    reward). With learned rewards the agents' sizes come from the rewards; ``n_states`` /
    ``n_actions`` serve the true reward.

    ``start``: ``"replay"`` learns the model and the values from scratch, replaying
    ``warm_start``'s tuples (the paper's way); ``"plan"`` starts from the rewards' IRL models
    (kept fixed) and the values planned on them (:func:`planned_start`), learning the values
    on from there. ``safe_min_count`` (learned rewards only): the learner leaves the
    expert's action only for actions its demonstrations tried that often in the state
    (:func:`safe_actions`; the planned start plans among the same actions), the expert's
    action being ``safe_baseline``'s (agent -> ``(N_i,)``, a known incumbent policy) where
    given, else the demonstrated one; ``safe_test`` (one of :data:`SAFE_TESTS`) how an
    alternative is judged better (:func:`safe_actions`' ``test_values`` and, with
    ``-bonferroni``, ``family_wise``)."""
    if safe_test not in SAFE_TESTS:
        raise ValidationError(f"safe_test must be one of {SAFE_TESTS}; got {safe_test!r}")
    if start not in ("replay", "plan"):
        raise ValidationError(f"start must be 'replay' or 'plan'; got {start!r}")
    from mairl.rl import FactoredController

    theta, allowed = None, None
    if safe_min_count is not None and rewards is None:
        raise ValidationError("safe_min_count needs learned rewards (their visit counts)")
    if safe_baseline is not None and safe_min_count is None:
        raise ValidationError("safe_baseline needs safe_min_count (it is the safe learner's)")
    if rewards is not None:
        from mairl.irl.learned import LearnedRewards, load_rewards

        loaded = rewards if isinstance(rewards, LearnedRewards) else load_rewards(rewards)
        missing = sorted(set(agents) - set(loaded.agents))
        if missing:
            raise ValidationError(
                f"rewards lack agents {missing}; they cover {list(loaded.agents)}"
            )
        theta = {a: loaded.of(a) for a in agents}
        if safe_min_count is not None:
            values, _, correction = safe_test.partition("-")
            allowed = safe_actions(loaded, safe_min_count, baseline=safe_baseline,
                                   test_values=values, family_wise=bool(correction))  # fmt: skip
        if start == "plan":
            models, biases, gains = planned_start(loaded, allowed=allowed)
        sizes = loaded.sizes()
        n_states = {a: sizes[a][0] for a in agents}
        n_actions = {a: sizes[a][1] for a in agents}
    elif start == "plan":
        raise ValidationError("a planned start needs learned rewards")
    planned = start == "plan"
    learner = FactoredController(
        list(agents), n_states=n_states, n_actions=n_actions, theta=theta,
        transitions={a: models[a] for a in agents} if planned else None,
        weights=np.ones(len(agents)), selection=selection, temperature=temperature,
        epsilon=epsilon, reward_scale=1.0 if theta is not None else reward_scale, seed=seed,
        allowed=None if allowed is None else {a: allowed[a] for a in agents},
    )  # fmt: skip
    if planned:
        learner.set_values({a: biases[a] for a in agents}, {a: gains[a] for a in agents})
    elif warm_start is not None:
        warm_start_learner(learner, warm_start)
    return learner


def train_learner(
    sim: Any = None,
    *,
    rewards: Any = None,
    seconds: int | None = 20_000,
    episodes: int = 1,
    selection: str = "boltzmann",
    temperature: float = 0.002,
    act_temperature: float | None = None,
    epsilon: float = 0.1,
    reward_scale: float = 10.0,
    seed: int = 0,
    demos: Demonstrations | None = None,
    progress: bool = False,
    safe_min_count: int | None = None,
    safe_baseline: Mapping[str, Any] | None = None,
    safe_test: str = "planned",
) -> tuple[Any, dict[str, Any]]:
    """Train a learner online on ``sim`` (default the built-in 2 x 2 grid) for ``episodes``
    runs of ``seconds`` (None: the simulator's own run length) from seed ``seed`` (run ``e``:
    ``seed + e``); it then acts at ``act_temperature`` (default: as it learned);
    ``safe_min_count``, ``safe_baseline`` and ``safe_test`` as for :func:`build_learner`.
    Returns the learner and a summary."""
    from mairl.evaluation.rollout import progress_bar, run
    from mairl.simulators import BuiltinGrid

    sim = BuiltinGrid() if sim is None else sim
    seconds = sim.default_seconds if seconds is None else seconds
    if seconds is None or episodes < 1:
        raise ValidationError(f"give seconds >= 1 and episodes >= 1; got {seconds}, {episodes}")
    if rewards is not None and not hasattr(rewards, "meta"):  # a file: read it once
        from mairl.irl.learned import load_rewards

        rewards = load_rewards(rewards)
    learner = build_learner(
        agents=sim.agents, rewards=rewards, n_states=sim.n_states(), n_actions=sim.n_actions(),
        selection=selection, temperature=temperature, epsilon=epsilon,
        reward_scale=reward_scale, seed=seed, warm_start=demos, safe_min_count=safe_min_count,
        safe_baseline=safe_baseline, safe_test=safe_test,
    )  # fmt: skip
    records = []
    env = sim.make_env(seed=seed, seconds=seconds) if sim.name == "builtin" else None
    with progress_bar(sim.steps(seconds) * episodes, desc="train", enabled=progress) as bar:
        for e in range(episodes):
            records.append(run(sim, learner, seed=seed + e, seconds=seconds, env=env, bar=bar))
    if act_temperature is not None:
        learner.set_temperature(act_temperature)
    waiting = np.concatenate([r.waiting for r in records])
    tail = records[-1].waiting[int(0.8 * records[-1].waiting.size) :]
    summary = {
        "algorithm": "vector H-learning (factored, one H-learner per signal)",
        "reward": "learned" if learner.fixed_reward else "true",
        "simulator": sim.describe(),
        "seconds": int(seconds),
        "steps": int(seconds),
        "episodes": episodes,
        "seed": seed,
        "waiting_mean": float(waiting.mean()),
        "waiting_last": float(tail.mean()) if tail.size else float(waiting.mean()),
        "delay_last_run": records[-1].summary()["delay"],
        "safe_min_count": safe_min_count,
        "safe_baseline": "demonstrated" if safe_baseline is None else "known",
        "safe_test": safe_test,
        "gain": learner.gain.tolist(),
    }
    shown = None if rewards is None else rewards.meta.get("demonstrations", {}).get("demonstrator")
    if shown is not None:  # whom the rewards were learned from, for every later file
        summary["demonstrator"] = shown
    return learner, summary
