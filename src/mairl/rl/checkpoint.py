"""Checkpoints without pickle: one ``.npz`` of arrays plus a JSON file of metadata.

A checkpoint directory holds ``checkpoint.json`` (metadata, including RNG
states from ``Generator.bit_generator.state``) and the ``.npz`` it names. Both
are written to a temporary file first and moved into place with ``os.replace``;
the JSON goes last, so a crash mid-save leaves the previous checkpoint intact.
"""

from __future__ import annotations

import json
import os
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

from mairl.errors import ValidationError

FORMAT = "mairl.rl.checkpoint/1"
META_NAME = "checkpoint.json"


def _atomic_write(path: Path, write: Any) -> None:
    fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def save_checkpoint(
    directory: str | os.PathLike[str],
    learner: Any,
    *,
    arrays: dict[str, np.ndarray] | None = None,
    meta: dict[str, Any] | None = None,
) -> Path:
    """Save ``learner.state_dict()`` plus optional extra ``arrays`` / ``meta``.

    Returns the path of ``checkpoint.json``. Keys of ``arrays`` must not contain
    ``/`` (learner arrays are stored under ``learner/``).
    """
    root = Path(directory)
    root.mkdir(parents=True, exist_ok=True)
    l_arrays, l_meta = learner.state_dict()
    payload = {f"learner/{k}": v for k, v in l_arrays.items()}
    for k, v in (arrays or {}).items():
        if "/" in k:
            raise ValidationError(f"extra array names must not contain '/'; got {k!r}")
        payload[f"extra/{k}"] = np.asarray(v)
    step = int(l_meta.get("steps", 0))
    npz_name = f"arrays-{step:012d}-{os.getpid()}.npz"
    _atomic_write(root / npz_name, lambda fh: np.savez(fh, **payload))
    doc = {"format": FORMAT, "arrays": npz_name, "learner": l_meta, "extra": meta or {}}
    text = json.dumps(doc, indent=1, default=_json_default).encode()
    _atomic_write(root / META_NAME, lambda fh: fh.write(text))
    for old in root.glob("arrays-*.npz"):
        if old.name != npz_name:
            old.unlink(missing_ok=True)
    return root / META_NAME


def load_checkpoint(
    directory: str | os.PathLike[str], learner: Any | None = None
) -> tuple[dict[str, np.ndarray], dict[str, Any]]:
    """Read a checkpoint; restore it into ``learner`` when one is given.

    Returns ``(extra_arrays, extra_meta)`` as passed to :func:`save_checkpoint`.
    """
    root = Path(directory)
    meta_path = root / META_NAME
    if not meta_path.exists():
        raise ValidationError(f"no checkpoint in {str(root)!r} (missing {META_NAME})")
    doc = json.loads(meta_path.read_text())
    if doc.get("format") != FORMAT:
        raise ValidationError(f"{meta_path} has format {doc.get('format')!r}, not {FORMAT!r}")
    with np.load(root / doc["arrays"], allow_pickle=False) as data:
        everything = {k: data[k] for k in data.files}
    l_arrays = {k[8:]: v for k, v in everything.items() if k.startswith("learner/")}
    extra = {k[6:]: v for k, v in everything.items() if k.startswith("extra/")}
    if learner is not None:
        learner.load_state_dict(l_arrays, doc["learner"])
    return extra, doc["extra"]


def _json_default(obj: object) -> object:
    if isinstance(obj, np.integer):
        return int(obj)
    if isinstance(obj, np.floating):
        return float(obj)
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    raise TypeError(f"cannot write {type(obj).__name__} to a checkpoint's JSON")
