"""The OMPL layer: every grid planner as an ``ob.Planner``, beside OMPL's own planners.

>>> import numpy as np
>>> from planners.ompl import make_setup, make_ompl_planner
>>> grid = np.zeros((10, 10), dtype=bool)
>>> ss = make_setup(grid, (0, 0), (9, 9))
>>> ss.setPlanner(make_ompl_planner("jps", ss.getSpaceInformation(), grid))
>>> bool(ss.solve(1.0))
True
>>> round(ss.getSolutionPath().length(), 3)
12.728
"""

from __future__ import annotations

from typing import Any

import numpy as np
from ompl import base as ob
from ompl import util as ou

from maps.grid import GridMap
from planners.lookup import planner_spec
from planners.ompl.adapter import GridPlanner
from planners.ompl.baselines import make_baseline
from planners.ompl.se2 import make_pose_setup
from planners.ompl.setup import (
    CheckerCounts,
    GridMotionValidator,
    GridValidityChecker,
    checker_counts,
    make_setup,
    reset_checker_counts,
)

# The wheel logs at debug level to stdout by default; a library keeps quiet unless asked
# (``ou.setLogLevel(ou.LOG_INFO)`` brings OMPL's messages back).
ou.setLogLevel(ou.LOG_WARN)


def make_ompl_planner(
    planner: str,
    si: ob.SpaceInformation,
    grid: GridMap | np.ndarray,
    /,
    *,
    display_name: str | None = None,
    **params: Any,
) -> ob.Planner:
    """An OMPL planner for any registry name: a grid planner or an OMPL baseline.

    Parameters
    ----------
    planner : str
        A grid planner (``planners.PLANNERS``) or a baseline (``ompl-rrtstar``, ``ompl-prm``, …).
    si : ob.SpaceInformation
        From :func:`make_setup` (or, for a planner over the robot's pose such as
        ``ompl-rrtstar-se2``, :func:`make_pose_setup`).
    grid : GridMap or ndarray of bool
        The map (the grid planners search it; the baselines use ``si``'s checkers).
    display_name : str, optional
        The name OMPL records the planner's runs under (default: the grid planner's registry
        name, or OMPL's own class name for a baseline).
    **params
        The planner's parameters.
    """
    if planner_spec(planner).grid:
        return GridPlanner(si, grid, planner, display_name=display_name, **params)
    baseline = make_baseline(planner, si, params)
    if display_name:
        baseline.setName(display_name)
    return baseline


__all__ = [
    "CheckerCounts",
    "GridMotionValidator",
    "GridPlanner",
    "GridValidityChecker",
    "checker_counts",
    "make_ompl_planner",
    "make_pose_setup",
    "make_setup",
    "reset_checker_counts",
]
