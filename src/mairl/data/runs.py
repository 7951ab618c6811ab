"""Run folders: a set of result files that always belong together.

A run (``mairl reproduce --out DIR``) writes several files. :class:`RunFolder` makes them
one result:

1. **Lock.** ``DIR/.mairl-run.lock`` is held (``flock``) from before the run starts until
   it ends, so a second run into the same folder is refused at once with
   :class:`RunFolderBusy`, naming the process that holds it, instead of mixing its files
   with the first run's.
2. **Stage.** Files are written into a hidden staging folder ``DIR/.staging-<run id>``;
   the previous run in ``DIR`` stays whole until the new one is complete.
3. **Commit.** The previous manifest is removed, the staged files are moved into ``DIR``
   (one ``os.replace`` each), the previous run's files the new one lacks are removed, and
   ``DIR/manifest.json`` is written last: the run id and, per file, its size and SHA-256.

A reader calls :func:`read_run`, which checks the manifest against every file: a run
killed while committing (no manifest) or a folder whose files come from different runs
(a digest differs) is a :class:`~mairl.errors.ValidationError` that says so, never a
silent mixture. Staging folders and temporary files left by killed runs are removed by
the next run into the folder (under its lock).
"""

from __future__ import annotations

import contextlib
import hashlib
import json
import os
import shutil
import time
import uuid
from collections.abc import Iterable
from pathlib import Path
from typing import Any

from mairl.data.atomic import _lock, sweep_stale, write_json
from mairl.data.paths import output_error
from mairl.errors import MairlError, ValidationError

MANIFEST = "manifest.json"
MANIFEST_KIND = "mairl.run/1"
LOCK_NAME = ".mairl-run.lock"
STAGING_PREFIX = ".staging-"


class RunFolderBusy(ValidationError):
    """Another live process is writing a run into the folder."""


def file_digest(path: str | os.PathLike[str]) -> str:
    """SHA-256 of a file's bytes, in hex."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _read_manifest(folder: Path) -> dict[str, Any] | None:
    path = folder / MANIFEST
    if not path.is_file():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ValidationError(f"{path} is not a readable run manifest: {exc}") from None
    if not isinstance(data, dict) or data.get("kind") != MANIFEST_KIND:
        raise ValidationError(f"{path} is not a {MANIFEST_KIND} manifest")
    files = data.get("files")
    if not isinstance(files, dict) or not all(
        isinstance(v, dict) and isinstance(v.get("sha256"), str) and isinstance(v.get("bytes"), int)
        for v in files.values()
    ):
        raise ValidationError(f"{path}: 'files' must map names to their sha256 and bytes")
    for name in files:
        if Path(name).name != name or name.startswith("."):
            raise ValidationError(f"{path}: {name!r} is no plain file name of the folder")
    return data


def read_run(folder: str | os.PathLike[str]) -> dict[str, Path]:
    """The files of the complete run in ``folder`` (name -> path), each checked against the
    manifest (size and SHA-256). Raises ``ValidationError`` for a folder without a complete
    run (interrupted, or still being written) or whose files do not all belong to it."""
    root = Path(folder)
    if not root.is_dir():
        raise FileNotFoundError(f"run folder not found: {root}")
    manifest = _read_manifest(root)
    if manifest is None:
        raise ValidationError(
            f"{root} holds no complete run: no {MANIFEST} (the run was interrupted, failed, "
            "or is still being written)"
        )
    run_id = manifest.get("run_id")
    out: dict[str, Path] = {}
    for name, entry in manifest["files"].items():
        path = root / name
        if not path.is_file():
            raise ValidationError(f"{root}: run {run_id} lacks its file {name}")
        if path.stat().st_size != entry["bytes"] or file_digest(path) != entry["sha256"]:
            raise ValidationError(
                f"{path} does not belong to run {run_id} (its digest differs from the "
                "manifest's): the folder mixes files of different runs"
            )
        out[name] = path
    return out


def run_id_of(folder: str | os.PathLike[str]) -> str | None:
    """The id of the complete run in ``folder``, or None."""
    manifest = _read_manifest(Path(folder))
    return None if manifest is None else str(manifest.get("run_id"))


class RunFolder:
    """``with RunFolder(out) as run:`` lock ``out``, write files to ``run.path(name)``, then
    ``run.commit()`` (see the module docstring). Leaving the block without a commit (an
    error, an interrupt) removes the staging folder and keeps the previous run whole.

    ``allowed``: when given, a folder that holds other files than these names (and mairl's
    own hidden files) is refused: it is not a run folder, and committing could clobber a
    user's files.
    """

    def __init__(
        self,
        folder: str | os.PathLike[str],
        *,
        allowed: Iterable[str] | None = None,
        meta: dict[str, Any] | None = None,
    ) -> None:
        self.folder = Path(folder)
        self.allowed = None if allowed is None else {*allowed, MANIFEST}
        self.meta = dict(meta or {})
        self.run_id = uuid.uuid4().hex
        self.staging = self.folder / f"{STAGING_PREFIX}{self.run_id}"
        self._lock_fd: int | None = None
        self._created = False
        self.committed = False

    # ---- lock --------------------------------------------------------------------------
    def _acquire(self) -> None:
        lock = self.folder / LOCK_NAME
        while True:
            fd = os.open(lock, os.O_RDWR | os.O_CREAT, 0o644)
            if not _lock(fd, wait=False):
                holder = os.read(fd, 64).decode("ascii", "replace").strip() or "unknown"
                os.close(fd)
                raise RunFolderBusy(
                    f"{self.folder} is in use by another mairl run (process {holder}); wait "
                    "for it or choose another --out"
                )
            try:  # the previous holder may have removed the lock file after we opened it
                same = os.path.samestat(os.fstat(fd), os.stat(lock))
            except FileNotFoundError:
                same = False
            if same:
                os.ftruncate(fd, 0)
                os.write(fd, f"{os.getpid()}\n".encode())
                self._lock_fd = fd
                return
            os.close(fd)

    def _release(self) -> None:
        if self._lock_fd is None:
            return
        with contextlib.suppress(OSError):
            os.unlink(self.folder / LOCK_NAME)
        os.close(self._lock_fd)
        self._lock_fd = None

    # ---- context -----------------------------------------------------------------------
    def __enter__(self) -> RunFolder:
        if self.folder.exists() and not self.folder.is_dir():
            raise ValidationError(f"output folder {self.folder} exists and is not a folder")
        try:
            self._created = not self.folder.exists()
            self.folder.mkdir(parents=True, exist_ok=True)
            self._acquire()
        except OSError as exc:
            raise output_error(exc, self.folder) from exc
        try:
            self._check_foreign()
            self._sweep()
            self.staging.mkdir()
        except BaseException:  # also an interrupt right after the staging folder was made
            self.__exit__()
            raise
        return self

    def __exit__(self, *exc_info: object) -> None:
        try:
            shutil.rmtree(self.staging, ignore_errors=True)
            if self._created and not self.committed:
                with contextlib.suppress(OSError):  # a new folder that got nothing: remove it
                    (self.folder / LOCK_NAME).unlink()
                    self.folder.rmdir()
        finally:
            self._release()

    def _check_foreign(self) -> None:
        if self.allowed is None:
            return
        foreign = sorted(p.name for p in self.folder.iterdir()
                         if not p.name.startswith(".") and p.name not in self.allowed)  # fmt: skip
        if foreign:
            raise ValidationError(
                f"output folder {self.folder} holds files that are not a mairl run "
                f"({', '.join(foreign[:5])}); choose an empty or new folder"
            )

    def _sweep(self) -> None:
        """Remove what killed runs left: staging folders and unheld temporary files."""
        for old in self.folder.glob(f"{STAGING_PREFIX}*"):
            shutil.rmtree(old, ignore_errors=True)
        sweep_stale(self.folder)

    # ---- writing -----------------------------------------------------------------------
    def path(self, name: str) -> Path:
        """Where to write the file ``name`` of this run (in the staging folder)."""
        if Path(name).name != name or name.startswith(".") or name == MANIFEST:
            raise ValidationError(f"a run file needs a plain, visible name; got {name!r}")
        return self.staging / name

    def commit(self) -> dict[str, Path]:
        """Move the staged files into the folder and write the manifest last; returns
        name -> final path (the manifest included)."""
        if self._lock_fd is None:
            raise MairlError("RunFolder.commit() outside its with block")
        names = sorted(p.name for p in self.staging.iterdir() if not p.name.startswith("."))
        entries = {n: {"bytes": (self.staging / n).stat().st_size,
                       "sha256": file_digest(self.staging / n)} for n in names}  # fmt: skip
        previous = _safe_manifest(self.folder)
        try:
            with contextlib.suppress(FileNotFoundError):
                (self.folder / MANIFEST).unlink()  # from here a reader sees no complete run
            for name in names:
                os.replace(self.staging / name, self.folder / name)
            # the previous run's files (also a run of an older mairl, without a manifest)
            present = {p.name for p in self.folder.iterdir()}
            stale = set((previous or {}).get("files", {})) | (self.allowed or set()) & present
            stale -= {*names, MANIFEST}
            for name in stale:
                with contextlib.suppress(FileNotFoundError):
                    (self.folder / name).unlink()
            manifest = {"kind": MANIFEST_KIND, "run_id": self.run_id,
                        "written": time.strftime("%Y-%m-%dT%H:%M:%S%z"), **self.meta,
                        "files": entries}  # fmt: skip
            write_json(self.folder / MANIFEST, manifest)
        except OSError as exc:
            raise output_error(exc, self.folder) from exc
        self.committed = True
        out = {n: self.folder / n for n in names}
        out[MANIFEST] = self.folder / MANIFEST
        return out


def _safe_manifest(folder: Path) -> dict[str, Any] | None:
    try:
        return _read_manifest(folder)
    except ValidationError:
        return None
