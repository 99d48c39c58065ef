"""The interface of a search engine: what :class:`planners.Search` and :func:`planners.solve`
ask of every search, whatever its kernel.

A search is three pieces: a compiled kernel (a module of :mod:`planners.search`), an engine
class that holds one query's state and calls the kernel, and a registry entry
(:data:`planners.PLANNERS`) whose ``engine`` makes it. The engine's map-sized arrays come from
the pool of :mod:`planners.kernels.state` and go back to it when the engine is dropped.
"""

from __future__ import annotations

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
