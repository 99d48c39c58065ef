"""One lookup for every planner name: the grid planners and OMPL's, with one interface.

>>> planner_spec("jps").grid, planner_spec("ompl-prm").grid
(True, False)
>>> planner_spec("ompl-prm").param_names, "movement" in planner_spec("astar").param_names
((), True)
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from planners.baselines import BASELINES, BaselineSpec
from planners.errors import PlannerConfigError
from planners.registry import PLANNERS, PlannerSpec

AnySpec = PlannerSpec | BaselineSpec


def planner_names() -> list[str]:
    """Every planner name: the grid planners, then OMPL's."""
    return [*PLANNERS, *BASELINES]


def planner_spec(name: str) -> AnySpec:
    """The spec of any planner, or ``PlannerConfigError`` listing the valid names."""
    spec = (PLANNERS.get(name) or BASELINES.get(name)) if isinstance(name, str) else None
    if spec is None:
        raise PlannerConfigError(
            f"unknown planner {name!r}; valid planners: {', '.join(planner_names())}"
        )
    return spec


def grid_planner_spec(name: str) -> PlannerSpec:
    """The spec of a planner that searches the grid's graph (what :func:`planners.solve` runs),
    or ``PlannerConfigError``: for one of OMPL's planners, that it plans through
    :mod:`planners.ompl`; for an unknown name, the valid names.

    >>> grid_planner_spec("ompl-prm")
    Traceback (most recent call last):
    ...
    planners.errors.PlannerConfigError: planner 'ompl-prm' is OMPL's PRM: it plans through ...
    """
    spec = planner_spec(name)
    if not spec.grid:
        raise PlannerConfigError(
            f"planner {name!r} is OMPL's {spec.ompl_class}: it plans through planners.ompl (as "
            f"the study runs it), not planners.solve; grid planners: {', '.join(PLANNERS)}"
        )
    return spec


def with_movement(name: str, params: Mapping[str, Any], movement: str) -> dict[str, Any]:
    """The parameters of planner ``name`` when it searches with ``movement``.

    The one place where a study's movement model reaches its planners: set where the planner
    has the parameter (a grid planner), and a different value refused, because planners
    compared on different graphs are not comparable.

    >>> with_movement("astar", {}, "4"), with_movement("ompl-prm", {}, "4")
    ({'movement': '4'}, {})
    """
    result = dict(params)
    if "movement" not in planner_spec(name).param_names:
        return result
    given = result.setdefault("movement", movement)
    if given != movement:
        raise PlannerConfigError(
            f"movement {given!r} differs from the study's {movement!r}: every planner "
            "of a benchmark searches the same graph"
        )
    return result
