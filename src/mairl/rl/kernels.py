"""Numba kernels shared by the H-learners and the factored controller.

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


# ---- scalar fast path ---------------------------------------------------------
# One reward component and unit weight (HLearner, and every agent of the factored
# controller). Arrays carry a leading agent axis g: succ/cnt (G, N, A, K),
# nsucc/total/visits (G, N, A), rew (G, N, A, 1), h (G, N, 1), rho (G,),
# scal (G, 2). Same arithmetic, in the same order, as the vector kernels.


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
