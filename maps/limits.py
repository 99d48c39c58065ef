"""The size guard shared by every loader: refuse a grid before allocating it, not after."""

from __future__ import annotations

import os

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
