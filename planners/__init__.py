"""Grid path planners by name, and OMPL's beside them.

The grid planners (:data:`PLANNERS`: A* and Dijkstra, bidirectional A*, Jump Point Search and its
variants, Theta*, the paper's improved hybrid A*, Nav2's planners) search the same graph for a
given movement model (see :mod:`planners.grid.movement`) with compiled numba kernels; OMPL's
sampling planners run through :mod:`planners.ompl`. Every one is called by its registry name:

>>> import numpy as np
>>> from planners import solve
>>> grid = np.zeros((5, 5), dtype=bool)
>>> grid[1:4, 2] = True  # a wall in column 2; the way round passes (2, 0) or (2, 4)
>>> result = solve("jps", grid, (0, 2), (4, 2))
>>> result.solved, round(result.cost, 3), result.waypoints
(True, 6.828, ((0, 2), (1, 1), (1, 0), (3, 0), (4, 1), (4, 2)))

* :func:`solve` runs a query to the end (or to ``max_expansions``); :class:`Search` runs it in
  slices of a bounded number of expansions, for callers with a time limit.
* :func:`solve_many` runs many queries on one map back to back in compiled code, without the
  per-call cost of :func:`solve`, and returns per-query arrays (a :class:`BatchResult`).
* :data:`PLANNERS` maps each grid planner's name to a :class:`PlannerSpec`: its parameters and
  whether it is optimal, as data; :func:`planner_spec` looks up any planner, grid or OMPL
  (:func:`planner_names` lists them all).
* :func:`validate_path` checks any path against a map and a movement model, and
  :func:`validate_polyline` an any-angle one.
* :func:`warm_up` compiles (or loads from numba's cache) the kernels ahead of time and returns
  how long that took; timed runs never include it.
"""

import importlib

from planners.errors import PathValidationError, PlannerConfigError, QueryError
from planners.geometry.validation import validate_path, validate_polyline
from planners.grid.movement import DEFAULT_MOVEMENT, MOVEMENTS
from planners.params import ParamSpec
from planners.result import SearchResult

# The compiled kernels load on first use, so that a module that needs only the light parts
# (``planners.costs.security``, ``planners.baselines``) does not load numba: reading results and
# drawing figures never does.
_COMPILED = {
    "BatchResult": "planners.query.batch",
    "solve_many": "planners.query.batch",
    "Search": "planners.query.search",
    "solve": "planners.query.search",
    "warm_up": "planners.query.warm",
    "PLANNERS": "planners.registry",
    "planner_names": "planners.lookup",
    "planner_spec": "planners.lookup",
    "PlannerSpec": "planners.registry",
}


def __getattr__(name: str):
    if name not in _COMPILED:
        raise AttributeError(f"module 'planners' has no attribute {name!r}")
    value = getattr(importlib.import_module(_COMPILED[name]), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)


__all__ = [
    "DEFAULT_MOVEMENT",
    "MOVEMENTS",
    "PLANNERS",
    "BatchResult",
    "ParamSpec",
    "PathValidationError",
    "PlannerConfigError",
    "PlannerSpec",
    "QueryError",
    "Search",
    "SearchResult",
    "planner_names",
    "planner_spec",
    "solve",
    "solve_many",
    "validate_path",
    "validate_polyline",
    "warm_up",
]
