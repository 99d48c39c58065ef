"""One query on one map, in the flat form the compiled kernels search.

The occupancy grid gets a one-cell border of blocked cells, so the kernels never test bounds:
cell ``(x, y)`` of the map is index ``(y + 1) * (W + 2) + (x + 1)`` of the padded, row-major
``free`` array.
"""

from __future__ import annotations

import weakref
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np

from maps.grid import GridMap
from planners.errors import PlannerConfigError, QueryError
from planners.grid.movement import MOVEMENTS, MoveTable, move_table

Cell = tuple[int, int]

_EMPTY = np.zeros(0, dtype=np.float64)
_EMPTY.setflags(write=False)

# The occupancy, padded free grid and name of immutable maps, made once per map object.
_FORMS: weakref.WeakKeyDictionary[GridMap, tuple[np.ndarray, np.ndarray, str]] = (
    weakref.WeakKeyDictionary()
)


@dataclass(frozen=True, eq=False)
class GridProblem:
    """A start-goal query on a padded grid.

    Attributes
    ----------
    free : numpy.ndarray of bool, shape ((H + 2) * (W + 2),)
        ``True`` where a cell is free; the border is blocked.
    height, width : int
        Size of the map (without the border).
    start, goal : int
        Padded indices of the start and goal cells.
    movement : str
        The movement model, one of :data:`planners.grid.movement.MOVEMENTS`.
    moves : MoveTable
        The model's moves on this padded grid.
    enter_cost : numpy.ndarray of float
        Extra cost of entering each padded cell, or empty for none. Planners that support it
        charge it in ``g``; it must be non-negative so that the heuristic stays admissible.
    priority_bias : numpy.ndarray of float
        Extra key of each padded cell in the open lists (changes the order, not the cost), or
        empty for none.
    step_scale : numpy.ndarray of float
        Factor (at least 1) by which a move's length is multiplied when it enters each padded
        cell, or empty for none: Nav2's Smac Planner 2D charges ``step · (1 + m · c / 252)``.
    """

    free: np.ndarray
    height: int
    width: int
    start: int
    goal: int
    movement: str
    moves: MoveTable
    enter_cost: np.ndarray = field(default_factory=lambda: _EMPTY)
    priority_bias: np.ndarray = field(default_factory=lambda: _EMPTY)
    step_scale: np.ndarray = field(default_factory=lambda: _EMPTY)

    @property
    def padded_width(self) -> int:
        """Row length of the padded grid."""
        return self.width + 2


def occupancy_of(grid: GridMap | np.ndarray) -> np.ndarray:
    """The ``(H, W)`` boolean occupancy (``True`` = blocked) of a map or a plain array."""
    occ = grid.occupancy if isinstance(grid, GridMap) else np.asarray(grid)
    if occ.ndim != 2:
        raise PlannerConfigError(f"a grid must be 2-D (H, W), got an array of shape {occ.shape}")
    if occ.dtype != np.bool_:
        if not (np.issubdtype(occ.dtype, np.integer) or np.issubdtype(occ.dtype, np.bool_)):
            raise PlannerConfigError(
                f"a grid must hold booleans (True = blocked), got dtype {occ.dtype}"
            )
        occ = occ != 0
    return occ


def map_form(grid: GridMap | np.ndarray) -> tuple[np.ndarray, np.ndarray, str]:
    """The occupancy of ``grid``, its padded ``free`` array and its name for messages.

    Cached for a :class:`GridMap`, which cannot change; a plain array may change between two
    queries, so it is read again each time.
    """
    if isinstance(grid, GridMap):
        cached = _FORMS.get(grid)
        if cached is not None:
            return cached
    occ = occupancy_of(grid)
    free = np.zeros((occ.shape[0] + 2, occ.shape[1] + 2), dtype=np.bool_)
    np.logical_not(occ, out=free[1:-1, 1:-1])
    flat = free.reshape(-1)
    flat.setflags(write=False)
    if not isinstance(grid, GridMap):
        return occ, flat, ""
    form = (occ, flat, f" {grid.name!r}" if grid.name else "")
    _FORMS[grid] = form
    return form


def check_cell(what: str, cell: object, occ: np.ndarray, name: str) -> Cell:
    """``cell`` as ``(x, y)`` ints if it is a free cell of ``occ`` (a map called ``name``), else
    a one-line :class:`QueryError` saying what is wrong with it."""
    if type(cell) is tuple and len(cell) == 2:  # the usual case, checked without conversions
        x, y = cell
        if (
            type(x) is int
            and type(y) is int
            and 0 <= y < occ.shape[0]
            and 0 <= x < occ.shape[1]
            and not occ[y, x]
        ):
            return cell
    try:
        x, y = cell  # type: ignore[misc]
    except (TypeError, ValueError):
        raise QueryError(f"{what} must be a cell (x, y), got {cell!r}") from None
    for v in (x, y):
        if isinstance(v, (bool, np.bool_)) or not isinstance(v, (int, np.integer)):
            raise QueryError(f"{what} {cell!r} must have whole-number coordinates")
    x, y = int(x), int(y)
    h, w = occ.shape
    if not (0 <= x < w and 0 <= y < h):
        raise QueryError(
            f"{what} ({x}, {y}) is outside the {w}x{h} map{name} (x in 0..{w - 1}, y in 0..{h - 1})"
        )
    if occ[y, x]:
        raise QueryError(f"{what} ({x}, {y}) is on a blocked cell of the map{name}")
    return (x, y)


# Padded forms of read-only per-cell arrays (such as a map's cached safety penalty), by the
# identity of the array they were made from, kept as long as that array lives.
_PADDED_PER_CELL: dict[int, tuple[weakref.ref, np.ndarray]] = {}


def _per_cell(values: np.ndarray | None, what: str, shape: tuple[int, int]) -> np.ndarray:
    """A per-cell ``(H, W)`` array padded with zeros and flattened, or the empty array.

    A read-only array cannot change afterwards, so its padded form is made once and reused.
    """
    if values is None:
        return _EMPTY
    cacheable = isinstance(values, np.ndarray) and not values.flags.writeable
    if cacheable:
        hit = _PADDED_PER_CELL.get(id(values))
        if (
            hit is not None
            and hit[0]() is values
            and hit[1].size == (shape[0] + 2) * (shape[1] + 2)
        ):
            return hit[1]
    arr = np.asarray(values, dtype=np.float64)
    if arr.shape != shape:
        raise PlannerConfigError(f"{what} must have the map's shape {shape}, got {arr.shape}")
    if not np.all(np.isfinite(arr)) or np.any(arr < 0):
        raise PlannerConfigError(f"{what} must be finite and non-negative")
    padded = np.zeros((shape[0] + 2, shape[1] + 2), dtype=np.float64)
    padded[1:-1, 1:-1] = arr
    flat = padded.reshape(-1)
    flat.setflags(write=False)  # read-only like the defaults, so the kernels compile once
    if cacheable:
        key = id(values)
        _PADDED_PER_CELL[key] = (
            weakref.ref(values, lambda _, k=key: _PADDED_PER_CELL.pop(k, None)),
            flat,
        )
    return flat


class ProblemTemplate(NamedTuple):
    """Everything of a :class:`GridProblem` but its start and goal: one map, movement model and
    set of per-cell arrays, checked and in kernel form, for any number of queries."""

    occupancy: np.ndarray
    name: str  # the map's name for messages (" 'name'", or "")
    problem: GridProblem  # start and goal -1: no query yet


def problem_template(
    grid: GridMap | np.ndarray,
    movement: str,
    *,
    enter_cost: np.ndarray | None = None,
    priority_bias: np.ndarray | None = None,
    step_scale: np.ndarray | None = None,
) -> ProblemTemplate:
    """The query-independent part of :func:`make_problem` (same arguments, same checks)."""
    if movement not in MOVEMENTS:
        raise PlannerConfigError(
            f"unknown movement model {movement!r}; valid: {', '.join(MOVEMENTS)}"
        )
    occ, free, name = map_form(grid)
    h, w = occ.shape
    problem = GridProblem(
        free=free,
        height=h,
        width=w,
        start=-1,
        goal=-1,
        movement=movement,
        moves=move_table(movement, w + 2),
        enter_cost=_per_cell(enter_cost, "enter_cost", occ.shape),
        priority_bias=_per_cell(priority_bias, "priority_bias", occ.shape),
        step_scale=_per_cell(step_scale, "step_scale", occ.shape),
    )
    return ProblemTemplate(occ, name, problem)


def pose(template: ProblemTemplate, start: Cell, goal: Cell) -> GridProblem:
    """The problem of ``template`` from ``start`` to ``goal``, two cells that
    :func:`check_cell` has accepted on ``template.occupancy``."""
    problem = template.problem
    width_p = problem.width + 2
    # dataclasses.replace without the generated __init__ (a field at a time), which cost more
    # than a short query's search.
    posed = object.__new__(GridProblem)
    values = posed.__dict__
    values.update(problem.__dict__)
    values["start"] = (start[1] + 1) * width_p + start[0] + 1
    values["goal"] = (goal[1] + 1) * width_p + goal[0] + 1
    return posed


def make_problem(
    grid: GridMap | np.ndarray,
    start: Cell,
    goal: Cell,
    movement: str,
    *,
    enter_cost: np.ndarray | None = None,
    priority_bias: np.ndarray | None = None,
    step_scale: np.ndarray | None = None,
) -> GridProblem:
    """Check a query and put it in kernel form.

    Parameters
    ----------
    grid : GridMap or array_like of bool, shape (H, W)
        The map; ``True`` = blocked.
    start, goal : tuple of int
        Cells ``(x, y)``; each must be a free cell of the map.
    movement : str
        One of :data:`planners.grid.movement.MOVEMENTS`.
    enter_cost, priority_bias, step_scale : array_like of float, shape (H, W), optional
        See :class:`GridProblem`.

    Raises
    ------
    QueryError
        If ``start`` or ``goal`` is not a free cell of the map.
    PlannerConfigError
        If the grid, the movement model or a per-cell array is malformed.
    """
    template = problem_template(
        grid, movement, enter_cost=enter_cost, priority_bias=priority_bias, step_scale=step_scale
    )
    occ, name = template.occupancy, template.name
    return pose(
        template, check_cell("start", start, occ, name), check_cell("goal", goal, occ, name)
    )


def reject_enter_cost(problem: GridProblem, planner: str = "JPS") -> None:
    """Jumps assume uniform cell costs: refuse a per-cell ``enter_cost`` (or ``step_scale``)
    rather than ignore it."""
    if problem.enter_cost.size or problem.step_scale.size:
        raise PlannerConfigError(
            f"{planner} assumes uniform cell costs and does not support a per-cell enter_cost"
        )
