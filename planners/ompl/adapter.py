"""Every registered grid planner as an OMPL planner (``ob.Planner``).

One class serves the whole registry: it maps OMPL's start and goal states to cells, runs the
compiled search in slices of ``slice_expansions`` expansions and polls OMPL's termination
condition between slices (OMPL does not pre-empt a Python planner), and returns the cell path
— or, with ``smooth``, the smoothed curve — as an ``og.PathGeometric``. With the parameter
``ompl_simplifier`` the returned path is that path simplified by OMPL's ``og.PathSimplifier``:
``"simplify-max"`` is ``simplifyMax`` (vertex reduction, shortcutting and, last,
``smoothBSpline``) — the simplification OMPL's Benchmark applies and the study's
``simplified …`` columns measure; ``"shortcut-bspline"`` is ``partialShortcutPath`` and then
``smoothBSpline``, OMPL's shortcutting and its B-spline smoothing alone (the 2.0.1 binding has
no ``shortcutPath``; ``partialShortcutPath`` is its shortcutting). The simplifier
checks motions with the problem's exact validator, but its result is checked again
with the exact grid check: an invalid one is returned as it is, with :attr:`GridPlanner.error`
naming the first bad segment, so that the run never counts as a valid path.

What the OMPL 2.0.1 binding requires, and why the code looks as it does:

* no ``getPlannerData`` method: C++ calling a Python override aborts the process;
* an exception must not leave ``solve``: inside a Benchmark it would abort every planner's
  runs, so it becomes a ``CRASH`` status and the message is kept in :attr:`GridPlanner.error`;
* ``solve`` returns an ``ob.PlannerStatus``, never a bool;
* start and goal come from ``getPlannerInputStates()``.

What a run costs besides the search and the smoothing (``benchmarks/adapter_cost.py`` takes
a run in OMPL's Benchmark apart): the OMPL path is built straight from the result's cells or
curve, one state per point, three binding calls each (two coordinates and ``append``: most of
this code's part of a run on a smoothed curve of hundreds of points).
Most of the rest is OMPL's: the Benchmark hands ``solve`` a termination condition whose
helper thread polls the time limit, sleeping about a millisecond at a time, and the
condition's last owner waits for that sleep to end as ``solve`` returns, inside the run's
clock — so a run that outlasts the thread's start ends at its next wake-up. It does so for
every OMPL planner in the same Benchmark, so it is left there: keeping the condition past
``solve`` would take that wait out of the grid planners' times only.
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Iterable
from typing import Any

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from maps.grid import GridMap
from planners.geometry.traversal import colliding_segments
from planners.grid.problem import occupancy_of
from planners.lookup import grid_planner_spec
from planners.query.search import Search
from planners.result import SearchResult

logger = logging.getLogger(__name__)

# About a millisecond of search between two looks at the time limit on a 512 x 512 map.
DEFAULT_SLICE_EXPANSIONS = 4096


class GridPlanner(ob.Planner):
    """A registered grid planner inside OMPL.

    Parameters
    ----------
    si : ob.SpaceInformation
        From :func:`planners.ompl.make_setup` (states in cell units).
    grid : GridMap or ndarray of bool
        The map the states refer to.
    planner : str
        A registry name (``planners.PLANNERS``).
    display_name : str, optional
        The name OMPL records (default: ``planner``); give each configuration its own.
    slice_expansions : int
        Expansions between two polls of the termination condition.
    **params
        The planner's parameters, checked now.

    Attributes
    ----------
    params : dict
        The search's parameters (every one but ``ompl_simplifier``), checked.
    simplifier : str
        ``ompl_simplifier``: ``"none"``, ``"simplify-max"`` or ``"shortcut-bspline"``.
    simplify_time_s : float
        The last run's time in OMPL's simplifier (0 without one).
    last_result : SearchResult or None
        The last run's result (also after a time-out: its status says "budget-exhausted").
    error : str or None
        The message of the exception that made the last run a ``CRASH``.
    """

    def __init__(
        self,
        si: ob.SpaceInformation,
        grid: GridMap | np.ndarray,
        planner: str,
        *,
        display_name: str | None = None,
        slice_expansions: int = DEFAULT_SLICE_EXPANSIONS,
        **params: Any,
    ) -> None:
        spec = grid_planner_spec(planner)
        resolved = spec.resolve(params)
        self.simplifier = resolved.pop("ompl_simplifier", "none")
        # The search's own parameters: planners.solve reruns the same search with them (the
        # simplifier needs OMPL, so planners.solve refuses it).
        self.params = resolved
        super().__init__(si, display_name or planner)
        self.planner = spec.name
        self._grid = grid
        self._slice = int(slice_expansions)
        self.last_result: SearchResult | None = None
        self.error: str | None = None
        self.simplify_time_s = 0.0

    def setup(self) -> None:
        super().setup()

    def clear(self) -> None:
        # The Benchmark calls this before every run; it must stay idempotent.
        super().clear()
        self.last_result = None
        self.error = None
        self.simplify_time_s = 0.0

    def solve(self, ptc) -> ob.PlannerStatus:
        try:
            return self._solve(ptc)
        except Exception as exc:  # any failure must become OMPL's CRASH status, never escape
            self.error = f"{type(exc).__name__}: {exc}"
            logger.error("%s crashed: %s", self.getName(), self.error)
            return ob.PlannerStatus(ob.PlannerStatus.CRASH)

    def _solve(self, ptc) -> ob.PlannerStatus:
        inputs = self.getPlannerInputStates()
        start_state, goal_state = inputs.nextStart(), inputs.nextGoal()
        if start_state is None:
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_START)
        if goal_state is None:
            return ob.PlannerStatus(ob.PlannerStatus.INVALID_GOAL)
        start = (math.floor(start_state[0]), math.floor(start_state[1]))
        goal = (math.floor(goal_state[0]), math.floor(goal_state[1]))
        search = Search(self.planner, self._grid, start, goal, **self.params)
        while not search.step(self._slice):
            if ptc():
                self.last_result = search.result()
                return ob.PlannerStatus(ob.PlannerStatus.TIMEOUT)
        result = self.last_result = search.result()
        if not result.solved:
            return ob.PlannerStatus(ob.PlannerStatus.INFEASIBLE)
        if result.smoothed is not None:
            # Its two columns as lists cost less than a list per row (about 10 % of the path).
            xs, ys = result.smoothed.T.tolist()
            points: Iterable[tuple[float, float]] = zip(xs, ys, strict=True)
            ends = (xs[0], ys[0]), (xs[-1], ys[-1])
        else:
            points = [(x + 0.5, y + 0.5) for x, y in result.path]  # the cells' centres
            ends = points[0], points[-1]
        path = self._path(start_state, points, ends, goal_state)
        if self.simplifier != "none":
            self._simplify(path)
        self.getProblemDefinition().addSolutionPath(path, False, 0.0, self.getName())
        return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)

    def _simplify(self, path: og.PathGeometric) -> None:
        """Simplify ``path`` in place with OMPL's simplifier (timed), then check it exactly."""
        simplifier = og.PathSimplifier(self.getSpaceInformation())
        t0 = time.perf_counter()
        if self.simplifier == "simplify-max":
            simplifier.simplifyMax(path)
        else:
            simplifier.partialShortcutPath(path)
            simplifier.smoothBSpline(path)
        self.simplify_time_s = time.perf_counter() - t0
        points = np.array([(s[0], s[1]) for s in path.getStates()], dtype=np.float64)
        occupancy = occupancy_of(self._grid)
        corner_cutting = self.params["movement"] == "8-corner-cutting"
        bad = np.flatnonzero(colliding_segments(occupancy, points, corner_cutting))
        if bad.size:
            self.error = (
                f"the {self.simplifier} simplified path is invalid: segment {int(bad[0])} "
                f"{points[bad[0]].tolist()} -> {points[bad[0] + 1].tolist()} meets a blocked cell"
            )
            logger.warning("%s: %s", self.getName(), self.error)

    def _path(
        self,
        start_state,
        points: Iterable[tuple[float, float]],
        ends: tuple[tuple[float, float], tuple[float, float]],
        goal_state,
    ) -> og.PathGeometric:
        """The OMPL path through ``points`` (``(x, y)`` pairs, the first and last of them
        ``ends``), from the exact start state to the exact goal state.

        The planner's points begin and end at the start and goal cells' centres; a start or goal
        state elsewhere in its cell is joined to the centre by a move inside that (free) cell.
        Each point costs three binding calls (two coordinates and ``append``): the binding has
        no call that takes many states' values at once (its ``PathGeometric(si, states)`` wants
        OMPL states, each one made or filled by calls of its own).
        """
        si = self.getSpaceInformation()
        path = og.PathGeometric(si)
        append = path.append  # bound once: a few hundred calls on a smoothed curve
        # path.append copies it; never freed by hand: allocState's shared pointer frees it, and a
        # second free corrupts the heap.
        state = si.allocState()
        (first_x, first_y), (last_x, last_y) = ends
        if start_state[0] != first_x or start_state[1] != first_y:
            append(start_state)
        for x, y in points:
            state[0] = x
            state[1] = y
            append(state)
        if goal_state[0] != last_x or goal_state[1] != last_y:
            append(goal_state)
        return path
