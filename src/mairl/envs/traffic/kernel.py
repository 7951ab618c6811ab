"""Numba kernels of the grid simulator: one call advances B simulations by one step.

All state lives in flat arrays with a leading batch axis ``B`` (``TrafficSim._state``);
vehicle ids sit in ring buffers (one travel section per link, one queue per link and
movement). One step at time ``t`` runs, for every simulation:

1. signals: an agent choosing a new phase switches to it; ``lost_steps`` steps then
   serve nobody; the discharge credit restarts so that the first vehicle of a green
   leaves on its first served step and the next ones at the saturation headway;
2. exits: vehicles at the end of an exit link leave, recording travel time and delay;
3. arrivals at the stop line: vehicles whose free-flow time on a link is over join
   the queue of their next movement;
4. discharge: every green movement moves up to its saturation credit of vehicles from
   the queue head to the downstream link, if that link has space (occupancy at the
   start of the step plus vehicles that entered it this step below its capacity);
5. demand: new vehicles (Poisson or Bernoulli per entry, destinations by inverse CDF)
   join the entry buffer, which then fills the entry link up to its capacity;
6. measures and observations.

Batches run serially in one call, or split into ranges stepped on Python threads
(``step_range`` releases the GIL). Randomness: a splitmix64 stream per simulation
(state ``rng``), seeded from NumPy's ``SeedSequence`` by the caller, so a seed fixes
the trajectory whatever B is.
"""

from __future__ import annotations

import numba as nb
import numpy as np

# Columns of the ``stats`` array (B, N_STATS), int64.
ARRIVALS, ENTERED, EXITED, DROPPED, TRAVEL_TOTAL, DELAY_TOTAL = 0, 1, 2, 3, 4, 5
STEP_ARRIVALS, STEP_ENTERED, STEP_EXITED, STEP_TRAVEL, STEP_DELAY = 6, 7, 8, 9, 10
IN_NETWORK, WAITING, BUFFERED = 11, 12, 13
N_STATS = 14

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MIX1 = np.uint64(0xBF58476D1CE4E5B9)
_MIX2 = np.uint64(0x94D049BB133111EB)
_INV53 = 1.0 / 9007199254740992.0


@nb.njit(inline="always")
def _uniform(rng, b):
    """A float in [0, 1) from simulation ``b``'s splitmix64 stream."""
    z = rng[b] + _GOLDEN
    rng[b] = z
    z = (z ^ (z >> np.uint64(30))) * _MIX1
    z = (z ^ (z >> np.uint64(27))) * _MIX2
    z = z ^ (z >> np.uint64(31))
    return float(z >> np.uint64(11)) * _INV53


@nb.njit(cache=True)
def _step_one(
    b, actions, static_i, link_ff, link_cap, downstream, route_move, entry_link, exit_link,
    route_ff, phase_sides, phase_moves, phase_n, lam, exp_neg_lam, dest_cdf, sat,
    thresholds, level_weights, clock, rng, phase, lost_left, time_in_phase, credit,
    tr_data, tr_head, tr_cnt, q_data, q_head, q_cnt, mov_cnt, occ, left,
    v_ready, v_gen, v_dest, v_orig, free_stack, free_top,
    buf_gen, buf_dest, buf_head, buf_cnt, stats, agent_wait, phase_counts, phase_queue,
    phase_pressure, levels, obs_index,
):  # fmt: skip
    n_nodes, n_bound, lost_steps, bernoulli, count_queue = (
        static_i[0], static_i[1], static_i[2], static_i[3], static_i[4]
    )  # fmt: skip
    tw = tr_data.shape[2]
    qw = q_data.shape[3]
    bw = buf_gen.shape[2]
    t = clock[b]
    cmax = max(1.0, sat)
    for s in range(STEP_ARRIVALS, N_STATS):
        stats[b, s] = 0

    # 1. signals
    for i in range(n_nodes):
        a = actions[b, i]
        if a != phase[b, i]:
            phase[b, i] = a
            lost_left[b, i] = lost_steps
            time_in_phase[b, i] = 1
            # The first vehicle leaves on the first served step, the next ones at the
            # saturation headway.
            for l in range(4 * i, 4 * i + 4):
                for m in range(3):
                    credit[b, l, m] = max(0.0, 1.0 - sat)
        else:
            time_in_phase[b, i] += 1

    # 2. exits
    for k in range(n_bound):
        l = exit_link[k]
        while tr_cnt[b, l] > 0:
            v = tr_data[b, l, tr_head[b, l]]
            if v_ready[b, v] > t:
                break
            tr_head[b, l] = (tr_head[b, l] + 1) % tw
            tr_cnt[b, l] -= 1
            occ[b, l] -= 1
            travel = t - v_gen[b, v]
            delay = travel - route_ff[v_orig[b, v], k]
            stats[b, EXITED] += 1
            stats[b, STEP_EXITED] += 1
            stats[b, TRAVEL_TOTAL] += travel
            stats[b, STEP_TRAVEL] += travel
            stats[b, DELAY_TOTAL] += delay
            stats[b, STEP_DELAY] += delay
            free_stack[b, free_top[b]] = v
            free_top[b] += 1

    # 3. end of the travel section -> queue of the next movement
    n_in = 4 * n_nodes
    for l in range(n_in):
        left[b, l] = 0
        while tr_cnt[b, l] > 0:
            v = tr_data[b, l, tr_head[b, l]]
            if v_ready[b, v] > t:
                break
            tr_head[b, l] = (tr_head[b, l] + 1) % tw
            tr_cnt[b, l] -= 1
            m = route_move[l, v_dest[b, v]]
            q_data[b, l, m, (q_head[b, l, m] + q_cnt[b, l, m]) % qw] = v
            q_cnt[b, l, m] += 1
    for k in range(n_bound):
        left[b, exit_link[k]] = 0

    # 4. discharge of green movements
    for i in range(n_nodes):
        if lost_left[b, i] > 0:
            lost_left[b, i] -= 1
            continue
        p = phase[b, i]
        for j in range(phase_n[p]):
            l = 4 * i + phase_sides[p, j]
            m = phase_moves[p, j]
            c = min(credit[b, l, m] + sat, cmax)
            dn = downstream[l, m]
            while c >= 1.0 and q_cnt[b, l, m] > 0:
                if occ[b, dn] + left[b, dn] >= link_cap[dn]:
                    break
                v = q_data[b, l, m, q_head[b, l, m]]
                q_head[b, l, m] = (q_head[b, l, m] + 1) % qw
                q_cnt[b, l, m] -= 1
                mov_cnt[b, l, m] -= 1
                occ[b, l] -= 1
                left[b, l] += 1
                tr_data[b, dn, (tr_head[b, dn] + tr_cnt[b, dn]) % tw] = v
                tr_cnt[b, dn] += 1
                occ[b, dn] += 1
                v_ready[b, v] = t + link_ff[dn]
                if dn < n_in:
                    mov_cnt[b, dn, route_move[dn, v_dest[b, v]]] += 1
                c -= 1.0
            credit[b, l, m] = c

    # 5. demand
    for e in range(n_bound):
        if bernoulli:
            count = 1 if _uniform(rng, b) < lam[e] else 0
        else:
            u = _uniform(rng, b)
            pk = exp_neg_lam[e]
            cdf = pk
            count = 0
            while u > cdf and count < 10000:
                count += 1
                pk *= lam[e] / count
                cdf += pk
        for _ in range(count):
            u = _uniform(rng, b)
            dest = 0
            while dest < n_bound - 1 and dest_cdf[e, dest] <= u:
                dest += 1
            stats[b, ARRIVALS] += 1
            stats[b, STEP_ARRIVALS] += 1
            if buf_cnt[b, e] >= bw:
                stats[b, DROPPED] += 1
                continue
            slot = (buf_head[b, e] + buf_cnt[b, e]) % bw
            buf_gen[b, e, slot] = t
            buf_dest[b, e, slot] = dest
            buf_cnt[b, e] += 1
        l = entry_link[e]
        while buf_cnt[b, e] > 0 and occ[b, l] + left[b, l] < link_cap[l]:
            h = buf_head[b, e]
            buf_head[b, e] = (h + 1) % bw
            buf_cnt[b, e] -= 1
            free_top[b] -= 1
            v = free_stack[b, free_top[b]]
            v_gen[b, v] = buf_gen[b, e, h]
            v_dest[b, v] = buf_dest[b, e, h]
            v_orig[b, v] = e
            v_ready[b, v] = t + link_ff[l]
            tr_data[b, l, (tr_head[b, l] + tr_cnt[b, l]) % tw] = v
            tr_cnt[b, l] += 1
            occ[b, l] += 1
            mov_cnt[b, l, route_move[l, v_dest[b, v]]] += 1
            stats[b, ENTERED] += 1
            stats[b, STEP_ENTERED] += 1

    # 6. measures and observations
    _measure(
        b, n_nodes, n_bound, count_queue, link_cap, downstream, n_in, phase_sides, phase_moves,
        phase_n, thresholds, level_weights, occ, q_cnt, mov_cnt, buf_cnt, exit_link, stats,
        agent_wait, phase_counts, phase_queue, phase_pressure, levels, obs_index,
    )  # fmt: skip
    clock[b] = t + 1


@nb.njit(cache=True)
def _measure(
    b, n_nodes, n_bound, count_queue, link_cap, downstream, n_in, phase_sides, phase_moves,
    phase_n, thresholds, level_weights, occ, q_cnt, mov_cnt, buf_cnt, exit_link, stats, agent_wait,
    phase_counts, phase_queue, phase_pressure, levels, obs_index,
):  # fmt: skip
    total_wait = 0
    in_network = 0
    for l in range(n_in):
        in_network += occ[b, l]
    for k in range(n_bound):
        in_network += occ[b, exit_link[k]]
        stats[b, BUFFERED] += buf_cnt[b, k]
    for i in range(n_nodes):
        wait = 0
        for l in range(4 * i, 4 * i + 4):
            wait += q_cnt[b, l, 0] + q_cnt[b, l, 1] + q_cnt[b, l, 2]
        agent_wait[b, i] = wait
        total_wait += wait
        index = 0
        for p in range(4):
            count = 0
            queued = 0
            pressure = 0.0
            for j in range(phase_n[p]):
                l = 4 * i + phase_sides[p, j]
                m = phase_moves[p, j]
                count += mov_cnt[b, l, m]
                queued += q_cnt[b, l, m]
                pressure += q_cnt[b, l, m] / link_cap[l]
                dn = downstream[l, m]
                if dn < n_in:
                    pressure -= occ[b, dn] / link_cap[dn]
            if count_queue:
                count = queued
            phase_counts[b, i, p] = count
            phase_queue[b, i, p] = queued
            phase_pressure[b, i, p] = pressure
            level = 0
            if count >= thresholds[0]:
                level = 1
            if count >= thresholds[1]:
                level = 2
            levels[b, i, p] = level
            index += level * level_weights[p]
        obs_index[b, i] = index
    stats[b, WAITING] = total_wait
    stats[b, IN_NETWORK] = in_network


@nb.njit(cache=True, nogil=True)
def step_range(lo, hi, actions, static, state, out):
    """Advance simulations ``lo`` .. ``hi - 1``; releases the GIL, so disjoint ranges can
    run on Python threads at once (each simulation touches only its own rows)."""
    for b in range(lo, hi):
        _step_one(b, actions, *static, *state, *out)


@nb.njit(cache=True, nogil=True)
def hold_range(lo, hi, hold, levels, summed, rest, actions, static, state, out, held, held_wait):
    """Advance simulations ``lo`` .. ``hi - 1`` by ``hold`` steps with the same actions and
    write what :meth:`TrafficSim.advance` keeps of them into float64 ``held`` (B, N_STATS)
    and ``held_wait`` (B, n): the ``summed`` columns and the agents' waiting summed over the
    steps (in step order), the ``levels`` among them then divided by ``hold`` and the waiting
    too, the ``rest`` as after the last step."""
    stats, agent_wait = out[0], out[1]
    for b in range(lo, hi):
        _step_one(b, actions, *static, *state, *out)
        for i in range(agent_wait.shape[1]):
            held_wait[b, i] = agent_wait[b, i]
        for c in summed:
            held[b, c] = stats[b, c]
        for _ in range(hold - 1):
            _step_one(b, actions, *static, *state, *out)
            for c in summed:
                held[b, c] += stats[b, c]
            for i in range(agent_wait.shape[1]):
                held_wait[b, i] += agent_wait[b, i]
        for c in levels:
            held[b, c] /= hold
        for i in range(agent_wait.shape[1]):
            held_wait[b, i] /= hold
        for c in rest:
            held[b, c] = stats[b, c]


@nb.njit(cache=True)
def measure_all(static_i, link_cap, downstream, exit_link, phase_sides, phase_moves, phase_n,
                thresholds, level_weights, occ, q_cnt, mov_cnt, buf_cnt, stats, agent_wait,
                phase_counts, phase_queue, phase_pressure, levels, obs_index):  # fmt: skip
    """Recompute measures and observations without advancing time (after a reset)."""
    n_nodes, n_bound, count_queue = static_i[0], static_i[1], static_i[4]
    for b in range(occ.shape[0]):
        stats[b, BUFFERED] = 0
        _measure(
            b, n_nodes, n_bound, count_queue, link_cap, downstream, 4 * n_nodes, phase_sides,
            phase_moves, phase_n, thresholds, level_weights, occ, q_cnt, mov_cnt, buf_cnt,
            exit_link, stats, agent_wait, phase_counts, phase_queue, phase_pressure, levels,
            obs_index,
        )  # fmt: skip
