"""Shared by the planner tests: every planner configuration, and an independent oracle —
Dijkstra from ``scipy.sparse.csgraph`` on an explicitly built graph.

The graph is built from the movement model's definition with numpy, sharing no code with the
planners: a node per free cell, an edge per legal move (straight cost 1, diagonal √2; for
``"8"`` a diagonal needs both orthogonal cells free).
"""

from __future__ import annotations

import math

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import dijkstra

from planners import PLANNERS

# The planners whose paths are chains of the movement model's moves, and those that smooth.
# The any-angle planners (polylines) have their own oracle tests (``test_theta_star.py``).
CELL_PATH_PLANNERS = [name for name, spec in PLANNERS.items() if not spec.any_angle]
SMOOTHING_PLANNERS = [name for name, spec in PLANNERS.items() if "smooth" in spec.param_names]


def configurations() -> list[tuple[str, dict[str, str]]]:
    """Every length-cost grid-path planner with every combination of its parameters' values
    (movement aside). The safety-aware planners, whose cost model adds the paper's penalty or
    Nav2's inflation cost, have their own oracle tests (``test_safety_planners.py``,
    ``test_nav2_cost_planners.py``)."""
    out = []
    for name, spec in PLANNERS.items():
        if spec.costs is not None or spec.any_angle:
            continue
        combos: list[dict[str, str]] = [{}]
        for p in spec.params:
            # ompl_simplifier works inside OMPL only (tests/planners/test_ompl.py tests it)
            if p.name not in ("movement", "ompl_simplifier") and p.choices:
                combos = [{**c, p.name: v} for c in combos for v in p.choices]
        out += [(name, c) for c in combos]
    return out


CONFIGS = configurations()
IDS = [f"{n}-{'-'.join(c.values()) or 'default'}" for n, c in CONFIGS]

_STRAIGHT = [(1, 0), (0, 1), (-1, 0), (0, -1)]
_DIAGONAL = [(1, 1), (-1, 1), (-1, -1), (1, -1)]


def graph(occ: np.ndarray, movement: str, enter_cost: np.ndarray | None = None):
    """The sparse adjacency matrix of the free cells of ``occ`` (index ``y * W + x``)."""
    h, w = occ.shape
    free = ~occ
    rows, cols, weights = [], [], []
    moves = _STRAIGHT if movement == "4" else _STRAIGHT + _DIAGONAL
    ys, xs = np.nonzero(free)
    for dx, dy in moves:
        tx, ty = xs + dx, ys + dy
        ok = (tx >= 0) & (tx < w) & (ty >= 0) & (ty < h)
        ok[ok] &= free[ty[ok], tx[ok]]
        if dx and dy and movement == "8":
            ok[ok] &= free[ys[ok], tx[ok]] & free[ty[ok], xs[ok]]
        step = math.sqrt(2.0) if dx and dy else 1.0
        extra = enter_cost[ty[ok], tx[ok]] if enter_cost is not None else 0.0
        rows.append(ys[ok] * w + xs[ok])
        cols.append(ty[ok] * w + tx[ok])
        weights.append(np.broadcast_to(step + extra, ok.sum()).astype(float))
    n = h * w
    return coo_matrix(
        (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
    ).tocsr()


def distances(occ: np.ndarray, movement: str, start, enter_cost=None) -> np.ndarray:
    """Least costs from ``start`` ``(x, y)`` to every cell, shape ``(H, W)`` (``inf`` = none)."""
    h, w = occ.shape
    d = dijkstra(graph(occ, movement, enter_cost), indices=start[1] * w + start[0])
    return d.reshape(h, w)
