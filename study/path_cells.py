"""The cells a path passes, exactly: one definition for the safety metrics and the figures.

A path is a polyline in cell units (cell ``(x, y)`` is the square ``[x, x + 1] × [y, y + 1]``).
It *passes* a cell when it meets the cell's closed square, by the rules of
:mod:`planners.geometry.traversal`'s exact collision check:

* ``corner_cutting=True`` (the default, the ``"8-corner-cutting"`` rule): over a positive
  length. A diagonal through a grid vertex does not pass the two cells it only touches there,
  as a grid planner's diagonal move does not enter its side cells; a piece running along a grid
  line passes the cells on both sides of it.
* ``corner_cutting=False`` (the ``"4"`` and ``"8"`` rule): at all, a single point included, so a
  path through a grid vertex passes all four cells around it.

Away from grid vertices and grid lines the two rules agree with the cells of the path's points
sampled ever more finely. :func:`path_cells` is the one implementation: the safety cost and the
unsafe-cell count of :mod:`study.metrics` and the "unsafe node" marks of the safety figures
(:func:`unsafe_path_cells`) all read it.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from maps.grid import GridMap
from planners.costs.security import obstacle_influence

Cells = np.ndarray  # shape (N, 2) of int: (x, y)

# Parameter-space tolerance for "meets at exactly one point", as planners.geometry.traversal uses
# it: clip bounds computed from x and from y for the same geometric point differ in the last bits.
_TOUCH_EPS = 1e-12


def path_cells(points: Any, *, corner_cutting: bool = True) -> Cells:
    """The cells a polyline passes, each once, in the order the path first reaches them.

    Parameters
    ----------
    points : array_like of float, shape (N, 2)
        The path's vertices in cell units, N ≥ 1.
    corner_cutting : bool
        Whether a single point of contact is no passage (see the module docstring).

    Returns
    -------
    numpy.ndarray of int, shape (K, 2)
        ``(x, y)`` cells, off-map ones included; a path of length 0 passes the cell of its
        point (half-open squares).

    Examples
    --------
    >>> path_cells([(0.5, 0.5), (2.5, 2.5)]).tolist()  # through the vertices (1, 1) and (2, 2)
    [[0, 0], [1, 1], [2, 2]]
    >>> path_cells([(0.5, 0.5), (1.5, 1.5)], corner_cutting=False).tolist()
    [[0, 0], [0, 1], [1, 0], [1, 1]]
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if not len(pts):
        raise ValueError("a path needs at least one point")
    x, y, order, exit_ = _met_cells(pts, corner_cutting)
    if not len(x):
        return np.floor(pts[:1]).astype(np.int64)
    # along the path; several cells met at one point: the one left first, then by x and y
    by_path = np.lexsort((y, x, exit_, order))
    cells = np.stack([x[by_path], y[by_path]], axis=1)
    _, first = np.unique(cells, axis=0, return_index=True)
    return cells[np.sort(first)]


def _met_cells(points: np.ndarray, corner_cutting: bool):
    """Every (cell, piece) meeting: the cell, ``i + t_in`` and ``i + t_out`` on piece ``i``.

    The Liang–Barsky clip of :func:`planners.geometry.traversal.clip_interval`, for the cells near
    every piece at once: the columns its x-extent meets and, in each, the rows its y-extent there
    meets (one more each side for rounding), as :func:`planners.geometry.traversal.segment_is_free`
    visits them, so the work grows with the path's length, not its bounding box. In numpy, not
    numba: the figures, which read results, use it and must not load the compiled planners.
    """
    a, b = points[:-1], points[1:]
    moving = np.any(a != b, axis=1)  # a repeated point passes nothing new
    piece = np.flatnonzero(moving)
    a, d = a[moving], (b - a)[moving]
    x_lo = np.ceil(np.minimum(a[:, 0], a[:, 0] + d[:, 0])).astype(np.int64) - 1
    x_hi = np.floor(np.maximum(a[:, 0], a[:, 0] + d[:, 0])).astype(np.int64)
    on, cx = _spans(x_lo, x_hi)
    p0, d = a[on], d[on]
    with np.errstate(divide="ignore", invalid="ignore"):
        ta = np.where(d[:, 0] == 0, 0.0, np.clip((cx - p0[:, 0]) / d[:, 0], 0.0, 1.0))
        tb = np.where(d[:, 0] == 0, 1.0, np.clip((cx + 1.0 - p0[:, 0]) / d[:, 0], 0.0, 1.0))
    ya, yb = p0[:, 1] + ta * d[:, 1], p0[:, 1] + tb * d[:, 1]
    y_lo = np.ceil(np.minimum(ya, yb)).astype(np.int64) - 2
    y_hi = np.floor(np.maximum(ya, yb)).astype(np.int64) + 1
    column, cy = _spans(y_lo, y_hi)
    cells = np.stack([cx[column], cy], axis=1)
    p0, d, on = p0[column], d[column], on[column]
    t_in, t_out = np.zeros(len(cells)), np.ones(len(cells))
    with np.errstate(divide="ignore", invalid="ignore"):
        for axis in (0, 1):
            near = (cells[:, axis] - p0[:, axis]) / d[:, axis]
            far = (cells[:, axis] + 1.0 - p0[:, axis]) / d[:, axis]
            flat = d[:, axis] == 0.0
            outside = flat & ((p0[:, axis] < cells[:, axis]) | (p0[:, axis] > cells[:, axis] + 1))
            t_in = np.where(flat, t_in, np.maximum(t_in, np.minimum(near, far)))
            t_out = np.where(flat, t_out, np.minimum(t_out, np.maximum(near, far)))
            t_out = np.where(outside, -1.0, t_out)
    gap = t_out - t_in
    meets = gap > _TOUCH_EPS if corner_cutting else gap >= -_TOUCH_EPS
    at = piece[on].astype(np.float64)
    return cells[meets, 0], cells[meets, 1], (at + t_in)[meets], (at + t_out)[meets]


def _spans(lo: np.ndarray, hi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Every whole number of every range ``lo[i] .. hi[i]``, with the ``i`` it belongs to.

    >>> _spans(np.array([2, 5]), np.array([3, 5]))
    (array([0, 0, 1]), array([2, 3, 5]))
    """
    count = hi - lo + 1
    owner = np.repeat(np.arange(len(lo)), count)
    offset = np.arange(owner.size) - np.repeat(np.cumsum(count) - count, count)
    return owner, lo[owner] + offset


def passed_map_cells(grid: GridMap, points: Any) -> Cells:
    """The map cells a path passes after its start: the cells whose ``m · d`` it is charged.

    Parameters
    ----------
    grid : GridMap
        The map.
    points : array_like of float, shape (N, 2)
        The path's vertices in cell units.

    Returns
    -------
    numpy.ndarray of int, shape (K, 2)
        :func:`path_cells` (corner cutting: a touch is no passage) without the cells off the map
        and the start cell (the cell of the first point), in the order the path reaches them.

    Examples
    --------
    >>> passed_map_cells(GridMap(np.zeros((3, 3), bool)), [(0.5, 0.5), (2.5, 0.5)]).tolist()
    [[1, 0], [2, 0]]
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    cells = path_cells(pts)
    start = np.floor(pts[0]).astype(np.int64)
    keep = (
        np.any(cells != start, axis=1)
        & (cells[:, 0] >= 0)
        & (cells[:, 1] >= 0)
        & (cells[:, 0] < grid.width)
        & (cells[:, 1] < grid.height)
    )
    return cells[keep]


def unsafe_path_cells(
    grid: GridMap, points: Any, *, safety_distance_cells: int = 1, outside_blocked: bool = True
) -> Cells:
    """The path cells with an obstacle influence ``m > 0``, start and goal cells left out.

    What the safety figures mark and the ``unsafe_cells`` column counts.

    Parameters
    ----------
    grid : GridMap
        The map.
    points : array_like of float, shape (N, 2)
        The path's vertices in cell units; ``None`` or NaN for no path.
    safety_distance_cells : int
        The safety distance ``s``: the security matrix is ``(2s + 1) × (2s + 1)``.
    outside_blocked : bool
        Whether cells off the map count as obstacles (the paper's hotel walls).

    Returns
    -------
    numpy.ndarray of int, shape (K, 2)
        ``(x, y)`` cells of :func:`passed_map_cells`, in the order the path reaches them.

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
    cells = passed_map_cells(grid, pts)
    goal = np.floor(pts[-1]).astype(np.int64)
    cells = cells[np.any(cells != goal, axis=1)]
    m = obstacle_influence(grid, 2 * safety_distance_cells + 1, outside_blocked=outside_blocked)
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
