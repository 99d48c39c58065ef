"""Path metrics against hand-computed values, a brute-force clearance oracle, and themselves:
the same curve described by other vertices must measure the same."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from maps import GridMap
from planners import solve
from planners.costs.security import obstacle_influence
from planners.geometry.clearance import clearances
from planners.geometry.polyline import resample, uniform_samples
from planners.smoothing.spline import smooth_cells
from study.metrics import METRIC_TOLERANCE, SAMPLE_STEP_CELLS, PathMetrics, path_metrics


# what a corner of turn φ reads: the circle through it and the points a sample step along its legs
def corner_reading(turn):
    return 2 * math.sin(turn / 2) / SAMPLE_STEP_CELLS


def brute_clearance(occ, p):
    h, w = occ.shape
    best = math.inf
    for cy in range(-1, h + 1):
        for cx in range(-1, w + 1):
            if 0 <= cx < w and 0 <= cy < h and not occ[cy, cx]:
                continue
            dx = max(cx - p[0], 0, p[0] - cx - 1)
            dy = max(cy - p[1], 0, p[1] - cy - 1)
            best = min(best, math.hypot(dx, dy))
    return best


def test_clearance_matches_brute_force():
    rng = np.random.default_rng(11)
    occ = rng.random((15, 20)) < 0.15
    points = rng.uniform([0, 0], [20, 15], size=(400, 2))
    got = clearances(occ, points)
    expected = [brute_clearance(occ, p) for p in points]
    np.testing.assert_allclose(got, expected, rtol=0, atol=1e-12)


def test_straight_corridor_by_hand():
    occ = np.zeros((3, 6), bool)
    occ[0, :] = True
    occ[2, :] = True
    grid = GridMap(occ, resolution_m=0.5)
    m = path_metrics(grid, [(0.5, 1.5), (5.5, 1.5)])
    assert m.length_cells == 5 and m.length_m == 2.5
    assert m.min_clearance_cells == pytest.approx(0.5) and m.min_clearance_m == pytest.approx(0.25)
    assert m.mean_clearance_cells == pytest.approx(0.5)
    # 50 samples at x = 0.55, 0.65, …, 5.45; those inside the start and goal cells are left out
    assert m.unsafe_samples == m.samples == 40
    assert m.turning_points == 0 and m.total_turning_rad == 0 and m.max_curvature == 0
    # every cell of the middle row has m = 6 (3 above, 3 below; ends also see off-map cells)
    influence = obstacle_influence(grid, 3)
    assert m.safety_cost == pytest.approx(5.0 * influence[1, 1:].sum())


def test_corner_turning_and_curvature():
    grid = GridMap(np.zeros((5, 5), bool))
    m = path_metrics(grid, [(0.5, 0.5), (1.5, 0.5), (1.5, 1.5), (2.5, 2.5)])
    assert m.turning_points == 2
    assert m.total_turning_rad == pytest.approx(math.pi / 2 + math.pi / 4)
    # a right angle, then a 45° corner: both corners, the right angle the sharper
    assert m.max_curvature == pytest.approx(corner_reading(math.pi / 2))


@pytest.mark.parametrize("leg", [0.05, 1.0, math.sqrt(2), 7.3])
def test_a_corner_reads_its_turn_at_the_sample_step_whatever_its_legs(leg):
    """The module docstring's values: 45° and 90° corners read 7.65 and 14.14, above 4."""
    grid = GridMap(np.zeros((20, 20), bool))
    corner = np.array([10.5, 10.5])
    for turn, reads in ((math.pi / 4, 7.6537), (math.pi / 2, 14.1421), (3 * math.pi / 4, 18.4776)):
        out = corner + leg * np.array([math.cos(turn), math.sin(turn)])
        m = path_metrics(grid, [corner - (leg, 0.0), corner, out])
        assert m.max_curvature == pytest.approx(reads, abs=1e-4)
        assert m.total_turning_rad == pytest.approx(turn)


def test_uniform_samples_forget_the_vertices():
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.35]])
    out = uniform_samples(pts, 0.1)
    assert len(out) == 14
    spacing = np.hypot(*np.diff(resample(out, 1.0), axis=0).T)
    assert not any(np.allclose(p, [1.0, 0.0]) for p in out)  # the corner is not a sample
    assert spacing.max() <= 1.35 / 14 + 1e-12  # equal along the path (less across the corner)
    np.testing.assert_allclose(out[0], [1.35 / 28, 0.0])


def test_resample_keeps_vertices_and_spacing():
    """The smoothers' resampling (not the metrics'): every vertex stays."""
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.35]])
    out = resample(pts, 0.1)
    assert out[0].tolist() == [0, 0] and out[-1].tolist() == [1.0, 0.35]
    assert np.hypot(*np.diff(out, axis=0).T).max() <= 0.1 + 1e-12
    assert any(np.allclose(p, [1.0, 0.0]) for p in out)


def test_resample_divides_each_piece_into_equal_parts():
    """Each piece in ceil(length / step) equal parts (one for a piece of exactly ``step`` or a
    repeated point), bit for bit as ``np.linspace`` divides it, on seeded random polylines."""
    rng = np.random.default_rng(7)
    for _ in range(300):
        pts = rng.random((int(rng.integers(2, 9)), 2)) * rng.choice([0.1, 1.0, 10.0])
        pts[rng.integers(1, len(pts))] = pts[0] if rng.random() < 0.3 else pts[-1]
        step = float(rng.choice([0.1, 0.25, 1.0]))
        pts = np.round(pts / step) * step if rng.random() < 0.3 else pts  # exact-step pieces
        expected = [pts[:1]]
        for a, b in itertools.pairwise(pts):
            count = max(1, int(np.ceil(np.hypot(*(b - a)) / step - 1e-9)))
            expected.append(a + np.linspace(0.0, 1.0, count + 1)[1:, None] * (b - a))
        assert np.array_equal(resample(pts, step), np.concatenate(expected))


def test_clearance_leaves_out_the_ends():
    occ = np.zeros((5, 5), bool)
    occ[0, 0] = True  # next to the start only
    # From the centre of (1, 1) to that of (3, 3): the start cell's centre is 0.71 from the
    # blocked corner (1, 1), the point (2, 2) where the path leaves the start cell is √2 away.
    m = path_metrics(GridMap(occ), [(1.5, 1.5), (3.5, 3.5)])
    assert m.min_clearance_cells == pytest.approx(math.sqrt(2))
    assert m.mean_clearance_cells > m.min_clearance_cells


def test_a_path_inside_its_end_cells_is_measured_whole():
    occ = np.zeros((4, 4), bool)
    occ[0, 0] = True
    m = path_metrics(GridMap(occ), [(1.5, 1.5), (2.5, 1.5)])
    # the start point (1.5, 1.5) is nearest to the blocked cell's corner (1, 1)
    assert m.min_clearance_cells == pytest.approx(math.sqrt(0.5))
    assert m.samples == 10


def test_single_point_path():
    m = path_metrics(GridMap(np.zeros((2, 2), bool)), [(0.5, 0.5)])
    assert m.length_cells == 0 and m.samples == 1 and m.safety_cost == 0
    assert m.min_clearance_cells == 0.5 and m.max_curvature == 0 and m.unsafe_cells == 0


# -- the same curve, other vertices --------------------------------------------------------------


def densify(points, rng, extra):
    """The same curve with ``extra`` points inserted at random on its pieces, some repeated."""
    pts = np.asarray(points, dtype=np.float64)
    out = [pts[:1]]
    lengths = np.hypot(*np.diff(pts, axis=0).T)
    weights = lengths / lengths.sum()
    per_piece = rng.multinomial(extra, weights)
    for a, b, k in zip(pts[:-1], pts[1:], per_piece, strict=True):
        t = np.sort(rng.random(k))
        inner = a + t[:, None] * (b - a)
        if k and rng.random() < 0.3:
            j = rng.integers(0, k)
            inner = np.insert(inner, j, inner[j], axis=0)
        out += [inner, b[None]]
    return np.concatenate(out)


def assert_same_metrics(a: PathMetrics, b: PathMetrics):
    for name, x in a.as_dict().items():
        y = getattr(b, name)
        if isinstance(x, int):
            assert x == y, name
        else:
            assert abs(x - y) <= METRIC_TOLERANCE, (name, x, y)


def cell_centres(cells):
    return np.asarray(cells, dtype=np.float64) + 0.5


ROOM = GridMap(np.pad(np.zeros((14, 14), bool), 1, constant_values=True))


def test_an_l_shape_as_three_vertices_or_as_cell_centres():
    """The issue's example: 0.236 against 1.414 before; now both the right angle's reading."""
    corner = [(1, 1), (7, 1), (7, 7)]
    cells = [(x, 1) for x in range(1, 8)] + [(7, y) for y in range(2, 8)]
    sparse = path_metrics(ROOM, cell_centres(corner))
    dense = path_metrics(ROOM, cell_centres(cells))
    assert_same_metrics(sparse, dense)
    assert dense.max_curvature == pytest.approx(corner_reading(math.pi / 2))


ZIGZAGS = {
    # a 4-connected staircase: right angles exactly one cell apart
    "staircase": cell_centres([(1 + (i + 1) // 2, 1 + i // 2) for i in range(15)]),
    # an 8-connected zig-zag: right angles √2 apart
    "diagonal zig-zag": cell_centres([(1 + i, 4 + i % 2) for i in range(12)]),
    # a fine zig-zag, several corners to a cell
    "fine zig-zag": np.array([(2.0 + 0.3 * i, 5.0 + 0.2 * (i % 2)) for i in range(30)]),
}


@pytest.mark.parametrize("name", list(ZIGZAGS))
@given(seed=st.integers(0, 2**32 - 1), extra=st.integers(1, 200))
@settings(max_examples=25, deadline=None)
def test_zig_zags_at_any_density(name, seed, extra):
    pts = ZIGZAGS[name]
    base = path_metrics(ROOM, pts)
    assert_same_metrics(base, path_metrics(ROOM, densify(pts, np.random.default_rng(seed), extra)))


def test_the_staircase_reads_its_right_angles():
    reading = path_metrics(ROOM, ZIGZAGS["staircase"]).max_curvature
    assert reading == pytest.approx(corner_reading(math.pi / 2))


def random_map(rng):
    h, w = rng.integers(6, 30, size=2)
    return GridMap(rng.random((h, w)) < rng.uniform(0.0, 0.35))


@given(seed=st.integers(0, 2**32 - 1), extra=st.integers(1, 300))
@settings(max_examples=60, deadline=None)
def test_random_polylines_at_any_density(seed, extra):
    rng = np.random.default_rng(seed)
    grid = random_map(rng)
    pts = rng.uniform((0, 0), (grid.width, grid.height), size=(int(rng.integers(2, 9)), 2))
    s = int(rng.integers(1, 4))
    base = path_metrics(grid, pts, safety_distance_cells=s)
    assert_same_metrics(base, path_metrics(grid, densify(pts, rng, extra), safety_distance_cells=s))


@given(seed=st.integers(0, 2**32 - 1), extra=st.integers(1, 300))
@settings(max_examples=25, deadline=None)
def test_grid_and_smoothed_paths_at_any_density(seed, extra):
    """A* paths (a vertex per cell, or only their corners) and their smoothed curves."""
    rng = np.random.default_rng(seed)
    grid = random_map(rng)
    free = np.argwhere(~grid.occupancy)
    if len(free) < 2:
        return
    (sy, sx), (gy, gx) = free[rng.choice(len(free), 2, replace=False)]
    result = solve("astar", grid.occupancy, (int(sx), int(sy)), (int(gx), int(gy)))
    if not result.solved or len(result.path) < 3:
        return
    centres = cell_centres(result.path)
    steps = np.diff(centres, axis=0)
    corners = np.any(steps[1:] != steps[:-1], axis=1)
    sparse = centres[np.concatenate([[True], corners, [True]])]
    base = path_metrics(grid, centres)
    assert_same_metrics(base, path_metrics(grid, sparse))
    assert_same_metrics(base, path_metrics(grid, densify(sparse, rng, extra)))
    smoothed = smooth_cells(grid.occupancy, result.path).points
    assert_same_metrics(
        path_metrics(grid, smoothed), path_metrics(grid, densify(smoothed, rng, extra))
    )


def test_samples_are_a_common_step_apart():
    pts = cell_centres([(1, 1), (7, 1), (7, 7)])
    samples = uniform_samples(pts, SAMPLE_STEP_CELLS)
    along = np.hypot(*np.diff(samples, axis=0).T)
    assert len(samples) == 120
    np.testing.assert_allclose(along[along > 0.1 - 1e-9], 0.1)  # all but the cut corner
