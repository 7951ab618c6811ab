"""A PettingZoo ``ParallelEnv`` over any SUMO network: one agent per traffic light.

Actions: agent ``i`` picks one of its light's K green phases (0-based, in program
order; see :mod:`mairl.envs.sumo.network`). The env inserts the yellow transition
(``yellow_time`` seconds, during which requests are ignored; skipped when no link
loses its green) and holds a green for at least ``min_green`` seconds (and at least
one) whatever the agent asks. One ``step`` advances
``delta_time`` simulated seconds.

``protocol`` (:mod:`mairl.envs.sumo.protocols`) supplies the defaults of the timing, the
SUMO options, the window, the pressure definition and the scoring rule: ``"mairl"`` (5 s
/ 3 s / 10 s) or ``"resco"`` (the RESCO benchmark's, per network); explicit arguments win.
``route_choices``: route files one of which each episode loads (in place of
``route_files``), drawn from the reset seed; ``episode_routes`` names the one loaded.

Observations (``observation="discrete"``, the default): the state index of
:mod:`mairl.envs.traffic.state_codec` -- per green phase, the density of the vehicles on the
lanes it serves (vehicles / bumper-to-bumper capacity) cut into L/M/H by
``thresholds`` -- so ``Discrete(3**K)``. ``observation="raw"``: a ``Box`` of
``3K + 1`` floats (one-hot phase, "min green reached", densities, queues per phase
divided by capacity).

Infos follow :mod:`mairl.envs.traffic`: per agent ``phase``, ``time_in_phase``
(seconds of the current green; 0 in yellow), ``phase_counts``, ``phase_pressure``
(sum over the phase's (in, out) lanes of vehicles in minus vehicles out),
``phase_density``, ``agent_waiting`` (halted vehicles on its incoming lanes),
``state``, ``in_transition``, ``blocked`` (a request now has no effect: yellow under way
or the minimum green not served); and network totals ``waiting`` (sum of
``agent_waiting``), ``entered``, ``exited`` (cumulative), ``throughput`` (vehicles that
arrived during the last step), ``in_network``, ``time``.
Under a protocol with ``pressure="resco"``, ``phase_pressure`` is RESCO's movement-pair
pressure (:mod:`mairl.envs.sumo.pressure`) and ``phase_wave`` its greedy score.
Reward: ``-agent_waiting``.

``signal_control="program"`` or ``"actuated"`` leaves the lights to SUMO (the net's
own fixed-time program, or SUMO's actuated control built from it): actions may then be
``{}``; observations and infos are still reported. An action given for a light under
SUMO's control (an exploratory one, while demonstrating) is taken as an agent's would be
(yellow, then that green for at least the minimum green), and the program then runs on
from that green phase.
"""

from __future__ import annotations

import tempfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any, ClassVar

import numpy as np
import scipy.sparse as sp
from gymnasium import spaces
from pettingzoo import ParallelEnv

from mairl.envs.sumo import backend as bk
from mairl.envs.sumo.network import check_routes, read_network, read_sumocfg, select_lights
from mairl.envs.sumo.protocols import Protocol, get_protocol, network_name
from mairl.envs.traffic.state_codec import discretise, n_states
from mairl.errors import ValidationError

SIGNAL_CONTROLS = ("agents", "program", "actuated")
OBSERVATIONS = ("discrete", "raw")
ACTUATED_PROGRAM = "mairl-actuated"


def _positive_int(name: str, value: object, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValidationError(f"{name} must be an integer >= {minimum}; got {value!r}")
    return int(value)


def _or(value: Any, default: Any) -> Any:
    return default if value is None else value


def _merge_options(base: Sequence[str], extra: Sequence[str]) -> list[str]:
    """``base`` then ``extra`` SUMO options, dropping the ``base`` ones ``extra`` sets again
    (SUMO refuses an option given twice)."""
    given = {o for o in extra if o.startswith("-")}
    out, i = [], 0
    while i < len(base):
        takes_value = i + 1 < len(base) and not base[i + 1].startswith("--")
        if base[i] not in given:
            out += base[i : i + 1 + takes_value]
        i += 1 + takes_value
    return out + list(extra)


class SumoTrafficEnv(ParallelEnv):
    """See the module docstring. Give ``net_file`` + ``route_files`` or a ``sumocfg``."""

    metadata: ClassVar[dict[str, Any]] = {
        "name": "mairl_sumo_v0",
        "render_modes": [],
        "is_parallelizable": True,
    }

    def __init__(
        self,
        net_file: str | Path | None = None,
        route_files: Sequence[str | Path] = (),
        *,
        sumocfg: str | Path | None = None,
        additional_files: Sequence[str | Path] = (),
        begin: float | None = None,
        horizon: int | None = None,
        delta_time: int | None = None,
        yellow_time: int | None = None,
        min_green: int | None = None,
        thresholds: tuple[float, float] = (0.1, 0.3),
        observation: str = "discrete",
        signal_control: str = "agents",
        backend: str = "libsumo",
        tls_ids: Sequence[str] | None = None,
        tripinfo_file: str | Path | None = None,
        sumo_options: Sequence[str] = (),
        seed: int | None = None,
        protocol: str | Protocol = "mairl",
        route_choices: Sequence[str | Path] = (),
    ) -> None:
        routes, adds = [Path(r) for r in route_files], [Path(a) for a in additional_files]
        cfg_begin, cfg_end = None, None
        if sumocfg is not None:
            cfg = read_sumocfg(sumocfg)
            net_file = net_file or cfg.net_file
            routes = routes or list(cfg.route_files)
            adds = adds or list(cfg.additional_files)
            cfg_begin, cfg_end = cfg.begin, cfg.end
        if net_file is None:
            raise ValidationError("give a net_file (with route_files) or a sumocfg")
        self.protocol = get_protocol(protocol, network=network_name(net_file))
        pr = self.protocol
        self.network = read_network(net_file)
        self.route_choices = [Path(r) for r in route_choices]
        check_routes(self.network, routes + self.route_choices)
        for extra in adds:
            if not extra.is_file():
                raise ValidationError(f"additional file not found: {str(extra)!r}")
        if signal_control not in SIGNAL_CONTROLS:
            raise ValidationError(
                f"signal_control must be one of {SIGNAL_CONTROLS}; got {signal_control!r}"
            )
        if observation not in OBSERVATIONS:
            raise ValidationError(f"observation must be one of {OBSERVATIONS}; got {observation!r}")
        if backend not in bk.BACKENDS:
            raise ValidationError(f"backend must be one of {bk.BACKENDS}; got {backend!r}")
        self.route_files, self.additional_files = routes, adds
        self.episode_routes = list(routes)
        first = [b for b in (begin, cfg_begin, pr.begin) if b is not None]
        self.begin = float(first[0]) if first else 0.0
        end = cfg_end if cfg_end is not None else pr.end
        default_horizon = int(end - self.begin) if end is not None else 3600
        self.horizon = _positive_int("horizon", default_horizon if horizon is None else horizon)
        self.delta_time = _positive_int("delta_time", _or(delta_time, pr.delta_time))
        self.yellow_time = _positive_int("yellow_time", _or(yellow_time, pr.yellow_time), 0)
        self.min_green = _positive_int("min_green", _or(min_green, pr.min_green), 0)
        discretise(np.zeros(1), thresholds)  # validates the thresholds
        self.thresholds = (float(thresholds[0]), float(thresholds[1]))
        self.observation_mode, self.signal_control, self.backend = (
            observation,
            signal_control,
            backend,
        )
        self.tripinfo_file = None if tripinfo_file is None else Path(tripinfo_file)
        self.sumo_options = _merge_options(pr.sumo_options, [str(o) for o in sumo_options])
        self.possible_agents = select_lights(self.network, tls_ids)
        self.agents: list[str] = []
        self.lights = {a: self.network.lights[a] for a in self.possible_agents}
        self._raw = observation == "raw"
        self._n_phases = [self.lights[a].n_phases for a in self.possible_agents]
        self._yellow_cache: dict[tuple[int, int, int], str] = {}
        self._program_index: dict[tuple[str, str], list[int]] = {}
        self._build_index()
        self._resco: Any = None
        if pr.pressure == "resco":
            from mairl.envs.sumo.pressure import QueueTracker, build_resco_pressure

            self._resco = build_resco_pressure(
                self.network, self.possible_agents, begin=self.begin, unlinked=pr.unlinked
            )
            self._queues = QueueTracker(
                self._resco.lanes,
                self._resco.owner,
                self.network.lane_length,
                distance=pr.detection_m,
            )
        self._obs_spaces = {a: self._make_obs_space(a) for a in self.possible_agents}
        self._act_spaces = {
            a: spaces.Discrete(self.lights[a].n_phases) for a in self.possible_agents
        }
        self._rng = np.random.default_rng(seed)
        self._sim: Any = None
        self._tmp: tempfile.TemporaryDirectory[str] | None = None
        self.render_mode = None

    # ---- spaces -------------------------------------------------------------
    def observation_space(self, agent: str) -> spaces.Space:
        return self._obs_spaces[agent]

    def action_space(self, agent: str) -> spaces.Space:
        return self._act_spaces[agent]

    def n_phases(self, agent: str) -> int:
        return self.lights[agent].n_phases

    def _make_obs_space(self, agent: str) -> spaces.Space:
        k = self.lights[agent].n_phases
        if self.observation_mode == "discrete":
            return spaces.Discrete(n_states(k))
        return spaces.Box(0.0, np.inf, shape=(3 * k + 1,), dtype=np.float32)

    def _build_index(self) -> None:
        # Sparse matrices map lane vehicle counts to every (agent, phase) density, count
        # and pressure at once; ``_offsets`` splits the rows by agent. Incoming lanes come
        # first in ``_lanes`` so that halted vehicles are read for those only.
        lanes: dict[str, int] = {}
        for light in self.lights.values():
            for lane in light.in_lanes:
                lanes.setdefault(lane, len(lanes))
        self._n_in = len(lanes)
        for light in self.lights.values():
            for lane in light.out_lanes:
                lanes.setdefault(lane, len(lanes))
        self._lanes = list(lanes)
        cap = np.array([self.network.lane_capacity(lane) for lane in self._lanes])
        rows_in, cols_in, rows_p, cols_p, vals_p, cap_rows = [], [], [], [], [], []
        rows_d, cols_d, vals_d = [], [], []
        offsets, row = [0], 0
        for i, light in enumerate(self.lights.values()):
            k = light.n_phases
            for j in range(k):
                ins = [lanes[lane] for lane in light.phase_in_lanes[j]]
                rows_in += [row] * len(ins)
                cols_in += ins
                cap_rows.append(max(1.0, cap[ins].sum()))
                for a, b in light.phase_links[j]:
                    rows_p += [row, row]
                    cols_p += [lanes[a], lanes[b]]
                    vals_p += [1.0, -1.0]
                rows_d.append(i)
                cols_d.append(row)
                vals_d.append(3 ** (k - 1 - j))  # the codec's base-3 digit weight
                row += 1
            offsets.append(row)
        shape = (row, len(self._lanes))
        self._serve = sp.csr_matrix((np.ones(len(rows_in)), (rows_in, cols_in)), shape=shape)
        self._press = sp.csr_matrix((vals_p, (rows_p, cols_p)), shape=shape)
        self._digits = sp.csr_matrix((vals_d, (rows_d, cols_d)), shape=(len(self.lights), row))
        self._phase_cap = np.asarray(cap_rows)
        self._offsets = offsets
        in_rows = [
            (i, lanes[lane]) for i, lt in enumerate(self.lights.values()) for lane in lt.in_lanes
        ]
        r, c = zip(*in_rows, strict=True) if in_rows else ((), ())
        self._agent_in = sp.csr_matrix(
            (np.ones(len(r)), (r, c)), shape=(len(self.lights), self._n_in)
        )

    # ---- the simulation -------------------------------------------------------
    def _sumo_args(self, seed: int) -> list[str]:
        args = ["-n", str(self.network.path), "--begin", str(self.begin), "--seed", str(seed)]
        if self.episode_routes:
            args += ["-r", ",".join(str(r) for r in self.episode_routes)]
        adds = [str(a) for a in self.additional_files]
        if self.signal_control == "actuated":
            adds.append(self._write_actuated())
        if adds:
            args += ["-a", ",".join(adds)]
        args += ["--no-step-log", "true", "--no-warnings", "true", "--duration-log.disable", "true"]
        if self.tripinfo_file is not None:
            args += ["--tripinfo-output", str(self.tripinfo_file)]
            args += ["--tripinfo-output.write-unfinished", "true"]
            if bk.writes_undeparted():
                args += ["--tripinfo-output.write-undeparted", "true"]
        return args + self.sumo_options

    def _write_actuated(self) -> str:
        """An additional file giving each agent light an actuated copy of its green phases."""
        if self._tmp is None:
            self._tmp = tempfile.TemporaryDirectory(prefix="mairl-sumo-")
        lines = ["<additional>"]
        for light in self.lights.values():
            lines.append(
                f'  <tlLogic id="{light.id}" programID="{ACTUATED_PROGRAM}" type="actuated">'
            )
            k = light.n_phases
            # A protocol without a minimum green (RESCO's) gives SUMO's actuated control 5 s.
            shortest = self.min_green or 5
            for i, state in enumerate(light.green_states):
                lines.append(
                    f'    <phase duration="{max(shortest, 5) + 10}" minDur="'
                    f'{shortest}" maxDur="60" state="{state}"/>'
                )
                yellow = light.yellow_state(i, (i + 1) % k)
                if self.yellow_time > 0 and yellow != state:
                    lines.append(f'    <phase duration="{self.yellow_time}" state="{yellow}"/>')
            lines.append("  </tlLogic>")
        lines.append("</additional>")
        path = Path(self._tmp.name) / "actuated.add.xml"
        path.write_text("\n".join(lines) + "\n")
        return str(path)

    def _start(self, seed: int) -> None:
        self._stop()
        self._sim = bk.start(self._sumo_args(seed), backend=self.backend, owner=self)
        if self.backend == "traci":
            # One round trip per step instead of two per lane per decision.
            tc = bk.traci_constants()
            variables = [tc.LAST_STEP_VEHICLE_NUMBER, tc.LAST_STEP_VEHICLE_HALTING_NUMBER]
            for j, lane in enumerate(self._lanes):
                self._sim.lane.subscribe(lane, variables if j < self._n_in else variables[:1])
            self._var_count, self._var_halt = variables
        for light in self.lights.values():
            if self.signal_control == "agents":
                self._sim.trafficlight.setRedYellowGreenState(light.id, light.green_states[0])
            elif self.signal_control == "actuated":
                self._sim.trafficlight.setProgram(light.id, ACTUATED_PROGRAM)

    def _stop(self) -> None:
        if self._sim is not None:
            sim, self._sim = self._sim, None
            bk.close(sim, backend=self.backend, owner=self)

    def close(self) -> None:
        """End the simulation (SUMO then writes the trip-info file)."""
        self._stop()
        self.agents = []

    def trip_measures(self) -> dict[str, float]:
        """The last episode's measures from its trip-info file (after :meth:`close`):
        :func:`~mairl.envs.sumo.measures.trip_measures`, plus ``resco_delay`` under a
        protocol with RESCO's scoring."""
        from mairl.envs.sumo import measures as ms

        if self.tripinfo_file is None:
            raise ValidationError("this env writes no trip info: create it with tripinfo_file=")
        if self._sim is not None:
            raise ValidationError("close() the episode first: SUMO writes trip info on close")
        trips = ms.read_tripinfo(self.tripinfo_file)
        out = ms.trip_measures(trips)
        if self.protocol.resco_scoring:
            schedule = ms.read_schedule(self.episode_routes)
            out["resco_delay"] = ms.resco_delay(trips, schedule, end=self.begin + self.horizon)
        return out

    def __del__(self) -> None:
        try:
            self._stop()
        except Exception:  # interpreter shutdown
            pass

    # ---- the ParallelEnv API ----------------------------------------------------
    def reset(
        self, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
        if seed is not None:
            self._rng = np.random.default_rng(seed)
        self.sumo_seed = int(self._rng.integers(2**31 - 1))
        if self.route_choices:
            pick = int(self._rng.integers(len(self.route_choices)))
            self.episode_routes = [self.route_choices[pick]]
        self._start(self.sumo_seed)
        if self._resco is not None:
            self._queues.reset()
        self.agents = list(self.possible_agents)
        # Per-light signal bookkeeping in plain lists: scalar access is on the hot path.
        n = len(self.possible_agents)
        self._phase = [0] * n
        self._target = [0] * n
        self._yellow_left = [0] * n  # seconds of yellow still to show
        self._switching: set[int] = set()  # lights now in yellow
        self._green_since = [self._time()] * n
        self._entered = self._exited = self._step_exited = 0
        self._phase_from_program()
        return self._observe()

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        if self._sim is None or not self.agents:
            raise ValidationError("step() called before reset() or after the episode ended")
        if self.signal_control == "agents" or actions:
            self._apply(actions, partial=self.signal_control != "agents")
        sim = self._sim
        exited_before = self._exited
        for _ in range(self.delta_time):
            sim.simulationStep()
            self._entered += sim.simulation.getDepartedNumber()
            self._exited += sim.simulation.getArrivedNumber()
            if self._switching:
                self._advance_yellow()
        if self.signal_control != "agents":
            self._phase_from_program()
        self._step_exited = self._exited - exited_before
        obs, infos = self._observe()
        rewards = {a: -float(infos[a]["agent_waiting"]) for a in self.agents}
        done = self._time() >= self.begin + self.horizon - 1e-9
        terminations = {a: False for a in self.agents}
        truncations = {a: done for a in self.agents}
        if done:
            self.agents = []
        return obs, rewards, terminations, truncations, infos

    def _time(self) -> float:
        return float(self._sim.simulation.getTime())

    def _apply(self, actions: dict[str, Any], *, partial: bool = False) -> None:
        """Take the agents' requests (``partial``: only some lights, the others left to SUMO)."""
        now = self._time()
        min_green = max(self.min_green, 1)
        for i, agent in enumerate(self.possible_agents):
            if partial and agent not in actions:
                continue
            if agent not in actions:
                raise ValidationError(f"actions lack agent {agent!r}; got keys {sorted(actions)}")
            action = actions[agent]
            n = self._n_phases[i]
            if isinstance(action, (bool, np.bool_)) or not (
                isinstance(action, (int, np.integer)) and 0 <= action < n
            ):
                raise ValidationError(
                    f"action of {agent!r} must be a phase in 0..{n - 1}; got {action!r}"
                )
            action = int(action)
            current = self._phase[i]
            if i in self._switching or action == current or now - self._green_since[i] < min_green:
                continue  # min green or a transition already under way: keep the current signal
            self._target[i] = action
            key = (i, current, action)
            state = self._yellow_cache.get(key)
            if state is None:
                state = self._yellow_cache[key] = self.lights[agent].yellow_state(current, action)
            no_yellow = state == self.lights[agent].green_states[current]
            if self.yellow_time == 0 or (no_yellow and not self.protocol.hold_without_yellow):
                self._set_green(i, action)  # no link loses its green: no yellow needed
            else:
                self._yellow_left[i] = self.yellow_time
                self._switching.add(i)
                if not no_yellow:  # else the current green stays up for the yellow slot
                    self._sim.trafficlight.setRedYellowGreenState(agent, state)

    def _advance_yellow(self) -> None:
        if not self._switching:
            return
        for i in list(self._switching):
            self._yellow_left[i] -= 1
            if self._yellow_left[i] == 0:
                self._switching.discard(i)
                self._set_green(i, self._target[i])

    def _set_green(self, i: int, phase: int) -> None:
        agent = self.possible_agents[i]
        if self.signal_control == "agents":
            self._sim.trafficlight.setRedYellowGreenState(
                agent, self.lights[agent].green_states[phase]
            )
        else:  # back to SUMO's program, at that green phase
            program, index = self._program_phase(agent, phase)
            tl = self._sim.trafficlight
            tl.setProgram(agent, program)
            tl.setPhase(agent, index)
            # SUMO's actuated logic may end a green it was put into at once: hold the
            # minimum green, as under the agents' control
            hold = max(self.min_green, 1)
            if tl.getNextSwitch(agent) - self._time() < hold:
                tl.setPhaseDuration(agent, hold)
        self._phase[i] = phase
        self._green_since[i] = self._time()

    def _program_phase(self, agent: str, phase: int) -> tuple[str, int]:
        """SUMO's program of ``agent`` and the index in it of green phase ``phase``."""
        light = self.lights[agent]
        program = ACTUATED_PROGRAM if self.signal_control == "actuated" else light.program_id
        key = (agent, program)
        if key not in self._program_index:
            logics = self._sim.trafficlight.getAllProgramLogics(agent)
            logic = next((g for g in logics if g.programID == program), None)
            states = [p.state for p in logic.phases] if logic is not None else []
            missing = [s for s in light.green_states if s not in states]
            if missing:
                raise ValidationError(
                    f"light {agent!r}: SUMO's program {program!r} lacks the green states {missing}"
                )
            self._program_index[key] = [states.index(s) for s in light.green_states]
        return program, self._program_index[key][phase]

    def _phase_from_program(self) -> None:
        # Under SUMO's own control, report the green phase shown (the last one during yellow).
        if self.signal_control == "agents":
            return
        now = self._time()
        for i, agent in enumerate(self.possible_agents):
            if i in self._switching:  # an exploratory switch under way: the env holds it
                continue
            state = self._sim.trafficlight.getRedYellowGreenState(agent)
            greens = self.lights[agent].green_states
            if state in greens:
                k = greens.index(state)
                if k != self._phase[i] or self._yellow_left[i]:
                    self._green_since[i] = now
                self._phase[i], self._yellow_left[i] = k, 0
            else:
                self._yellow_left[i] = 1

    def _lane_counts(self) -> tuple[np.ndarray, np.ndarray]:
        """Vehicles on every watched lane ``(n_lanes,)``; halted ones on the incoming lanes."""
        if self.backend == "traci":
            res = self._sim.lane.getAllSubscriptionResults()
            counts = [res[lane][self._var_count] for lane in self._lanes]
            halts = [res[lane][self._var_halt] for lane in self._lanes[: self._n_in]]
        else:  # in-process calls are cheap: ask only when a decision needs them
            lane = self._sim.lane
            counts = [lane.getLastStepVehicleNumber(x) for x in self._lanes]
            halts = [lane.getLastStepHaltingNumber(x) for x in self._lanes[: self._n_in]]
        return np.asarray(counts, dtype=np.float64), np.asarray(halts, dtype=np.float64)

    def _observe(self) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
        counts, halts = self._lane_counts()
        served = self._serve @ counts
        density = served / self._phase_cap
        wave = None
        if self._resco is None:
            pressure = self._press @ counts
        else:
            queue, near = self._queues.observe(self._sim)
            pressure = self._resco.pressure @ queue - self._resco.ties
            wave = self._resco.wave @ near - self._resco.ties
        levels = discretise(density, self.thresholds)
        states = (self._digits @ levels).astype(np.int64)
        waiting = self._agent_in @ halts
        served_int = served.astype(np.int64)
        queue = (self._serve[:, : self._n_in] @ halts) / self._phase_cap if self._raw else None
        now = self._time()
        obs: dict[str, Any] = {}
        infos: dict[str, dict[str, Any]] = {}
        totals = {
            "waiting": float(waiting.sum()),
            "entered": int(self._entered),
            "exited": int(self._exited),
            "throughput": int(self._step_exited),
            "in_network": int(self._sim.vehicle.getIDCount()),
            "time": now,
        }
        for i, agent in enumerate(self.possible_agents):
            lo, hi = self._offsets[i], self._offsets[i + 1]
            in_transition = bool(self._yellow_left[i] > 0)
            green_time = 0 if in_transition else round(now - self._green_since[i])
            if queue is None:
                obs[agent] = int(states[i])
            else:
                onehot = np.zeros(hi - lo)
                onehot[self._phase[i]] = 1.0
                ready = float(green_time >= self.min_green and not in_transition)
                vec = np.concatenate([onehot, [ready], density[lo:hi], queue[lo:hi]])
                obs[agent] = vec.astype(np.float32)
            infos[agent] = {
                "phase": int(self._phase[i]),
                "time_in_phase": green_time,
                "in_transition": in_transition,
                # a request now has no effect: yellow under way or the minimum green not served
                "blocked": in_transition or green_time < max(self.min_green, 1),
                "phase_counts": served_int[lo:hi],
                "phase_pressure": pressure[lo:hi],
                "phase_density": density[lo:hi],
                **({} if wave is None else {"phase_wave": wave[lo:hi]}),
                "agent_waiting": float(waiting[i]),
                "state": int(states[i]),
                **totals,
            }
        return obs, infos
