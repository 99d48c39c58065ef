"""The motion a robot makes along a path: straight pieces, turns at its bends, arcs it follows.

A path is a polyline of points in metres in the map's frame (:func:`map_metres` converts a
planner's points in cell units). The robot's centre follows it exactly: along each piece it
heads along the piece; at each bend (a vertex where the heading changes,
:func:`planners.geometry.polyline.bends`) it turns from the one heading to the next, standing on the
vertex. Points on straight pieces and repeated points change nothing. The query gives no start
or goal heading, so the robot starts heading along the first piece and ends along the last.

A bend is one of two kinds, by the rule of the path metrics' curvature
(:func:`study.metrics.max_curvature`): where consecutive bends sample an arc (they turn the
same way and the circle through each and its neighbours puts them at most
:data:`study.metrics.MAX_ARC_GAP_RAD` of it apart) the robot follows the arc's tangent without
stopping, at that circle's curvature; every other bend is a **corner**, where the path has no
radius: a differential drive stops and turns in place there, a car-like one cannot follow the
path at all. The rule depends on the curve, not on its units or on how densely it is sampled.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from maps.grid import GridMap
from planners.geometry.polyline import bends, menger_curvatures
from study.metrics import arc_bends

# Points nearer than this (m) are one point.
_SAME_POINT_M = 1e-12


@dataclass(frozen=True)
class Motion:
    """A path reduced to what the robot does along it.

    Attributes
    ----------
    vertices : numpy.ndarray of float, shape (M + 2, 2)
        The first point, the M bends, the last point (one point for a path that never moves).
    headings : numpy.ndarray of float, shape (M + 1,)
        The heading of each piece between consecutive vertices (radians, counterclockwise from
        ``x``).
    turn : numpy.ndarray of float, shape (M,)
        The signed heading change at each bend (radians, left positive; a reversal turns by -π).
    curvature : numpy.ndarray of float, shape (M,)
        Each bend's curvature (1/m): its circle's on an arc, ``inf`` at a corner.
    corner : numpy.ndarray of bool, shape (M,)
        Which bends are corners.
    lengths : numpy.ndarray of float, shape (M + 1,)
        The pieces' lengths (m).
    arc_piece : numpy.ndarray of bool, shape (M + 1,)
        Which pieces lie between two bends of one arc: the robot is on that arc along them.
    """

    vertices: np.ndarray
    headings: np.ndarray
    turn: np.ndarray
    curvature: np.ndarray
    corner: np.ndarray
    lengths: np.ndarray
    arc_piece: np.ndarray

    @property
    def turns_in_place(self) -> int:
        """How many corners the path has (turns in place for a differential drive)."""
        return int(np.count_nonzero(self.corner))

    @property
    def turn_in_place_rad(self) -> float:
        """The total absolute turn at the corners (radians)."""
        return float(np.abs(self.turn[self.corner]).sum())


def path_motion(points_m) -> Motion:
    """The :class:`Motion` of a path (see the module docstring).

    Parameters
    ----------
    points_m : array_like of float, shape (N, 2)
        The path's points in metres, N ≥ 1, finite.

    Returns
    -------
    Motion

    Raises
    ------
    ValueError
        If there is no point or a coordinate is not finite.

    Examples
    --------
    >>> m = path_motion([(0.0, 0.0), (1.0, 0.0), (1.0, 2.0)])
    >>> m.turns_in_place, round(m.turn_in_place_rad, 4), m.lengths.tolist()
    (1, 1.5708, [1.0, 2.0])
    """
    pts = np.asarray(points_m, dtype=np.float64).reshape(-1, 2)
    if len(pts) == 0:
        raise ValueError("a path needs at least one point")
    if not np.isfinite(pts).all():
        raise ValueError("a path's coordinates must be finite numbers")
    # A point repeated in place (to within rounding, as resampling leaves one) is no motion:
    # no piece, no bend, no stop.
    pts = pts[np.r_[True, np.hypot(*np.diff(pts, axis=0).T) > _SAME_POINT_M]]
    vertices, turn = bends(pts)
    steps = np.diff(vertices, axis=0)
    lengths = np.hypot(steps[:, 0], steps[:, 1]) if len(vertices) > 1 else np.zeros(0)
    if len(lengths) and lengths.max() == 0.0:  # a path that never moves
        vertices, lengths = vertices[:1], np.zeros(0)
    headings = np.arctan2(steps[:, 1], steps[:, 0]) if len(lengths) else np.zeros(0)
    circle = menger_curvatures(vertices)
    # The path metrics' rule for telling arcs from corners.
    on_arc, same_arc = arc_bends(lengths, circle, turn)
    arc_piece = np.zeros(len(lengths), dtype=bool)
    arc_piece[1:-1] = same_arc
    return Motion(
        vertices=vertices,
        headings=headings,
        turn=turn,
        curvature=np.where(on_arc, circle, np.inf),
        corner=~on_arc,
        lengths=lengths,
        arc_piece=arc_piece,
    )


def map_metres(grid: GridMap, points_cells) -> np.ndarray:
    """A planner's points in cell units (``x`` the column, ``y`` the row from the top, cell
    ``(x, y)`` the square ``[x, x + 1] × [y, y + 1]``) as metres in the map's frame (``x``
    right, ``y`` up, the map's lower-left corner at the origin), where turning left is
    counterclockwise. The map's own origin in the world is a rigid motion, which changes no
    distance, so it is left out.

    >>> map_metres(GridMap([[0, 0], [0, 0]], resolution_m=0.5), [(0.5, 1.5)]).tolist()
    [[0.25, 0.25]]
    """
    pts = np.asarray(points_cells, dtype=np.float64).reshape(-1, 2)
    return np.stack([pts[:, 0], grid.height - pts[:, 1]], axis=1) * grid.resolution_m
