"""Atomic file output: write to a temporary file in the target folder, then rename.

``os.replace`` is atomic on POSIX and Windows when source and target share a
file system, so a reader (or a crash) never sees a half-written file: either the
old content or the complete new content is there. The temporary file is flushed to disk
before the rename. On any exception (also ``KeyboardInterrupt``) the temporary file is
removed and the target is left untouched.

A process killed outright (``kill -9``, power loss) cannot clean up: its temporary file
``.NAME.XXXX.tmp`` stays. Every writer holds an advisory lock on its temporary file while
it writes (POSIX ``flock``), and the next write of the same ``NAME`` removes the siblings
nobody holds (:func:`sweep_stale`), so leftovers do not pile up and a live writer's file is
never touched. A file-system error names the target (:func:`mairl.data.paths.output_error`).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import secrets
import zipfile
import zlib
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

import numpy as np

from mairl.data.paths import output_error, readable_file
from mairl.errors import MairlError

try:  # POSIX; elsewhere writes stay atomic, only the sweep of dead writers' files is off
    import fcntl
except ImportError:  # pragma: no cover - Windows
    fcntl = None  # type: ignore[assignment]


def _lock(fd: int, *, wait: bool) -> bool:
    """Take the advisory lock of ``fd``; False if another process holds it."""
    if fcntl is None:  # pragma: no cover - Windows
        return False
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | (0 if wait else fcntl.LOCK_NB))
    except BlockingIOError:
        return False
    return True


def sweep_stale(folder: str | os.PathLike[str], pattern: str = ".*.tmp") -> list[Path]:
    """Remove the temporary files matching ``pattern`` in ``folder`` that no live writer
    holds (their writer was killed); returns what was removed."""
    removed: list[Path] = []
    if fcntl is None:  # pragma: no cover - Windows: cannot tell a dead writer from a live one
        return removed
    for path in Path(folder).glob(pattern):
        try:
            fd = os.open(path, os.O_RDONLY)
        except OSError:
            continue  # gone already, or not ours to read
        try:
            if _lock(fd, wait=False) and os.path.samestat(os.fstat(fd), os.stat(path)):
                os.unlink(path)
                removed.append(path)
        except OSError:
            pass
        finally:
            os.close(fd)
    return removed


def _temporary_name(target: Path) -> Path:
    """A fresh name ``.NAME.<16 hex digits>.tmp`` beside ``target`` (64 random bits: no
    two writers draw the same)."""
    return target.with_name(f".{target.name}.{secrets.token_hex(8)}.tmp")


def _create_locked(tmp: Path) -> int:
    """Create ``tmp`` (it must not exist) and lock it; returns its descriptor."""
    while True:
        fd = os.open(tmp, os.O_RDWR | os.O_CREAT | os.O_EXCL, 0o600)
        _lock(fd, wait=True)
        try:  # a sweep may have removed it between creation and lock: then make it again
            if os.path.samestat(os.fstat(fd), os.stat(tmp)):
                return fd
        except FileNotFoundError:
            pass
        os.close(fd)


def _fsync_folder(folder: Path) -> None:
    with contextlib.suppress(OSError, AttributeError):  # not every system syncs folders
        fd = os.open(folder, os.O_RDONLY)
        try:
            os.fsync(fd)
        finally:
            os.close(fd)


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path next to ``path``; rename it onto ``path`` on success.

    The caller writes the complete file to the yielded path. Parent folders are
    created. If the body raises, the temporary file is deleted and ``path`` keeps
    whatever it held before. A file-system error (folder not writable, disk full)
    raises a :class:`~mairl.errors.MairlError` naming ``path``.
    """
    target = Path(path)
    # the name is chosen before the file exists, so that an interrupt at any moment after
    # (even between its creation and the next line) finds it to remove
    tmp = _temporary_name(target)
    fd = -1
    try:
        try:
            target.parent.mkdir(parents=True, exist_ok=True)
            sweep_stale(target.parent, f".{target.name}.*.tmp")
            fd = _create_locked(tmp)
        except OSError as exc:
            raise output_error(exc, target) from exc
        yield tmp
        with open(tmp, "rb+") as fh:  # on disk before the rename, so a crash leaves either
            os.fsync(fh.fileno())
        # the file was made private (0600); give it the usual umask-based mode
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, target)
        _fsync_folder(target.parent)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            tmp.unlink()
        if isinstance(exc, OSError) and not isinstance(exc, MairlError):
            raise output_error(exc, target) from exc
        raise
    finally:
        if fd >= 0:
            os.close(fd)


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


def json_number(value: float) -> float | str:
    """``value`` as JSON can hold it: JSON has no infinity, ``"inf"`` / ``"-inf"`` stand in
    (e.g. the hard constraints' ``slack_penalty``, an absent ``margin_cap``)."""
    if math.isinf(value):
        return "inf" if value > 0 else "-inf"
    return float(value)


def to_json(obj: Any) -> str:
    """Serialise ``obj`` (numpy values allowed) as indented JSON; NaN is refused."""
    return json.dumps(obj, indent=2, sort_keys=False, default=_json_default, allow_nan=False) + "\n"


def write_json(path: str | os.PathLike[str], obj: Any) -> Path:
    """Write ``obj`` as JSON to ``path`` atomically (numpy values converted)."""
    return write_text(path, to_json(obj))


# what np.load raises on a damaged archive: a bad zip directory or CRC, a truncated or
# corrupt member (zlib), a bad .npy header, a pickle refused, a header claiming huge arrays
NPZ_ERRORS = (OSError, ValueError, EOFError, KeyError, zipfile.BadZipFile, zlib.error,
              MemoryError, OverflowError)  # fmt: skip


def read_npz(path: str | os.PathLike[str], *, what: str) -> dict[str, np.ndarray]:
    """Every array of an ``.npz`` (no pickles); errors name ``what`` the file should hold.

    Each member is read whole, so its CRC-32 is checked (``np.load`` reads only an array's
    bytes and never reaches the check: a flipped byte would pass unseen), and the sizes the
    archive declares are held to the memory available before anything is unpacked."""
    from mairl.data.limits import check_memory
    from mairl.errors import ValidationError

    target = readable_file(path, f"{what} file")
    try:
        with zipfile.ZipFile(target) as archive:
            members = archive.infolist()
            check_memory(2 * sum(m.file_size for m in members), f"{target}")
            arrays = {}
            for member in members:
                if not member.filename.endswith(".npy") or member.is_dir():
                    raise ValueError(f"member {member.filename!r} is not a .npy array")
                raw = io.BytesIO(archive.read(member))
                arrays[member.filename[:-4]] = np.lib.format.read_array(raw, allow_pickle=False)
                if raw.read(1):
                    raise ValueError(f"member {member.filename!r} has bytes after its array")
            return arrays
    except ValidationError:
        raise
    except NPZ_ERRORS as exc:  # truncated, damaged, pickled, or not an archive at all
        reason = str(exc) or type(exc).__name__
        raise ValidationError(f"{target} is not a readable {what} .npz file: {reason}") from None


def write_npz(path: str | os.PathLike[str], arrays: Mapping[str, np.ndarray]) -> Path:
    """Write a compressed ``.npz`` with the given named arrays atomically."""
    with atomic_path(path) as tmp:
        with open(tmp, "wb") as fh:
            named: dict[str, Any] = {k: np.asarray(v) for k, v in arrays.items()}
            np.savez_compressed(fh, **named)
    return Path(path)
