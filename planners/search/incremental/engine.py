"""The engine class LPA* and D* Lite share: the search state, map changes and the route, in
Python around the kernels of :mod:`planners.search.incremental.core`."""

from __future__ import annotations

from dataclasses import replace
from typing import ClassVar

import numpy as np

from planners.errors import PlannerConfigError, QueryError
from planners.grid.problem import GridProblem
from planners.kernels.engine import Cells
from planners.kernels.state import (
    EXPANSIONS,
    GENERATED,
    RUNNING,
    STATUS,
    acquire_blank,
    new_counters,
    release_with,
)
from planners.search.incremental.core import repair_cells, search

_NO_CELLS = np.zeros(0, dtype=np.int64)


class IncrementalSearch:
    """One query's search, kept across map changes (see
    :mod:`planners.kernels.engine` for the rules).

    Subclasses set ``forward``: true searches from the start towards the goal (LPA*), false
    from the goal towards the start (D* Lite).
    """

    forward: ClassVar[bool]
    planner: ClassVar[str]

    def __init__(self, problem: GridProblem) -> None:
        if problem.priority_bias.size:
            raise PlannerConfigError(
                f"{self.planner} keys are distances: it does not support a priority_bias"
            )
        self.problem = problem
        self._template = problem
        # The engine's own grid, changed in place; problem.free becomes a read-only view of it.
        self._free = problem.free.copy()
        self._view = self._free.view()
        self._view.setflags(write=False)
        n = self._free.size
        self.side = acquire_blank(n)
        release_with(self, self.side)
        self._rhs = np.full(n, np.inf)
        self._rhs[self._root] = 0.0
        self._stamp = np.zeros(n, dtype=np.int64)
        self._expanded = np.empty(n, dtype=np.int64)
        self._n_expanded = np.zeros(1, dtype=np.int64)
        self._repair = 1
        self._km = 0.0
        self._n_path, self._cost = 0, np.inf
        self.counters = new_counters(0)

    @property
    def _root(self) -> int:
        return self._template.start if self.forward else self._template.goal

    @property
    def _target(self) -> int:
        return self.problem.goal if self.forward else self.problem.start

    def _graph(self) -> tuple:
        p, m = self.problem, self.problem.moves
        return (
            self._free, p.padded_width, m.delta, m.cost, m.side_a, m.side_b, m.strict,
            p.enter_cost, p.step_scale, self.forward, m.heuristic, self._root, self._target,
            self._km, self.side.state, self._rhs,
        )  # fmt: skip

    def advance(self, budget: int) -> int:
        """Run up to ``budget`` expansions of the (repair) search; returns the status."""
        side = self.side
        status, n_path, self._cost = search(
            *self._graph(), side.nodes, side.keys, side.gs, side.touched, side.n_touched,
            self._stamp, self._expanded, self._n_expanded, self._repair, side.path,
            self.counters, budget,
        )  # fmt: skip
        if n_path < 0:
            raise RuntimeError(f"{self.planner}: the search ended without a traceable path")
        self._n_path = n_path
        return status

    def route(self) -> tuple[np.ndarray, None, float]:
        """Padded indices of the current start's optimal path on the current map, start first,
        ``None`` for the waypoints, and its cost; valid once ``advance`` returned ``FOUND``."""
        return self.side.path[: self._n_path].copy(), None, self._cost

    def expanded(self) -> np.ndarray:
        """Padded indices of the nodes expanded in the current repair, sorted."""
        return np.sort(self._expanded[: self._n_expanded[0]])

    def _begin_repair(self) -> None:
        if self.counters[STATUS] != RUNNING:
            self.counters[EXPANSIONS] = self.counters[GENERATED] = 0
            self._n_expanded[0] = 0
            self._repair += 1
        self.counters[STATUS] = RUNNING

    def _indices(self, cells: Cells, what: str) -> np.ndarray:
        """Padded indices of map cells ``(x, y)``, or a one-line QueryError naming the first
        cell that is not one."""
        p = self.problem
        arr = np.asarray(cells if isinstance(cells, np.ndarray) else list(cells))
        if arr.size == 0:
            return _NO_CELLS
        if arr.ndim != 2 or arr.shape[1] != 2 or not np.issubdtype(arr.dtype, np.integer):
            raise QueryError(f"{what} cells must be whole-number cells (x, y), got {cells!r}")
        x, y = arr[:, 0].astype(np.int64), arr[:, 1].astype(np.int64)
        bad = (x < 0) | (x >= p.width) | (y < 0) | (y >= p.height)
        if bad.any():
            i = int(np.argmax(bad))
            raise QueryError(
                f"{what} cell ({x[i]}, {y[i]}) is outside the {p.width}x{p.height} map "
                f"(x in 0..{p.width - 1}, y in 0..{p.height - 1})"
            )
        return (y + 1) * p.padded_width + x + 1

    def _cell(self, index: int) -> tuple[int, int]:
        y, x = divmod(int(index), self.problem.padded_width)
        return x - 1, y - 1

    def change_cells(self, blocked: Cells = (), freed: Cells = ()) -> int:
        """Block and free map cells ``(x, y)``; return how many changed state."""
        return self.change_indices(self._indices(blocked, "blocked"), self._indices(freed, "freed"))

    def change_indices(self, blocked: np.ndarray, freed: np.ndarray) -> int:
        """Block and free cells by padded index; return how many changed state."""
        p = self.problem
        blocked = np.unique(np.asarray(blocked, dtype=np.int64))
        freed = np.unique(np.asarray(freed, dtype=np.int64))
        for what, idx in (("blocked", blocked), ("freed", freed)):
            y, x = np.divmod(idx, p.padded_width)
            bad = (y < 1) | (y > p.height) | (x < 1) | (x > p.width)
            if bad.any():
                raise QueryError(
                    f"{what} index {int(idx[bad][0])} is not a cell of the padded "
                    f"{p.width + 2}x{p.height + 2} grid's interior"
                )
        both = np.intersect1d(blocked, freed)
        if both.size:
            raise QueryError(f"cell {self._cell(both[0])} is both blocked and freed")
        if np.isin(p.start, blocked):
            raise QueryError(
                f"cannot block {self._cell(p.start)}: it is the robot's cell, the search's start"
            )
        flips = np.concatenate([blocked[self._free[blocked]], freed[~self._free[freed]]])
        if flips.size == 0:
            return 0
        self._free[blocked] = False
        self._free[freed] = True
        self._begin_repair()
        self.problem = replace(self.problem, free=self._view)
        side = self.side
        repair_cells(
            *self._graph(), side.nodes, side.keys, side.gs, side.touched, side.n_touched,
            flips, self.counters,
        )  # fmt: skip
        return int(flips.size)
