"""One writer per results folder.

``study run`` (and ``study reproduce``) hold an exclusive ``flock`` on ``<folder>/.writer.lock``
while they write the folder. The operating system releases it when its holder ends in any way —
an exit, a SIGKILL, a reboot — so a lock left by a dead process is taken over by the next run
without any clean-up. The file itself says who holds the lock (process id, host, command, start
time), for the message that refuses a second writer.

A writer that is refused — by another writer, or by the checks of :func:`study.run.runner.run_study`
(a :class:`~study.errors.UsageError` from the body) — leaves the folder as it found it: the lock
file and the folders it created are removed. That is safe because every writer, once it holds
the lock, checks that the file it locked is still the one at the lock's path, and starts again
if it is not.

A file system that does not support locks (some network mounts) gets a warning and no lock;
commits stay idempotent there (:func:`study.results.merge_unit`), so a unit is still never
stored twice.
"""

from __future__ import annotations

import contextlib
import errno
import fcntl
import json
import logging
import os
import socket
import sys
import time
from collections.abc import Iterator
from datetime import UTC, datetime
from pathlib import Path

from study.errors import UsageError

logger = logging.getLogger(__name__)

LOCK_NAME = ".writer.lock"
# A holder writes its description right after it takes the lock; a refused writer waits this
# long for it before saying that the holder is unknown.
_DESCRIPTION_WAIT_S = 1.0


class FolderBusyError(UsageError):
    """Another live process is writing the results folder."""


def _description() -> dict[str, object]:
    return {
        "pid": os.getpid(),
        "host": socket.gethostname(),
        "command": " ".join(sys.argv),
        "since": datetime.now(UTC).isoformat(timespec="seconds"),
    }


def _holder(path: Path) -> str:
    """Who holds the lock at ``path``, from the description its holder wrote."""
    deadline = time.monotonic() + _DESCRIPTION_WAIT_S
    while True:
        try:
            holder = json.loads(path.read_text())
            return (
                f"process {holder['pid']} on {holder['host']} (`{holder['command']}`, since "
                f"{holder['since']})"
            )
        except (OSError, ValueError, KeyError, TypeError):
            if time.monotonic() > deadline:
                return "another process (it has not said which)"
            time.sleep(0.05)


def _missing_folders(folder: Path) -> list[Path]:
    """``folder`` and its parents that do not exist, innermost first."""
    missing = []
    while not folder.exists() and folder != folder.parent:
        missing.append(folder)
        folder = folder.parent
    return missing


def _open_lock(path: Path) -> tuple[int, bool]:
    """The lock file's descriptor, and whether this call created the file."""
    try:
        return os.open(path, os.O_RDWR | os.O_CREAT | os.O_EXCL, 0o644), True
    except FileExistsError:
        return os.open(path, os.O_RDWR), False


def _is_current(fd: int, path: Path) -> bool:
    """Whether ``fd`` is still the file at ``path`` (a refused writer may have removed it)."""
    try:
        here = os.stat(path)
    except FileNotFoundError:
        return False
    mine = os.fstat(fd)
    return (mine.st_dev, mine.st_ino) == (here.st_dev, here.st_ino)


def _lock(fd: int, folder: Path, path: Path) -> bool:
    """Take the lock on ``fd``; whether the file system could lock at all."""
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
        return True
    except BlockingIOError:
        raise FolderBusyError(
            f"{folder} is being written by {_holder(path)}: wait for it to end or stop it, "
            "then run again with --resume"
        ) from None
    except OSError as exc:
        if exc.errno not in (errno.ENOLCK, errno.EOPNOTSUPP, errno.ENOSYS):
            raise
        logger.warning("%s: the file system cannot lock (%s); writing without a lock", folder, exc)
        return False


@contextlib.contextmanager
def writer_lock(folder: str | os.PathLike) -> Iterator[Path]:
    """Hold the results folder ``folder`` for writing; creates it if needed.

    A :class:`~study.errors.UsageError` raised in the body (a refusal) removes the lock file
    and the folders that this call created, so that the folder is left as it was found.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp, writer_lock(tmp) as lock:
    ...     lock.name
    '.writer.lock'

    Raises
    ------
    FolderBusyError
        Another live process holds the folder; the message names it.
    UsageError
        ``folder`` is a file, or cannot be created or written (under a file, read-only).
    """
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise UsageError(f"{folder} is a file, not a results folder")
    created = _missing_folders(folder)
    path = folder / LOCK_NAME
    created_lock = False
    try:
        while True:
            try:
                folder.mkdir(parents=True, exist_ok=True)
                fd, created_lock = _open_lock(path)
            except OSError as exc:
                raise UsageError(
                    f"{exc.filename or folder}: cannot write there ({exc.strerror or exc}): "
                    "choose another --out"
                ) from exc
            try:
                locked = _lock(fd, folder, path)
            except BaseException:
                os.close(fd)
                raise
            # O_CLOEXEC (Python's default) keeps worker processes out of the file.
            if not locked or _is_current(fd, path):
                break
            os.close(fd)  # locked a file that a refused writer removed: take the new one
        try:
            os.ftruncate(fd, 0)
            os.pwrite(fd, json.dumps(_description()).encode(), 0)
            try:
                yield path
            except UsageError:
                if created_lock:
                    path.unlink(missing_ok=True)  # while held: a writer that opened it starts again
                raise
            finally:
                if locked:
                    os.ftruncate(fd, 0)  # a free lock names nobody
        finally:
            os.close(fd)
    except UsageError:
        for made in created:  # innermost first; a folder that now holds anything stays
            with contextlib.suppress(OSError):
                made.rmdir()
        raise
