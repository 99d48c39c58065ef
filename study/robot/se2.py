"""Planning the robot's body in SE(2): the footprint checked at a pose and along the drive's
motion between two poses, and the sweep of a path of poses with its planned headings.

**The motion between two poses.** A differential drive cannot move sideways: from pose
``(p1, θ1)`` to ``(p2, θ2)`` it turns on the spot to face ``p2``, drives straight to it, and
turns on the spot to ``θ2`` (each turn the shorter way round; with ``p1 = p2`` it only turns).
It drives forwards only, as the study's 2-D paths are driven (:mod:`study.robot.motion`).
:func:`pose_motion` writes a path of poses as that motion, in the form of
:class:`study.robot.motion.Motion` (a zero-length piece at each pose's own heading), so that its
sweep is :func:`study.robot.sweep.swept_parts`'s — exact for the translations, conservative
within the tolerance for the turns — with the same contact rule (touching is clear) and the
map's outside blocked. :class:`FootprintChecker` decides a pose or a motion by exactly that
rule (two quick tests decide most motions first, and they agree with it: see its docstring),
and :func:`sweep_poses` measures a whole path by it as :func:`study.robot.sweep.sweep` measures
a 2-D path.

**A car.** A car-like drive cannot turn on the spot; it plans in OMPL's Reeds–Shepp space (it
may reverse) with the least turning radius ``turning_radius_m``. Between two poses it drives
the shortest Reeds–Shepp curve; the curve is sampled at most :attr:`FootprintChecker.car_step_m`
apart (by arc length), and at each sample the footprint grown by the bound ``b`` (a mitred
buffer) must meet no blocked cell. Between two samples ``Δs`` apart every point of the body
moves at most ``Δs (1 + ρ / R)`` (``ρ`` the footprint's circumscribed radius, ``R`` the turning
radius), so each is within half that of where it is at one of the two samples: with
``Δs = 2 b / (1 + ρ / R)`` the grown footprints cover the sweep (conservative), and a curve
found blocked is clear of every blocked cell by no more than ``2 b``. ``b`` is the sweep's
tolerance.

Frames: the planner's poses are in cell units (``x`` the column, ``y`` the row from the top,
the heading in that frame, as :mod:`planners.ompl.se2`); the body's geometry is in metres in
the map's frame (``y`` up, headings counterclockwise): ``(x, y, θ)`` in cells is
``(x r, (H - y) r, -θ)`` in metres (:func:`study.robot.motion.map_metres`), for a map of ``H``
rows of ``r`` metres.
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
import shapely
from ompl import base as ob
from ompl import geometric as og

from maps.grid import GridMap
from planners.geometry.clearance import segment_clearance
from planners.ompl.se2 import make_pose_setup, pose_space
from study.robot.body import Body, RobotError
from study.robot.motion import Motion
from study.robot.sweep import (
    CONTACT_EPS_M,
    DEFAULT_TOLERANCE_M,
    MITRE_LIMIT,
    Sweep,
    off_map_boxes,
    sweep_motion,
    swept_parts,
)
from study.robot.trip import Trip, ramp_time

DEFAULT_TURNING_RADIUS_M = 0.5
"""The least turning radius assumed for a car-like robot whose data give none (m)."""

CAR_SPACE = "reeds-shepp"
"""The pose space a car-like drive plans in: it may reverse, as a car can."""

# Room (m) for rounding and the contact rule's shrinking of cells in the quick tests.
_MARGIN_M = 1e-6

# Positions nearer than this (m) are one position: the robot only turns.
_SAME_POINT_M = 1e-12


def _wrap(angle):
    """Angles in ``[-π, π)``: the shorter way round."""
    return (np.asarray(angle) + math.pi) % (2.0 * math.pi) - math.pi


def pose_motion(poses_m) -> Motion:
    """A differential drive's motion through a path of poses (module docstring), as a
    :class:`~study.robot.motion.Motion` for :func:`study.robot.sweep.swept_parts`.

    Parameters
    ----------
    poses_m : array_like of float, shape (N, 3)
        ``(x, y, θ)`` in metres and radians (counterclockwise) in the map's frame, N ≥ 1.

    Returns
    -------
    Motion
        Its vertices are the positions, each twice; its pieces alternate between a pose's
        heading (length 0) and the heading from one position to the next; its bends are the
        turns on the spot (``corner`` where the turn is not 0).

    Examples
    --------
    >>> m = pose_motion([(0.0, 0.0, 0.0), (1.0, 1.0, 0.0)])
    >>> np.round(m.headings, 4).tolist(), np.round(m.turn, 4).tolist()
    ([0.0, 0.7854, 0.0], [0.7854, -0.7854])
    >>> m.lengths.round(4).tolist()
    [0.0, 1.4142, 0.0]
    """
    poses = np.asarray(poses_m, dtype=np.float64).reshape(-1, 3)
    if len(poses) == 0:
        raise ValueError("a path of poses needs at least one pose")
    if not np.isfinite(poses).all():
        raise ValueError("a pose's values must be finite numbers")
    position, yaw = poses[:, :2], poses[:, 2]
    steps = np.diff(position, axis=0)
    length = np.hypot(steps[:, 0], steps[:, 1])
    moves = length > _SAME_POINT_M
    # Where it does not move it faces nothing new: it keeps its heading, then turns.
    facing = np.where(moves, np.arctan2(steps[:, 1], steps[:, 0]), yaw[:-1])
    headings = np.empty(2 * len(poses) - 1)
    headings[0::2] = yaw
    headings[1::2] = facing
    lengths = np.zeros_like(headings)
    lengths[1::2] = np.where(moves, length, 0.0)
    turn = _wrap(np.diff(headings))
    corner = turn != 0.0
    return Motion(
        vertices=np.repeat(position, 2, axis=0),
        headings=headings,
        turn=turn,
        curvature=np.where(corner, np.inf, 0.0),
        corner=corner,
        lengths=lengths,
        arc_piece=np.zeros(len(lengths), dtype=bool),
    )


def motion_turn_rad(x1: float, y1: float, yaw1: float, x2: float, y2: float, yaw2: float) -> float:
    """How far a differential drive turns on the spot between two poses (radians): the total of
    :func:`pose_motion`'s turns, for one motion, in plain floats (an objective asks it often).
    Either frame: a mirror changes the turns' signs, not their sizes.

    >>> round(motion_turn_rad(0.0, 0.0, 0.0, 1.0, 1.0, 0.0), 6)  # π/4 there and back
    1.570796
    """
    dx, dy = x2 - x1, y2 - y1
    if math.hypot(dx, dy) <= _SAME_POINT_M:
        return abs(float(_wrap(yaw2 - yaw1)))
    facing = math.atan2(dy, dx)
    return abs(float(_wrap(facing - yaw1))) + abs(float(_wrap(yaw2 - facing)))


def cells_to_metres(grid: GridMap, poses_cells) -> np.ndarray:
    """Poses ``(x, y, yaw)`` in the planner's cell frame as poses in metres in the map's frame.

    >>> cells_to_metres(GridMap([[0, 0], [0, 0]], resolution_m=0.5), [(0.5, 1.5, 0.25)]).tolist()
    [[0.25, 0.25, -0.25]]
    """
    poses = np.asarray(poses_cells, dtype=np.float64).reshape(-1, 3)
    res = grid.resolution_m
    return np.stack([poses[:, 0] * res, (grid.height - poses[:, 1]) * res, -poses[:, 2]], axis=1)


def sweep_poses(
    grid: GridMap, body: Body, poses_m, *, tolerance_m: float = DEFAULT_TOLERANCE_M
) -> Sweep:
    """Check a differential drive's sweep along a path of poses (:func:`pose_motion`, with the
    planned headings) against ``grid``'s blocked cells, as :func:`study.robot.sweep.sweep`
    checks a 2-D path.

    Returns
    -------
    Sweep
        ``turns_in_place`` counts the stops where the robot turns (at a pose it may turn twice,
        to the pose's heading and on to the next piece: one stop); ``turn_in_place_rad`` is the
        total of every turn.

    Examples
    --------
    >>> from study.robot.body import Footprint
    >>> grid = GridMap(np.zeros((10, 10), bool), resolution_m=0.1)
    >>> box = Body(Footprint.rectangle(0.2, 0.2))
    >>> s = sweep_poses(grid, box, [(0.2, 0.5, math.pi / 2), (0.8, 0.5, 0.0)])
    >>> s.feasible, s.turns_in_place, round(s.turn_in_place_rad, 4)
    (True, 1, 1.5708)
    """
    motion = pose_motion(poses_m)
    # A stop is a run of turns with no driving between them: bend k follows piece k, so the
    # pieces driven up to it number the stop it belongs to.
    driven = np.cumsum(motion.lengths > 0.0)[:-1]
    turning = np.unique(driven[motion.corner])
    return dataclasses.replace(
        sweep_motion(grid, body, motion, tolerance_m=tolerance_m),
        turns_in_place=int(turning.size),
        turn_in_place_rad=float(np.abs(motion.turn).sum()),
    )


def pose_trip(poses_m, body: Body) -> Trip:
    """A differential drive's trip along a path of poses, by the motion :func:`pose_motion`
    plans: it stops for every turn on the spot and turns from rest to rest under the angular
    limits, and drives each straight run between two turns from rest to rest under the speed
    and acceleration limits (:func:`study.robot.trip.ramp_time`, the trip's own profiles). A
    path of poses has no arcs: no sideways acceleration.

    Examples
    --------
    >>> from study.robot.body import Footprint, Limits
    >>> bot = Body(Footprint.rectangle(0.5, 0.5), limits=Limits(1.0, 0.5, 1.0, 1.0, 0.5))
    >>> t = pose_trip([(0.0, 0.0, 0.0), (2.0, 0.0, math.pi / 2), (2.0, 2.0, math.pi / 2)], bot)
    >>> round(t.time_s, 6), t.stops  # 2 x (L/v + v/a) + φ/ω + ω/α, as study.robot.trip
    (10.570796, 1)
    """
    limits = body.limits
    if limits is None:
        raise RobotError(f"{body.name or 'the robot'} has no limits: a trip needs them")
    motion = pose_motion(poses_m)
    turning = sum(
        ramp_time(abs(turn), limits.max_angular_speed_radps, limits.max_angular_acceleration_radps2)
        for turn in motion.turn[motion.corner]
    )
    # piece j belongs to the straight run after the turns among bends 0 .. j - 1
    run = np.concatenate([[0], np.cumsum(motion.corner)])
    driving = sum(
        ramp_time(length, limits.max_speed_mps, limits.max_acceleration_mps2)
        for length in np.bincount(run, motion.lengths)
        if length > 0.0
    )
    # the stops between start and goal: turns with driving before and after them
    driven = np.cumsum(motion.lengths > 0.0)[:-1][motion.corner]
    stops = np.unique(driven[(driven > 0) & (driven < np.count_nonzero(motion.lengths))])
    return Trip(True, float(driving + turning), 0.0, int(stops.size), float(turning))


def blocked_boxes(grid: GridMap) -> np.ndarray:
    """Every blocked cell of ``grid`` and the outside of the map as shapely boxes in metres,
    shrunk by :data:`study.robot.sweep.CONTACT_EPS_M` as the sweep shrinks them (touching is
    clear): each row's runs of blocked cells as one box, and four boxes around the map.

    >>> boxes = blocked_boxes(GridMap([[1, 1, 0], [0, 0, 1]], resolution_m=1.0))
    >>> len(boxes), [round(v, 6) for v in boxes[0].bounds]
    (6, [0.0, 1.0, 2.0, 2.0])
    """
    occupancy = grid.occupancy
    height, width = occupancy.shape
    res = grid.resolution_m
    padded = np.zeros((height, width + 2), dtype=np.int8)
    padded[:, 1:-1] = occupancy
    edge = np.diff(padded, axis=1)
    rows, first = np.nonzero(edge == 1)  # row-major: each run's start and end pair up
    _, last = np.nonzero(edge == -1)
    boxes = [np.stack([first, height - 1 - rows, last, height - rows], axis=1) * res]
    far = (height + width + 1) * res + 10.0
    boxes.append(off_map_boxes(width * res, height * res, far))
    b = np.concatenate(boxes).astype(np.float64)
    e = CONTACT_EPS_M
    return shapely.box(b[:, 0] + e, b[:, 1] + e, b[:, 2] - e, b[:, 3] - e)


class FootprintChecker:
    """The body's checks for a planner over its pose, on one map (module docstring).

    ``pose_free`` and ``motion_free`` take poses in the planner's cell frame
    (:mod:`planners.ompl.se2`'s functions).

    A differential drive's motion is decided by :func:`study.robot.sweep.swept_parts`' rule,
    after two quick tests that agree with it: free when no blocked cell is within ``ρ + t`` of
    the centre's segment (``ρ`` the circumscribed radius, ``t`` the tolerance: every part the
    rule sweeps lies within ``ρ + t`` of the segment); blocked when the segment itself meets a
    blocked cell (the centre is inside the footprint). Otherwise the translation is checked
    first (most blocked motions fail there), then the whole motion. A pose is free when no
    blocked cell is within ``ρ`` of its centre, blocked when one is nearer than the inscribed
    radius, and otherwise by the footprint at the pose.

    Parameters
    ----------
    grid : GridMap
        The map.
    body : Body
        The robot (its drive decides the motion).
    tolerance_m : float
        The sweep's tolerance (a turn's sweep, and ``b`` of a car's curve).
    turning_radius_m : float
        A car-like drive's least turning radius (m).

    Attributes
    ----------
    car_step_m : float
        The arc length (m) between two checked poses of a car's curve, at most: the footprint
        grown by the tolerance ``b`` covers the body between them, ``2 b / (1 + ρ / R)`` for
        the circumscribed radius ``ρ`` and the turning radius ``R``.
    """

    def __init__(
        self,
        grid: GridMap,
        body: Body,
        *,
        tolerance_m: float = DEFAULT_TOLERANCE_M,
        turning_radius_m: float = DEFAULT_TURNING_RADIUS_M,
    ) -> None:
        if not turning_radius_m > 0:
            raise RobotError(f"turning_radius_m: expected a number > 0, got {turning_radius_m!r}")
        self.grid, self.body, self.tolerance_m = grid, body, float(tolerance_m)
        self.turning_radius_m = float(turning_radius_m)
        self._res, self._height = grid.resolution_m, grid.height
        self._occupancy = np.ascontiguousarray(grid.occupancy, dtype=np.bool_)
        self._tree = shapely.STRtree(blocked_boxes(grid))
        footprint = body.footprint
        self._rho = footprint.circumscribed_radius_m
        # A blocked cell nearer the centre than this meets the footprint's inscribed disc
        # (with room for the contact rule's shrinking of the cells).
        self._blocked_below = footprint.inscribed_radius_m - _MARGIN_M
        self._convex = footprint.convex_parts
        rho_over_r = self._rho / self.turning_radius_m
        self.car_step_m = 2.0 * self.tolerance_m / (1.0 + rho_over_r)
        # A car's check at a sample: the footprint grown by the bound, about its centre.
        grown = shapely.buffer(
            footprint.polygon, self.tolerance_m, join_style="mitre", mitre_limit=MITRE_LIMIT
        )
        self._grown = np.asarray(grown.exterior.coords)[:-1]
        swept_parts(body, pose_motion([(0.0, 0.0, 0.0)]), self.tolerance_m)  # checks tolerance
        self._clearance(0.5, 0.5, 0.5, 0.5, self._rho)  # compiles or loads the kernel now
        if not body.turns_in_place:
            # Its own space: the checker must not hold the planner's SpaceInformation (a
            # reference cycle through C++ that Python's collector cannot see).
            self._space = pose_space(
                grid.width, grid.height, CAR_SPACE, self.turning_radius_m / self._res
            )
            si = ob.SpaceInformation(self._space)
            self._curve_states = [si.allocState() for _ in range(3)]  # never freed by hand
            self._curve_si = si

    def _metres(self, x: float, y: float, yaw: float) -> tuple[float, float, float]:
        return x * self._res, (self._height - y) * self._res, -yaw

    def _clearance(self, x1: float, y1: float, x2: float, y2: float, reach_m: float) -> str:
        """Where the centre's segment (cell frame) is: ``"far"`` from every blocked cell (at
        least ``reach_m``), ``"blocked"`` (one is nearer than the inscribed radius), or
        ``"near"``; from its exact distance to the nearest blocked cell."""
        reach, below = reach_m / self._res, self._blocked_below / self._res
        distance = segment_clearance(self._occupancy, x1, y1, x2, y2, reach, below)
        return "far" if distance >= reach else "blocked" if distance < below else "near"

    def _hits(self, parts: np.ndarray) -> bool:
        return bool(self._tree.query(parts, predicate="intersects").size)

    def pose_free(self, x: float, y: float, yaw: float) -> bool:
        """Whether the footprint at the pose (cell frame) meets no blocked cell."""
        where = self._clearance(x, y, x, y, self._rho)
        if where != "near":
            return where == "far"
        px, py, heading = self._metres(x, y, yaw)
        # the pose's sweep in swept_parts is its convex parts at the pose
        c, s = math.cos(heading), math.sin(heading)
        parts = shapely.polygons([p @ np.array([[c, s], [-s, c]]) + (px, py) for p in self._convex])
        return not self._hits(parts)

    def motion_free(
        self, x1: float, y1: float, yaw1: float, x2: float, y2: float, yaw2: float
    ) -> bool:
        """Whether the drive's motion between the poses (cell frame) meets no blocked cell."""
        if not self.body.turns_in_place:
            return self._curve_free(x1, y1, yaw1, x2, y2, yaw2)
        where = self._clearance(x1, y1, x2, y2, self._rho + self.tolerance_m)
        if where != "near":
            return where == "far"
        a, b = self._metres(x1, y1, yaw1), self._metres(x2, y2, yaw2)
        if a[:2] == b[:2]:
            return not self._swept_hits([a, b])
        heading = math.atan2(b[1] - a[1], b[0] - a[0])
        # The motion's sweep is the union of these three; each turn is checked only where a
        # blocked cell is within its reach.
        if self._swept_hits([(*a[:2], heading), (*b[:2], heading)]):
            return False
        for (x, y), turn in (
            ((x1, y1), [a, (*a[:2], heading)]),
            ((x2, y2), [(*b[:2], heading), b]),
        ):
            if (
                turn[0][2] != turn[1][2]
                and self._clearance(x, y, x, y, self._rho + self.tolerance_m) != "far"
            ):
                if self._swept_hits(turn):
                    return False
        return True

    def _swept_hits(self, poses_m) -> bool:
        """Whether the sweep of the motion through ``poses_m`` meets a blocked cell."""
        parts, _ = swept_parts(self.body, pose_motion(poses_m), self.tolerance_m)
        return self._hits(parts)

    # -- the car ------------------------------------------------------------------------------

    def curve_poses(self, x1, y1, yaw1, x2, y2, yaw2) -> np.ndarray:
        """Poses (cell frame) along the car's curve between two poses, at most
        :attr:`car_step_m` apart by arc length, both ends included."""
        space, (a, b, s) = self._space, self._curve_states
        a.setX(x1), a.setY(y1), a.setYaw(yaw1)
        b.setX(x2), b.setY(y2), b.setYaw(yaw2)
        length_m = space.distance(a, b) * self._res
        count = max(math.ceil(length_m / self.car_step_m), 1)
        out = np.empty((count + 1, 3))
        for k in range(count + 1):
            space.interpolate(a, b, k / count, s)
            out[k] = s.getX(), s.getY(), s.getYaw()
        return out

    def footprints(self, poses_cells, *, grown: bool = False) -> np.ndarray:
        """The footprint (``grown`` by the tolerance, a mitred buffer) at each pose (cell
        frame), as shapely polygons in metres."""
        poses = cells_to_metres(self.grid, poses_cells)
        corners = self._grown if grown else np.asarray(self.body.footprint.points_m)
        c, s = np.cos(poses[:, 2])[:, None], np.sin(poses[:, 2])[:, None]
        x, y = corners[:, 0][None], corners[:, 1][None]
        posed = np.stack([c * x - s * y, s * x + c * y], axis=2) + poses[:, None, :2]
        return shapely.polygons(posed)

    def poses_clear(self, poses_cells) -> np.ndarray:
        """For each pose (cell frame): whether the footprint grown by the tolerance meets no
        blocked cell (a car's samples)."""
        poses = np.asarray(poses_cells, dtype=np.float64).reshape(-1, 3)
        ok = np.ones(len(poses), dtype=bool)
        centres = shapely.points(cells_to_metres(self.grid, poses)[:, :2])
        # the grown footprint reaches at most ρ + 2 b (a mitred corner) from its centre
        near, _ = self._tree.query(
            centres, predicate="dwithin", distance=self._rho + MITRE_LIMIT * self.tolerance_m
        )
        candidates = np.unique(near)
        if candidates.size:
            hit, _ = self._tree.query(
                self.footprints(poses[candidates], grown=True), predicate="intersects"
            )
            ok[candidates[np.unique(hit)]] = False
        return ok

    def _curve_free(self, x1, y1, yaw1, x2, y2, yaw2) -> bool:
        return bool(self.poses_clear(self.curve_poses(x1, y1, yaw1, x2, y2, yaw2)).all())


def make_body_setup(
    grid: GridMap,
    body: Body,
    start,
    goal,
    *,
    tolerance_m: float = DEFAULT_TOLERANCE_M,
    turning_radius_m: float = DEFAULT_TURNING_RADIUS_M,
    turn_weight_m: float = 0.0,
) -> tuple[og.SimpleSetup, FootprintChecker]:
    """An OMPL problem over the robot's pose for the query ``start`` → ``goal`` (cells): SE(2)
    for a differential drive, :data:`CAR_SPACE` for a car-like one, with the footprint's checks
    of :class:`FootprintChecker` (:func:`planners.ompl.se2.make_pose_setup`). The objective is
    the centre's path length, plus ``turn_weight_m`` metres per radian turned on the spot
    (:func:`motion_turn_rad`) for a differential drive when it is > 0.

    Returns
    -------
    og.SimpleSetup
    FootprintChecker
        Its checks, for measuring the planner's paths by the same rule.

    Examples
    --------
    >>> from study.robot.body import Footprint
    >>> grid = GridMap(np.zeros((20, 40), bool), resolution_m=0.05)
    >>> ss, _ = make_body_setup(grid, Body(Footprint.rectangle(0.3, 0.2)), (3, 10), (36, 10))
    >>> ss.getStateSpace().getName().startswith("SE2")
    True
    """
    checker = FootprintChecker(
        grid, body, tolerance_m=tolerance_m, turning_radius_m=turning_radius_m
    )
    car = not body.turns_in_place
    ss = make_pose_setup(
        grid,
        start,
        goal,
        pose_free=checker.pose_free,
        motion_free=checker.motion_free,
        space=CAR_SPACE if car else "se2",
        turning_radius_cells=turning_radius_m / grid.resolution_m if car else 0.0,
        turn_weight=0.0 if car else turn_weight_m / grid.resolution_m,
        motion_turn=motion_turn_rad,
    )
    return ss, checker


def sweep_curves(checker: FootprintChecker, poses_cells) -> Sweep:
    """A car-like drive's path of poses (cell frame) checked as its checker checks a motion:
    along each Reeds–Shepp curve, sampled at most :attr:`FootprintChecker.car_step_m` apart, the
    footprint grown by the bound meets no blocked cell (module docstring).

    Returns
    -------
    Sweep
        ``min_clearance_m``: the least distance between a sample's footprint and a blocked cell
        less the bound (so at most the true clearance); ``worst_overlap_m2``: the largest blocked
        area one sample's footprint covers; no turns in place (a car does not turn on the spot).
    """
    poses = np.asarray(poses_cells, dtype=np.float64).reshape(-1, 3)
    samples = (
        np.concatenate([checker.curve_poses(*a, *b) for a, b in itertools.pairwise(poses)])
        if len(poses) > 1
        else poses
    )
    feasible = bool(checker.poses_clear(samples).all())
    bodies = checker.footprints(samples)
    tree = checker._tree
    if feasible:
        _, distance = tree.query_nearest(bodies, return_distance=True, all_matches=False)
        clearance, worst = max(float(distance.min()) - checker.tolerance_m, 0.0), 0.0
    else:
        hit_body, hit_box = tree.query(bodies, predicate="intersects")
        overlap = shapely.area(shapely.intersection(bodies[hit_body], tree.geometries[hit_box]))
        clearance, worst = 0.0, float(np.bincount(hit_body, overlap).max(initial=0.0))
    return Sweep(feasible, clearance, worst, 0, 0.0)
