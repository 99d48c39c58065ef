"""Path metrics: the study's columns, computed alike for every planner from its final path.

A path is a sequence of ``(x, y)`` points in cell units (cell ``(x, y)`` is the square
``[x, x + 1] × [y, y + 1]``): the centres of a grid planner's cells, its smoothed curve, or an
OMPL planner's states. Planners describe their paths very differently (a vertex per cell, one
every 0.1 cell, a few far apart), so every metric is a property of the curve alone: the same
curve given with other vertices, more of them, or points added on its straight pieces gets the
same values, floats within :data:`METRIC_TOLERANCE` and counts exactly (tested on L shapes,
zig-zags, smoothed arcs and random polylines densified at random). Definitions:

* **length** — the sum of the straight pieces between consecutive points (cells and metres).
* **samples** — the path cut into ``n = ⌈length / SAMPLE_STEP_CELLS⌉`` equal parts and
  sampled at the middle of each (:func:`planners.polyline.uniform_samples`): the points are
  equally spaced along the path, at most 0.1 cell apart, wherever its vertices are. Samples
  in the (closed) start and goal cells are left out: the query fixes them, whatever the planner
  does (a path that never leaves those two cells keeps all its samples).
* **minimum clearance** — the exact least Euclidean distance between the path, away from the
  start and goal cells, and any blocked cell's square (cells off the map count as blocked, as
  the safety matrix counts them by default), in cells and metres; 0 if it enters a blocked
  cell. Computed on the polyline (:func:`planners.clearance.polyline_clearance`), not on samples.
* **mean clearance** — the mean of the samples' exact clearances: the midpoint rule for the
  average along the path, within the step of it.
* **unsafe samples** — how many samples lie closer than the safety distance (by more than
  ``BORDER_EPS``: a sample at exactly that distance, common on grid paths, is safe); with
  ``samples`` it gives ``unsafe_fraction``, the share of the path's length inside the safety
  distance (its ends left out). The minimum clearance can be below the safety distance on a
  stretch shorter than a step that no sample sees.
* **turning points** — the path's corners: vertices where the heading changes by more than
  :data:`planners.polyline.TURN_EPS` (points on a straight piece and repeated points are none;
  :func:`planners.polyline.turns`);
  **total turning** — the sum of the absolute heading changes there, in radians.
* **maximum curvature** — the largest heading change along any stretch of the path one cell
  long (``CURVATURE_WINDOW_CELLS``, its far end left out), divided by that length, in 1/cell
  (:func:`planners.polyline.window_curvature`). A polyline turns only at its corners, so a lone
  corner of angle φ reads φ per cell however long its legs are: a grid path's 45° and 90°
  corners (they are at least a cell apart) read π/4 ≈ 0.785 and π/2 ≈ 1.571, an OMPL path's
  corners alike, and a smooth curve of radius R sampled every δ reads between 1/R and
  (1 + δ)/R per cell.
* **safety cost** — the paper's penalty ``m · d`` summed over the map cells the path passes
  after its start cell, each once (:func:`study.path_cells.passed_map_cells`: the exact cells
  whose square it crosses over a positive length; a diagonal through a grid vertex does not
  pass the two cells it only touches): for a grid path, the extra ``g`` that the
  ``penalty="cost"`` reading charges, so that ``length + safety cost`` is its objective.
* **unsafe cells** — how many of those cells, the goal cell left out too, have ``m > 0``
  (:func:`study.path_cells.unsafe_path_cells`): the cells the safety figures mark.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

from maps.grid import GridMap
from planners.clearance import clearances, polyline_clearance
from planners.polyline import ARC_EPS, turns, uniform_samples, window_curvature
from planners.security import PAPER_SAFETY_FACTOR, obstacle_influence
from study.path_cells import passed_map_cells, unsafe_path_cells

SAMPLE_STEP_CELLS = 0.1
CURVATURE_WINDOW_CELLS = 1.0
# How far apart (absolute, in each metric's unit) the float metrics of one curve described by
# different vertices may be: rounding of the arc lengths, nothing geometric.
METRIC_TOLERANCE = 1e-9
# Samples often fall exactly on a grid vertex or at exactly the safety distance (the middle of a
# grid path, say); within this (cells) a sample counts as on the border, whatever rounding says.
BORDER_EPS = ARC_EPS
# A start and goal cell that no path passes: a path that never leaves its end cells is measured
# whole.
_NOWHERE = np.array([np.iinfo(np.int32).min, np.iinfo(np.int32).min], dtype=np.int64)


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
    unsafe_cells: int

    def as_dict(self) -> dict[str, float | int]:
        """The metrics as a plain dictionary (for result rows)."""
        return asdict(self)


def _outside_squares(samples: np.ndarray, cells: np.ndarray) -> np.ndarray:
    """Mask of the ``samples`` outside the closed squares of all ``cells`` (by ``BORDER_EPS``)."""
    lo = cells[:, None, :] - BORDER_EPS
    hi = cells[:, None, :] + 1.0 + BORDER_EPS
    inside = np.all((samples[None] >= lo) & (samples[None] <= hi), axis=2)
    return ~inside.any(axis=0)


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
        Whether cells off the map count as obstacles for the safety cost and the unsafe cells
        (the clearances always count them).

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
    ends = np.floor(pts[[0, -1]]).astype(np.int64)
    samples = uniform_samples(pts, SAMPLE_STEP_CELLS)
    away = _outside_squares(samples, ends)
    clear = clearances(occ, samples[away] if away.any() else samples)
    least = polyline_clearance(occ, pts, ends[0], ends[1])
    if np.isinf(least):  # the path never leaves its end cells
        least = min(polyline_clearance(occ, pts, _NOWHERE, _NOWHERE), clear.min())
    least = float(least)
    length = float(np.hypot(*np.diff(pts, axis=0).T).sum()) if len(pts) > 1 else 0.0
    angles, _ = turns(pts)
    influence = obstacle_influence(
        grid, 2 * safety_distance_cells + 1, outside_blocked=outside_blocked
    )
    passed = passed_map_cells(grid, pts)
    safety_cost = float(influence[passed[:, 1], passed[:, 0]].sum()) * safety_factor
    unsafe = unsafe_path_cells(
        grid, pts, safety_distance_cells=safety_distance_cells, outside_blocked=outside_blocked
    )
    res = grid.resolution_m
    return PathMetrics(
        length_cells=length,
        length_m=length * res,
        min_clearance_cells=least,
        mean_clearance_cells=float(clear.mean()),
        min_clearance_m=least * res,
        mean_clearance_m=float(clear.mean()) * res,
        unsafe_samples=int(np.count_nonzero(clear < safety_distance_cells - BORDER_EPS)),
        samples=len(clear),
        turning_points=len(angles),
        total_turning_rad=float(angles.sum()),
        max_curvature=window_curvature(pts, CURVATURE_WINDOW_CELLS),
        safety_cost=safety_cost,
        unsafe_cells=len(unsafe),
    )
