"""Turn a SUMO run's signal states, recorded through TraCI, into a demonstration table.

A traffic engineer's controller is often something mairl cannot run: a deployed actuated
program, a vendor's adaptive system in SUMO, a recorded day. What mairl needs from it is,
per traffic light and decision, the state before, the green phase chosen and the state
after, in the demonstration table's minimal form (``agent, state, action, next_state``;
here also ``episode`` and ``step``). This example does it in two parts:

1. :func:`record` runs SUMO through TraCI (or libsumo, which has the same API) and logs,
   every ``every`` seconds, each light's signal string and the vehicles on its incoming
   lanes: the raw log, one JSON object per light and decision time;
2. :func:`to_rows` turns that log into table rows with mairl's state code: per green phase
   of the light, the vehicles on the lanes it serves over their bumper-to-bumper capacity,
   cut into L/M/H at ``thresholds`` (the first phase the most significant base-3 digit);
   the action is the green the light shows at the end of the interval (during a yellow,
   the green before it).

With the same SUMO command, thresholds and interval, the rows are the ones
``mairl demonstrate --simulator sumo --expert fixed-time --epsilon 0`` records (tested).

Run it on your network (SUMO installed, e.g. ``pip install eclipse-sumo``)::

    python examples/sumo_signal_log.py --net my.net.xml --routes my.rou.xml \\
        --seconds 3600 --out log.csv
    mairl irl --demos log.csv --n-states ... --out rewards.npz

A CSV has no metadata, so give ``mairl irl`` the sizes when the lights differ (``3^K``
states and K actions of a light with K green phases; the script prints them).
"""

from __future__ import annotations

import argparse
import csv
import json
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mairl.envs.sumo.network import read_network
from mairl.envs.traffic.state_codec import discretise, encode_levels

THRESHOLDS = (0.1, 0.3)  # the density levels mairl's SUMO environment uses by default


def record(
    traci: Any,
    command: Sequence[str],
    *,
    lanes: Mapping[str, Sequence[str]],
    seconds: int,
    every: int,
) -> list[dict[str, Any]]:
    """Run ``command`` (the SUMO binary and its options) through the TraCI module ``traci``
    for ``seconds`` and log, at the start and after every ``every`` seconds, the signal
    string of each light of ``lanes`` (light -> its incoming lanes) and the vehicles on
    those lanes."""
    traci.start(list(command))
    try:
        log = []
        for decision in range(seconds // every + 1):
            if decision:
                for _ in range(every):
                    traci.simulationStep()
            time = traci.simulation.getTime()
            for tls, incoming in lanes.items():
                log.append({
                    "time": time, "tls": tls,
                    "signal": traci.trafficlight.getRedYellowGreenState(tls),
                    "vehicles": {x: traci.lane.getLastStepVehicleNumber(x) for x in incoming},
                })  # fmt: skip
        return log
    finally:
        traci.close()


def to_rows(
    log: Iterable[dict[str, Any]],
    net_file: str | Path,
    *,
    thresholds: tuple[float, float] = THRESHOLDS,
) -> list[dict[str, Any]]:
    """The raw log -> rows ``episode, step, agent, state, action, next_state`` (one run:
    episode 0), lights in the log's order, decisions in time order."""
    network = read_network(net_file)
    by_light: dict[str, list[dict[str, Any]]] = {}
    for entry in sorted(log, key=lambda e: e["time"]):
        by_light.setdefault(entry["tls"], []).append(entry)
    rows = []
    for tls, entries in by_light.items():
        light = network.lights[tls]
        capacity = [max(1.0, sum(network.lane_capacity(x) for x in lanes))
                    for lanes in light.phase_in_lanes]  # fmt: skip
        states = []
        for entry in entries:
            served = [sum(entry["vehicles"].get(x, 0) for x in lanes)
                      for lanes in light.phase_in_lanes]  # fmt: skip
            levels = discretise(np.asarray(served) / np.asarray(capacity), thresholds)
            states.append(int(encode_levels(levels)))
        shown, phase = [], 0  # a light starts in its first green
        for entry in entries:
            if entry["signal"] in light.green_states:  # else a yellow: the green before it
                phase = light.green_states.index(entry["signal"])
            shown.append(phase)
        for step in range(len(entries) - 1):
            rows.append({"episode": 0, "step": step, "agent": tls, "state": states[step],
                         "action": shown[step + 1], "next_state": states[step + 1]})  # fmt: skip
    return rows


def write_rows(rows: Sequence[dict[str, Any]], path: str | Path) -> Path:
    """The rows as a CSV demonstration table."""
    target = Path(path)
    with target.open("w", newline="") as handle:
        writer = csv.DictWriter(handle, ["episode", "step", "agent", "state", "action",
                                         "next_state"])  # fmt: skip
        writer.writeheader()
        writer.writerows(rows)
    return target


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--net", required=True, help="the .net.xml")
    parser.add_argument("--routes", required=True, help="route file(s), comma separated")
    parser.add_argument("--seconds", type=int, default=3600)
    parser.add_argument("--every", type=int, default=5, help="seconds between decisions")
    parser.add_argument("--seed", type=int, default=0, help="SUMO's --seed")
    parser.add_argument("--out", default="log.csv", help="the demonstration table (CSV)")
    parser.add_argument("--raw", default=None, help="also write the raw log (JSON lines)")
    args = parser.parse_args(argv)
    import traci  # SUMO's Python client (or: import libsumo as traci)
    from sumolib import checkBinary

    network = read_network(args.net)
    lights = sorted(network.lights)
    command = [checkBinary("sumo"), "-n", args.net, "-r", args.routes, "--seed", str(args.seed),
               "--no-step-log", "true"]  # fmt: skip
    lanes = {t: network.lights[t].in_lanes for t in lights}
    log = record(traci, command, lanes=lanes, seconds=args.seconds, every=args.every)
    if args.raw:
        Path(args.raw).write_text("".join(json.dumps(e) + "\n" for e in log))
    write_rows(to_rows(log, args.net), args.out)
    sizes = {t: network.lights[t].n_phases for t in lights}
    print(f"{args.out}: {len(log) - len(lights)} rows; green phases per light {sizes}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
