"""The footprint's sweep: doorways passable exactly at the body's width (straight through) and
its diagonal (turning inside), random poses against shapely's intersection, rotations within
the stated bound, and a disc footprint giving the inscribed-radius answer."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from shapely import affinity

from maps.grid import GridMap
from study.robot import Body, Footprint, path_motion, sweep
from study.robot.sweep import DEFAULT_TOLERANCE_M, MAX_TOLERANCE_M, swept_parts

BELLABOT = Body(Footprint.rectangle(0.565, 0.537), name="BellaBot")
WIDTH = 0.537
DIAGONAL = math.hypot(0.565, 0.537)


def doorway(gap_m: float) -> tuple[GridMap, float]:
    """A 60 x 60 map with a wall 4 cells thick down its middle (columns 28-31) and a doorway
    of exactly ``gap_m`` in it (rows 20-39, the cells sized to fit), and the doorway's centre
    (m) on both axes."""
    occ = np.zeros((60, 60), dtype=bool)
    occ[:, 28:32] = True
    occ[20:40, 28:32] = False
    resolution = gap_m / 20
    return GridMap(occ, resolution_m=resolution), 30 * resolution


@pytest.mark.parametrize(
    ("gap", "passes"),
    [
        (WIDTH - 1e-3, False),
        (WIDTH - 1e-6, False),
        (WIDTH, True),
        (WIDTH + 1e-6, True),
        (WIDTH + 1e-3, True),
    ],
)
def test_a_doorway_is_passable_straight_through_exactly_at_the_body_width(gap, passes):
    grid, centre = doorway(gap)
    result = sweep(grid, BELLABOT, [(0.4, centre), (2.0 * centre - 0.4, centre)])
    assert result.feasible is passes
    assert result.turns_in_place == 0
    if passes:
        assert result.min_clearance_m == pytest.approx((gap - WIDTH) / 2, abs=1e-9)
    else:
        # two slivers of the door's jambs, each the wall's thickness by the excess per side
        thickness = 4 * grid.resolution_m
        assert result.worst_overlap_m2 == pytest.approx(thickness * (WIDTH - gap), rel=0.01)


@pytest.mark.parametrize("tolerance", [DEFAULT_TOLERANCE_M, MAX_TOLERANCE_M, 0.001])
def test_turning_around_in_a_doorway_needs_the_body_diagonal_within_the_bound(tolerance):
    def turns_around(gap):
        grid, centre = doorway(gap)
        path = [(centre - 0.6, centre), (centre, centre), (centre - 0.6, centre)]
        result = sweep(grid, BELLABOT, path, tolerance_m=tolerance)
        assert result.turns_in_place == 1
        assert result.turn_in_place_rad == pytest.approx(math.pi)
        return result

    # A turn can only be found blocked when it is (the sweep is conservative) ...
    assert not turns_around(DIAGONAL - 1e-4).feasible
    # ... and is found clear once the door is wider by the bound on each side.
    clear = turns_around(DIAGONAL + 2 * tolerance)
    assert clear.feasible
    assert 0.0 <= clear.min_clearance_m <= tolerance + 1e-9
    # Straight through, the same door leaves (gap - width) / 2 on each side.
    grid, centre = doorway(DIAGONAL + 2 * tolerance)
    straight = sweep(grid, BELLABOT, [(centre - 0.6, centre), (centre + 0.6, centre)])
    assert straight.min_clearance_m == pytest.approx((DIAGONAL + 2 * tolerance - WIDTH) / 2)


def blocked_oracle(grid: GridMap) -> shapely.Geometry:
    """Every blocked cell and the outside of the map as one shapely geometry, from the map's
    own cell centres (independent of the sweep's cell boxes)."""
    rows, cols = np.nonzero(grid.occupancy)
    wx, wy = grid.cell_to_world(cols, rows)
    half = grid.resolution_m / 2
    cells = shapely.box(wx - half, wy - half, wx + half, wy + half)
    x1, y1 = grid.width * grid.resolution_m, grid.height * grid.resolution_m
    outside = shapely.box(-100, -100, x1 + 100, y1 + 100).difference(shapely.box(0, 0, x1, y1))
    return shapely.union_all([*cells, outside])


def posed(footprint: Footprint, x: float, y: float, heading: float) -> shapely.Polygon:
    shape = affinity.rotate(footprint.polygon, heading, origin=(0, 0), use_radians=True)
    return affinity.translate(shape, x, y)


@pytest.mark.parametrize("seed", [1, 2])
@pytest.mark.parametrize(
    "footprint",
    [
        Footprint.rectangle(0.565, 0.537),
        # not convex: an L, cut into triangles
        Footprint(
            ((0.3, -0.2), (0.3, 0.05), (0.05, 0.05), (0.05, 0.25), (-0.2, 0.25), (-0.2, -0.2))
        ),
    ],
)
def test_footprints_at_random_poses_agree_with_shapely(seed, footprint):
    rng = np.random.default_rng(seed)
    grid = GridMap(rng.random((80, 80)) < 0.003, resolution_m=0.05)
    oracle = blocked_oracle(grid)
    body = Body(footprint)
    seen = []
    for x, y, heading in zip(
        *rng.uniform([0.2, 0.2, -np.pi], [3.8, 3.8, np.pi], (300, 3)).T, strict=True
    ):
        shape = posed(footprint, x, y, heading)
        distance = shape.distance(oracle)
        overlap = shape.intersection(oracle).area
        if distance < 2e-6 and overlap < 1e-6:  # touching: too close to call at that step
            continue
        # a path that moves 1 µm along the heading: the sweep is the pose, give or take 1 µm
        # (a shorter step would round its heading)
        tip = (x + 1e-6 * math.cos(heading), y + 1e-6 * math.sin(heading))
        result = sweep(grid, body, [(x, y), tip])
        assert result.feasible is (overlap == 0.0)
        assert result.min_clearance_m == pytest.approx(distance, abs=1.1e-6)
        assert result.worst_overlap_m2 == pytest.approx(overlap, abs=1.1e-6)
        seen.append(result.feasible)
    assert len(seen) > 250 and 20 < sum(seen) < len(seen) - 20  # both kinds, many of each


@pytest.mark.parametrize("turn", [0.05, math.pi / 2, 2.5, math.pi])
@pytest.mark.parametrize("tolerance", [DEFAULT_TOLERANCE_M, MAX_TOLERANCE_M])
def test_a_rotation_sweep_covers_the_true_one_and_exceeds_it_by_at_most_the_bound(turn, tolerance):
    footprint = Footprint(((0.4, 0.1), (-0.1, 0.3), (-0.3, -0.2), (0.2, -0.25)))
    out = (math.cos(turn), math.sin(turn))
    motion = path_motion([(-1e-9, 0.0), (0.0, 0.0), (1e-9 * out[0], 1e-9 * out[1])])
    assert abs(motion.turn[0]) == pytest.approx(turn)  # a reversal turns by -π
    parts, owner = swept_parts(Body(footprint), motion, tolerance)
    computed = shapely.union_all(parts[owner == 2])  # the bend's rotation
    # The true sweep, densely: 1000 poses, each inside it, every point of it within `dense`
    # of one of them.
    count = 1000
    poses = [posed(footprint, 0.0, 0.0, a) for a in np.linspace(0.0, motion.turn[0], count + 1)]
    dense = 2 * footprint.circumscribed_radius_m * math.sin(turn / count / 2)
    assert shapely.covers(computed.buffer(1e-12), poses).all()
    # every point of the computed sweep's boundary (sampled every 2 mm) is near a pose
    boundary = shapely.points(shapely.get_coordinates(shapely.segmentize(computed, 2e-3)))
    _, gap = shapely.STRtree(poses).query_nearest(boundary, return_distance=True)
    assert gap.max() <= tolerance + dense


def regular_polygon(radius: float, sides: int) -> Footprint:
    """The regular polygon around the disc of ``radius`` (its sides touch the circle)."""
    angles = np.arange(sides) * 2 * np.pi / sides
    outer = radius / math.cos(math.pi / sides)
    return Footprint(tuple(zip(outer * np.cos(angles), outer * np.sin(angles), strict=True)))


@pytest.mark.parametrize("seed", [3, 4, 5])
def test_a_disc_footprint_gives_the_inscribed_radius_answer(seed):
    rng = np.random.default_rng(seed)
    radius, sides = 0.27, 32
    disc = Body(regular_polygon(radius, sides))
    polygon_excess = radius * (1 / math.cos(math.pi / sides) - 1)
    grid = GridMap(rng.random((60, 60)) < 0.04, resolution_m=0.1)
    oracle = blocked_oracle(grid)
    decided = 0
    for _ in range(20):
        path = rng.uniform(0.3, 5.7, (4, 2))
        line = shapely.LineString(path)
        # today's reading: the path's own least clearance against the robot's radius
        line_clearance = line.distance(oracle)
        result = sweep(grid, disc, path)
        margin = line_clearance - radius
        assert result.min_clearance_m <= max(margin, 0.0) + 1e-9
        if abs(margin) <= DEFAULT_TOLERANCE_M + polygon_excess:
            continue
        decided += 1
        assert result.feasible is (margin > 0)
        if result.feasible:
            assert result.min_clearance_m >= margin - DEFAULT_TOLERANCE_M - polygon_excess
    assert decided >= 15


def test_a_path_off_the_map_is_blocked_and_a_long_way_from_walls_is_measured():
    occ = np.zeros((200, 200), dtype=bool)
    occ[100, 140] = True  # one blocked cell, 3.5 m ahead (the square [14, 14.1] x [9.9, 10])
    grid = GridMap(occ, resolution_m=0.1)
    far = sweep(grid, BELLABOT, [(10.0, 9.95), (10.2, 9.95)])
    # far beyond the first search: found by the second, nearer than the map's edge (9.7 m)
    assert far.feasible and far.min_clearance_m == pytest.approx(14.0 - 10.2 - 0.2825, abs=1e-9)
    off = sweep(grid, BELLABOT, [(1.0, 1.0), (30.0, 1.0)])
    assert not off.feasible and off.min_clearance_m == 0.0
