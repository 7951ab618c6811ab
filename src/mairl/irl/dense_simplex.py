"""A dense bounded dual simplex for small linear programs, and a check of its answer.

The program is ``min c.x`` over ``x`` (structural columns) and ``r = A x`` (one slack per
row) with ``lo <= (x, r) <= hi`` (bounds may be infinite). The method keeps the whole
tableau ``z_B = T z_N`` (basic variables in terms of the nonbasic ones) as a dense
``(m, k)`` array, so one iteration is one rank-one update of ``T`` and a few passes over a
row or a column: for the small programs of :mod:`mairl.irl.small` (a few hundred rows,
every row dense) that is several times cheaper than a sparse LU code's iteration.

Pricing: the leaving row maximises ``infeasibility^2 / (1 + ||T_r||^2)`` (a steepest
edge rule whose weights are exact, recomputed during each update), the entering column
comes from a two-pass (Harris) ratio test with bound flipping of boxed columns kept
out for simplicity. The caller starts from a dual feasible basis and checks the result
with :func:`certificate_gap`; the solver never claims optimality on its own say-so.
"""

from __future__ import annotations

import numpy as np
from numba import njit

OPTIMAL = 0
INFEASIBLE = 1
ITERATION_LIMIT = 2


@njit(cache=True)
def _row_weights(T: np.ndarray, w: np.ndarray) -> None:
    m, k = T.shape
    for i in range(m):
        s = 1.0
        for j in range(k):
            s += T[i, j] * T[i, j]
        w[i] = s


@njit(cache=True)
def _leaving_row(
    xB: np.ndarray, basic: np.ndarray, lo: np.ndarray, hi: np.ndarray, w: np.ndarray, ptol: float
) -> int:
    best = 0.0
    r = -1
    for i in range(xB.size):
        b = basic[i]
        x = xB[i]
        if x < lo[b] - ptol:
            gap = lo[b] - x
        elif x > hi[b] + ptol:
            gap = x - hi[b]
        else:
            continue
        score = gap * gap / w[i]
        if score > best:
            best = score
            r = i
    return r


@njit(cache=True)
def _entering_column(
    T: np.ndarray,
    r: int,
    sign: float,
    d: np.ndarray,
    nonbasic: np.ndarray,
    at_upper: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    dtol: float,
    pivtol: float,
) -> int:
    """Harris' two passes: the largest step any column allows with ``dtol`` slack, then
    among the columns within it the one with the largest pivot (numerically safest)."""
    k = d.size
    limit = np.inf
    for j in range(k):
        v = nonbasic[j]
        if lo[v] == hi[v]:
            continue
        a = T[r, j] * sign
        dd = d[j]
        if at_upper[j]:
            a = -a
            dd = -dd
        if a > pivtol:
            ratio = (max(dd, 0.0) + dtol) / a
            if ratio < limit:
                limit = ratio
    if limit == np.inf:
        return -1
    q = -1
    amax = 0.0
    for j in range(k):
        v = nonbasic[j]
        if lo[v] == hi[v]:
            continue
        a = T[r, j] * sign
        dd = d[j]
        if at_upper[j]:
            a = -a
            dd = -dd
        if a > pivtol and max(dd, 0.0) <= limit * a and a > amax:
            amax = a
            q = j
    return q


@njit(cache=True, fastmath={"reassoc", "contract"})
def _pivot(T: np.ndarray, w: np.ndarray, r: int, q: int) -> None:
    """Exchange basic row ``r`` with nonbasic column ``q`` in the tableau (and its weights).

    Row ``i`` gains ``T[i, q]`` times the new row ``r``; the entry ``row[q] = 1/p - 1``
    makes the same branch-free loop leave ``T[i, q] / p`` in column ``q``.
    """
    m, k = T.shape
    prq = T[r, q]
    row = T[r, :] / (-prq)
    row[q] = 1.0 / prq - 1.0
    for i in range(m):
        f = T[i, q]
        if i == r or f == 0.0:
            continue
        s = 1.0
        for j in range(k):
            val = T[i, j] + f * row[j]
            T[i, j] = val
            s += val * val
        w[i] = s
    row[q] = 1.0 / prq
    s = 1.0
    for j in range(k):
        T[r, j] = row[j]
        s += row[j] * row[j]
    w[r] = s


@njit(cache=True)
def _basic_values(T: np.ndarray, xN: np.ndarray, xB: np.ndarray) -> None:
    m, k = T.shape
    for i in range(m):
        s = 0.0
        for j in range(k):
            s += T[i, j] * xN[j]
        xB[i] = s


@njit(cache=True)
def dual_simplex(
    T: np.ndarray,
    d: np.ndarray,
    basic: np.ndarray,
    nonbasic: np.ndarray,
    at_upper: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    max_iter: int,
    ptol: float,
    dtol: float,
    pivtol: float,
) -> tuple[int, int]:
    """Run the dual simplex in place from a dual feasible basis; ``(status, iterations)``.

    ``T`` ``(m, k)``: ``z_B = T z_N``; ``d`` ``(k,)``: reduced costs of the nonbasic
    variables; ``basic`` ``(m,)`` / ``nonbasic`` ``(k,)``: variable ids (indices into
    ``lo``/``hi``); ``at_upper`` ``(k,)``: nonbasic at its upper bound (else its lower).
    """
    m, k = T.shape
    xN = np.empty(k)
    xB = np.empty(m)
    w = np.empty(m)
    _row_weights(T, w)
    for j in range(k):
        v = nonbasic[j]
        xN[j] = hi[v] if at_upper[j] else lo[v]
    _basic_values(T, xN, xB)
    it = 0
    fresh = True  # xB recomputed from scratch since the last pivot
    while True:
        r = _leaving_row(xB, basic, lo, hi, w, ptol)
        if r < 0:
            if fresh:
                return OPTIMAL, it
            _basic_values(T, xN, xB)  # drop the updates' rounding before stopping
            fresh = True
            continue
        if it >= max_iter:
            return ITERATION_LIMIT, it
        b = basic[r]
        if xB[r] < lo[b]:
            sign, target = 1.0, lo[b]
        else:
            sign, target = -1.0, hi[b]
        q = _entering_column(T, r, sign, d, nonbasic, at_upper, lo, hi, dtol, pivtol)
        if q < 0:
            return INFEASIBLE, it
        prq = T[r, q]
        step = (target - xB[r]) / prq  # the entering variable's change
        for i in range(m):
            xB[i] += T[i, q] * step
        entering_value = xN[q] + step
        ratio = d[q] / prq
        for j in range(k):
            d[j] -= ratio * T[r, j]
        d[q] = ratio
        _pivot(T, w, r, q)
        v = nonbasic[q]
        nonbasic[q] = b
        basic[r] = v
        at_upper[q] = sign < 0
        xN[q] = target
        xB[r] = entering_value
        it += 1
        fresh = False


def certificate_gap(
    A: np.ndarray,
    cost: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    *,
    dtol: float = 1e-9,
) -> tuple[float, float]:
    """``(primal violation, duality gap)`` of ``x`` with row duals ``y`` for the program
    ``min cost.x``, ``lo <= (x, A x) <= hi`` (bounds of the columns, then of the rows).

    The reduced costs are ``cost + A' y`` for the columns and ``-y`` for the rows; the
    dual bound is ``sum_j min over [lo_j, hi_j] of d_j * z_j`` (``-inf`` if a reduced cost
    beyond ``dtol`` points at an infinite bound). Both numbers near 0 prove ``x`` optimal
    whatever produced it.
    """
    n = x.size
    z = np.concatenate([x, A @ x])
    below = np.maximum(lo - z, 0.0)
    above = np.maximum(z - hi, 0.0)
    violation = float(max(below.max(initial=0.0), above.max(initial=0.0)))
    red = np.concatenate([cost + A.T @ y, -y])
    red[np.abs(red) <= dtol] = 0.0
    pos, neg = red > 0, red < 0
    if np.any(pos & ~np.isfinite(lo)) or np.any(neg & ~np.isfinite(hi)):
        return violation, np.inf
    bound = float(red[pos] @ lo[pos] + red[neg] @ hi[neg])
    return violation, float(cost @ x[:n]) - bound
