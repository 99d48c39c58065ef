"""OMPL's path simplifier as an option of every grid planner: the run's path is the simplified
one, exactly checked, timed, and never called optimal."""

from __future__ import annotations

import numpy as np
import pytest

import maps
from planners import PLANNERS, PlannerConfigError, solve
from planners.geometry.traversal import colliding_segments
from planners.ompl import make_ompl_planner, make_setup
from planners.registry import OMPL_SIMPLIFIERS


def _random_map(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    occ = rng.random((24, 24)) < 0.25
    occ[0, 0] = occ[-1, -1] = False
    return occ


def _run(grid, start, goal, planner, simplifier):
    ss = make_setup(grid, start, goal)
    gp = make_ompl_planner(planner, ss.getSpaceInformation(), grid, ompl_simplifier=simplifier)
    ss.setPlanner(gp)
    solved = bool(ss.solve(5.0))
    points = np.array([(s[0], s[1]) for s in ss.getSolutionPath().getStates()]) if solved else None
    return gp, solved, points


@pytest.mark.parametrize("planner", sorted(PLANNERS))
def test_every_grid_planner_takes_each_simplifier(planner):
    grid = maps.load("paper-50x50")
    query = maps.entry("paper-50x50").queries(grid)[0]
    spec = PLANNERS[planner]
    base, solved, _ = _run(grid, query.start, query.goal, planner, "none")
    assert solved and base.simplify_time_s == 0.0
    for simplifier in OMPL_SIMPLIFIERS:
        gp, solved, points = _run(grid, query.start, query.goal, planner, simplifier)
        assert solved and gp.error is None, gp.error
        # Exactly free under the movement model, from the start's centre to the goal's.
        assert not colliding_segments(grid.occupancy, points, False).any()
        np.testing.assert_allclose(points[0], np.add(query.start, 0.5))
        np.testing.assert_allclose(points[-1], np.add(query.goal, 0.5))
        assert gp.simplify_time_s > 0.0
        assert not spec.is_optimal(spec.resolve({"ompl_simplifier": simplifier}))
        with pytest.raises(PlannerConfigError, match="ompl_simplifier needs OMPL"):
            solve(planner, grid, query.start, query.goal, ompl_simplifier=simplifier)


@pytest.mark.parametrize("seed", range(6))
def test_shortcut_bspline_paths_are_valid_or_reported_invalid_on_random_maps(seed):
    occ = _random_map(seed)
    gp, solved, points = _run(occ, (0, 0), (23, 23), "astar", "shortcut-bspline")
    if not solved:
        assert gp.last_result is not None and not gp.last_result.solved
        return
    invalid = colliding_segments(occ, points, False).any()
    # The adapter names a bad segment exactly when the path meets a blocked cell.
    assert invalid == (gp.error is not None)
    # Shortcutting never lengthens the cell path.
    cells = np.add(gp.last_result.path, 0.5)
    length = np.hypot(*np.diff(points, axis=0).T).sum()
    assert length <= np.hypot(*np.diff(cells, axis=0).T).sum() + 1e-9


def test_an_unknown_simplifier_is_refused_in_one_line():
    occ = np.zeros((4, 4), dtype=bool)
    ss = make_setup(occ, (0, 0), (3, 3))
    with pytest.raises(PlannerConfigError, match="ompl_simplifier") as info:
        make_ompl_planner("jps", ss.getSpaceInformation(), occ, ompl_simplifier="bspline")
    assert "\n" not in str(info.value) and "shortcut-bspline" in str(info.value)
