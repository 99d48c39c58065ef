"""The planners over the robot's pose: the footprint's checks against shapely and the sweep, and
OMPL's SE(2) planners' paths checked by the study's sweep and by dense sampling."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
import shapely
from shapely import affinity

from maps.grid import GridMap
from planners.ompl import make_ompl_planner
from study.robot.body import Body, Footprint
from study.robot.se2 import (
    FootprintChecker,
    cells_to_metres,
    make_body_setup,
    motion_turn_rad,
    pose_motion,
    pose_trip,
    sweep_curves,
    sweep_poses,
)
from study.robot.sweep import DEFAULT_TOLERANCE_M

RES = 0.05
# Not symmetric under a mirror through its axis, so that a heading of the wrong sign shows.
ARROW = Footprint(((0.30, 0.0), (0.05, 0.22), (-0.25, 0.22), (-0.25, -0.15), (0.05, -0.15)))
BELLABOT = Footprint.rectangle(0.565, 0.537)


def random_map(seed: int, shape=(60, 80), blocks=25) -> GridMap:
    """Rectangular blocks of 1-6 cells on an empty map."""
    rng = np.random.default_rng(seed)
    occ = np.zeros(shape, dtype=bool)
    for _ in range(blocks):
        r, c = rng.integers(0, shape[0]), rng.integers(0, shape[1])
        occ[r : r + rng.integers(1, 7), c : c + rng.integers(1, 7)] = True
    return GridMap(occ, resolution_m=RES)


def blocked_union(grid: GridMap):
    """The blocked cells as one shapely geometry in metres, and the map's box."""
    h = grid.height
    r, c = np.nonzero(grid.occupancy)
    cells = shapely.box(c * RES, (h - 1 - r) * RES, (c + 1) * RES, (h - r) * RES)
    return shapely.union_all(cells), shapely.box(0, 0, grid.width * RES, h * RES)


def oracle_overlap(footprint: Footprint, pose_m, blocked, inside) -> float:
    """The area the footprint at ``pose_m`` covers of blocked cells and of the map's outside
    (shapely's polygon intersection of the whole polygon, not the checker's convex parts)."""
    x, y, yaw = pose_m
    body = affinity.translate(
        affinity.rotate(footprint.polygon, yaw, origin=(0, 0), use_radians=True), x, y
    )
    return body.intersection(blocked).area + body.difference(inside).area


def dense_motion_poses(pose_a, pose_b, step_rad=0.002, step_m=0.002):
    """A differential drive's motion between two poses (metres) sampled densely: turn, drive,
    turn (the shorter way round), as the robot makes it."""
    (x1, y1, t1), (x2, y2, t2) = pose_a, pose_b
    out = []
    length = math.hypot(x2 - x1, y2 - y1)
    face = math.atan2(y2 - y1, x2 - x1) if length > 1e-12 else t1
    for a, b in ((t1, face), (face, t2)):
        turn = (b - a + math.pi) % (2 * math.pi) - math.pi
        n = max(int(abs(turn) / step_rad), 1)
        centre = (x1, y1) if (a, b) == (t1, face) else (x2, y2)
        out += [(*centre, a + turn * k / n) for k in range(n + 1)]
        if (a, b) == (t1, face):
            m = max(int(length / step_m), 1)
            out += [(x1 + (x2 - x1) * k / m, y1 + (y2 - y1) * k / m, face) for k in range(m + 1)]
    return out


def test_a_pose_checked_agrees_with_shapely_at_random_poses():
    grid = random_map(3)
    blocked, inside = blocked_union(grid)
    rng = np.random.default_rng(4)
    for footprint in (ARROW, BELLABOT):
        checker = FootprintChecker(grid, Body(footprint))
        poses = rng.random((600, 3)) * [grid.width, grid.height, 2 * math.pi]
        free = [checker.pose_free(*p) for p in poses]
        overlap = [
            oracle_overlap(footprint, m, blocked, inside) for m in cells_to_metres(grid, poses)
        ]
        decided = [(f, a) for f, a in zip(free, overlap, strict=True) if a == 0 or a > 1e-9]
        assert len(decided) > 590
        assert [f for f, _ in decided] == [a == 0 for _, a in decided]
        assert 0.1 < np.mean(free) < 0.9  # both answers are tested


def test_a_motion_checked_agrees_with_the_sweep_of_its_poses():
    grid = random_map(5)
    rng = np.random.default_rng(6)
    for footprint in (ARROW, BELLABOT):
        body = Body(footprint)
        checker = FootprintChecker(grid, body)
        starts = rng.random((900, 3)) * [grid.width, grid.height, 2 * math.pi]
        starts = starts[[checker.pose_free(*p) for p in starts]][:200]
        ends = starts + rng.normal(0, [5, 5, 2], starts.shape)
        verdicts = [checker.motion_free(*a, *b) for a, b in zip(starts, ends, strict=True)]
        swept = [
            sweep_poses(grid, body, cells_to_metres(grid, [a, b])).feasible
            for a, b in zip(starts, ends, strict=True)
        ]
        assert verdicts == swept
        assert 20 < sum(verdicts) < len(verdicts) - 20  # both answers are tested


def test_pose_motion_turns_drives_and_turns():
    poses = [(0.0, 0.0, math.pi / 2), (1.0, 0.0, 0.75 * math.pi), (1.0, 0.0, -math.pi / 2)]
    m = pose_motion(poses)
    assert m.lengths.tolist() == pytest.approx([0, 1, 0, 0, 0])
    # face the piece, turn to the pose's heading, stay (no piece), turn the shorter way round
    assert m.turn.tolist() == pytest.approx([-0.5 * math.pi, 0.75 * math.pi, 0, 0.75 * math.pi])
    grid = GridMap(np.zeros((40, 60), bool), resolution_m=RES)
    s = sweep_poses(grid, Body(ARROW), np.add(poses, (0.5, 1.0, 0.0)))
    assert s.feasible and s.turns_in_place == 2
    assert s.turn_in_place_rad == pytest.approx(2 * math.pi)


def pose_path(ss) -> np.ndarray:
    return np.array([(s.getX(), s.getY(), s.getYaw()) for s in ss.getSolutionPath().getStates()])


def solve(grid, body, start, goal, planner, time_s, seed=1, **setup):
    from ompl import util as ou

    ou.RNG.setSeed(seed)
    ss, checker = make_body_setup(grid, body, start, goal, **setup)
    ss.setPlanner(make_ompl_planner(planner, ss.getSpaceInformation(), grid))
    ss.solve(time_s)
    return ss, checker


@pytest.mark.parametrize("seed", [11, 12, 13])
def test_se2_paths_are_footprint_feasible_by_the_sweep_and_dense_sampling(seed):
    grid = random_map(seed, blocks=30)
    body = Body(ARROW)
    checker = FootprintChecker(grid, body)
    rng = np.random.default_rng(seed)
    free = np.argwhere(~grid.occupancy)
    while True:  # a start and a goal where the body fits, far apart
        (sy, sx), (gy, gx) = free[rng.integers(len(free), size=2)]
        if (
            math.dist((sx, sy), (gx, gy)) > 40
            and checker.pose_free(sx + 0.5, sy + 0.5, 0.0)
            and checker.pose_free(gx + 0.5, gy + 0.5, 0.0)
        ):
            break
    blocked, inside = blocked_union(grid)
    for planner in ("ompl-rrtconnect-se2", "ompl-rrtstar-se2"):
        ss, _ = solve(grid, body, (sx, sy), (gx, gy), planner, 1.0, seed)
        if not ss.getProblemDefinition().hasExactSolution():
            continue  # a time-out is no error: validity is what is tested
        poses = cells_to_metres(grid, pose_path(ss))
        assert sweep_poses(grid, body, poses).feasible
        dense = [p for a, b in itertools.pairwise(poses) for p in dense_motion_poses(a, b)]
        assert max(oracle_overlap(ARROW, p, blocked, inside) for p in dense) < 1e-9


def wall_with_gap(gap_cells: int, thickness_cells: int = 6) -> GridMap:
    occ = np.zeros((60, 80), dtype=bool)
    top = 30 - gap_cells // 2
    occ[:, 40 : 40 + thickness_cells] = True
    occ[top : top + gap_cells, 40 : 40 + thickness_cells] = False
    return GridMap(occ, resolution_m=RES)


def test_a_gap_narrower_than_the_body_is_never_passed():
    # 0.35 m: wider than the arrow's inscribed disc (0.30 m across) and narrower than the arrow
    # at any heading (0.37 m); the rectangle's 0.537 m width and a 0.50 m gap
    for footprint, gap in ((ARROW, 7), (BELLABOT, 10)):
        grid = wall_with_gap(gap)
        for planner in ("ompl-rrtconnect-se2", "ompl-rrtstar-se2"):
            ss, _ = solve(grid, Body(footprint), (10, 30), (70, 30), planner, 1.0)
            assert not ss.getProblemDefinition().hasExactSolution()


def test_a_doorway_passable_only_straight_through_is_passed():
    # 0.65 m wide and 0.30 m deep: wider than the body (0.537 m), narrower than its diagonal
    # (0.78 m), so it cannot turn inside and must drive through it along the wall's normal
    grid = wall_with_gap(13)
    body = Body(BELLABOT)
    solved = 0
    for planner, time_s in (("ompl-rrtconnect-se2", 5.0), ("ompl-rrtstar-se2", 10.0)):
        ss, _ = solve(grid, body, (10, 30), (70, 30), planner, time_s, seed=2)
        if not ss.getProblemDefinition().hasExactSolution():
            # RRT* spends its time improving, so whether it found the door in the limit depends
            # on the machine's speed: only RRT-Connect's (seeded, first-solution) success is
            # required; every path returned must be feasible
            assert planner != "ompl-rrtconnect-se2"
            continue
        solved += 1
        poses = cells_to_metres(grid, pose_path(ss))
        assert sweep_poses(grid, body, poses).feasible
        # the piece that crosses the wall's middle runs along its normal
        mid = 43 * RES
        (crossing,) = [
            (a, b) for a, b in itertools.pairwise(poses) if (a[0] - mid) * (b[0] - mid) < 0
        ]
        step = crossing[1][:2] - crossing[0][:2]
        assert abs(step[1]) / np.hypot(*step) < 0.25
    assert solved >= 1


def test_a_car_never_turns_in_place_and_its_curves_are_clear():
    grid = wall_with_gap(24)
    body = Body(Footprint.rectangle(0.4, 0.3), drive="car-like")
    ss, checker = solve(
        grid, body, (10, 30), (70, 30), "ompl-rrtconnect-se2", 3.0, turning_radius_m=0.6
    )
    assert ss.getStateSpace().getName().startswith("ReedsShepp")
    assert ss.getProblemDefinition().hasExactSolution()
    poses = pose_path(ss)
    swept = sweep_curves(checker, poses)
    assert swept.feasible and swept.turns_in_place == 0
    blocked, inside = blocked_union(grid)
    samples = np.concatenate([checker.curve_poses(*a, *b) for a, b in itertools.pairwise(poses)])
    assert (
        max(
            oracle_overlap(body.footprint, p, blocked, inside)
            for p in cells_to_metres(grid, samples)
        )
        < 1e-9
    )
    # the curve's samples are no farther apart than the stated step 2 b / (1 + ρ / R)
    bound = DEFAULT_TOLERANCE_M
    step = 2 * bound / (1 + body.footprint.circumscribed_radius_m / 0.6)
    gaps = np.hypot(*np.diff(cells_to_metres(grid, samples)[:, :2], axis=0).T)
    assert gaps.max() <= step + 1e-9


def test_the_turn_in_the_objective_is_the_motion_s():
    rng = np.random.default_rng(8)
    grid = GridMap(np.zeros((40, 60), bool), resolution_m=RES)
    ss, _ = make_body_setup(grid, Body(ARROW), (5, 5), (50, 30), turn_weight_m=0.2)
    objective = ss.getOptimizationObjective()
    si = ss.getSpaceInformation()
    a, b = si.allocState(), si.allocState()
    for _ in range(200):
        p, q = rng.random((2, 3)) * [60, 40, 6.3] - [0, 0, 3.15]
        if rng.random() < 0.2:
            q[:2] = p[:2]  # a turn on the spot alone
        turn = np.abs(pose_motion(cells_to_metres(grid, [p, q])).turn).sum()
        assert motion_turn_rad(*p, *q) == pytest.approx(turn, abs=1e-9)
        a.setXY(*p[:2]), a.setYaw(p[2])
        b.setXY(*q[:2]), b.setYaw(q[2])
        cost = objective.motionCost(a, b).value()
        assert cost == pytest.approx(math.dist(p[:2], q[:2]) + 0.2 / RES * turn)
    # without a turn weight: OMPL's own path length, the centres' distance
    ss, _ = make_body_setup(grid, Body(ARROW), (5, 5), (50, 30))
    assert ss.getOptimizationObjective().motionCost(a, b).value() == pytest.approx(
        math.dist(p[:2], q[:2])
    )


def test_a_pose_path_s_trip_times_every_planned_turn():
    from study.robot.body import Limits
    from study.robot.trip import ramp_time, trip

    bot = Body(ARROW, limits=Limits(1.0, 0.5, 1.0, 1.0, 0.5))
    points = [(0.0, 0.0), (2.0, 0.0), (2.0, 3.0), (-1.0, 4.0)]
    steps = np.diff(points, axis=0)
    facing = np.arctan2(steps[:, 1], steps[:, 0])
    # headings along the path: the 2-D trip exactly
    aligned = np.column_stack([points, np.r_[facing[0], facing]])
    expected = trip(points, bot)
    got = pose_trip(aligned, bot)
    assert (got.time_s, got.stops, got.turning_time_s) == pytest.approx(
        (expected.time_s, expected.stops, expected.turning_time_s)
    )
    # a pose facing elsewhere: a turn to it and one back, each from rest to rest
    detour = aligned.copy()
    detour[1, 2] = math.pi / 2 + 1.0
    extra = pose_trip(detour, bot).turning_time_s - expected.turning_time_s
    assert extra == pytest.approx(
        ramp_time(1.0, 1.0, 1.0)
        + ramp_time(math.pi / 2 + 1.0, 1.0, 1.0)
        - ramp_time(math.pi / 2, 1.0, 1.0)
    )


def test_a_pose_path_facing_along_its_pieces_sweeps_as_the_2d_path():
    from study.robot.sweep import sweep

    grid = random_map(9)
    rng = np.random.default_rng(10)
    body = Body(ARROW)
    feasible = []
    for _ in range(40):
        points = np.cumsum(rng.normal(0, 0.3, (5, 2)), axis=0) + np.array([2.0, 1.5])
        steps = np.diff(points, axis=0)
        facing = np.arctan2(steps[:, 1], steps[:, 0])
        poses = np.column_stack([points, np.r_[facing[0], facing]])
        flat, posed = sweep(grid, body, points), sweep_poses(grid, body, poses)
        assert posed.feasible == flat.feasible
        assert posed.min_clearance_m == pytest.approx(flat.min_clearance_m, abs=1e-12)
        assert posed.worst_overlap_m2 == pytest.approx(flat.worst_overlap_m2, abs=1e-12)
        assert posed.turn_in_place_rad == pytest.approx(flat.turn_in_place_rad)
        feasible.append(flat.feasible)
    assert 5 < sum(feasible) < 35


def test_touching_is_clear_a_corridor_of_exactly_the_body_s_width():
    occ = np.ones((20, 40), dtype=bool)
    occ[7:13, :] = False  # 6 cells: 0.30 m
    grid = GridMap(occ, resolution_m=RES)
    checker = FootprintChecker(grid, Body(Footprint.rectangle(0.4, 0.3)))
    assert checker.pose_free(10.0, 10.0, 0.0) and checker.pose_free(10.0, 10.0, math.pi)
    assert checker.motion_free(10.0, 10.0, 0.0, 30.0, 10.0, 0.0)
    assert not checker.pose_free(10.0, 10.0, 0.01)
    assert not checker.motion_free(10.0, 10.0, 0.0, 30.0, 10.2, 0.0)  # sideways: not straight
