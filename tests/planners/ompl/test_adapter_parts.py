"""The grid planner inside OMPL: its results and OMPL path are those of ``planners.solve``
(cells' centres or the smoothed curve, joined to a start off its cell's centre), a time limit
stops its search at the next slice, and a failure is OMPL's CRASH status."""

from __future__ import annotations

import numpy as np
import pytest
from ompl import base as ob

import maps
from planners import solve
from planners.ompl import GridPlanner, make_ompl_planner, make_setup

CONFIGS = {
    "astar": ("astar", {}),
    "jps": ("jps", {}),
    "hybrid-shortcut-arcs": ("improved-hybrid-astar", {"smoother": "shortcut-arcs"}),
    "improved-hybrid-astar": ("improved-hybrid-astar", {"smoother": "paper"}),
}


def states(path) -> list[tuple[float, float]]:
    return [(s[0], s[1]) for s in path.getStates()]


@pytest.mark.parametrize("config", list(CONFIGS))
def test_a_solved_query_is_planners_solve(config):
    planner, params = CONFIGS[config]
    grid = maps.load("paper-20x20")
    (q,) = maps.entry("paper-20x20").queries()
    ss = make_setup(grid, q.start, q.goal)
    pl = make_ompl_planner(planner, ss.getSpaceInformation(), grid, **params)
    ss.setPlanner(pl)
    assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    core = solve(planner, grid, q.start, q.goal, **params)
    assert pl.last_result == core
    centres = [(x + 0.5, y + 0.5) for x, y in core.path]
    expected = centres if core.smoothed is None else [tuple(p) for p in core.smoothed.tolist()]
    assert states(ss.getSolutionPath()) == expected  # start and goal are the cells' centres


def test_a_start_off_the_cell_centre_is_joined_to_it():
    grid = np.zeros((6, 6), dtype=bool)
    ss = make_setup(grid, (0, 0), (5, 5))
    si = ss.getSpaceInformation()
    start, goal = si.allocState(), si.allocState()
    start[0], start[1] = 0.25, 0.75
    goal[0], goal[1] = 5.5, 5.5
    ss.setStartAndGoalStates(start, goal)
    pl = make_ompl_planner("astar", si, grid)
    ss.setPlanner(pl)
    assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    core = solve("astar", grid, (0, 0), (5, 5))
    centres = [(x + 0.5, y + 0.5) for x, y in core.path]
    assert states(ss.getSolutionPath()) == [(0.25, 0.75), *centres]


@pytest.mark.parametrize("config", ["astar", "improved-hybrid-astar"])
def test_ends_off_their_centres_in_one_coordinate_are_joined_to_the_points(config):
    # The start off its centre in y only, the goal in x only: each is its own state, the
    # planner's points (cells' centres or the smoothed curve) between them, exactly.
    planner, params = CONFIGS[config]
    grid = maps.load("paper-20x20")
    (q,) = maps.entry("paper-20x20").queries()
    ss = make_setup(grid, q.start, q.goal)
    si = ss.getSpaceInformation()
    start, goal = si.allocState(), si.allocState()
    start[0], start[1] = q.start[0] + 0.5, q.start[1] + 0.75
    goal[0], goal[1] = q.goal[0] + 0.125, q.goal[1] + 0.5
    ss.setStartAndGoalStates(start, goal)
    pl = make_ompl_planner(planner, si, grid, **params)
    ss.setPlanner(pl)
    assert ss.solve(5.0) == ob.PlannerStatus.EXACT_SOLUTION
    core = solve(planner, grid, q.start, q.goal, **params)
    centres = [(x + 0.5, y + 0.5) for x, y in core.path]
    points = centres if core.smoothed is None else [tuple(p) for p in core.smoothed.tolist()]
    expected = [(start[0], start[1]), *points, (goal[0], goal[1])]
    assert states(ss.getSolutionPath()) == expected


def test_a_search_past_its_limit_still_stops_at_its_next_slice():
    occ = np.zeros((1500, 1500), dtype=bool)
    occ[100:, 750] = True  # a long wall: Dijkstra floods most of the map
    ss = make_setup(occ, (10, 1400), (1490, 1400))
    pl = GridPlanner(ss.getSpaceInformation(), occ, "dijkstra", slice_expansions=1000)
    ss.setPlanner(pl)
    solve("dijkstra", np.zeros((3, 3), bool), (0, 0), (2, 2))  # compiled outside the limit
    assert ss.solve(0.02) == ob.PlannerStatus.TIMEOUT
    result = pl.last_result
    assert result.status == "budget-exhausted"
    assert result.expansions > 0 and result.expansions % 1000 == 0  # stopped between slices
    assert not ss.haveSolutionPath()


def test_a_crash_is_a_crash_status():
    ss = make_setup(np.zeros((4, 4), dtype=bool), (0, 0), (3, 3))
    tiny = np.zeros((1, 1), dtype=bool)  # the goal state lies off this map: QueryError inside
    pl = GridPlanner(ss.getSpaceInformation(), tiny, "astar")
    ss.setPlanner(pl)
    assert ss.solve(1.0) == ob.PlannerStatus.CRASH
    assert pl.error.startswith("QueryError: goal (3, 3) is outside")
    pl.clear()
    assert pl.error is None
