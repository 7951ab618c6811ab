"""``TrafficSim``: the state of B independent grid simulations and their measures.

The class owns preallocated arrays and calls one compiled kernel per step
(``mairl.envs.traffic.kernel``); the front ends (PettingZoo, Gymnasium) read its
arrays. Time is counted in steps of ``config.step_seconds``; travel times and delays
in the measures are in seconds.
"""

from __future__ import annotations

import itertools
import math
import os
from concurrent.futures import ThreadPoolExecutor
from typing import Any

import numpy as np

from mairl.envs.traffic import kernel as K
from mairl.envs.traffic.config import GridConfig
from mairl.envs.traffic.network import (
    PHASE_MOVES,
    PHASE_N_MOVES,
    PHASE_SIDES,
    build_network,
)
from mairl.envs.traffic.state_codec import encode_levels
from mairl.errors import ValidationError

# advance(hold)'s columns: levels averaged over the held steps, per-step counts summed,
# the cumulative rest as at the end
_LEVELS = np.array([K.IN_NETWORK, K.WAITING, K.BUFFERED])
_SUMMED = np.concatenate([_LEVELS, np.arange(K.STEP_ARRIVALS, K.STEP_DELAY + 1)])
_REST = np.setdiff1d(np.arange(K.N_STATS), _SUMMED)


def level_weights() -> np.ndarray:
    """Weight of each phase's level in the state index, shape (4,), taken from
    ``state_codec.encode_levels`` (which is linear in the levels), so that the kernel's
    index is the codec's by construction."""
    return np.array([encode_levels(row) for row in np.eye(4, dtype=np.int64)], dtype=np.int64)


def destination_cdf(config: GridConfig) -> np.ndarray:
    """Row-wise cumulative destination probabilities of ``config``, shape (K, K)."""
    w = config.destination_matrix()
    cdf = np.cumsum(w / w.sum(axis=1, keepdims=True), axis=1)
    for e in range(w.shape[0]):  # guard against rounding: the last reachable exit closes at 1
        last = int(np.flatnonzero(w[e] > 0)[-1])
        cdf[e, last:] = 1.0
    return cdf


class TrafficSim:
    """B independent simulations of one grid, stepped together.

    ``step(actions)`` takes int actions of shape (B, n_agents) (or (n_agents,) when
    B = 1); action k makes phase k + 1 green. After ``reset`` and every step, the arrays
    ``phase``, ``time_in_phase``, ``lost_left``, ``agent_waiting`` (B, n),
    ``phase_counts`` / ``phase_queues`` (B, n, 4) int, ``phase_pressure`` (B, n, 4)
    float, ``levels`` (B, n, 4), ``obs_index`` (B, n) and ``stats`` (B, kernel.N_STATS)
    describe the state; ``measures(b)`` turns them into a dict. ``parallel=True`` splits
    the batch over one Python thread per CPU (the kernel releases the GIL); worth it for
    big grids, where one step costs far more than a thread hand-off.
    """

    def __init__(
        self,
        config: GridConfig | None = None,
        *,
        batch_size: int = 1,
        parallel: bool = False,
        seed: int | None = None,
    ) -> None:
        if isinstance(batch_size, bool) or not isinstance(batch_size, (int, np.integer)):
            raise TypeError(f"batch_size must be an int; got {batch_size!r}")
        if batch_size < 1:
            raise ValidationError(f"batch_size must be >= 1; got {batch_size}")
        self.config = config if config is not None else GridConfig()
        self.net = build_network(self.config)
        self.batch_size = int(batch_size)
        self.n_agents = self.config.n_agents
        threads = min(os.cpu_count() or 1, self.batch_size) if parallel else 1
        bounds = np.linspace(0, self.batch_size, threads + 1).round().astype(int).tolist()
        self._ranges = list(itertools.pairwise(bounds))
        self._pool_executor: ThreadPoolExecutor | None = None
        self._build_static()
        self._allocate()
        self._rng_ready = False
        self.reset(seed=seed)

    # ----- construction --------------------------------------------------------------
    def _build_static(self) -> None:
        cfg, net = self.config, self.net
        sat = cfg.saturation_flow * cfg.step_seconds
        lam = cfg.entry_rates() * cfg.step_seconds
        count_queue = 1 if cfg.count_mode == "queue" else 0
        static_i = np.array(
            [net.n_nodes, net.n_boundary, cfg.lost_steps, cfg.arrival_process == "bernoulli",
             count_queue], dtype=np.int64,
        )  # fmt: skip
        self.dest_cdf = destination_cdf(cfg)
        self._static = (
            static_i, net.link_ff, net.link_cap, net.downstream, net.route_move, net.entry_link,
            net.exit_link, net.route_ff, PHASE_SIDES, PHASE_MOVES, PHASE_N_MOVES, lam,
            np.exp(-lam), self.dest_cdf, float(sat), np.asarray(cfg.thresholds, dtype=float),
            level_weights(),
        )  # fmt: skip
        n_in = 4 * net.n_nodes
        per_step = math.ceil(max(1.0, sat))
        exit_width = 3 * per_step * (int(net.link_ff[n_in:].max()) + 1)
        self._queue_width = int(net.link_cap[:n_in].max())
        self._travel_width = max(self._queue_width, exit_width)
        self._pool = int(net.link_cap[:n_in].sum()) + exit_width * net.n_boundary

    def _allocate(self) -> None:
        b, n, links, k = self.batch_size, self.n_agents, self.net.n_links, self.net.n_boundary
        i64 = np.int64
        z = np.zeros
        self.clock = z(b, i64)
        self.rng = z(b, np.uint64)
        self.phase = z((b, n), i64)
        self.lost_left = z((b, n), i64)
        self.time_in_phase = z((b, n), i64)
        self._state = (
            self.clock, self.rng, self.phase, self.lost_left, self.time_in_phase,
            z((b, links, 3)), z((b, links, self._travel_width), np.int32), z((b, links), i64),
            z((b, links), i64), z((b, links, 3, self._queue_width), np.int32),
            z((b, links, 3), i64), z((b, links, 3), i64), z((b, links, 3), i64),
            z((b, links), i64), z((b, links), i64), z((b, self._pool), i64),
            z((b, self._pool), i64), z((b, self._pool), i64), z((b, self._pool), i64),
            z((b, self._pool), i64), z(b, i64), z((b, k, self.config.entry_buffer), i64),
            z((b, k, self.config.entry_buffer), i64), z((b, k), i64), z((b, k), i64),
        )  # fmt: skip
        (*_, self.credit, self.tr_data, self.tr_head, self.tr_cnt, self.q_data, self.q_head,
         self.q_cnt, self.mov_cnt, self.occ, self._left, self.v_ready, self.v_gen, self.v_dest,
         self.v_orig, self._free_stack, self._free_top, self.buf_gen, self.buf_dest,
         self.buf_head, self.buf_cnt) = self._state  # fmt: skip
        self.stats = z((b, K.N_STATS), i64)
        self.agent_waiting = z((b, n), i64)
        self.phase_counts = z((b, n, 4), i64)
        self.phase_queues = z((b, n, 4), i64)
        self.phase_pressure = z((b, n, 4))
        self.levels = z((b, n, 4), i64)
        self.obs_index = z((b, n), i64)
        self._out = (
            self.stats, self.agent_waiting, self.phase_counts, self.phase_queues,
            self.phase_pressure, self.levels, self.obs_index,
        )  # fmt: skip
        self._actions = z((b, n), i64)
        # the last environment step's measures: with a decision held for several steps, the
        # means (levels) and sums (STEP_* columns) over them; else the step's own values
        self.held_stats = z((b, K.N_STATS))
        self.held_waiting = z((b, n))
        self.held_steps = 1

    # ----- dynamics ----------------------------------------------------------------------
    def reset(self, *, seed: int | None = None) -> None:
        """Empty network, phase 0 green everywhere; ``seed`` reseeds every simulation.

        Simulation b draws from ``SeedSequence(seed).spawn(B)[b]``, so its trajectory does
        not depend on B. Without a seed the random streams continue (fresh entropy on
        the first reset).
        """
        if seed is not None or not self._rng_ready:
            children = np.random.SeedSequence(seed).spawn(self.batch_size)
            self.rng[:] = [c.generate_state(1, np.uint64)[0] for c in children]
            self._rng_ready = True
        for arr in self._state[2:] + self._out:
            arr.fill(0)
        self.held_steps = 1
        self.clock.fill(0)
        self._free_stack[:] = np.arange(self._pool)[None, :]
        self._free_top.fill(self._pool)
        self._remeasure()

    def _remeasure(self) -> None:
        s = self._static
        K.measure_all(
            s[0], s[2], s[3], s[6], s[8], s[9], s[10], s[15], s[16], self.occ, self.q_cnt,
            self.mov_cnt, self.buf_cnt, *self._out,
        )  # fmt: skip

    def step(self, actions: Any, *, hold: int = 1) -> None:
        """Advance every simulation by ``hold`` steps (default one) with ``actions`` int
        (B, n) in 0..3; :attr:`held_stats` / :attr:`held_waiting` get the steps' means and
        sums (see :meth:`advance`)."""
        acts = np.asarray(actions)
        if acts.shape != self._actions.shape:
            if self.batch_size == 1 and acts.shape == (self.n_agents,):
                acts = acts[None, :]
            else:
                raise ValidationError(
                    f"actions must have shape {self._actions.shape}; got {acts.shape}"
                )
        if acts.dtype.kind not in "iu":
            raise TypeError(f"actions must be integers; got dtype {acts.dtype}")
        if acts.min() < 0 or acts.max() > 3:
            raise ValidationError(f"actions must be in 0..3; got {acts.tolist()}")
        self._actions[:] = acts
        self.advance(hold)

    def advance(self, hold: int = 1) -> None:
        """Run ``hold`` steps with the actions set; keep the decision's measures: the stats'
        level columns (``IN_NETWORK``, ``WAITING``, ``BUFFERED``) and the agents' waiting
        averaged over the steps, the ``STEP_*`` columns summed, the rest as at the end."""
        if hold == 1:  # one step: its own values (what a decision every second sees)
            self._advance()
            self.held_steps = 1
            self.held_stats[:] = self.stats
            self.held_waiting[:] = self.agent_waiting
            return
        # the hold runs compiled, each simulation's steps in turn
        self._on_ranges(K.hold_range, hold, _LEVELS, _SUMMED, _REST, self._actions,
                        self._static, self._state, self._out, self.held_stats,
                        self.held_waiting)  # fmt: skip
        self.held_steps = hold

    def _advance(self) -> None:
        """Run the kernel on ``self._actions`` (already validated)."""
        self._on_ranges(K.step_range, self._actions, self._static, self._state, self._out)

    def _on_ranges(self, kernel: Any, *args: Any) -> None:
        """``kernel(lo, hi, *args)`` over the whole batch: one call, or one per range on the
        worker threads (the kernels release the GIL)."""
        if len(self._ranges) == 1:
            kernel(0, self.batch_size, *args)
            return
        if self._pool_executor is None:
            self._pool_executor = ThreadPoolExecutor(len(self._ranges), "mairl-sim")
        jobs = [self._pool_executor.submit(kernel, lo, hi, *args) for lo, hi in self._ranges]
        for job in jobs:
            job.result()

    def close(self) -> None:
        """Stop the worker threads of a threaded batch (a later step restarts them)."""
        if self._pool_executor is not None:
            self._pool_executor.shutdown()
            self._pool_executor = None

    def add_vehicle(self, entry: int, exit_: int, *, batch: int = 0) -> None:
        """Queue one vehicle from ``entry`` to ``exit_`` in the entry buffer (tests, demos).

        It departs at the current time and enters its entry link during the next step.
        """
        k = self.net.n_boundary
        if not (0 <= entry < k and 0 <= exit_ < k) or entry == exit_:
            raise ValidationError(
                f"entry and exit must be distinct boundary points in 0..{k - 1};"
                f" got entry={entry}, exit={exit_}"
            )
        if self.buf_cnt[batch, entry] >= self.config.entry_buffer:
            raise ValidationError(f"entry buffer {entry} is full")
        slot = (self.buf_head[batch, entry] + self.buf_cnt[batch, entry]) % self.config.entry_buffer
        self.buf_gen[batch, entry, slot] = self.clock[batch]
        self.buf_dest[batch, entry, slot] = exit_
        self.buf_cnt[batch, entry] += 1
        self.stats[batch, K.ARRIVALS] += 1
        self._remeasure()

    # ----- measures ----------------------------------------------------------------------
    def measures(self, b: int = 0) -> dict[str, Any]:
        """Network measures of simulation ``b`` after the last step (documented keys).

        Cumulative since reset: ``arrivals`` (vehicles generated), ``entered``,
        ``exited``, ``dropped`` (lost to a full entry buffer), ``mean_travel_time`` and
        ``mean_delay`` (seconds, over finished trips; 0.0 before the first, so that infos compare
        equal under seeding). This step:
        ``step_arrivals``, ``step_entered``, ``throughput`` (vehicles that left),
        ``step_travel_time`` / ``step_delay`` (seconds summed over the trips that ended).
        State: ``in_network`` (vehicles on links), ``waiting`` (queued at stop lines,
        all intersections), ``buffered`` (waiting to enter), ``time`` (steps).
        """
        s = self.stats[b].tolist()  # one conversion; the dict below indexes a list
        if self.held_steps > 1:  # the held decision's means and sums
            held = self.held_stats[b].tolist()
            for col in (K.IN_NETWORK, K.WAITING, K.BUFFERED, *range(K.STEP_ARRIVALS,
                                                                    K.STEP_DELAY + 1)):  # fmt: skip
                s[col] = held[col]
        dt = self.config.step_seconds
        done = s[K.EXITED]
        return {
            "time": int(self.clock[b]),
            "arrivals": s[K.ARRIVALS],
            "entered": s[K.ENTERED],
            "exited": done,
            "dropped": s[K.DROPPED],
            "in_network": s[K.IN_NETWORK],
            "waiting": s[K.WAITING],
            "buffered": s[K.BUFFERED],
            "step_arrivals": s[K.STEP_ARRIVALS],
            "step_entered": s[K.STEP_ENTERED],
            "throughput": s[K.STEP_EXITED],
            "step_travel_time": s[K.STEP_TRAVEL] * dt,
            "step_delay": s[K.STEP_DELAY] * dt,
            "mean_travel_time": s[K.TRAVEL_TOTAL] * dt / done if done else 0.0,
            "mean_delay": s[K.DELAY_TOTAL] * dt / done if done else 0.0,
        }

    def free_flow_time(self, entry: int, exit_: int) -> float:
        """Free-flow travel time (seconds) from ``entry`` to ``exit_``."""
        return float(self.net.route_ff[entry, exit_]) * self.config.step_seconds
