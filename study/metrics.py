"""Path metrics: the study's columns, computed alike for every planner from its final path.

A path is a sequence of ``(x, y)`` points in cell units (cell ``(x, y)`` is the square
``[x, x + 1] × [y, y + 1]``): the centres of a grid planner's cells, its smoothed curve, or an
OMPL planner's states. Definitions:

* **length** — the sum of the straight pieces between consecutive points (cells and metres).
* **clearance** — at each point of the path resampled at most ``SAMPLE_STEP_CELLS`` apart, the
  exact Euclidean distance to the nearest blocked cell's square (cells off the map count as
  blocked, as the safety matrix counts them by default); the minimum and the mean over those
  samples, in cells and metres. A point inside a blocked cell has clearance 0. Samples inside
  the start and goal cells are left out: the query fixes them, whatever the planner does (a
  path that never leaves those two cells keeps all its samples).
* **unsafe samples** — how many of those samples lie closer than the safety distance.
* **turning points** — vertices of the path (not of its resampling) where the heading changes;
  **total turning** — the sum of the absolute heading changes there, in radians.
* **maximum curvature** — the largest Menger curvature (1 / radius of the circle through three
  consecutive vertices), in 1/cell. A grid path's 45° and 90° corners have curvature 0.63 and
  1.41 per cell; a smoothed curve sampled finely approaches its true curvature.
* **safety cost** — the paper's penalty ``m · d`` summed over the cells the path enters (the
  cells of its samples, in order, the start cell excluded): the extra ``g`` that the
  ``penalty="cost"`` reading charges, so that ``length + safety cost`` is its objective.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from maps.grid import GridMap
from planners.clearance import clearances, outside_end_cells
from planners.polyline import resample
from planners.security import PAPER_SAFETY_FACTOR, obstacle_influence

SAMPLE_STEP_CELLS = 0.1
# Heading changes below this (radians) are floating-point noise on a straight line.
TURN_EPS = 1e-9


@dataclass(frozen=True)
class PathMetrics:
    """The metrics of one path (see the module docstring for definitions)."""

    length_cells: float
    length_m: float
    min_clearance_cells: float
    mean_clearance_cells: float
    min_clearance_m: float
    mean_clearance_m: float
    unsafe_samples: int
    samples: int
    turning_points: int
    total_turning_rad: float
    max_curvature: float
    safety_cost: float

    def as_dict(self) -> dict[str, float | int]:
        """The metrics as a plain dictionary (for result rows)."""
        return asdict(self)


def _turns(points: np.ndarray) -> np.ndarray:
    """Absolute heading change at each interior vertex (zero-length pieces dropped first)."""
    steps = np.diff(points, axis=0)
    steps = steps[np.hypot(steps[:, 0], steps[:, 1]) > 0]
    if len(steps) < 2:
        return np.zeros(0)
    heading = np.arctan2(steps[:, 1], steps[:, 0])
    change = np.diff(heading)
    return np.abs((change + np.pi) % (2 * np.pi) - np.pi)


def _max_menger_curvature(points: np.ndarray) -> float:
    a, b, c = points[:-2], points[1:-1], points[2:]
    if len(a) == 0:
        return 0.0
    ab, bc, ca = (np.hypot(*(q - p).T) for p, q in ((a, b), (b, c), (c, a)))
    cross = np.abs((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])
    denom = ab * bc * ca
    with np.errstate(divide="ignore", invalid="ignore"):
        k = np.where(denom > 0, 2.0 * cross / denom, 0.0)
    return float(k.max(initial=0.0))


def _entered_cells(samples: np.ndarray) -> np.ndarray:
    """The cells of ``samples`` in order, each change of cell once, the start cell left out."""
    cells = np.floor(samples).astype(np.int64)
    change = np.any(np.diff(cells, axis=0) != 0, axis=1)
    return cells[1:][change]


def path_metrics(
    grid: GridMap,
    points,
    *,
    safety_distance_cells: int = 1,
    safety_factor: float = PAPER_SAFETY_FACTOR,
    outside_blocked: bool = True,
) -> PathMetrics:
    """Compute :class:`PathMetrics` for a path on ``grid``.

    Parameters
    ----------
    grid : GridMap
        The map the path was planned on.
    points : array_like of float, shape (N, 2)
        The path in cell units (use cell centres, ``cell + 0.5``, for a cell path).
    safety_distance_cells : int
        The safety distance ``s``; the security matrix is ``(2s + 1) × (2s + 1)``.
    safety_factor : float
        The paper's ``d`` (5 by default).
    outside_blocked : bool
        Whether cells off the map count as obstacles for the safety cost.

    Examples
    --------
    >>> g = GridMap(np.zeros((3, 5), bool))
    >>> m = path_metrics(g, [(0.5, 1.5), (4.5, 1.5)])
    >>> m.length_cells, m.min_clearance_cells, m.turning_points  # the map's edge is 1 cell away
    (4.0, 1.0, 0)
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(pts) == 0:
        raise ValueError("a path needs at least one point")
    occ = np.ascontiguousarray(grid.occupancy)
    samples = resample(pts, SAMPLE_STEP_CELLS)
    ends = np.floor(samples[[0, -1]]).astype(np.int64)
    away = outside_end_cells(samples, ends[0], ends[1])
    clear = clearances(occ, samples[away] if away.any() else samples)
    length = float(np.hypot(*np.diff(pts, axis=0).T).sum()) if len(pts) > 1 else 0.0
    turns = _turns(pts)
    influence = obstacle_influence(
        grid, 2 * safety_distance_cells + 1, outside_blocked=outside_blocked
    )
    entered = _entered_cells(samples)
    inside = (
        (entered[:, 0] >= 0)
        & (entered[:, 1] >= 0)
        & (entered[:, 0] < grid.width)
        & (entered[:, 1] < grid.height)
    )
    entered = entered[inside]
    safety_cost = float(influence[entered[:, 1], entered[:, 0]].sum()) * safety_factor
    res = grid.resolution_m
    return PathMetrics(
        length_cells=length,
        length_m=length * res,
        min_clearance_cells=float(clear.min()),
        mean_clearance_cells=float(clear.mean()),
        min_clearance_m=float(clear.min()) * res,
        mean_clearance_m=float(clear.mean()) * res,
        unsafe_samples=int(np.count_nonzero(clear < safety_distance_cells)),
        samples=len(clear),
        turning_points=int(np.count_nonzero(turns > TURN_EPS)),
        total_turning_rad=float(turns.sum()),
        max_curvature=_max_menger_curvature(pts),
        safety_cost=safety_cost,
    )
