"""Safe policy improvement over a demonstrated policy (SPIBB).

A model estimated from a demonstrator's tuples is good where the demonstrator went and
poor elsewhere: an action it rarely tried in a state has a row estimated from a handful of
samples, and a planner that trusts such rows may leave the demonstrator's action for one
that only looks better (on SUMO's grid2x2 this gridlocks the learner on some seeds; see
docs/theory.md, "Safe improvement over the demonstrations").

Safe policy improvement with baseline bootstrapping (SPIBB; Laroche, Trichelair and
Tachet des Combes, ICML 2019) plans only over what the data supports: in each state the
new policy may take an action other than the baseline's only where that (state, action)
pair was seen at least ``N_min`` times; elsewhere it keeps the baseline's action. With a
deterministic baseline this is a restriction of the action sets, so the best such policy
is the optimal policy of the restricted MDP (:func:`mairl.mdp.planning.plan_policy` with
``allowed``). States where the baseline is unknown keep every action here (there is nothing
to fall back to); :func:`nearest_baseline` fills them in on a factored state.

SPIBB's counts say where the model's rows are estimated from enough samples; they do not say
whether an action that looks better is better by more than its rows' error. So an allowed
action other than the baseline's must also beat it in a one-sided test
(:func:`significant_improvements`); on cologne8 (5 seeds) the greedy learner's delay was
201 s without the test and 83 s with it.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mairl.errors import ValidationError

# the one-sided 95% quantile of the standard normal: an improvement must clear it
Z_95 = 1.6448536269514722


def bootstrapped_actions(visits: object, baseline: object, *, min_count: int) -> np.ndarray:
    """``(N, A)`` bool: the actions a SPIBB policy may take.

    ``visits`` ``(N, A)``: tuples seen per (state, action); ``baseline`` ``(N,)``: the
    demonstrated action per state (``-1``: unknown). In a state with a baseline action,
    that action and every action seen at least ``min_count`` times are allowed; in a
    state without one, every action is. ``min_count`` 1 allows every action tried there at
    all; 0 allows every action (plain planning).
    """
    n = np.asarray(visits)
    if n.ndim != 2 or not np.issubdtype(n.dtype, np.number) or (n.size and n.min() < 0):
        raise ValidationError(
            f"visits must be an (N, A) array of counts >= 0; got dtype {n.dtype}, shape {n.shape}"
        )
    b = np.asarray(baseline)
    if b.shape != (n.shape[0],) or (b.size and not np.issubdtype(b.dtype, np.integer)):
        raise ValidationError(
            f"baseline must be ({n.shape[0]},) integer actions (-1: unknown); got dtype "
            f"{b.dtype}, shape {b.shape}"
        )
    if b.size and (b.min() < -1 or b.max() >= n.shape[1]):
        raise ValidationError(f"baseline actions must be -1 or in 0..{n.shape[1] - 1}")
    if isinstance(min_count, bool) or not isinstance(min_count, (int, np.integer)) or min_count < 0:
        raise ValidationError(f"min_count must be an integer >= 0; got {min_count!r}")
    allowed = n >= min_count
    known = np.flatnonzero(b >= 0)
    allowed[known, b[known]] = True
    allowed[b < 0] = True
    return allowed


def nearest_baseline(
    baseline: object, state_visits: object, sizes: tuple[int, ...] | list[int]
) -> np.ndarray:
    """``(N,)`` the baseline's action extended to the states it was never seen in.

    SPIBB keeps the baseline's action wherever the data is too thin to change it, so it needs
    that action everywhere; a demonstrated (estimated) baseline knows it only where the
    demonstrations went. In a factored state space (``sizes``: the values of each factor, in
    the mixed-radix code of :mod:`mairl.mdp.factored`) an unseen state takes the action of the
    nearest demonstrated state: fewest factor values apart (the L1 distance of the value
    vectors; for traffic, phase levels), ties to the most visited such state
    (``state_visits`` ``(N,)``), then the lowest state index. Without any demonstrated
    state the baseline stays unknown.
    """
    from mairl.mdp.factored import decode_factors

    b = np.asarray(baseline, dtype=np.int64)
    weight = np.asarray(state_visits, dtype=np.float64)
    n = b.shape[0]
    if weight.shape != (n,):
        raise ValidationError(f"state_visits must have shape ({n},); got {weight.shape}")
    if int(np.prod(sizes)) != n:
        raise ValidationError(
            f"factor sizes {tuple(sizes)} describe {int(np.prod(sizes))} states, not {n}"
        )
    known, unknown = np.flatnonzero(b >= 0), np.flatnonzero(b < 0)
    out = b.copy()
    if known.size == 0 or unknown.size == 0:
        return out
    values = decode_factors(np.arange(n), sizes).astype(np.int16)
    # most visited first, then lowest index: argmin over distance picks the first of a tie
    order = known[np.lexsort((known, -weight[known]))]
    for start in range(0, unknown.size, 512):  # bounded memory at 3^8 states
        rows = unknown[start : start + 512]
        dist = np.abs(values[rows, None, :] - values[None, order, :]).sum(axis=2)
        out[rows] = b[order[np.argmin(dist, axis=1)]]
    return out


def significant_improvements(
    P: Any,
    values: object,
    baseline: object,
    visits: object,
    allowed: object,
    *,
    z: float = Z_95,
    family_wise: bool = False,
) -> np.ndarray:
    """``allowed`` ``(N, A)`` narrowed to the actions the data shows better than the baseline's.

    In state ``s`` an allowed action ``a`` other than the baseline's ``b`` stays allowed only
    if its one-step advantage under the estimated model, ``gap = (P[a, s] - P[b, s]) . v``
    (a state reward cancels), exceeds ``z`` standard errors of that estimate,
    ``se = sqrt(Var_{P[a, s]}(v) / n(s, a) + Var_{P[b, s]}(v) / n(s, b))``: a one-sided test
    that the empirical rows are not better by chance (``z`` 1.645: 95%). ``values``
    ``(N,)`` are the values the gap is measured in (e.g. those of the restricted optimal
    policy); ``P`` dense ``(A, N, N)`` or ``A`` sparse matrices; ``visits`` ``(N, A)``;
    ``baseline`` ``(N,)`` (``-1``: unknown, the state keeps its actions).

    ``family_wise``: the ``m`` tests (allowed alternatives in states with a baseline) are one
    family; each must clear the Bonferroni level, ``z`` raised to the normal quantile of
    ``1 - alpha / m`` where ``alpha`` is ``z``'s one-sided level, so that the chance of keeping
    any alternative that is not better stays below ``alpha`` (without it, with 40 tests at
    95% about two pass by chance).
    """
    v = np.asarray(values, dtype=np.float64)
    n = np.asarray(visits, dtype=np.float64)
    b = np.asarray(baseline, dtype=np.int64)
    ok = np.asarray(allowed, dtype=bool).copy()
    mats = [P[a] for a in range(len(P))]
    mean = np.stack([np.asarray(m @ v).ravel() for m in mats], axis=1)  # (N, A)
    second = np.stack([np.asarray(m @ (v * v)).ravel() for m in mats], axis=1)
    var = np.maximum(second - mean**2, 0.0)
    rows = np.flatnonzero(b >= 0)
    bb = b[rows]
    if family_wise:
        alternatives = ok[rows].copy()
        alternatives[np.arange(rows.size), bb] = False
        m = int(alternatives.sum())
        if m > 1:
            from scipy.stats import norm

            z = float(norm.isf(norm.sf(z) / m))
    gap = mean[rows] - mean[rows, bb][:, None]
    with np.errstate(divide="ignore", invalid="ignore"):
        se = np.sqrt(var[rows] / n[rows] + (var[rows, bb] / n[rows, bb])[:, None])
    better = gap > z * np.where(np.isnan(se), np.inf, se)  # 0 / 0: no evidence either way
    better[np.arange(rows.size), bb] = True
    ok[rows] &= better
    return ok
