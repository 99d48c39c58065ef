"""A planner query by name: :func:`solve` runs it to the end, the resumable :class:`Search` in
slices of a bounded number of expansions."""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from maps.grid import GridMap
from planners.errors import PlannerConfigError
from planners.grid.problem import Cell, GridProblem, check_cell, make_problem, occupancy_of, pose
from planners.kernels.paths import cells_of
from planners.kernels.state import (
    EXPANSIONS,
    FOUND,
    GENERATED,
    NO_PATH,
    STATUS,
    UNLIMITED,
    release_now,
)
from planners.lookup import grid_planner_spec
from planners.query.prepared import Prepared, prepared
from planners.query.route import NOT_SMOOTHED, Route, Smoothing, build_result, counts, found_path
from planners.query.warm import ensure_compiled, ensure_smoother_compiled
from planners.result import SearchResult
from planners.smoothing.smoothers import smooth_path, tight_turns


class Search:
    """One planner query that can run in slices of a bounded number of expansions.

    Parameters
    ----------
    planner : str
        A name in :data:`planners.PLANNERS`.
    grid : GridMap or array_like of bool, shape (H, W)
        The map; ``True`` = blocked.
    start, goal : tuple of int
        Free cells ``(x, y)``.
    **params
        The planner's parameters (see ``PLANNERS[planner].params``).

    Examples
    --------
    >>> grid = np.zeros((20, 20), dtype=bool)
    >>> search = Search("astar", grid, (0, 0), (19, 19))
    >>> search.step(5)
    False
    >>> search.step(1000)
    True
    >>> round(search.result().cost, 6) == round(19 * 2**0.5, 6)
    True
    """

    def __init__(
        self, planner: str, grid: GridMap | np.ndarray, start: Cell, goal: Cell, **params: Any
    ) -> None:
        spec = grid_planner_spec(planner)
        self._begin(prepared(spec, grid, params), grid, start, goal)

    @classmethod
    def _of(cls, prep: Prepared, grid: GridMap | np.ndarray, start: Cell, goal: Cell) -> Search:
        """A search of a configuration already prepared (by :func:`solve`: not made twice)."""
        search = cls.__new__(cls)
        search._begin(prep, grid, start, goal)
        return search

    def _begin(self, prep: Prepared, grid: GridMap | np.ndarray, start: Cell, goal: Cell) -> None:
        """``__init__`` from the prepared configuration on."""
        self.spec = prep.config.spec
        self.params = dict(prep.config.params)
        self._new_engine = prep.config.new_engine
        self._optimal = prep.config.optimal
        if self.params.get("ompl_simplifier", "none") != "none":
            raise PlannerConfigError(
                "ompl_simplifier needs OMPL: plan through planners.ompl (as the study does)"
            )
        self.start = check_cell("start", start, prep.occupancy, prep.name)
        self.goal = check_cell("goal", goal, prep.occupancy, prep.name)
        self._grid = grid
        costs = prep.costs
        self._arrays = {
            "enter_cost": costs.enter_cost,
            "priority_bias": costs.priority_bias,
            "step_scale": costs.step_scale,
        }
        # With safety_rule="reject" the first attempt avoids the cells inside the safety
        # distance; the map itself is the fall-back (or the only attempt). Blocked cells (Nav2's
        # lethal and inscribed ones) are left out of every attempt.
        ends = (self.start, self.goal)
        self._attempts: list[GridMap | np.ndarray] = [
            grid if costs.blocked is None else _without(grid, costs.blocked, ends)
        ]
        if costs.rejected is not None:
            self._attempts.insert(0, _without(grid, costs.rejected, ends))
        if prep.template is None:
            problem = self._problem_of(self._attempts[0])
        else:
            problem = pose(prep.template, self.start, self.goal)
        ensure_compiled(self.spec.name)
        self._earlier_counts = [0, 0]  # expansions, generated
        self._earlier_expanded: list[np.ndarray] = []
        self.safety_fallback = False
        # The engine's map-sized arrays are allocated (once per map size, then pooled) before
        # the clock starts: time_s is the search alone.
        self._engine = self._engine_for(problem)
        self._time_s = 0.0
        self._status = int(self._engine.counters[STATUS])
        self._route: Route | None = None
        self._result: SearchResult | None = None

    def _problem_of(self, attempt: GridMap | np.ndarray) -> GridProblem:
        """The query on one attempt's grid, with the planner's per-cell arrays."""
        return make_problem(attempt, self.start, self.goal, self.params["movement"], **self._arrays)

    def _engine_for(self, problem: GridProblem) -> Any:
        """A fresh engine for one attempt: the configuration's bound engine, once the
        attempt's per-cell costs are checked (a fall-back attempt has a grid of its own)."""
        self.spec.check_costs(problem)
        return self._new_engine(problem)

    @property
    def done(self) -> bool:
        """Whether the search has found a path or proven that there is none."""
        return self._status in (FOUND, NO_PATH)

    def step(self, max_expansions: int) -> bool:
        """Run at most ``max_expansions`` more expansions; returns :attr:`done`."""
        if isinstance(max_expansions, bool) or not isinstance(max_expansions, (int, np.integer)):
            raise PlannerConfigError(
                f"max_expansions must be a whole number, got {max_expansions!r}"
            )
        if max_expansions < 1:
            raise PlannerConfigError(f"max_expansions must be at least 1, got {max_expansions}")
        if not self.done:
            budget = int(max_expansions)
            while budget > 0:
                before = int(self._engine.counters[EXPANSIONS])
                # Only the expansions are timed: a fall-back's set-up (its grid, arrays and
                # engine) and the listing of the failed attempt's cells are not search.
                t0 = time.perf_counter()
                self._status = int(self._engine.advance(budget))
                self._time_s += time.perf_counter() - t0
                budget -= int(self._engine.counters[EXPANSIONS]) - before
                if self._status != NO_PATH or len(self._attempts) == 1:
                    break
                self._fall_back()  # the rest of the budget goes to the second attempt
            self._result = None
        return self.done

    def search_time_s(self) -> float:
        """Seconds spent searching so far: the expansions and, once a path is found, its
        reconstruction from the search's tables; nothing else (no result, no smoothing).

        The study times searches through this, with nothing between two clocks but the next
        search's set-up (:mod:`study.run.search_timing`).
        """
        if self._status == FOUND:
            self._found_route()
        return self._time_s + (self._route.time_s if self._route is not None else 0.0)

    def _found_route(self) -> Route:
        """The found path's cells and jump points, reconstructed once (timed)."""
        if self._route is None:
            t0 = time.perf_counter()
            cells_idx, jumps, cost = self._engine.route()
            self._route = Route(cells_idx, jumps, cost, time.perf_counter() - t0)
        return self._route

    def _fall_back(self) -> None:
        """The safety-distance attempt found no path: search the map itself (same budget)."""
        counters = self._engine.counters
        self._earlier_counts[0] += int(counters[EXPANSIONS])
        self._earlier_counts[1] += int(counters[GENERATED])
        problem = self._engine.problem
        self._earlier_expanded.append(cells_of(self._engine.expanded(), problem.padded_width))
        self._attempts.pop(0)
        problem = self._problem_of(self._attempts[0])
        self._engine = self._engine_for(problem)
        self._status = int(self._engine.counters[STATUS])
        self.safety_fallback = True

    def result(self, *, return_expanded: bool = False) -> SearchResult:
        """The outcome so far: ``"budget-exhausted"`` while the search is not done.

        Parameters
        ----------
        return_expanded : bool
            Also list the expanded cells (for figures).
        """
        if self._result is None or (return_expanded and self._result.expanded is None):
            self._result = self._build(return_expanded)
        return self._result

    def _build(self, return_expanded: bool) -> SearchResult:
        engine = self._engine
        problem = engine.problem
        found = None
        if self._status == FOUND:
            found = found_path(self.spec, problem, self._found_route())
        time_s = self.search_time_s()
        expanded = None
        if return_expanded:
            here = cells_of(engine.expanded(), problem.padded_width)
            expanded = np.concatenate([*self._earlier_expanded, here])
            expanded.setflags(write=False)
        smoothing = NOT_SMOOTHED
        if self.params.get("smooth") and found is not None:
            smoothing = self._smoothed(found.cells)
        expansions, generated = counts(engine.counters)
        return build_result(
            self.spec,
            self.params,
            self._optimal,
            self.start,
            self.goal,
            self._status,
            found,
            expansions + self._earlier_counts[0],
            generated + self._earlier_counts[1],
            time_s,
            expanded=expanded,
            smoothing=smoothing,
            safety_fallback=self.safety_fallback,
        )

    def _smoothed(self, cells: np.ndarray) -> Smoothing:
        """The found path's smoothed curve and what the smoother reports (timed)."""
        smoothing_args = self._smoothing_args()
        ensure_smoother_compiled(smoothing_args)
        t1 = time.perf_counter()
        smoothing = smooth_path(
            self.params["smoother"], occupancy_of(self._grid), cells, **smoothing_args
        )
        smoothing_time_s = time.perf_counter() - t1
        smoothed = smoothing.points
        tight = tight_turns(smoothed, smoothing_args["min_turn_radius"])
        smoothed.setflags(write=False)
        return Smoothing(smoothed, smoothing.repairs, tight, smoothing_time_s)

    def _smoothing_args(self) -> dict[str, Any]:
        """The smoother's keyword arguments from the planner's parameters (radius in cells)."""
        resolution = self._grid.resolution_m if isinstance(self._grid, GridMap) else 1.0
        metres = self.params["min_turn_radius_m"]
        radius = metres / resolution if metres > 0 else self.params["min_turn_radius"]
        return {
            "corner_cutting": self.params["movement"] == "8-corner-cutting",
            "keep_clearance": self.params["keep_clearance"],
            "min_turn_radius": radius,
            "resolution_m": resolution,
        }


def solve(
    planner: str,
    grid: GridMap | np.ndarray,
    start: Cell,
    goal: Cell,
    *,
    max_expansions: int | None = None,
    return_expanded: bool = False,
    **params: Any,
) -> SearchResult:
    """Plan a path from ``start`` to ``goal`` with the planner called ``planner``.

    Parameters
    ----------
    planner : str
        A grid planner's name: a key of :data:`planners.PLANNERS` (OMPL's planners run through
        :mod:`planners.ompl`).
    grid : GridMap or array_like of bool, shape (H, W)
        The map; ``True`` = blocked, row 0 at the top, ``x`` = column.
    start, goal : tuple of int
        Free cells ``(x, y)``.
    max_expansions : int, optional
        Stop after this many expansions with status ``"budget-exhausted"``.
    return_expanded : bool
        Also return the expanded cells (``SearchResult.expanded``).
    **params
        The planner's parameters, e.g. ``movement="4"`` or ``stop="first-meeting"``.

    Returns
    -------
    SearchResult
        ``solved`` is false when the goal is unreachable (never an exception).

    Raises
    ------
    PlannerConfigError
        Unknown planner or parameter name, or a bad parameter value (the message lists the
        valid ones).
    QueryError
        ``start`` or ``goal`` outside the map or on a blocked cell.

    Examples
    --------
    >>> grid = np.array([[0, 0, 0],
    ...                  [1, 1, 0],
    ...                  [0, 0, 0]], dtype=bool)
    >>> r = solve("astar", grid, (0, 0), (0, 2))
    >>> r.path
    ((0, 0), (1, 0), (2, 0), (2, 1), (2, 2), (1, 2), (0, 2))
    >>> r.cost, r.waypoints
    (6.0, ((0, 0), (2, 0), (2, 2), (0, 2)))
    >>> r = solve("jps", grid, (0, 0), (0, 2), movement="8-corner-cutting")
    >>> round(r.cost, 4), r.waypoints
    (4.8284, ((0, 0), (1, 0), (2, 1), (1, 2), (0, 2)))
    """
    prep = prepared(grid_planner_spec(planner), grid, params)
    if prep.at_once and max_expansions is None and not return_expanded:
        return solve_at_once(prep, start, goal)
    search = Search._of(prep, grid, start, goal)
    search.step(UNLIMITED if max_expansions is None else max_expansions)
    return search.result(return_expanded=return_expanded)


def solve_at_once(prep: Prepared, start: Cell, goal: Cell) -> SearchResult:
    """:func:`solve` without a :class:`Search` where nothing can interrupt the search (no
    budget, no fall-back attempt, no smoothing): the same checks, search and result, with
    none of a resumable search's bookkeeping."""
    spec, params, optimal, new_engine = prep.config
    s = check_cell("start", start, prep.occupancy, prep.name)
    g = check_cell("goal", goal, prep.occupancy, prep.name)
    problem = pose(prep.template, s, g)
    ensure_compiled(spec.name)
    engine = new_engine(problem)  # the template's costs were checked when it was made
    t0 = time.perf_counter()
    status = int(engine.advance(UNLIMITED))
    route = engine.route() if status == FOUND else None
    time_s = time.perf_counter() - t0
    found = None if route is None else found_path(spec, problem, route)
    expansions, generated = counts(engine.counters)
    release_now(engine)
    return build_result(spec, params, optimal, s, g, status, found, expansions, generated, time_s)


def _without(grid: GridMap | np.ndarray, cells: np.ndarray, keep: tuple[Cell, ...]) -> np.ndarray:
    """The occupancy of ``grid`` with ``cells`` blocked as well, except the cells in ``keep``
    (which stay as the map has them: a blocked or off-map start is still refused)."""
    occ = occupancy_of(grid)
    out = occ | cells
    h, w = occ.shape
    for x, y in keep:
        if 0 <= x < w and 0 <= y < h:
            out[y, x] = occ[y, x]
    return out
