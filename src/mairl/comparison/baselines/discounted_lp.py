"""Ng & Russell's (2000) linear-programming IRL for a discounted MDP.

Their finite-state program, for a discount ``gamma`` and state reward ``R``:

    maximise    sum_s min_{a != pi(s)} (P_pi(s) - P_a(s)) (I - gamma P_pi)^-1 R  -  lam |R|_1
    subject to  (P_pi(s) - P_a(s)) (I - gamma P_pi)^-1 R >= 0,   |R_j| <= r_max.

It is the average-reward program of :mod:`mairl.irl` (eq. 18, docs/theory.md) with
``G = I - gamma P_pi``, i.e. ``eps = 1 - gamma``: the same sparse program with
value variables ``v`` and the equality ``(I - gamma P_pi) v = R`` (no inverse is
formed), solved by HiGHS. What differs is the meaning and the size of the
constant: ``gamma`` is a real discount (0.9 in Ng & Russell), whereas the
average-reward program's ``eps`` is a small conditioning term (0.01).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from mairl.errors import ValidationError


@dataclass(frozen=True)
class DiscountedLPResult:
    """``reward`` ``(N,)``, the LP's ``objective`` (eq. above), solver ``status``
    and ``solve_time`` in seconds."""

    reward: np.ndarray
    objective: float
    status: str
    solve_time: float


def discounted_lp_irl(
    P: object,
    policy: object,
    *,
    gamma: float = 0.9,
    lam: float = 1.0,
    r_max: float = 1.0,
) -> DiscountedLPResult:
    """Solve Ng & Russell's LP for ``P`` (``(A, N, N)`` or CSR list) and
    ``policy`` ``(N,)`` (``-1``: unknown, no constraint for that state)."""
    from mairl.irl import solve

    if not 0.0 < float(gamma) < 1.0:
        raise ValidationError(f"gamma must be in (0, 1); got {gamma}")
    res = solve(P, policy, regularizer="l1", lam=lam, eps=1.0 - float(gamma), theta_max=r_max)
    return DiscountedLPResult(
        np.asarray(res.theta), float(res.objective), str(res.status), float(res.solve_time)
    )
