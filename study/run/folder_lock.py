"""One writer per results folder.

``study run`` (and ``study reproduce``) hold an exclusive ``flock`` on ``<folder>/.writer.lock``
while they write the folder. The operating system releases it when its holder ends in any way —
an exit, a SIGKILL, a reboot — so a lock left by a dead process is taken over by the next run
without any clean-up. The file itself says who holds the lock (process id, host, command, start
time), for the message that refuses a second writer.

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


@contextlib.contextmanager
def writer_lock(folder: str | os.PathLike) -> Iterator[Path]:
    """Hold the results folder ``folder`` for writing; creates it if needed.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as tmp, writer_lock(tmp) as lock:
    ...     lock.name
    '.writer.lock'

    Raises
    ------
    FolderBusyError
        Another live process holds the folder; the message names it.
    UsageError
        ``folder`` is a file.
    """
    folder = Path(folder)
    if folder.exists() and not folder.is_dir():
        raise UsageError(f"{folder} is a file, not a results folder")
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / LOCK_NAME
    # Never unlinked: a process that opened the old file could otherwise lock a file that a
    # third one no longer sees. O_CLOEXEC (Python's default) keeps worker processes out of it.
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        try:
            fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
            locked = True
        except BlockingIOError:
            raise FolderBusyError(
                f"{folder} is being written by {_holder(path)}: wait for it to end or stop it, "
                "then run again with --resume"
            ) from None
        except OSError as exc:
            if exc.errno not in (errno.ENOLCK, errno.EOPNOTSUPP, errno.ENOSYS):
                raise
            logger.warning(
                "%s: the file system cannot lock (%s); writing without a lock", folder, exc
            )
            locked = False
        os.ftruncate(fd, 0)
        os.pwrite(fd, json.dumps(_description()).encode(), 0)
        try:
            yield path
        finally:
            if locked:
                os.ftruncate(fd, 0)  # a free lock names nobody
    finally:
        os.close(fd)
