"""The guards shared by every loader: refuse a grid before allocating it, and open only regular
files, reading no more of them than their format can need."""

from __future__ import annotations

import os
import stat
from pathlib import Path
from typing import BinaryIO

from maps.errors import MapFormatError

# 2**28 cells is a 256 MiB boolean grid; the planners keep several arrays of that many entries
# (costs, parents, heap slots), so a grid this large already needs several GiB. Raise it with
# the environment variable STUDY_MAX_CELLS on a bigger machine.
DEFAULT_MAX_CELLS = 2**28


def max_cells() -> int:
    """The largest number of cells a map may have (``STUDY_MAX_CELLS`` overrides the default)."""
    value = os.environ.get("STUDY_MAX_CELLS")
    if value is None:
        return DEFAULT_MAX_CELLS
    try:
        limit = int(value)
    except ValueError:
        raise ValueError(f"STUDY_MAX_CELLS must be a whole number, got {value!r}") from None
    if limit < 1:
        raise ValueError(f"STUDY_MAX_CELLS must be positive, got {limit}")
    return limit


class MapTooLargeError(MapFormatError):
    """A grid would have more cells than :func:`max_cells` allows."""


def check_cell_count(height: int, width: int, what: str | os.PathLike | None) -> None:
    """Raise :class:`MapTooLargeError` if a ``height × width`` grid is over the limit.

    Parameters
    ----------
    height, width : int
        The size of the grid about to be made.
    what : str or os.PathLike or None
        The file (or map name) it is for, named in the message.
    """
    cells = int(height) * int(width)
    limit = max_cells()
    if cells > limit:
        raise MapTooLargeError(
            what,
            f"a {width}x{height} grid has {cells:,} cells "
            f"({cells // 2**20:,} MiB as booleans), more than the limit of {limit:,} cells "
            "(set STUDY_MAX_CELLS to raise it)",
        )


_FILE_KINDS = (
    (stat.S_ISDIR, "a directory"),
    (stat.S_ISFIFO, "a named pipe (FIFO)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def _refuse_irregular(path: Path, mode: int) -> None:
    if not stat.S_ISREG(mode):
        kind = next((name for test, name in _FILE_KINDS if test(mode)), "an unknown kind of file")
        raise MapFormatError(path, f"is {kind}, not a regular file")


def open_regular_file(path: str | os.PathLike, what: str = "file") -> BinaryIO:
    """Open ``path`` for reading bytes, refusing anything but a regular file.

    A named pipe would block the reader for ever and a device such as ``/dev/zero`` never ends,
    so both are refused (after following symbolic links) before a byte is read.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    what : str
        What the file is, for the message when it does not exist (``"image file"``, ...).

    Returns
    -------
    BinaryIO
        The open file; the caller closes it (``with open_regular_file(p) as f: ...``).

    Raises
    ------
    MapFormatError
        If the file does not exist, cannot be opened or is not a regular file.
    """
    path = Path(path)
    try:
        # Checked before opening too: opening a device can have effects of its own.
        _refuse_irregular(path, os.stat(path).st_mode)
        # Without O_NONBLOCK, a FIFO put in the file's place since would block the open.
        fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    except MapFormatError:
        raise
    except FileNotFoundError:
        raise MapFormatError(path, f"{what} not found") from None
    except OSError as exc:
        raise MapFormatError(path, f"cannot read the {what} ({exc.strerror})") from None
    except ValueError:
        raise MapFormatError(path, f"cannot read the {what}: its name has a NUL byte") from None
    try:
        _refuse_irregular(path, os.fstat(fd).st_mode)
        if hasattr(os, "O_NONBLOCK"):
            os.set_blocking(fd, True)
    except BaseException:
        os.close(fd)
        raise
    return os.fdopen(fd, "rb")


def read_bytes(file: BinaryIO, count: int, path: str | os.PathLike) -> bytes:
    """Up to ``count`` bytes of an open file; a read error becomes a :class:`MapFormatError`."""
    try:
        return file.read(count)
    except OSError as exc:
        raise MapFormatError(path, f"cannot read the file ({exc.strerror})") from None


def read_capped(path: str | os.PathLike, max_bytes: int, what: str) -> bytes:
    """The whole of a regular file, refused unread if it has more than ``max_bytes`` bytes.

    Parameters
    ----------
    path : str or os.PathLike
        The file.
    max_bytes : int
        The most a file of its kind may have.
    what : str
        The kind of file, for the message (``"map description"``, ...).

    Raises
    ------
    MapFormatError
        As :func:`open_regular_file`, or if the file is larger than ``max_bytes``.
    """
    with open_regular_file(path) as file:
        size = os.fstat(file.fileno()).st_size
        # One byte past its size, which a file can outgrow as it is read (and a read of n
        # bytes takes n bytes of memory up front, so not the limit's).
        data = read_bytes(file, size + 1, path) if size <= max_bytes else b""
    if max(size, len(data)) > max_bytes:
        shown = f"{size:,} bytes" if size > max_bytes else f"more than {max_bytes:,} bytes"
        raise MapFormatError(
            path, f"{shown} is too large for a {what} (the limit is {max_bytes:,} bytes)"
        )
    return data
