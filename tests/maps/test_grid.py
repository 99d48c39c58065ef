"""GridMap: immutability, world frame, resampling that never frees a blocked area."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from maps import GridMap


def test_occupancy_is_a_read_only_copy():
    source = np.zeros((2, 3), dtype=bool)
    grid = GridMap(source)
    source[0, 0] = True
    assert not grid.occupancy[0, 0]
    with pytest.raises(ValueError):
        grid.occupancy[0, 0] = True
    with pytest.raises(AttributeError):
        grid.name = "x"


@pytest.mark.parametrize(
    ("kwargs", "fragment"),
    [
        ({"occupancy": np.zeros(3, bool)}, "must be 2-D"),
        ({"occupancy": np.zeros((0, 4), bool)}, "at least one cell"),
        ({"occupancy": np.zeros((2, 2), bool), "resolution_m": 0}, "positive"),
        ({"occupancy": np.zeros((2, 2), bool), "resolution_m": math.nan}, "positive"),
        ({"occupancy": np.zeros((2, 2), bool), "origin_m": (0, math.inf)}, "finite"),
    ],
)
def test_invalid_grids(kwargs, fragment):
    with pytest.raises(ValueError, match=fragment):
        GridMap(**kwargs)


def test_world_transform_respects_flip_and_origin():
    grid = GridMap(np.zeros((4, 6), bool), resolution_m=0.5, origin_m=(-1.0, 2.0, 0.0))
    # the bottom-left cell (0, H-1) touches the origin
    assert grid.cell_to_world(0, 3) == pytest.approx((-0.75, 2.25))
    # the top-right cell
    assert grid.cell_to_world(5, 0) == pytest.approx((-1.0 + 5.5 * 0.5, 2.0 + 3.5 * 0.5))
    assert grid.world_to_cell(-0.99, 2.01) == (0, 3)
    assert grid.world_to_cell(-1.01, 2.01) == (-1, 3)  # off the map, to the left
    xs, ys = np.meshgrid(np.arange(6), np.arange(4))
    wx, wy = grid.cell_to_world(xs, ys)
    bx, by = grid.world_to_cell(wx, wy)
    np.testing.assert_array_equal(bx, xs)
    np.testing.assert_array_equal(by, ys)


def test_world_transform_with_yaw_round_trips():
    grid = GridMap(np.zeros((5, 7), bool), resolution_m=0.2, origin_m=(3.0, -1.0, 0.7))
    for x, y in [(0, 0), (6, 4), (3, 2)]:
        assert grid.world_to_cell(*grid.cell_to_world(x, y)) == (x, y)
    # the lower-left corner of the grid is the origin itself: cell (0, H-1)'s centre is half
    # a cell along both rotated axes from it
    cx, cy = grid.cell_to_world(0, 4)
    c, s = math.cos(0.7), math.sin(0.7)
    assert (cx, cy) == pytest.approx((3.0 + 0.1 * c - 0.1 * s, -1.0 + 0.1 * s + 0.1 * c))


def test_downsample_by_hand():
    occ = np.zeros((5, 5), bool)
    occ[0, 3] = True
    grid = GridMap(occ, resolution_m=0.05)
    coarse = grid.downsample(2)
    # 3x3 coarse cells; the last row and column reach past the map and count as blocked
    assert coarse.occupancy.astype(int).tolist() == [[0, 1, 1], [0, 0, 1], [1, 1, 1]]
    assert coarse.resolution_m == pytest.approx(0.1)
    assert grid.downsample(1) is grid


def test_at_resolution_keeps_the_top_left_corner_in_place():
    grid = GridMap(np.zeros((5, 4), bool), resolution_m=0.05, origin_m=(1.0, 2.0, 0.0))
    coarse = grid.at_resolution(0.1)
    top = 2.0 + 5 * 0.05
    assert coarse.origin_m[1] + coarse.height * 0.1 == pytest.approx(top)
    # the world point at the centre of fine cell (0, 0) lies in coarse cell (0, 0)
    assert coarse.world_to_cell(*grid.cell_to_world(0, 0)) == (0, 0)


def test_invalid_resampling_arguments():
    grid = GridMap(np.zeros((2, 2), bool))
    for bad in (0, -2, 1.5, True):
        with pytest.raises(ValueError):
            grid.downsample(bad)
    with pytest.raises(ValueError):
        grid.at_resolution(-1)


# Each example is a small array, cheap to check; 200 examples explore shapes, densities and
# non-integer ratios well within a second or two.
@settings(max_examples=200, deadline=None)
@given(
    occ=arrays(bool, st.tuples(st.integers(1, 17), st.integers(1, 17))),
    ratio=st.sampled_from([1.0, 1.5, 2.0, 2.5, 3.0, 0.5, 4.0, 7.0]),
)
def test_resampling_never_frees_a_blocked_area(occ, ratio):
    grid = GridMap(occ, resolution_m=0.05)
    coarse = grid.at_resolution(0.05 * ratio)
    # Every fine blocked cell's area must be covered by blocked coarse cells only: check the
    # coarse cells that each blocked fine cell's corners and centre fall in.
    for y, x in zip(*np.nonzero(occ), strict=True):
        for fx, fy in ((x + 0.01, y + 0.01), (x + 0.99, y + 0.99), (x + 0.5, y + 0.5)):
            cx, cy = int(fx // ratio), int(fy // ratio)
            assert coarse.occupancy[cy, cx]
    # and a coarse cell is free only if every fine cell it overlaps is free
    for cy, cx in zip(*np.nonzero(~coarse.occupancy), strict=True):
        y0, y1 = math.floor(cy * ratio), math.ceil((cy + 1) * ratio)
        x0, x1 = math.floor(cx * ratio), math.ceil((cx + 1) * ratio)
        assert y1 <= occ.shape[0] and x1 <= occ.shape[1]
        assert not occ[y0:y1, x0:x1].any()
