"""OMPL's own planners, built: the OMPL side of :mod:`planners.baselines`.

>>> import numpy as np
>>> from planners.ompl import make_setup
>>> ss = make_setup(np.zeros((4, 4), dtype=bool), (0, 0), (3, 3))
>>> make_baseline("ompl-rrtconnect", ss.getSpaceInformation(), {"range": 2}).getRange()
2.0
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

from ompl import base as ob
from ompl import geometric as og

from planners.baselines import BASELINES
from planners.errors import PlannerConfigError

# Planners that are not classes of ompl.geometric, by registry name: a planner written in
# Python (the tests' misbehaving ones) is registered here and, as data, in BASELINES.
FACTORIES: dict[str, Callable[[ob.SpaceInformation], ob.Planner]] = {}


def make_baseline(name: str, si: ob.SpaceInformation, params: Mapping[str, Any]) -> ob.Planner:
    """A new OMPL planner for the baseline ``name`` with ``params`` (checked and converted by
    :meth:`planners.baselines.BaselineSpec.resolve`)."""
    spec = BASELINES[name]
    values = spec.resolve(params)
    if spec.needs_footprint and not isinstance(si.getStateSpace(), ob.SE2StateSpace):
        raise PlannerConfigError(
            f"planner {name!r} plans the robot's pose: it needs a setup over SE(2) with the "
            "robot's footprint (study.robot.se2.make_body_setup), not this "
            f"{si.getStateSpace().getName()} one"
        )
    factory = FACTORIES.get(name) or getattr(og, spec.ompl_class)
    planner = factory(si)
    if values.get("range"):
        planner.setRange(values["range"])
    return planner
