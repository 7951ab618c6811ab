"""A dense bounded dual simplex for small linear programs, and a check of its answer.

The program is ``min c.x`` over ``x`` (structural columns) and ``r = A x`` (one slack per
row) with ``lo <= (x, r) <= hi`` (bounds may be infinite). The method keeps the whole
tableau ``z_B = T z_N`` (basic variables in terms of the nonbasic ones) as dense arrays,
so one iteration is one rank-one update of ``T`` and a few passes over a row or a
column: for the small programs of :mod:`mairl.irl.small` (a few hundred rows, every row
dense in the reward columns) that is several times cheaper than a sparse LU code's
iteration, and there is no factorisation to refresh.

Pricing: the leaving row maximises ``infeasibility^2 / (1 + ||T_r||^2)`` (a steepest
edge rule whose weights are kept exact during the updates); the entering column comes
from a ratio test that flips boxed columns whose whole range leaves the row infeasible
(bound flipping) and takes the largest pivot among near-ties (Harris). Columns that are
exact opposites (``w = p - q``) share one tableau column. The caller starts from a dual
feasible basis and checks the result with :func:`certificate_gap`; the solver never
claims optimality on its own say-so.
"""

from __future__ import annotations

import numpy as np
from numba import njit

OPTIMAL = 0
INFEASIBLE = 1
ITERATION_LIMIT = 2


@njit(cache=True)
def _row_weights(TD: np.ndarray, TS: np.ndarray, wD: np.ndarray, wS: np.ndarray) -> None:
    """``wD[i] = ||TD[i]||^2`` and ``wS[i] = ||TS[:, i]||^2``: the row weights' two parts."""
    m, nD = TD.shape
    for i in range(m):
        s = 0.0
        for j in range(nD):
            s += TD[i, j] * TD[i, j]
        wD[i] = s
        wS[i] = 0.0
    for c in range(TS.shape[0]):
        for i in range(m):
            wS[i] += TS[c, i] * TS[c, i]


@njit(cache=True)
def _add_column(TD: np.ndarray, TS: np.ndarray, j: int, x: np.ndarray, scale: float) -> None:
    """``x += scale * T[:, j]``."""
    nD = TD.shape[1]
    if j < nD:
        for i in range(x.size):
            x[i] += scale * TD[i, j]
    else:
        for i in range(x.size):
            x[i] += scale * TS[j - nD, i]


@njit(cache=True)
def _negate_column(TD: np.ndarray, TS: np.ndarray, j: int) -> None:
    nD = TD.shape[1]
    if j < nD:
        for i in range(TD.shape[0]):
            TD[i, j] = -TD[i, j]
    else:
        for i in range(TS.shape[1]):
            TS[j - nD, i] = -TS[j - nD, i]


@njit(cache=True)
def _leaving_row(
    xB: np.ndarray, lb: np.ndarray, ub: np.ndarray, wD: np.ndarray, wS: np.ndarray, ptol: float
) -> int:
    """The row of largest ``infeasibility^2 / (1 + ||T_i||^2)`` (``-1``: none beyond
    ``ptol``); ``lb``, ``ub``: the bounds of each row's basic variable."""
    best = 0.0
    r = -1
    for i in range(xB.size):
        gap = max(lb[i] - xB[i], xB[i] - ub[i])
        if gap > ptol:
            score = gap * gap / (1.0 + wD[i] + max(wS[i], 0.0))
            if score > best:
                best = score
                r = i
    return r


@njit(cache=True)
def _value(v: int, at_upper: np.ndarray, lo: np.ndarray, hi: np.ndarray) -> float:
    return hi[v] if at_upper[v] else lo[v]


@njit(cache=True, error_model="numpy")  # 0 / 0 ratios are written, then not kept
def _entering_column(
    row: np.ndarray,
    r: int,
    sign: float,
    gap: float,
    d: np.ndarray,
    basic: np.ndarray,
    slot: np.ndarray,
    paired: np.ndarray,
    partner: np.ndarray,
    cost: np.ndarray,
    at_upper: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    dtol: float,
    pivtol: float,
    flips: np.ndarray,
    code: np.ndarray,
    ratio: np.ndarray,
    alpha: np.ndarray,
) -> tuple[int, int, int]:
    """The entering variable for leaving row ``r`` and the boxed variables to flip first.

    Candidates: each slot's variable, the partner of a paired slot (column ``-T[:, s]``)
    and the partner of row ``r``'s basic variable (column ``e_r``), coded as ``2 s``,
    ``2 s + 1`` and ``-1``. Bound flipping: the candidates are passed in the order their
    reduced costs reach zero; a boxed one whose full flip leaves row ``r`` still
    infeasible (``gap`` left) moves to its other bound instead of entering. Among the
    candidates within the smallest step that allows ``dtol`` of slack the largest pivot
    is taken (Harris). Returns ``(code, n_flips, found)`` with the flipped candidates'
    codes in ``flips[:n_flips]``; ``code``, ``ratio``, ``alpha`` ``(2 k + 1,)`` are work space.
    """
    k = d.size
    n = 0
    for j in range(k):  # branch-free compaction: write, then keep if eligible
        t = row[j] * sign
        v = slot[j]
        flip = -1.0 if at_upper[v] else 1.0
        a = t * flip
        code[n], alpha[n], ratio[n] = 2 * j, a, max(d[j] * flip, 0.0) / a
        n += (a > pivtol) & (lo[v] != hi[v])
        if paired[j]:
            pv = partner[v]
            flip = 1.0 if at_upper[pv] else -1.0
            a = t * flip
            dp = cost[v] + cost[pv] - d[j]
            code[n], alpha[n], ratio[n] = 2 * j + 1, a, max(-dp * flip, 0.0) / a
            n += (a > pivtol) & (lo[pv] != hi[pv])
    b = basic[r]
    pb = partner[b]
    if pb >= 0 and lo[pb] != hi[pb]:  # the implicit unit column of b's partner
        dp = cost[b] + cost[pb]
        a, dd = (-sign, -dp) if at_upper[pb] else (sign, dp)
        if a > pivtol:
            code[n], alpha[n], ratio[n] = -1, a, max(dd, 0.0) / a
            n += 1
    if n == 0:
        return 0, 0, 0
    # Walk the breakpoints in increasing ratio (selection, not a sort: few are passed).
    n_flips = 0
    slope = gap
    remaining = n
    while True:
        c = -1
        for idx in range(n):
            if alpha[idx] > 0.0 and (c < 0 or ratio[idx] < ratio[c]):
                c = idx
        v = _candidate_var(code[c], basic, r, slot, partner)
        width = hi[v] - lo[v]
        drop = alpha[c] * width
        if remaining == 1 or not (np.isfinite(width) and slope - drop > 0.0):
            break  # the last candidate enters even if it then lies beyond its other bound
        remaining -= 1
        slope -= drop
        flips[n_flips] = code[c]
        n_flips += 1
        alpha[c] = -1.0  # passed
    best = c
    bound = np.inf
    for idx in range(n):
        if alpha[idx] > 0.0:
            bound = min(bound, ratio[idx] + dtol / alpha[idx])
    for idx in range(n):
        if alpha[idx] > alpha[best] and ratio[idx] <= bound:
            best = idx
    return code[best], n_flips, 1


@njit(cache=True)
def _candidate_var(
    code: int, basic: np.ndarray, r: int, slot: np.ndarray, partner: np.ndarray
) -> int:
    if code < 0:
        return partner[basic[r]]
    v = slot[code // 2]
    return partner[v] if code % 2 else v


@njit(cache=True, fastmath={"reassoc", "contract"})
def _pivot(
    TD: np.ndarray,
    TS: np.ndarray,
    wD: np.ndarray,
    wS: np.ndarray,
    r: int,
    q: int,
    xB: np.ndarray,
    step: float,
    row: np.ndarray,
    col: np.ndarray,
    rowD: np.ndarray,
    rowS: np.ndarray,
) -> None:
    """Exchange basic row ``r`` (``row``: a copy of it) with nonbasic column ``q``, keep
    the row weights and move the basic values by ``step`` times column ``q``.

    The tableau is two arrays: ``TD`` ``(m, nD)`` row-major for the reward (and slack)
    columns, dense in every row, and ``TS`` ``(nS, m)``, the margin slacks' columns stored
    as rows. A slack's column starts with a few entries (its state's rows) and only
    fills in when a pivot row has an entry there, so only the columns whose new-row
    entry is nonzero are touched (about a quarter of them on 81 x 4 programs). Row ``i``
    gains ``T[i, q]`` times the new row ``r``; the entry ``1/p - 1`` at ``q`` makes the
    same update leave ``T[i, q] / p`` in column ``q``.
    """
    m, nD = TD.shape
    nS = TS.shape[0]
    if q < nD:
        for i in range(m):
            col[i] = TD[i, q]
    else:
        for i in range(m):
            col[i] = TS[q - nD, i]
    prq = col[r]
    for i in range(m):
        xB[i] += col[i] * step
    for j in range(nD):
        rowD[j] = row[j] / (-prq)
    for c in range(nS):
        rowS[c] = row[nD + c] / (-prq)
    if q < nD:
        rowD[q] = 1.0 / prq - 1.0
    else:
        rowS[q - nD] = 1.0 / prq - 1.0
    for c in range(nS):
        g = rowS[c]
        if g != 0.0:
            for i in range(m):
                old = TS[c, i]
                new = old + col[i] * g
                TS[c, i] = new
                wS[i] += new * new - old * old
    for i in range(m):
        f = col[i]
        if i == r or f == 0.0:
            continue
        s = 0.0
        for j in range(nD):
            val = TD[i, j] + f * rowD[j]
            TD[i, j] = val
            s += val * val
        wD[i] = s
    if q < nD:
        rowD[q] = 1.0 / prq
    else:
        rowS[q - nD] = 1.0 / prq
    s = 0.0
    for j in range(nD):
        TD[r, j] = rowD[j]
        s += rowD[j] * rowD[j]
    wD[r] = s
    s = 0.0
    for c in range(nS):
        TS[c, r] = rowS[c]
        s += rowS[c] * rowS[c]
    wS[r] = s


@njit(cache=True)
def _basic_values(
    TD: np.ndarray,
    TS: np.ndarray,
    basic: np.ndarray,
    slot: np.ndarray,
    paired: np.ndarray,
    partner: np.ndarray,
    at_upper: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    xB: np.ndarray,
) -> None:
    """``xB = T xs`` plus each basic pair member's partner (``xs``: a paired slot holds
    the difference of its two variables)."""
    m, nD = TD.shape
    k = nD + TS.shape[0]
    xs = np.empty(k)
    for j in range(k):
        v = slot[j]
        xs[j] = _value(v, at_upper, lo, hi)
        if paired[j]:
            xs[j] -= _value(partner[v], at_upper, lo, hi)
    for i in range(m):
        s = 0.0
        for j in range(nD):
            s += TD[i, j] * xs[j]
        pb = partner[basic[i]]
        xB[i] = s + (_value(pb, at_upper, lo, hi) if pb >= 0 else 0.0)
    for c in range(TS.shape[0]):
        x = xs[nD + c]
        if x != 0.0:
            for i in range(m):
                xB[i] += TS[c, i] * x


@njit(cache=True)
def vertex(
    TD: np.ndarray,
    TS: np.ndarray,
    basic: np.ndarray,
    slot: np.ndarray,
    paired: np.ndarray,
    partner: np.ndarray,
    at_upper: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
) -> np.ndarray:
    """Every variable's value at the tableau's basis."""
    z = np.empty(lo.size)
    for v in range(lo.size):
        z[v] = _value(v, at_upper, lo, hi)
    xB = np.empty(basic.size)
    _basic_values(TD, TS, basic, slot, paired, partner, at_upper, lo, hi, xB)
    for i in range(basic.size):
        z[basic[i]] = xB[i]
    return z


@njit(cache=True)
def dual_simplex(
    TD: np.ndarray,
    TS: np.ndarray,
    d: np.ndarray,
    basic: np.ndarray,
    slot: np.ndarray,
    paired: np.ndarray,
    partner: np.ndarray,
    cost: np.ndarray,
    at_upper: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    max_iter: int,
    ptol: float,
    dtol: float,
    pivtol: float,
) -> tuple[int, int]:
    """Run the dual simplex in place from a dual feasible basis; ``(status, iterations)``.

    ``T = [TD | TS.T]`` ``(m, k)`` (see :func:`_pivot` for the split): ``z_B = T z_N``;
    ``basic`` ``(m,)``: the variable of each row;
    ``slot`` ``(k,)``: the variable of each column, ``d`` its reduced cost. Pairs
    (``partner[v] = u``, ``partner[u] = v``, ``-1`` for the rest) have opposite columns in
    the program (``w = p - q``), so one column serves both: a ``paired`` slot holds ``v``
    with ``u``'s column ``-T[:, s]``; while one of a pair is basic in row ``i``, the
    other's column is ``e_i`` (``z_i = ... + u``) and is not stored, which keeps the
    tableau ``k = (nonbasic variables) - (pairs)`` wide. ``at_upper`` ``(n,)``: each
    nonbasic variable at its upper bound (else its lower); ``cost`` ``(n,)`` the costs.
    """
    m, nD = TD.shape
    k = nD + TS.shape[0]
    xB = np.empty(m)
    wD = np.empty(m)
    wS = np.empty(m)
    col = np.empty(m)
    rowD = np.empty(nD)
    rowS = np.empty(TS.shape[0])
    flips = np.empty(2 * k + 1, dtype=np.int64)
    work_code = np.empty(2 * k + 1, dtype=np.int64)
    work_ratio = np.empty(2 * k + 1)
    work_alpha = np.empty(2 * k + 1)
    row = np.empty(k)  # the leaving row (the pivot overwrites it)
    _row_weights(TD, TS, wD, wS)
    _basic_values(TD, TS, basic, slot, paired, partner, at_upper, lo, hi, xB)
    lb = lo[basic]
    ub = hi[basic]
    it = 0
    fresh = True  # xB recomputed from scratch since the last pivot
    while True:
        r = _leaving_row(xB, lb, ub, wD, wS, ptol)
        if r < 0:
            if fresh:
                return OPTIMAL, it
            _basic_values(TD, TS, basic, slot, paired, partner, at_upper, lo, hi, xB)
            fresh = True
            continue
        if it >= max_iter:
            return ITERATION_LIMIT, it
        b = basic[r]
        if xB[r] < lo[b]:
            sign, target, gap = 1.0, lo[b], lo[b] - xB[r]
        else:
            sign, target, gap = -1.0, hi[b], xB[r] - hi[b]
        for j in range(nD):
            row[j] = TD[r, j]
        for c in range(k - nD):
            row[nD + c] = TS[c, r]
        q, n_flips, found = _entering_column(
            row, r, sign, gap, d, basic, slot, paired, partner, cost, at_upper, lo, hi,
            dtol, pivtol, flips, work_code, work_ratio, work_alpha,
        )  # fmt: skip
        if not found:
            return INFEASIBLE, it
        for f in range(n_flips):
            _flip(TD, TS, xB, r, flips[f], basic, slot, partner, at_upper, lo, hi)
        if q < 0:
            _enter_partner(
                TD, TS, row, d, xB, r, sign, target, basic, partner, cost, at_upper, lo, hi
            )
        else:
            s = q // 2
            if q % 2:  # the partner enters: store it, with its own column and cost
                v = slot[s]
                pv = partner[v]
                _negate_column(TD, TS, s)
                row[s] = -row[s]
                d[s] = cost[v] + cost[pv] - d[s]
                slot[s] = pv
            e = slot[s]
            prq = row[s]
            step = (target - xB[r]) / prq  # the entering variable's change
            entering_value = _value(e, at_upper, lo, hi) + step
            ratio = d[s] / prq
            for j in range(k):
                d[j] -= ratio * row[j]
            d[s] = ratio
            _pivot(TD, TS, wD, wS, r, s, xB, step, row, col, rowD, rowS)
            slot[s] = b
            paired[s] = partner[b] >= 0  # b's partner was implicit: now both nonbasic
            at_upper[b] = sign < 0
            basic[r] = e
            xB[r] = entering_value
        lb[r] = lo[basic[r]]
        ub[r] = hi[basic[r]]
        it += 1
        fresh = False


@njit(cache=True)
def _flip(
    TD: np.ndarray,
    TS: np.ndarray,
    xB: np.ndarray,
    r: int,
    code: int,
    basic: np.ndarray,
    slot: np.ndarray,
    partner: np.ndarray,
    at_upper: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
) -> None:
    """Move a nonbasic boxed variable to its other bound and update the basic values."""
    v = _candidate_var(code, basic, r, slot, partner)
    change = (lo[v] - hi[v]) if at_upper[v] else (hi[v] - lo[v])
    at_upper[v] = not at_upper[v]
    if code < 0:
        xB[r] += change
        return
    _add_column(TD, TS, code // 2, xB, -change if code % 2 else change)


@njit(cache=True)
def _enter_partner(
    TD: np.ndarray,
    TS: np.ndarray,
    row: np.ndarray,
    d: np.ndarray,
    xB: np.ndarray,
    r: int,
    sign: float,
    target: float,
    basic: np.ndarray,
    partner: np.ndarray,
    cost: np.ndarray,
    at_upper: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
) -> None:
    """The partner of row ``r``'s basic variable enters there (its column is ``e_r``):
    ``z_r = T_r z + u`` becomes ``u = z_r - T_r z``; no other row changes."""
    b = basic[r]
    u = partner[b]
    entering_value = _value(u, at_upper, lo, hi) + (target - xB[r])
    ratio = cost[b] + cost[u]
    for j in range(d.size):
        d[j] -= ratio * row[j]  # row: row r of T
    for j in range(TD.shape[1]):
        TD[r, j] = -TD[r, j]
    for c in range(TS.shape[0]):
        TS[c, r] = -TS[c, r]
    at_upper[b] = sign < 0
    basic[r] = u
    xB[r] = entering_value


@njit(cache=True)
def certificate_gap(
    A: np.ndarray,
    cost: np.ndarray,
    lo: np.ndarray,
    hi: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    dtol: float = 1e-9,
) -> tuple[float, float]:
    """``(primal violation, duality gap)`` of ``x`` with row duals ``y`` for the program
    ``min cost.x``, ``lo <= (x, A x) <= hi`` (bounds of the columns, then of the rows).

    The reduced costs are ``cost + A' y`` for the columns and ``-y`` for the rows; the
    dual bound is ``sum_j min over [lo_j, hi_j] of d_j * z_j`` (``-inf`` if a reduced cost
    beyond ``dtol`` points at an infinite bound). Both numbers near 0 prove ``x`` optimal
    whatever produced it.
    """
    m, n = A.shape
    red = cost.copy()
    for i in range(m):
        for j in range(n):
            red[j] += A[i, j] * y[i]
    violation = 0.0
    bound = 0.0
    primal = 0.0
    for v in range(n + m):
        if v < n:
            z, dv = x[v], red[v]
            primal += cost[v] * z
        else:
            z, dv = A[v - n] @ x, -y[v - n]
        violation = max(violation, lo[v] - z, z - hi[v])
        if dv > dtol:
            if not np.isfinite(lo[v]):
                return violation, np.inf
            bound += dv * lo[v]
        elif dv < -dtol:
            if not np.isfinite(hi[v]):
                return violation, np.inf
            bound += dv * hi[v]
    return violation, primal - bound
