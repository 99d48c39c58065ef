"""The shortcut-and-arcs smoother keeps every promise at once, on generated and shipped maps.

Each promise is checked by code that does not come from the smoother: the exact traversal
check, exact polyline clearance (itself checked against dense point sampling below), a
brute-force crossing test, the study's own path metrics on the curve resampled at 0.1 cell, a
reference line-of-sight shortcut written here, and arcs of the minimum radius rebuilt here.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import maps
from planners import solve
from planners.geometry.clearance import clearances, outside_end_cells, polyline_clearance
from planners.geometry.polyline import menger_curvatures, resample
from planners.geometry.traversal import colliding_segments, segment_is_free
from planners.smoothing.arcs import first_crossing, smooth_shortcut_arcs
from planners.smoothing.smoothers import tight_turns
from study.metrics import path_metrics

STEP = 0.1  # the common step on which turning and curvature are measured
RADIUS = 0.5  # the default minimum turning radius, in cells


def exact_clearance(occ, points, cells):
    """Exact least clearance away from the end cells (``inf`` if it never leaves them)."""
    pts = np.ascontiguousarray(points, dtype=np.float64)
    ends = np.asarray(cells, dtype=np.int64)[[0, -1]]
    return polyline_clearance(np.ascontiguousarray(occ), pts, ends[0], ends[1])


def reference_shortcut(occ, centres, cells, corner_cutting):
    """From each vertex, the furthest later centre visible in a straight line that keeps the
    cell path's exact clearance (scanning every later centre, not stopping at a failure)."""
    floor = exact_clearance(occ, centres, cells)
    out, a = [0], 0
    while a < len(centres) - 1:
        for b in range(len(centres) - 1, a, -1):
            seg = centres[[a, b]]
            free = segment_is_free(occ, *seg[0], *seg[1], corner_cutting)
            if b == a + 1 or (free and exact_clearance(occ, seg, cells) >= floor - 1e-9):
                break
        out.append(b)
        a = b
    return centres[out]


def crossings(points):
    """Whether any two non-adjacent pieces of the polyline meet (brute force, touching counts)."""
    p = np.asarray(points)
    a, b = p[:-1], p[1:]
    n = len(a)

    def orient(p, q, r):
        return np.sign(
            (q[..., 0] - p[..., 0]) * (r[..., 1] - p[..., 1])
            - (q[..., 1] - p[..., 1]) * (r[..., 0] - p[..., 0])
        )

    for i in range(0, n, 256):
        ai, bi = a[i : i + 256, None], b[i : i + 256, None]
        o1, o2 = orient(ai, bi, a[None]), orient(ai, bi, b[None])
        o3, o4 = orient(a[None], b[None], ai), orient(a[None], b[None], bi)
        proper = (o1 * o2 <= 0) & (o3 * o4 <= 0)
        # collinear pieces meet only if their boxes overlap
        lo = np.minimum(ai, bi), np.minimum(a[None], b[None])
        hi = np.maximum(ai, bi), np.maximum(a[None], b[None])
        boxes = np.all((lo[0] <= hi[1]) & (lo[1] <= hi[0]), axis=-1)
        meet = proper & boxes
        idx = np.arange(i, i + len(ai))[:, None]
        meet &= np.arange(n)[None] > idx + 1
        if meet.any():
            return True
    return False


def stations(points, polyline):
    """Arc length along ``polyline`` of each point's nearest point on it."""
    a, b = polyline[:-1], polyline[1:]
    d = b - a
    length = np.hypot(*d.T)
    start = np.concatenate(([0.0], np.cumsum(length)))[:-1]
    rel = points[:, None, :] - a[None]
    t = np.clip(np.einsum("nkj,kj->nk", rel, d) / length**2, 0.0, 1.0)
    foot = a[None] + t[..., None] * d[None]
    dist = np.hypot(*(points[:, None, :] - foot).transpose(2, 0, 1))
    k = dist.argmin(axis=1)
    return start[k] + t[np.arange(len(points)), k] * length[k]


def rebuilt_corner(vertices, k, radius):
    """The polygon circumscribing the arc of ``radius`` at corner ``k`` of ``vertices``, its
    sides tangent to the arc at equal angles and no longer than half a step, tangent points
    included."""
    u = vertices[k] - vertices[k - 1]
    v = vertices[k + 1] - vertices[k]
    u, v = u / np.hypot(*u), v / np.hypot(*v)
    cross = u[0] * v[1] - u[1] * v[0]
    angle = math.atan2(abs(cross), float(u @ v))
    sign = 1.0 if cross >= 0 else -1.0
    t1 = vertices[k] - radius * math.tan(angle / 2) * u
    t2 = vertices[k] + radius * math.tan(angle / 2) * v
    centre = t1 + sign * radius * np.array([-u[1], u[0]])
    sides = math.ceil(angle / (2 * math.atan(STEP / (4 * radius))))
    half = angle / sides / 2
    phi = math.atan2(*(t1 - centre)[::-1]) + sign * half * (2 * np.arange(sides) + 1)
    ring = centre + radius / math.cos(half) * np.column_stack([np.cos(phi), np.sin(phi)])
    return np.vstack([t1, ring, t2])


def check_promises(occ, cells, corner_cutting=False):
    """Smooth ``cells`` and assert every promise of :mod:`planners.smoothing.arcs`."""
    occ = np.ascontiguousarray(occ, dtype=bool)
    cells = np.asarray(cells)
    centres = cells + 0.5
    s = smooth_shortcut_arcs(occ, cells, corner_cutting=corner_cutting)
    pts = s.points
    grid = maps.GridMap(occ)
    # ends exactly at the cell centres; pieces no longer than the step
    assert np.array_equal(pts[0], centres[0]) and np.array_equal(pts[-1], centres[-1])
    assert np.hypot(*np.diff(pts, axis=0).T).max(initial=0.0) <= STEP + 1e-9
    # exactly collision-free under the corner rule
    assert not colliding_segments(occ, pts, corner_cutting).any()
    # clearance never below the cell path's, away from the end cells
    floor = exact_clearance(occ, centres, cells)
    curve_clearance = exact_clearance(occ, pts, cells)
    if math.isfinite(floor) and math.isfinite(curve_clearance):
        # (a curve that never leaves the end cells, such as a diagonal between them, has none)
        assert curve_clearance >= floor - 1e-9
        if outside_end_cells(resample(pts, STEP), cells[0], cells[-1]).any():
            # the metrics measure the same on their samples (all of them if none is outside)
            assert path_metrics(grid, pts).min_clearance_cells >= floor - 1e-9
    # no backtracking: the shortcut's vertices are path cells in order, and every point's
    # progress along the shortcut never decreases; no self-intersection where the cells have none
    assert s.shortcut[0] == 0 and s.shortcut[-1] == len(cells) - 1
    assert np.all(np.diff(s.shortcut) > 0)
    if len(s.shortcut) > 1:
        assert np.all(np.diff(stations(pts, centres[s.shortcut])) >= -1e-7)
    if not crossings(centres):
        assert not crossings(pts)
    # total turning on the common step: never above the cell path's, nor 10 % above the
    # reference shortcut's
    turning = path_metrics(grid, resample(pts, STEP)).total_turning_rad
    cell_turning = path_metrics(grid, resample(centres, STEP)).total_turning_rad
    reference = path_metrics(grid, reference_shortcut(occ, centres, cells, corner_cutting))
    assert turning <= cell_turning + 1e-9
    assert turning <= 1.1 * reference.total_turning_rad + 1e-9
    # curvature bounded by the minimum radius except at the counted corners, where an arc of
    # the minimum radius is indeed invalid (or the corner was made sharp to avoid a crossing)
    assert tight_turns(pts, RADIUS) <= s.radius_exceptions
    if s.radius_exceptions == 0:
        assert menger_curvatures(pts).max(initial=0.0) <= (1 + 1e-6) / RADIUS
    vertices = centres[s.shortcut]
    for k in np.nonzero((s.radii < RADIUS) & (np.arange(len(s.radii)) > 0))[0]:
        if k == len(vertices) - 1 or _straight(vertices, k) or s.radii[k] == 0.0:
            continue
        arc = rebuilt_corner(vertices, k, RADIUS)
        fits = _fits(vertices, k, RADIUS)
        valid = not colliding_segments(occ, arc, corner_cutting).any() and (
            not math.isfinite(floor) or exact_clearance(occ, arc, cells) >= floor - 1e-9
        )
        assert not (fits and valid), f"corner {k} could have kept the radius"
    return s


def _straight(vertices, k):
    u, v = vertices[k] - vertices[k - 1], vertices[k + 1] - vertices[k]
    return abs(u[0] * v[1] - u[1] * v[0]) < 1e-12 and u @ v > 0


def _fits(vertices, k, radius):
    """Whether an arc of ``radius`` at corner ``k`` fits in the corner's share of its lines
    (half of a line shared with another corner, less a quarter step at each end)."""
    u, v = vertices[k] - vertices[k - 1], vertices[k + 1] - vertices[k]
    angle = math.atan2(abs(u[0] * v[1] - u[1] * v[0]), float(u @ v))
    last = len(vertices) - 1
    share = min(np.hypot(*u) * (1 if k == 1 else 0.5), np.hypot(*v) * (1 if k + 1 == last else 0.5))
    return radius * math.tan(angle / 2) <= share - STEP / 4


def random_query(seed, size, density):
    rng = np.random.default_rng(seed)
    occ = rng.random(size) < density
    free = np.argwhere(~occ)
    if len(free) < 2:
        return occ, None, None
    (sy, sx), (gy, gx) = free[rng.choice(len(free), 2, replace=False)]
    return occ, (int(sx), int(sy)), (int(gx), int(gy))


# Each example plans and smooths on a small random map with every check above (a few ms each,
# the brute-force crossing test the largest part); 150 examples cover the three movement models,
# open and cluttered maps.
@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 2**32 - 1),
    size=st.tuples(st.integers(2, 40), st.integers(2, 40)),
    density=st.floats(0.0, 0.45),
    movement=st.sampled_from(["4", "8", "8-corner-cutting"]),
    planner=st.sampled_from(["astar", "improved-hybrid-astar"]),
)
def test_every_promise_on_random_maps(seed, size, density, movement, planner):
    occ, start, goal = random_query(seed, size, density)
    if start is None:
        return
    result = solve(planner, occ, start, goal, movement=movement, smooth=False)
    if result.solved:
        check_promises(occ, result.path, movement == "8-corner-cutting")


@pytest.mark.parametrize("name", ["paper-10x10", "paper-20x20", "paper-50x50"])
@pytest.mark.parametrize("planner", ["astar", "improved-hybrid-astar"])
def test_every_promise_on_the_paper_maps(name, planner):
    grid = maps.load(name)
    for q in maps.entry(name).queries(grid):
        result = solve(planner, grid, q.start, q.goal, smooth=False)
        check_promises(grid.occupancy, result.path)


# Twelve queries spread over each map's scenarios (four on the 512 x 512 map, whose long paths
# make the brute-force oracles slow).
@pytest.mark.parametrize(
    ("name", "count"),
    [
        ("arena", 12),
        ("den312d", 12),
        ("room-64-64-8", 12),
        ("random-64-64-10", 12),
        ("maze-32-32-2", 12),
        ("8room_000", 4),
    ],
)
def test_every_promise_on_shipped_moving_ai_maps(name, count):
    grid = maps.load(name)
    queries = maps.entry(name).queries(grid)
    for q in queries[:: max(1, len(queries) // count)][:count]:
        result = solve("jps", grid, q.start, q.goal)
        check_promises(grid.occupancy, result.path)


def test_the_paper_query_keeps_the_bound_and_turns_less_than_its_cells():
    grid = maps.load("paper-50x50")
    result = solve("improved-hybrid-astar", grid, (2, 47), (45, 3), smoother="shortcut-arcs")
    s = check_promises(grid.occupancy, result.path)
    assert np.array_equal(result.smoothed, s.points)
    assert result.smoothing_tight_turns == 0 == s.radius_exceptions
    cells = path_metrics(grid, np.add(result.path, 0.5))
    assert path_metrics(grid, s.points).total_turning_rad < 0.5 * cells.total_turning_rad


def test_a_radius_the_space_does_not_allow_is_counted():
    # A one-cell corridor with a right-angle turn: the arc of radius 2 would leave it.
    occ = np.ones((6, 6), bool)
    occ[1, 1:5] = False
    occ[1:5, 4] = False
    cells = [(x, 1) for x in range(1, 5)] + [(4, y) for y in range(2, 5)]
    s = smooth_shortcut_arcs(occ, cells, min_turn_radius=2.0)
    assert s.radius_exceptions == 1 and 0 < s.radii[1] < 2.0
    assert tight_turns(s.points, 2.0) == 1
    assert not colliding_segments(occ, s.points, False).any()
    # with the default half a cell it fits: no exception
    assert smooth_shortcut_arcs(occ, cells).radius_exceptions == 0


def test_a_path_that_runs_back_beside_itself_does_not_cross():
    # A hairpin around a one-cell wall: the two legs are two cells apart.
    occ = np.zeros((5, 12), bool)
    occ[2, 0:10] = True
    cells = [(x, 1) for x in range(0, 11)] + [(10, 2)] + [(x, 3) for x in range(10, -1, -1)]
    s = check_promises(occ, cells)
    assert not crossings(s.points)


def test_straight_paths_and_tiny_paths():
    occ = np.zeros((3, 8), bool)
    for cells in ([(0, 0)], [(0, 0), (1, 0)], [(x, 1) for x in range(8)]):
        s = smooth_shortcut_arcs(occ, cells)
        assert s.radius_exceptions == 0 and s.repairs == 0
        assert np.array_equal(s.points[[0, -1]], np.asarray(cells)[[0, -1]] + 0.5)


def test_bad_arguments():
    occ = np.zeros((2, 2), bool)
    with pytest.raises(ValueError, match="empty"):
        smooth_shortcut_arcs(occ, [])
    with pytest.raises(ValueError, match="min_turn_radius"):
        smooth_shortcut_arcs(occ, [(0, 0)], min_turn_radius=0.0)


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), density=st.floats(0.0, 0.4))
def test_exact_polyline_clearance_agrees_with_dense_sampling(seed, density):
    rng = np.random.default_rng(seed)
    occ = rng.random((10, 10)) < density
    pts = rng.random((4, 2)) * 10
    ends = np.floor(pts[[0, -1]]).astype(np.int64)
    exact = polyline_clearance(occ, pts, ends[0], ends[1])
    dense = resample(pts, 0.002)
    away = outside_end_cells(dense, ends[0], ends[1])
    if not away.any():
        assert exact == math.inf
        return
    sampled = clearances(occ, dense[away]).min()
    # the exact value is a minimum; 0.002-cell sampling can miss it by at most a step (where
    # the minimum lies on the border of an end cell, which the samples approach only to a step)
    assert sampled - 0.0021 <= exact <= sampled + 1e-12


# Random polylines of a few pieces, often crossing, sometimes touching at grid points.
@settings(max_examples=300, deadline=None)
@given(
    points=st.lists(
        st.tuples(st.integers(0, 12).map(lambda v: v / 2), st.integers(0, 12).map(lambda v: v / 2)),
        min_size=2,
        max_size=9,
    )
)
def test_the_crossing_search_agrees_with_brute_force(points):
    pts = np.asarray(points, dtype=float)
    steps = np.hypot(*np.diff(pts, axis=0).T)
    if (steps == 0).any():
        return  # a repeated point is no polyline piece
    i, j = first_crossing(pts)
    assert (i >= 0) == crossings(pts)
    if i >= 0:
        # pieces i and j are the first and last of these three: they are the ones that meet
        assert j > i + 1 and crossings(pts[[i, i + 1, j, j + 1]])
