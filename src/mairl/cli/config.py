"""Configuration files and option parsing shared by the command line.

A TOML file given with ``--config FILE`` may set any option of any command.
Options are written with dashes or underscores (``theta-max`` or ``theta_max``):

.. code-block:: toml

    seed = 3            # top-level keys apply to every command that has the option
    grid = "2x2"

    [irl]               # a table per command; unknown keys there are an error
    regularizer = "l2"
    lam = 0.5

    [env]               # extra keyword arguments for the environment (demand etc.)
    arrival_rate = 0.2

Precedence: command-line flag > the command's table > top-level key > built-in default.
"""

from __future__ import annotations

import argparse
import math
import os
import sys
from collections.abc import Iterable, Mapping
from typing import Any

from mairl.errors import ValidationError

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

ENV_TABLE = "env"


MAX_CONFIG_BYTES = 1 << 20  # a config file is a few lines; a bigger one is no config


def load_toml(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Read a TOML file; raise ``ValidationError`` naming the file on any problem."""
    from mairl.data.paths import readable_file

    try:
        source = readable_file(path, "config file")
    except FileNotFoundError as exc:
        raise ValidationError(str(exc)) from None
    if source.stat().st_size > MAX_CONFIG_BYTES:
        raise ValidationError(f"config file {source} is over {MAX_CONFIG_BYTES} bytes")
    try:
        text = source.read_bytes().decode("utf-8")
    except UnicodeDecodeError as exc:
        raise ValidationError(
            f"config file {source} is not UTF-8 text (byte {exc.start}): not a TOML file?"
        ) from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValidationError(f"config file {source} is not valid TOML: {exc}") from None
    except RecursionError:  # arrays or tables nested thousands deep
        raise ValidationError(f"config file {source} nests values too deeply") from None


def parse_grid(text: str) -> tuple[int, int]:
    """``"2x2"`` -> ``(2, 2)``: rows x columns of intersections, each >= 1."""
    parts = str(text).lower().replace(" ", "").split("x")
    try:
        rows, cols = (int(p) for p in parts)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"grid must look like ROWSxCOLS, e.g. 2x2; got {text!r}"
        ) from None
    if rows < 1 or cols < 1:
        raise argparse.ArgumentTypeError(f"grid needs at least 1x1; got {text!r}")
    return rows, cols


def format_grid(grid: tuple[int, int]) -> str:
    return f"{grid[0]}x{grid[1]}"


def parse_int_list(text: str) -> list[int]:
    """``"1000,2000,4000"`` -> ``[1000, 2000, 4000]`` (positive integers)."""
    try:
        values = [int(p) for p in str(text).replace(" ", "").split(",") if p]
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"expected comma-separated integers, e.g. 1000,2000; got {text!r}"
        ) from None
    if not values or any(v < 1 for v in values):
        raise argparse.ArgumentTypeError(f"expected positive integers; got {text!r}")
    return values


def _literal(text: str) -> Any:
    # parse a value the way TOML would (numbers, booleans, quoted strings); else keep text
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def parse_assignments(items: Iterable[str]) -> dict[str, Any]:
    """``["rate=0.2", "name=x"]`` -> ``{"rate": 0.2, "name": "x"}`` (TOML literal values)."""
    out: dict[str, Any] = {}
    for item in items:
        key, sep, value = str(item).partition("=")
        if not sep or not key.strip():
            raise ValidationError(f"expected KEY=VALUE; got {item!r}")
        out[key.strip().replace("-", "_")] = _literal(value.strip())
    return out


def bounded(
    kind: type, *, low: float, strict: bool = False, high: float | None = None,
    strict_high: bool = False, allow_inf: bool = False,
) -> Any:  # fmt: skip
    """An argparse type: text -> ``kind`` (int or float) in ``[low, high]`` (``low`` excluded
    when ``strict``, ``high`` when ``strict_high``); floats must be finite (NaN is refused)
    unless ``allow_inf`` (``inf`` accepted, NaN still refused). The error names what was
    expected."""
    word = "an integer" if kind is int else "a number"
    if high is None:
        wanted = f"{word} {'>' if strict else '>='} {low}"
    else:
        wanted = f"{word} in {'(' if strict else '['}{low}, {high}{')' if strict_high else ']'}"
    if allow_inf:
        wanted += " or inf"

    def parse(text: str) -> Any:
        try:
            value = kind(str(text).strip())
        except (ValueError, OverflowError):
            raise argparse.ArgumentTypeError(f"expected {wanted}; got {text!r}") from None
        ok = value > low if strict else value >= low
        if high is not None:
            ok = ok and (value < high if strict_high else value <= high)
        if not ok or not (math.isfinite(value) or (allow_inf and value == math.inf)):
            raise argparse.ArgumentTypeError(f"expected {wanted}; got {value}")
        return value

    return parse


positive_int = bounded(int, low=1)
nonnegative_int = bounded(int, low=0)
positive_float = bounded(float, low=0, strict=True)
nonnegative_float = bounded(float, low=0)
nonnegative_float_or_inf = bounded(float, low=0, allow_inf=True)
positive_float_or_inf = bounded(float, low=0, strict=True, allow_inf=True)
probability = bounded(float, low=0, high=1)
open_unit = bounded(float, low=0, strict=True, high=1, strict_high=True)
# seeds also reach SUMO (a C int) and NumPy's uint64 streams: keep them to 31 bits
seed_int = bounded(int, low=0, high=2**31 - 1)


def _convert(action: argparse.Action, key: str, value: Any, where: str) -> Any:
    """Turn a TOML value into what the command line would have produced."""
    if isinstance(action, (argparse._StoreTrueAction, argparse._StoreFalseAction)):
        if not isinstance(value, bool):
            raise ValidationError(f"{where}: option {key!r} must be true or false; got {value!r}")
        return value if isinstance(action, argparse._StoreTrueAction) else not value
    many = action.nargs in ("*", "+") or isinstance(action, argparse._AppendAction)
    items = value if isinstance(value, list) else [value]
    if not many and isinstance(value, list):
        # a TOML list for a comma-list option (e.g. examples = [1000, 2000])
        items = [",".join(str(v) for v in value)]
    converted = []
    for item in items:
        if isinstance(item, (dict, list)):
            raise ValidationError(f"{where}: option {key!r} cannot be a table; got {item!r}")
        text = str(item).lower() if isinstance(item, bool) else str(item)
        try:
            conv = action.type(text) if callable(action.type) else text
        except (argparse.ArgumentTypeError, ValueError, TypeError) as exc:
            raise ValidationError(f"{where}: option {key!r}: {exc}") from None
        if action.choices is not None and conv not in action.choices:
            raise ValidationError(
                f"{where}: option {key!r} must be one of {list(action.choices)}; got {item!r}"
            )
        converted.append(conv)
    return converted if many else converted[0]


def apply_config(
    parser: argparse.ArgumentParser,
    config: Mapping[str, Any],
    *,
    command: str,
    source: str = "config",
    known: set[str] | None = None,
    commands: set[str] | None = None,
) -> dict[str, Any]:
    """Set ``parser`` defaults from a loaded TOML config for ``command``.

    Returns the ``[env]`` table (extra environment options). Unknown keys in the
    command's own table raise ``ValidationError``; top-level keys the command does
    not have are ignored when they are options of another command (``known``: every
    command's option names, underscores), and refused when no command has them; so is
    a table that names no command (``commands``) and is not ``[env]``.
    """
    actions = {a.dest: a for a in parser._actions if a.dest not in ("help", "config")}
    by_flag = {}
    for a in parser._actions:
        for flag in a.option_strings:
            by_flag[flag.lstrip("-").replace("-", "_")] = a
    defaults: dict[str, Any] = {}

    def take(table: Mapping[str, Any], strict: bool, where: str) -> None:
        for raw_key, value in table.items():
            key = raw_key.replace("-", "_")
            action = by_flag.get(key) or actions.get(key)
            if action is None or action.dest in ("help", "config"):
                if strict:
                    known = sorted(k for k in by_flag if k not in ("help", "config"))
                    raise ValidationError(
                        f"{where}: unknown option {raw_key!r} for 'mairl {command}'; "
                        f"known options: {', '.join(known)}"
                    )
                continue
            defaults[action.dest] = _convert(action, raw_key, value, where)

    top = {k: v for k, v in config.items() if not isinstance(v, dict)}
    if known is not None:
        typos = sorted(k for k in top if k.replace("-", "_") not in known and k != ENV_TABLE
                       and k not in (commands or ()))  # fmt: skip
        if typos:
            raise ValidationError(f"{source}: unknown option {typos[0]!r}: no command has it")
        for key in top:
            if key in (commands or ()):
                raise ValidationError(f"{source}: [{key}] must be a table; got {top[key]!r}")
    tables = sorted(k for k, v in config.items() if isinstance(v, dict) and k != ENV_TABLE)
    if commands is not None:
        unknown = [k for k in tables if k not in commands]
        if unknown:
            raise ValidationError(
                f"{source}: unknown table [{unknown[0]}]; tables are [env] and the commands "
                f"{sorted(commands)}"
            )
    take(top, False, source)
    section = config.get(command, {})
    if not isinstance(section, dict):
        raise ValidationError(f"{source}: [{command}] must be a table; got {section!r}")
    take(section, True, f"{source} [{command}]")
    parser.set_defaults(**defaults)
    env = config.get(ENV_TABLE, {})
    if not isinstance(env, dict):
        raise ValidationError(f"{source}: [{ENV_TABLE}] must be a table; got {env!r}")
    return dict(env)
