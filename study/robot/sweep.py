"""The area a robot's footprint sweeps along a path, checked against the map's blocked cells.

The motion is :func:`study.robot.motion.path_motion`'s: along each piece the footprint
translates at the piece's heading, at each bend it rotates about the vertex from one heading to
the next. Blocked cells are squares of the map's resolution, and so is everything off the map
(as the path metrics count it). Geometry is shapely's (GEOS).

**Exactness.** A translation's sweep is exact: the footprint is cut into convex parts
(:attr:`study.robot.body.Footprint.convex_parts`), and a convex part translated from one pose to
another sweeps exactly the convex hull of the two poses. A rotation is cut into steps of at
most δ; each step of each part is covered by the convex hull of its two end poses grown by the
sagitta ``s = ρ (1 - cos(δ/2))`` (ρ the footprint's circumscribed radius), since every point of
the part moves along an arc of radius at most ρ that leaves its chord by at most ``s``; the
growth is a mitred buffer, which contains the round one. So the computed sweep **contains** the
true one (conservative), and it is within ``c + L s`` of it, with ``c = 2 ρ sin(δ/2)`` (a point
of the hull is that close to the first pose) and ``L`` = :data:`MITRE_LIMIT` (how far a mitred
corner reaches, in buffer distances). δ is the largest step with ``c + L s ≤ tolerance_m``: a
path found blocked is free of every obstacle by no more than the tolerance (at most 1 cm).

Results (:class:`Sweep`): whether the body stays clear of every blocked cell (touching is
clear: a door exactly the body's width passes), the least distance between the swept area and
a blocked cell (0 if it enters one), the worst overlap (the largest blocked area one motion — a
piece's translation or a bend's rotation — sweeps over), and the path's turns in place.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import shapely
from scipy import ndimage
from scipy.optimize import brentq

from maps.grid import GridMap
from planners.geometry.polyline import resample
from study.robot.body import Body, RobotError
from study.robot.motion import Motion, path_motion

DEFAULT_TOLERANCE_M = 0.005
"""The default gap (m) allowed between the computed sweep and the true one."""
MAX_TOLERANCE_M = 0.01
"""The largest gap (m) allowed between the computed sweep and the true one."""

# How far a mitred corner of a buffer may reach, in buffer distances (GEOS bevels beyond).
MITRE_LIMIT = 2.0

# Rounding of metre coordinates (~1e-16 m) is not contact: cells are shrunk by this much (m)
# before the body's overlap with them is tested, so that touching at exactly the body's width
# reads clear.
CONTACT_EPS_M = 1e-9

# The first search for the nearest blocked cell looks this far (m) beyond the body's reach;
# a farther one is found by a second search out to it.
NEAR_M = 0.5


@dataclass(frozen=True)
class Sweep:
    """What the footprint's sweep along a path meets.

    Attributes
    ----------
    feasible : bool
        Whether the swept area enters no blocked cell (touching is allowed).
    min_clearance_m : float
        The least distance between the swept area and a blocked cell (m); 0 if it enters one.
        The sweep of a rotation is conservative: this is at most the tolerance below the
        true distance.
    worst_overlap_m2 : float
        The largest blocked area swept by one motion (m²); 0 when feasible.
    turns_in_place : int
        The path's corners, where a differential drive turns in place.
    turn_in_place_rad : float
        Their total absolute turn (radians).
    """

    feasible: bool
    min_clearance_m: float
    worst_overlap_m2: float
    turns_in_place: int
    turn_in_place_rad: float


def rotation_step_rad(radius_m: float, tolerance_m: float) -> float:
    """The largest rotation step δ whose sweep error ``2 ρ sin(δ/2) + L ρ (1 - cos(δ/2))``
    (see the module docstring) is at most ``tolerance_m`` for a footprint of circumscribed
    radius ``radius_m``.

    >>> round(rotation_step_rad(0.39, 0.005), 5)
    0.01278
    """

    def excess(half: float) -> float:
        return radius_m * (2.0 * math.sin(half) + MITRE_LIMIT * (1.0 - math.cos(half)))

    if excess(math.pi / 2) <= tolerance_m:
        return math.pi
    return 2.0 * brentq(lambda h: excess(h) - tolerance_m, 0.0, math.pi / 2, xtol=1e-15)


def swept_parts(
    body: Body, motion: Motion, tolerance_m: float = DEFAULT_TOLERANCE_M
) -> tuple[np.ndarray, np.ndarray]:
    """The polygons whose union covers the footprint's sweep along ``motion``, and the motion
    each belongs to (pieces numbered ``0 .. M``, the bend after piece ``i`` numbered
    ``M + 1 + i``).

    Returns
    -------
    parts : numpy.ndarray of shapely.Polygon
    motion_index : numpy.ndarray of int
    """
    if not 0.0 < tolerance_m <= MAX_TOLERANCE_M:
        raise RobotError(
            f"tolerance_m: expected a number > 0 and <= {MAX_TOLERANCE_M:g}, got {tolerance_m!r}"
        )
    footprint = body.footprint
    rho = footprint.circumscribed_radius_m
    verts, headings = motion.vertices, motion.headings
    pieces = len(motion.lengths)
    step = rotation_step_rad(rho, tolerance_m)
    # Rotations: bend i turns from headings[i] to headings[i + 1] at vertex i + 1, in
    # ``count`` equal steps; one (pivot, start angle, end angle, sagitta) row per step.
    count = np.maximum(np.ceil(np.abs(motion.turn) / step - 1e-12), 1).astype(np.int64)
    bend = np.repeat(np.arange(len(count)), count)
    k = np.arange(bend.size) - np.repeat(np.cumsum(count) - count, count)
    delta = (motion.turn / count)[bend]
    angle0 = headings[:-1][bend] + k * delta
    sagitta = rho * (1.0 - np.cos(0.5 * np.abs(delta)))
    pivot = verts[1:-1][bend]
    if pieces:
        # Translations: piece j from vertex j to j + 1 at headings[j]; a still path: one pose.
        a_pos, b_pos, a_angle, b_angle = verts[:-1], verts[1:], headings, headings
    else:
        a_pos = b_pos = verts[:1]
        a_angle = b_angle = np.zeros(1)
    a_pos = np.concatenate([a_pos, pivot])
    b_pos = np.concatenate([b_pos, pivot])
    a_angle = np.concatenate([a_angle, angle0])
    b_angle = np.concatenate([b_angle, angle0 + delta])
    grow = np.concatenate([np.zeros(len(a_pos) - len(bend)), sagitta])
    index = np.concatenate([np.arange(len(a_pos) - len(bend)), pieces + bend])
    parts, owners = [], []
    for corners in footprint.convex_parts:
        hull = shapely.convex_hull(
            shapely.multipoints(
                np.concatenate(
                    [_posed(corners, a_pos, a_angle), _posed(corners, b_pos, b_angle)], axis=1
                )
            )
        )
        grown = grow > 0
        hull[grown] = shapely.buffer(
            hull[grown], grow[grown], join_style="mitre", mitre_limit=MITRE_LIMIT
        )
        parts.append(hull)
        owners.append(index)
    return np.concatenate(parts), np.concatenate(owners)


def sweep(
    grid: GridMap, body: Body, points_m, *, tolerance_m: float = DEFAULT_TOLERANCE_M
) -> Sweep:
    """Check the footprint's sweep along a path against ``grid``'s blocked cells.

    Parameters
    ----------
    grid : GridMap
        The map; its cells are squares of ``grid.resolution_m`` metres.
    body : Body
        The robot.
    points_m : array_like of float, shape (N, 2)
        The path in metres in the map's frame (:func:`study.robot.motion.map_metres`).
    tolerance_m : float
        The largest gap between the computed and the true sweep of a rotation (m), at most
        :data:`~study.robot.sweep.MAX_TOLERANCE_M`.

    Returns
    -------
    Sweep

    Examples
    --------
    >>> from study.robot.body import Footprint
    >>> grid = GridMap(np.zeros((10, 10), bool), resolution_m=0.1)
    >>> box = Body(Footprint.rectangle(0.2, 0.2))
    >>> result = sweep(grid, box, [(0.2, 0.5), (0.8, 0.5)])
    >>> result.feasible, round(result.min_clearance_m, 9)  # 0.1 m to the map's edge
    (True, 0.1)
    >>> sweep(grid, box, [(0.05, 0.5), (0.8, 0.5)]).feasible  # starts half off the map
    False
    """
    return sweep_motion(grid, body, path_motion(points_m), tolerance_m=tolerance_m)


def sweep_motion(
    grid: GridMap, body: Body, motion: Motion, *, tolerance_m: float = DEFAULT_TOLERANCE_M
) -> Sweep:
    """Check the footprint's sweep along ``motion`` (a path's, :func:`path_motion`, or a path
    of poses', :func:`study.robot.se2.pose_motion`) against ``grid``'s blocked cells; its
    turns in place are ``motion``'s own count."""
    parts, owner = swept_parts(body, motion, tolerance_m)
    reach = body.footprint.circumscribed_radius_m + tolerance_m
    cells, shrunk = _blocked_near(grid, motion.vertices, reach + NEAR_M)
    tree = shapely.STRtree(shrunk)
    hit_part, hit_cell = tree.query(parts, predicate="intersects")
    worst = _worst_overlap(parts, owner, shrunk, hit_part, hit_cell)
    feasible = hit_part.size == 0
    clearance = 0.0
    if feasible:
        clearance = _nearest(parts, cells)
        if clearance > NEAR_M:  # a farther cell may be nearer than any searched: look out to it
            cells, _ = _blocked_near(grid, motion.vertices, reach + clearance)
            clearance = _nearest(parts, cells)
    return Sweep(
        feasible=feasible,
        min_clearance_m=clearance,
        worst_overlap_m2=worst,
        turns_in_place=motion.turns_in_place,
        turn_in_place_rad=motion.turn_in_place_rad,
    )


def _worst_overlap(
    parts: np.ndarray,
    owner: np.ndarray,
    cells: np.ndarray,
    hit_part: np.ndarray,
    hit_cell: np.ndarray,
) -> float:
    """The largest blocked area one motion sweeps: the area of the union of its parts within
    the union of the cells they meet.

    A motion's blocked area is at most the area of the cells it meets (they do not overlap),
    so motions are measured in decreasing order of that bound, until it falls to the largest
    area found: most of a long path's colliding motions are never united.
    """
    if not hit_part.size:
        return 0.0
    by_motion = owner[hit_part]
    pairs = np.unique(np.stack([by_motion, hit_cell], axis=1), axis=0)
    upper = np.bincount(pairs[:, 0], shapely.area(cells[pairs[:, 1]]))
    order = np.argsort(by_motion, kind="stable")
    first = np.searchsorted(by_motion[order], np.arange(len(upper) + 1))
    worst = 0.0
    for motion_id in np.argsort(-upper, kind="stable"):
        if upper[motion_id] <= worst:
            break
        mine = order[first[motion_id] : first[motion_id + 1]]
        swept = shapely.union_all(parts[np.unique(hit_part[mine])])
        blocked = shapely.union_all(cells[np.unique(hit_cell[mine])])
        worst = max(worst, float(shapely.intersection(swept, blocked).area))
    return worst


def _posed(corners: np.ndarray, position: np.ndarray, angle: np.ndarray) -> np.ndarray:
    """``corners`` (P, 2) rotated by each ``angle`` and moved to each ``position``: (K, P, 2)."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    x, y = corners[:, 0][None], corners[:, 1][None]
    return np.stack([c * x - s * y, s * x + c * y], axis=2) + position[:, None, :]


def _nearest(parts: np.ndarray, cells: np.ndarray) -> float:
    """The least distance between any of ``parts`` and any of ``cells``."""
    tree = shapely.STRtree(cells)
    _, distance = tree.query_nearest(parts, return_distance=True, all_matches=False)
    return float(distance.min())


def off_map_boxes(x1: float, y1: float, far: float) -> np.ndarray:
    """Off a map of ``x1`` × ``y1`` metres is blocked: four boxes ``(x0, y0, x1, y1)`` round
    it, reaching ``far`` beyond it."""
    return np.array(
        [
            [-far, -far, 0.0, y1 + far],
            [x1, -far, x1 + far, y1 + far],
            [0.0, -far, x1, 0.0],
            [0.0, y1, x1, y1 + far],
        ]
    )


def _blocked_near(
    grid: GridMap, vertices: np.ndarray, distance_m: float
) -> tuple[np.ndarray, np.ndarray]:
    """Squares (and shrunk squares) of every blocked cell within ``distance_m`` of the path,
    and four boxes for the outside of the map; cells farther away may be among them.

    The path is sampled at most half a cell apart and each sample's cell is marked; every point
    of the path is within a quarter of a cell of a sample, so a cell more than
    ``w = ⌈distance / resolution + 1⌉`` cells from every marked one (in either axis) is farther
    than ``distance`` from the path.
    """
    res = grid.resolution_m
    height, width = grid.shape
    samples = resample(vertices, 0.5 * res) / res
    col = np.floor(samples[:, 0]).astype(np.int64)
    row = height - 1 - np.floor(samples[:, 1]).astype(np.int64)
    w = math.ceil(distance_m / res + 1.0)
    lo_r, hi_r = max(row.min() - w, 0), min(row.max() + w + 1, height)
    lo_c, hi_c = max(col.min() - w, 0), min(col.max() + w + 1, width)
    boxes = []
    if lo_r < hi_r and lo_c < hi_c:
        mask = np.zeros((hi_r - lo_r, hi_c - lo_c), dtype=bool)
        inside = (row >= lo_r) & (row < hi_r) & (col >= lo_c) & (col < hi_c)
        mask[row[inside] - lo_r, col[inside] - lo_c] = True
        near = ndimage.maximum_filter(mask, size=2 * w + 1, mode="constant", cval=False)
        r, c = np.nonzero(near & grid.occupancy[lo_r:hi_r, lo_c:hi_c])
        r, c = r + lo_r, c + lo_c
        boxes.append(np.stack([c, height - 1 - r, c + 1, height - r], axis=1) * res)
    # Off the map is blocked: four boxes around it, reaching past the path.
    far = distance_m + float(np.abs(vertices).max()) + (height + width + 1) * res
    boxes.append(off_map_boxes(width * res, height * res, far))
    b = np.concatenate(boxes)
    e = CONTACT_EPS_M
    return (
        shapely.box(b[:, 0], b[:, 1], b[:, 2], b[:, 3]),
        shapely.box(b[:, 0] + e, b[:, 1] + e, b[:, 2] - e, b[:, 3] - e),
    )
