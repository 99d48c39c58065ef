"""An OMPL problem for a grid query: state space, exact validity checking, start and goal.

States live in ``ob.RealVectorStateSpace(2)`` in *cell units*, the same frame as everywhere in
the project: cell ``(x, y)`` is the square ``[x, x + 1) × [y, y + 1)``, so the space's bounds
are ``[0, W] × [0, H]`` and a grid cell's state is its centre ``(x + 0.5, y + 0.5)``. Metres are
cells × ``resolution_m``.

Validity is exact on the grid. A state is valid when it lies in a free cell. A motion is valid
when the straight segment meets only free cells (:func:`planners.traversal.segment_is_free`,
with the movement model's corner rule); OMPL's default discrete motion checking would let
segments cross thin walls and clip corners (at the default resolution 26 of 100 crossings of
a one-cell wall pass as valid). The checker also implements
``clearance()``, from the exact clearance of :mod:`planners.clearance`.

Objects follow the OMPL 2.0.1 binding's rules: no ``SpaceInformation`` is stored on a checker
(the arrays it needs are captured instead), and every state comes from ``si.allocState()`` and
is never freed by hand.
"""

from __future__ import annotations

import numpy as np
from ompl import base as ob
from ompl import geometric as og

from maps.grid import GridMap
from planners.clearance import clearances
from planners.errors import QueryError
from planners.problem import Cell, occupancy_of
from planners.traversal import segment_is_free


class GridValidityChecker(ob.StateValidityChecker):
    """Valid: the state lies in a free cell of the map; ``clearance()`` is the exact distance
    to the nearest blocked cell (the map's edge counts as blocked)."""

    def __init__(self, si: ob.SpaceInformation, occupancy: np.ndarray) -> None:
        super().__init__(si)
        self._occupancy = np.ascontiguousarray(occupancy, dtype=np.bool_)
        self._rows = self._occupancy.tolist()  # list lookups are faster than numpy scalars here
        self._h, self._w = self._occupancy.shape

    def isValid(self, state, *args) -> bool:
        x, y = state[0], state[1]
        return 0.0 <= x < self._w and 0.0 <= y < self._h and not self._rows[int(y)][int(x)]

    def clearance(self, state, *args) -> float:
        point = np.array([[state[0], state[1]]], dtype=np.float64)
        return float(clearances(self._occupancy, point)[0])


class GridMotionValidator(ob.MotionValidator):
    """Exact motion checking: the segment between two states meets only free cells."""

    def __init__(
        self, si: ob.SpaceInformation, occupancy: np.ndarray, corner_cutting: bool
    ) -> None:
        super().__init__(si)
        self._occupancy = np.ascontiguousarray(occupancy, dtype=np.bool_)
        self._corner_cutting = bool(corner_cutting)

    def checkMotion(self, s1, s2, *args) -> bool:
        return bool(
            segment_is_free(self._occupancy, s1[0], s1[1], s2[0], s2[1], self._corner_cutting)
        )


def make_setup(
    grid: GridMap | np.ndarray, start: Cell, goal: Cell, *, movement: str = "8"
) -> og.SimpleSetup:
    """A ``SimpleSetup`` for the query ``start`` → ``goal`` (cells ``(x, y)``) on ``grid``.

    The space is 2-D in cell units with bounds ``[0, W] × [0, H]``; the validity checker, the
    exact motion validator and a path-length objective are set, and start and goal are the
    cells' centres.

    Parameters
    ----------
    grid : GridMap or ndarray of bool
        The map (``True`` = blocked).
    start, goal : tuple of int
        Free cells.
    movement : str
        The movement model whose corner rule the motion validator applies.

    Examples
    --------
    >>> import numpy as np
    >>> ss = make_setup(np.zeros((4, 6), bool), (0, 0), (5, 3))
    >>> ss.getSpaceInformation().getStateDimension()
    2
    """
    occupancy = occupancy_of(grid)
    for what, (x, y) in (("start", start), ("goal", goal)):
        h, w = occupancy.shape
        if not (0 <= x < w and 0 <= y < h) or occupancy[y, x]:
            raise QueryError(f"{what} ({x}, {y}) is not a free cell of the {w}x{h} map")
    h, w = occupancy.shape
    space = ob.RealVectorStateSpace(2)
    bounds = ob.RealVectorBounds(2)
    bounds.setLow(0, 0.0)
    bounds.setHigh(0, float(w))
    bounds.setLow(1, 0.0)
    bounds.setHigh(1, float(h))
    space.setBounds(bounds)
    ss = og.SimpleSetup(space)
    si = ss.getSpaceInformation()
    ss.setStateValidityChecker(GridValidityChecker(si, occupancy))
    si.setMotionValidator(GridMotionValidator(si, occupancy, movement == "8-corner-cutting"))
    s, g = si.allocState(), si.allocState()
    s[0], s[1] = start[0] + 0.5, start[1] + 0.5
    g[0], g[1] = goal[0] + 0.5, goal[1] + 0.5
    ss.setStartAndGoalStates(s, g)
    # Path length is what the optimising baselines (RRT*, PRM*, BIT* ...) minimise; a C++
    # objective, because a Python objective deadlocks PRM: the main thread holds the GIL while
    # it waits for the graph's mutex, which PRM's thread holds while it calls the objective.
    ss.setOptimizationObjective(ob.PathLengthOptimizationObjective(si))
    return ss
