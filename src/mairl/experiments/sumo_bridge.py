"""The ``mairl`` commands with ``--backend sumo``: thin adapters over
:mod:`mairl.envs.sumo.pipeline` (the ``sumo`` extra).

- :func:`evaluate_sumo` (``simulate`` / ``evaluate``): controllers on a named scenario
  over seeds, reported with SUMO's own measures (delay, trip time, waiting time, queue,
  throughput, undeparted) as mean and 95% interval over seeds;
- :func:`demonstrate_sumo`, :func:`irl_sumo`, :func:`train_sumo`: the pipeline's steps,
  reading and writing the per-light ``.npz`` files of :mod:`mairl.envs.sumo.storage`.

``steps`` / ``horizon`` are simulated seconds per episode (None: the scenario's own).
``mairl reproduce --backend sumo`` is :mod:`mairl.experiments.sumo_reproduce`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from mairl.errors import ValidationError

SUMO_CONTROLLERS = ("expert", "fixed-time", "max-pressure", "random", "actuated", "learner")


def pipeline_module() -> Any:
    """:mod:`mairl.envs.sumo.pipeline`, or an ImportError that names the extra."""
    try:
        from mairl.envs.sumo import pipeline
    except ImportError as exc:  # pragma: no cover - depends on the environment
        raise ImportError(
            f"--backend sumo needs the sumo extra: pip install 'mairl[sumo]' ({exc})"
        ) from exc
    return pipeline


def controller_specs(items: Sequence[str]) -> dict[str, Any]:
    """``["expert", "mine:learner=l.npz"]`` -> name -> controller name or factory.

    A learner file is re-read for every run, so each seed starts from the saved state."""
    from mairl.envs.sumo.storage import load_learner

    out: dict[str, Any] = {}
    for raw in items:
        head, _, path = raw.partition("=")
        name, _, kind = head.rpartition(":")
        if kind not in SUMO_CONTROLLERS:
            raise ValidationError(
                f"with --backend sumo the controllers are {list(SUMO_CONTROLLERS)}; got {raw!r}"
            )
        if (kind == "learner") != bool(path):
            raise ValidationError(f"a learner needs a file (learner=FILE); got {raw!r}")
        if path:
            load_learner(path)  # fail now, naming the file, not mid-table
        name = name or (f"learner:{Path(path).stem}" if path else kind)
        if name in out:
            raise ValidationError(f"controller names must be unique; {name!r} repeats")
        out[name] = (lambda env, path=path: load_learner(path)) if path else kind
    if not out:
        raise ValidationError("give at least one controller")
    return out


def evaluate_sumo(
    *,
    scenario: str,
    controllers: Sequence[str],
    seeds: Sequence[int],
    steps: int,
    env_options: Mapping[str, Any] | None = None,
) -> tuple[dict[str, Any], str]:
    """Run the named controllers on ``scenario``; returns (JSON-ready result, text table)."""
    pipeline = pipeline_module()
    specs = controller_specs(controllers)
    options = {"horizon": int(steps), **dict(env_options or {})}
    table = pipeline.evaluate(scenario, specs, list(seeds), **options)
    result = {
        "backend": "sumo",
        "scenario": table.scenario,
        "steps": int(steps),
        "seeds": list(table.seeds),
        "n_seeds": len(table.seeds),
        "controllers": {
            name: {
                **{f"{m}_mean": v[0] for m, v in row.items()},
                **{f"{m}_ci": [v[1], v[2]] for m, v in row.items()},
                **{f"{m}_per_seed": [r[m] for r in table.runs[name]] for m in row},
            }
            for name, row in table.rows.items()
        },
    }
    return result, table.format()


def _horizon(horizon: int | None, env_options: Mapping[str, Any] | None) -> dict[str, Any]:
    options = dict(env_options or {})
    if horizon is not None:
        options["horizon"] = int(horizon)
    return options


def demonstrate_sumo(
    *, scenario: str, out: str, episodes: int, epsilon: float, seed: int,
    horizon: int | None = None, env_options: Mapping[str, Any] | None = None,
) -> str:  # fmt: skip
    """Record the scenario's experts with exploration; write ``out`` (.npz); a summary."""
    pl = pipeline_module()
    demos = pl.demonstrate(scenario, epsilon=epsilon, episodes=episodes, seed=seed,
                           **_horizon(horizon, env_options))  # fmt: skip
    path = demos.save(out)
    explored = sum(int(r.sum()) for r in demos.random.values())
    total = sum(len(s) for s in demos.states.values())
    return (f"{len(demos)} decisions per light ({total} in all, {explored} exploration) for "
            f"{len(demos.n_actions)} lights of {demos.scenario} written to {path}")  # fmt: skip


def irl_sumo(
    *, demos: str, out: str, regularizer: str, lam: float, eps: float, theta_max: float,
    examples: int | None, unseen: str, prior: float, executor: str,
) -> str:  # fmt: skip
    """Eq. 18 per light from a SUMO demonstration file; write the rewards; a summary."""
    pl = pipeline_module()
    from mairl.envs.sumo.storage import save_rewards

    if prior:
        raise ValidationError(f"--prior is not supported for SUMO demonstrations; got {prior}")
    data = pl.Demonstrations.load(demos)
    if examples is not None:
        data = data.first(examples)
    rewards = pl.irl(data, regularizer=regularizer, lam=lam, eps=eps, theta_max=theta_max,
                     unseen=unseen, executor=executor)  # fmt: skip
    path = save_rewards(out, rewards, scenario=data.scenario, regularizer=regularizer, lam=lam,
                        eps=eps, theta_max=theta_max, decisions=len(data))  # fmt: skip
    lines = [f"{'light':<12}{'phases':>7}{'states':>8}{'theta min':>11}{'theta max':>11}"
             f"{'solver':>10}"]  # fmt: skip
    for agent, theta in rewards.theta.items():
        k = data.n_actions[agent]
        lines.append(f"{agent:<12}{k:>7}{theta.size:>8}{theta.min():>11.3f}{theta.max():>11.3f}"
                     f"{rewards.results[agent].solver:>10}")  # fmt: skip
    lines.append(f"rewards of {len(rewards.theta)} lights written to {path}")
    return "\n".join(lines)


def train_sumo(
    *, scenario: str, rewards: str, out: str, episodes: int, seed: int, temperature: float,
    greedy: bool, demos: str | None = None, horizon: int | None = None,
    act_temperature: float | None = None,
    env_options: Mapping[str, Any] | None = None,
) -> str:  # fmt: skip
    """Per-light H-learning on saved rewards (warm-started from ``demos``); save; a summary."""
    pl = pipeline_module()
    from mairl.envs.sumo.storage import load_rewards, save_learner

    learned = load_rewards(rewards)
    warm = pl.Demonstrations.load(demos) if demos else None
    learner = pl.train(scenario, learned, episodes=episodes, seed=seed, demos=warm,
                       temperature=temperature, greedy=greedy, act_temperature=act_temperature,
                       **_horizon(horizon, env_options))  # fmt: skip
    path = save_learner(out, learner, scenario=scenario, rewards=str(rewards))
    match = pl.policy_match(learner, learned)
    return (f"trained per-light H-learning on {scenario} for {episodes} episodes "
            f"({'greedy' if greedy else f'Boltzmann, temperature {temperature}'}); greedy "
            f"policy matches the expert in {100 * sum(match.values()) / len(match):.1f} % of "
            f"the visited states; learner written to {path}")  # fmt: skip
