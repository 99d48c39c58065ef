"""Nav2's inflation cost (``nav2_costmap_2d::InflationLayer``) as a safety model, per cell.

Nav2 gives each cell of a costmap a cost from its distance ``d`` to the nearest obstacle cell
(centre to centre, in cells; ``InflationLayer::computeCost``):

* 254 (``LETHAL_OBSTACLE``) on an obstacle (``d = 0``);
* 253 (``INSCRIBED_INFLATED_OBSTACLE``) where ``d · resolution ≤ inscribed_radius``: a circular
  robot centred there touches the obstacle;
* otherwise ``floor(252 · exp(−cost_scaling_factor · (d · resolution − inscribed_radius)))``
  (the C++ casts the product to ``unsigned char``), but only out to
  ``ceil(inflation_radius / resolution)`` cells (``Costmap2D::cellDistance``); 0 beyond.

The distances come from scipy's exact Euclidean distance transform (Nav2 propagates them with
a wave from every obstacle cell, which gives the same centre-to-centre distances). Cells off
the map are not obstacles, as in Nav2 (a map's walls are its own cells). The defaults are
Nav2's: ``inflation_radius`` 0.55 m, ``cost_scaling_factor`` 10.

>>> import numpy as np
>>> occ = np.zeros((1, 8), dtype=bool)
>>> occ[0, 0] = True
>>> inflation_costs(occ, resolution_m=0.05, robot_radius_m=0.1).tolist()
[[254, 253, 253, 152, 92, 56, 34, 20]]
"""

from __future__ import annotations

import math
import weakref
from collections.abc import Mapping
from typing import Any

import numpy as np

from maps.grid import GridMap
from planners.costs.safety import SafetyCosts
from planners.errors import PlannerConfigError
from planners.grid.problem import occupancy_of
from planners.params import check_map_length

LETHAL_OBSTACLE = 254
INSCRIBED_INFLATED_OBSTACLE = 253
MAX_NON_OBSTACLE = 252

# nav2_costmap_2d's defaults: robot_radius 0.1 m, inflation_radius 0.55 m, cost_scaling_factor 10.
NAV2_ROBOT_RADIUS_M = 0.1
NAV2_INFLATION_RADIUS_M = 0.55
NAV2_COST_SCALING_FACTOR = 10.0


def inflation_costs(
    occupancy: np.ndarray,
    *,
    resolution_m: float,
    robot_radius_m: float,
    inflation_radius_m: float = NAV2_INFLATION_RADIUS_M,
    cost_scaling_factor: float = NAV2_COST_SCALING_FACTOR,
) -> np.ndarray:
    """Nav2's inflation cost of every cell, ``uint8`` of the map's shape.

    Parameters
    ----------
    occupancy : ndarray of bool, shape (H, W)
        ``True`` = obstacle.
    resolution_m : float
        Metres per cell.
    robot_radius_m : float
        The robot's inscribed radius in metres.
    inflation_radius_m : float
        How far from obstacles cells get a cost, in metres.
    cost_scaling_factor : float
        The exponential decay rate, per metre.
    """
    occ = np.asarray(occupancy, dtype=bool)
    if not occ.any():
        return np.zeros(occ.shape, dtype=np.uint8)
    # scipy.ndimage is imported here: a command that inflates no map does not pay for it.
    from scipy.ndimage import distance_transform_edt

    distance = distance_transform_edt(~occ)  # cells, centre to the nearest obstacle centre
    metres = distance * resolution_m
    # Cells within the robot's radius cost 253 below: their exponent, positive, could overflow.
    decay = np.exp(-cost_scaling_factor * np.maximum(metres - robot_radius_m, 0.0))
    cost = np.floor(MAX_NON_OBSTACLE * decay)
    cost[metres <= robot_radius_m] = INSCRIBED_INFLATED_OBSTACLE
    # Literally as Nav2: 0.55 / 0.05 is 11.000000000000002 in doubles, so 12 cells.
    cost[distance > math.ceil(inflation_radius_m / resolution_m)] = 0
    cost[occ] = LETHAL_OBSTACLE
    return cost.astype(np.uint8)


# The costs of each (map, robot radius, inflation radius, scaling): made once per map, read-only
# (so that planners.grid.problem pads them once too).
_COSTS: weakref.WeakKeyDictionary[GridMap, dict[tuple, np.ndarray]] = weakref.WeakKeyDictionary()


def map_inflation_costs(grid: GridMap | np.ndarray, params: Mapping[str, Any]) -> np.ndarray:
    """:func:`inflation_costs` of ``grid`` for a planner's resolved parameters
    (``robot_radius_m``, ``inflation_radius_m``, ``cost_scaling_factor``; a plain array has
    1 m cells), cached per :class:`GridMap` and read-only."""
    robot, inflation = params["robot_radius_m"], params["inflation_radius_m"]
    if inflation < robot:
        raise PlannerConfigError(
            f"inflation_radius_m = {inflation!r} is below robot_radius_m = {robot!r}: the "
            "inflation must reach at least as far as the robot"
        )
    for name in ("robot_radius_m", "inflation_radius_m"):
        check_map_length(grid, name, params[name], "m")
    per_map = _COSTS.setdefault(grid, {}) if isinstance(grid, GridMap) else {}
    key = (robot, inflation, params["cost_scaling_factor"])
    if key not in per_map:
        cost = inflation_costs(
            occupancy_of(grid),
            resolution_m=grid.resolution_m if isinstance(grid, GridMap) else 1.0,
            robot_radius_m=robot,
            inflation_radius_m=inflation,
            cost_scaling_factor=params["cost_scaling_factor"],
        )
        cost.setflags(write=False)
        per_map[key] = cost
    return per_map[key]


def smac_2d_costs(grid: GridMap | np.ndarray, params: Mapping[str, Any]) -> SafetyCosts:
    """What Nav2's Smac Planner 2D charges (``Node2D::getTraversalCost``): a move of length
    ``step`` into a cell of cost ``c`` costs ``step · (1 + cost_travel_multiplier · c / 252)``;
    cells of cost 253 or more are not entered (the collision check of a circular robot)."""
    cost = map_inflation_costs(grid, params)
    scale = 1.0 + params["cost_travel_multiplier"] * cost / MAX_NON_OBSTACLE
    return SafetyCosts(step_scale=_read_only(scale), blocked=_read_only(cost > MAX_NON_OBSTACLE))


def theta_star_costs(grid: GridMap | np.ndarray, params: Mapping[str, Any]) -> SafetyCosts:
    """What Nav2's Theta* planner charges (``ThetaStar::isSafe`` with its step length): a
    segment costs ``(w_euc_cost + w_traversal_cost · (c / 252)²)`` per unit of its length in
    each cell of cost ``c``; cells of cost 253 or more are not entered."""
    cost = map_inflation_costs(grid, params)
    scale = params["w_euc_cost"] + params["w_traversal_cost"] * (cost / MAX_NON_OBSTACLE) ** 2
    return SafetyCosts(step_scale=_read_only(scale), blocked=_read_only(cost > MAX_NON_OBSTACLE))


def _read_only(values: np.ndarray) -> np.ndarray:
    values.setflags(write=False)
    return values
