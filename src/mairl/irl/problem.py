"""Validated inputs and the sparse pieces of the inverse average-reward program.

Notation (docs/theory.md, section 3): ``pi(s)`` is the expert's action, ``P_pi`` takes row
``s`` from ``P[pi(s)]``, ``G = I - (1 - eps) P_pi`` and ``v = G^{-1} theta`` is the value
vector. For every constrained state ``s`` (``pi(s) != -1``) and every other action
``a`` there is one *difference row* ``P_pi(s) - P_a(s)``; the program constrains and
maximises ``(P_pi(s) - P_a(s)) v``.

States with ``pi(s) == -1`` add no constraint and no objective term. ``G`` still needs
a row for them: it is the uniform mixture of the actions' rows, i.e. the value vector
assumes an unknown action is chosen uniformly at random there.

The program family (docs/guide/irl.md): with ``m_s`` the smallest margin of state ``s``,
each constrained state adds ``min(m_s, margin_cap) - slack_penalty * max(0, -m_s)`` to
the objective; ``slack_penalty = inf`` is the hard constraint ``m_s >= 0`` of the paper.
With ``features`` ``Phi`` ``(N, K)`` the reward is ``theta = Phi w`` and the bound and the
regulariser apply to ``w``.
"""

from __future__ import annotations

import functools
import math
import warnings
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from mairl.errors import ValidationError
from mairl.mdp.model import Transitions, shape_of, validate_policy, validate_transitions

REGULARIZERS = ("l1", "l2", "linf", "l1+linf")


def _check_real(name: str, value: object) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise TypeError(f"{name} must be a real number; got {type(value).__name__} {value!r}")
    out = float(value)
    if not math.isfinite(out):
        raise ValidationError(f"{name} must be finite; got {out}")
    return out


def validate_options(
    *, regularizer: object, lam: object, eps: object, theta_max: object
) -> tuple[str, float, float, float]:
    """Check the scalar options of :func:`mairl.irl.solve`; return them normalised."""
    if not isinstance(regularizer, str) or regularizer.lower() not in REGULARIZERS:
        raise ValidationError(
            f"regularizer must be one of {', '.join(REGULARIZERS)}; got {regularizer!r}"
        )
    lam_f = _check_real("lam", lam)
    eps_f = _check_real("eps", eps)
    theta_max_f = _check_real("theta_max", theta_max)
    if lam_f < 0:
        raise ValidationError(f"lam must be >= 0; got {lam_f}")
    if not 0.0 < eps_f < 1.0:
        raise ValidationError(f"eps must lie in the open interval (0, 1); got {eps_f}")
    if theta_max_f < 0:
        raise ValidationError(f"theta_max must be >= 0; got {theta_max_f}")
    return regularizer.lower(), lam_f, eps_f, theta_max_f


def validate_family(*, slack_penalty: object, margin_cap: object) -> tuple[float, float]:
    """Check the program-family options; return ``(slack_penalty, margin_cap)`` as floats.

    ``slack_penalty`` is in ``[0, inf]`` (``inf``: hard constraints), ``margin_cap`` in
    ``(0, inf]`` (``inf``: no cap).
    """
    out = []
    for name, value in (("slack_penalty", slack_penalty), ("margin_cap", margin_cap)):
        if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
            raise TypeError(f"{name} must be a real number; got {type(value).__name__} {value!r}")
        out.append(float(value))
    penalty, cap = out
    if math.isnan(penalty) or penalty < 0:
        raise ValidationError(f"slack_penalty must lie in [0, inf]; got {penalty}")
    if math.isnan(cap) or cap <= 0:
        raise ValidationError(f"margin_cap must lie in (0, inf]; got {cap}")
    return penalty, cap


def validate_features(features: object, n_states: int) -> sp.csr_matrix | None:
    """``None``, or the reward features as a float64 CSR matrix ``(N, K)``, ``K >= 1``."""
    if features is None:
        return None
    if sp.issparse(features):
        phi = sp.csr_matrix(features, dtype=np.float64)
        values = phi.data
    else:
        try:
            arr = np.asarray(features, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise ValidationError(f"features must be numeric; could not convert: {exc}") from exc
        if arr.ndim != 2:
            raise ValidationError(f"features must have shape ({n_states}, K); got {arr.shape}")
        phi, values = sp.csr_matrix(arr), arr
    if phi.shape[0] != n_states or phi.shape[1] < 1:
        raise ValidationError(
            f"features must have shape ({n_states}, K) with K >= 1; got shape {phi.shape}"
        )
    if not np.all(np.isfinite(values)):
        raise ValidationError("features must be finite; found NaN or inf")
    return phi


def validate_known_signs(
    known_signs: object, features: sp.csr_matrix | None, n_states: int, theta_max: float
) -> bool:
    """Check ``known_signs`` (a bool); with it the ``K`` weights (``N`` for the table form)
    lie on the simplex, which needs ``theta_max >= 1 / K``."""
    if not isinstance(known_signs, (bool, np.bool_)):
        raise ValidationError(f"known_signs must be True or False; got {known_signs!r}")
    k = n_states if features is None else features.shape[1]
    if known_signs and theta_max * k < 1.0:
        raise ValidationError(
            f"known_signs puts {k} weights on the simplex (sum 1), which theta_max="
            f"{theta_max} forbids: need theta_max >= 1/{k}"
        )
    return bool(known_signs)


def feature_scale(phi: sp.csr_matrix | None) -> float:
    """``max_s sum_k |Phi[s, k]|``: ``|theta_s| <= theta_max * feature_scale`` when
    ``|w_k| <= theta_max`` (1 for the table form)."""
    if phi is None:
        return 1.0
    return float(np.asarray(abs(phi).sum(axis=1)).max())


def validate_state_weights(weights: object, policy: np.ndarray) -> np.ndarray | None:
    """``None``, or the ``(N,)`` state weights normalised to mean 1 over the constrained
    states (``policy >= 0``; their entries elsewhere are set to 0).

    Weights must be finite and ``>= 0`` with a positive total over the constrained states;
    normalising keeps ``lam`` on the same scale whatever the weights' units (e.g. counts).
    """
    if weights is None:
        return None
    n = policy.size
    try:
        arr = np.asarray(weights, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValidationError(f"state_weights must be numeric; could not convert: {exc}") from exc
    if arr.shape != (n,):
        raise ValidationError(f"state_weights must have shape ({n},); got shape {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise ValidationError("state_weights must be finite and >= 0")
    known = policy >= 0
    total = float(arr[known].sum())
    if known.any() and total <= 0:
        raise ValidationError(
            "state_weights must be positive somewhere among the constrained states"
        )
    out = np.zeros(n)
    if known.any():
        out[known] = arr[known] * (known.sum() / total)
    return out


def margin_utility(
    margins: np.ndarray,
    *,
    slack_penalty: float,
    margin_cap: float,
    state_weights: np.ndarray | None = None,
) -> float:
    """``sum_s c_s [min(m_s, cap) - slack_penalty * max(0, -m_s)]`` over the non-NaN
    ``margins`` ``(N,)``, with ``c_s`` the normalised ``state_weights`` (1 when ``None``).

    Under hard constraints (``slack_penalty = inf``) violations are not charged: the
    program keeps them out, and feasibility is checked separately.
    """
    if state_weights is None and not math.isfinite(margin_cap) and not math.isfinite(slack_penalty):
        return float(np.nansum(margins))  # the paper's program, summed as it always was
    known = ~np.isnan(margins)
    m = margins[known]
    c = np.ones(m.size) if state_weights is None else state_weights[known]
    total = float(c @ np.minimum(m, margin_cap))
    if math.isfinite(slack_penalty) and slack_penalty > 0:
        total -= slack_penalty * float(c @ np.maximum(-m, 0.0))
    return total


def stacked_rows(P: Transitions) -> sp.csr_matrix:
    """All action matrices stacked: row ``a * N + s`` of the result is ``P[a][s]``.

    Shape ``(A * N, N)``, CSR, float64. Dense input is converted once, so every later
    step is sparse row slicing.
    """
    n_actions, n = shape_of(P)
    if isinstance(P, np.ndarray):
        return csr_of_dense(P.reshape(n_actions * n, n))
    return sp.csr_matrix(sp.vstack(P, format="csr"))


def csr_of_dense(dense: np.ndarray) -> sp.csr_matrix:
    """What ``sp.csr_matrix(dense)`` builds for a 2-D array (row-major, sorted columns, no
    stored zeros), in a quarter of its time."""
    rows, cols = np.nonzero(dense)
    indptr = np.zeros(dense.shape[0] + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows, minlength=dense.shape[0]), out=indptr[1:])
    return sp.csr_matrix((dense[rows, cols], cols, indptr), shape=dense.shape)


def take_rows(m: sp.csr_matrix, rows: np.ndarray) -> sp.csr_matrix:
    """``m[rows]`` for a CSR ``m`` and an int array ``rows``: the same matrix as scipy's
    fancy indexing, built with a few numpy calls (this runs for every small program)."""
    starts = m.indptr[rows]
    lengths = m.indptr[rows + 1] - starts
    indptr = np.zeros(rows.size + 1, dtype=np.int64)
    np.cumsum(lengths, out=indptr[1:])
    picks = np.repeat(starts - indptr[:-1], lengths) + np.arange(indptr[-1])
    return sp.csr_matrix((m.data[picks], m.indices[picks], indptr), shape=(rows.size, m.shape[1]))


@dataclass(frozen=True)
class IRLProblem:
    """The sparse data of eq. 18 for one MDP and one (possibly partial) expert policy.

    Attributes:
        n_states, n_actions: ``N`` and ``A``.
        policy: ``(N,)`` int64, ``-1`` for a state without a known expert action.
        constrained: ``(D,)`` indices of the states with a known action, increasing.
        expert_rows, difference_rows: ``P_pi`` and the difference rows as built: CSR
            (sparse input) or dense arrays (a dense model); :attr:`p_pi` / :attr:`diff`
            give them as CSR and :attr:`p_pi_dense` / :attr:`diff_dense` dense, each
            converted once on first use (a small program solved densely never needs CSR).

    ``p_pi``: ``(N, N)``, the expert's transition matrix (mixture rows where unknown).
    ``diff``: ``(D * (A - 1), N)``; rows ``k * (A-1) .. (k+1) * (A-1) - 1`` are
    ``P_pi(s) - P_a(s)`` for ``s = constrained[k]`` and the ``A - 1`` other actions
    ``a = (pi(s) + j) mod A``, ``j = 1..A-1``.
    """

    n_states: int
    n_actions: int
    policy: np.ndarray
    constrained: np.ndarray
    expert_rows: sp.csr_matrix | np.ndarray
    difference_rows: sp.csr_matrix | np.ndarray

    @functools.cached_property
    def p_pi(self) -> sp.csr_matrix:
        return _as_csr(self.expert_rows)

    @functools.cached_property
    def diff(self) -> sp.csr_matrix:
        return _as_csr(self.difference_rows)

    @functools.cached_property
    def p_pi_dense(self) -> np.ndarray:
        return _as_dense(self.expert_rows)

    @functools.cached_property
    def diff_dense(self) -> np.ndarray:
        return _as_dense(self.difference_rows)

    def conditioning_matrix(self, eps: float) -> sp.csr_matrix:
        """``G = I - (1 - eps) P_pi``, ``(N, N)`` CSR."""
        eye = sp.identity(self.n_states, format="csr", dtype=np.float64)
        return sp.csr_matrix(eye - (1.0 - eps) * self.p_pi)

    def margins_from_values(self, v: np.ndarray) -> np.ndarray:
        """``(N,)`` array of ``min_{a != pi(s)} (P_pi(s) - P_a(s)) v``; NaN where unconstrained."""
        out = np.full(self.n_states, np.nan)
        if self.constrained.size:
            per_row = self.difference_rows @ v
            out[self.constrained] = per_row.reshape(self.constrained.size, -1).min(axis=1)
        return out


def _as_csr(m: sp.csr_matrix | np.ndarray) -> sp.csr_matrix:
    return csr_of_dense(m) if isinstance(m, np.ndarray) else m


def _as_dense(m: sp.csr_matrix | np.ndarray) -> np.ndarray:
    return m if isinstance(m, np.ndarray) else m.toarray()


class UninformativeProblemWarning(UserWarning):
    """The expert policy constrains nothing, so every reward explains it: theta = 0."""


def _warn_if_uninformative(policy: np.ndarray) -> None:
    if policy.size == 1:
        why = "the MDP has 1 state, where every reward explains the expert equally"
    elif not np.any(policy >= 0):
        why = f"the expert's action is unknown (-1) in all {policy.size} states"
    else:
        return
    warnings.warn(
        f"{why}: the program has no constraint and its solution is theta = 0",
        UninformativeProblemWarning,
        stacklevel=3,
    )


def build_problem(P: object, policy: object) -> IRLProblem:
    """Validate ``P`` and ``policy`` and build the sparse pieces of eq. 18.

    Args:
        P: transitions, dense ``(A, N, N)`` or a sequence of ``A`` sparse ``(N, N)``.
        policy: ``(N,)`` expert actions, ``-1`` where unknown.
    """
    canon = validate_transitions(P)
    n_actions, n = shape_of(canon)
    if n_actions < 2:
        raise ValidationError(
            f"inverse RL needs at least 2 actions to compare; P has shape ({n_actions}, {n}, {n})"
        )
    pol = validate_policy(policy, n, n_actions, allow_missing=True)
    _warn_if_uninformative(pol)
    known = pol >= 0
    constrained = np.flatnonzero(known)
    if isinstance(canon, np.ndarray):
        return _dense_problem(canon, pol, constrained)
    stack = stacked_rows(canon)
    states = np.arange(n)

    # P_pi: expert rows where known; the mean of all actions' rows elsewhere.
    row_index = np.where(known, pol, 0) * n + states
    p_pi = take_rows(stack, row_index)
    unknown = np.flatnonzero(~known)
    if unknown.size:
        mix = sp.csr_matrix(
            (
                np.full(unknown.size * n_actions, 1.0 / n_actions),
                (
                    np.repeat(np.arange(unknown.size), n_actions),
                    (np.arange(n_actions)[None, :] * n + unknown[:, None]).ravel(),
                ),
            ),
            shape=(unknown.size, n_actions * n),
        )
        select_known = sp.diags(known.astype(np.float64))
        place_unknown = sp.csr_matrix(
            (np.ones(unknown.size), (unknown, np.arange(unknown.size))), shape=(n, unknown.size)
        )
        p_pi = select_known @ p_pi + place_unknown @ (mix @ stack)
    p_pi = sp.csr_matrix(p_pi)
    p_pi.eliminate_zeros()

    # Difference rows, state-major: for each constrained s, the A-1 other actions.
    rep_states = np.repeat(constrained, n_actions - 1)
    offsets = np.tile(np.arange(1, n_actions), constrained.size)
    alt = (pol[rep_states] + offsets) % n_actions
    diff = sp.csr_matrix(
        take_rows(stack, pol[rep_states] * n + rep_states) - take_rows(stack, alt * n + rep_states)
    )
    diff.eliminate_zeros()
    return IRLProblem(
        n_states=n,
        n_actions=n_actions,
        policy=pol,
        constrained=constrained,
        expert_rows=p_pi,
        difference_rows=diff,
    )


def _dense_problem(P: np.ndarray, pol: np.ndarray, constrained: np.ndarray) -> IRLProblem:
    """:func:`build_problem`'s pieces from a dense ``(A, N, N)`` model by dense row
    gathers: the same matrices, entry for entry, as the sparse route (a small program's
    build is a sizeable part of its solve). Mixture rows are summed action by action in
    the order a sparse product sums them."""
    n_actions, n = P.shape[0], P.shape[1]
    states = np.arange(n)
    known = pol >= 0
    p_pi = P[np.where(known, pol, 0), states]
    unknown = np.flatnonzero(~known)
    if unknown.size:
        mix = np.zeros((unknown.size, n))
        for a in range(n_actions):  # A actions, not states
            mix += (1.0 / n_actions) * P[a, unknown]
        p_pi[unknown] = mix
    rep_states = np.repeat(constrained, n_actions - 1)
    offsets = np.tile(np.arange(1, n_actions), constrained.size)
    alt = (pol[rep_states] + offsets) % n_actions
    diff = P[pol[rep_states], rep_states] - P[alt, rep_states]
    return IRLProblem(
        n_states=n,
        n_actions=n_actions,
        policy=pol,
        constrained=constrained,
        expert_rows=p_pi,
        difference_rows=diff,
    )


def regularizer_value(regularizer: str, theta: np.ndarray) -> float:
    """``R(theta)``: L1 ``sum|theta|``, L2 ``sum theta^2``, Linf ``max|theta|``, L1 + Linf."""
    if theta.size == 0:
        return 0.0
    abs_theta = np.abs(theta)
    if regularizer == "l1":
        return float(abs_theta.sum())
    if regularizer == "l2":
        return float(theta @ theta)
    if regularizer == "linf":
        return float(abs_theta.max())
    if regularizer == "l1+linf":
        return float(abs_theta.sum() + abs_theta.max())
    raise ValidationError(
        f"regularizer must be one of {', '.join(REGULARIZERS)}; got {regularizer!r}"
    )
