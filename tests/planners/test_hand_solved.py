"""Oracle 1: tiny grids solved by hand, with exact costs and, where unique, exact paths."""

from __future__ import annotations

import math

import numpy as np
import pytest

import planners
from planners import MOVEMENTS, PLANNERS, validate_path
from tests.planners.reference import CELL_PATH_PLANNERS, CONFIGS, IDS

R2 = math.sqrt(2.0)


def grid(rows: list[str]) -> np.ndarray:
    """``#`` blocked, ``.`` free; row 0 at the top."""
    return np.array([[ch == "#" for ch in row] for row in rows], dtype=bool)


def solve_checked(name, occ, start, goal, **params):
    result = planners.solve(name, occ, start, goal, **params)
    if result.solved:
        validate_path(
            occ,
            result.path,
            movement=result.params["movement"],
            start=start,
            goal=goal,
            cost=result.cost,
        )
    return result


# (rows, start, goal, {movement: exact optimal cost or None for no path})
CASES = {
    "1x1": (["."], (0, 0), (0, 0), {"4": 0.0, "8": 0.0, "8-corner-cutting": 0.0}),
    "start-is-goal": ([".#.", "...", ".#."], (2, 2), (2, 2), {m: 0.0 for m in MOVEMENTS}),
    "neighbour": (["..", ".."], (0, 0), (1, 0), {m: 1.0 for m in MOVEMENTS}),
    "open-diagonal": (
        ["...", "...", "..."],
        (0, 0),
        (2, 2),
        {"4": 4.0, "8": 2 * R2, "8-corner-cutting": 2 * R2},
    ),
    # The only diagonal passes between two blocked cells: illegal unless corners may be cut.
    "diagonal-squeeze": (
        [".#", "#."],
        (0, 0),
        (1, 1),
        {"4": None, "8": None, "8-corner-cutting": R2},
    ),
    # One blocked side is enough to forbid the diagonal under "8".
    "half-squeeze": (["..", "#."], (0, 0), (1, 1), {"4": 2.0, "8": 2.0, "8-corner-cutting": R2}),
    "walled-off": (["..#..", "..#..", "..#.."], (0, 1), (4, 1), {m: None for m in MOVEMENTS}),
    "goal-enclosed": (
        [".....", ".###.", ".#.#.", ".###.", "....."],
        (0, 0),
        (2, 2),
        {m: None for m in MOVEMENTS},
    ),
    # A wall with its only gap at (2, 2). Corner cutting: two diagonals in, two out. "8": the
    # diagonal into the gap passes the wall, so one step of each pair becomes straight.
    "wall-with-gap": (
        ["..#..", "..#..", "....."],
        (0, 0),
        (4, 0),
        {"4": 8.0, "8": 4 + 2 * R2, "8-corner-cutting": 4 * R2},
    ),
    # A corridor one cell wide that bends twice; only corner cutting may take the bends
    # diagonally: right, then two diagonals.
    "s-corridor": (
        ["...#", "##.#", "#...", "####"],
        (0, 0),
        (3, 2),
        {"4": 5.0, "8": 5.0, "8-corner-cutting": 1 + 2 * R2},
    ),
}


@pytest.mark.parametrize(("name", "params"), CONFIGS, ids=IDS)
@pytest.mark.parametrize("case", list(CASES))
def test_exact_costs(case, name, params):
    rows, start, goal, expected = CASES[case]
    occ = grid(rows)
    for movement, cost in expected.items():
        result = solve_checked(name, occ, start, goal, movement=movement, **params)
        if cost is None:
            assert not result.solved
            assert result.status == "no-path"
            assert result.path == () and math.isinf(result.cost)
        elif PLANNERS[name].is_optimal(result.params):
            assert result.solved
            assert result.cost == pytest.approx(cost, abs=1e-12), movement
        else:
            assert result.solved
            assert result.cost >= cost - 1e-12


@pytest.mark.parametrize("name", CELL_PATH_PLANNERS)
def test_unique_paths(name):
    # Under "8" every diagonal here passes a blocked cell, so the only path walks around the
    # obstacle cell by cell. Cutting corners, three diagonals replace six steps (the last two
    # moves can then be taken in either order, so only the cost is unique).
    occ = grid(["....", ".##.", ".#..", ".#.#"])
    strict = solve_checked(name, occ, (0, 3), (2, 3))
    around = ((0, 3), (0, 2), (0, 1), (0, 0), (1, 0), (2, 0), (3, 0), (3, 1), (3, 2), (2, 2))
    assert strict.path == (*around, (2, 3))
    assert strict.cost == 10.0
    cut = solve_checked(name, occ, (0, 3), (2, 3), movement="8-corner-cutting")
    if cut.optimal:
        assert cut.path[:6] == ((0, 3), (0, 2), (0, 1), (1, 0), (2, 0), (3, 1))
        assert cut.cost == pytest.approx(4 + 3 * R2, abs=1e-12)


@pytest.mark.parametrize("name", CELL_PATH_PLANNERS)
def test_straight_line_path_and_waypoints(name):
    occ = np.zeros((1, 6), dtype=bool)
    result = solve_checked(name, occ, (0, 0), (5, 0))
    assert result.path == tuple((x, 0) for x in range(6))
    assert result.waypoints[0] == (0, 0) and result.waypoints[-1] == (5, 0)
    assert result.cost == 5.0 and result.length_cells == 5.0


def test_turning_points_are_the_waypoints_of_the_astar_family():
    occ = grid(["...", "##.", "..."])
    result = solve_checked("astar", occ, (0, 0), (0, 2))
    assert result.path == ((0, 0), (1, 0), (2, 0), (2, 1), (2, 2), (1, 2), (0, 2))
    assert result.waypoints == ((0, 0), (2, 0), (2, 2), (0, 2))
    cut = solve_checked("astar", occ, (0, 0), (0, 2), movement="8-corner-cutting")
    assert cut.path == ((0, 0), (1, 0), (2, 1), (1, 2), (0, 2))
    assert cut.waypoints == cut.path
    straight = solve_checked("astar", np.zeros((1, 4), dtype=bool), (0, 0), (3, 0))
    assert straight.waypoints == ((0, 0), (3, 0))


def test_jps_waypoints_are_jump_points_on_the_path():
    occ = grid(["......", "..#...", "......"])
    result = solve_checked("jps", occ, (0, 1), (5, 1))
    assert set(result.waypoints) <= set(result.path)
    assert result.waypoints[0] == (0, 1) and result.waypoints[-1] == (5, 1)
    # Consecutive jump points are joined by one straight or diagonal segment.
    for (ax, ay), (bx, by) in zip(result.waypoints, result.waypoints[1:], strict=False):
        assert ax == bx or ay == by or abs(ax - bx) == abs(ay - by)
