"""Nav2's simple smoother (``nav2_smoother::SimpleSmoother``), re-implemented on the grid.

The reference is Nav2's ``nav2_smoother/src/simple_smoother.cpp`` (Apache-2.0, Samsung Research
America); this is an independent implementation of the same rule, with its defaults:

* the path is split where it reverses (a cusp: consecutive moves with a negative dot product)
  and each directional segment of more than four points is smoothed on its own; its first and
  last points stay where they are;
* one iteration sweeps the interior points in order and, per coordinate, moves the point by
  ``w_data · (x_i − y_i) + w_smooth · (y_{i+1} + y_{i−1} − 2 y_i)`` (``x`` the segment as given,
  ``y`` the smoothed one, updated in place, so ``y_{i−1}`` is already this sweep's value); the
  iterations stop when the sum of the absolute moves of a sweep drops below ``tolerance``;
* collision handling: right after a point moves, its cell is looked up; if it is an obstacle,
  the smoothing of that segment stops and returns the path of the last complete sweep. It also
  stops (returning the last complete sweep) when the iteration count reaches ``max_its``;
* refinement: after convergence the result is smoothed again, as the new data, up to
  ``refinement_num`` (2) more times, each pass starting from the last; a refinement that stops
  early keeps its last complete sweep, ends the refining and is not reported, as in Nav2.

On the grid, "an obstacle" is a blocked cell or a point off the map (Nav2's lethal cost; this
grid has no inflation layer, so there is no inscribed cost either). Nav2's check is of points,
not of the lines between them: the smoothed path can cut the corner of an obstacle between two
free points, and this implementation keeps that behaviour, so its exact validity is a measured
property (``benchmarks/smoothers.py`` reports it), not a promise. ``tolerance`` is in metres in
Nav2; it is converted to cells with the grid's resolution.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from planners.kernels.jit import jit_allocating

W_DATA = 0.2
W_SMOOTH = 0.3
TOLERANCE_M = 1e-10
MAX_ITERATIONS = 1000
REFINEMENTS = 2


@dataclass(frozen=True)
class Nav2Smoothing:
    """The result of :func:`smooth_nav2_simple`.

    Attributes
    ----------
    points : ndarray of float, shape (N, 2)
        One point per cell of the path, in cell units; the first and last are the end cells'
        centres.
    stopped_early : int
        Segments whose first pass ended on a collision or on the iteration limit (Nav2's
        ``smooth()`` returns false for them).
    """

    points: np.ndarray
    stopped_early: int


def smooth_nav2_simple(
    occupancy: np.ndarray,
    cells,
    *,
    resolution_m: float = 1.0,
    w_data: float = W_DATA,
    w_smooth: float = W_SMOOTH,
    tolerance_m: float = TOLERANCE_M,
    max_its: int = MAX_ITERATIONS,
    refinements: int = REFINEMENTS,
) -> Nav2Smoothing:
    """Smooth a cell path as Nav2's simple smoother does (see the module docstring).

    Parameters
    ----------
    occupancy : ndarray of bool, shape (H, W)
        ``True`` = blocked.
    cells : array_like of int, shape (N, 2)
        The path as ``(x, y)`` cells, start first.
    resolution_m : float
        Metres per cell, to express ``tolerance_m`` in cells.
    w_data, w_smooth, tolerance_m, max_its, refinements
        Nav2's ``w_data``, ``w_smooth``, ``tolerance``, ``max_its`` and ``refinement_num``.

    Examples
    --------
    >>> occ = np.zeros((4, 4), dtype=bool)
    >>> s = smooth_nav2_simple(occ, [(0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (3, 2), (3, 3)])
    >>> s.points[0].tolist(), s.points[-1].tolist(), s.stopped_early
    ([0.5, 0.5], [3.5, 3.5], 0)
    """
    cells = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    if len(cells) == 0:
        raise ValueError("cannot smooth an empty path")
    points = cells.astype(np.float64) + 0.5
    stopped = _smooth(
        np.ascontiguousarray(occupancy, dtype=np.bool_),
        points,
        float(w_data),
        float(w_smooth),
        float(tolerance_m) / float(resolution_m),
        int(max_its),
        int(refinements),
    )
    return Nav2Smoothing(points, int(stopped))


@jit_allocating
def _blocked(occ, x, y):
    h, w = occ.shape
    cx, cy = int(np.floor(x)), int(np.floor(y))
    return cx < 0 or cy < 0 or cx >= w or cy >= h or occ[cy, cx]


@jit_allocating
def _pass(occ, data, w_data, w_smooth, tolerance, max_its):
    """One smoothing pass over ``data``: the smoothed points, and whether it converged."""
    n = data.shape[0]
    new = data.copy()
    last = data.copy()
    its = 0
    change = tolerance
    while change >= tolerance:
        its += 1
        change = 0.0
        if its >= max_its:
            return last, False
        for i in range(1, n - 1):
            for j in range(2):
                y_i = new[i, j]
                moved = y_i + w_data * (data[i, j] - y_i)
                moved += w_smooth * (new[i + 1, j] + new[i - 1, j] - 2.0 * y_i)
                new[i, j] = moved
                change += abs(moved - y_i)
            if _blocked(occ, new[i, 0], new[i, 1]):
                return last, False
        last[:] = new
    return new, True


@jit_allocating
def _smooth(occ, points, w_data, w_smooth, tolerance, max_its, refinements):
    """Smooth ``points`` in place, segment by segment; returns the segments that stopped early."""
    n = points.shape[0]
    stopped = 0
    start = 0
    for idx in range(1, n):
        cusp = False
        if idx < n - 1:
            ax, ay = points[idx, 0] - points[idx - 1, 0], points[idx, 1] - points[idx - 1, 1]
            bx, by = points[idx + 1, 0] - points[idx, 0], points[idx + 1, 1] - points[idx, 1]
            cusp = ax * bx + ay * by < 0.0
        if cusp or idx == n - 1:
            if idx - start > 3:
                data = points[start : idx + 1]
                segment, ok = _pass(occ, data, w_data, w_smooth, tolerance, max_its)
                if not ok:
                    stopped += 1
                else:
                    for _ in range(refinements):
                        # a refinement that stops early keeps its last sweep and ends refining
                        segment, ok = _pass(occ, segment, w_data, w_smooth, tolerance, max_its)
                        if not ok:
                            break
                points[start : idx + 1] = segment
            start = idx
    return stopped
