"""The cells a polyline passes, exactly, and which of them lie inside the safety distance."""

from __future__ import annotations

import itertools
import math
from typing import Any

import numpy as np
import pandas as pd

from maps.grid import GridMap
from planners.security import obstacle_influence

Cells = np.ndarray  # shape (N, 2) of int: (x, y)


def unsafe_path_cells(grid: GridMap, points: Any, *, safety_distance_cells: int = 1) -> Cells:
    """The path cells with an obstacle influence ``m > 0``, start and goal cells left out.

    Parameters
    ----------
    grid : GridMap
        The map.
    points : array_like of float, shape (N, 2)
        The path's vertices in cell units.
    safety_distance_cells : int
        The safety distance ``s``: the security matrix is ``(2s + 1) × (2s + 1)``, and cells
        off the map count as obstacles (the paper's hotel walls).

    Returns
    -------
    numpy.ndarray of int, shape (K, 2)
        ``(x, y)`` cells in the order the path reaches them.

    Examples
    --------
    >>> grid = GridMap(np.zeros((5, 5), bool))
    >>> unsafe_path_cells(grid, [(0.5, 2.5), (4.5, 2.5)]).tolist()  # along the middle row
    []
    >>> unsafe_path_cells(grid, [(0.5, 0.5), (4.5, 0.5)]).tolist()  # along the top edge
    [[1, 0], [2, 0], [3, 0]]
    """
    pts = as_points(points)
    if pts is None or not len(pts):
        return np.zeros((0, 2), dtype=np.int64)
    cells = _path_cells(pts)
    ends = np.floor(pts[[0, -1]]).astype(np.int64)
    inner = ~((cells[:, None, :] == ends[None, :, :]).all(axis=2).any(axis=1))
    inside = (
        (cells[:, 0] >= 0)
        & (cells[:, 1] >= 0)
        & (cells[:, 0] < grid.width)
        & (cells[:, 1] < grid.height)
    )
    cells = cells[inner & inside]
    m = obstacle_influence(grid, 2 * safety_distance_cells + 1)
    return cells[m[cells[:, 1], cells[:, 0]] > 0]


def is_missing(value: Any) -> bool:
    """Whether a table cell holds nothing (``None`` or NaN), as a path without a solution does.

    >>> is_missing(None), is_missing(float("nan")), is_missing([1.0, 2.0])
    (True, True, False)
    """
    return value is None or (np.ndim(value) == 0 and bool(pd.isna(value)))


def as_points(points: Any) -> np.ndarray | None:
    """A path's vertices as an ``(N, 2)`` float array (``None`` for a missing path).

    >>> as_points([0.5, 0.5, 1.5, 0.5])
    array([[0.5, 0.5],
           [1.5, 0.5]])
    """
    if is_missing(points):
        return None
    return np.asarray(points, dtype=np.float64).reshape(-1, 2)


def _path_cells(points: np.ndarray) -> Cells:
    """The cells whose interior the polyline passes through, in order, each once.

    Each piece is cut where it crosses a grid line; the middle of every part of positive length
    lies inside one cell. A diagonal through a grid vertex thus never counts the two cells it
    only touches, which sampling the polyline could not promise.
    """
    cells: list[tuple[int, int]] = [tuple(int(v) for v in np.floor(points[0]))]
    for (x0, y0), (x1, y1) in itertools.pairwise(points.tolist()):
        cuts = {0.0, 1.0}
        for a0, a1 in ((x0, x1), (y0, y1)):
            if a1 != a0:
                lo, hi = min(a0, a1), max(a0, a1)
                cuts.update((k - a0) / (a1 - a0) for k in range(math.floor(lo) + 1, math.ceil(hi)))
        ts = sorted(cuts)
        for ta, tb in itertools.pairwise(ts):
            if tb - ta > 1e-9:
                t = 0.5 * (ta + tb)
                cells.append((math.floor(x0 + t * (x1 - x0)), math.floor(y0 + t * (y1 - y0))))
    return np.array(list(dict.fromkeys(cells)), dtype=np.int64).reshape(-1, 2)
