"""Measures of IRL quality (docs/theory.md, section 4).

* :func:`policy_match`: fraction of states where two policies agree.
* :func:`gain_gap`: the average-reward analogue of expected value difference,
  ``rho*_true - rho_true(pi_hat)``; :func:`reward_gain_gap` first makes ``pi_hat`` greedy-optimal
  for a learned reward.
* :func:`reward_correlation` and :func:`reward_distance`: agreement of two reward vectors
  up to a constant offset (and a positive scale), since IRL recovers ``theta = r - rho``.
"""

from __future__ import annotations

import numpy as np

from mairl.errors import ValidationError


def _int_policy(name: str, policy: object) -> np.ndarray:
    arr = np.asarray(policy)
    if arr.ndim != 1:
        raise ValidationError(f"{name} must have shape (N,); got shape {arr.shape}")
    if arr.size and not np.issubdtype(arr.dtype, np.integer):
        bad = ~np.isfinite(arr.astype(np.float64)) | (arr != np.round(arr))
        if np.any(bad):
            s = int(np.flatnonzero(bad)[0])
            raise ValidationError(f"{name}[{s}] = {arr[s]} is not an integer action")
    out = arr.astype(np.int64)
    if np.any(out < -1):
        s = int(np.flatnonzero(out < -1)[0])
        raise ValidationError(f"{name}[{s}] = {out[s]} is negative (only -1 means unknown)")
    return out


def _mask(mask: object, n: int) -> np.ndarray:
    if mask is None:
        return np.ones(n, dtype=bool)
    arr = np.asarray(mask)
    if arr.shape != (n,) or arr.dtype != np.bool_:
        raise ValidationError(
            f"mask must be a boolean array of shape ({n},); got {arr.dtype} shape {arr.shape}"
        )
    return arr


def policy_match(policy: object, reference: object, *, mask: object = None) -> float:
    """Fraction of states where ``policy`` and ``reference`` choose the same action.

    Args:
        policy, reference: ``(N,)`` integer actions; ``-1`` (unknown) entries are ignored.
        mask: optional ``(N,)`` boolean array restricting the comparison (e.g. visited states).

    Returns:
        matches / compared states, or NaN when no state is compared.
    """
    a = _int_policy("policy", policy)
    b = _int_policy("reference", reference)
    if a.shape != b.shape:
        raise ValidationError(f"policy has shape {a.shape} but reference has shape {b.shape}")
    keep = _mask(mask, a.size) & (a >= 0) & (b >= 0)
    if not keep.any():
        return float("nan")
    return float(np.mean(a[keep] == b[keep]))


def gain_gap(P: object, true_reward: object, policy: object, *, start: int | None = None) -> float:
    """``rho*_true - rho_true(policy)``: average reward lost by following ``policy``.

    ``rho*`` comes from relative value iteration; its greedy policy is then evaluated
    exactly (Poisson equation), so a policy that is optimal gets a gap of 0 up to
    linear-solve round-off. ``policy`` must be complete (no ``-1``).

    Args:
        P: transitions ``(A, N, N)`` or a sequence of sparse matrices.
        true_reward: ``(N,)`` or ``(N, A)``.
        policy: ``(N,)`` actions.
        start: the start state whose gain counts when ``policy`` is multichain; ``None``
            requires a state-independent gain.
    """
    from mairl.mdp import evaluate_policy, relative_value_iteration, shape_of, validate_transitions

    canon = validate_transitions(P)
    n = shape_of(canon)[1]
    if start is not None and not (isinstance(start, (int, np.integer)) and 0 <= start < n):
        raise ValidationError(f"start must be a state in 0..{n - 1}; got {start!r}")
    best = relative_value_iteration(canon, true_reward)
    best_eval = evaluate_policy(canon, best.policy, true_reward)
    own = evaluate_policy(canon, policy, true_reward)
    if start is None:
        return float(best_eval.gain - own.gain)
    return float(best_eval.gain_vector[start] - own.gain_vector[start])


def reward_gain_gap(
    P: object, true_reward: object, learned_reward: object, *, start: int | None = None
) -> float:
    """:func:`gain_gap` of the policy that is greedy-optimal (by RVI) for ``learned_reward``."""
    from mairl.mdp import relative_value_iteration

    pi_hat = relative_value_iteration(P, learned_reward).policy
    return gain_gap(P, true_reward, pi_hat, start=start)


def _centred_pair(a: object, b: object, mask: object) -> tuple[np.ndarray, np.ndarray]:
    x = np.asarray(a, dtype=np.float64)
    y = np.asarray(b, dtype=np.float64)
    if x.ndim != 1 or x.shape != y.shape:
        raise ValidationError(
            f"rewards must be two (N,) arrays; got shapes {x.shape} and {y.shape}"
        )
    if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
        raise ValidationError("rewards must be finite")
    keep = _mask(mask, x.size)
    if keep.sum() < 2:
        raise ValidationError(f"need at least 2 states to compare rewards; got {int(keep.sum())}")
    x, y = x[keep], y[keep]
    return x - x.mean(), y - y.mean()


def reward_correlation(a: object, b: object, *, mask: object = None) -> float:
    """Pearson correlation of two ``(N,)`` rewards (offset- and scale-invariant).

    NaN when either reward is constant on the compared states (no direction to compare).
    """
    x, y = _centred_pair(a, b, mask)
    nx, ny = np.linalg.norm(x), np.linalg.norm(y)
    if nx == 0 or ny == 0:
        return float("nan")
    return float(np.clip((x @ y) / (nx * ny), -1.0, 1.0))


def reward_distance(a: object, b: object, *, mask: object = None) -> float:
    """Euclidean distance of the centred, unit-norm rewards, in ``[0, 2]``.

    ``0`` means equal up to a constant offset and a positive scale; equals
    ``sqrt(2 - 2 * reward_correlation(a, b))``. NaN when either reward is constant.
    """
    x, y = _centred_pair(a, b, mask)
    nx, ny = np.linalg.norm(x), np.linalg.norm(y)
    if nx == 0 or ny == 0:
        return float("nan")
    return float(np.linalg.norm(x / nx - y / ny))
