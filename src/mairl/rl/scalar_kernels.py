"""Scalar Numba kernels: one reward component, unit weight, a leading agent axis.

They serve :class:`~mairl.rl.hlearning.HLearner` (agent axis of length 1) and
every agent of :class:`~mairl.rl.factored.FactoredController`, and do the same
arithmetic, in the same order, as the vector kernels of :mod:`mairl.rl.kernels`
(tests check bitwise agreement). Arrays: ``succ``/``cnt`` (G, N, A, K),
``nsucc``/``total``/``visits`` (G, N, A), ``rew`` (G, N, A, 1), ``h`` (G, N, 1),
``rho`` (G,), ``scal`` (G, 2). The scratch ``q`` has length ``2 A``: action
values, then the expectations ``E[h | s, b]`` (reused within an update).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from mairl.rl.kernels import NEEDS_GROWTH, OK, select_action


@njit(cache=True, inline="always")
def _expected1(srow, crow, n, tot, hh, s):
    # 1-D row views: much faster in Numba than 4-D indexing in the inner loop.
    if tot <= 0.0:
        return hh[s]
    acc = 0.0
    for k in range(n):
        acc += crow[k] * hh[srow[k]]
    return acc / tot


@njit(cache=True, inline="always")
def h1_q(g, s, succ, cnt, nsucc, total, rew, h, q):
    """``q[b] = rew + E[h]`` of agent g in state s; returns the argmax (lowest index).

    ``q`` has length ``2 A``: values first, then the expectations ``E[h | s, b]``.
    """
    n_actions = rew.shape[2]
    hh = h[g, :, 0]
    best = 0
    for b in range(n_actions):
        ev = _expected1(succ[g, s, b], cnt[g, s, b], nsucc[g, s, b], total[g, s, b], hh, s)
        q[n_actions + b] = ev
        q[b] = rew[g, s, b, 0] + ev
        if q[b] > q[best]:
            best = b
    return best


@njit(cache=True, inline="always")
def h1_update(
    g, s, a, r, s2, has_reward, succ, cnt, nsucc, total, rew, visits, h, rho, scal, flags, q, have_q
):
    """Scalar twin of :func:`h_update` for agent g (``q`` of length 2 A, see ``h1_q``)."""
    n_actions = rew.shape[2]
    if not have_q:
        h1_q(g, s, succ, cnt, nsucc, total, rew, h, q)
    qmax = q[0]
    for b in range(1, n_actions):
        qmax = max(qmax, q[b])
    greedy = q[a] >= qmax - 1e-12 * (1.0 + abs(qmax))
    srow, crow = succ[g, s, a], cnt[g, s, a]
    if flags[0]:
        n = nsucc[g, s, a]
        slot = -1
        for k in range(n):
            if srow[k] == s2:
                slot = k
                break
        if slot < 0:
            if n >= srow.shape[0]:
                return NEEDS_GROWTH
            slot = n
            srow[slot] = s2
            nsucc[g, s, a] = n + 1
        crow[slot] += 1.0
        total[g, s, a] += 1.0
    if flags[1] and has_reward:
        visits[g, s, a] += 1.0
        rew[g, s, a, 0] += (r - rew[g, s, a, 0]) * (1.0 / visits[g, s, a])
    hh = h[g, :, 0]
    if greedy:
        alpha = scal[g, 0]
        rho[g] = (1.0 - alpha) * rho[g] + alpha * (rew[g, s, a, 0] - hh[s] + hh[s2])
        scal[g, 0] = max(alpha / (1.0 + alpha), scal[g, 1])
    # Only (s, a) changed and h is not yet touched: the other expectations still hold.
    q[n_actions + a] = _expected1(srow, crow, nsucc[g, s, a], total[g, s, a], hh, s)
    q[a] = rew[g, s, a, 0] + q[n_actions + a]
    best = 0
    for b in range(1, n_actions):
        if q[b] > q[best]:
            best = b
    hh[s] = rew[g, s, best, 0] + q[n_actions + best] - rho[g]
    return OK


@njit(cache=True)
def h1_update_batch(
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
    scal,
    flags,
):
    """Scalar twin of :func:`h_update_batch` (agent 0; ``rewards`` (T,))."""
    q = np.empty(2 * rew.shape[2])
    for t in range(states.shape[0]):
        status = h1_update(
            0,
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
            scal,
            flags,
            q,
            False,
        )
        if status != OK:
            return t
    return states.shape[0]


@njit(cache=True)
def h1_run_tabular(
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
    scal,
    flags,
    out_s,
    out_a,
    out_r,
):
    """Scalar twin of :func:`h_run_tabular` (``env_rew`` (N, A))."""
    q = np.empty(2 * rew.shape[2])
    for t in range(u_act.shape[0]):
        h1_q(0, s, succ, cnt, nsucc, total, rew, h, q)
        a = select_action(q[: rew.shape[2]], mode, params[t], u_act[t])
        k = 0
        last = env_nsucc[s, a] - 1
        while k < last and u_env[t] >= env_cum[s, a, k]:
            k += 1
        s2 = env_succ[s, a, k]
        status = h1_update(
            0,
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
            scal,
            flags,
            q,
            True,
        )
        if status != OK:
            return t, s
        out_s[t] = s
        out_a[t] = a
        out_r[t] = env_rew[s, a]
        s = s2
    return u_act.shape[0], s


@njit(cache=True, inline="always")
def f_observe(
    obs,
    actions,
    rewards,
    next_obs,
    has_reward,
    succ,
    cnt,
    nsucc,
    total,
    rew,
    visits,
    h,
    rho,
    scal,
    flags,
    q,
    g0,
):
    """Per-agent scalar H-learning updates for one joint transition, from agent ``g0``.

    Returns the agent whose successor list is full (nothing changed for it), or G.
    """
    for g in range(g0, obs.shape[0]):
        status = h1_update(
            g,
            obs[g],
            actions[g],
            rewards[g],
            next_obs[g],
            has_reward,
            succ,
            cnt,
            nsucc,
            total,
            rew,
            visits,
            h,
            rho,
            scal,
            flags,
            q,
            False,
        )
        if status != OK:
            return g
    return obs.shape[0]


@njit(cache=True, inline="always")
def f_act(obs, u, mode, param, w, succ, cnt, nsucc, total, rew, h, q, out):
    """Joint action = per-agent choice over ``w[g] * q_g`` (the split joint argmax)."""
    n_actions = rew.shape[2]
    for g in range(obs.shape[0]):
        h1_q(g, obs[g], succ, cnt, nsucc, total, rew, h, q)
        for b in range(n_actions):
            q[b] *= w[g]
        out[g] = select_action(q[:n_actions], mode, param, u[g])


@njit(cache=True)
def f_step(
    obs,
    actions,
    rewards,
    next_obs,
    has_reward,
    u,
    mode,
    param,
    w,
    succ,
    cnt,
    nsucc,
    total,
    rew,
    visits,
    h,
    rho,
    scal,
    flags,
    q,
    out,
):
    """``f_observe`` then ``f_act`` on ``next_obs``; returns ``f_observe``'s status.

    When an agent's successor list is full, stops before acting (status < G).
    """
    done = f_observe(
        obs,
        actions,
        rewards,
        next_obs,
        has_reward,
        succ,
        cnt,
        nsucc,
        total,
        rew,
        visits,
        h,
        rho,
        scal,
        flags,
        q,
        0,
    )
    if done == obs.shape[0]:
        f_act(next_obs, u, mode, param, w, succ, cnt, nsucc, total, rew, h, q, out)
    return done


@njit(cache=True)
def f_observe_batch(
    obs,
    actions,
    rewards,
    next_obs,
    has_reward,
    succ,
    cnt,
    nsucc,
    total,
    rew,
    visits,
    h,
    rho,
    scal,
    flags,
    t0,
    g0,
):
    """``f_observe`` over ``T`` joint transitions ``(T, G)``, from step t0 and agent g0.

    Returns the flat position ``t * G + g`` where a successor list was full, or ``T * G``.
    """
    q = np.empty(2 * rew.shape[2])
    n_agents = obs.shape[1]
    for t in range(t0, obs.shape[0]):
        for g in range(g0 if t == t0 else 0, n_agents):
            status = h1_update(
                g,
                obs[t, g],
                actions[t, g],
                rewards[t, g],
                next_obs[t, g],
                has_reward,
                succ,
                cnt,
                nsucc,
                total,
                rew,
                visits,
                h,
                rho,
                scal,
                flags,
                q,
                False,
            )
            if status != OK:
                return t * n_agents + g
    return obs.shape[0] * n_agents


@njit(cache=True)
def h1_act(s, mode, param, u, succ, cnt, nsucc, total, rew, h, q):
    h1_q(0, s, succ, cnt, nsucc, total, rew, h, q)
    return select_action(q[: rew.shape[2]], mode, param, u)


@njit(cache=True)
def f_greedy(succ, cnt, nsucc, total, rew, h, q, out):
    """``out[g, s]`` = the greedy action of agent g in state s (lowest index on ties),
    for every agent and state: ``out`` (G, N) int64."""
    for g in range(out.shape[0]):
        for s in range(out.shape[1]):
            out[g, s] = h1_q(g, s, succ, cnt, nsucc, total, rew, h, q)
