"""OMPL's own planners under registry names, so that an experiment lists planners uniformly.

Each baseline runs with the problem's exact grid validity checker and motion validator (set by
:func:`planners.ompl.make_setup`) and, where it optimises, the path-length objective set there.
Parameters are declared as data like the grid planners': ``range`` (the longest motion a tree
planner adds, in cells; 0 keeps OMPL's default, a fraction of the space's extent) and, for the
roadmap and FMT planners, nothing else yet.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from ompl import base as ob
from ompl import geometric as og

from planners.errors import PlannerConfigError
from planners.registry import ParamSpec

RANGE = ParamSpec(
    "range",
    float,
    0.0,
    "longest motion added to the tree, in cells (0: OMPL's default)",
    bounds=(0.0, None),
)


@dataclass(frozen=True)
class Baseline:
    """An OMPL planner class under a registry name."""

    name: str
    summary: str
    factory: Callable[[ob.SpaceInformation], ob.Planner]
    params: tuple[ParamSpec, ...] = ()
    optimising: bool = False
    # Whether the planner goes on improving until the time limit (a run costs the whole limit).
    anytime: bool = False

    def resolve(self, params: Mapping[str, Any]) -> dict[str, Any]:
        """Every parameter's value, defaults filled in (unknown names or bad values:
        ``PlannerConfigError``)."""
        known = {p.name: p for p in self.params}
        unknown = sorted(set(params) - set(known))
        if unknown:
            valid = ", ".join(known) or "none"
            raise PlannerConfigError(
                f"planner {self.name!r} has no parameter {', '.join(map(repr, unknown))}; "
                f"valid parameters: {valid}"
            )
        return {name: spec.coerce(params.get(name, spec.default)) for name, spec in known.items()}

    def make(self, si: ob.SpaceInformation, params: Mapping[str, Any]) -> ob.Planner:
        """A new planner with ``params`` (see :meth:`resolve`)."""
        values = self.resolve(params)
        planner = self.factory(si)
        if values.get("range"):
            planner.setRange(values["range"])
        return planner


BASELINES: dict[str, Baseline] = {
    b.name: b
    for b in (
        Baseline("ompl-rrt", "OMPL RRT", og.RRT, (RANGE,)),
        Baseline("ompl-rrtconnect", "OMPL RRT-Connect", og.RRTConnect, (RANGE,)),
        Baseline("ompl-rrtstar", "OMPL RRT* (path length)", og.RRTstar, (RANGE,), True, True),
        Baseline(
            "ompl-informed-rrtstar", "OMPL Informed RRT*", og.InformedRRTstar, (RANGE,), True, True
        ),
        Baseline("ompl-bitstar", "OMPL BIT*", og.BITstar, (), True, True),
        Baseline("ompl-prm", "OMPL PRM", og.PRM, (), True, True),
        Baseline("ompl-prmstar", "OMPL PRM*", og.PRMstar, (), True, True),
        Baseline("ompl-fmt", "OMPL FMT*", og.FMT, (), True),
        Baseline("ompl-kpiece1", "OMPL KPIECE1", og.KPIECE1, (RANGE,)),
    )
}
