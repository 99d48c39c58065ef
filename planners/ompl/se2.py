"""An OMPL problem over the robot's pose: SE(2) (or a car's Reeds–Shepp / Dubins space), with
validity and motion checks that the caller supplies as plain functions.

This module knows nothing of a robot's body: the caller (:mod:`study.robot.se2`) passes two
functions of poses in the same frame as :func:`planners.ompl.make_setup`'s states — cell
units, ``x`` the column, ``y`` the row from the top — with the heading ``yaw`` in that frame
(``atan2(dy, dx)`` of cell steps):

* ``pose_free(x, y, yaw) -> bool``: the body at that pose meets no blocked cell;
* ``motion_free(x1, y1, yaw1, x2, y2, yaw2) -> bool``: the robot's motion from the one pose to
  the other meets none.

The checkers count and time their calls exactly as :func:`planners.ompl.make_setup`'s do
(they are subclasses), so :func:`planners.ompl.checker_counts`,
:func:`planners.ompl.reset_checker_counts`, :func:`planners.ompl.setup.run_check_counts` and
:func:`planners.ompl.setup.watch_best_cost` work on this setup too; ``cells examined`` stays 0
(a pose's check is not a walk through cells).

**Distance and objective.** In ``"se2"`` the heading's weight in OMPL's SE(2) distance is 0:
the distance between two poses is the distance their centres are apart, in cells, and the
C++ path-length objective is the length the centre travels. That is exactly the length of a
differential drive's motion between the poses (it turns on the spot, which travels nothing,
and drives straight), so every cost a planner adds up is a true path length, comparable with
the grid planners' and the R² baselines'; the turning is measured afterwards, by the body's
columns. (OMPL's default weight, 0.5 per radian of heading, would make a planner trade length
for turning by a rule the study measures nowhere.) A pseudometric (two headings at one point
are 0 apart) still satisfies the triangle inequality the nearest-neighbour structures need.
In ``"reeds-shepp"`` and ``"dubins"`` the distance is OMPL's own, the length of the shortest
curve of the given turning radius, which is the path a car drives.

**Turning in the objective.** With ``turn_weight`` > 0 (``"se2"`` only) the objective is the
length plus ``turn_weight`` cells per radian the robot turns on the spot, as the caller's
``motion_turn(x1, y1, yaw1, x2, y2, yaw2)`` counts it (:class:`LengthAndTurnObjective`; in
Python, so a planner makes fewer iterations in its time, and never for PRM: a Python objective
deadlocks it). Path length alone leaves the headings of a path's poses to chance, and the
robot turns to each of them on the way.

**Headings of the query.** A query gives cells, not headings, and the grid planners' paths
start and end facing along their first and last pieces. Here the start and the goal are each
their cell's centre at every one of ``headings`` evenly spaced headings at which the body fits
(several start states, and an ``ob.GoalStates``): the planner chooses.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from maps.grid import GridMap
from planners.errors import QueryError
from planners.grid.problem import Cell, occupancy_of
from planners.ompl.setup import GridMotionValidator, GridValidityChecker, _clock, _Shared

PoseFree = Callable[[float, float, float], bool]
MotionFree = Callable[[float, float, float, float, float, float], bool]
MotionTurn = Callable[[float, float, float, float, float, float], float]

SPACES = ("se2", "reeds-shepp", "dubins")
"""The pose spaces: a differential drive's SE(2), a car that may reverse, one that may not."""

DEFAULT_HEADINGS = 8
"""How many evenly spaced headings the start and the goal are offered at."""


class _Point:
    """A pose's position as the R² checker reads a state (``state[0]``, ``state[1]``)."""

    __slots__ = ("xy",)

    def __init__(self, state) -> None:
        self.xy = (state.getX(), state.getY())

    def __getitem__(self, index: int) -> float:
        return self.xy[index]


class PoseValidityChecker(GridValidityChecker):
    """Valid: ``pose_free(x, y, yaw)``; ``clearance()`` is the centre's exact distance to the
    nearest blocked cell, in cells, as :class:`planners.ompl.GridValidityChecker`'s."""

    def __init__(
        self,
        si: ob.SpaceInformation,
        occupancy: np.ndarray,
        pose_free: PoseFree,
        shared: _Shared | None = None,
    ) -> None:
        super().__init__(si, occupancy, shared)
        self._pose_free = pose_free

    def isValid(self, state, *args) -> bool:
        t0 = _clock()
        tally = self._tally
        valid = bool(self._pose_free(state.getX(), state.getY(), state.getYaw()))
        tally.checks += 1
        t1 = _clock()
        tally.time_s += t1 - t0
        if t1 >= tally.due:  # outside the check's own time
            tally.shared.poll(t1)
        return valid

    def clearance(self, state, *args) -> float:
        return super().clearance(_Point(state))


class PoseMotionValidator(GridMotionValidator):
    """Valid: ``motion_free(x1, y1, yaw1, x2, y2, yaw2)``, counted and timed as
    :class:`planners.ompl.GridMotionValidator`'s checks (``cells examined`` stays 0)."""

    def __init__(
        self,
        si: ob.SpaceInformation,
        occupancy: np.ndarray,
        motion_free: MotionFree,
        shared: _Shared | None = None,
    ) -> None:
        super().__init__(si, occupancy, False, shared)
        self._motion_free = motion_free

    def checkMotion(self, s1, s2, *args) -> bool:
        t0 = _clock()
        tally = self._tally
        valid = bool(
            self._motion_free(s1.getX(), s1.getY(), s1.getYaw(), s2.getX(), s2.getY(), s2.getYaw())
        )
        tally.checks += 1
        tally.valid += valid
        t1 = _clock()
        tally.time_s += t1 - t0
        if t1 >= tally.due:  # outside the check's own time
            tally.shared.poll(t1)
        return valid


class LengthAndTurnObjective(ob.OptimizationObjective):
    """The length the centre travels plus ``turn_weight`` (cells per radian) times the turning
    on the spot ``motion_turn`` counts; its heuristic, the length alone, never overestimates.

    A subclass of ``ob.OptimizationObjective`` with both costs in Python: the 2.0.1 binding
    ignores a ``StateCostIntegralObjective`` subclass's overrides.
    """

    def __init__(self, si: ob.SpaceInformation, turn_weight: float, motion_turn: MotionTurn):
        super().__init__(si)
        self._weight = float(turn_weight)
        self._turn = motion_turn

    def stateCost(self, state) -> ob.Cost:
        return ob.Cost(0.0)

    def motionCost(self, s1, s2) -> ob.Cost:
        x1, y1, yaw1 = s1.getX(), s1.getY(), s1.getYaw()
        x2, y2, yaw2 = s2.getX(), s2.getY(), s2.getYaw()
        turn = self._turn(x1, y1, yaw1, x2, y2, yaw2)
        return ob.Cost(math.hypot(x2 - x1, y2 - y1) + self._weight * turn)

    def motionCostHeuristic(self, s1, s2) -> ob.Cost:
        return ob.Cost(math.hypot(s2.getX() - s1.getX(), s2.getY() - s1.getY()))


def pose_space(
    width: int, height: int, space: str = "se2", turning_radius_cells: float = 0.0
) -> ob.StateSpace:
    """The pose space over a ``width`` × ``height`` map in cell units (see the module
    docstring for its distance).

    >>> space = pose_space(8, 4)
    >>> space.getName().startswith("SE2"), space.getSubspaceWeight(1)
    (True, 0.0)
    """
    if space not in SPACES:
        raise ValueError(f"unknown pose space {space!r}; valid: {', '.join(SPACES)}")
    if space == "se2":
        made = ob.SE2StateSpace()
        made.setSubspaceWeight(1, 0.0)
    else:
        if not turning_radius_cells > 0:
            raise ValueError(
                f"a {space} space needs a turning radius > 0, got {turning_radius_cells!r}"
            )
        made = (ob.ReedsSheppStateSpace if space == "reeds-shepp" else ob.DubinsStateSpace)(
            float(turning_radius_cells)
        )
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, 0.0)
    bounds.setHigh(0, float(width))
    bounds.setLow(1, 0.0)
    bounds.setHigh(1, float(height))
    made.setBounds(bounds)
    return made


def make_pose_setup(
    grid: GridMap | np.ndarray,
    start: Cell,
    goal: Cell,
    *,
    pose_free: PoseFree,
    motion_free: MotionFree,
    space: str = "se2",
    turning_radius_cells: float = 0.0,
    headings: int = DEFAULT_HEADINGS,
    turn_weight: float = 0.0,
    motion_turn: MotionTurn | None = None,
) -> og.SimpleSetup:
    """A ``SimpleSetup`` for the query ``start`` → ``goal`` (cells ``(x, y)``) over the robot's
    pose.

    Parameters
    ----------
    grid : GridMap or ndarray of bool
        The map (``True`` = blocked).
    start, goal : tuple of int
        Free cells.
    pose_free, motion_free : callable
        The body's checks (module docstring).
    space : str
        One of :data:`SPACES`.
    turning_radius_cells : float
        The car's least turning radius, in cells (``"reeds-shepp"`` and ``"dubins"``).
    headings : int
        How many evenly spaced headings the start and the goal are offered at.
    turn_weight : float
        Cells of length per radian of turning on the spot in the objective (0: the C++
        path-length objective); only in ``"se2"``.
    motion_turn : callable, optional
        The turning on the spot of the motion between two poses (radians), with a turn weight.

    Returns
    -------
    og.SimpleSetup
        With the checkers, the start states and goal states at which the body fits (one at
        heading 0 where it fits at none, so that OMPL reports the start or goal invalid), and
        the objective (the C++ path length without a turn weight).

    Examples
    --------
    >>> ss = make_pose_setup(
    ...     np.zeros((4, 8), bool), (0, 0), (7, 3),
    ...     pose_free=lambda x, y, yaw: True, motion_free=lambda *pose: True, headings=4,
    ... )
    >>> ss.getProblemDefinition().getStartStateCount(), ss.getGoal().getStateCount()
    (4, 4)
    """
    occupancy = occupancy_of(grid)
    h, w = occupancy.shape
    for what, (x, y) in (("start", start), ("goal", goal)):
        if not (0 <= x < w and 0 <= y < h) or occupancy[y, x]:
            raise QueryError(f"{what} ({x}, {y}) is not a free cell of the {w}x{h} map")
    if not (isinstance(headings, int) and headings >= 1):
        raise ValueError(f"headings must be a whole number >= 1, got {headings!r}")
    ss = og.SimpleSetup(pose_space(w, h, space, turning_radius_cells))
    si = ss.getSpaceInformation()
    shared = _Shared()
    ss.setStateValidityChecker(PoseValidityChecker(si, occupancy, pose_free, shared))
    si.setMotionValidator(PoseMotionValidator(si, occupancy, motion_free, shared))
    yaws = [-math.pi + 2.0 * math.pi * k / headings for k in range(headings)]
    pdef = ss.getProblemDefinition()
    goals = ob.GoalStates(si)
    for (x, y), add in ((start, pdef.addStartState), (goal, goals.addState)):
        cx, cy = x + 0.5, y + 0.5
        fitting = [yaw for yaw in yaws if pose_free(cx, cy, yaw)] or [0.0]
        for yaw in fitting:
            state = si.allocState()  # never freed by hand; both calls copy it
            state.setX(cx)
            state.setY(cy)
            state.setYaw(yaw)
            add(state)
    ss.setGoal(goals)
    if turn_weight > 0:
        if space != "se2" or motion_turn is None:
            raise ValueError("a turn weight needs the se2 space and a motion_turn function")
        ss.setOptimizationObjective(LengthAndTurnObjective(si, turn_weight, motion_turn))
    else:
        # C++, as make_setup's: a Python objective deadlocks PRM and PRM*.
        ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    return ss
