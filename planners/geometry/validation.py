"""Independent checks of a path against the map and the movement model."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from maps.grid import GridMap
from planners.errors import PathValidationError
from planners.grid.movement import MOVEMENTS, SQRT2
from planners.grid.problem import occupancy_of

Cell = tuple[int, int]


def validate_path(
    grid: GridMap | np.ndarray,
    path: Sequence[Cell],
    *,
    movement: str = "8",
    start: Cell | None = None,
    goal: Cell | None = None,
    cost: float | None = None,
    enter_cost: np.ndarray | None = None,
    rel_tol: float = 1e-9,
) -> float:
    """Check that ``path`` is a legal path of ``movement`` on ``grid``; return its cost.

    Checks: the path is non-empty, starts at ``start`` and ends at ``goal`` (when given), every
    cell is on the map and free, every step is a move of the model (no diagonal for ``"4"``;
    for ``"8"`` both orthogonal cells of a diagonal are free — no corner cutting), and the
    recomputed cost equals ``cost`` (when given) within ``rel_tol``.

    Parameters
    ----------
    grid : GridMap or array_like of bool, shape (H, W)
        The map; ``True`` = blocked.
    path : sequence of (x, y)
        The cells, start first.
    movement : str
        One of :data:`planners.grid.movement.MOVEMENTS`.
    start, goal : tuple of int, optional
        Required end cells.
    cost : float, optional
        The cost the planner reported.
    enter_cost : array_like of float, shape (H, W), optional
        Extra cost of entering each cell, for planners that charge one.
    rel_tol : float
        Relative tolerance of the cost comparison.

    Returns
    -------
    float
        The recomputed cost: 1 per straight move, √2 per diagonal, plus ``enter_cost`` of every
        cell entered.

    Raises
    ------
    PathValidationError
        Naming the first offending cell or step.

    Examples
    --------
    >>> grid = np.array([[0, 1], [0, 0]], dtype=bool)
    >>> validate_path(grid, [(0, 0), (0, 1), (1, 1)], start=(0, 0), goal=(1, 1), cost=2.0)
    2.0
    >>> validate_path(grid, [(0, 0), (1, 1)])
    Traceback (most recent call last):
    ...
    planners.errors.PathValidationError: step 0 (0, 0) -> (1, 1) cuts the corner of a blocked cell
    """
    if movement not in MOVEMENTS:
        raise PathValidationError(f"unknown movement model {movement!r}")
    occ = occupancy_of(grid)
    cells = np.asarray(path)
    if cells.size == 0:
        raise PathValidationError("the path is empty")
    if cells.ndim != 2 or cells.shape[1] != 2 or not np.issubdtype(cells.dtype, np.integer):
        raise PathValidationError("a path must be a sequence of integer cells (x, y)")
    if start is not None and tuple(cells[0]) != tuple(start):
        raise PathValidationError(f"the path starts at {tuple(cells[0])}, not at {tuple(start)}")
    if goal is not None and tuple(cells[-1]) != tuple(goal):
        raise PathValidationError(f"the path ends at {tuple(cells[-1])}, not at {tuple(goal)}")
    x, y = cells[:, 0], cells[:, 1]
    h, w = occ.shape
    outside = (x < 0) | (x >= w) | (y < 0) | (y >= h)
    if outside.any():
        i = int(np.argmax(outside))
        raise PathValidationError(f"cell {i} {_cell(cells, i)} is outside the {w}x{h} map")
    blocked = occ[y, x]
    if blocked.any():
        i = int(np.argmax(blocked))
        raise PathValidationError(f"cell {i} {_cell(cells, i)} is blocked")
    dx, dy = np.diff(x), np.diff(y)
    adx, ady = np.abs(dx), np.abs(dy)
    max_step = 1 if movement == "4" else 2
    bad = (adx > 1) | (ady > 1) | (adx + ady == 0) | (adx + ady > max_step)
    if bad.any():
        i = int(np.argmax(bad))
        raise PathValidationError(
            f"step {i} {_cell(cells, i)} -> {_cell(cells, i + 1)} is not a move of model "
            f"{movement!r}"
        )
    diagonal = (adx == 1) & (ady == 1)
    if movement == "8":
        cut = diagonal & (occ[y[:-1], x[:-1] + dx] | occ[y[:-1] + dy, x[:-1]])
        if cut.any():
            i = int(np.argmax(cut))
            raise PathValidationError(
                f"step {i} {_cell(cells, i)} -> {_cell(cells, i + 1)} cuts the corner of a "
                "blocked cell"
            )
    n_diagonal = int(diagonal.sum())
    total = float(len(dx) - n_diagonal) + SQRT2 * n_diagonal
    if enter_cost is not None:
        total += float(np.asarray(enter_cost, dtype=np.float64)[y[1:], x[1:]].sum())
    if cost is not None and not math.isclose(cost, total, rel_tol=rel_tol, abs_tol=1e-12):
        raise PathValidationError(f"reported cost {cost!r} differs from the path's cost {total!r}")
    return total


def _cell(cells: np.ndarray, i: int) -> Cell:
    return (int(cells[i, 0]), int(cells[i, 1]))


def validate_polyline(
    grid: GridMap | np.ndarray,
    vertices: Sequence[Cell],
    *,
    movement: str = "8",
    start: Cell | None = None,
    goal: Cell | None = None,
    cost: float | None = None,
    rel_tol: float = 1e-9,
) -> float:
    """Check an any-angle path (a polyline between cell centres) on ``grid``; return its length.

    Checks: the path is non-empty, starts at ``start`` and ends at ``goal`` (when given), every
    vertex is a free cell of the map, every segment between consecutive centres is exactly free
    under the movement model's corner rule (:func:`planners.geometry.traversal.segment_is_free`;
    only ``"8-corner-cutting"`` allows single-point contact with a blocked cell), and the
    Euclidean length equals ``cost`` (when given) within ``rel_tol``.

    Raises
    ------
    PathValidationError
        Naming the first offending vertex or segment.

    Examples
    --------
    >>> grid = np.array([[0, 0, 0], [0, 1, 0], [0, 0, 0]], dtype=bool)
    >>> round(validate_polyline(grid, [(0, 0), (2, 0), (2, 2)]), 6)
    4.0
    >>> validate_polyline(grid, [(0, 0), (2, 2)])
    Traceback (most recent call last):
    ...
    planners.errors.PathValidationError: segment 0 (0, 0) -> (2, 2) meets a blocked cell
    """
    # Imported here: the exact segment check is compiled (numba), and readers of results that
    # validate nothing import this module without it.
    from planners.geometry.traversal import colliding_segments

    if movement not in MOVEMENTS:
        raise PathValidationError(f"unknown movement model {movement!r}")
    occ = np.ascontiguousarray(occupancy_of(grid), dtype=np.bool_)
    cells = np.asarray(vertices)
    if cells.size == 0:
        raise PathValidationError("the path is empty")
    if cells.ndim != 2 or cells.shape[1] != 2 or not np.issubdtype(cells.dtype, np.integer):
        raise PathValidationError("a path must be a sequence of integer cells (x, y)")
    for what, cell, i in (("starts", start, 0), ("ends", goal, -1)):
        if cell is not None and tuple(cells[i]) != tuple(cell):
            raise PathValidationError(f"the path {what} at {tuple(cells[i])}, not at {tuple(cell)}")
    h, w = occ.shape
    for i, (x, y) in enumerate(cells.tolist()):
        if not (0 <= x < w and 0 <= y < h):
            raise PathValidationError(f"vertex {i} {(x, y)} is outside the {w}x{h} map")
        if occ[y, x]:
            raise PathValidationError(f"vertex {i} {(x, y)} is blocked")
    centres = cells + 0.5
    hit = colliding_segments(occ, centres, movement == "8-corner-cutting")
    if hit.any():
        i = int(np.argmax(hit))
        raise PathValidationError(
            f"segment {i} {_cell(cells, i)} -> {_cell(cells, i + 1)} meets a blocked cell"
        )
    total = float(np.hypot(*np.diff(centres, axis=0).T).sum())
    if cost is not None and not math.isclose(cost, total, rel_tol=rel_tol, abs_tol=1e-12):
        raise PathValidationError(f"reported length {cost!r} differs from the path's {total!r}")
    return total
