"""Path metrics against hand-computed values and a brute-force clearance oracle."""

from __future__ import annotations

import math

import numpy as np
import pytest

from maps import GridMap
from planners.clearance import clearances
from planners.polyline import resample
from planners.security import obstacle_influence
from study.metrics import path_metrics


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
    # samples inside the start and goal cells are left out: x in [1, 5) is 40 of the 51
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
    assert m.max_curvature == pytest.approx(math.sqrt(2))  # circle through a unit right angle


def test_resample_keeps_vertices_and_spacing():
    pts = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.35]])
    out = resample(pts, 0.1)
    assert out[0].tolist() == [0, 0] and out[-1].tolist() == [1.0, 0.35]
    assert np.hypot(*np.diff(out, axis=0).T).max() <= 0.1 + 1e-12
    assert any(np.allclose(p, [1.0, 0.0]) for p in out)


def test_clearance_leaves_out_the_ends():
    occ = np.zeros((5, 5), bool)
    occ[0, 0] = True  # next to the start only
    # From the centre of (1, 1) to that of (3, 3): the start cell's centre is 0.71 from the
    # blocked corner, but the first sample outside the start cell is 8/29 of the way along.
    m = path_metrics(GridMap(occ), [(1.5, 1.5), (3.5, 3.5)])
    first_outside = 1.5 + 8 * 2 / 29
    assert m.min_clearance_cells == pytest.approx(math.sqrt(2) * (first_outside - 1))


def test_single_point_path():
    m = path_metrics(GridMap(np.zeros((2, 2), bool)), [(0.5, 0.5)])
    assert m.length_cells == 0 and m.samples == 1 and m.safety_cost == 0
