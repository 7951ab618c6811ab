"""Exact average-reward tools: policy evaluation, relative value iteration,
policy iteration.

The gain ``rho`` and bias ``h`` of a policy solve the Poisson equation
``h = r_pi - rho + P_pi h`` (eq. 1, docs/theory.md), normalised ``h[ref] = 0``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.sparse.csgraph import connected_components

from mairl.errors import ValidationError
from mairl.mdp.model import (
    Transitions,
    expected_next,
    policy_matrix,
    shape_of,
    validate_policy,
    validate_reward,
    validate_transitions,
)


@dataclass(frozen=True)
class PolicyEvaluation:
    """Gain and bias of a fixed policy.

    ``gain_vector``: ``(N,)`` long-run average reward from each state (constant
    for a unichain policy). ``bias``: ``(N,)``, ``0`` at the reference state of
    each recurrent class. ``recurrent_classes``: list of state-index arrays.
    """

    gain_vector: np.ndarray
    bias: np.ndarray
    recurrent_classes: tuple[np.ndarray, ...]

    @property
    def unichain(self) -> bool:
        return len(self.recurrent_classes) == 1

    @property
    def gain(self) -> float:
        """The gain, when it is the same from every state."""
        g = self.gain_vector
        if np.ptp(g) > 1e-9 * max(1.0, float(np.max(np.abs(g)))):
            raise ValidationError(
                f"the policy's gain depends on the start state (range {g.min():.6g} to "
                f"{g.max():.6g} over {len(self.recurrent_classes)} recurrent classes); "
                "use gain_vector"
            )
        return float(g[0])


@dataclass(frozen=True)
class OptimalSolution:
    """Result of an average-reward control solver.

    ``gain``: optimal gain; ``bias``: ``(N,)``; ``policy``: ``(N,)`` greedy
    actions; ``q``: ``(N, A)`` ``r(s, a) + sum_s' P[a][s, s'] bias[s']``.
    """

    gain: float
    bias: np.ndarray
    policy: np.ndarray
    q: np.ndarray
    iterations: int
    converged: bool


def _recurrent_classes(P_pi: np.ndarray | sp.csr_matrix) -> tuple[np.ndarray, ...]:
    """Closed strongly connected components of the chain ``P_pi``."""
    graph = sp.csr_matrix(P_pi)
    graph.eliminate_zeros()
    n_comp, labels = connected_components(graph, directed=True, connection="strong")
    coo = graph.tocoo()
    leaving = labels[coo.row] != labels[coo.col]
    open_comp = np.zeros(n_comp, dtype=bool)
    open_comp[labels[coo.row[leaving]]] = True
    return tuple(np.flatnonzero(labels == c) for c in range(n_comp) if not open_comp[c])


def _solve(A: np.ndarray | sp.spmatrix, b: np.ndarray) -> np.ndarray:
    if sp.issparse(A):
        return np.asarray(spla.spsolve(sp.csc_matrix(A), b)).reshape(b.shape)
    return np.linalg.solve(A, b)


def _poisson_in_class(P_cc: np.ndarray | sp.spmatrix, r_c: np.ndarray) -> tuple[float, np.ndarray]:
    """Gain and bias (``h[0] = 0``) of an irreducible chain by the bordered system."""
    m = r_c.size
    if sp.issparse(P_cc):
        top = sp.hstack([sp.identity(m) - P_cc, np.ones((m, 1))])
        e0 = sp.csr_matrix(([1.0], ([0], [0])), shape=(1, m + 1))
        A: np.ndarray | sp.spmatrix = sp.vstack([top, e0]).tocsc()
    else:
        A = np.zeros((m + 1, m + 1))
        A[:m, :m] = np.eye(m) - P_cc
        A[:m, m] = 1.0
        A[m, 0] = 1.0
    x = _solve(A, np.append(r_c, 0.0))
    return float(x[m]), x[:m]


def evaluate_policy(
    P: object, policy: object, reward: object, *, ref_state: int | None = None
) -> PolicyEvaluation:
    """Gain and bias of ``policy`` from the Poisson equation (exact linear solves).

    Works for multichain policies too: each recurrent class gets its own gain,
    transient states the average of the classes they reach. ``ref_state`` (in
    a recurrent class) fixes where ``bias`` is zero; by default the first state
    of each class.
    """
    canon = validate_transitions(P)
    n_actions, n = shape_of(canon)
    pi = validate_policy(policy, n, n_actions)
    r = validate_reward(reward, n, n_actions)[np.arange(n), pi]
    P_pi = policy_matrix(canon, pi)
    classes = _recurrent_classes(P_pi)
    gain = np.zeros(n)
    bias = np.zeros(n)
    recurrent = np.zeros(n, dtype=bool)
    for cls in classes:
        order = cls
        if ref_state is not None and ref_state in cls:
            order = np.concatenate([[ref_state], cls[cls != ref_state]])
        sub = P_pi[order][:, order]
        g, h = _poisson_in_class(sub, r[order])
        gain[order] = g
        bias[order] = h
        recurrent[order] = True
    if ref_state is not None and not 0 <= ref_state < n:
        raise ValidationError(f"ref_state = {ref_state} is out of range 0..{n - 1}")
    trans = np.flatnonzero(~recurrent)
    if trans.size:
        rec = np.flatnonzero(recurrent)
        P_tt = P_pi[trans][:, trans]
        P_tr = P_pi[trans][:, rec]
        I_tt = sp.identity(trans.size) if sp.issparse(P_pi) else np.eye(trans.size)
        g_t = _solve(I_tt - P_tt, np.asarray(P_tr @ gain[rec]).ravel())
        h_t = _solve(I_tt - P_tt, r[trans] - g_t + np.asarray(P_tr @ bias[rec]).ravel())
        gain[trans] = g_t
        bias[trans] = h_t
    return PolicyEvaluation(gain, bias, classes)


def relative_value_iteration(
    P: object,
    reward: object,
    *,
    tau: float = 0.5,
    tol: float = 1e-10,
    max_iter: int = 200_000,
    ref_state: int = 0,
) -> OptimalSolution:
    """Optimal gain, bias and a greedy policy by relative value iteration.

    Iterates on the aperiodicity-transformed MDP ``P' = tau I + (1 - tau) P``
    (same gain and optimal policies; bias scaled by ``1 / (1 - tau)``), which
    converges on periodic chains where plain RVI oscillates. Stops when the
    span of successive differences is below ``tol``; the gain is the midpoint of
    its bounds. Assumes a unichain or weakly communicating MDP.
    """
    canon = validate_transitions(P)
    n_actions, n = shape_of(canon)
    R = validate_reward(reward, n, n_actions)
    if not 0.0 <= tau < 1.0:
        raise ValidationError(f"tau must be in [0, 1); got {tau}")
    if not tol > 0:
        raise ValidationError(f"tol must be positive; got {tol}")
    if not 0 <= ref_state < n:
        raise ValidationError(f"ref_state = {ref_state} is out of range 0..{n - 1}")
    h = np.zeros(n)
    lo = hi = 0.0
    converged = False
    it = 0
    while it < max_iter:
        it += 1
        q = R + (1.0 - tau) * expected_next(canon, h) + tau * h[:, None]
        h_new = q.max(axis=1)
        diff = h_new - h
        lo, hi = float(diff.min()), float(diff.max())
        h = h_new - h_new[ref_state]
        if hi - lo < tol:
            converged = True
            break
    bias = (1.0 - tau) * h
    q_orig = R + expected_next(canon, bias)
    return OptimalSolution(
        gain=0.5 * (lo + hi),
        bias=bias,
        policy=np.argmax(q_orig, axis=1).astype(np.int64),
        q=q_orig,
        iterations=it,
        converged=converged,
    )


def policy_iteration(
    P: object, reward: object, *, max_iter: int = 1_000, tol: float = 1e-12
) -> OptimalSolution:
    """Optimal gain and policy by average-reward policy iteration (unichain MDPs).

    Exact up to linear-solve round-off; the current action is kept unless
    another improves its value by more than ``tol`` (prevents cycling on ties).
    """
    canon = validate_transitions(P)
    n_actions, n = shape_of(canon)
    R = validate_reward(reward, n, n_actions)
    pi = np.argmax(R, axis=1).astype(np.int64)
    rows = np.arange(n)
    for it in range(1, max_iter + 1):
        ev = evaluate_policy(canon, pi, R)
        q = R + expected_next(canon, ev.bias)
        best = np.argmax(q, axis=1)
        improve = q[rows, best] > q[rows, pi] + tol * (1.0 + np.abs(q[rows, pi]))
        if not improve.any():
            return OptimalSolution(ev.gain, ev.bias, pi, q, it, True)
        pi = np.where(improve, best, pi)
    return OptimalSolution(ev.gain, ev.bias, pi, q, max_iter, False)


def gain_of(P: Transitions, policy: np.ndarray, reward: object) -> float:
    """Shorthand: the (state-independent) gain of ``policy``."""
    return evaluate_policy(P, policy, reward).gain
