"""OMPL's own planners under registry names, as data: names, parameters and guarantees.

Listing, checking and configuring them needs no OMPL: the classes that build them are named
here and made by :mod:`planners.ompl.baselines`, the only part that imports OMPL. Each one
runs with the problem's exact grid validity checker and motion validator (set by
:func:`planners.ompl.make_setup`) and, where it optimises, the path-length objective set there.
Parameters: ``range`` (the longest motion a tree planner adds, in cells; 0 keeps OMPL's default,
a fraction of the space's extent) and, for the roadmap and FMT planners, nothing else yet.

The ``…-se2`` planners plan the robot's body itself: its pose in SE(2), checked against the
footprint along the motion its drive makes (:mod:`study.robot.se2`; a differential drive turns
on the spot and drives straight, a car-like one drives Reeds–Shepp curves of its least turning
radius ``min_turning_radius_m``). They need an experiment whose robot has a footprint
(:attr:`BaselineSpec.needs_footprint`). ``min_turning_radius_m`` and ``turn_weight_m`` (the
objective's metres per radian turned on the spot) make the problem they plan in, not the
planner: :func:`study.robot.se2.make_body_setup` takes them, and a unit makes one problem for
each pair of values among its configurations. PRM and PRM* are not among them: with the goal offered
at several headings, PRM's solution thread asks the Python checker about goal states while the
planning thread, holding the interpreter, waits for the roadmap's lock (a deadlock, seen).

>>> BASELINES["ompl-rrtstar"].resolve({"range": "2"})
{'range': 2.0}
>>> BASELINES["ompl-rrtstar"].anytime, BASELINES["ompl-rrtconnect"].anytime
(True, False)
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from planners.params import ParamSpec, PlannerParams

RANGE = ParamSpec(
    "range",
    float,
    0.0,
    "longest motion added to the tree, in cells (0: OMPL's default)",
    bounds=(0.0, None),
    map_length="cells",
)


@dataclass(frozen=True)
class BaselineSpec(PlannerParams):
    """An OMPL planner class under a registry name, with the interface of
    :class:`planners.registry.PlannerSpec` (``params``, ``resolve``, ``is_optimal``; the first
    two from :class:`planners.params.PlannerParams`).

    Parameters
    ----------
    name : str
        The registry name (``ompl-rrtstar``).
    summary : str
        One line for listings.
    ompl_class : str
        The class in ``ompl.geometric`` that runs it.
    params : tuple of ParamSpec
        Every parameter the planner accepts.
    optimising : bool
        Whether it improves its path towards the optimum (asymptotically; never a guarantee
        at a finite time).
    anytime : bool
        Whether it goes on improving until the time limit (a run costs the whole limit).
    needs_footprint : bool
        Whether it plans the robot's pose against its footprint, so that it runs only for a
        robot with one.
    """

    # A baseline samples the continuous space; it does not search the grid's graph.
    grid: ClassVar[bool] = False

    name: str
    summary: str
    ompl_class: str
    params: tuple[ParamSpec, ...] = ()
    optimising: bool = False
    anytime: bool = False
    needs_footprint: bool = False

    def is_optimal(self, params: Mapping[str, Any]) -> bool:
        """Never: a sampling planner stops with a path of unknown quality, at best
        asymptotically optimal."""
        return False


TURNING_RADIUS = ParamSpec(
    "min_turning_radius_m",
    float,
    0.5,
    "a car-like robot's least turning radius in metres (not used for a differential drive)",
    bounds=(1e-3, None),
    map_length="m",
)

TURN_WEIGHT = ParamSpec(
    "turn_weight_m",
    float,
    0.0,
    "metres of path one radian of turning on the spot costs in the objective of a differential "
    "drive (0: path length alone, in C++; more: a Python objective, fewer iterations)",
    bounds=(0.0, None),
)

# What the planners over the robot's pose accept.
POSE_PARAMS = (RANGE, TURNING_RADIUS, TURN_WEIGHT)

BASELINES: dict[str, BaselineSpec] = {
    b.name: b
    for b in (
        BaselineSpec("ompl-rrt", "OMPL RRT", "RRT", (RANGE,)),
        BaselineSpec("ompl-rrtconnect", "OMPL RRT-Connect", "RRTConnect", (RANGE,)),
        BaselineSpec("ompl-rrtstar", "OMPL RRT* (path length)", "RRTstar", (RANGE,), True, True),
        BaselineSpec(
            "ompl-informed-rrtstar",
            "OMPL Informed RRT*",
            "InformedRRTstar",
            (RANGE,),
            True,
            True,
        ),
        BaselineSpec("ompl-bitstar", "OMPL BIT*", "BITstar", (), True, True),
        BaselineSpec("ompl-prm", "OMPL PRM", "PRM", (), True, True),
        BaselineSpec("ompl-prmstar", "OMPL PRM*", "PRMstar", (), True, True),
        BaselineSpec("ompl-fmt", "OMPL FMT*", "FMT", (), True),
        BaselineSpec("ompl-kpiece1", "OMPL KPIECE1", "KPIECE1", (RANGE,)),
        BaselineSpec(
            "ompl-rrtconnect-se2",
            "OMPL RRT-Connect over the body's pose (SE(2), footprint)",
            "RRTConnect",
            POSE_PARAMS,
            needs_footprint=True,
        ),
        BaselineSpec(
            "ompl-rrtstar-se2",
            "OMPL RRT* over the body's pose (SE(2), footprint; path length)",
            "RRTstar",
            POSE_PARAMS,
            True,
            True,
            needs_footprint=True,
        ),
        BaselineSpec(
            "ompl-bitstar-se2",
            "OMPL BIT* over the body's pose (SE(2), footprint; path length)",
            "BITstar",
            (TURNING_RADIUS, TURN_WEIGHT),
            True,
            True,
            needs_footprint=True,
        ),
    )
}
