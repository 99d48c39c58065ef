"""The paper's cubic-spline smoothing (endpoints kept, exact collision-freedom, repairs counted)
and the ``smoother`` parameter that chooses among the smoothers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from scipy.interpolate import CubicSpline

import maps
from planners import solve
from planners.errors import PlannerConfigError
from planners.geometry.traversal import colliding_segments
from planners.smoothing.arcs import smooth_shortcut_arcs
from planners.smoothing.nav2_simple import smooth_nav2_simple
from planners.smoothing.smoothers import tight_turns
from planners.smoothing.spline import smooth_cells, turning_indices
from study.metrics import path_metrics
from tests.planners.reference import SMOOTHING_PLANNERS


def check_smoothed(occ, cells, smoothed, corner_cutting, step=0.1):
    pts = smoothed.points
    assert np.array_equal(pts[0], np.asarray(cells[0]) + 0.5)
    assert np.array_equal(pts[-1], np.asarray(cells[-1]) + 0.5)
    assert np.hypot(*np.diff(pts, axis=0).T).max(initial=0) <= step + 1e-9
    assert not colliding_segments(occ, pts, corner_cutting).any()
    h, w = occ.shape
    assert (pts >= 0).all() and (pts[:, 0] <= w).all() and (pts[:, 1] <= h).all()


def test_turning_indices():
    cells = np.array([(0, 0), (1, 0), (2, 0), (3, 1), (4, 2), (4, 3)])
    assert turning_indices(cells).tolist() == [0, 2, 4, 5]
    assert turning_indices(cells[:2]).tolist() == [0, 1]


def test_no_obstacle_means_no_repair_and_a_c2_curve():
    occ = np.zeros((6, 6), bool)
    cells = [(0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (3, 2), (4, 3), (5, 4)]
    s = smooth_cells(occ, cells)
    check_smoothed(occ, cells, s, False)
    assert s.repairs == 0 and s.straight_pieces == 0
    # the points lie on the natural spline through the turning points' centres
    knots = np.asarray(cells)[turning_indices(np.asarray(cells))] + 0.5
    chord = np.concatenate(([0], np.cumsum(np.hypot(*np.diff(knots, axis=0).T))))
    spline = CubicSpline(chord, knots, axis=0, bc_type="natural")
    dense = spline(np.linspace(0, chord[-1], 2000))
    nearest = np.min(
        np.hypot(*(s.points[:, None, :] - dense[None, :, :]).transpose(2, 0, 1)), axis=1
    )
    assert nearest.max() < 0.01


def test_a_u_turn_that_the_spline_would_cut_gets_repaired():
    # A U-turn around a wall tip in one-cell corridors: the spline through the four turning
    # points swings through the wall, so knots must be added until it stays in the corridor.
    occ = np.ones((5, 7), bool)
    occ[1, 1:6] = occ[3, 1:6] = False
    occ[2, 5] = False
    cells = [(x, 1) for x in range(1, 6)] + [(5, 2)] + [(x, 3) for x in range(5, 0, -1)]
    knots = np.asarray(cells)[turning_indices(np.asarray(cells))] + 0.5
    chord = np.concatenate(([0], np.cumsum(np.hypot(*np.diff(knots, axis=0).T))))
    unrepaired = CubicSpline(chord, knots, axis=0, bc_type="natural")(
        np.linspace(0, chord[-1], 500)
    )
    assert colliding_segments(occ, unrepaired, False).any()
    s = smooth_cells(occ, cells)
    check_smoothed(occ, cells, s, False)
    assert s.repairs == len(s.knots) - len(knots) + s.straight_pieces > 0


def test_single_cell_and_two_cells():
    occ = np.zeros((2, 2), bool)
    s = smooth_cells(occ, [(1, 1)])
    assert s.points.tolist() == [[1.5, 1.5]] and s.repairs == 0
    s = smooth_cells(occ, [(0, 0), (1, 1)])
    check_smoothed(occ, [(0, 0), (1, 1)], s, False)


def test_bad_arguments():
    occ = np.zeros((2, 2), bool)
    with pytest.raises(ValueError, match="empty"):
        smooth_cells(occ, [])
    with pytest.raises(ValueError, match="positive"):
        smooth_cells(occ, [(0, 0)], step=0)


# Each example plans on a small random grid and smooths the path (a few milliseconds); 120
# examples over every movement model cover wall-hugging and diagonal-squeeze paths.
@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    seed=st.integers(0, 2**32 - 1),
    size=st.tuples(st.integers(2, 30), st.integers(2, 30)),
    density=st.floats(0.0, 0.4),
    movement=st.sampled_from(["4", "8", "8-corner-cutting"]),
)
def test_smoothing_random_paths_never_collides(seed, size, density, movement):
    rng = np.random.default_rng(seed)
    occ = rng.random(size) < density
    free = np.argwhere(~occ)
    if len(free) < 2:
        return
    (sy, sx), (gy, gx) = free[rng.choice(len(free), 2, replace=False)]
    result = solve("astar", occ, (int(sx), int(sy)), (int(gx), int(gy)), movement=movement)
    if not result.solved:
        return
    cc = movement == "8-corner-cutting"
    check_smoothed(occ, result.path, smooth_cells(occ, result.path, corner_cutting=cc), cc)


# As above: 120 small random maps, each planned, smoothed and measured in milliseconds.
@settings(max_examples=120, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**32 - 1), density=st.floats(0.05, 0.4))
def test_keep_clearance_never_brings_the_curve_closer_than_the_cells(seed, density):
    rng = np.random.default_rng(seed)
    occ = rng.random(tuple(rng.integers(3, 30, size=2))) < density
    free = np.argwhere(~occ)
    if len(free) < 2:
        return
    (sy, sx), (gy, gx) = free[rng.choice(len(free), 2, replace=False)]
    result = solve("astar", occ, (int(sx), int(sy)), (int(gx), int(gy)))
    if not result.solved or len(result.path) < 3:
        return
    grid = maps.GridMap(occ)
    cells = path_metrics(grid, np.asarray(result.path) + 0.5)
    s = smooth_cells(occ, result.path, keep_clearance=True)
    check_smoothed(occ, result.path, s, False)
    # The promise holds exactly on the curve as returned (the polyline of its points), not
    # only at the points: path_metrics' exact least clearance, away from the end cells.
    curve = path_metrics(grid, s.points)
    assert curve.min_clearance_cells >= cells.min_clearance_cells - 1e-9


@pytest.mark.parametrize("name", ["paper-10x10", "paper-20x20", "paper-50x50", "arena", "den312d"])
def test_smoothing_shipped_maps(name):
    grid = maps.load(name)
    entry = maps.entry(name)
    queries = entry.queries(grid)[:: max(1, len(entry.queries(grid)) // 15)]
    for q in queries:
        result = solve("astar", grid, q.start, q.goal)
        s = smooth_cells(grid.occupancy, result.path)
        check_smoothed(grid.occupancy, result.path, s, False)
        assert math.isfinite(s.points.sum())


# -- the smoother parameter ----------------------------------------------------------------------
def test_the_paper_smoother_is_todays_spline_unchanged():
    grid = maps.load("paper-50x50")
    result = solve("astar", grid, (2, 47), (45, 3), smooth=True, smoother="paper")
    spline = smooth_cells(grid.occupancy, result.path, keep_clearance=True)
    assert np.array_equal(result.smoothed, spline.points)
    assert result.smoothing_repairs == spline.repairs
    raw = solve(
        "improved-hybrid-astar", grid, (2, 47), (45, 3), smoother="paper", keep_clearance=False
    )
    assert np.array_equal(raw.smoothed, smooth_cells(grid.occupancy, raw.path).points)


def test_the_default_smoother_is_shortcut_arcs_and_the_papers_is_named():
    grid = maps.load("paper-20x20")
    q = maps.entry("paper-20x20").queries(grid)[0]
    paper = solve("improved-hybrid-astar", grid, q.start, q.goal, smoother="paper")
    assert np.array_equal(
        paper.smoothed, smooth_cells(grid.occupancy, paper.path, keep_clearance=True).points
    )
    for planner in SMOOTHING_PLANNERS:
        result = solve(planner, grid, q.start, q.goal, smooth=True)
        assert result.params["smoother"] == "shortcut-arcs"
        expected = smooth_shortcut_arcs(grid.occupancy, result.path)
        assert np.array_equal(result.smoothed, expected.points)
        assert result.smoothing_repairs == expected.repairs
        assert result.smoothing_tight_turns == tight_turns(expected.points, 0.5)


def test_nav2_simple_is_a_smoother_of_every_grid_planner():
    grid = maps.load("paper-20x20")
    q = maps.entry("paper-20x20").queries(grid)[0]
    for planner in SMOOTHING_PLANNERS:
        result = solve(planner, grid, q.start, q.goal, smooth=True, smoother="nav2-simple")
        expected = smooth_nav2_simple(grid.occupancy, result.path, resolution_m=grid.resolution_m)
        assert np.array_equal(result.smoothed, expected.points)
        assert result.smoothing_repairs == expected.stopped_early


def test_a_turning_radius_in_metres_uses_the_resolution():
    # A one-cell corridor with a right-angle turn: half a cell fits, two cells (0.1 m) do not.
    occ = np.ones((6, 6), bool)
    occ[1, 1:5] = False
    occ[1:5, 4] = False
    grid = maps.GridMap(occ, resolution_m=0.05)
    default = solve("astar", grid, (1, 1), (4, 4), smooth=True)
    in_cells = solve("astar", grid, (1, 1), (4, 4), smooth=True, min_turn_radius=2.0)
    in_metres = solve("astar", grid, (1, 1), (4, 4), smooth=True, min_turn_radius_m=0.1)
    assert default.smoothing_tight_turns == 0
    assert in_cells.smoothing_tight_turns == in_metres.smoothing_tight_turns == 1
    assert np.array_equal(in_cells.smoothed, in_metres.smoothed)
    with pytest.raises(PlannerConfigError, match="smoother"):
        solve("astar", grid, (1, 1), (2, 1), smooth=True, smoother="bezier")
    with pytest.raises(PlannerConfigError, match="min_turn_radius"):
        solve("astar", grid, (1, 1), (2, 1), smooth=True, min_turn_radius=0)


def test_tight_turns_counts_each_sharp_place_once():
    # a cell path with two right angles, 0.1 apart after resampling: two tight turns
    staircase = [(0.5, 0.5), (3.5, 0.5), (3.5, 3.5), (6.5, 3.5)]
    assert tight_turns(staircase, 0.5) == 2
    assert tight_turns([(0.5, 0.5), (6.5, 0.5)], 0.5) == 0
    with pytest.raises(ValueError, match="min_turn_radius"):
        tight_turns(staircase, 0.0)
