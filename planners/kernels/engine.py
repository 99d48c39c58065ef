"""The interface of a search engine: what :class:`planners.Search` and :func:`planners.solve`
ask of every search, whatever its kernel.

A search is three pieces: a compiled kernel (a module of :mod:`planners.search`), an engine
class that holds one query's state and calls the kernel, and a registry entry
(:data:`planners.PLANNERS`) whose ``engine`` makes it. The engine's map-sized arrays come from
the pool of :mod:`planners.kernels.state` and go back to it when the engine is dropped.

Incremental engines
-------------------
* **What is reused.** The engine owns a copy of the padded ``free`` grid and keeps its whole
  search state — ``g``, ``rhs`` and the open list of every node — from one search to the
  next. A change recomputes ``rhs`` of the changed cells and of their neighbours only (every
  edge a cell's state decides: its own moves and the diagonals whose corner it guards) and the
  next :meth:`~planners.kernels.engine.Engine.advance` repairs from there, touching only the
  nodes whose distance changed (or that the key order reaches before the target).
* **What a change is.** ``blocked`` cells become obstacles, ``freed`` cells free space; a cell
  already in the requested state is no change, and a cell in both lists is refused. Changes
  are applied at once; several calls before an ``advance`` add up to one repair.
* **The robot's cell.** Blocking the cell the search is planned from (the start; for D* Lite
  the robot's current cell) is refused with a one-line :class:`planners.QueryError`, as is
  moving the robot onto a blocked cell: the robot is never inside an obstacle. Blocking the
  goal is allowed and makes the goal unreachable (status ``NO_PATH``) until it is freed.
* **What the counters count.** ``counters[EXPANSIONS]`` and ``counters[GENERATED]`` and
  :meth:`~planners.kernels.engine.Engine.expanded` cover the current repair only: they
  restart at zero at the first change (or move) after a search has ended, so that after each
  repair they are that repair's work, comparable with a fresh search's. Changes made while a
  search is still running fold into that search's count.
* **Status.** A change or a move sets the status to ``RUNNING``; the next ``advance`` ends
  with ``FOUND`` (and :meth:`~planners.kernels.engine.Engine.route` is the current map's
  optimal path from the current start) or ``NO_PATH``. A call that changes nothing leaves the
  status, the counters and the route as they were.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Protocol, runtime_checkable

import numpy as np

from planners.grid.problem import GridProblem


@runtime_checkable
class Engine(Protocol):
    """One query's resumable search.

    Attributes
    ----------
    problem : GridProblem
        The query it searches (padded occupancy, costs, start and goal).
    counters : ndarray of int64
        The kernel's counters, indexed by :mod:`planners.kernels.state`'s slots
        (``EXPANSIONS``, ``GENERATED``, ``STATUS``, ...); read after each :meth:`advance`.
    """

    problem: GridProblem
    counters: np.ndarray

    def advance(self, budget: int) -> int:
        """Run at most ``budget`` more expansions; return the status (``RUNNING``, ``FOUND`` or
        ``NO_PATH`` of :mod:`planners.kernels.state`)."""
        ...

    def route(self) -> tuple[np.ndarray, np.ndarray | None, float]:
        """Once ``FOUND``: the path's padded cell indices, start first; the padded indices of its
        jump points (``None`` where every turning point is a corner of the cell path); its cost
        in the planner's cost model."""
        ...

    def expanded(self) -> np.ndarray:
        """The padded indices of every node taken off an open list so far."""
        ...


Cells = Iterable[tuple[int, int]] | np.ndarray


@runtime_checkable
class IncrementalEngine(Engine, Protocol):
    """An :class:`~planners.kernels.engine.Engine` that takes map changes and repairs its
    search on the next :meth:`~planners.kernels.engine.Engine.advance` instead of starting
    again."""

    def change_cells(self, blocked: Cells = (), freed: Cells = ()) -> int:
        """Block and free map cells ``(x, y)``; return how many cells changed state."""
        ...

    def change_indices(self, blocked: np.ndarray, freed: np.ndarray) -> int:
        """:meth:`change_cells` with padded cell indices (those of ``problem.free``)."""
        ...


@runtime_checkable
class MovingStartEngine(IncrementalEngine, Protocol):
    """An :class:`IncrementalEngine` whose start (the robot's cell) can move between
    searches, with the search state kept (D* Lite)."""

    def move_start(self, cell: tuple[int, int]) -> None:
        """Put the robot on the free cell ``cell`` (usually the next cell of its route)."""
        ...
