"""Numba kernels of the H-learners: action selection and the vector (M-reward) kernels.

The single-reward twins with an agent axis live in :mod:`mairl.rl.scalar_kernels`.

The learned transition model of a learner is kept as per-(s, a) successor
lists so that ``sum_s' p(s'|s,a) h(s')`` costs O(branching), not O(N):

- ``succ[s, a, k]`` (int32) the k-th distinct next state seen after (s, a),
- ``cnt[s, a, k]`` (float64) its count (or its probability for a given model),
- ``nsucc[s, a]`` (int32) how many entries are in use,
- ``total[s, a]`` (float64) the sum of ``cnt[s, a, :]`` (0 = never tried).

A pair never tried is treated as a self-loop (its expected next bias is
``h[s]``), with reward ``rew[s, a]`` (the initial or given reward). Rewards are
``rew[s, a, m]`` for M reward components, biases ``h[s, m]``, gains ``rho[m]``.
``scal = [alpha, min_alpha]`` holds the gain step size, decayed in place as
``alpha <- alpha / (1 + alpha)`` (Tadepalli & Ok 1998) on each greedy step.
``flags = [learn_model, learn_reward]``.

All randomness comes in as uniforms drawn by the caller from a
``np.random.Generator``, so the kernels are deterministic.
"""

from __future__ import annotations

import numpy as np
from numba import njit

GREEDY, EPSILON, BOLTZMANN = 0, 1, 2
OK, NEEDS_GROWTH = 0, 1


@njit(cache=True, inline="always")
def _expected(s, b, succ, cnt, nsucc, total, h, ev):
    """``ev[m] = sum_s' p(s'|s,b) h[s', m]`` (self-loop when (s, b) is untried)."""
    n_comp = h.shape[1]
    tot = total[s, b]
    if tot <= 0.0:
        for m in range(n_comp):
            ev[m] = h[s, m]
        return
    for m in range(n_comp):
        ev[m] = 0.0
    for k in range(nsucc[s, b]):
        j = succ[s, b, k]
        c = cnt[s, b, k]
        for m in range(n_comp):
            ev[m] += c * h[j, m]
    for m in range(n_comp):
        ev[m] /= tot


@njit(cache=True)
def q_values(s, succ, cnt, nsucc, total, rew, h, w, ev, q):
    """``q[b] = w . (rew[s, b] + E[h(s') | s, b])`` for every action b; returns argmax."""
    n_actions = q.shape[0]
    best = 0
    for b in range(n_actions):
        _expected(s, b, succ, cnt, nsucc, total, h, ev)
        val = 0.0
        for m in range(h.shape[1]):
            val += w[m] * (rew[s, b, m] + ev[m])
        q[b] = val
        if val > q[best]:
            best = b
    return best


@njit(cache=True)
def select_action(q, mode, param, u):
    """Pick an action from values ``q`` with one uniform ``u`` in [0, 1).

    Greedy ties go to the lowest index. Epsilon-greedy explores uniformly with
    probability ``param``. Boltzmann samples ``p ~ exp(q / param)``; a zero
    temperature is greedy.
    """
    n_actions = q.shape[0]
    best = 0
    for b in range(1, n_actions):
        if q[b] > q[best]:
            best = b
    if mode == EPSILON:
        if u < param:
            k = int(u / param * n_actions)
            return min(k, n_actions - 1)
        return best
    if mode == BOLTZMANN and param > 0.0:
        qmax = q[best]
        tot = 0.0
        for b in range(n_actions):
            tot += np.exp((q[b] - qmax) / param)
        target = u * tot
        acc = 0.0
        for b in range(n_actions):
            acc += np.exp((q[b] - qmax) / param)
            if target < acc:
                return b
        return best
    return best


@njit(cache=True)
def h_update(
    s,
    a,
    r,
    s2,
    has_reward,
    succ,
    cnt,
    nsucc,
    total,
    rew,
    visits,
    h,
    rho,
    w,
    scal,
    flags,
    ev,
    q,
    have_q=False,
):
    """One vector H-learning step (eqs. 2-6) for the transition (s, a, r, s2).

    Order (Tadepalli & Ok): decide whether ``a`` was greedy under the current
    values, update the model and reward averages, update the gain on greedy
    steps, then back up ``h[s]`` through the action maximising ``w . q``.
    ``have_q`` says ``q`` already holds the values of ``s`` (as after ``h_act``).
    Returns ``NEEDS_GROWTH`` (changing nothing) if the successor list is full.
    """
    n_comp = h.shape[1]
    if not have_q:
        q_values(s, succ, cnt, nsucc, total, rew, h, w, ev, q)
    qmax = q[0]
    for b in range(1, q.shape[0]):
        qmax = max(qmax, q[b])
    greedy = q[a] >= qmax - 1e-12 * (1.0 + abs(qmax))
    if flags[0]:
        slot = -1
        for k in range(nsucc[s, a]):
            if succ[s, a, k] == s2:
                slot = k
                break
        if slot < 0:
            if nsucc[s, a] >= succ.shape[2]:
                return NEEDS_GROWTH
            slot = nsucc[s, a]
            succ[s, a, slot] = s2
            nsucc[s, a] += 1
        cnt[s, a, slot] += 1.0
        total[s, a] += 1.0
    if flags[1] and has_reward:
        visits[s, a] += 1.0
        inv = 1.0 / visits[s, a]
        for m in range(n_comp):
            rew[s, a, m] += (r[m] - rew[s, a, m]) * inv
    if greedy:
        alpha = scal[0]
        for m in range(n_comp):
            rho[m] = (1.0 - alpha) * rho[m] + alpha * (rew[s, a, m] - h[s, m] + h[s2, m])
        scal[0] = max(alpha / (1.0 + alpha), scal[1])
    # Only the model and reward of (s, a) changed, and h not yet: refresh q[a] alone.
    _expected(s, a, succ, cnt, nsucc, total, h, ev)
    val = 0.0
    for m in range(n_comp):
        val += w[m] * (rew[s, a, m] + ev[m])
    q[a] = val
    best = 0
    for b in range(1, q.shape[0]):
        if q[b] > q[best]:
            best = b
    if best != a:
        _expected(s, best, succ, cnt, nsucc, total, h, ev)
    for m in range(n_comp):
        h[s, m] = rew[s, best, m] + ev[m] - rho[m]
    return OK


@njit(cache=True)
def h_update_batch(
    states,
    actions,
    rewards,
    next_states,
    has_reward,
    succ,
    cnt,
    nsucc,
    total,
    rew,
    visits,
    h,
    rho,
    w,
    scal,
    flags,
):
    """Apply ``h_update`` to a batch; returns how many transitions were applied."""
    ev = np.empty(h.shape[1])
    q = np.empty(rew.shape[1])
    for t in range(states.shape[0]):
        status = h_update(
            states[t],
            actions[t],
            rewards[t],
            next_states[t],
            has_reward,
            succ,
            cnt,
            nsucc,
            total,
            rew,
            visits,
            h,
            rho,
            w,
            scal,
            flags,
            ev,
            q,
        )
        if status != OK:
            return t
    return states.shape[0]


@njit(cache=True)
def h_act(s, mode, param, u, succ, cnt, nsucc, total, rew, h, w, ev, q):
    q_values(s, succ, cnt, nsucc, total, rew, h, w, ev, q)
    return select_action(q, mode, param, u)


@njit(cache=True)
def h_run_tabular(
    s,
    u_act,
    u_env,
    mode,
    params,
    env_succ,
    env_cum,
    env_nsucc,
    env_rew,
    succ,
    cnt,
    nsucc,
    total,
    rew,
    visits,
    h,
    rho,
    w,
    scal,
    flags,
    out_s,
    out_a,
    out_r,
):
    """Act, simulate a tabular MDP and learn, for ``len(u_act)`` steps.

    The environment's rows are successor lists with cumulative probabilities
    ``env_cum``; ``env_rew`` is ``(N, A, M)``. Records states, actions and the
    weighted reward; returns ``(steps_done, state)`` (fewer steps if the model
    needs more successor slots).
    """
    ev = np.empty(h.shape[1])
    q = np.empty(rew.shape[1])
    for t in range(u_act.shape[0]):
        q_values(s, succ, cnt, nsucc, total, rew, h, w, ev, q)
        a = select_action(q, mode, params[t], u_act[t])
        k = 0
        last = env_nsucc[s, a] - 1
        while k < last and u_env[t] >= env_cum[s, a, k]:
            k += 1
        s2 = env_succ[s, a, k]
        status = h_update(
            s,
            a,
            env_rew[s, a],
            s2,
            True,
            succ,
            cnt,
            nsucc,
            total,
            rew,
            visits,
            h,
            rho,
            w,
            scal,
            flags,
            ev,
            q,
            True,
        )
        if status != OK:
            return t, s
        out_s[t] = s
        out_a[t] = a
        val = 0.0
        for m in range(w.shape[0]):
            val += w[m] * env_rew[s, a, m]
        out_r[t] = val
        s = s2
    return u_act.shape[0], s
