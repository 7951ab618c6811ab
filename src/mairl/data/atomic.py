"""Atomic file output: write to a temporary file in the target folder, then rename.

``os.replace`` is atomic on POSIX and Windows when source and target share a
file system, so a reader (or a crash) never sees a half-written file: either the
old content or the complete new content is there. On any exception the temporary
file is removed and the target is left untouched.
"""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; rename it onto ``path`` on success.

    The caller writes the complete file to the yielded path. Parent folders are
    created. If the body raises, the temporary file is deleted and ``path`` keeps
    whatever it held before.
    """
    target = Path(path)
    target.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(dir=target.parent, prefix=f".{target.name}.", suffix=".tmp")
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        # mkstemp makes the file private (0600); give it the usual umask-based mode
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            tmp.unlink()
        raise


def write_bytes(path: str | os.PathLike[str], data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically; returns the path."""
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)


def write_text(path: str | os.PathLike[str], text: str) -> Path:
    """Write UTF-8 ``text`` to ``path`` atomically; returns the path."""
    return write_bytes(path, text.encode("utf-8"))


def _json_default(obj: Any) -> Any:
    # numpy scalars and arrays appear in results; store them as plain JSON values
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, Path):
        return str(obj)
    raise TypeError(f"cannot store a {type(obj).__name__} in JSON")


def to_json(obj: Any) -> str:
    """Serialise ``obj`` (numpy values allowed) as indented JSON; NaN is refused."""
    return json.dumps(obj, indent=2, sort_keys=False, default=_json_default, allow_nan=False) + "\n"


def write_json(path: str | os.PathLike[str], obj: Any) -> Path:
    """Write ``obj`` as JSON to ``path`` atomically (numpy values converted)."""
    return write_text(path, to_json(obj))


def read_npz(path: str | os.PathLike[str], *, what: str) -> dict[str, np.ndarray]:
    """Every array of an ``.npz`` (no pickles); errors name ``what`` the file should hold."""
    from mairl.errors import ValidationError

    target = Path(path)
    if not target.is_file():
        raise FileNotFoundError(f"{what} file not found: {target}")
    try:
        with np.load(target, allow_pickle=False) as data:
            return {k: data[k] for k in data.files}
    except (OSError, ValueError) as exc:
        raise ValidationError(f"{target} is not a {what} .npz file: {exc}") from exc


def write_npz(path: str | os.PathLike[str], arrays: Mapping[str, np.ndarray]) -> Path:
    """Write a compressed ``.npz`` with the given named arrays atomically."""
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            named: dict[str, Any] = {k: np.asarray(v) for k, v in arrays.items()}
            np.savez_compressed(fh, **named)
    return Path(path)
