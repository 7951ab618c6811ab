"""What every command shares: option helpers, the simulator options, executor sessions.

The simulator is chosen here, once (:func:`simulator_from`): commands take the
:class:`~mairl.simulators.Simulator` it returns and never ask which one it is.
"""

from __future__ import annotations

import argparse
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from mairl.cli.config import (  # noqa: F401 (the number types, for the commands)
    nonnegative_float,
    nonnegative_int,
    parse_assignments,
    parse_grid,
    positive_int,
    probability,
    seed_int,
)
from mairl.errors import ValidationError

EXECUTORS = ["serial", "process", "ray"]
SIMULATORS = ["builtin", "sumo"]
REGULARIZERS = ["l1", "l2", "linf", "l1+linf"]


def opt(p: argparse.ArgumentParser, flag: str, kind: Any, default: Any, text: str,
        **kwargs: Any) -> None:  # fmt: skip
    """One option; ``kind`` is a type function or a list of choices; the default is shown."""
    hidden = default is None or default is False or default == []  # (0 == False: no `in`)
    shown = "" if hidden else f" (default {default})"
    if isinstance(kind, list):
        kwargs["choices"] = kind
    elif kind is not None:
        kwargs["type"] = kind
    flags = [flag, *kwargs.pop("aliases", [])]
    p.add_argument(*flags, default=default, help=text + shown, **kwargs)


def add_common(p: argparse.ArgumentParser) -> None:
    """``--config``, ``--seed``, ``--no-progress`` and ``--debug`` (every command has them)."""
    p.add_argument("--config", metavar="FILE", help="TOML file with option values")
    opt(p, "--seed", seed_int, 0, "random seed")
    p.add_argument("--no-progress", action="store_true", help="hide progress bars")
    p.add_argument("--debug", action="store_true", help="show the Python traceback of an error")


def add_expert(p: argparse.ArgumentParser) -> None:
    """``--expert NAME|FILE``: who demonstrates (``Demonstrator`` of mairl.experiments)."""
    opt(p, "--expert", str, "paper", "the demonstrator: paper (the simulator's decision lists), "
        "fixed-time, max-pressure, actuated (SUMO only) or a decision-list file (one list, or "
        "sections [AGENT] ...; see docs/guide/experts.md)", metavar="NAME|FILE")  # fmt: skip


def input_file(what: str) -> Any:
    """An argparse type: a path that names a regular, readable file (checked at once)."""
    from mairl.data.paths import readable_file

    def parse(text: str) -> str:
        try:
            readable_file(text, what)
        except (ValidationError, FileNotFoundError) as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
        return text

    return parse


def output_file(what: str, suffixes: list[str] | None = None) -> Any:
    """An argparse type: a path a file can be written to (not a folder, known suffix)."""
    from mairl.data.paths import writable_file

    def parse(text: str) -> str:
        try:
            writable_file(text, what, suffixes=suffixes)
        except ValidationError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
        return text

    return parse


def output_folder(what: str) -> Any:
    """An argparse type: a path that is, or can be made, a writable folder."""
    from mairl.data.paths import writable_folder

    def parse(text: str) -> str:
        try:
            writable_folder(text, what)
        except ValidationError as exc:
            raise argparse.ArgumentTypeError(str(exc)) from None
        return text

    return parse


def add_simulator(p: argparse.ArgumentParser) -> None:
    """The options that choose and configure the simulator."""
    opt(p, "--simulator", SIMULATORS, "builtin", "the traffic simulator (sumo: the sumo extra)",
        aliases=["--backend"])  # fmt: skip
    opt(p, "--grid", parse_grid, None, "built-in grid: rows x columns of intersections "
        "(default 2x2)", metavar="RxC")  # fmt: skip
    opt(p, "--scenario", None, None, "SUMO scenario: grid2x2 or a RESCO network "
        "(default grid2x2)")  # fmt: skip
    p.add_argument(
        "--env", action="append", default=[], metavar="KEY=VALUE",
        help="simulator option, e.g. --env arrival_rate=0.08 (built-in) or --env "
        "delta_time=10 (SUMO); repeatable; also the [env] table of --config",
    )  # fmt: skip
    opt(p, "--decision-interval", positive_int, None, "seconds between the signals' "
        "decisions, the phase held in between (default on the built-in grid 1, as in the "
        "paper, but 5 for reproduce's recommended form; SUMO: the scenario's protocol, "
        "5 or 10)")  # fmt: skip
    opt(p, "--green-time", nonnegative_int, None, "built-in grid: steps per phase of the "
        "fixed-time baseline (default 10; SUMO's runs the network's own program)")  # fmt: skip
    opt(p, "--min-green", nonnegative_int, None, "minimum green in seconds: the built-in "
        "max-pressure's hold (default 5), SUMO's signals' (default 10)")  # fmt: skip


# built-in grid options the command line sets itself (the pipeline reads state indices)
COMMAND_SET = {"observation": "the pipeline reads state indices", "rows": "use --grid",
               "cols": "use --grid", "seed": "use --seed"}  # fmt: skip


def env_options(args: argparse.Namespace) -> dict[str, Any]:
    options = dict(getattr(args, "env_config", {}) or {})
    options.update(parse_assignments(getattr(args, "env", []) or []))
    return options


def _check_grid_options(grid: tuple[int, int], options: dict[str, Any]) -> None:
    """Every built-in grid option checked now (names, types, ranges, memory), not when the
    first environment is made."""
    from mairl.envs.traffic.config import make_config

    for key in sorted(options):
        if key in COMMAND_SET:
            raise ValidationError(f"--env {key}: set by the command ({COMMAND_SET[key]})")
    try:
        make_config(*grid, **options)
    except TypeError as exc:  # a value of the wrong type: the config names it
        raise ValidationError(f"--env: {exc}") from None
    except ValidationError as exc:
        raise ValidationError(f"--env / --grid: {exc}") from None


def simulator_from(args: argparse.Namespace) -> Any:
    """The :class:`~mairl.simulators.Simulator` the options describe (the one place where
    the two simulators' options differ)."""
    from mairl.simulators import make_simulator

    options = env_options(args)
    if args.simulator == "sumo":
        if args.grid is not None:
            raise ValidationError("--grid is for the built-in grid; SUMO takes --scenario NAME")
        if args.green_time is not None:
            raise ValidationError(
                "--green-time is for the built-in grid: SUMO's fixed-time baseline runs the "
                "network's own program"
            )
        if args.min_green is not None:
            options["min_green"] = args.min_green
        if args.decision_interval is not None:
            options["delta_time"] = args.decision_interval
        return make_simulator("sumo", scenario=args.scenario or "grid2x2", options=options,
                              seed=args.seed)  # fmt: skip
    if args.scenario is not None:
        raise ValidationError("--scenario needs --simulator sumo")
    if args.decision_interval is not None:
        options["decision_interval"] = args.decision_interval
    _check_grid_options(args.grid or (2, 2), options)
    return make_simulator(
        "builtin", grid=args.grid or (2, 2), options=options,
        green_time=10 if args.green_time is None else args.green_time,
        min_green=5 if args.min_green is None else args.min_green,
    )  # fmt: skip


def progress(args: argparse.Namespace) -> bool:
    return not getattr(args, "no_progress", False)


def write_result(path: str | None, result: Any, what: str) -> None:
    """Write ``result`` as JSON to ``path`` (atomically), when given."""
    if path:
        from mairl.data import write_json

        write_json(path, result)
        print(f"{what} written to {path}")


def add_executor(p: argparse.ArgumentParser, text: str) -> None:
    opt(p, "--executor", EXECUTORS, None, text + " (default serial)")
    opt(p, "--ray-address", None, None, "Ray cluster to join with --executor ray "
        "(default RAY_ADDRESS, else a local Ray)", metavar="ADDR")  # fmt: skip


@contextmanager
def executor_session(args: argparse.Namespace) -> Iterator[None]:
    """With ``--executor ray``, join (``--ray-address`` / ``RAY_ADDRESS``) or start Ray once
    for the whole command; every parallel step then reuses it instead of starting its own."""
    if getattr(args, "executor", None) != "ray":
        yield
        return
    from mairl.parallel import get_executor

    with get_executor("ray", address=args.ray_address) as ray_executor:
        ray_executor.start()  # type: ignore[attr-defined]
        yield
