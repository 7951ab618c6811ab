"""Demonstration files: Parquet (written and read) and CSV (written and imported), atomically.

The schema and its validation are in :mod:`mairl.data.demonstrations`.
"""

from __future__ import annotations

import os
from pathlib import Path

import pyarrow as pa

from mairl.data.atomic import atomic_path
from mairl.data.demonstrations import Demonstrations, Sizes, validate_table
from mairl.data.paths import readable_file
from mairl.errors import ValidationError

# what pyarrow raises on a damaged or foreign file (every Arrow error, I/O, decoding)
ARROW_ERRORS = (pa.ArrowException, OSError, ValueError, MemoryError)


def write_demonstrations(path: str | os.PathLike[str], demos: Demonstrations) -> Path:
    """Write ``demos`` to ``path`` atomically: Parquet, or CSV if the name ends in ``.csv``."""
    target = Path(path)
    table = demos.to_table()
    with atomic_path(target) as tmp:
        if target.suffix.lower() == ".csv":
            import pyarrow.csv as pacsv

            pacsv.write_csv(table, tmp)
        else:
            import pyarrow.parquet as pq

            pq.write_table(table, tmp)
    return target


def read_demonstrations(
    path: str | os.PathLike[str], *, n_states: Sizes | None = None, n_actions: Sizes | None = None
) -> Demonstrations:
    """Read and validate a Parquet or CSV (``.csv``) demonstration file.

    Raises ``ValidationError`` for an empty, unreadable or invalid file, naming the
    first bad row and column; ``FileNotFoundError`` if ``path`` does not exist.
    """
    source = readable_file(path, "demonstration file")
    if source.stat().st_size == 0:
        raise ValidationError(f"{source} is empty")
    if source.suffix.lower() == ".csv":
        return read_csv(source, n_states=n_states, n_actions=n_actions)
    import pyarrow.parquet as pq

    try:
        table = pq.read_table(source)
    except ARROW_ERRORS as exc:
        raise ValidationError(f"{source} is not a readable Parquet file: {exc}") from None
    try:
        return validate_table(table, n_states=n_states, n_actions=n_actions)
    except ValidationError as exc:
        raise ValidationError(f"{source}: {exc}") from exc


def read_csv(
    path: str | os.PathLike[str], *, n_states: Sizes | None = None, n_actions: Sizes | None = None
) -> Demonstrations:
    """Import a CSV log with a header row in the schema above (see module docstring)."""
    import pyarrow.csv as pacsv

    source = readable_file(path, "demonstration file")
    if source.stat().st_size == 0:
        raise ValidationError(f"{source} is empty")
    # agent and source stay text even when they look numeric
    convert = pacsv.ConvertOptions(column_types={"agent": pa.string(), "source": pa.string()})
    try:
        table = pacsv.read_csv(source, convert_options=convert)
    except ARROW_ERRORS as exc:
        reason = " ".join(str(exc).split())  # Arrow's messages may span lines
        raise ValidationError(f"{source} is not a readable CSV file: {reason}") from None
    try:
        return validate_table(table, n_states=n_states, n_actions=n_actions, line_offset=2)
    except ValidationError as exc:
        raise ValidationError(f"{source}: {exc}") from exc
