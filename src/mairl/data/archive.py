"""Self-describing array files: one ``.npz`` holding a ``kind``, JSON metadata and arrays.

Learned rewards and learners are one file each (written atomically), so a reader never
pairs arrays with metadata from another run. ``kind`` names what the file holds and its
version (``mairl.rewards/2``); a reader asks for one kind and gets a clear error for any
other file. Per-agent arrays of agents that differ in size are stored under
``<what>/<agent>`` keys (:func:`per_agent`).
"""

from __future__ import annotations

import json
import os
from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from mairl.data.atomic import NPZ_ERRORS, read_npz, to_json, write_npz
from mairl.errors import ValidationError


def write_archive(
    path: str | os.PathLike[str],
    kind: str,
    meta: Mapping[str, Any],
    arrays: Mapping[str, np.ndarray],
) -> Path:
    """Write ``arrays`` with ``kind`` and ``meta`` (JSON) into one ``.npz``, atomically."""
    clash = sorted({"kind", "meta"} & set(arrays))
    if clash:
        raise ValidationError(f"array names {clash} are reserved")
    return write_npz(path, {"kind": np.array(kind), "meta": np.array(to_json(meta)), **arrays})


def read_archive(path: str | os.PathLike[str], kind: str) -> tuple[dict[str, Any], dict]:
    """``(meta, arrays)`` of a file written by :func:`write_archive` with this ``kind``."""
    try:
        arrays = read_npz(path, what=kind.split(".")[-1].split("/")[0])
    except ValidationError as exc:
        raise ValidationError(f"{exc} (expected a {kind} archive)") from None
    marker = arrays.pop("kind", None)
    found = str(marker) if marker is not None and marker.ndim == 0 else "no kind marker"
    if found != kind:
        raise ValidationError(f"{path} holds {found!r}, not {kind!r} (is it the right file?)")
    text = arrays.pop("meta", None)
    if text is None or text.ndim != 0 or text.dtype.kind != "U":
        raise ValidationError(f"{path}: no JSON metadata (array 'meta')")
    try:
        meta = json.loads(str(text))
    except (ValueError, RecursionError) as exc:
        raise ValidationError(f"{path}: unreadable metadata: {exc}") from None
    if not isinstance(meta, dict):
        raise ValidationError(f"{path}: metadata must be a JSON object; got {type(meta).__name__}")
    return meta, arrays


def archive_kind(path: str | os.PathLike[str]) -> str | None:
    """The ``kind`` of an archive, or None for any other (or unreadable) file."""
    target = Path(path)
    if target.suffix != ".npz" or not target.is_file():
        return None
    try:
        with np.load(target, allow_pickle=False) as data:
            return str(data["kind"]) if "kind" in data.files else None
    except (*NPZ_ERRORS, TypeError, AttributeError):  # (a lone .npy is no context manager)
        return None


def per_agent(arrays: Mapping[str, np.ndarray], what: str, agents: Iterable[str]) -> list:
    """The ``<what>/<agent>`` arrays of ``agents``, in order; names the missing ones."""
    names = list(agents)
    missing = [a for a in names if f"{what}/{a}" not in arrays]
    if missing:
        raise ValidationError(f"the file lacks {what!r} of agents {missing[:10]}")
    return [arrays[f"{what}/{a}"] for a in names]
