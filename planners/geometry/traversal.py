"""Exact collision checking of straight segments against an occupancy grid.

Coordinates are in cell units: cell ``(x, y)`` is the square ``[x, x + 1] × [y, y + 1]`` and its
centre is ``(x + 0.5, y + 0.5)``; everything off the map counts as blocked. There is no sampling,
so no step is small enough to miss a thin wall or a clipped corner:

* ``corner_cutting=False`` (the ``"4"`` and ``"8"`` movement models): a segment is free only if
  every cell whose *closed* square it meets is free. Passing exactly through a grid vertex meets
  all four cells there, so a diagonal squeeze between two blocked cells is a collision, exactly as
  the grid move that needs both side cells free.
* ``corner_cutting=True`` (``"8-corner-cutting"``): a segment is free if every cell it meets over
  a positive length is free; touching a blocked cell at a single point, as the corner-cutting
  diagonal move does, is allowed.

Each cell is tested with a Liang–Barsky clip of the segment against its square; only the cells of
the columns the segment spans, within one row of its extent in each column, are visited.
:func:`segment_check` also counts the cells it examined (the cells the segment meets, in order,
up to the first blocked one): a measure of a check's work that does not depend on the language
the checker is written in.
"""

from __future__ import annotations

import math

import numpy as np

from planners.kernels.jit import jit_allocating

# Parameter-space tolerance for "meets at exactly one point": clip bounds computed from x and
# from y for the same geometric point may differ in the last bits.
_TOUCH_EPS = 1e-12


@jit_allocating
def clip_interval(x0, y0, dx, dy, cx, cy):
    """The parameter interval ``[t_in, t_out]`` of ``p0 + t·(dx, dy)``, ``t ∈ [0, 1]``, inside the
    closed square of cell ``(cx, cy)``; ``t_in > t_out`` when they do not meet."""
    t_in, t_out = 0.0, 1.0
    for p0, d, lo in ((x0, dx, cx), (y0, dy, cy)):
        hi = lo + 1.0
        if d == 0.0:
            if p0 < lo or p0 > hi:
                return 1.0, 0.0
        else:
            a, b = (lo - p0) / d, (hi - p0) / d
            if a > b:
                a, b = b, a
            t_in = max(t_in, a)
            t_out = min(t_out, b)
    return t_in, t_out


@jit_allocating
def segment_is_free(occupancy, x0, y0, x1, y1, corner_cutting):
    """Whether the segment from ``(x0, y0)`` to ``(x1, y1)`` (cell units) stays in free cells.

    Parameters
    ----------
    occupancy : ndarray of bool, shape (H, W)
        ``True`` = blocked.
    x0, y0, x1, y1 : float
        The endpoints.
    corner_cutting : bool
        Allow single-point contact with blocked cells (see the module docstring).
    """
    return segment_check(occupancy, x0, y0, x1, y1, corner_cutting) > 0


@jit_allocating
def segment_check(occupancy, x0, y0, x1, y1, corner_cutting):
    """The verdict of :func:`segment_is_free` and the number of cells examined, in one integer.

    The cells are examined in the order the segment meets them from ``(x0, y0)``: the columns
    it spans in its x direction, and within a column the rows in its y direction. A cell is
    examined when the segment meets it under the corner rule (and always when it holds an
    endpoint); the check stops at the first blocked or off-map cell examined.

    Returns
    -------
    int
        ``+n`` when the segment is free (``n`` = every cell it meets), ``-n`` when it is not
        (``n`` = the cells examined up to and including the first blocked one). ``n >= 1``.
    """
    h, w = occupancy.shape
    dx, dy = x1 - x0, y1 - y0
    # the endpoints' cells (half-open convention) count as met even at a single point, so
    # that under the corner-cutting rule an endpoint in a blocked cell is still a collision
    ex0, ey0 = math.floor(x0), math.floor(y0)
    ex1, ey1 = math.floor(x1), math.floor(y1)
    c_lo = math.ceil(min(x0, x1)) - 1
    c_hi = math.floor(max(x0, x1))
    forward = x0 <= x1
    upward = y0 <= y1
    examined = 0
    for i in range(c_hi - c_lo + 1):
        cx = c_lo + i if forward else c_hi - i
        # the segment's y-extent within the closed column [cx, cx + 1]
        if dx == 0.0:
            ya, yb = y0, y1
        else:
            ta = min(max((cx - x0) / dx, 0.0), 1.0)
            tb = min(max((cx + 1.0 - x0) / dx, 0.0), 1.0)
            ya, yb = y0 + ta * dy, y0 + tb * dy
        r_lo = math.ceil(min(ya, yb)) - 2
        r_hi = math.floor(max(ya, yb)) + 1
        for j in range(r_hi - r_lo + 1):
            cy = r_lo + j if upward else r_hi - j
            t_in, t_out = clip_interval(x0, y0, dx, dy, float(cx), float(cy))
            if corner_cutting:
                meets = t_out - t_in > _TOUCH_EPS
            else:
                meets = t_out - t_in >= -_TOUCH_EPS
            if not meets and not ((cx == ex0 and cy == ey0) or (cx == ex1 and cy == ey1)):
                continue
            examined += 1
            if cx < 0 or cy < 0 or cx >= w or cy >= h or occupancy[cy, cx]:
                return -examined
    return examined


def colliding_segments(
    occupancy: np.ndarray, points: np.ndarray, corner_cutting: bool
) -> np.ndarray:
    """Boolean mask over the ``N - 1`` segments of ``points``: ``True`` where a segment collides."""
    occ = np.ascontiguousarray(occupancy, dtype=np.bool_)
    pts = np.ascontiguousarray(points, dtype=np.float64)
    return _colliding_mask(occ, pts, corner_cutting)


@jit_allocating
def _colliding_mask(occupancy, points, corner_cutting):
    out = np.zeros(max(points.shape[0] - 1, 0), dtype=np.bool_)
    for i in range(points.shape[0] - 1):
        out[i] = not segment_is_free(
            occupancy,
            points[i, 0],
            points[i, 1],
            points[i + 1, 0],
            points[i + 1, 1],
            corner_cutting,
        )
    return out
