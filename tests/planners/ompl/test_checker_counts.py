"""The OMPL checkers' counts: exact per call, per setup, resettable, and the Benchmark's share."""

from __future__ import annotations

import math

import numpy as np
import pytest
from ompl import base as ob
from ompl import tools as ot

from planners.ompl import (
    CheckerCounts,
    checker_counts,
    make_ompl_planner,
    make_setup,
    reset_checker_counts,
)
from planners.ompl.setup import run_check_counts
from tests.planners.test_traversal import cells_met

# 6 x 4, a wall at x = 3 with a gap at y = 3 (rows are y, columns x; True = blocked)
WALL = np.zeros((4, 6), dtype=bool)
WALL[0:3, 3] = True


def examined_by_oracle(occ, p0, p1, corner_cutting):
    """The cells a check examines, from the exact-arithmetic oracle of the traversal tests:
    the cells the segment meets under the corner rule and its endpoints' cells, in the order
    of columns along x and rows along y from ``p0``, up to and including the first blocked one.

    Returns ``(free, count)``.
    """
    h, w = occ.shape
    positive, touched = cells_met(p0, p1)
    endpoints = {(math.floor(p[0]), math.floor(p[1])) for p in (p0, p1)}
    met = (positive if corner_cutting else touched) | endpoints
    sx = 1 if p1[0] >= p0[0] else -1
    sy = 1 if p1[1] >= p0[1] else -1
    for n, (x, y) in enumerate(sorted(met, key=lambda c: (sx * c[0], sy * c[1])), start=1):
        if not (0 <= x < w and 0 <= y < h) or occ[y, x]:
            return False, n
    return True, len(met)


def states_of(si, *points):
    out = []
    for x, y in points:
        s = si.allocState()
        s[0], s[1] = x, y
        out.append(s)
    return out


def test_a_hand_made_sequence_of_calls_is_counted_exactly():
    ss = make_setup(WALL, (0, 0), (5, 0))
    si = ss.getSpaceInformation()
    assert checker_counts(ss) == CheckerCounts()
    a, b, c, d = states_of(si, (0.5, 0.5), (2.5, 0.5), (5.5, 0.5), (3.5, 0.5))
    assert [si.isValid(s) for s in (a, b, c, d)] == [True, True, True, False]
    assert si.checkMotion(a, b)  # along row 0: cells 0, 1, 2
    assert not si.checkMotion(a, c)  # into the wall: cells 0, 1, 2 free, then 3 blocked
    assert not si.checkMotion(c, a)  # the other way: cells 5, 4, then 3 blocked
    assert si.checkMotion(b, b)  # zero length: its own cell
    counts = checker_counts(ss)
    assert counts.state_checks == 4
    assert counts.motion_checks == 4 and counts.valid_motions == 2
    # from row 0's centre line, each cell's closed square also touches nothing above (y < 1)
    assert counts.cells_examined == 3 + 4 + 3 + 1
    assert counts.valid_motion_fraction == 2 / 4
    assert counts.state_time_s > 0 and counts.motion_time_s > 0
    assert counts.time_s == counts.state_time_s + counts.motion_time_s


def test_reset_and_counts_are_per_setup():
    one, two = make_setup(WALL, (0, 0), (5, 0)), make_setup(WALL, (0, 0), (5, 0))
    si = one.getSpaceInformation()
    a, b = states_of(si, (0.5, 0.5), (0.5, 3.5))
    si.checkMotion(a, b)
    si.isValid(a)
    assert checker_counts(one).motion_checks == 1 and checker_counts(one).state_checks == 1
    assert checker_counts(two) == CheckerCounts()
    reset_checker_counts(one)
    assert checker_counts(one) == CheckerCounts()
    assert math.isnan(checker_counts(one).valid_motion_fraction)


def test_a_setup_with_other_checkers_is_refused():
    ss = make_setup(WALL, (0, 0), (5, 0))
    si = ss.getSpaceInformation()
    ss.setStateValidityChecker(ob.AllValidStateValidityChecker(si))
    with pytest.raises(TypeError, match=r"not those of planners\.ompl\.make_setup"):
        checker_counts(ss)


@pytest.mark.parametrize("corner_cutting", [False, True])
def test_cells_examined_equal_an_independent_count(corner_cutting):
    rng = np.random.default_rng(11)
    movement = "8-corner-cutting" if corner_cutting else "8"
    for _ in range(12):
        occ = rng.random((7, 9)) < 0.3
        occ[0, 0] = False
        ss = make_setup(occ, (0, 0), (0, 0), movement=movement)
        si = ss.getSpaceInformation()
        a, b = si.allocState(), si.allocState()
        for k in range(60):
            # quarter-cell lattice points run along edges and through vertices; uniform ones
            # are in general position; both reach a cell beyond the map
            if k % 2:
                p0, p1 = tuple(rng.integers(-2, 41, 2) / 4), tuple(rng.integers(-2, 41, 2) / 4)
            else:
                p0, p1 = tuple(rng.uniform(-0.5, 9.5, 2)), tuple(rng.uniform(-0.5, 9.5, 2))
            a[0], a[1], b[0], b[1] = *p0, *p1
            reset_checker_counts(ss)
            free = si.checkMotion(a, b)
            counts = checker_counts(ss)
            assert (free, counts.cells_examined) == examined_by_oracle(occ, p0, p1, corner_cutting)
            assert counts.valid_motions == int(free)


def test_the_fraction_is_valid_over_all_motions():
    ss = make_setup(WALL, (0, 0), (5, 0))
    si = ss.getSpaceInformation()
    rng = np.random.default_rng(3)
    a, b = si.allocState(), si.allocState()
    valid = 0
    for _ in range(500):
        a[0], a[1], b[0], b[1] = rng.uniform(0, 6), rng.uniform(0, 4), rng.uniform(0, 6), 3.5
        valid += si.checkMotion(a, b)
    counts = checker_counts(ss)
    assert counts.motion_checks == 500 and counts.valid_motions == valid
    assert counts.valid_motion_fraction == valid / 500
    assert 0 < valid < 500


def test_differences_of_counts():
    a = CheckerCounts(3, 5, 2, 17, 1.5, 2.5)
    b = CheckerCounts(1, 2, 1, 7, 0.5, 0.5)
    assert a - b == CheckerCounts(2, 3, 1, 10, 1.0, 2.0)


def test_the_benchmarks_own_checks_are_separated_from_the_planners():
    grid = np.zeros((12, 12), dtype=bool)
    grid[2:10, 6] = True
    ss = make_setup(grid, (1, 1), (10, 10))
    si = ss.getSpaceInformation()
    benchmark = ot.Benchmark(ss, "counts")
    seen = []

    def after_run(planner, run):
        path = ss.getSolutionPath()
        total, run = checker_counts(ss), run_check_counts(ss)
        seen.append((planner.getName(), path.getStateCount(), total, total - run))

    try:
        benchmark.addPlanner(make_ompl_planner("astar", si, grid))
        benchmark.addPlanner(make_ompl_planner("ompl-rrtconnect", si, grid))
        benchmark.setPreRunEvent(lambda planner: reset_checker_counts(ss))
        benchmark.setPostRunEvent(after_run)
        request = ot.Request(
            maxTime=1.0,
            maxMem=512.0,
            runCount=2,
            displayProgress=False,
            saveConsoleOutput=False,  # else a .console file in the working directory
            simplify=False,
        )
        benchmark.benchmark(request)
    finally:
        benchmark.setPreRunEvent(lambda planner: None)
        benchmark.setPostRunEvent(lambda planner, run: None)
    assert [name for name, *_ in seen] == ["astar", "astar", "RRTConnect", "RRTConnect"]
    for name, states, total, benchmarks in seen:
        # two passes of PathGeometric.check() over a free path: its first state, every motion
        assert benchmarks.state_checks == 2 and benchmarks.motion_checks == 2 * (states - 1)
        assert benchmarks.valid_motions == benchmarks.motion_checks
        planner = total - benchmarks  # the run's own: run_check_counts
        if name == "astar":
            # the grid search checks nothing through OMPL; OMPL itself checks the start and
            # the goal state when the planner reads them (PlannerInputStates)
            assert (planner.state_checks, planner.motion_checks, planner.cells_examined) == (
                2,
                0,
                0,
            )
        else:
            assert planner.motion_checks > 0 and planner.cells_examined > 0


def test_counting_leaves_verdicts_as_they_were():
    """``checkMotion`` (the compiled kernel called past numba's dispatcher) against
    ``segment_is_free`` (through it), on segments of every kind on random maps."""
    from planners.geometry.traversal import segment_is_free

    rng = np.random.default_rng(5)
    disagreements = 0
    checked = 0
    for movement, corner_cutting in (("8", False), ("8-corner-cutting", True)):
        for _ in range(20):
            h, w = rng.integers(2, 15, 2)
            occ = rng.random((h, w)) < rng.uniform(0.05, 0.5)
            occ[0, 0] = False
            ss = make_setup(occ, (0, 0), (0, 0), movement=movement)
            si = ss.getSpaceInformation()
            a, b = si.allocState(), si.allocState()
            for k in range(200):
                kind = k % 5
                if kind == 0:  # general position, partly off the map
                    p = rng.uniform(-1.0, max(h, w) + 1.0, 4)
                elif kind == 1:  # axis-aligned, often along cell edges
                    p = rng.integers(-2, 2 * max(h, w) + 2, 4) / 2
                    if k % 2:
                        p[3] = p[1]
                    else:
                        p[2] = p[0]
                elif kind == 2:  # diagonals from vertex to vertex, through corners
                    x0, y0 = rng.integers(-1, max(h, w) + 1, 2)
                    n = rng.integers(-4, 5)
                    p = np.array([x0, y0, x0 + n, y0 + n * rng.choice([-1, 1])], dtype=float)
                elif kind == 3:  # zero length
                    x, y = rng.uniform(-1.0, max(h, w) + 1.0, 2)
                    p = np.array([x, y, x, y])
                else:  # cell centres, as grid paths have them
                    p = rng.integers(-1, max(h, w) + 1, 4) + 0.5
                a[0], a[1], b[0], b[1] = p
                expected = segment_is_free(occ, *p, corner_cutting)
                disagreements += si.checkMotion(a, b) != expected
                checked += 1
    assert checked == 8000
    assert disagreements == 0
