"""Exact clearance: the distance from points to the nearest blocked cell of a grid.

Points are in cell units (cell ``(x, y)`` is the square ``[x, x + 1] × [y, y + 1]``); cells off
the map count as blocked, so the map's edge is an obstacle too.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True)
def _square_distance(px, py, cx, cy):
    dx = max(cx - px, 0.0, px - (cx + 1.0))
    dy = max(cy - py, 0.0, py - (cy + 1.0))
    return math.sqrt(dx * dx + dy * dy)


@njit(cache=True)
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


def outside_end_cells(samples: np.ndarray, start_cell, goal_cell) -> np.ndarray:
    """Mask of the ``samples`` (cell units) that lie in neither the start nor the goal cell.

    Clearance is judged away from a path's ends: the query fixes them, whatever the planner does.
    """
    cells = np.floor(samples).astype(np.int64)
    return np.any(cells != np.asarray(start_cell), axis=1) & np.any(
        cells != np.asarray(goal_cell), axis=1
    )
