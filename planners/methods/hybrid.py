"""The paper's improved hybrid A* (section II.D) and safe A* (section II.C).

Not to be confused with Dolgov et al.'s kinematic Hybrid A* over ``(x, y, θ)``: this is a *grid*
planner — bidirectional Jump Point Search whose candidate nodes carry the penalty of the
security weight square matrix (:mod:`planners.costs.security`), followed by the smoothing of the
turns (:mod:`planners.smoothing.smoothers`). Its steps, as the paper lists them:

1. OpenList1 and OpenList2 for the forward and backward searches; 2. a safety distance (1 cell
   in the paper); 3. and 5. a candidate jump point enters the open list "if it meets the
   conditions" of its distance to the obstacles; 4. and 6. the searches alternate one jump point
   at a time and stop when a jump point is in both open lists; 8. the turns are smoothed.

How the safety condition enters the search (``penalty``):

* ``"paper"`` — formula (6) literally, ``f = g + h + m·d``: ``m·d`` (``m`` the node's obstacle
  influence factor, ``d`` the safety factor) is added to the node's key in the open list only.
  ``g`` stays the geometric length, so the penalty steers the search without being a cost:
  the result is not optimal for any cost, and its reported ``cost`` is its length.
* ``"cost"`` — ``m·d`` is charged in ``g`` when a cell is entered, so the search minimises
  ``length + Σ m·d`` exactly (with A* or bidirectional A*; the heuristic stays admissible
  because the penalty is non-negative). This is the correct form of the paper's idea, and
  ``safe-astar`` with ``penalty="cost"`` is optimal for that safety-weighted cost.

JPS with a penalty is *not* what the paper suggests it is. Jump Point Search prunes every
symmetric path on the assumption that all cells cost the same; the penalty breaks that, so with
``jps=True`` the penalty only re-orders the jump points (``penalty="paper"``) and the method
guarantees neither the shortest nor the safest path — only a valid one. It need not even keep
away from obstacles: a jump runs straight past furniture whatever its cells' penalty, and on a
corridor lined with furniture the default hybrid's path stays as close to it as plain A*'s
(``tests/planners/test_safety_planners.py`` builds that map). ``penalty="cost"`` with
``jps=True`` is refused for the same reason. The paper's "same jump point in both open lists"
stopping rule (``stop="first-meeting"``, the default here as in the paper) is not optimal even
without a penalty; ``stop="optimal"`` uses the bidirectional searches' correct rule.

``safety_rule="reject"`` reads steps 3 and 5 as a hard condition instead: nodes inside the
safety distance (``m > 0``, other than the start and the goal) are not entered at all, and
only if that leaves no path does the search fall back to the penalty alone.

Every component can be switched off (``bidirectional``, ``jps``, ``safety``, ``smooth``), so
each ablation between plain A* and the full method is one configuration of
``improved-hybrid-astar``. The smoothing step has both readings too: ``smoother="paper"`` is the
paper's cubic spline through the turning points (made collision-free by inserting knots and,
with ``keep_clearance``, never closer to an obstacle than the cell path);
``smoother="shortcut-arcs"``, every planner's default (this one's too), is an any-angle
shortcut with circular corners, which keeps every promise the spline breaks (no loops, no added
turning, a bounded curvature; :mod:`planners.smoothing.arcs`).

>>> from planners import PLANNERS
>>> PLANNERS["improved-hybrid-astar"].resolve({})["smoother"]
'shortcut-arcs'

"""

from __future__ import annotations

import weakref
from collections.abc import Mapping
from typing import Any

import numpy as np

from maps.grid import GridMap
from planners.costs.safety import SafetyCosts
from planners.costs.security import obstacle_influence, safety_distance_cells
from planners.errors import PlannerConfigError
from planners.grid.problem import GridProblem
from planners.params import check_map_length
from planners.search.astar import AStarEngine
from planners.search.bidirectional import BidirectionalAStarEngine
from planners.search.jps.bidirectional import BidirectionalJPSEngine
from planners.search.jps.search import JPSEngine


def safety_costs(grid: GridMap | np.ndarray, params: Mapping[str, Any]) -> SafetyCosts:
    """The arrays of formula (6) for a planner's resolved parameters.

    ``params`` holds ``safety_distance``, ``safety_distance_m``, ``d``, ``penalty``,
    ``safety_rule``, ``outside`` and, for the hybrid, ``safety`` and ``jps``.
    """
    if not params.get("safety", True):
        return SafetyCosts()
    if params.get("jps", False) and params["penalty"] == "cost":
        raise PlannerConfigError(
            "penalty='cost' needs a search that charges per-cell costs, and JPS assumes "
            "uniform costs: use jps=false, or the safe-astar planner"
        )
    metres = params["safety_distance_m"]
    # Checked after the combinations above (which hold on any map) and before the (2s+1)^2
    # matrix is made.
    if metres > 0:
        check_map_length(grid, "safety_distance_m", metres, "m")
        s = safety_distance_cells(grid, metres=metres)
    else:
        check_map_length(grid, "safety_distance", params["safety_distance"], "cells")
        s = safety_distance_cells(grid, cells=params["safety_distance"])
    penalty, inside = _penalty(grid, 2 * s + 1, params["outside"] == "blocked", float(params["d"]))
    rejected = inside if params["safety_rule"] == "reject" else None
    if params["penalty"] == "cost":
        return SafetyCosts(enter_cost=penalty, rejected=rejected)
    return SafetyCosts(priority_bias=penalty, rejected=rejected)


# The penalty m·d and the mask m > 0 of each (map, k, edge policy, d): made once per map, read-only,
# so that a query pays neither the multiplication nor (see planners.grid.problem) the padding again.
_PENALTIES: weakref.WeakKeyDictionary[GridMap, dict[tuple, tuple[np.ndarray, np.ndarray]]] = (
    weakref.WeakKeyDictionary()
)


def _penalty(
    grid: GridMap | np.ndarray, k: int, outside_blocked: bool, d: float
) -> tuple[np.ndarray, np.ndarray]:
    """``(m · d, m > 0)`` for every cell, cached per :class:`GridMap`."""
    per_map = _PENALTIES.setdefault(grid, {}) if isinstance(grid, GridMap) else {}
    key = (k, outside_blocked, d)
    if key not in per_map:
        m = obstacle_influence(grid, k, outside_blocked=outside_blocked)
        penalty, inside = m * d, m > 0
        penalty.setflags(write=False)
        inside.setflags(write=False)
        per_map[key] = (penalty, inside)
    return per_map[key]


def hybrid_engine(
    problem: GridProblem, *, bidirectional: bool, jps: bool, stop: str, scan: str = "block"
) -> Any:
    """The search engine of one ablation: A*, bidirectional A*, JPS or bidirectional JPS
    (``scan``: how the JPS searches find their jump points, see
    :mod:`planners.search.jps.scans`)."""
    if bidirectional and jps:
        return BidirectionalJPSEngine(problem, stop=stop, scan=scan)
    if bidirectional:
        return BidirectionalAStarEngine(problem, stop=stop, potential="front-to-end")
    if jps:
        # The paper's jump points, where the security matrix applies: no intermediate pruning.
        return JPSEngine(problem, scan=scan, prune=False)
    return AStarEngine(problem)


def safe_astar_is_optimal(params: Mapping[str, Any]) -> bool:
    """``safe-astar`` is optimal for ``length + Σ m·d`` when the penalty is a cost."""
    return params["penalty"] == "cost" and params["safety_rule"] == "penalty"


def hybrid_is_optimal(params: Mapping[str, Any]) -> bool:
    """Whether an ablation of ``improved-hybrid-astar`` returns least-cost paths.

    Without the safety matrix it is optimal for length when its bidirectional stopping rule
    is the correct one (JPS is optimal on uniform costs); with it, only as A* or bidirectional
    A* charging the penalty as a cost.
    """
    stop_ok = not params["bidirectional"] or params["stop"] == "optimal"
    if not params["safety"]:
        return stop_ok
    return stop_ok and not params["jps"] and safe_astar_is_optimal(params)
