"""Nav2's simple smoother: its update rule, stopping rules, collision handling and segments.

The oracle is a plain-Python transcription of the rule as Nav2's documentation and source state
it (Gauss–Seidel sweeps of ``w_data (x − y) + w_smooth (y₊ + y₋ − 2y)``, stop below the
tolerance, revert to the last full sweep on a blocked point or at the iteration limit, two
refinement passes), run beside the compiled implementation.
"""

from __future__ import annotations

import numpy as np
import pytest

import maps
from planners import solve
from planners.smoothing.nav2_simple import smooth_nav2_simple


def reference_pass(occ, data, w_data=0.2, w_smooth=0.3, tol=1e-10, max_its=1000):
    new, last = [list(p) for p in data], [list(p) for p in data]
    its, change = 0, tol
    while change >= tol:
        its += 1
        change = 0.0
        if its >= max_its:
            return np.array(last), False
        for i in range(1, len(data) - 1):
            for j in range(2):
                old = new[i][j]
                new[i][j] = (
                    old
                    + w_data * (data[i][j] - old)
                    + w_smooth * (new[i + 1][j] + new[i - 1][j] - 2 * old)
                )
                change += abs(new[i][j] - old)
            x, y = int(np.floor(new[i][0])), int(np.floor(new[i][1]))
            h, w = occ.shape
            if not (0 <= x < w and 0 <= y < h) or occ[y, x]:
                return np.array(last), False
        last = [list(p) for p in new]
    return np.array(new), True


def reference(occ, cells):
    data = np.asarray(cells, float) + 0.5
    if len(data) - 1 <= 3:
        return data, 0
    out, ok = reference_pass(occ, data)
    if not ok:
        return out, 1
    for _ in range(2):
        out, ok = reference_pass(occ, out)
        if not ok:
            break
    return out, 0


def test_agrees_with_the_rule_on_an_open_map_and_keeps_the_ends():
    occ = np.zeros((8, 8), bool)
    cells = [(0, 0), (1, 0), (2, 0), (3, 0), (4, 1), (5, 2), (5, 3), (5, 4), (5, 5), (6, 6)]
    s = smooth_nav2_simple(occ, cells)
    expected, stopped = reference(occ, cells)
    assert s.stopped_early == stopped == 0
    np.testing.assert_allclose(s.points, expected, rtol=0, atol=1e-12)
    assert s.points[0].tolist() == [0.5, 0.5] and s.points[-1].tolist() == [6.5, 6.5]
    # it did move the interior points
    assert np.abs(s.points - (np.asarray(cells) + 0.5)).max() > 0.1


def test_a_blocked_point_returns_the_last_full_sweep():
    # A wall hugging an L-shaped path's inner corner: the smoothed corner would enter it.
    occ = np.zeros((6, 6), bool)
    occ[1:6, 0:5] = True
    cells = [(x, 0) for x in range(6)] + [(5, y) for y in range(1, 6)]
    s = smooth_nav2_simple(occ, cells)
    expected, stopped = reference(occ, cells)
    assert s.stopped_early == stopped == 1
    np.testing.assert_allclose(s.points, expected, rtol=0, atol=1e-12)
    for x, y in np.floor(s.points).astype(int):
        assert not occ[y, x]


def test_short_segments_are_left_alone_and_cusps_split_the_path():
    occ = np.zeros((4, 8), bool)
    cells = [(0, 0), (1, 0), (2, 1), (3, 1)]  # four points: not more than four, so untouched
    assert np.array_equal(smooth_nav2_simple(occ, cells).points, np.asarray(cells) + 0.5)
    # a reversal at (5, 0): the two directional segments are smoothed separately, each keeping
    # its ends, so the cusp point itself stays put
    there = [(x, 0) for x in range(6)]
    back = [(x, 1) for x in range(4, -1, -1)]
    s = smooth_nav2_simple(occ, there + back)
    assert s.points[5].tolist() == [5.5, 0.5]
    whole, _ = reference_pass(occ, np.asarray(there + back, float) + 0.5)
    assert whole[5].tolist() != [5.5, 0.5]  # smoothed as one segment, it would have moved


def test_the_tolerance_is_in_metres():
    occ = np.zeros((8, 8), bool)
    cells = [(0, 0), (1, 1), (2, 1), (3, 1), (4, 2), (5, 2), (6, 3), (7, 4)]
    coarse = smooth_nav2_simple(occ, cells, resolution_m=1.0, tolerance_m=1e-2)
    fine = smooth_nav2_simple(occ, cells, resolution_m=0.01, tolerance_m=1e-2)  # 1 cell
    loose = smooth_nav2_simple(occ, cells, resolution_m=1.0, tolerance_m=1.0)
    assert np.array_equal(fine.points, loose.points)
    assert not np.array_equal(coarse.points, loose.points)


@pytest.mark.parametrize("name", ["paper-20x20", "paper-50x50", "arena"])
def test_agrees_with_the_rule_on_shipped_maps(name):
    grid = maps.load(name)
    for q in maps.entry(name).queries(grid)[:5]:
        cells = solve("astar", grid, q.start, q.goal).path
        s = smooth_nav2_simple(grid.occupancy, cells)
        expected, stopped = reference(grid.occupancy, cells)
        assert s.stopped_early == stopped
        np.testing.assert_allclose(s.points, expected, rtol=0, atol=1e-9)


def test_an_empty_path_is_refused():
    with pytest.raises(ValueError, match="empty"):
        smooth_nav2_simple(np.zeros((2, 2), bool), [])
