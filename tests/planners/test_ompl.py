"""The OMPL layer: grid planners as ob.Planner, OMPL's baselines, exact validity, time limits."""

from __future__ import annotations

import subprocess
import sys
import textwrap
import time

import numpy as np
import pytest
from ompl import base as ob
from ompl import geometric as og

import maps
from planners import PLANNERS, PlannerConfigError, solve
from planners.baselines import BASELINES
from planners.geometry.traversal import colliding_segments
from planners.lookup import planner_names, planner_spec, with_movement
from planners.ompl import GridPlanner, make_ompl_planner, make_setup

PAPER_MAPS = ["paper-10x10", "paper-20x20", "paper-50x50"]


def states(path) -> np.ndarray:
    return np.array([[s[0], s[1]] for s in path.getStates()])


def exactly_free(occupancy, points) -> bool:
    return not colliding_segments(occupancy, points, False).any()


@pytest.mark.parametrize("map_name", PAPER_MAPS)
@pytest.mark.parametrize("planner", list(PLANNERS))
def test_grid_planners_in_simple_setup(map_name, planner):
    grid = maps.load(map_name)
    (q,) = maps.entry(map_name).queries()
    ss = make_setup(grid, q.start, q.goal)
    pl = make_ompl_planner(planner, ss.getSpaceInformation(), grid)
    ss.setPlanner(pl)
    status = ss.solve(5.0)
    assert status == ob.PlannerStatus.EXACT_SOLUTION
    path = ss.getSolutionPath()
    points = states(path)
    assert points[0].tolist() == [q.start[0] + 0.5, q.start[1] + 0.5]
    assert points[-1].tolist() == [q.goal[0] + 0.5, q.goal[1] + 0.5]
    assert exactly_free(grid.occupancy, points) and path.check()
    core = solve(planner, grid, q.start, q.goal)
    assert pl.last_result == core  # same search, field for field (times aside)
    if core.smoothed is None:
        assert path.length() == pytest.approx(core.length_cells)


# The planners of the robot's body need its footprint: tests/study/robot/test_se2*.py run them.
PLANE_BASELINES = [n for n, b in BASELINES.items() if not b.needs_footprint]


@pytest.mark.parametrize("baseline", PLANE_BASELINES)
def test_baselines_return_only_exactly_free_paths(baseline):
    grid = maps.load("paper-20x20")
    (q,) = maps.entry("paper-20x20").queries()
    ss = make_setup(grid, q.start, q.goal)
    # a 3-cell range lets plain RRT through the 3-cell doors within the time limit
    params = {"range": 3.0} if "range" in [p.name for p in BASELINES[baseline].params] else {}
    ss.setPlanner(make_ompl_planner(baseline, ss.getSpaceInformation(), grid, **params))
    assert ss.solve(1.0) == ob.PlannerStatus.EXACT_SOLUTION
    assert exactly_free(grid.occupancy, states(ss.getSolutionPath()))
    ss.simplifySolution()
    assert exactly_free(grid.occupancy, states(ss.getSolutionPath()))


def test_time_limit_returns_timeout_promptly():
    occ = np.zeros((1500, 1500), dtype=bool)
    occ[100:, 750] = True  # a long wall: A* must flood most of the map
    ss = make_setup(occ, (10, 1400), (1490, 1400))
    pl = GridPlanner(ss.getSpaceInformation(), occ, "dijkstra")
    ss.setPlanner(pl)
    solve("dijkstra", np.zeros((3, 3), bool), (0, 0), (2, 2))  # compile outside the clock
    t0 = time.perf_counter()
    status = ss.solve(0.02)
    elapsed = time.perf_counter() - t0
    assert status == ob.PlannerStatus.TIMEOUT
    assert pl.last_result.status == "budget-exhausted"
    # OMPL polls the limit from a helper thread every 0.1 s at the latest
    assert elapsed < 0.5


def test_an_exception_in_solve_is_a_crash_status():
    grid = np.zeros((4, 4), dtype=bool)
    ss = make_setup(grid, (0, 0), (3, 3))
    tiny = np.zeros((1, 1), dtype=bool)  # the goal state lies off this map: QueryError inside
    pl = GridPlanner(ss.getSpaceInformation(), tiny, "astar")
    ss.setPlanner(pl)
    assert ss.solve(1.0) == ob.PlannerStatus.CRASH
    assert pl.error.startswith("QueryError: goal (3, 3) is outside")


def test_unknown_names_and_parameters():
    ss = make_setup(np.zeros((2, 2), bool), (0, 0), (1, 1))
    si = ss.getSpaceInformation()
    with pytest.raises(PlannerConfigError, match="valid planners: dijkstra, astar"):
        make_ompl_planner("rrt", si, None)
    with pytest.raises(PlannerConfigError, match="valid parameters: range"):
        make_ompl_planner("ompl-rrtstar", si, None, rnage=3)
    with pytest.raises(PlannerConfigError, match="no parameter 'rnage'"):
        make_ompl_planner("astar", si, np.zeros((2, 2), bool), rnage=3)
    assert planner_names()[: len(PLANNERS)] == list(PLANNERS)


def test_a_run_leaves_nothing_on_stderr():
    script = textwrap.dedent(
        """
        import maps
        from planners.ompl import make_ompl_planner, make_setup

        def main():
            grid = maps.load("paper-50x50")
            for name in ("improved-hybrid-astar", "ompl-rrtconnect", "ompl-prm"):
                ss = make_setup(grid, (2, 47), (45, 3))
                ss.setPlanner(make_ompl_planner(name, ss.getSpaceInformation(), grid))
                print(name, ss.solve(0.2))

        if __name__ == "__main__":
            main()
        """
    )
    proc = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=False, timeout=120
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    assert "improved-hybrid-astar Exact solution" in proc.stdout


def test_one_lookup_serves_both_kinds_of_planner():
    assert planner_names() == [*PLANNERS, *BASELINES]
    assert planner_spec("jps").grid and not planner_spec("ompl-rrtstar").grid
    assert planner_spec("ompl-rrtstar").anytime and not planner_spec("astar").anytime
    with pytest.raises(PlannerConfigError, match="unknown planner 'rrt'; valid planners: dijkstra"):
        planner_spec("rrt")
    assert with_movement("jps", {"movement": "4"}, "4") == {"movement": "4"}
    with pytest.raises(PlannerConfigError, match="movement '4' differs from the study's '8'"):
        with_movement("jps", {"movement": "4"}, "8")


def test_the_simplified_path_is_the_runs_path_and_checked():
    grid = maps.load("paper-50x50")
    q = maps.entry("paper-50x50").queries(grid)[0]
    lengths = {}
    for simplifier in ("none", "simplify-max"):
        ss = make_setup(grid, q.start, q.goal)
        planner = make_ompl_planner(
            "astar", ss.getSpaceInformation(), grid, ompl_simplifier=simplifier
        )
        ss.setPlanner(planner)
        assert bool(ss.solve(5.0)) and planner.error is None
        path = ss.getSolutionPath()
        points = np.array([(s[0], s[1]) for s in path.getStates()])
        assert not colliding_segments(grid.occupancy, points, False).any()
        lengths[simplifier] = path.length()
    assert lengths["simplify-max"] < lengths["none"] - 1.0
    spec = PLANNERS["astar"]
    assert not spec.is_optimal(spec.resolve({"ompl_simplifier": "simplify-max"}))
    with pytest.raises(PlannerConfigError, match="ompl_simplifier needs OMPL"):
        solve("astar", grid, q.start, q.goal, ompl_simplifier="simplify-max")


def test_an_invalid_simplified_path_is_never_reported_valid(monkeypatch):
    # A simplifier that joins start and goal straight through the wall: the adapter's exact
    # check names the segment, and the study's own check finds the path invalid.
    occ = np.zeros((7, 7), dtype=bool)
    occ[0:6, 3] = True

    class ThroughTheWall:
        def __init__(self, si):
            self.si = si

        def simplifyMax(self, path):
            last = path.getStateCount() - 1
            ends = [(path.getState(i)[0], path.getState(i)[1]) for i in (0, last)]
            path.clear()
            for x, y in ends:
                state = self.si.allocState()
                state[0], state[1] = x, y
                path.append(state)

    monkeypatch.setattr(og, "PathSimplifier", ThroughTheWall)
    ss = make_setup(occ, (0, 0), (6, 0))
    si = ss.getSpaceInformation()
    planner = make_ompl_planner("astar", si, occ, ompl_simplifier="simplify-max")
    ss.setPlanner(planner)
    ss.solve(5.0)
    assert planner.error is not None and "segment 0" in planner.error
    points = np.array([(s[0], s[1]) for s in ss.getSolutionPath().getStates()])
    assert colliding_segments(occ, points, False).any()
