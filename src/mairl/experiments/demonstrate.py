"""Recording demonstrations (the ``mairl demonstrate`` step), on either simulator.

A :class:`Demonstrator` drives the simulator: by default (``paper``) its decision-list
experts (the paper's lists on the built-in grid, the scenario's on SUMO); else a baseline
by name (``fixed-time``, ``max-pressure``; on SUMO also ``actuated``, SUMO's own
vehicle-actuated control) or the decision lists of a file
(:mod:`mairl.controllers.list_files`). With probability ``epsilon`` per agent and decision
a uniformly random action replaces the demonstrator's
(:class:`mairl.controllers.EpsilonNoisy`; under SUMO's own control the random phase is
switched to through the yellow and the program runs on from it). Rows where the
random draw was taken are ``source = "exploration"``, the others ``"expert"``: IRL reads
the expert policy from the first and the transition model from both. Decisions the
simulator could not act on (a SUMO light in yellow or minimum green) are marked
``blocked``. ``exploration_seconds`` adds a run of a uniformly random controller (all rows
``exploration``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mairl.data import Demonstrations, concat, from_arrays
from mairl.errors import ValidationError
from mairl.evaluation.rollout import progress_bar, run

# demonstrators by name; anything else given where a demonstrator is expected is a file
DEMONSTRATORS = ("paper", "fixed-time", "max-pressure", "actuated")
SUMO_ONLY = ("actuated",)


@dataclass(frozen=True)
class Demonstrator:
    """Who demonstrates: ``name`` one of :data:`DEMONSTRATORS` or ``"file"`` (decision
    lists read from ``path``; ``text`` is the file's text, read once so that worker
    processes need not read it again). Build one with :meth:`of`."""

    name: str = "paper"
    path: str | None = None
    text: str | None = None

    @classmethod
    def of(cls, spec: Demonstrator | str | None) -> Demonstrator:
        """A demonstrator from a name, a decision-list file's path, or one (None: paper)."""
        if spec is None:
            return cls()
        if isinstance(spec, Demonstrator):
            return spec
        if not isinstance(spec, (str, Path)):
            raise TypeError(f"a demonstrator is a name or a file; got {spec!r}")
        if str(spec) in DEMONSTRATORS:
            return cls(str(spec))
        file = Path(spec)
        if not file.is_file():
            raise ValidationError(
                f"expert must be one of {list(DEMONSTRATORS)} or a decision-list file; "
                f"{str(spec)!r} is neither (no such file)"
            )
        from mairl.controllers.list_files import read_list_text

        return cls("file", str(file), read_list_text(file))

    def controller(self, sim: Any) -> Any:
        """The demonstrating controller on ``sim`` (checked: a name the simulator has, or
        lists that parse for every agent)."""
        if self.name == "paper":
            return sim.expert()
        if self.name == "file":
            from mairl.controllers import DecisionListController
            from mairl.controllers.list_files import parse_list_file

            lists = parse_list_file(self.text or "", sim.n_actions(), source=str(self.path))
            return DecisionListController(lists, n_phases=sim.n_actions())
        if self.name not in sim.controller_names:
            raise ValidationError(
                f"the demonstrator {self.name!r} needs SUMO (its own actuated control); "
                f"{sim.label()} has {[n for n in DEMONSTRATORS if n not in SUMO_ONLY]} or a "
                "decision-list file"
            )
        return sim.controller(self.name)

    def policy_tables(self, sim: Any) -> dict[str, np.ndarray] | None:
        """agent -> the demonstrator's action per state, for a state-based demonstrator
        (decision lists); None for one that reads more than the state (a baseline)."""
        controller = self.controller(sim)
        tables = getattr(controller, "policy_tables", None)
        return tables() if tables is not None else None

    def policy(self, sim: Any, demos: list[Demonstrations]) -> dict[str, np.ndarray]:
        """:meth:`policy_tables`, or for a baseline the policy it showed in ``demos``: per
        agent the most frequent expert action per state over all tables (``-1`` where none)."""
        tables = self.policy_tables(sim)
        if tables is not None:
            return tables
        from mairl.mdp.estimation import expert_policy

        first, out = demos[0], {}
        for agent in first.agents:
            parts = [d.tuples(agent, source="expert") for d in demos]
            out[agent] = expert_policy(np.concatenate([p[0] for p in parts]),
                                       np.concatenate([p[1] for p in parts]),
                                       n_states=first.n_states_of(agent),
                                       n_actions=first.n_actions_of(agent))  # fmt: skip
        return out

    def describe(self, sim: Any) -> dict[str, Any]:
        """JSON-ready: ``name``, a ``label`` for reports and the ``options`` it ran with."""
        options: dict[str, Any] = {}
        builtin = sim.name == "builtin"
        if self.name == "paper":
            label = "the paper's decision lists" if builtin else "the scenario's decision lists"
        elif self.name == "file":
            lists = self.controller(sim).lists
            label = f"decision lists of {Path(str(self.path)).name}"
            options = {"file": str(self.path), "lists": {a: str(r) for a, r in lists.items()}}
        elif self.name == "fixed-time":
            label = "fixed-time"
            options = ({"green_seconds": sim.green_time} if builtin
                       else {"program": "the network's own fixed-time program"})  # fmt: skip
        elif self.name == "max-pressure":
            label = "max-pressure"
            options = ({"min_green_seconds": sim.min_green} if builtin
                       else {"min_green": "the environment's minimum green"})  # fmt: skip
        else:
            self.controller(sim)  # refused on the built-in grid
            label = "actuated (SUMO)"
            options = {"program": "SUMO's actuated control built from the network's program",
                       "max_green_seconds": 60}  # fmt: skip
        return {"name": self.name, "label": label, "options": options}


def _to_demos(
    record: Any,
    sizes: dict[str, tuple[int, int]],
    *,
    episode_offset: int,
    all_exploration: bool,
    counts: bool = True,
) -> Demonstrations:
    """A run's ``(T, M)`` tuple arrays -> table rows (step-major: every agent of step 0,
    then of step 1, ...), without a Python object per row."""
    tup = record.tuples
    t, m = tup["state"].shape
    explore = np.ones((t, m), bool) if all_exploration else tup["random"]
    keep_counts = counts and tup["counts"].shape[2] > 0
    return from_arrays(
        episode=np.repeat(tup["episode"] + episode_offset, m),
        step=np.repeat(tup["step"], m),
        agent_index=np.tile(np.arange(m, dtype=np.int32), t),
        agent_names=record.agents,
        state=tup["state"].ravel(),
        action=tup["action"].ravel(),
        next_state=tup["next_state"].ravel(),
        expert=~explore.ravel(),
        blocked=tup["blocked"].ravel(),
        counts=tup["counts"].reshape(t * m, -1) if keep_counts else None,
        n_states={a: n for a, (n, _) in sizes.items()},
        n_actions={a: k for a, (_, k) in sizes.items()},
    )


def record_demonstrations(
    sim: Any = None,
    *,
    seconds: int | None = 16_000,
    episodes: int = 1,
    epsilon: float = 0.2,
    exploration_seconds: int = 0,
    seed: int | None = 0,
    progress: bool = False,
    counts: bool = True,
    expert: Demonstrator | str | None = None,
) -> Demonstrations:
    """Demonstrations of ``expert`` (a :class:`Demonstrator`, a name or a decision-list
    file; default ``paper``: ``sim``'s decision-list experts) on ``sim`` (default: the
    built-in 2 x 2 grid): ``episodes`` runs of ``seconds`` simulated seconds each (None: the
    simulator's own run length). The metadata's ``demonstrator`` is
    :meth:`Demonstrator.describe`.

    Episode ``e`` uses seed ``seed + e`` (env and noise); the optional random run
    uses ``seed + episodes``. Returns one row per agent and decision;
    ``counts=False`` leaves out the raw count columns (a third of the memory).
    """
    from mairl import controllers
    from mairl.simulators import BuiltinGrid

    sim = BuiltinGrid() if sim is None else sim
    seconds = sim.default_seconds if seconds is None else seconds
    if seconds is None or seconds < 1 or episodes < 1:
        raise ValidationError(f"seconds and episodes must be >= 1; got {seconds}, {episodes}")
    if exploration_seconds < 0:
        raise ValidationError(f"exploration_seconds must be >= 0; got {exploration_seconds}")
    base = 0 if seed is None else int(seed)
    demonstrator = Demonstrator.of(expert)
    described = demonstrator.describe(sim)  # checks it before anything runs
    sizes = sim.sizes
    kinds = {k for _, k in sizes.values()}
    n_actions: Any = kinds.pop() if len(kinds) == 1 else sim.n_actions()
    parts = []
    total = sim.steps(seconds) * episodes + (sim.steps(exploration_seconds)
                                             if exploration_seconds else 0)  # fmt: skip
    with progress_bar(total, desc="demonstrate", enabled=progress) as bar:
        for e in range(episodes):
            noisy = controllers.EpsilonNoisy(demonstrator.controller(sim), epsilon, seed=base + e,
                                             n_actions=n_actions)  # fmt: skip
            rec = run(sim, noisy, seed=base + e, seconds=seconds, record_tuples=True, bar=bar)
            parts.append(_to_demos(rec, sizes, episode_offset=e, all_exploration=False,
                                   counts=counts))  # fmt: skip
        if exploration_seconds:
            s = base + episodes
            rnd = controllers.RandomController(n_actions=n_actions, seed=s)
            rec = run(sim, rnd, seed=s, seconds=exploration_seconds, record_tuples=True, bar=bar)
            parts.append(_to_demos(rec, sizes, episode_offset=episodes, all_exploration=True,
                                   counts=counts))  # fmt: skip
    demos = parts[0] if len(parts) == 1 else concat(parts)
    demos.extra.update({"simulator": sim.describe(), "demonstrator": described,
                        "epsilon": epsilon, "seed": seed})  # fmt: skip
    if sim.name == "builtin":
        demos.extra["grid"] = list(sim.grid)
    return demos
