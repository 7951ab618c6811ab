"""Checks of the paths mairl reads and writes, made before any work starts.

A reader is given a path that must name a regular, readable file: a directory, a FIFO
(reading one would wait forever), a dangling link or an unreadable file is refused with a
:class:`~mairl.errors.ValidationError` that names the path and what is wrong with it
(:func:`readable_file`). An output must not be a directory, must sit in a folder that can
be created and written, and may be held to a list of suffixes (:func:`writable_file`); an
output folder must not be a file (:func:`writable_folder`). File-system errors during a
run become :class:`OutputError` naming the path (:func:`output_error`).
"""

from __future__ import annotations

import errno
import os
import stat
import tempfile
from collections.abc import Sequence
from pathlib import Path

from mairl.errors import MairlError, ValidationError


class OutputError(MairlError, OSError):
    """Writing an output failed (disk full, file too large, I/O error); names the path."""


def readable_file(path: str | os.PathLike[str], what: str) -> Path:
    """``path`` as a :class:`~pathlib.Path` after checking it names a regular file this
    process can read; raises ``FileNotFoundError`` (missing) or ``ValidationError``."""
    source = Path(path)
    try:
        info = source.stat()
    except FileNotFoundError:
        if source.is_symlink():
            raise ValidationError(f"{what} {source} is a link to a missing file") from None
        raise FileNotFoundError(f"{what} not found: {source}") from None
    except OSError as exc:
        raise ValidationError(f"{what} {source} cannot be read: {exc.strerror}") from None
    if stat.S_ISDIR(info.st_mode):
        raise ValidationError(f"{what} {source} is a directory, not a file")
    if not stat.S_ISREG(info.st_mode):
        raise ValidationError(f"{what} {source} is not a regular file (a pipe or device?)")
    try:
        with open(source, "rb"):
            pass
    except OSError as exc:
        raise ValidationError(f"{what} {source} cannot be read: {exc.strerror}") from None
    return source


def _existing_ancestor(path: Path) -> Path:
    for parent in (path, *path.parents):
        if parent.exists() or parent.is_symlink():
            return parent
    return Path(".")  # pragma: no cover - the root always exists


def _check_folder_writable(folder: Path, what: str, target: Path) -> None:
    """``folder`` (the nearest existing ancestor of an output) is a writable directory."""
    if not folder.is_dir():
        raise ValidationError(f"{what} {target}: {folder} is not a directory")
    # a real probe (access() is wrong for root without capabilities, or on NFS); on Linux
    # an unnamed file (O_TMPFILE), so a process killed here leaves nothing behind
    try:
        with tempfile.TemporaryFile(dir=folder, prefix=".mairl-probe-", suffix=".tmp"):
            pass
    except OSError as exc:
        raise ValidationError(
            f"{what} {target}: cannot write in {folder}: {exc.strerror}"
        ) from None


def writable_file(
    path: str | os.PathLike[str], what: str, *, suffixes: Sequence[str] | None = None
) -> Path:
    """Check that ``path`` can be written as a file: not a directory, a known suffix (when
    ``suffixes`` is given, lower case with the dot), in a folder that exists or can be made
    and is writable. Creates nothing; returns the path."""
    target = Path(path)
    if str(path) == "" or target.name in ("", ".", ".."):
        raise ValidationError(f"{what} must name a file; got {str(path)!r}")
    if target.is_dir():
        raise ValidationError(f"{what} {target} is a directory; give a file name")
    if suffixes is not None and target.suffix.lower() not in suffixes:
        raise ValidationError(
            f"{what} {target} must end in {' or '.join(suffixes)}; got {target.suffix or 'none'!r}"
        )
    if target.exists() and not target.is_file():
        raise ValidationError(f"{what} {target} exists and is not a regular file")
    _check_folder_writable(_existing_ancestor(target.parent), what, target)
    return target


def writable_folder(path: str | os.PathLike[str], what: str) -> Path:
    """Check that ``path`` is a folder, or can be made as one, and is writable."""
    target = Path(path)
    if str(path) == "":
        raise ValidationError(f"{what} must name a folder; got ''")
    if target.exists() and not target.is_dir():
        raise ValidationError(f"{what} {target} exists and is not a folder")
    _check_folder_writable(_existing_ancestor(target), what, target)
    return target


# errors that mean the path itself is wrong (bad input) rather than the run failing
PATH_ERRNOS = frozenset({errno.ENOENT, errno.EEXIST, errno.EISDIR, errno.ENOTDIR, errno.EACCES,
                         errno.EPERM, errno.EROFS, errno.ENAMETOOLONG, errno.ELOOP})  # fmt: skip


def output_error(exc: OSError, target: Path) -> MairlError:
    """The error to raise for ``exc`` while writing ``target``: a ``ValidationError`` for a
    bad path, else an :class:`OutputError` (disk full, file too large, I/O error)."""
    reason = exc.strerror or str(exc)
    if exc.errno in PATH_ERRNOS:
        return ValidationError(f"cannot write {target}: {reason}")
    error = OutputError(f"cannot write {target}: {reason}")
    error.errno = exc.errno
    return error
