"""Choosing the program's settings from the data: cross-validation on held-out expert actions.

:func:`select_settings` splits the tuples into ``folds`` contiguous blocks of time. For
each fold it estimates the model and the expert policy from the other blocks and solves
the program once per candidate setting. The learned reward is then planned under a model
estimated from the *held-out* block alone, and the planned policy is scored by how well
it predicts that block's expert actions. Ties are credited fairly: where ``k`` actions
are optimal for the learned reward, a held-out action among them earns ``1 / k`` (the
chance that a uniformly random tie-break picks it), so a flat reward (every action tied)
scores ``1 / A``, no better than guessing, however well the demonstrated-action tie rule
would cover for it later.

Planning under the held-out block's own model (``plan_on="held_out"``) makes the score
ask for a reward that explains new demonstrations under an independent estimate of the
dynamics: a reward that only works because of the training model's estimation errors
(e.g. a reward placed where the training model cannot reach, but the world can) loses.
``plan_on="train"`` plans under the training model instead, ``"all"`` under the model of
every tuple. The score asks nothing of the true reward.

The choice (``rule="one_se"``, the one-standard-error rule): the first candidate, in the
order given, whose score is at least the best score minus one standard error of the best
candidate's fold scores. Held-out accuracies of good candidates often differ by less than
their noise; the rule then keeps the candidate listed first (the preferred default) rather
than follow the noise. ``rule="best"`` takes the highest score. See docs/guide/irl.md.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from mairl.errors import SolverError, ValidationError
from mairl.mdp.estimation import estimate_transitions, expert_policy, validate_tuples
from mairl.mdp.planning import optimal_action_sets

if TYPE_CHECKING:
    from mairl.irl.solve import IRLResult

# The paper's program (eq. 18) with the regularisation weight the package's pipelines use.
PAPER_SETTINGS: dict[str, object] = {
    "regularizer": "l1",
    "lam": 0.1,
    "slack_penalty": math.inf,
    "margin_cap": math.inf,
}

# Values of ``state_weights`` in a candidate: weigh each constrained state by the number
# of expert tuples in it (``"visits"``) or by its square root (``"sqrt_visits"``),
# counted on the training tuples of each fold.
VISITS = "visits"
SQRT_VISITS = "sqrt_visits"
WEIGHTINGS = (None, VISITS, SQRT_VISITS)

# The recommended default (docs/guide/irl.md), in order of preference: the two loss shapes
# without a sign constraint (summed smallest margins; margins capped at 0.1) with equal or
# square-root visit weights, at lam 1, and the paper's program.
DEFAULT_CANDIDATES: tuple[dict[str, object], ...] = (
    {"regularizer": "l1", "lam": 1.0, "slack_penalty": 0.0, "margin_cap": math.inf},
    {
        "regularizer": "l1",
        "lam": 1.0,
        "slack_penalty": 0.0,
        "margin_cap": 0.1,
        "state_weights": SQRT_VISITS,
    },
    {"regularizer": "l1", "lam": 1.0, "slack_penalty": 0.0, "margin_cap": 0.1},
    {
        "regularizer": "l1",
        "lam": 1.0,
        "slack_penalty": 0.0,
        "margin_cap": math.inf,
        "state_weights": SQRT_VISITS,
    },
    dict(PAPER_SETTINGS),
)

SETTING_KEYS = (
    "regularizer",
    "lam",
    "eps",
    "theta_max",
    "slack_penalty",
    "margin_cap",
    "state_weights",
)
PLAN_MODELS = ("held_out", "train", "all")
RULES = ("one_se", "best")


def choose(scores: np.ndarray, fold_scores: np.ndarray, *, rule: str = "one_se") -> int:
    """Index of the chosen candidate from ``scores`` ``(C,)`` and ``fold_scores`` ``(C, F)``.

    ``"best"``: the first highest score. ``"one_se"``: the first candidate whose score is
    at least ``max(scores) - sd(fold_scores[best]) / sqrt(F)`` (sample standard deviation).
    """
    if rule not in RULES:
        raise ValidationError(f"rule must be one of {RULES}; got {rule!r}")
    best = int(np.argmax(scores))
    if rule == "best":
        return best
    folds = fold_scores.shape[1]
    se = float(np.std(fold_scores[best], ddof=1)) / np.sqrt(folds) if folds > 1 else 0.0
    return int(np.flatnonzero(scores >= scores[best] - se)[0])


def visit_weights(weighting: object, counts: np.ndarray) -> np.ndarray | None:
    """The ``state_weights`` array of a candidate's ``weighting`` from visit ``counts`` (N,)."""
    if weighting is None:
        return None
    if weighting == VISITS:
        return counts.astype(np.float64)
    if weighting == SQRT_VISITS:
        return np.sqrt(counts.astype(np.float64))
    raise ValidationError(f"state_weights must be one of {WEIGHTINGS}; got {weighting!r}")


@dataclass(frozen=True)
class SettingsSelection:
    """The outcome of :func:`select_settings`.

    Attributes:
        settings: the chosen candidate: keyword options of :func:`mairl.irl.solve`
            without ``features``; ``state_weights`` is a weighting name (see
            :data:`WEIGHTINGS`), turned into an array by :meth:`solve_kwargs`.
        feature_set: the name of the chosen feature set (``"table"`` for none).
        features: the chosen ``(N, K)`` feature matrix, or ``None`` for the table form.
        scores: one dict per (candidate, feature set) in evaluation order: the settings,
            ``"features"`` (name), ``"score"`` (held-out accuracy, ties credited
            ``1 / k``), ``"fold_scores"``, ``"failures"`` (solver failures, scored 0) and
            ``"seconds"``.
        folds, held_out: the number of folds and of held-out expert tuples scored.
        seed, plan_on, rule: the options used.
        visit_counts: ``(G, N)`` expert tuples per state over all the data, per group
            (``G = 1`` without groups).
    """

    settings: dict[str, object]
    feature_set: str
    features: np.ndarray | None
    scores: list[dict[str, object]]
    folds: int
    held_out: int
    seed: int | None
    plan_on: str
    rule: str
    visit_counts: np.ndarray

    def solve_kwargs(self, group: int = 0) -> dict[str, object]:
        """Keyword options of :func:`mairl.irl.solve` for all the data of ``group`` (the
        index among the sorted distinct group labels): ``settings`` with the weighting
        turned into that group's visit weights, plus ``features``."""
        out = {**self.settings, "features": self.features}
        out["state_weights"] = visit_weights(out.get("state_weights"), self.visit_counts[group])
        return out


def _feature_sets(features: object) -> list[tuple[str, object]]:
    if features is None:
        return [("table", None)]
    if isinstance(features, Mapping):
        if not features:
            raise ValidationError("features must not be an empty mapping")
        return [(str(name), phi) for name, phi in features.items()]
    return [("features", features)]


def _candidates(candidates: Sequence[Mapping[str, object]] | None) -> list[dict[str, object]]:
    chosen = DEFAULT_CANDIDATES if candidates is None else candidates
    out = []
    for i, cand in enumerate(chosen):
        if not isinstance(cand, Mapping):
            raise TypeError(f"candidates[{i}] must be a mapping of solve options; got {cand!r}")
        unknown = set(cand) - set(SETTING_KEYS)
        if unknown:
            raise ValidationError(
                f"candidates[{i}] has unknown keys {sorted(unknown)}; allowed: {SETTING_KEYS}"
            )
        if cand.get("state_weights") not in WEIGHTINGS:
            raise ValidationError(
                f"candidates[{i}]: state_weights must be one of {WEIGHTINGS}; "
                f"got {cand['state_weights']!r}"
            )
        out.append(dict(cand))
    if not out:
        raise ValidationError("candidates must not be empty")
    return out


def time_blocks(n: int, folds: int, offset: float) -> np.ndarray:
    """``(n,)`` fold index of each of ``n`` time-ordered items: ``folds`` contiguous blocks
    of sizes differing by at most one, cyclically shifted to start at item
    ``floor(offset * n / folds)`` (``offset`` in ``[0, 1)``)."""
    shift = int(offset * n / folds)
    position = (np.arange(n, dtype=np.int64) - shift) % max(n, 1)
    return position * folds // max(n, 1)


def _fold_labels(expert: np.ndarray, groups: np.ndarray, folds: int, offset: float) -> np.ndarray:
    """Fold of every tuple: blocks of time within each group, separately for its expert
    and its other tuples, so every fold holds out a share of both."""
    labels = np.empty(expert.size, dtype=np.int64)
    for g in np.unique(groups):
        for flag in (True, False):
            idx = np.flatnonzero((groups == g) & (expert == flag))
            labels[idx] = time_blocks(idx.size, folds, offset)
    return labels


def _check_inputs(
    states: object,
    actions: object,
    next_states: object,
    expert: object,
    groups: object,
    *,
    n_states: int,
    n_actions: int,
    folds: object,
    plan_on: object,
    rule: object = "one_se",
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    s, a, s2 = validate_tuples(states, actions, next_states, n_states=n_states, n_actions=n_actions)
    flags = np.ones(s.size, dtype=bool) if expert is None else np.asarray(expert)
    if flags.shape != s.shape or flags.dtype != bool:
        raise ValidationError(
            f"expert must be a bool array of shape {s.shape}; got shape {flags.shape}, "
            f"dtype {flags.dtype}"
        )
    grp = np.zeros(s.size, dtype=np.int64) if groups is None else np.asarray(groups)
    if grp.shape != s.shape or not np.issubdtype(grp.dtype, np.integer):
        raise ValidationError(
            f"groups must be an int array of shape {s.shape}; got shape {grp.shape}, "
            f"dtype {grp.dtype}"
        )
    if isinstance(folds, bool) or not isinstance(folds, (int, np.integer)) or folds < 2:
        raise ValidationError(f"folds must be an integer >= 2; got {folds!r}")
    if plan_on not in PLAN_MODELS:
        raise ValidationError(f"plan_on must be one of {PLAN_MODELS}; got {plan_on!r}")
    if rule not in RULES:
        raise ValidationError(f"rule must be one of {RULES}; got {rule!r}")
    return s, a, s2, flags, grp


def select_settings(
    states: object,
    actions: object,
    next_states: object,
    expert: object = None,
    *,
    n_states: int,
    n_actions: int,
    features: object = None,
    candidates: Sequence[Mapping[str, object]] | None = None,
    folds: int = 5,
    seed: int | None = 0,
    groups: object = None,
    plan_on: str = "held_out",
    rule: str = "one_se",
    prior: float = 0.0,
    unseen: str = "pool",
    solver: str = "auto",
) -> SettingsSelection:
    """Choose the program's settings by cross-validation on held-out expert actions.

    Args:
        states, actions, next_states: ``(T,)`` observed tuples in time order.
        expert: ``(T,)`` bool, the tuples where the demonstrator chose the action (the
            others only inform the model); ``None``: all of them.
        n_states, n_actions: ``N`` and ``A``.
        features: ``None`` (table rewards only), an ``(N, K)`` matrix, or a mapping
            name -> matrix or ``None`` (e.g. ``{"table": None, "levels": phi}``); every
            candidate is tried with every feature set.
        candidates: options of :func:`mairl.irl.solve` to compare (keys among
            :data:`SETTING_KEYS`; ``state_weights`` a name from :data:`WEIGHTINGS`);
            default :data:`DEFAULT_CANDIDATES`, in order of preference (see ``rule``).
        folds: number of contiguous time blocks, ``>= 2``.
        seed: where the block boundaries start (a cyclic shift drawn from
            ``np.random.default_rng(seed)``; ``None``: no shift).
        groups: ``(T,)`` ints: tuples of different groups (e.g. agents) belong to separate
            MDPs of the same size; each is estimated and solved on its own and the
            held-out predictions are pooled. ``None``: one MDP.
        plan_on: the model the learned reward is planned under for scoring:
            ``"held_out"`` (the held-out block's tuples; default), ``"train"`` or ``"all"``.
        rule: ``"one_se"`` (default: the first candidate within one standard error of the
            best score) or ``"best"`` (the highest score); see :func:`choose`.
        prior, unseen: the model estimates' options (:func:`mairl.mdp.estimate_transitions`).
        solver: the backend of :func:`mairl.irl.solve`.

    Returns:
        :class:`SettingsSelection` with the chosen settings and the score table.

    Raises:
        ValidationError: bad tuples or options, or a fold without held-out expert tuples.
    """
    from mairl.irl.problem import build_problem
    from mairl.irl.solve import solve_prepared

    s, a, s2, flags, grp = _check_inputs(
        states, actions, next_states, expert, groups, n_states=n_states,
        n_actions=n_actions, folds=folds, plan_on=plan_on, rule=rule,
    )  # fmt: skip
    cands = _candidates(candidates)
    sets = _feature_sets(features)
    cells = [(cand, fs) for cand in cands for fs in sets]
    offset = 0.0 if seed is None else float(np.random.default_rng(seed).random())
    labels = _fold_labels(flags, grp, int(folds), offset)
    group_ids = np.unique(grp)

    def model_of(mask: np.ndarray) -> object:
        return estimate_transitions(
            s[mask], a[mask], s2[mask], n_states=n_states, n_actions=n_actions,
            prior=prior, unseen=unseen,
        ).P  # fmt: skip

    credit = np.zeros((len(cells), folds))
    failures = np.zeros(len(cells), dtype=np.int64)
    seconds = np.zeros(len(cells))
    counted = np.zeros(folds, dtype=np.int64)
    full_models = {g: model_of(grp == g) for g in group_ids} if plan_on == "all" else {}
    for fold in range(folds):
        held = (labels == fold) & flags
        counted[fold] = int(held.sum())
        if counted[fold] == 0:
            raise ValidationError(
                f"fold {fold} of {folds} holds out no expert tuple; use fewer folds"
            )
        for g in group_ids:
            train = (labels != fold) & (grp == g)
            test = held & (grp == g)
            if not test.any() or not (train & flags).any():
                continue  # nothing to score, or nothing to learn from (every cell scores 0)
            model = model_of(train)
            policy = expert_policy(
                s[train & flags], a[train & flags], n_states=n_states, n_actions=n_actions
            )
            visits = np.bincount(s[train & flags], minlength=n_states)
            planning = {"train": model, "all": full_models.get(g)}.get(plan_on)
            if planning is None:
                planning = model_of((labels == fold) & (grp == g))
            problem = build_problem(model, policy)
            for c, (cand, (_, phi)) in enumerate(cells):
                started = time.perf_counter()
                options = {
                    **cand,
                    "state_weights": visit_weights(cand.get("state_weights"), visits),
                }
                try:
                    theta = solve_prepared(
                        problem, model, **options, features=phi, solver=solver
                    ).theta
                except SolverError:
                    failures[c] += 1
                else:
                    optimal = optimal_action_sets(planning, theta)
                    hits = optimal[s[test], a[test]] / optimal[s[test]].sum(axis=1)
                    credit[c, fold] += float(hits.sum())
                seconds[c] += time.perf_counter() - started

    score = credit.sum(axis=1) / counted.sum()
    fold_scores = credit / counted
    table = [
        {
            **cand,
            "features": name,
            "score": float(score[c]),
            "fold_scores": fold_scores[c].tolist(),
            "failures": int(failures[c]),
            "seconds": float(seconds[c]),
        }
        for c, (cand, (name, _)) in enumerate(cells)
    ]
    best_cand, (best_name, best_phi) = cells[choose(score, fold_scores, rule=rule)]
    chosen_phi = None
    if best_phi is not None:
        dense = best_phi.toarray() if hasattr(best_phi, "toarray") else best_phi
        chosen_phi = np.asarray(dense, dtype=np.float64)
    counts = np.stack(
        [np.bincount(s[flags & (grp == g)], minlength=n_states) for g in group_ids]
    ).astype(np.float64)
    return SettingsSelection(
        settings=dict(best_cand),
        feature_set=best_name,
        features=chosen_phi,
        scores=table,
        folds=int(folds),
        held_out=int(counted.sum()),
        seed=seed,
        plan_on=str(plan_on),
        rule=str(rule),
        visit_counts=counts,
    )


def solve_from_tuples(
    states: object,
    actions: object,
    next_states: object,
    expert: object = None,
    *,
    n_states: int,
    n_actions: int,
    **options: object,
) -> tuple[IRLResult, SettingsSelection]:
    """The recommended way from tuples to a reward: :func:`select_settings` (``options`` are
    its keyword options), then :func:`mairl.irl.solve` with the chosen settings on the model
    of every tuple and the expert policy of every expert tuple (one MDP: no ``groups``).

    Returns ``(result, selection)``.
    """
    from mairl.irl.solve import solve

    if "groups" in options:
        raise ValidationError("solve_from_tuples solves one MDP; call select_settings per group")
    selection = select_settings(
        states, actions, next_states, expert, n_states=n_states, n_actions=n_actions, **options
    )
    s, a, s2, flags, _ = _check_inputs(
        states, actions, next_states, expert, None, n_states=n_states, n_actions=n_actions,
        folds=selection.folds, plan_on=selection.plan_on,
    )  # fmt: skip
    model = estimate_transitions(
        s, a, s2, n_states=n_states, n_actions=n_actions,
        prior=float(options.get("prior", 0.0)), unseen=str(options.get("unseen", "pool")),
    )  # fmt: skip
    policy = expert_policy(s[flags], a[flags], n_states=n_states, n_actions=n_actions)
    solver = str(options.get("solver", "auto"))
    result = solve(model.P, policy, **selection.solve_kwargs(), solver=solver)
    return result, selection
