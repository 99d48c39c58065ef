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
  sampled at the middle of each (:func:`planners.geometry.polyline.uniform_samples`): the points are
  equally spaced along the path, at most 0.1 cell apart, wherever its vertices are. Samples
  in the (closed) start and goal cells are left out: the query fixes them, whatever the planner
  does (a path that never leaves those two cells keeps all its samples).
* **minimum clearance** — the exact least Euclidean distance between the path, away from the
  start and goal cells, and any blocked cell's square (cells off the map count as blocked, as
  the safety matrix counts them by default), in cells and metres; 0 if it enters a blocked
  cell. Computed on the polyline (:func:`planners.geometry.clearance.polyline_clearance`), not on
  samples.
* **mean clearance** — the mean of the samples' exact clearances: the midpoint rule for the
  average along the path, within the step of it.
* **unsafe samples** — how many samples lie closer than the safety distance (by more than
  ``BORDER_EPS``: a sample at exactly that distance, common on grid paths, is safe); with
  ``samples`` it gives ``unsafe_fraction``, the share of the path's length inside the safety
  distance (its ends left out). The minimum clearance can be below the safety distance on a
  stretch shorter than a step that no sample sees.
* **turning points** — the path's corners: vertices where the heading changes by more than
  :data:`planners.geometry.polyline.TURN_EPS` (points on a straight piece and repeated points are
  none;
  :func:`planners.geometry.polyline.turns`);
  **total turning** — the sum of the absolute heading changes there, in radians.
* **maximum curvature** — the largest curvature along the path, in 1/cell
  (:func:`max_curvature`), read at the vertices where its heading changes. Where consecutive
  such vertices sample an arc (they turn the same way and the circle through each and its
  neighbours puts them at most ``MAX_ARC_GAP_RAD`` = 30° of it apart), each reads the curvature
  of that circle, so an arc of radius R reads 1/R however densely, coarsely or irregularly its
  vertices sample it; any other vertex is a corner and reads ``2 sin(φ/2) / SAMPLE_STEP_CELLS``
  for its turn φ, the circle through it and the points a sample step along its legs: a grid
  path's 45° and 90° corners read 7.65 and 14.14, more than any arc of radius 0.25 cell or more
  (at most 4).
* **safety cost** — the paper's penalty ``m · d`` summed over the map cells the path passes
  after its start cell, each once (:func:`study.path_cells.passed_map_cells`: the exact cells
  whose square it crosses over a positive length; a diagonal through a grid vertex does not
  pass the two cells it only touches): for a grid path, the extra ``g`` that the
  ``penalty="cost"`` reading charges, so that ``length + safety cost`` is its objective.
* **unsafe cells** — how many of those cells, the goal cell left out too, have ``m > 0``
  (:func:`study.path_cells.unsafe_path_cells`): the cells the safety figures mark.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from maps.grid import GridMap
from planners.costs.security import PAPER_SAFETY_FACTOR, obstacle_influence
from planners.geometry.clearance import clearances, polyline_clearance
from planners.geometry.polyline import ARC_EPS, bends, menger_curvatures, turns, uniform_samples
from study.path_cells import passed_map_cells, unsafe_path_cells

SAMPLE_STEP_CELLS = 0.1
# Consecutive vertices sample an arc if the circle through them puts them at most this far apart
# on it (radians): 12 vertices to a full circle or more. A vertex's two gaps add up to twice its
# turn, so a vertex turning by more than this is a corner: it reads 2 sin 15° / 0.1 = 5.18 or more.
MAX_ARC_GAP_RAD = math.pi / 6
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


def max_curvature(points) -> float:
    """The largest curvature along a polyline, in 1/cell: 1/R on an arc of radius R sampled at
    any spacing, more than 5 at a corner turning by more than 30°.

    A polyline is straight between its vertices and turns at them, so its curvature is 0 or
    infinite: a finite reading must decide what each vertex stands for. Only the vertices where
    the heading changes count (:func:`planners.geometry.polyline.bends`: points on straight pieces
    and repeated points are dropped, so the reading is a property of the curve), each with its two
    neighbours among them and the path's ends. On the circle through a vertex and its two
    neighbours, each neighbour lies some angle of arc away (the two angles add up to twice the
    vertex's turn); where both are at most :data:`MAX_ARC_GAP_RAD` (30°), the vertex
    *resolves* an arc. Two consecutive vertices that both resolve an arc and turn the same way
    are **samples of an arc**, and each reads the curvature of its circle
    (:func:`planners.geometry.polyline.menger_curvatures`). Any other vertex is a **corner**, where
    the path turns at a point, and reads ``2 sin(φ / 2) / h`` for its turn φ and the sample step
    ``h`` = :data:`SAMPLE_STEP_CELLS`: the curvature of the circle through the corner and the
    two points a step along its legs, whatever their lengths.

    Why: three points of a circle define it, so the circle through consecutive vertices is the
    arc they sample at every spacing, regular or not; a reading per length of path does not
    have that property. The heading change along a one-cell stretch, per cell, never exceeds
    the turn of an arc shorter than a cell, so a 90° arc of radius 0.5 reads π/2, as much as a
    sharp right angle; a circle through points a fixed arc length apart
    reads an arc's chords rather than the arc, so its value moves with the vertex spacing, and
    a coarsely sampled arc reads as corners. Corners, which have no radius, are read at the
    step on which every other metric samples the path, which puts them above any arc of radius
    0.25 cell or more.

    Parameters
    ----------
    points : array_like of float, shape (N, 2)
        The polyline's vertices in cell units, N ≥ 1.

    Returns
    -------
    float
        The largest reading over the vertices; 0 for a straight path or a single point.

    Raises
    ------
    ValueError
        If ``points`` holds no point.

    Notes
    -----
    *Arcs.* A polyline whose vertices lie on a circle of radius R reads 1/R at each of them,
    at any spacing, uniform or not, provided no two consecutive vertices are more than 30° of
    the circle apart and at least two vertices lie strictly inside the arc: 12 vertices to a
    full circle, 4 to a quarter (a vertex every 0.52 R or closer). The reading is exact but
    for the rounding of the vertices' coordinates, which the circle through three close points
    magnifies about R X / δ² times (X the coordinates' size, δ the spacing): within a relative
    1e-9 for vertices 0.01 cell to 0.52 R apart on radii of 0.25 to 10 cells a few cells from
    the origin (tested), 1e-8 at 0.002 cell on a radius of 10. Where an arc meets a
    tangent straight, the vertex there reads less than 1/R (its circle passes through a point
    of the straight, outside the arc), so an arc between straights reads 1/R too, and a path
    of arcs its tightest radius. A polygon whose sides touch the arc instead, each turning by
    Δφ, reads cos(Δφ / 2) / R, its vertices' circle. Arcs of radius 0.25 cell or more read at
    most 4.

    *Corners.* A vertex turning by more than 30° cannot resolve an arc, so it reads at least
    2 sin 15° / 0.1 = 5.18, more than any such arc: a grid path's 45° and 90° corners read
    7.65 and 14.14, a reversal 20 (the most a corner reads). A vertex turning by less is a
    corner where nothing shows an arc: a lone kink between straights, the single inner vertex
    of an arc sampled with three points, or a vertex with a neighbour more than 30° of their
    circle away (a corner cut by two close vertices between long legs); it reads more than 4
    where it turns by more than 2 arcsin(2h) ≈ 23.1°, less below (a 10° kink reads 1.74).

    *Limits.* An arc sampled more coarsely than 30° reads as corners. Consecutive vertices that
    resolve an arc are read as one however far apart: two 20° kinks 5 cells apart, between
    5-cell straights, read as the circle through them (about 0.07). A corner cut into two close
    vertices of about half its turn each reads as those: a 45° corner so cut reads 3.90. A
    smooth curve that is not a circle reads the circles through consecutive vertices, which
    tend to its own curvature as the spacing shrinks.

    Examples
    --------
    >>> round(max_curvature([(0, 0), (5, 0), (5, 5)]), 4)  # a right angle: 2 sin 45° / 0.1
    14.1421
    >>> quarter = np.linspace(0.0, np.pi / 2, 5)  # a vertex every 22.5° on a radius of 0.5
    >>> round(max_curvature(0.5 * np.stack([np.cos(quarter), np.sin(quarter)], axis=1)), 12)
    2.0
    >>> max_curvature([(0, 0), (1, 0), (3, 0)])
    0.0
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    if len(pts) == 0:
        raise ValueError("a path needs at least one point")
    vertices, turn = bends(pts)
    if not len(turn):
        return 0.0
    circle = menger_curvatures(vertices)
    legs = np.hypot(*np.diff(vertices, axis=0).T)
    on_arc, _ = arc_bends(legs, circle, turn)
    corner = 2.0 * np.sin(0.5 * np.abs(turn)) / SAMPLE_STEP_CELLS
    return float(np.where(on_arc, circle, corner).max())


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
        max_curvature=max_curvature(pts),
        safety_cost=safety_cost,
        unsafe_cells=len(unsafe),
    )


def arc_bends(
    legs: np.ndarray, circle: np.ndarray, turn: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Which bends of a path lie on an arc, by the rule of :func:`max_curvature`.

    A bend *resolves* an arc when the circle through it and its two neighbours (curvature
    ``circle``) puts each neighbour at most :data:`MAX_ARC_GAP_RAD` away on it and the bend turns
    by no more; two consecutive bends that both resolve an arc and turn the same way lie on one.

    Parameters
    ----------
    legs : ndarray, shape (n + 1,)
        The lengths of the pieces between the path's vertices.
    circle : ndarray, shape (n,)
        The Menger curvature at each bend (interior vertex).
    turn : ndarray, shape (n,)
        The signed turn at each bend, in radians.

    Returns
    -------
    on_arc : ndarray of bool, shape (n,)
        The bends that lie on an arc.
    same_arc : ndarray of bool, shape (n - 1,)
        For each piece between two bends, whether both lie on one arc.
    """
    # on a circle of curvature κ a chord of length l spans 2 arcsin(l κ / 2) of arc
    resolves = np.maximum(legs[:-1], legs[1:]) * circle <= 2.0 * math.sin(MAX_ARC_GAP_RAD / 2)
    # ... and a vertex on an arc turns by half its two gaps: no more than one gap may span
    # (the chord test alone passes a reversal, whose three points lie on a line)
    resolves &= np.abs(turn) <= MAX_ARC_GAP_RAD * (1.0 + 1e-9)
    same_arc = resolves[:-1] & resolves[1:] & (np.sign(turn[:-1]) == np.sign(turn[1:]))
    on_arc = np.zeros(len(turn), dtype=bool)
    on_arc[:-1] |= same_arc
    on_arc[1:] |= same_arc
    return on_arc, same_arc
