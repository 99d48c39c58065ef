"""The solvers the speed benchmark times, ours and the peer libraries a user would pick instead.

Each adapter is built once per map (setup, never timed) and then answers queries with two
functions: ``run(start, goal)``, the library's own call and the only part that is timed, and
``read(answer)``, which turns its answer into the path as an ``(n, 2)`` array of ``(x, y)``
cells (empty when there is none) and the number of expansions where the library reports one.

* ``pyastar2d`` (C++): 8-connected with corner cutting and diagonal moves of cost 1, so it
  searches an easier graph and its paths are generally neither legal nor optimal under ours.
* ``tcod`` (libtcod, C): ``CustomGraph`` with one edge rule per direction; a diagonal's
  ``condition`` mask requires both side cells free, which is our strict graph. libtcod costs
  are integers, so straight moves cost 100000 and diagonals 141421: libtcod's int32 distances
  then hold paths of up to 21,474 cells, far beyond the longest shipped scenario (4,787), and
  lengths stay exact to the sixth significant digit.
* ``pathfinding`` (pure Python): ``AStarFinder`` with ``DiagonalMovement.only_when_no_obstacle``
  (our strict graph, √2 diagonals, octile heuristic).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

import planners
from maps.grid import GridMap

Cell = tuple[int, int]
Read = tuple[np.ndarray, int | None]
_NO_PATH = np.zeros((0, 2), dtype=np.int64)

_TCOD_STRAIGHT = 100_000
_TCOD_DIAGONAL = round(_TCOD_STRAIGHT * math.sqrt(2.0))


@dataclass(frozen=True)
class Solver:
    """A library's A*-like solver for one map."""

    name: str
    graph: str
    run: Callable[[Cell, Cell], Any]
    read: Callable[[Any], Read]


def ours(planner: str) -> Callable[[GridMap], Solver]:
    """Our ``planner`` through the public :func:`planners.solve` (all its overhead included)."""

    def build(grid: GridMap) -> Solver:
        planners.warm_up([planner])

        def run(start: Cell, goal: Cell) -> planners.SearchResult:
            return planners.solve(planner, grid, start, goal)

        def read(result: planners.SearchResult) -> Read:
            return np.array(result.path, dtype=np.int64).reshape(-1, 2), result.expansions

        return Solver(f"ours {planner}", "8, no corner cutting, √2", run, read)

    return build


def pyastar2d_solver(grid: GridMap) -> Solver:
    """pyastar2d's ``astar_path`` with ``allow_diagonal=True``."""
    import pyastar2d

    weights = np.where(grid.occupancy, np.inf, 1.0).astype(np.float32)

    def run(start: Cell, goal: Cell) -> np.ndarray | None:
        return pyastar2d.astar_path(
            weights, (start[1], start[0]), (goal[1], goal[0]), allow_diagonal=True
        )

    def read(path: np.ndarray | None) -> Read:
        return (_NO_PATH if path is None else path[:, ::-1].astype(np.int64)), None

    return Solver("pyastar2d", "8, corner cutting, diagonal = 1", run, read)


def tcod_solver(grid: GridMap) -> Solver:
    """libtcod's A* on a ``CustomGraph`` equal to our strict 8-connected graph."""
    import tcod.path

    free = ~grid.occupancy
    cost = free.astype(np.int8)
    graph = tcod.path.CustomGraph(free.shape)
    padded = np.pad(free, 1, constant_values=False)
    h, w = free.shape
    for dy in (-1, 0, 1):
        for dx in (-1, 0, 1):
            if dx == 0 and dy == 0:
                continue
            if dx and dy:
                # Both orthogonal cells of the diagonal must be free: (x + dx, y) and (x, y + dy).
                side_x = padded[1 : h + 1, 1 + dx : w + 1 + dx]
                side_y = padded[1 + dy : h + 1 + dy, 1 : w + 1]
                graph.add_edge(
                    (dy, dx), _TCOD_DIAGONAL, cost=cost, condition=(side_x & side_y).astype(np.int8)
                )
            else:
                graph.add_edge((dy, dx), _TCOD_STRAIGHT, cost=cost)
    graph.set_heuristic(cardinal=_TCOD_STRAIGHT, diagonal=_TCOD_DIAGONAL)

    def run(start: Cell, goal: Cell) -> tuple[np.ndarray, bool]:
        finder = tcod.path.Pathfinder(graph)
        finder.add_root((start[1], start[0]))
        return finder.path_to((goal[1], goal[0])), start == goal

    def read(answer: tuple[np.ndarray, bool]) -> Read:
        path, trivial = answer
        if len(path) == 1 and not trivial:  # libtcod's answer when the goal is unreachable
            return _NO_PATH, None
        return path[:, ::-1].astype(np.int64), None

    return Solver("tcod", "8, no corner cutting, 141421/100000", run, read)


def pathfinding_solver(grid: GridMap) -> Solver:
    """python-pathfinding's ``AStarFinder`` on our strict graph."""
    from pathfinding.core.diagonal_movement import DiagonalMovement
    from pathfinding.core.grid import Grid
    from pathfinding.finder.a_star import AStarFinder

    matrix = (~grid.occupancy).astype(np.int64).tolist()
    pf_grid = Grid(matrix=matrix)
    finder = AStarFinder(diagonal_movement=DiagonalMovement.only_when_no_obstacle)

    def run(start: Cell, goal: Cell) -> tuple[list, int]:
        return finder.find_path(pf_grid.node(*start), pf_grid.node(*goal), pf_grid)

    def read(answer: tuple[list, int]) -> Read:
        path, runs = answer
        cells = np.array([(n.x, n.y) for n in path], dtype=np.int64).reshape(-1, 2)
        pf_grid.cleanup()  # the grid keeps per-node search state
        return cells, runs

    return Solver("pathfinding", "8, no corner cutting, √2", run, read)


PEERS: dict[str, Callable[[GridMap], Solver]] = {
    "pyastar2d": pyastar2d_solver,
    "tcod": tcod_solver,
    "pathfinding": pathfinding_solver,
}
