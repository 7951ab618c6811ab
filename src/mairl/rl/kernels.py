"""Numba kernels of the H-learners: one family, over a leading agent axis and M reward parts.

Every learner runs these: :class:`~mairl.rl.factored.FactoredController` with G agents of
one reward each, :class:`~mairl.rl.hlearning.VectorHLearner` as one agent with M reward
components, :class:`~mairl.rl.hlearning.HLearner` as one agent with one (a single-agent
call is the batched call with one agent).

The learned transition model of agent g is kept as per-(s, a) successor lists so that
``sum_s' p(s'|s,a) h(s')`` costs O(branching), not O(N):

- ``succ[g, s, a, k]`` (int32) the k-th distinct next state seen after (s, a),
- ``cnt[g, s, a, k]`` (float64) its count (or its probability for a given model),
- ``nsucc[g, s, a]`` (int32) how many entries are in use,
- ``total[g, s, a]`` (float64) the sum of ``cnt[g, s, a, :]`` (0 = never tried).

A pair never tried is treated as a self-loop (its expected next bias is ``h[g, s]``),
with reward ``rew[g, s, a]`` (the initial or given reward). Rewards are
``rew[g, s, a, m]``, biases ``h[g, s, m]``, gains ``rho[g, m]``; the backup chooses the
action maximising ``sum_m cw[g, m] (rew + E[h])`` (eqs. 4-6; ``cw`` the component
weights). ``scal[g] = [alpha, min_alpha]`` holds the gain step size, decayed in place as
``alpha <- alpha / (1 + alpha)`` (Tadepalli & Ok 1998) on each greedy step.
``flags = [learn_model, learn_reward]``. The scratch ``q`` has length ``A (1 + M)``:
the action values, then the expectations ``E[h_m | s, b]`` at ``A + b M + m`` (reused
within an update: only (s, a) changes).

All randomness comes in as uniforms drawn by the caller from a ``np.random.Generator``,
so the kernels are deterministic.
"""

from __future__ import annotations

import numpy as np
from numba import njit

GREEDY, EPSILON, BOLTZMANN = 0, 1, 2
OK, NEEDS_GROWTH = 0, 1


@njit(cache=True, inline="always")
def _expected(srow, crow, n, tot, hh, s):
    # 1-D row views: much faster in Numba than 4-D indexing in the inner loop.
    if tot <= 0.0:
        return hh[s]
    acc = 0.0
    for k in range(n):
        acc += crow[k] * hh[srow[k]]
    return acc / tot


@njit(cache=True, inline="always")
def agent_values(g, s, succ, cnt, nsucc, total, rew, h, cw, q):
    """``q[b] = sum_m cw[g, m] (rew + E[h_m])`` of agent g in state s, the expectations
    after them; returns the argmax (lowest index on ties)."""
    n_actions, n_comp = rew.shape[2], rew.shape[3]
    best = 0
    for b in range(n_actions):
        srow, crow, n, tot = succ[g, s, b], cnt[g, s, b], nsucc[g, s, b], total[g, s, b]
        val = 0.0
        for m in range(n_comp):
            ev = _expected(srow, crow, n, tot, h[g, :, m], s)
            q[n_actions + b * n_comp + m] = ev
            part = cw[g, m] * (rew[g, s, b, m] + ev)
            val = part if m == 0 else val + part
        q[b] = val
        if q[b] > q[best]:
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


@njit(cache=True, inline="always")
def agent_update(g, s, a, r, s2, has_reward, succ, cnt, nsucc, total, rew, visits, h, rho, cw,
                 scal, flags, q, have_q):  # fmt: skip
    """One H-learning step (eqs. 2-6) of agent g for the transition (s, a, r (M,), s2).

    Order (Tadepalli & Ok): decide whether ``a`` was greedy under the current values,
    update the model and reward averages, update the gain on greedy steps, then back up
    ``h[g, s]`` through the action maximising the weighted values. ``have_q`` says ``q``
    already holds the values of ``s`` (as after acting). Returns ``NEEDS_GROWTH``
    (changing nothing) if the successor list is full.
    """
    n_actions, n_comp = rew.shape[2], rew.shape[3]
    if not have_q:
        agent_values(g, s, succ, cnt, nsucc, total, rew, h, cw, q)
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
        for m in range(n_comp):
            rew[g, s, a, m] += (r[m] - rew[g, s, a, m]) * (1.0 / visits[g, s, a])
    if greedy:
        alpha = scal[g, 0]
        for m in range(n_comp):
            rho[g, m] = (1.0 - alpha) * rho[g, m] + alpha * (rew[g, s, a, m] - h[g, s, m]
                                                             + h[g, s2, m])  # fmt: skip
        scal[g, 0] = max(alpha / (1.0 + alpha), scal[g, 1])
    # Only (s, a) changed and h is not yet touched: the other expectations still hold.
    val = 0.0
    for m in range(n_comp):
        ev = _expected(srow, crow, nsucc[g, s, a], total[g, s, a], h[g, :, m], s)
        q[n_actions + a * n_comp + m] = ev
        part = cw[g, m] * (rew[g, s, a, m] + ev)
        val = part if m == 0 else val + part
    q[a] = val
    best = 0
    for b in range(1, n_actions):
        if q[b] > q[best]:
            best = b
    for m in range(n_comp):
        h[g, s, m] = rew[g, s, best, m] + q[n_actions + best * n_comp + m] - rho[g, m]
    return OK


@njit(cache=True)
def observe(obs, actions, rewards, next_obs, has_reward, succ, cnt, nsucc, total, rew, visits,
            h, rho, cw, scal, flags, q, g0):  # fmt: skip
    """Every agent's update for one joint transition (``rewards`` (G, M)), from agent g0.

    Returns the agent whose successor list is full (nothing changed for it), or G.
    """
    for g in range(g0, obs.shape[0]):
        status = agent_update(g, obs[g], actions[g], rewards[g], next_obs[g], has_reward, succ,
                              cnt, nsucc, total, rew, visits, h, rho, cw, scal, flags, q,
                              False)  # fmt: skip
        if status != OK:
            return g
    return obs.shape[0]


@njit(cache=True)
def act(obs, u, mode, param, w, succ, cnt, nsucc, total, rew, h, cw, q, out):
    """Joint action = per-agent choice over ``w[g] * q_g`` (the split joint argmax)."""
    n_actions = rew.shape[2]
    for g in range(obs.shape[0]):
        agent_values(g, obs[g], succ, cnt, nsucc, total, rew, h, cw, q)
        for b in range(n_actions):
            q[b] *= w[g]
        out[g] = select_action(q[:n_actions], mode, param, u[g])


@njit(cache=True)
def step(obs, actions, rewards, next_obs, has_reward, u, mode, param, w, succ, cnt, nsucc,
         total, rew, visits, h, rho, cw, scal, flags, q, out):  # fmt: skip
    """``observe`` then ``act`` on ``next_obs``; returns ``observe``'s status.

    When an agent's successor list is full, stops before acting (status < G).
    """
    done = observe(obs, actions, rewards, next_obs, has_reward, succ, cnt, nsucc, total, rew,
                   visits, h, rho, cw, scal, flags, q, 0)  # fmt: skip
    if done == obs.shape[0]:
        act(next_obs, u, mode, param, w, succ, cnt, nsucc, total, rew, h, cw, q, out)
    return done


@njit(cache=True)
def observe_batch(obs, actions, rewards, next_obs, has_reward, succ, cnt, nsucc, total, rew,
                  visits, h, rho, cw, scal, flags, t0, g0):  # fmt: skip
    """``observe`` over ``T`` joint transitions (``obs`` (T, G), ``rewards`` (T, G, M)), from
    step t0 and agent g0. Returns the flat position ``t * G + g`` where a successor list was
    full, or ``T * G``."""
    q = np.empty(rew.shape[2] * (1 + rew.shape[3]))
    n_agents = obs.shape[1]
    for t in range(t0, obs.shape[0]):
        for g in range(g0 if t == t0 else 0, n_agents):
            status = agent_update(g, obs[t, g], actions[t, g], rewards[t, g], next_obs[t, g],
                                  has_reward, succ, cnt, nsucc, total, rew, visits, h, rho, cw,
                                  scal, flags, q, False)  # fmt: skip
            if status != OK:
                return t * n_agents + g
    return obs.shape[0] * n_agents


@njit(cache=True)
def greedy(succ, cnt, nsucc, total, rew, h, cw, out):
    """``out[g, s]`` = the greedy action of agent g in state s (lowest index on ties),
    for every agent and state: ``out`` (G, N) int64."""
    q = np.empty(rew.shape[2] * (1 + rew.shape[3]))
    for g in range(out.shape[0]):
        for s in range(out.shape[1]):
            out[g, s] = agent_values(g, s, succ, cnt, nsucc, total, rew, h, cw, q)


@njit(cache=True)
def values(g, s, succ, cnt, nsucc, total, rew, h, cw, q):
    """The action values of agent g in state s into ``q`` (a compiled entry point)."""
    return agent_values(g, s, succ, cnt, nsucc, total, rew, h, cw, q)


@njit(cache=True)
def run_tabular(s, u_act, u_env, mode, params, env_succ, env_cum, env_nsucc, env_rew, succ,
                cnt, nsucc, total, rew, visits, h, rho, cw, scal, flags, out_s, out_a,
                out_r):  # fmt: skip
    """Act, simulate a tabular MDP and learn (agent 0), for ``len(u_act)`` steps.

    The environment's rows are successor lists with cumulative probabilities
    ``env_cum``; ``env_rew`` is ``(N, A, M)``. Records states, actions and the weighted
    reward; returns ``(steps_done, state)`` (fewer steps if the model needs more
    successor slots).
    """
    n_actions = rew.shape[2]
    q = np.empty(n_actions * (1 + rew.shape[3]))
    for t in range(u_act.shape[0]):
        agent_values(0, s, succ, cnt, nsucc, total, rew, h, cw, q)
        a = select_action(q[:n_actions], mode, params[t], u_act[t])
        k = 0
        last = env_nsucc[s, a] - 1
        while k < last and u_env[t] >= env_cum[s, a, k]:
            k += 1
        s2 = env_succ[s, a, k]
        status = agent_update(0, s, a, env_rew[s, a], s2, True, succ, cnt, nsucc, total, rew,
                              visits, h, rho, cw, scal, flags, q, True)  # fmt: skip
        if status != OK:
            return t, s
        out_s[t] = s
        out_a[t] = a
        val = 0.0
        for m in range(cw.shape[1]):
            part = cw[0, m] * env_rew[s, a, m]
            val = part if m == 0 else val + part
        out_r[t] = val
        s = s2
    return u_act.shape[0], s
