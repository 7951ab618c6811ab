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
    gap: float,
    d: np.ndarray,
    nonbasic: np.ndarray,
    at_upper: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    dtol: float,
    pivtol: float,
    flips: np.ndarray,
) -> tuple[int, int]:
    """The entering column for leaving row ``r`` and the boxed columns to flip first.

    Bound flipping: the columns are passed in the order their reduced costs reach zero;
    a boxed column whose full flip leaves row ``r`` still infeasible (``gap`` left) is
    moved to its other bound instead of entering. Among the columns whose ratio is within
    ``dtol`` of the entering one, the largest pivot is taken (Harris). Returns ``(q,
    n_flips)`` with the flipped columns in ``flips[:n_flips]``; ``q = -1``: none can enter.
    """
    k = d.size
    cand = np.empty(k, dtype=np.int64)
    ratio = np.empty(k)
    alpha = np.empty(k)
    n = 0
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
            cand[n] = j
            alpha[n] = a
            ratio[n] = max(dd, 0.0) / a
            n += 1
    if n == 0:
        return -1, 0
    # Walk the breakpoints in increasing ratio (selection, not a sort: few are passed).
    n_flips = 0
    slope = gap
    remaining = n
    while True:
        c = -1
        for idx in range(n):
            if alpha[idx] > 0.0 and (c < 0 or ratio[idx] < ratio[c]):
                c = idx
        width = hi[nonbasic[cand[c]]] - lo[nonbasic[cand[c]]]
        drop = alpha[c] * width
        if remaining == 1 or not (np.isfinite(width) and slope - drop > 0.0):
            break  # the last column enters even if it then lies beyond its other bound
        remaining -= 1
        slope -= drop
        flips[n_flips] = cand[c]
        n_flips += 1
        alpha[c] = -1.0  # passed
    # Harris: the largest pivot among the columns (not flipped) whose ratio is within the
    # smallest step that some column allows with dtol of slack.
    best = c
    bound = np.inf
    for idx in range(n):
        if alpha[idx] > 0.0:
            bound = min(bound, ratio[idx] + dtol / alpha[idx])
    for idx in range(n):
        if alpha[idx] > alpha[best] and ratio[idx] <= bound:
            best = idx
    return cand[best], n_flips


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
    flips = np.empty(k, dtype=np.int64)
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
        gap = lo[b] - xB[r] if sign > 0 else xB[r] - hi[b]
        q, n_flips = _entering_column(
            T, r, sign, gap, d, nonbasic, at_upper, lo, hi, dtol, pivtol, flips
        )
        if q < 0:
            return INFEASIBLE, it
        for f in range(n_flips):
            j = flips[f]
            v = nonbasic[j]
            new = lo[v] if at_upper[j] else hi[v]
            change = new - xN[j]
            for i in range(m):
                xB[i] += T[i, j] * change
            xN[j] = new
            at_upper[j] = not at_upper[j]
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
