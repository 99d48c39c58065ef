"""Running planners by name: :func:`solve`, the resumable :class:`Search`, and :func:`warm_up`."""

from __future__ import annotations

import contextlib
import logging
import threading
import time
from collections.abc import Iterable, Iterator
from dataclasses import MISSING
from dataclasses import fields as dataclass_fields
from typing import Any, NamedTuple

import numpy as np

from maps.grid import GridMap
from planners import registry
from planners._paths import cells_of, geometry, trace
from planners._prepared import Prepared, prepared
from planners._state import EXPANSIONS, FOUND, GENERATED, NO_PATH, STATUS, release_now
from planners.errors import PlannerConfigError
from planners.movement import MOVEMENTS
from planners.polyline import polyline_length
from planners.problem import Cell, GridProblem, check_cell, make_problem, occupancy_of, pose
from planners.result import BUDGET_EXHAUSTED, SOLVED, SearchResult
from planners.result import NO_PATH as NO_PATH_STATUS
from planners.smoothers import SMOOTHERS, smooth_path, tight_turns

logger = logging.getLogger(__name__)
# Says, once a compilation has taken longer than COMPILE_NOTICE_S, what is compiling and that
# it happens once: a loaded cache answers well within that. The command line prints it.
compile_notices = logging.getLogger("planners.compile")
COMPILE_NOTICE_S = 2.0
_notice_open = threading.Event()

# A budget no search reaches: the number of cells is far below it.
_UNLIMITED = 2**62

_warm: set[str] = set()

_STATUS_NAMES = {FOUND: SOLVED, NO_PATH: NO_PATH_STATUS}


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
        spec = registry.get(planner)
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
        _ensure_compiled(self.spec.name)
        self._earlier_counts = [0, 0]  # expansions, generated
        self._earlier_expanded: list[np.ndarray] = []
        self.safety_fallback = False
        # The engine's map-sized arrays are allocated (once per map size, then pooled) before
        # the clock starts: time_s is the search alone.
        self._engine = self._engine_for(problem)
        self._time_s = 0.0
        self._status = int(self._engine.counters[STATUS])
        self._route: _Route | None = None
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

    def _found_route(self) -> _Route:
        """The found path's cells and jump points, reconstructed once (timed)."""
        if self._route is None:
            t0 = time.perf_counter()
            cells_idx, jumps, cost = self._engine.route()
            self._route = _Route(cells_idx, jumps, cost, time.perf_counter() - t0)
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
            found = _found_path(self.spec, problem, self._found_route())
        time_s = self.search_time_s()
        expanded = None
        if return_expanded:
            here = cells_of(engine.expanded(), problem.padded_width)
            expanded = np.concatenate([*self._earlier_expanded, here])
            expanded.setflags(write=False)
        smoothing = _NOT_SMOOTHED
        if self.params.get("smooth") and found is not None:
            smoothing = self._smoothed(found.cells)
        expansions, generated = _counts(engine.counters)
        return _result(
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

    def _smoothed(self, cells: np.ndarray) -> _Smoothing:
        """The found path's smoothed curve and what the smoother reports (timed)."""
        smoothing_args = self._smoothing_args()
        _ensure_smoother_compiled(smoothing_args)
        t1 = time.perf_counter()
        smoothing = smooth_path(
            self.params["smoother"], occupancy_of(self._grid), cells, **smoothing_args
        )
        smoothing_time_s = time.perf_counter() - t1
        smoothed = smoothing.points
        tight = tight_turns(smoothed, smoothing_args["min_turn_radius"])
        smoothed.setflags(write=False)
        return _Smoothing(smoothed, smoothing.repairs, tight, smoothing_time_s)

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


class _Route(NamedTuple):
    """A found path as the engine reconstructs it, and the seconds that took."""

    cells: np.ndarray
    jumps: np.ndarray | None
    cost: float
    time_s: float


class _Smoothing(NamedTuple):
    """A smoothed path and the smoother's report (the result's ``smooth*`` fields)."""

    smoothed: np.ndarray | None
    repairs: int
    tight_turns: int
    time_s: float


_NOT_SMOOTHED = _Smoothing(None, 0, 0, 0.0)


class _Found(NamedTuple):
    """A found path: its cells and waypoints as ``(n, 2)`` arrays, cost and length."""

    cells: np.ndarray
    waypoints: np.ndarray
    cost: float
    length: float


def _found_path(spec: registry.PlannerSpec, problem: GridProblem, route: _Route) -> _Found:
    """A found route's cells without loops, its waypoints, cost and length."""
    cells_idx, jumps, cost = route[:3]
    wp = problem.padded_width
    if spec.any_angle:
        # The vertices of an any-angle polyline: every one is a turning point.
        simple, junctions = _without_loops(cells_idx)
        cells = cells_of(simple, wp)
        length = polyline_length(cells)
        corners = cells
    else:
        cells, corners, length, repeats = trace(cells_idx, wp)
        if not repeats and jumps is None:  # the usual case, in as few steps as it can be
            return _Found(cells, corners, cost, length)
        simple, junctions = cells_idx, cells_idx[:0]
        if repeats:
            simple, junctions = _without_loops(cells_idx)
            cells, corners, length, _ = trace(simple, wp)
    if junctions.size:
        # The loop the two halves made where they met is gone: so is its cost.
        extra = problem.enter_cost[simple[1:]].sum() if problem.enter_cost.size else 0.0
        cost = length + float(extra)
    if jumps is not None:
        corners = cells_of(_on_path(simple, jumps, junctions), wp)
    return _Found(cells, corners, cost, length)


def _counts(counters: np.ndarray) -> tuple[int, int]:
    """Expansions and generated nodes of an engine's counters, as Python ints (one read)."""
    values = counters.tolist()
    return values[EXPANSIONS], values[GENERATED]


# Every field of a SearchResult with the value of a search that found nothing and did not
# smooth: a result starts as a copy of it, and only what the search set is written over.
_RESULT_BLANK: dict[str, Any] = {
    f.name: None if f.default is MISSING else f.default for f in dataclass_fields(SearchResult)
}
_RESULT_BLANK.update(path=(), waypoints=(), cost=float("inf"), length_cells=float("inf"))


def _result(
    spec: registry.PlannerSpec,
    params: dict[str, Any],
    optimal: bool,
    start: Cell,
    goal: Cell,
    status: int,
    found: _Found | None,
    expansions: int,
    generated: int,
    time_s: float,
    *,
    expanded: np.ndarray | None = None,
    smoothing: _Smoothing = _NOT_SMOOTHED,
    safety_fallback: bool = False,
) -> SearchResult:
    """The :class:`SearchResult` of a search in ``status``, with ``found`` from
    :func:`_found_path` when it found a path.

    Built without the dataclass's ``__init__`` (one ``object.__setattr__`` per field cost more
    than a short query's search); the test suite checks that a result has every field."""
    record = object.__new__(SearchResult)
    values = record.__dict__
    values.update(_RESULT_BLANK)
    values["planner"] = spec.name
    values["params"] = dict(params)
    values["optimal"] = optimal
    values["start"] = start
    values["goal"] = goal
    values["status"] = _STATUS_NAMES.get(status, BUDGET_EXHAUSTED)
    if found is not None:
        values["path"] = _as_tuples(found.cells)
        values["waypoints"] = _as_tuples(found.waypoints)
        values["cost"] = found.cost
        values["length_cells"] = found.length
    values["expansions"] = expansions
    values["generated"] = generated
    values["time_s"] = time_s
    if expanded is not None:
        values["expanded"] = expanded
    if smoothing is not _NOT_SMOOTHED:
        values["smoothed"] = smoothing.smoothed
        values["smoothing_repairs"] = smoothing.repairs
        values["smoothing_tight_turns"] = smoothing.tight_turns
        values["smoothing_time_s"] = smoothing.time_s
    if safety_fallback:
        values["safety_fallback"] = True
    return record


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
        A name in :data:`planners.PLANNERS`: ``"dijkstra"``, ``"astar"``,
        ``"bidirectional-astar"``, ``"jps"`` or ``"bidirectional-jps"``.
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
    prep = prepared(registry.get(planner), grid, params)
    if prep.at_once and max_expansions is None and not return_expanded:
        return _solve_at_once(prep, start, goal)
    search = Search._of(prep, grid, start, goal)
    search.step(_UNLIMITED if max_expansions is None else max_expansions)
    return search.result(return_expanded=return_expanded)


def _solve_at_once(prep: Prepared, start: Cell, goal: Cell) -> SearchResult:
    """:func:`solve` without a :class:`Search` where nothing can interrupt the search (no
    budget, no fall-back attempt, no smoothing): the same checks, search and result, with
    none of a resumable search's bookkeeping."""
    spec, params, optimal, new_engine = prep.config
    s = check_cell("start", start, prep.occupancy, prep.name)
    g = check_cell("goal", goal, prep.occupancy, prep.name)
    problem = pose(prep.template, s, g)
    _ensure_compiled(spec.name)
    engine = new_engine(problem)  # the template's costs were checked when it was made
    t0 = time.perf_counter()
    status = int(engine.advance(_UNLIMITED))
    route = engine.route() if status == FOUND else None
    time_s = time.perf_counter() - t0
    found = None if route is None else _found_path(spec, problem, route)
    expansions, generated = _counts(engine.counters)
    release_now(engine)
    return _result(spec, params, optimal, s, g, status, found, expansions, generated, time_s)


def warm_up(planners: Iterable[str] | None = None) -> float:
    """Compile (or load from numba's cache) the kernels of ``planners`` (default: all), and the
    smoothers' when one of them smooths.

    Every timed run does this implicitly before its clock starts; call it to pay the cost up
    front and to know it.

    Returns
    -------
    float
        Seconds spent compiling or loading.
    """
    names = (
        list(registry.PLANNERS) if planners is None else [registry.get(n).name for n in planners]
    )
    t0 = time.perf_counter()
    with _compile_notice("the kernels of " + ", ".join(names)):
        _warm_up(names)
    elapsed = time.perf_counter() - t0
    logger.info("warm-up of %s took %.3f s", ", ".join(names), elapsed)
    return elapsed


def _warm_up(names: list[str]) -> None:
    for name in names:
        _ensure_compiled(name)
    # The smoothers too, so that a planner's first smoothed run does not load them in its time.
    if any("smooth" in registry.PLANNERS[name].param_names for name in names):
        for corner_cutting in (False, True):
            _ensure_smoother_compiled(
                {
                    "corner_cutting": corner_cutting,
                    "keep_clearance": True,
                    "min_turn_radius": 0.5,
                    "resolution_m": 1.0,
                }
            )


def _ensure_compiled(name: str) -> None:
    """Run a planner on a tiny grid in every movement model and scan kind, path reconstruction
    included, so that every kernel it uses is compiled (or loaded from the cache) before any
    clock starts (each JPS scan kind has kernels of its own)."""
    if name in _warm:
        return
    spec = registry.PLANNERS[name]
    grid = np.zeros((3, 3), dtype=bool)
    with _compile_notice(f"the {name} kernels"):
        _run_each_movement(spec, grid)
    _warm.add(name)


def _run_each_movement(spec: registry.PlannerSpec, grid: np.ndarray) -> None:
    """Every movement model and every scan choice (each JPS scan kind has kernels of its own)."""
    scans = next((p.choices for p in spec.params if p.name == "scan"), None)
    variants = [{}] if scans is None else [{"scan": scan} for scan in scans]
    for movement in MOVEMENTS:
        problem = make_problem(grid, (0, 0), (2, 2), movement)
        for variant in variants:
            engine = spec.make_engine(problem, spec.resolve({"movement": movement, **variant}))
            engine.advance(_UNLIMITED)
            cells, jumps, _ = engine.route()
            geometry(cells, problem.padded_width)
            if jumps is not None:
                cells_of(jumps, problem.padded_width)
            cells_of(engine.expanded(), problem.padded_width)
            del engine  # returns its arrays to the pool, which resets them (compiled too)


def _ensure_smoother_compiled(args: dict[str, Any]) -> None:
    """Run each smoother once on a tiny grid (per corner rule) before any smoothing is timed."""
    key = f"smoothers, corner cutting {args['corner_cutting']}"
    if key in _warm:
        return
    grid = np.zeros((3, 3), dtype=bool)
    with _compile_notice("the smoothers' kernels"):
        for smoother in SMOOTHERS:
            smoothed = smooth_path(smoother, grid, [(0, 0), (1, 0), (2, 1), (2, 2)], **args)
            tight_turns(smoothed.points, args["min_turn_radius"])
    _warm.add(key)


@contextlib.contextmanager
def _compile_notice(what: str) -> Iterator[None]:
    """Tell :data:`compile_notices`, in one line, what is compiling once it has taken
    COMPILE_NOTICE_S (a notice already running covers the ones inside it)."""
    if _notice_open.is_set():
        yield
        return
    _notice_open.set()
    timer = threading.Timer(
        COMPILE_NOTICE_S,
        compile_notices.info,
        (
            "compiling %s: numba does this once for this version of the code and caches "
            "them (a minute or so on a cold cache; later runs load them in seconds)",
            what,
        ),
    )
    timer.daemon = True
    timer.start()
    try:
        yield
    finally:
        timer.cancel()
        _notice_open.clear()


def _as_tuples(cells: np.ndarray) -> tuple[Cell, ...]:
    """The rows of an ``(n, 2)`` array as ``(x, y)`` tuples of ints: its two columns as lists,
    zipped (from about ten cells on faster than making each row's list a tuple: 0.58 against
    1.00 ms for 4,785 cells)."""
    xs, ys = cells.T.tolist()
    return tuple(zip(xs, ys, strict=True))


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


def _without_loops(path: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``path`` with every loop cut out (from a cell's first visit straight on from its last),
    and the cells where loops were cut (a path that visits a cell twice; see :func:`trace`).

    A bidirectional search joins two tree paths at a meeting node; when the searches met
    beyond the point where their paths first touch (as the paper's first-meeting rule allows),
    the joined path runs into a dead end and back. Cutting the loop keeps every move legal
    and only shortens the path.
    """
    last = {cell: i for i, cell in enumerate(path.tolist())}
    keep, junctions, i = [], [], 0
    while i < path.size:
        cell = int(path[i])
        keep.append(cell)
        if last[cell] != i:
            junctions.append(cell)
        i = last[cell] + 1
    return np.asarray(keep, dtype=path.dtype), np.asarray(junctions, dtype=path.dtype)


def _on_path(path: np.ndarray, jumps: np.ndarray, junctions: np.ndarray) -> np.ndarray:
    """The jump points (and loop junctions) that lie on ``path``, in path order, each once."""
    if not junctions.size:
        return jumps
    marks = np.isin(path, np.concatenate((jumps, junctions)))
    marks[0] = marks[-1] = True
    return path[marks]
