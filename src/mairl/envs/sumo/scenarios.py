"""Named SUMO scenarios: the paper's 2 x 2 grid with highway ramps, and the RESCO networks.

``grid2x2`` is generated with SUMO's own tools on demand into a cache folder
(``$MAIRL_CACHE/sumo`` or ``~/.cache/mairl/sumo``): ``netgenerate`` builds a 2 x 2
signalised grid, a ``<flow>`` file gives every origin-destination pair of the
fringe a Poisson-like rate (heavier to and from the highway ramps north of S1 and
south of S4), and ``duarouter`` turns the flows into routed ``.rou.xml``. The
files depend only on the parameters and the seed, which name the cache entry.

The RESCO benchmark networks (grid4x4, arterial4x4, cologne1/3/8,
ingolstadt1/7/21) are read from the data files shipped in the ``sumo-rl`` wheel,
without importing its environment, and run under RESCO's protocol by default
(:mod:`mairl.envs.sumo.protocols`). RESCO draws a route file per episode on grid4x4 and
arterial4x4 (``<name>_<k>.rou.xml``); sumo-rl ships only the first, and a folder holding
more of them can be named with ``routes_dir`` or ``$MAIRL_RESCO_ROUTES``.
"""

from __future__ import annotations

import hashlib
import importlib.util
import json
import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from mairl.envs.sumo.backend import INSTALL_HINT, SumoError, SumoNotInstalledError, sumo_tool
from mairl.errors import ValidationError

RESCO_NAMES = (
    "grid4x4",
    "arterial4x4",
    "cologne1",
    "cologne3",
    "cologne8",
    "ingolstadt1",
    "ingolstadt7",
    "ingolstadt21",
)
GENERATED_NAMES = ("grid2x2",)
# The paper numbers the 2 x 2 grid row by row from the top; netgenerate names
# junctions by column letter and row number from the bottom.
PAPER_NAMES = {"S1": "A1", "S2": "B1", "S3": "A0", "S4": "B0"}
HIGHWAY_LIGHTS = ("A1", "B0")
# Phases of the generated lights, in program order: 1 north-south through, 2 its
# protected lefts, 3 east-west through, 4 its protected lefts. The experts serve the
# most crowded phase, through traffic first; the highway lights put north-south first.


def priority_list_text(order: list[int] | tuple[int, ...]) -> str:
    """The expert "serve the most crowded phase, in this priority order", as decision-list
    text (:mod:`mairl.controllers.parser`): every phase at ``H`` in ``order``, then every
    phase at ``M``, else the first; ``order`` is 0-based."""
    if not order or len(set(order)) != len(order) or min(order) < 0:
        raise ValidationError(f"order must list distinct 0-based phases; got {order!r}")
    branches = [f"c{p + 1}={lv} then {p + 1}" for lv in ("H", "M") for p in order]
    return "if " + "; elif ".join(branches) + f"; else {order[0] + 1}"


HIGHWAY_EXPERT = priority_list_text([0, 2, 1, 3])
SURFACE_EXPERT = priority_list_text([2, 0, 3, 1])


@dataclass(frozen=True)
class Scenario:
    """Files and defaults of one scenario; ``env_kwargs()`` feeds :class:`SumoTrafficEnv`.

    ``experts``: light -> decision-list text of the scenario's expert (lights not
    listed use :func:`priority_list_text` in program order).
    ``protocol``: the env's protocol name; ``route_choices``: route files one of which each
    episode draws (empty: always ``route_files``).
    """

    name: str
    net_file: Path
    route_files: tuple[Path, ...]
    begin: float = 0.0
    horizon: int = 3600
    highway_lights: tuple[str, ...] = ()
    meta: dict[str, Any] = field(default_factory=dict)
    experts: dict[str, str] = field(default_factory=dict)
    protocol: str = "mairl"
    route_choices: tuple[Path, ...] = ()

    def env_kwargs(self) -> dict[str, Any]:
        out: dict[str, Any] = {
            "net_file": self.net_file,
            "route_files": self.route_files,
            "begin": self.begin,
            "horizon": self.horizon,
            "protocol": self.protocol,
        }
        if self.route_choices:
            out["route_choices"] = self.route_choices
        return out


def scenario_names() -> tuple[str, ...]:
    return GENERATED_NAMES + RESCO_NAMES


def get_scenario(name: str, *, seed: int = 0, cache_dir: str | Path | None = None) -> Scenario:
    """A scenario by name: ``"grid2x2"`` (generated for ``seed``) or a RESCO network."""
    if name == "grid2x2":
        return grid2x2(seed=seed, cache_dir=cache_dir)
    if name in RESCO_NAMES:
        return resco(name)
    raise ValidationError(f"unknown SUMO scenario {name!r}; known: {list(scenario_names())}")


# ---- RESCO ----------------------------------------------------------------------
def resco_folder() -> Path:
    """``sumo_rl/nets/RESCO`` inside the installed sumo-rl (found without importing it)."""
    spec = importlib.util.find_spec("sumo_rl")
    if spec is None or not spec.submodule_search_locations:
        raise SumoNotInstalledError(f"the RESCO networks come with sumo-rl; {INSTALL_HINT}")
    folder = Path(next(iter(spec.submodule_search_locations))) / "nets" / "RESCO"
    if not folder.is_dir():
        raise SumoNotInstalledError(f"sumo-rl has no nets/RESCO folder at {folder}; {INSTALL_HINT}")
    return folder


def resco(name: str, *, routes_dir: str | Path | None = None) -> Scenario:
    """A RESCO network under RESCO's protocol: its route file from the ``.sumocfg``, RESCO's
    window and, on the networks where RESCO draws one per episode, every
    ``<name>_<k>.rou.xml`` found beside it or in ``routes_dir`` (default
    ``$MAIRL_RESCO_ROUTES``) as the route choices."""
    from mairl.envs.sumo.network import read_sumocfg
    from mairl.envs.sumo.protocols import RESCO_WINDOWS

    if name not in RESCO_NAMES:
        raise ValidationError(f"unknown RESCO network {name!r}; known: {list(RESCO_NAMES)}")
    folder = resco_folder() / name
    cfg = read_sumocfg(folder / f"{name}.sumocfg")
    begin, end = RESCO_WINDOWS[name]
    extra = routes_dir if routes_dir is not None else os.environ.get("MAIRL_RESCO_ROUTES")
    choices = route_choices(name, [folder] + ([Path(extra)] if extra else []))
    return Scenario(
        name,
        cfg.net_file,
        cfg.route_files,
        begin,
        int(end - begin),
        protocol="resco",
        route_choices=choices if name in RESCO_ROUTE_DRAWS else (),
    )


# The networks whose RESCO runs load ``<name>_<episode>.rou.xml``.
RESCO_ROUTE_DRAWS = ("grid4x4", "arterial4x4")


def route_choices(name: str, folders: list[Path]) -> tuple[Path, ...]:
    """Every ``<name>_<k>.rou.xml`` in ``folders``, by ``k`` (a name found twice: the first)."""
    pattern = re.compile(rf"{re.escape(name)}_(\d+)\.rou\.xml")
    found: dict[int, Path] = {}
    for folder in folders:
        if not folder.is_dir():
            raise ValidationError(f"route folder not found: {str(folder)!r}")
        for path in folder.iterdir():
            match = pattern.fullmatch(path.name)
            if match:
                found.setdefault(int(match.group(1)), path.resolve())
    return tuple(found[k] for k in sorted(found))


# ---- the generated 2 x 2 grid ---------------------------------------------------------
def cache_root(cache_dir: str | Path | None = None) -> Path:
    if cache_dir is not None:
        return Path(cache_dir)
    base = os.environ.get("MAIRL_CACHE") or Path.home() / ".cache" / "mairl"
    return Path(base) / "sumo"


def _run(cmd: list[str], what: str) -> None:
    done = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if done.returncode != 0:
        raise SumoError(f"{what} failed (exit {done.returncode}): {done.stderr.strip()[-800:]}")


def grid2x2(
    *,
    seed: int = 0,
    cache_dir: str | Path | None = None,
    horizon: int = 1800,
    link_length: float = 200.0,
    base_rate: float = 0.04,
    ramp_rate: float = 0.16,
) -> Scenario:
    """The paper's 2 x 2 grid; ``base_rate`` / ``ramp_rate``: vehicles per second entering at
    an ordinary fringe road / at each of the two highway ramps (split over destinations)."""
    for key, value in (("link_length", link_length), ("base_rate", base_rate), ("ramp", ramp_rate)):
        if not np.isfinite(value) or value <= 0:
            raise ValidationError(f"{key} must be a positive number; got {value!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValidationError(f"seed must be a non-negative integer; got {seed!r}")
    params = {
        "v": 1,
        "seed": int(seed),
        "horizon": int(horizon),
        "length": float(link_length),
        "base": float(base_rate),
        "ramp": float(ramp_rate),
    }
    key = hashlib.sha256(json.dumps(params, sort_keys=True).encode()).hexdigest()[:12]
    folder = cache_root(cache_dir) / f"grid2x2-{key}"
    net, routes = folder / "grid2x2.net.xml", folder / "grid2x2.rou.xml"
    if not (net.is_file() and routes.is_file()):
        _generate_grid2x2(folder, params)
    return Scenario(
        "grid2x2",
        net,
        (routes,),
        0.0,
        int(horizon),
        HIGHWAY_LIGHTS,
        meta={"params": params, "paper_names": dict(PAPER_NAMES)},
        experts={
            a: HIGHWAY_EXPERT if a in HIGHWAY_LIGHTS else SURFACE_EXPERT
            for a in ("A0", "A1", "B0", "B1")
        },
    )


def _fringe() -> tuple[list[tuple[str, str]], list[tuple[str, str]]]:
    """(edge, fringe node) pairs entering and leaving the 2 x 2 grid."""
    attach = {
        "left0": "A0",
        "left1": "A1",
        "right0": "B0",
        "right1": "B1",
        "bottom0": "A0",
        "bottom1": "B0",
        "top0": "A1",
        "top1": "B1",
    }
    entries = [(f"{f}{j}", f) for f, j in attach.items()]
    exits = [(f"{j}{f}", f) for f, j in attach.items()]
    return entries, exits


def flows_xml(params: dict[str, Any]) -> str:
    """The ``<flow>`` demand of the 2 x 2 grid (deterministic given ``params['seed']``)."""
    rng = np.random.default_rng(params["seed"])
    entries, exits = _fringe()
    ramps = {"top0", "bottom1"}  # north of S1 (A1) and south of S4 (B0)
    lines = ["<routes>", '  <vType id="car" length="5" minGap="2.5" maxSpeed="13.89"/>']
    for edge_in, node_in in entries:
        targets = [(e, n) for e, n in exits if n != node_in]
        # Random destination shares (seeded), with traffic to the ramps weighted up.
        weights = rng.dirichlet(np.full(len(targets), 4.0))
        weights *= np.array([3.0 if n in ramps else 1.0 for _, n in targets])
        weights /= weights.sum()
        rate = params["ramp"] if node_in in ramps else params["base"]
        for (edge_out, _), share in zip(targets, weights, strict=True):
            p = min(1.0, rate * share)
            lines.append(
                f'  <flow id="{edge_in}-{edge_out}" type="car" begin="0" end="{params["horizon"]}"'
                f' from="{edge_in}" to="{edge_out}" probability="{p:.6f}" departLane="best"'
                ' departSpeed="max"/>'
            )
    lines.append("</routes>")
    return "\n".join(lines) + "\n"


def _generate_grid2x2(folder: Path, params: dict[str, Any]) -> None:
    folder.parent.mkdir(parents=True, exist_ok=True)
    work = Path(tempfile.mkdtemp(prefix=folder.name + ".", dir=folder.parent))
    try:
        net = work / "grid2x2.net.xml"
        _run(
            [
                sumo_tool("netgenerate"),
                "--grid",
                "--grid.x-number",
                "2",
                "--grid.y-number",
                "2",
                "--grid.length",
                str(params["length"]),
                "--grid.attach-length",
                str(params["length"]),
                "-L",
                "2",
                "--turn-lanes",
                "1",
                "--turn-lanes.length",
                "60",
                "--no-turnarounds",
                "--default-junction-type",
                "priority",
                "--tls.set",
                "A0,A1,B0,B1",
                "--tls.default-type",
                "static",
                "--seed",
                str(params["seed"]),
                "--no-warnings",
                "-o",
                str(net),
            ],
            "netgenerate",
        )
        flows = work / "grid2x2.flows.xml"
        flows.write_text(flows_xml(params))
        _run(
            [
                sumo_tool("duarouter"),
                "-n",
                str(net),
                "-r",
                str(flows),
                "--seed",
                str(params["seed"]),
                "--no-step-log",
                "--no-warnings",
                "-o",
                str(work / "grid2x2.rou.xml"),
            ],
            "duarouter",
        )
        (work / "params.json").write_text(json.dumps(params, indent=2))
        (work / "grid2x2.rou.alt.xml").unlink(missing_ok=True)
        try:
            os.replace(work, folder)  # atomic: a reader sees all files or none
        except OSError:
            if not (folder / "grid2x2.rou.xml").is_file():
                raise  # someone else finished it first otherwise
    finally:
        if work.exists():
            shutil.rmtree(work, ignore_errors=True)
