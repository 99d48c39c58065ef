"""The smoothers by name (:data:`SMOOTHERS`): one call that turns a cell path into a smoothed curve.

Each entry of the table says what it is in one line (the registry's help text for the
``smoother`` parameter is made from these) and names the function that runs it. A new smoother is
a module in this package and one entry here.

Every smoother's curve is measured alike by :func:`tight_turns`: the runs of consecutive points
where the Menger curvature (of the curve sampled no more than :data:`SAMPLE_STEP_CELLS` apart)
exceeds ``1 / min_turn_radius``.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from planners.kernels.jit import jit_allocating
from planners.smoothing.arcs import DEFAULT_MIN_TURN_RADIUS_CELLS, smooth_shortcut_arcs
from planners.smoothing.nav2_simple import smooth_nav2_simple
from planners.smoothing.spline import smooth_cells

SAMPLE_STEP_CELLS = 0.1
# Relative slack on the curvature bound: an arc of exactly the minimum radius is not tight.
_CURVATURE_SLACK = 1e-6


@dataclass(frozen=True)
class Smoothed:
    """A smoothed path and what it took.

    Attributes
    ----------
    points : ndarray of float, shape (N, 2)
        The curve in cell units, from the start cell's centre to the goal cell's centre.
    repairs : int
        The smoother's own repairs, as its entry's :attr:`Smoother.repairs` says.
    """

    points: np.ndarray
    repairs: int


@dataclass(frozen=True)
class Smoother:
    """A smoother in the table: what it does, and the function that runs it.

    Attributes
    ----------
    summary : str
        One line: what the smoother does and what it promises.
    repairs : str
        What its count of repairs counts.
    run : callable
        ``run(occupancy, cells, *, corner_cutting, keep_clearance, min_turn_radius,
        resolution_m)`` → ``(points, repairs)``; each smoother reads the arguments it has a use
        for.
    """

    summary: str
    repairs: str
    run: Callable[..., tuple[np.ndarray, int]]


def _shortcut_arcs(occupancy, cells, *, corner_cutting, keep_clearance, min_turn_radius, **_):
    arcs = smooth_shortcut_arcs(
        occupancy,
        cells,
        corner_cutting=corner_cutting,
        keep_clearance=keep_clearance,
        min_turn_radius=min_turn_radius,
        step=SAMPLE_STEP_CELLS,
    )
    return arcs.points, arcs.repairs


def _paper_spline(occupancy, cells, *, corner_cutting, keep_clearance, **_):
    spline = smooth_cells(
        occupancy,
        cells,
        corner_cutting=corner_cutting,
        keep_clearance=keep_clearance,
        step=SAMPLE_STEP_CELLS,
    )
    return spline.points, spline.repairs


def _nav2_simple(occupancy, cells, *, resolution_m, **_):
    nav2 = smooth_nav2_simple(occupancy, cells, resolution_m=resolution_m)
    return nav2.points, nav2.stopped_early


SMOOTHERS: dict[str, Smoother] = {
    "shortcut-arcs": Smoother(
        "any-angle shortcut with circular corners (planners.smoothing.arcs): exactly "
        "collision-free, never less clearance nor more turning than the cell path, the radius "
        "bound kept where the free space allows",
        "radius reductions, sharpened arcs and kept cell ranges",
        _shortcut_arcs,
    ),
    "paper": Smoother(
        "the paper's cubic spline through the turning points (planners.smoothing.spline), "
        "repaired by inserting knots",
        "knots inserted and pieces straightened",
        _paper_spline,
    ),
    "nav2-simple": Smoother(
        "Nav2's simple smoother (planners.smoothing.nav2_simple): points checked, the lines "
        "between them not",
        "segments stopped early on a collision or the iteration limit",
        _nav2_simple,
    ),
}
"""Every smoother by name, the default first."""
DEFAULT_SMOOTHER = "shortcut-arcs"


def smooth_path(
    smoother: str,
    occupancy: np.ndarray,
    cells,
    *,
    corner_cutting: bool = False,
    keep_clearance: bool = True,
    min_turn_radius: float = DEFAULT_MIN_TURN_RADIUS_CELLS,
    resolution_m: float = 1.0,
) -> Smoothed:
    """Smooth a valid cell path with the smoother called ``smoother``.

    Parameters
    ----------
    smoother : str
        One of :data:`SMOOTHERS`.
    occupancy : ndarray of bool, shape (H, W)
        ``True`` = blocked.
    cells : array_like of int, shape (N, 2)
        The path as ``(x, y)`` cells, start first.
    corner_cutting : bool
        The movement model's corner rule (``"shortcut-arcs"`` and ``"paper"``).
    keep_clearance : bool
        Never come closer to an obstacle than the cell path (``"shortcut-arcs"``, ``"paper"``;
        Nav2's smoother has no such rule).
    min_turn_radius : float
        In cells: the radius bound of ``"shortcut-arcs"``.
    resolution_m : float
        Metres per cell (Nav2's tolerance is in metres).

    Examples
    --------
    >>> occ = np.zeros((3, 3), dtype=bool)
    >>> s = smooth_path("shortcut-arcs", occ, [(0, 0), (1, 0), (2, 0), (2, 1), (2, 2)])
    >>> s.points[0].tolist(), s.points[-1].tolist(), tight_turns(s.points, 0.5)
    ([0.5, 0.5], [2.5, 2.5], 0)
    """
    entry = SMOOTHERS.get(smoother) if isinstance(smoother, str) else None
    if entry is None:
        raise ValueError(f"unknown smoother {smoother!r}; valid smoothers: {', '.join(SMOOTHERS)}")
    points, repairs = entry.run(
        occupancy,
        cells,
        corner_cutting=corner_cutting,
        keep_clearance=keep_clearance,
        min_turn_radius=min_turn_radius,
        resolution_m=resolution_m,
    )
    return Smoothed(points, int(repairs))


def tight_turns(points, min_turn_radius: float) -> int:
    """Runs of consecutive vertices of ``points`` (resampled no more than
    :data:`SAMPLE_STEP_CELLS` apart) whose Menger curvature exceeds ``1 / min_turn_radius``."""
    if not (math.isfinite(min_turn_radius) and min_turn_radius > 0):
        raise ValueError(f"min_turn_radius must be a positive number, got {min_turn_radius!r}")
    pts = np.ascontiguousarray(points, dtype=np.float64).reshape(-1, 2)
    return int(_curvature_runs(pts, SAMPLE_STEP_CELLS, (1.0 + _CURVATURE_SLACK) / min_turn_radius))


@jit_allocating
def _curvature_runs(points, step, bound):
    """Runs of consecutive interior vertices of ``resample(points, step)`` whose Menger curvature
    exceeds ``bound``: the values of :func:`planners.geometry.polyline.menger_curvatures` of that
    polyline, bit for bit, in one pass with no array made (the numpy form took 0.1-0.2 ms of a
    grid planner's OMPL run on the paper's maps, inside OMPL's clock)."""
    n = points.shape[0]
    runs = 0
    if n < 2:
        return runs
    # The last three vertices of the resampled polyline: a, b, c.
    ax = ay = bx = by = 0.0
    seen = 1  # vertices so far (the first, points[0], is c)
    cx, cy = points[0, 0], points[0, 1]
    tight_before = False
    for i in range(n - 1):
        px, py = points[i, 0], points[i, 1]
        dx, dy = points[i + 1, 0] - px, points[i + 1, 1] - py
        # resample's parts: the piece in equal parts, at t = k / count, the last exactly 1
        count = max(np.ceil(math.hypot(dx, dy) / step - 1e-9), 1.0)
        inverse = 1.0 / count
        parts = int(count)
        for k in range(1, parts + 1):
            t = 1.0 if k == parts else k * inverse
            ax, ay, bx, by = bx, by, cx, cy
            cx, cy = px + t * dx, py + t * dy
            seen += 1
            if seen < 3:
                continue
            # menger_curvatures at b, its operations in its order
            ab = math.hypot(bx - ax, by - ay)
            bc = math.hypot(cx - bx, cy - by)
            ca = math.hypot(ax - cx, ay - cy)
            cross = abs((bx - ax) * (cy - ay) - (by - ay) * (cx - ax))
            denom = ab * bc * ca
            curvature = 2.0 * cross / denom if denom > 0 else 0.0
            tight = curvature > bound
            if tight and not tight_before:
                runs += 1
            tight_before = tight
    return runs
