"""``mairl reproduce``: the paper's whole experiment, figures and report, on either simulator.

The same stages run on the built-in grid and on a SUMO scenario (the simulator is chosen
once, :mod:`mairl.simulators`). For each of ``seeds`` seeds ``k`` (demonstration runs
``seed + k * demo_episodes + e``, evaluation run ``seed + 1000 + k``, training runs
``seed + 2000 + k * E + e``):

1. record ``demo_episodes`` runs of ``demo_seconds`` of the simulator's decision-list
   experts with ``epsilon``-random exploration (:mod:`mairl.experiments.demonstrate`);
2. Figure 3: for each example count ``n`` (decisions per agent), learn L1 rewards from the
   first ``n`` tuples per agent and compare the learned reward's planned policy (and the
   warm-started H-learner's greedy policy) with the expert's
   (:func:`mairl.experiments.figures.fig3_section`);
3. Figure 2: rewards from the largest count under L1, L2 and L-infinity;
4. training: the IRL learner (vector H-learning on the L1 rewards, warm-started from the
   seed's demonstrations) learns online for ``train_episodes`` runs, and H-learning on the
   true reward (minus the vehicles queued, / ``reward_scale``) for ``pretrain_episodes``
   runs of ``pretrain_seconds``;
5. Figure 4: every controller of ``controllers`` on the evaluation seed for
   ``eval_seconds``: the expert, the learner (Boltzmann at ``act_temperature``, learning on
   if ``learn_during_evaluation``), the learner acting greedily (ties: ``greedy_ties``), the
   simulator's baselines and H-learning on the true reward; on the built-in grid's
   recommended run also the learner on rewards from average-reward maximum-entropy IRL
   (``learner-maxent``: the same demonstrations, model, features and learner settings).

Execution: one executor (``config.executor``: ``serial``, ``process`` or ``ray``, joining
the CLI's Ray session) serves the whole run: demonstrations, training and pre-training one
task per seed, IRL (estimate, solve, plan) and Figure 3's warm-started learners a chunk of
agents per task, Figure 4 one task per controller and seed. Every task is fixed by its seed
and inputs, so the results do not depend on the executor. On the built-in grid the
controllers step the simulator's arrays (:mod:`mairl.controllers.arrays`), equal to the
dict API's runs.

``results.json`` schema (``mairl.reproduce/2``)::

    schema, config (every option), simulator {name, grid | scenario, options, step_seconds,
    agents {agent: [n_states, n_actions]}}, seeds {demonstration, evaluation, pretraining},
    versions {package: version}, timing {total_seconds, stages {name: seconds}},
    fig2 {agent, states, state_labels, state_visits, regularizers, n_seeds, failed,
          reward_mean|reward_low|reward_high|reward_per_seed {reg: [...]},
          summary {reg: {range_mean, range_ci, sparsity_mean, sparsity_ci, ...}}},
    fig3 {examples, regularizer, n_seeds, match_mean, match_low, match_high,
          match_per_seed [S][E], match_per_agent [S][E][M], agents,
          visited_states_per_seed, growth, peak_examples, after_peak, hlearner_match_*},
    fig4 {the schema of mairl.evaluation.compare: steps, seconds, window, seeds, time,
          controllers {name: {label, waiting_*, delay_*, ..., series_*}}},
    comparisons {learner_vs_expert, learner_vs_expert_early, learner_vs_expert_late,
                 learner_vs_fixed_time, learner_vs_max_pressure, learner_vs_true_reward,
                 greedy_learner_vs_expert, ... and the same on delay under "delay":
                 {difference, low, high, n[, fraction]}},
    findings [str]

Every interval is a 95% Student-t interval over seeds; differences are paired by seed.
"""

from __future__ import annotations

import dataclasses
import os
import platform
import time
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mairl.errors import ValidationError

SCHEMA = "mairl.reproduce/2"
FIG4_ORDER = ("expert", "learner", "learner-greedy", "fixed-time", "max-pressure", "true-reward")
# the recommended built-in run also shows the experts deciding every second (the paper's
# setting), the learner on the paper's exact program and on average-reward MaxEnt rewards
BUILTIN_ORDER = ("expert", "expert-1s", "learner", "learner-greedy", "learner-paper",
                 "learner-maxent", "fixed-time", "max-pressure", "true-reward")  # fmt: skip
PROGRAMS = ("recommended", "paper")
# The recommended program (docs/guide/learned_rewards.md): no sign constraint on the
# margins, each counted up to 0.05, a reward of the phase-blind congestion costs with known
# signs (weights >= 0, sum 1), on the factored model. The paper's: hard constraints, a
# table reward, the tabular model.
PROGRAM_SETTINGS = {
    "recommended": {"slack_penalty": 0.0, "margin_cap": 0.05, "reward_features": "congestion",
                    "known_signs": True, "factored": True},
    "paper": {"slack_penalty": float("inf"), "margin_cap": float("inf"),
              "reward_features": "table", "known_signs": False, "factored": False},
}  # fmt: skip
# reward features: a table reward, or those of Simulator.reward_features
REWARD_FEATURES = ("table", "phase-levels", "congestion", "phase-costs")
# SUMO: also the learner on the paper's exact program beside the recommended one
SUMO_ORDER = ("expert", "learner", "learner-greedy", "learner-paper", "true-reward", "fixed-time",
              "actuated", "max-pressure")  # fmt: skip
LEARNERS = ("learner", "learner-greedy", "learner-paper", "learner-maxent", "true-reward")
LEARNER_STARTS = ("plan", "replay")
GREEDY_TIES = ("lowest", "random", "policy")
SAFE_BASELINES = ("demonstrated", "known")


@dataclass(frozen=True)
class ReproduceConfig:
    """Every option of the reproduction. Durations are simulated seconds, ``examples``
    decisions per agent; ``None`` fields take the simulator's value (see :meth:`preset`)."""

    quick: bool = False
    simulator: str = "builtin"
    grid: tuple[int, int] = (2, 2)
    scenario: str = "grid2x2"
    env_options: dict[str, Any] = field(default_factory=dict)
    seed: int = 0
    seeds: int = 5
    demo_episodes: int = 1
    demo_seconds: int | None = None
    examples: tuple[int, ...] | None = (1000, 2000, 4000, 8000, 16000)
    epsilon: float = 0.2
    regularizers: tuple[str, ...] = ("l1", "l2", "linf")
    lam: float = 0.1
    eps: float = 0.01
    theta_max: float = 1.0
    unvisited: str = "keep"
    fig2_agent: str | None = None
    fig2_states: int = 8
    eval_seconds: int | None = 2000
    window: int = 20
    temperature: float = 0.002
    act_temperature: float | None = None
    train_episodes: int = 0
    learn_during_evaluation: bool = True
    greedy_ties: str = "lowest"
    reward_scale: float = 10.0
    pretrain_seconds: int | None = None
    pretrain_episodes: int = 1
    green_time: int = 10
    min_green: int = 5
    controllers: tuple[str, ...] = FIG4_ORDER
    executor: str = "serial"
    program: str = "paper"
    decision_interval: int | None = None
    slack_penalty: float = float("inf")
    margin_cap: float = float("inf")
    reward_features: str = "table"
    known_signs: bool = False
    factored: bool = False
    learner_start: str = "replay"
    # safe improvement (SPIBB's N_min): the learner leaves the expert's action in a state
    # only for an action the demonstrations tried there this often; None: any action
    safe_min_count: int | None = None
    # the safe learner's baseline: "demonstrated" (the expert's action where the tuples show
    # it, the nearest demonstrated state's elsewhere) or "known" (the demonstrator's own
    # table over every state where it has one: decision lists; else the demonstrated)
    safe_baseline: str = "demonstrated"
    # how an alternative is judged better than the baseline's action
    # (mairl.experiments.training.SAFE_TESTS)
    safe_test: str = "planned"
    # who demonstrates: a name of mairl.experiments.demonstrate.DEMONSTRATORS or a
    # decision-list file; Figure 4's "expert" is that demonstrator
    expert: str = "paper"

    @staticmethod
    def option_names() -> tuple[str, ...]:
        """Options the command line may override."""
        return ("seeds", "examples", "eval_seconds", "epsilon", "lam", "temperature",
                "executor", "demo_episodes", "demo_seconds", "train_episodes",
                "act_temperature")  # fmt: skip

    @classmethod
    def preset(
        cls,
        *,
        quick: bool = False,
        simulator: str = "builtin",
        program: str = "recommended",
        **overrides: Any,
    ) -> ReproduceConfig:
        """The recommended settings, or with ``program="paper"`` the paper's exact ones, on
        the built-in grid or a SUMO scenario (the SUMO study's budgets: 8 demonstration runs
        per seed, the scenario's hour); small budgets with ``quick``; then ``overrides``
        (None values are ignored).

        Recommended on the built-in grid: decisions every 5 s, the recommended program
        (:data:`PROGRAM_SETTINGS`), the learner starting from the values planned on the IRL
        model and acting on them (Boltzmann at temperature 0.1, not learning on during the
        evaluation), greedy ties to the expert's action. On SUMO: the same program and
        planned start but a table reward, acting at temperature 0.01 without online training
        and leaving the expert's lists only where 100 tuples of an action and a family-wise
        95% test support it (``safe_min_count=100``, ``safe_baseline="known"``,
        ``safe_test="baseline-bonferroni"``). The paper's:
        decisions every second (on SUMO the scenario's interval), its program, a learner
        replaying the demonstrations and learning on (on SUMO: trained online for 4 runs)."""
        if program not in PROGRAMS:
            raise ValidationError(f"program must be one of {PROGRAMS}; got {program!r}")
        base: dict[str, Any] = {"quick": quick, "simulator": simulator, "program": program,
                                **PROGRAM_SETTINGS[program]}  # fmt: skip
        if program == "recommended" and simulator != "sumo":
            base.update(decision_interval=5, learner_start="plan", act_temperature=0.1,
                        learn_during_evaluation=False, greedy_ties="policy",
                        controllers=BUILTIN_ORDER)  # fmt: skip
        if simulator == "sumo":
            base.update(demo_episodes=8, examples=None, epsilon=0.3, eval_seconds=None,
                        temperature=0.05, act_temperature=0.005, train_episodes=4,
                        pretrain_episodes=4, learn_during_evaluation=False,
                        greedy_ties="policy", unvisited="min", controllers=SUMO_ORDER)  # fmt: skip
            if quick:
                base.update(seeds=2, demo_seconds=600, eval_seconds=600, pretrain_seconds=600,
                            demo_episodes=2, train_episodes=1, pretrain_episodes=1)  # fmt: skip
            if program == "recommended":
                # the planned start, acting on its values at a low temperature, with a table
                # reward and safe improvement over the expert's lists (safe_actions: the
                # lists' action in every state unless another was tried 100 times there and
                # beats it in the lists' own values at 95%, one family of tests per signal).
                # 5 seeds: grid2x2 24.108 s, the expert's on every seed; cologne8 46.18
                # (fixed-time 48.70); with N_min 10 and the demonstrated baseline 24.119
                # and 53.68; docs/guide/learned_rewards.md, "On SUMO"
                base.update(learner_start="plan", train_episodes=0, act_temperature=0.01,
                            reward_features="table", known_signs=False, safe_min_count=100,
                            safe_baseline="known", safe_test="baseline-bonferroni")  # fmt: skip
        elif quick:
            base.update(seeds=3, examples=(500, 1000, 2000), eval_seconds=400)
        base.update({k: v for k, v in overrides.items() if v is not None})
        if base.get("examples") is not None:
            base["examples"] = tuple(sorted(int(v) for v in base["examples"]))
        return cls(**base).validated()

    def replace(self, **changes: Any) -> ReproduceConfig:
        return dataclasses.replace(self, **changes).validated()

    def validated(self) -> ReproduceConfig:
        if isinstance(self.reward_features, bool):  # the form before named feature sets
            named = "phase-levels" if self.reward_features else "table"
            return dataclasses.replace(self, reward_features=named).validated()
        if self.reward_features not in REWARD_FEATURES:
            raise ValidationError(
                f"reward_features must be one of {REWARD_FEATURES}; got {self.reward_features!r}"
            )
        if self.known_signs and self.reward_features == "table":
            raise ValidationError("known_signs needs reward features (not reward_features='table')")
        for name in ("seeds", "demo_episodes", "pretrain_episodes"):
            if getattr(self, name) < 1:
                raise ValidationError(f"{name} must be >= 1; got {getattr(self, name)}")
        if self.train_episodes < 0:
            raise ValidationError(f"train_episodes must be >= 0; got {self.train_episodes}")
        if self.examples is not None and (not self.examples or min(self.examples) < 1):
            raise ValidationError(f"examples must be positive counts; got {self.examples}")
        for name in ("demo_seconds", "eval_seconds", "pretrain_seconds"):
            value = getattr(self, name)
            if value is not None and value < 1:
                raise ValidationError(f"{name} must be >= 1 second; got {value}")
        if self.eval_seconds is not None and self.window > self.eval_seconds:
            raise ValidationError(
                f"window ({self.window} s) must not exceed eval_seconds ({self.eval_seconds})"
            )
        if not 0.0 <= self.epsilon <= 1.0:
            raise ValidationError(f"epsilon must be in [0, 1]; got {self.epsilon}")
        if self.greedy_ties not in GREEDY_TIES:
            raise ValidationError(
                f"greedy_ties must be one of {GREEDY_TIES}; got {self.greedy_ties!r}"
            )
        if self.seeds * self.demo_episodes > 1000:
            raise ValidationError(
                f"seeds x demo_episodes must be <= 1000 (the demonstration runs' seeds stay "
                f"below the evaluation seeds); got {self.seeds} x {self.demo_episodes}"
            )
        if self.program not in PROGRAMS:
            raise ValidationError(f"program must be one of {PROGRAMS}; got {self.program!r}")
        if self.learner_start not in LEARNER_STARTS:
            raise ValidationError(
                f"learner_start must be one of {LEARNER_STARTS}; got {self.learner_start!r}"
            )
        if self.safe_min_count is not None and (
            isinstance(self.safe_min_count, bool)
            or not isinstance(self.safe_min_count, int)
            or self.safe_min_count < 0
        ):
            raise ValidationError(
                f"safe_min_count must be None or an integer >= 0; got {self.safe_min_count!r}"
            )
        from mairl.experiments.training import SAFE_TESTS

        if self.safe_test not in SAFE_TESTS:
            raise ValidationError(f"safe_test must be one of {SAFE_TESTS}; got {self.safe_test!r}")
        if self.safe_baseline not in SAFE_BASELINES:
            raise ValidationError(
                f"safe_baseline must be one of {SAFE_BASELINES}; got {self.safe_baseline!r}"
            )
        if self.decision_interval is not None and self.decision_interval < 1:
            raise ValidationError(
                f"decision_interval must be >= 1 second; got {self.decision_interval}"
            )
        if not self.margin_cap > 0 or not self.slack_penalty >= 0:
            raise ValidationError(
                f"margin_cap must be > 0 and slack_penalty >= 0; got {self.margin_cap}, "
                f"{self.slack_penalty}"
            )
        from mairl.experiments.demonstrate import DEMONSTRATORS

        if self.expert not in DEMONSTRATORS and not Path(self.expert).is_file():
            raise ValidationError(
                f"expert must be one of {list(DEMONSTRATORS)} or a decision-list file; "
                f"got {self.expert!r}"
            )
        if not self.controllers or len(set(self.controllers)) != len(self.controllers):
            raise ValidationError(f"controllers must be distinct names; got {self.controllers}")
        return self

    def make_simulator(self, *, decision_interval: int | None = None) -> Any:
        """The simulator; ``decision_interval`` replaces the configured one (built-in)."""
        from mairl.simulators import make_simulator

        options = dict(self.env_options)
        interval = decision_interval or self.decision_interval
        if interval is not None and self.simulator != "sumo":
            # an interval given with the simulator's options (--decision-interval) wins
            if decision_interval is not None or "decision_interval" not in options:
                options["decision_interval"] = interval
        return make_simulator(self.simulator, grid=self.grid, scenario=self.scenario,
                              options=options, seed=self.seed,
                              green_time=self.green_time, min_green=self.min_green)  # fmt: skip

    def irl_options(self, sim: Any) -> dict[str, Any]:
        """Options of :func:`mairl.irl.learned.learn_rewards` for the configured program."""
        return {
            "lam": self.lam, "eps": self.eps, "theta_max": self.theta_max,
            "unvisited": self.unvisited, "slack_penalty": self.slack_penalty,
            "margin_cap": self.margin_cap, "prefer_expert": self.program != "paper",
            "features": (None if self.reward_features == "table"
                         else sim.reward_features(self.reward_features)),
            "known_signs": self.known_signs,
            "structures": sim.factor_structures() if self.factored else None,
        }  # fmt: skip

    def to_json(self) -> dict[str, Any]:
        from mairl.data.atomic import json_number

        out = dataclasses.asdict(self)
        out["grid"] = f"{self.grid[0]}x{self.grid[1]}"
        for name in ("slack_penalty", "margin_cap"):
            out[name] = json_number(out[name])
        return out


def versions() -> dict[str, str]:
    """Versions of Python and the packages the results depend on."""
    from importlib import metadata

    from mairl import __version__

    out = {"mairl": __version__, "python": platform.python_version()}
    for pkg in ("numpy", "scipy", "highspy", "numba", "pyarrow", "pettingzoo", "gymnasium",
                "matplotlib", "eclipse-sumo"):  # fmt: skip
        try:
            out[pkg] = metadata.version(pkg)
        except metadata.PackageNotFoundError:
            out[pkg] = "not installed"
    return out


class _Timer:
    def __init__(self) -> None:
        self.stages: dict[str, float] = {}
        self.start = time.perf_counter()

    @contextmanager
    def stage(self, name: str) -> Iterator[None]:
        t0 = time.perf_counter()
        yield
        self.stages[name] = round(time.perf_counter() - t0, 3)

    def total(self) -> float:
        return round(time.perf_counter() - self.start, 3)


@dataclass(frozen=True)
class _Plan:
    """What the configuration means on this simulator: durations in seconds, counts."""

    demo_seconds: int
    eval_seconds: int
    pretrain_seconds: int
    examples: tuple[int, ...]
    decisions: int
    seeds: tuple[list[int], list[int], list[int]]
    fig2_agent: str


def _plan(cfg: ReproduceConfig, sim: Any) -> _Plan:
    own = sim.default_seconds
    examples = cfg.examples
    if cfg.demo_seconds is not None:
        demo_seconds = cfg.demo_seconds
    elif examples is not None and own is None:  # the built-in grid: one decision a second
        demo_seconds = max(examples) * sim.step_seconds
    else:
        demo_seconds = own
    if demo_seconds is None:
        raise ValidationError("give demo_seconds (the simulator has no run length of its own)")
    decisions = cfg.demo_episodes * sim.steps(demo_seconds)
    if examples is None:  # an eighth, a quarter, a half and all of the decisions
        examples = tuple(sorted({max(1, decisions // d) for d in (8, 4, 2, 1)}))
    if max(examples) > decisions:
        raise ValidationError(
            f"examples go up to {max(examples)} decisions per agent, but the demonstrations "
            f"hold {decisions} ({cfg.demo_episodes} runs of {demo_seconds} s at "
            f"{sim.step_seconds} s a decision)"
        )
    eval_seconds = cfg.eval_seconds or own or demo_seconds
    if cfg.window > eval_seconds:
        raise ValidationError(f"window ({cfg.window} s) exceeds the evaluation ({eval_seconds} s)")
    pretrain = cfg.pretrain_seconds or (own or max(examples) * sim.step_seconds)
    agents = sim.agents
    fig2_agent = cfg.fig2_agent or agents[0]
    if fig2_agent not in agents:
        raise ValidationError(f"fig2_agent {fig2_agent!r} is not an agent of {sim.label()}")
    e = max(cfg.train_episodes, cfg.pretrain_episodes, 1)
    k_seeds = range(cfg.seeds)
    seeds = ([cfg.seed + k * cfg.demo_episodes for k in k_seeds],
             [cfg.seed + 1000 + k for k in k_seeds],
             [cfg.seed + 2000 + k * e for k in k_seeds])  # fmt: skip
    return _Plan(demo_seconds, eval_seconds, pretrain, tuple(examples), decisions, seeds,
                 fig2_agent)  # fmt: skip


def run(config: ReproduceConfig, *, progress: bool = False) -> dict[str, Any]:
    """Run the experiment and return the results mapping (schema in the module docstring)."""
    from mairl.parallel import get_executor

    cfg = config
    timer = _Timer()
    sim = cfg.make_simulator()
    plan = _plan(cfg, sim)
    # one executor for every stage (a process pool or Ray session started once; with the
    # CLI's Ray session already running, the executor joins it)
    runner = get_executor(cfg.executor)
    try:
        return _run(cfg, sim, plan, timer, runner, progress=progress)
    finally:
        runner.close()


def learner_options(cfg: ReproduceConfig, sim: Any, tables: Any = None) -> dict[str, Any]:
    """What every learner task reads of the config: how a learner starts and trains
    (``_train_seed``) and how it acts in Figure 4 (``_fig4_controller``);
    ``benchmarks/resco.py`` builds its learners with the same. ``tables``: the
    demonstrator's policy tables (:meth:`Demonstrator.policy_tables`), the safe learner's
    baseline when ``cfg.safe_baseline`` is ``"known"``."""
    # a demonstrator without tables (a baseline controller) keeps the demonstrated policy
    baseline = tables if cfg.safe_baseline == "known" and cfg.safe_min_count is not None else None
    return {"sim": sim, "temperature": cfg.temperature, "reward_scale": cfg.reward_scale,
            "start": cfg.learner_start, "safe": cfg.safe_min_count, "baseline": baseline,
            "safe_test": cfg.safe_test,
            "learn": cfg.learn_during_evaluation, "act_temperature": cfg.act_temperature,
            "greedy_ties": cfg.greedy_ties,
            "paper_temperature": ReproduceConfig.temperature}  # fmt: skip


# ---- executor tasks (module level, so that worker processes can import them) -------------


def _record_seed(item: tuple[int, bool], kw: dict[str, Any]) -> Any:
    """One seed's demonstrations: ``item`` = (first run's seed, with raw counts)."""
    from mairl.experiments.demonstrate import record_demonstrations

    return record_demonstrations(kw["sim"], seed=item[0], counts=item[1], seconds=kw["seconds"],
                                 episodes=kw["episodes"], epsilon=kw["epsilon"],
                                 expert=kw.get("expert"))  # fmt: skip


def _new_learner(
    kw: dict[str, Any], rewards: Any, seed: int, steps: Any = None, **options: Any
) -> Any:
    """A started learner: from the values planned on the rewards' models (``kw["start"]``
    ``"plan"``; rewards without models, the paper's learner's and the true reward, learn
    theirs), else by replaying the aligned warm-start ``steps`` ``(3, T, G)`` when given."""
    from mairl.experiments.training import build_learner

    sim = kw["sim"]
    planned = kw["start"] == "plan" and rewards is not None and bool(rewards.transitions)
    learner = build_learner(agents=sim.agents, rewards=rewards, n_states=sim.n_states(),
                            n_actions=sim.n_actions(), seed=seed,
                            reward_scale=kw["reward_scale"],
                            start="plan" if planned else "replay",
                            safe_min_count=None if rewards is None else kw.get("safe"),
                            safe_baseline=None if rewards is None else kw.get("baseline"),
                            safe_test=kw.get("safe_test", "planned"),
                            **options)  # fmt: skip
    if steps is not None and not planned:
        learner.update_batch(steps[0], steps[1], None, steps[2])
    return learner


def _train_seed(item: tuple[int, Any, Any], kw: dict[str, Any]) -> Any:
    """Online training of one learner (a task): ``item`` = (first run's seed, rewards or
    None for the true reward, warm-start steps or None); returns its ``state_dict()``."""
    from mairl.evaluation.rollout import run as run_sim

    seed, rewards, steps = item
    learner = _new_learner(kw, rewards, seed, steps, temperature=kw["temperature"])
    for e in range(kw["episodes"]):
        run_sim(kw["sim"], learner, seed=seed + e, seconds=kw["seconds"], env=_env(kw))
    return learner.state_dict()


def _compact_steps(steps: tuple[Any, Any, Any]) -> Any:
    """Aligned ``(T, G)`` warm-start steps as one small-dtype ``(3, T, G)`` array to ship."""
    import numpy as np

    stacked = np.stack(steps)
    return stacked.astype(np.uint8) if stacked.max(initial=0) < 256 else stacked


_ENV_CACHE: dict[str, Any] = {}


def _env(kw: dict[str, Any]) -> Any:
    """One env per worker for the built-in grid: ``reset(seed)`` restores a fresh env's start
    and the network is reused (SUMO makes its own per run)."""
    sim = kw["sim"]
    if sim.name != "builtin":
        return None
    key = repr((sim.describe(), kw["seconds"]))
    if key not in _ENV_CACHE:
        _ENV_CACHE.clear()
        _ENV_CACHE[key] = sim.make_env(seed=0, seconds=kw["seconds"])
    return _ENV_CACHE[key]


class _Frozen:
    """A learner that acts but no longer learns (the trained SUMO learner is evaluated as
    it ended its training)."""

    def __init__(self, learner: Any) -> None:
        self.learner = learner

    def reset(self, *, seed: int | None = None) -> None:
        self.learner.reset(seed=seed)

    def act(self, observations: Mapping[str, Any], infos: Any = None) -> dict[str, int]:
        return self.learner.act(observations, infos)


def _fig4_controller(name: str, seed: int, data: Any, kw: dict[str, Any]) -> Any:
    sim = kw["sim"]
    if name == "expert-1s":
        return kw["expert"].controller(kw["sim_1s"])
    if name == "expert":
        return kw["expert"].controller(sim)
    if name not in LEARNERS:
        return sim.controller(name, seed=seed)
    if name == "learner-paper":  # the paper's learner: replayed start, learning on, any action
        return _new_learner({**kw, "safe": None, "baseline": None}, data[0], seed, data[1],
                            temperature=kw["paper_temperature"])  # fmt: skip
    greedy = name == "learner-greedy"
    rewards = None if name == "true-reward" else data[0]
    state = data if name == "true-reward" else data[1]
    # a trained learner's state, or the seed's aligned demonstration steps to start from
    trained = isinstance(state, tuple) and len(state) == 2 and isinstance(state[1], dict)
    learner = _new_learner(kw, rewards, seed, None if trained else state,
                           temperature=kw["temperature"],
                           **({"selection": "greedy"} if greedy else {}))  # fmt: skip
    if trained:
        learner.load_state_dict(*state)
    if greedy:
        learner.set_greedy()
        if kw["greedy_ties"] != "lowest":
            fallback = kw.get("baseline") or dict(
                zip(rewards.agents, rewards.expert_policy, strict=True)
            )
            learner.set_tie_break(kw["greedy_ties"], fallback)
    elif kw["act_temperature"] is not None:
        learner.set_temperature(kw["act_temperature"])
    return learner if kw["learn"] else _Frozen(learner)


def _fig4_run(item: tuple[str, int, Any], kw: dict[str, Any]) -> Any:
    """One Figure 4 run (an executor task): build controller ``name`` for ``seed``, run it
    for ``kw["seconds"]``, return the :class:`RunRecord` (without per-agent series)."""
    from mairl.evaluation.rollout import run as run_sim

    name, seed, data = item
    controller = _fig4_controller(name, seed, data, kw)
    if name == "expert-1s":  # on the grid deciding every second, then in the run's steps
        record = run_sim(kw["sim_1s"], controller, seed=seed, seconds=kw["seconds"])
        record = _coarsen(record, kw["sim"].step_seconds)
    else:
        record = run_sim(kw["sim"], controller, seed=seed, seconds=kw["seconds"], env=_env(kw))
    return dataclasses.replace(record, agent_waiting=record.agent_waiting[:, :0])


def _coarsen(record: Any, k: int) -> Any:
    """A one-second run in steps of ``k`` seconds, as a run deciding every ``k`` seconds
    reports them: levels averaged over each step's seconds, vehicles that left summed."""
    n = record.waiting.size // k * k

    def mean(x: Any) -> Any:
        return x[:n].reshape(n // k, k, *x.shape[1:]).mean(axis=1)

    return dataclasses.replace(
        record, waiting=mean(record.waiting), in_network=mean(record.in_network),
        throughput=record.throughput[:n].reshape(n // k, k).sum(axis=1),
        agent_waiting=mean(record.agent_waiting), tuples=None,
    )  # fmt: skip


def _map(runner: Any, fn: Any, items: list[Any], shared: dict[str, Any], bar: Any) -> list:
    """``runner.map`` (the serial executor advancing the bar item by item)."""
    if runner.name != "serial":
        return runner.map(fn, items, shared=shared)
    out = []
    for item in items:
        out.append(fn(item, shared))
        bar.update(1)
    return out


def _run(
    cfg: ReproduceConfig, sim: Any, plan: _Plan, timer: _Timer, runner: Any, *, progress: bool
) -> dict[str, Any]:
    from mairl.evaluation.compare import summarize_runs
    from mairl.evaluation.rollout import LABELS, progress_bar
    from mairl.experiments.demonstrate import Demonstrator
    from mairl.experiments.figures import fig2_section, fig3_section, fig4_comparisons
    from mairl.experiments.report import findings
    from mairl.irl import PerAgentSolveError
    from mairl.irl.learned import learn_rewards

    demo_seeds, eval_seeds, pre_seeds = plan.seeds
    expert = Demonstrator.of(cfg.expert)
    described = expert.describe(sim)  # a bad name or list file is refused before anything runs
    irl_kw: dict[str, Any] = {**cfg.irl_options(sim), "executor": runner}
    planned = cfg.learner_start == "plan"
    with timer.stage("demonstrations"):
        # raw counts only for seed 0, the table written out (a third of each table's bytes)
        demo_kw = {"sim": sim, "seconds": plan.demo_seconds, "episodes": cfg.demo_episodes,
                   "epsilon": cfg.epsilon, "expert": expert}  # fmt: skip
        items = [(s, k == 0) for k, s in enumerate(demo_seeds)]
        with progress_bar(len(items), desc="demonstrate", enabled=progress) as bar:
            demos = _map(runner, _record_seed, items, demo_kw, bar)
    tables = expert.policy(sim, demos)  # a baseline's: the policy it demonstrated
    n_max = max(plan.examples)

    with timer.stage("fig3_irl_and_match"):
        total = cfg.seeds * len(plan.examples)
        with progress_bar(total, desc="irl (fig 3)", enabled=progress) as bar:
            fig3, l1_full = fig3_section(
                demos, tables, examples=plan.examples, irl_options=irl_kw,
                tick=lambda: bar.update(1), keep=n_max, keep_all_models=planned,
            )  # fmt: skip

    with timer.stage("fig2_regularizers"):
        by_reg: dict[str, list[Any]] = {}
        failed: list[dict[str, Any]] = []
        others = [r for r in cfg.regularizers if r != "l1"]
        with progress_bar(len(others) * cfg.seeds, desc="irl (fig 2)", enabled=progress) as bar:
            for reg in cfg.regularizers:
                if reg == "l1":
                    by_reg[reg] = l1_full
                    continue
                by_reg[reg] = []
                for k, d in enumerate(demos):
                    try:
                        by_reg[reg].append(learn_rewards(d, regularizer=reg, examples=n_max,
                                                         keep_models=False, **irl_kw))  # fmt: skip
                    except PerAgentSolveError as exc:
                        # neither HiGHS nor Clarabel solved it: leave this seed out, and say so
                        reasons = {str(a): m for a, m in exc.failures.items()}
                        failed.append(
                            {"regularizer": reg, "seed": demo_seeds[k], "failures": reasons}
                        )
                    bar.update(1)
        by_reg = {reg: runs for reg, runs in by_reg.items() if runs}
        fig2 = fig2_section(by_reg, demos, agent=plan.fig2_agent, n_states=cfg.fig2_states)
        fig2["failed"] = failed
    paper_rewards: list[Any] = []
    if "learner-paper" in cfg.controllers:
        with timer.stage("irl_paper_program"):
            paper_kw = {**irl_kw, **ReproduceConfig.preset(program="paper").irl_options(sim)}
            paper_rewards = [learn_rewards(d, examples=n_max, keep_models=False, **paper_kw)
                             for d in demos]  # fmt: skip
    maxent_rewards: list[Any] = []
    if "learner-maxent" in cfg.controllers:
        # the same demonstrations, model and features as the LP's; models kept for the
        # planned start
        with timer.stage("irl_maxent"):
            maxent_rewards = [learn_rewards(d, method="maxent", examples=n_max,
                                            keep_models=planned, **irl_kw)
                              for d in demos]  # fmt: skip

    agents = sim.agents
    # Figure 4 replays the aligned steps (3 bytes an agent-step): the tables of seeds 1..S
    # are not needed again (seed 0's is written out), so they go now, caches and all
    warm = [_compact_steps(d.first(n_max).aligned_steps(agents)) for d in demos]
    demos = demos[:1]
    lean = l1_full if planned else [r.without_models() for r in l1_full]
    wanted = set(cfg.controllers)
    train_kw = learner_options(cfg, sim, expert.policy_tables(sim))
    trained: list[Any] = [None] * cfg.seeds
    with timer.stage("train_learner"):
        if cfg.train_episodes and wanted & {"learner", "learner-greedy"}:
            kw = {**train_kw, "seconds": plan.eval_seconds, "episodes": cfg.train_episodes}
            items = [(pre_seeds[k], lean[k], warm[k]) for k in range(cfg.seeds)]
            with progress_bar(len(items), desc="train", enabled=progress) as bar:
                trained = _map(runner, _train_seed, items, kw, bar)
    states: list[Any] = [None] * cfg.seeds
    with timer.stage("pretrain_true_reward"):
        if "true-reward" in wanted:
            kw = {**train_kw, "seconds": plan.pretrain_seconds,
                  "episodes": cfg.pretrain_episodes}  # fmt: skip
            items = [(s, None, None) for s in pre_seeds]
            with progress_bar(len(items), desc="pretrain", enabled=progress) as bar:
                states = _map(runner, _train_seed, items, kw, bar)

    labels = {**LABELS,
              "fixed-time": f"fixed-time ({cfg.green_time}-step greens)"
              if sim.name == "builtin" else "fixed-time (the network's program)",
              "max-pressure": f"max-pressure (min green {cfg.min_green})"
              if sim.name == "builtin" else "max-pressure",
              "expert-1s": "expert deciding every second (the paper's setting)",
              "learner-paper": "learner on the paper's program (replayed start)",
              "learner-maxent": "learner on average-reward MaxEnt rewards"}  # fmt: skip
    if expert.name != "paper":
        labels["expert"] = f"expert: {described['label']}"
        labels["expert-1s"] = f"expert ({described['label']}) deciding every second"
    with timer.stage("fig4_evaluation"):
        # one task per (controller, seed); each carries only its seed's data: the learners'
        # rewards and warm-start steps (or trained state), the pre-trained learner's state
        runs_in: list[tuple[str, int, Any]] = []
        for name in cfg.controllers:
            for k, seed in enumerate(eval_seeds):
                learned = (lean[k], trained[k] if trained[k] is not None else warm[k])
                data = {"learner": learned, "learner-greedy": learned,
                        "learner-paper": (paper_rewards[k], warm[k]) if paper_rewards else None,
                        "learner-maxent": (maxent_rewards[k], warm[k]) if maxent_rewards
                        else None,
                        "true-reward": states[k]}.get(name)  # fmt: skip
                runs_in.append((name, seed, data))
        fig4_kw = {
            **train_kw, "seconds": plan.eval_seconds, "expert": expert,
            "sim_1s": cfg.make_simulator(decision_interval=1) if sim.name == "builtin" else None,
        }  # fmt: skip
        with progress_bar(len(runs_in), desc="evaluate", enabled=progress) as bar:
            runs = _map(runner, _fig4_run, runs_in, fig4_kw, bar)
        by_name = {n: runs[i * cfg.seeds : (i + 1) * cfg.seeds]
                   for i, n in enumerate(cfg.controllers)}  # fmt: skip
        fig4 = summarize_runs(by_name, {n: labels.get(n, n) for n in by_name}, sim=sim,
                              seconds=plan.eval_seconds, seeds=eval_seeds,
                              window=cfg.window)  # fmt: skip

    results: dict[str, Any] = {
        "schema": SCHEMA,
        "config": {
            **cfg.to_json(),
            "examples": list(plan.examples),
            "demo_seconds": plan.demo_seconds,
            "eval_seconds": plan.eval_seconds,
            "pretrain_seconds": plan.pretrain_seconds,
            "fig2_agent": plan.fig2_agent,
        },
        "simulator": {
            **sim.describe(),
            "agents": {a: list(s) for a, s in sim.sizes.items()},
            "decisions_per_agent": plan.decisions,
        },
        "seeds": {
            "demonstration": demo_seeds,
            "evaluation": eval_seeds,
            "pretraining": pre_seeds,
        },
        "versions": versions(),
        "demonstrator": described,
        "fig2": fig2,
        "fig3": fig3,
        "fig4": fig4,
    }
    results["comparisons"] = fig4_comparisons(fig4)
    results["findings"] = findings(results)
    results["timing"] = {"total_seconds": timer.total(), "stages": timer.stages}
    results["_rewards_seed0"] = l1_full[0]
    results["_demos_seed0"] = demos[0]
    return results


REQUIRED_KEYS = {
    "fig3": ("examples", "match_mean", "match_low", "match_high", "n_seeds"),
    "fig4": ("controllers", "time", "window", "n_seeds"),
    "fig2": ("regularizers", "summary", "states", "reward_mean"),
}


def check_results(results: Mapping[str, Any]) -> None:
    """Raise ``ValidationError`` if ``results`` lacks a documented key."""
    for key in ("schema", "config", "seeds", "versions", "timing", "comparisons", "findings"):
        if key not in results:
            raise ValidationError(f"results lack {key!r}")
    for section, keys in REQUIRED_KEYS.items():
        for key in keys:
            if key not in results.get(section, {}):
                raise ValidationError(f"results lack {section}.{key}")
    for name, c in results["fig4"]["controllers"].items():
        for key in ("waiting_mean", "waiting_ci", "label", "series_mean"):
            if key not in c:
                raise ValidationError(f"results lack fig4.controllers.{name}.{key}")


RUN_FILES = (
    "results.json",
    "fig2_rewards.png",
    "fig3_match.png",
    "fig4_vehicles.png",
    "report.md",
    "report.html",
    "demonstrations_seed0.parquet",
    "rewards_l1_seed0.npz",
)
# what a run folder may hold: these, and the metadata files of older mairl versions
RUN_FOLDER_FILES = (*RUN_FILES, "rewards_l1_seed0.json", "demonstrations_seed0.json")


def write_outputs(results: dict[str, Any], out: Any) -> dict[str, Path]:
    """Write results.json, the figures, report.md / report.html and the seed-0 data into
    the run folder ``out`` (a path, or an open :class:`mairl.data.runs.RunFolder`): staged,
    then moved into place with ``manifest.json`` last, which
    :func:`mairl.data.runs.read_run` checks."""
    from mairl.data import write_demonstrations, write_json
    from mairl.data.runs import RunFolder
    from mairl.experiments.plots import write_figures
    from mairl.experiments.report import write_report
    from mairl.irl.learned import save_rewards

    if not isinstance(out, RunFolder):
        with RunFolder(out, allowed=RUN_FOLDER_FILES) as opened:
            return write_outputs(results, opened)
    folder = out.staging
    rewards = results.pop("_rewards_seed0", None)
    demos = results.pop("_demos_seed0", None)
    check_results(results)
    names = ["results.json"]
    write_json(out.path("results.json"), results)
    try:
        figures = write_figures(results, folder)
    except ImportError as exc:
        # without matplotlib the numbers and the report are still useful
        import sys

        print(f"mairl: warning: no figures written: {exc}", file=sys.stderr)
        figures = {}
    names += [*figures, *write_report(results, folder, figures=figures)]
    if demos is not None:
        names.append(write_demonstrations(out.path("demonstrations_seed0.parquet"), demos).name)
    if rewards is not None:
        names.append(save_rewards(out.path("rewards_l1_seed0.npz"), rewards).name)
    final = out.commit()
    return {name: final[name] for name in [*names, "manifest.json"]}


def reproduce(
    config: ReproduceConfig, *, out: str | os.PathLike[str] = "mairl-out", progress: bool = False
) -> dict[str, Path]:
    """Run and write everything into ``out``; returns name -> path. The folder is locked
    before the run starts, so a second run into it is refused at once."""
    from mairl.data.runs import RunFolder

    with RunFolder(out, allowed=RUN_FOLDER_FILES) as folder:
        results = run(config, progress=progress)
        return write_outputs(results, folder)
