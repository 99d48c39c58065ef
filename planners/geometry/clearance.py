"""Exact clearance: the distance from points and segments to the nearest blocked cell of a grid.

Points are in cell units (cell ``(x, y)`` is the square ``[x, x + 1] × [y, y + 1]``); cells off
the map count as blocked, so the map's edge is an obstacle too. A segment's clearance is the
least distance between it and any blocked square, computed exactly (no sampling): for a segment
and a square that do not meet, the least distance is attained at an endpoint of the segment or
at a corner of the square.
"""

from __future__ import annotations

import math

import numpy as np

from planners.geometry.traversal import clip_interval
from planners.kernels.jit import jit_allocating


@jit_allocating
def _square_distance(px, py, cx, cy):
    dx = max(cx - px, 0.0, px - (cx + 1.0))
    dy = max(cy - py, 0.0, py - (cy + 1.0))
    return math.sqrt(dx * dx + dy * dy)


@jit_allocating
def clearances(occupancy, points):
    """Exact distance from each point to the nearest blocked (or off-map) cell square.

    Searches square rings of cells around each point's cell outward; a cell in ring ``r`` is at
    least ``r - 1`` away, so the search stops once the best distance found is no more than that.
    """
    h, w = occupancy.shape
    out = np.empty(points.shape[0], dtype=np.float64)
    for i in range(points.shape[0]):
        px, py = points[i, 0], points[i, 1]
        qx, qy = math.floor(px), math.floor(py)
        best = math.inf
        r = 0
        while r - 1 < best:
            for cy in range(qy - r, qy + r + 1):
                ring_row = cy == qy - r or cy == qy + r
                cx = qx - r
                while cx <= qx + r:
                    if cx < 0 or cy < 0 or cx >= w or cy >= h or occupancy[cy, cx]:
                        d = _square_distance(px, py, float(cx), float(cy))
                        if d < best:
                            best = d
                    # inside the ring's interior rows only its two end cells belong to the ring
                    cx = cx + 1 if ring_row or cx == qx + r else qx + r
            r += 1
        out[i] = best
    return out


@jit_allocating
def _point_segment_distance(px, py, x0, y0, dx, dy):
    length2 = dx * dx + dy * dy
    t = 0.0 if length2 == 0.0 else min(max(((px - x0) * dx + (py - y0) * dy) / length2, 0.0), 1.0)
    return math.hypot(x0 + t * dx - px, y0 + t * dy - py)


@jit_allocating
def _segment_square_distance(x0, y0, dx, dy, cx, cy):
    """Exact distance between the segment ``p0 + t·(dx, dy)`` and the closed square of a cell."""
    t_in, t_out = clip_interval(x0, y0, dx, dy, cx, cy)
    if t_in <= t_out:
        return 0.0
    d = min(_square_distance(x0, y0, cx, cy), _square_distance(x0 + dx, y0 + dy, cx, cy))
    for kx in (cx, cx + 1.0):
        for ky in (cy, cy + 1.0):
            d = min(d, _point_segment_distance(kx, ky, x0, y0, dx, dy))
    return d


@jit_allocating
def segment_clearance(occupancy, x0, y0, x1, y1, limit, stop=-1.0):
    """``min(limit, d)``, ``d`` the exact distance from the segment to the nearest blocked square.

    Only the cells within ``limit`` of the segment are visited, column by column from
    ``(x0, y0)``'s side (as :func:`planners.geometry.traversal.segment_is_free` does), so a check
    "is the clearance at least ``c``" costs the segment's length times ``2c + 3`` cells. With
    ``stop``, the search ends as soon as a square nearer than ``stop`` is found (and returns
    that square's distance): enough to reject a line.
    """
    h, w = occupancy.shape
    best = limit
    dx, dy = x1 - x0, y1 - y0
    c_lo = math.floor(min(x0, x1) - limit) - 1
    c_hi = math.floor(max(x0, x1) + limit)
    forward = x0 <= x1
    for i in range(c_hi - c_lo + 1):
        cx = c_lo + i if forward else c_hi - i
        # the segment's y-extent over the x-window of points that can be within `best` of column cx
        if dx == 0.0:
            ya, yb = y0, y1
        else:
            ta = min(max((cx - best - x0) / dx, 0.0), 1.0)
            tb = min(max((cx + 1.0 + best - x0) / dx, 0.0), 1.0)
            ya, yb = y0 + ta * dy, y0 + tb * dy
        r_lo = math.floor(min(ya, yb) - best) - 1
        r_hi = math.floor(max(ya, yb) + best)
        for cy in range(r_lo, r_hi + 1):
            if cx < 0 or cy < 0 or cx >= w or cy >= h or occupancy[cy, cx]:
                d = _segment_square_distance(x0, y0, dx, dy, float(cx), float(cy))
                if d < best:
                    best = d
                    if best < stop:
                        return best
    return best


@jit_allocating
def _end_cuts(x0, y0, dx, dy, start_cell, goal_cell):
    """The parameter intervals of ``p0 + t·(dx, dy)`` inside the closed squares of the start and
    goal cells, in order of entry (an empty interval has ``t_in > t_out``)."""
    a_in, a_out = clip_interval(x0, y0, dx, dy, float(start_cell[0]), float(start_cell[1]))
    b_in, b_out = clip_interval(x0, y0, dx, dy, float(goal_cell[0]), float(goal_cell[1]))
    if b_in <= b_out and (a_in > a_out or b_in < a_in):
        return b_in, b_out, a_in, a_out
    return a_in, a_out, b_in, b_out


@jit_allocating
def _outside_parts(x0, y0, dx, dy, start_cell, goal_cell):
    """The parameter intervals of ``p0 + t·(dx, dy)``, ``t ∈ [0, 1]``, outside the closed squares
    of the start and goal cells: three ``(t_a, t_b)`` pairs, flat, an unused one with
    ``t_a >= t_b`` (scalars, not an array: this runs once per line checked)."""
    c0, c1, c2, c3 = _end_cuts(x0, y0, dx, dy, start_cell, goal_cell)
    if c0 > c1:  # meets neither end cell (the cuts are ordered: a valid one comes first)
        return 0.0, 0.0, 0.0, 0.0, 0.0, 1.0
    t = c1
    q_lo, q_hi = t, t
    if c2 <= c3:
        q_lo, q_hi = t, c2
        t = max(t, c3)
    return 0.0, c0, q_lo, q_hi, t, 1.0


@jit_allocating
def outside_clearance(occupancy, x0, y0, x1, y1, start_cell, goal_cell, limit, stop=-1.0):
    """:func:`segment_clearance` of the parts of the segment outside the start and goal cells
    (``limit`` when the segment lies wholly inside them)."""
    dx, dy = x1 - x0, y1 - y0
    best = limit
    a0, b0, a1, b1, a2, b2 = _outside_parts(x0, y0, dx, dy, start_cell, goal_cell)
    for ta, tb in ((a0, b0), (a1, b1), (a2, b2)):
        if ta >= tb:
            continue
        d = segment_clearance(
            occupancy, x0 + ta * dx, y0 + ta * dy, x0 + tb * dx, y0 + tb * dy, best, stop
        )
        if d < best:
            best = d
            if best < stop:
                return best
    return best


@jit_allocating
def polyline_clearance(occupancy, points, start_cell, goal_cell):
    """Exact least clearance of a polyline away from the start and goal cells (``inf`` if it
    never leaves them).

    Until a first clearance is known, a part's search radius is the clearance of its midpoint
    plus half its length, so the nearest obstacle is always within reach; after that, only what
    is nearer than the best so far is looked for.
    """
    best = math.inf
    mid = np.empty((1, 2))
    for i in range(points.shape[0] - 1):
        x0, y0 = points[i, 0], points[i, 1]
        dx, dy = points[i + 1, 0] - x0, points[i + 1, 1] - y0
        a0, b0, a1, b1, a2, b2 = _outside_parts(x0, y0, dx, dy, start_cell, goal_cell)
        for ta, tb in ((a0, b0), (a1, b1), (a2, b2)):
            if ta >= tb:
                continue
            ax, ay = x0 + ta * dx, y0 + ta * dy
            bx, by = x0 + tb * dx, y0 + tb * dy
            reach = best
            if best == math.inf:
                mid[0, 0], mid[0, 1] = 0.5 * (ax + bx), 0.5 * (ay + by)
                reach = clearances(occupancy, mid)[0] + 0.5 * math.hypot(bx - ax, by - ay) + 1e-9
            best = min(best, segment_clearance(occupancy, ax, ay, bx, by, reach))
    return best


def outside_end_cells(samples: np.ndarray, start_cell, goal_cell) -> np.ndarray:
    """Mask of the ``samples`` (cell units) that lie in neither the start nor the goal cell.

    Clearance is judged away from a path's ends: the query fixes them, whatever the planner does.
    """
    cells = np.floor(samples).astype(np.int64)
    return np.any(cells != np.asarray(start_cell), axis=1) & np.any(
        cells != np.asarray(goal_cell), axis=1
    )
