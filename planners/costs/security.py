"""The paper's security weight square matrix (section II.C, formulas (3)–(8)).

For a safety distance of ``s`` cells the paper builds a ``k × k`` comparison matrix, ``k = 2s + 1``,
from the basic 3 × 3 matrix ``B`` (formula (3), ones with a zero centre) and a ``k × 3`` matrix of
ones ``A`` (formula (7))::

    C = (1/8) · A · B · Aᵀ,   C[centre] = 0                                     (8)

Every entry of ``A · B · Aᵀ`` is the sum of ``B``'s entries, 8, so ``C`` is the ``k × k`` matrix of
ones with a zero centre. Centred on a search node, each entry of ``C`` that covers an obstacle
becomes 2 (formula (4), the *security weight square matrix* of the node); the number of 2s is the
node's obstacle influence factor ``m``. The safety factor is ``d = 5`` if ``m > 0`` and 0
otherwise (formula (5), 5 being the paper's choice), and the cost of the improved A* is
``f = g + h + m·d`` (formula (6)). Since ``m = 0`` makes ``m·d = 0`` whatever ``d`` is, the term
is simply ``m · d`` with the chosen ``d``.

``m`` for every cell of a map is one convolution of the obstacle grid with ``C``; it is computed
once per (map, k, edge policy) and cached, never written into the map.
"""

from __future__ import annotations

import math
import weakref

import numpy as np

from maps.grid import GridMap

PAPER_SAFETY_DISTANCE_CELLS = 1
PAPER_SAFETY_FACTOR = 5.0


def basic_comparison_matrix() -> np.ndarray:
    """Formula (3): the 3 × 3 matrix ``B`` of ones with a zero centre."""
    b = np.ones((3, 3), dtype=np.int64)
    b[1, 1] = 0
    return b


def comparison_matrix(k: int) -> np.ndarray:
    """Formula (8): the ``k × k`` comparison matrix ``C = (1/8)·A·B·Aᵀ`` with its centre set to 0.

    Parameters
    ----------
    k : int
        Odd, at least 3: ``2 × safety distance + 1``.

    Examples
    --------
    >>> comparison_matrix(3)
    array([[1, 1, 1],
           [1, 0, 1],
           [1, 1, 1]])
    """
    if isinstance(k, bool) or not isinstance(k, (int, np.integer)) or k < 3 or k % 2 == 0:
        raise ValueError(f"k must be an odd whole number >= 3, got {k!r}")
    a = np.ones((k, 3), dtype=np.int64)  # formula (7)
    product = a @ basic_comparison_matrix() @ a.T
    c = product // 8  # every entry is exactly 8, so the division is exact
    c[k // 2, k // 2] = 0  # the paper's C_{k/2+1, k/2+1}, 1-based
    return c


def security_weight_matrix(
    occupancy: np.ndarray, x: int, y: int, k: int, *, outside_blocked: bool = True
) -> np.ndarray:
    """Formula (4): the node ``(x, y)``'s security weight square matrix.

    The comparison matrix centred on the node, with every entry that covers an obstacle (or, with
    ``outside_blocked``, a cell off the map) changed from 1 to 2.
    """
    c = comparison_matrix(k)
    r = k // 2
    h, w = occupancy.shape
    window = np.ones((k, k), dtype=bool) if outside_blocked else np.zeros((k, k), dtype=bool)
    y0, y1, x0, x1 = max(0, y - r), min(h, y + r + 1), max(0, x - r), min(w, x + r + 1)
    window[y0 - (y - r) : y1 - (y - r), x0 - (x - r) : x1 - (x - r)] = occupancy[y0:y1, x0:x1]
    return np.where(window & (c == 1), 2, c)


def safety_distance_cells(
    grid: GridMap | np.ndarray, *, cells: int | None = None, metres: float | None = None
) -> int:
    """The safety distance in whole cells, given in cells or in metres (rounded up).

    A robot of radius ``r`` with margin ``e`` needs ``ceil((r + e) / resolution)`` cells; a plain
    array has 1 m cells.
    """
    if (cells is None) == (metres is None):
        raise ValueError("give the safety distance either in cells or in metres, not both")
    if cells is not None:
        if isinstance(cells, bool) or not isinstance(cells, (int, np.integer)) or cells < 1:
            raise ValueError(f"safety distance in cells must be a whole number >= 1, got {cells!r}")
        return int(cells)
    if not isinstance(metres, (int, float)) or not math.isfinite(metres) or metres <= 0:
        raise ValueError(f"safety distance in metres must be positive, got {metres!r}")
    # A tiny tolerance keeps 0.3 m on a 0.1 m grid at 3 cells despite floating point.
    resolution = grid.resolution_m if isinstance(grid, GridMap) else 1.0
    return max(1, math.ceil(metres / resolution - 1e-9))


# m for each (map, k, edge policy), kept only as long as the map itself is alive.
_INFLUENCE_CACHE: weakref.WeakKeyDictionary[GridMap, dict[tuple[int, bool], np.ndarray]] = (
    weakref.WeakKeyDictionary()
)


def obstacle_influence(
    grid: GridMap | np.ndarray, k: int, *, outside_blocked: bool = True
) -> np.ndarray:
    """The obstacle influence factor ``m`` of every cell: the number of 2s in its matrix.

    One convolution of the obstacle grid with :func:`comparison_matrix`; cells off the map count
    as obstacles when ``outside_blocked`` (a hotel's outer wall). For a :class:`GridMap` the
    result is cached per ``(k, outside_blocked)`` and returned read-only.

    Returns
    -------
    ndarray of int32, shape (H, W)
        ``m`` for every cell (also computed for blocked cells, which no planner enters).
    """
    if isinstance(grid, GridMap):
        per_map = _INFLUENCE_CACHE.setdefault(grid, {})
        key = (int(k), bool(outside_blocked))
        if key not in per_map:
            per_map[key] = _influence(grid.occupancy, k, outside_blocked)
        return per_map[key]
    return _influence(np.asarray(grid, dtype=bool), k, outside_blocked)


def _influence(occupancy: np.ndarray, k: int, outside_blocked: bool) -> np.ndarray:
    # scipy.ndimage is imported here: a command that weighs no map does not pay for it.
    from scipy import ndimage

    counts = ndimage.convolve(
        occupancy.astype(np.int32),
        comparison_matrix(k).astype(np.int32),
        mode="constant",
        cval=1 if outside_blocked else 0,
    )
    counts.setflags(write=False)
    return counts
