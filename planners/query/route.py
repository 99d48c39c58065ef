"""From an engine's route to the query's :class:`~planners.result.SearchResult`: loops cut out,
waypoints, cost and length, the smoothed curve's report, the result record."""

from __future__ import annotations

from dataclasses import MISSING
from dataclasses import fields as dataclass_fields
from typing import Any, NamedTuple

import numpy as np

from planners import registry
from planners.geometry.polyline import polyline_length
from planners.grid.problem import Cell, GridProblem
from planners.kernels.paths import cells_of, trace
from planners.kernels.state import EXPANSIONS, FOUND, GENERATED, NO_PATH
from planners.result import BUDGET_EXHAUSTED, SOLVED, SearchResult
from planners.result import NO_PATH as NO_PATH_STATUS

_STATUS_NAMES = {FOUND: SOLVED, NO_PATH: NO_PATH_STATUS}


class Route(NamedTuple):
    """A found path as the engine reconstructs it, and the seconds that took."""

    cells: np.ndarray
    jumps: np.ndarray | None
    cost: float
    time_s: float


class Smoothing(NamedTuple):
    """A smoothed path and the smoother's report (the result's ``smooth*`` fields)."""

    smoothed: np.ndarray | None
    repairs: int
    tight_turns: int
    time_s: float


NOT_SMOOTHED = Smoothing(None, 0, 0, 0.0)


class Found(NamedTuple):
    """A found path: its cells and waypoints as ``(n, 2)`` arrays, cost and length."""

    cells: np.ndarray
    waypoints: np.ndarray
    cost: float
    length: float


def found_path(spec: registry.PlannerSpec, problem: GridProblem, route: Route) -> Found:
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
            return Found(cells, corners, cost, length)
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
    return Found(cells, corners, cost, length)


def counts(counters: np.ndarray) -> tuple[int, int]:
    """Expansions and generated nodes of an engine's counters, as Python ints (one read)."""
    values = counters.tolist()
    return values[EXPANSIONS], values[GENERATED]


# Every field of a SearchResult with the value of a search that found nothing and did not
# smooth: a result starts as a copy of it, and only what the search set is written over.
_RESULT_BLANK: dict[str, Any] = {
    f.name: None if f.default is MISSING else f.default for f in dataclass_fields(SearchResult)
}
_RESULT_BLANK.update(path=(), waypoints=(), cost=float("inf"), length_cells=float("inf"))


def build_result(
    spec: registry.PlannerSpec,
    params: dict[str, Any],
    optimal: bool,
    start: Cell,
    goal: Cell,
    status: int,
    found: Found | None,
    expansions: int,
    generated: int,
    time_s: float,
    *,
    expanded: np.ndarray | None = None,
    smoothing: Smoothing = NOT_SMOOTHED,
    safety_fallback: bool = False,
) -> SearchResult:
    """The :class:`SearchResult` of a search in ``status``, with ``found`` from
    :func:`found_path` when it found a path.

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
        values["path"] = as_tuples(found.cells)
        values["waypoints"] = as_tuples(found.waypoints)
        values["cost"] = found.cost
        values["length_cells"] = found.length
    values["expansions"] = expansions
    values["generated"] = generated
    values["time_s"] = time_s
    if expanded is not None:
        values["expanded"] = expanded
    if smoothing is not NOT_SMOOTHED:
        values["smoothed"] = smoothing.smoothed
        values["smoothing_repairs"] = smoothing.repairs
        values["smoothing_tight_turns"] = smoothing.tight_turns
        values["smoothing_time_s"] = smoothing.time_s
    if safety_fallback:
        values["safety_fallback"] = True
    return record


def as_tuples(cells: np.ndarray) -> tuple[Cell, ...]:
    """The rows of an ``(n, 2)`` array as ``(x, y)`` tuples of ints: its two columns as lists,
    zipped (from about ten cells on faster than making each row's list a tuple: 0.58 against
    1.00 ms for 4,785 cells)."""
    xs, ys = cells.T.tolist()
    return tuple(zip(xs, ys, strict=True))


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
