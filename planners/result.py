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
        Wall time of the search alone: expansions and the search's own path reconstruction
        (its array of cells), without argument checks, compilation, per-map tables (bit rows,
        JPS+ distances, the safety penalty), the allocation of the map-sized arrays (done
        once per map size and pooled) or the building of this result (loop cutting, tuples).
        Not compared: two runs of one query are equal results.
    expanded : numpy.ndarray of int, shape (n, 2), or None
        The cells ``(x, y)`` taken off an open list, in row-major order, when requested.
    smoothed : numpy.ndarray of float, shape (N, 2), or None
        With ``smooth=True``: the curve of the chosen ``smoother``, as ``(x, y)``
        points in cell units (cell ``(x, y)`` spans ``[x, x + 1) × [y, y + 1)``), from the start
        cell's centre to the goal cell's centre; ``None`` when smoothing is off.
    smoothing_repairs : int
        The smoother's repairs: what each smoother counts is its entry's ``repairs`` in
        :data:`planners.smoothing.smoothers.SMOOTHERS`.
    smoothing_tight_turns : int
        Places where ``smoothed`` turns tighter than the ``min_turn_radius`` parameter (runs of
        points whose Menger curvature exceeds its inverse, on the curve sampled at 0.1 cell).
    smoothing_time_s : float
        Wall time of the smoothing, not included in ``time_s``.
    safety_fallback : bool
        With ``safety_rule="reject"``: no path kept the safety distance, so the penalty search
        ran instead (its expansions are added to the first attempt's).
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
    smoothed: np.ndarray | None = field(default=None, compare=False, repr=False)
    smoothing_repairs: int = 0
    smoothing_tight_turns: int = 0
    smoothing_time_s: float = field(default=0.0, compare=False)
    safety_fallback: bool = False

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
            "smoothed": None if self.smoothed is None else self.smoothed.tolist(),
            "smoothing_repairs": self.smoothing_repairs,
            "smoothing_tight_turns": self.smoothing_tight_turns,
            "smoothing_time_s": self.smoothing_time_s,
            "safety_fallback": self.safety_fallback,
        }
        if self.expanded is not None:
            out["expanded"] = self.expanded.tolist()
        return out
