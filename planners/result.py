"""The outcome of one planner run."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

Cell = tuple[int, int]

SOLVED, NO_PATH, BUDGET_EXHAUSTED = "solved", "no-path", "budget-exhausted"


@dataclass(frozen=True)
class SearchResult:
    """What a planner found, and what it cost to find it.

    Attributes
    ----------
    planner : str
        Registry name.
    params : dict
        Every parameter's value (defaults included).
    optimal : bool
        Whether the planner guarantees a least-cost path with these parameters.
    start, goal : tuple of int
        The query, as cells ``(x, y)``.
    status : str
        ``"solved"``, ``"no-path"`` (the goal is unreachable) or ``"budget-exhausted"`` (the
        expansion budget ran out first).
    path : tuple of (x, y)
        The cells from start to goal inclusive; empty unless solved.
    waypoints : tuple of (x, y)
        The jump points for the JPS planners, the turning points of ``path`` (with its ends)
        for the others.
    cost : float
        Cost of ``path`` in the planner's cost model (``inf`` unless solved).
    length_cells : float
        Geometric length of ``path`` in cells, 1 per straight and √2 per diagonal move
        (``inf`` unless solved). Multiply by ``resolution_m`` for metres.
    expansions : int
        Nodes taken off an open list, both directions counted.
    generated : int
        Nodes put on an open list or given a lower key there.
    time_s : float
        Wall time of the search alone: allocation, expansions and path reconstruction, without
        argument checks or compilation. Not compared: two runs of one query are equal results.
    expanded : numpy.ndarray of int, shape (n, 2), or None
        The cells ``(x, y)`` taken off an open list, in row-major order, when requested.
    """

    planner: str
    params: dict[str, Any] = field(hash=False)
    optimal: bool
    start: Cell
    goal: Cell
    status: str
    path: tuple[Cell, ...]
    waypoints: tuple[Cell, ...]
    cost: float
    length_cells: float
    expansions: int
    generated: int
    time_s: float = field(compare=False)
    expanded: np.ndarray | None = field(default=None, compare=False, repr=False)

    @property
    def solved(self) -> bool:
        """Whether a path was found."""
        return self.status == SOLVED

    def to_dict(self) -> dict[str, Any]:
        """The result as JSON-ready data (cells as ``[x, y]`` lists, ``inf`` as ``None``)."""

        def number(v: float) -> float | None:
            return v if math.isfinite(v) else None

        out: dict[str, Any] = {
            "planner": self.planner,
            "params": dict(self.params),
            "optimal": self.optimal,
            "start": list(self.start),
            "goal": list(self.goal),
            "status": self.status,
            "solved": self.solved,
            "path": [list(c) for c in self.path],
            "waypoints": [list(c) for c in self.waypoints],
            "cost": number(self.cost),
            "length_cells": number(self.length_cells),
            "expansions": self.expansions,
            "generated": self.generated,
            "time_s": self.time_s,
        }
        if self.expanded is not None:
            out["expanded"] = self.expanded.tolist()
        return out
