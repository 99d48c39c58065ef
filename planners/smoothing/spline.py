"""Cubic-spline smoothing of a grid path's corners (the paper's section II.B, last part).

This is the paper's literal reading, ``smoother="paper"`` (:mod:`planners.smoothing.smoothers`); the
default smoother is :mod:`planners.smoothing.arcs`, which keeps the promises this one breaks (its
repairs can make the curve loop, turn more than the cell path and bend tighter than any robot can).

A natural cubic spline (``scipy.interpolate.CubicSpline``, parametrised by cumulative chord
length) is fitted through the centres of the path's turning points, start and goal included and
fixed, and sampled at most ``step`` cells apart. The paper stops there; a spline through turning
points can cut a corner or bulge into a wall, so every sampled piece is checked exactly against
the grid (:mod:`planners.geometry.traversal`, with the movement model's corner rule) and repaired
until it is free:

1. a colliding piece between two knots that still has path cells between them gets the middle
   one of those cells as a new knot, and the spline is fitted again (the new knot pulls the curve
   back onto the path locally);
2. a colliding piece between two *adjacent* path cells — nothing left to insert — is replaced by
   the straight move between their centres, which is a legal grid move and therefore free.

With ``keep_clearance``, a piece that comes closer to an obstacle than the cell path ever does
(away from the start and goal cells) is repaired the same way: a spline cuts corners, and
cutting the corner of a piece of furniture is exactly what the safety matrix was for.

Each insertion or replacement counts as one repair. The curve is C² wherever step 2 was not
needed; points are in cell units (cell ``(x, y)`` spans ``[x, x + 1) × [y, y + 1)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from planners.geometry.clearance import polyline_clearance
from planners.geometry.polyline import resample
from planners.geometry.traversal import colliding_segments

if TYPE_CHECKING:
    import scipy.interpolate

DEFAULT_STEP_CELLS = 0.1


@dataclass(frozen=True)
class SmoothedPath:
    """The result of :func:`smooth_cells`.

    Attributes
    ----------
    points : ndarray of float, shape (N, 2)
        ``(x, y)`` points in cell units, from the start cell's centre to the goal cell's centre.
    repairs : int
        Knots inserted plus pieces replaced by straight moves to make the curve collision-free.
    knots : ndarray of int, shape (K,)
        Indices into the cell path of the spline's final knots.
    straight_pieces : int
        How many knot intervals ended as straight moves (step 2 above).
    """

    points: np.ndarray
    repairs: int
    knots: np.ndarray
    straight_pieces: int


def turning_indices(cells: np.ndarray) -> np.ndarray:
    """Indices of the start, the goal and every cell where the path changes direction."""
    n = len(cells)
    if n <= 2:
        return np.arange(n)
    steps = np.diff(cells, axis=0)
    turns = np.nonzero(np.any(steps[1:] != steps[:-1], axis=1))[0] + 1
    return np.concatenate(([0], turns, [n - 1]))


def smooth_cells(
    occupancy: np.ndarray,
    cells,
    *,
    corner_cutting: bool = False,
    step: float = DEFAULT_STEP_CELLS,
    keep_clearance: bool = False,
) -> SmoothedPath:
    """Smooth a valid cell path into a collision-free curve through its turning points.

    Parameters
    ----------
    occupancy : ndarray of bool, shape (H, W)
        ``True`` = blocked; the path's cells must be free and its moves legal.
    cells : array_like of int, shape (N, 2)
        The path as ``(x, y)`` cells, start first.
    corner_cutting : bool
        The movement model's corner rule (``True`` only for ``"8-corner-cutting"``).
    step : float
        Largest distance between consecutive output points, in cells.
    keep_clearance : bool
        Also repair the pieces that come closer to an obstacle than the cell path ever does
        (away from the start and goal cells), so that smoothing never makes the path less safe.

    Examples
    --------
    >>> occ = np.zeros((3, 3), dtype=bool)
    >>> s = smooth_cells(occ, [(0, 0), (1, 0), (2, 0), (2, 1), (2, 2)])
    >>> s.points[0].tolist(), s.points[-1].tolist(), s.repairs
    ([0.5, 0.5], [2.5, 2.5], 0)
    """
    if not (isinstance(step, (int, float)) and math.isfinite(step) and step > 0):
        raise ValueError(f"step must be a positive number of cells, got {step!r}")
    cells = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    if len(cells) == 0:
        raise ValueError("cannot smooth an empty path")
    centres = cells + 0.5
    occ = np.ascontiguousarray(occupancy, dtype=np.bool_)
    floor = _path_clearance(occ, cells) if keep_clearance else 0.0
    knots = list(turning_indices(cells))
    straight: set[int] = set()  # knot-interval start indices (into cells) drawn as straight moves
    repairs = 0
    while True:
        pieces = _sample_pieces(centres, knots, straight, step)
        bad = [
            i
            for i, piece in enumerate(pieces)
            if knots[i] not in straight
            and (
                colliding_segments(occ, piece, corner_cutting).any()
                or _closer_than(occ, piece, floor, cells[0], cells[-1])
            )
        ]
        if not bad:
            break
        for i in reversed(bad):  # reversed: inserting keeps the earlier indices valid
            a, b = knots[i], knots[i + 1]
            if b - a > 1:
                knots.insert(i + 1, (a + b) // 2)
            else:
                straight.add(a)
            repairs += 1
    points = np.concatenate([pieces[0]] + [p[1:] for p in pieces[1:]]) if pieces else centres[:1]
    return SmoothedPath(
        points=points,
        repairs=repairs,
        knots=np.asarray(knots, dtype=np.int64),
        straight_pieces=len(straight),
    )


def _path_clearance(occupancy: np.ndarray, cells: np.ndarray) -> float:
    """The exact least clearance of the cell path (straight moves between centres), away from
    its end cells (0 for a path that never leaves them: no floor to keep)."""
    least = polyline_clearance(occupancy, cells + 0.5, cells[0], cells[-1])
    return float(least) if math.isfinite(least) else 0.0


def _closer_than(occupancy, piece, floor, start_cell, goal_cell) -> bool:
    """Whether a piece of the curve (the polyline of its points, as returned) comes nearer an
    obstacle than ``floor`` anywhere away from the path's end cells, exactly."""
    if floor <= 0.0:
        return False
    # A hair of tolerance: the straight moves themselves must pass their own floor.
    return bool(polyline_clearance(occupancy, piece, start_cell, goal_cell) < floor - 1e-9)


def _sample_pieces(
    centres: np.ndarray, knots: list[int], straight: set[int], step: float
) -> list[np.ndarray]:
    """Sample the curve between each pair of consecutive knots, ends included and exact."""
    knot_points = centres[knots]
    if len(knots) < 2:
        return []
    chord = np.linalg.norm(np.diff(knot_points, axis=0), axis=1)
    s = np.concatenate(([0.0], np.cumsum(chord)))
    # scipy.interpolate is imported here: only the paper's spline needs it.
    from scipy.interpolate import CubicSpline

    spline = CubicSpline(s, knot_points, axis=0, bc_type="natural") if len(knots) > 2 else None
    pieces = []
    for i in range(len(knots) - 1):
        a, b = knot_points[i], knot_points[i + 1]
        if spline is None or knots[i] in straight:
            piece = resample([a, b], step)
        else:
            piece = _dense(spline, s[i], s[i + 1], step)
        piece[0], piece[-1] = a, b  # the knots themselves, not their floating-point images
        pieces.append(piece)
    return pieces


def _dense(spline: scipy.interpolate.CubicSpline, s0: float, s1: float, step: float) -> np.ndarray:
    """Sample ``spline`` on ``[s0, s1]`` finely enough that no two points are ``step`` apart."""
    count = max(2, math.ceil((s1 - s0) / step) + 1)
    while True:
        piece = spline(np.linspace(s0, s1, count))
        gaps = np.linalg.norm(np.diff(piece, axis=0), axis=1)
        if gaps.max(initial=0.0) <= step:
            return piece
        count = 2 * count - 1
