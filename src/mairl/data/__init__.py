"""Demonstration data (schema, validation, Parquet / CSV files) and atomic file output.

See :mod:`mairl.data.demonstrations` for the table schema.
"""

from mairl.data.atomic import (
    atomic_path,
    read_npz,
    write_bytes,
    write_json,
    write_npz,
    write_text,
)
from mairl.data.demonstrations import (
    MINIMAL_COLUMNS,
    REQUIRED_COLUMNS,
    SOURCES,
    Demonstrations,
    concat,
    from_arrays,
    from_columns,
    validate_table,
)
from mairl.data.files import read_csv, read_demonstrations, write_demonstrations

__all__ = [
    "MINIMAL_COLUMNS",
    "REQUIRED_COLUMNS",
    "SOURCES",
    "Demonstrations",
    "atomic_path",
    "concat",
    "from_arrays",
    "from_columns",
    "read_csv",
    "read_demonstrations",
    "read_npz",
    "validate_table",
    "write_bytes",
    "write_demonstrations",
    "write_json",
    "write_npz",
    "write_text",
]
