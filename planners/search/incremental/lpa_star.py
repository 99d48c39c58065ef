"""Lifelong Planning A* (Koenig, Likhachev & Furcy 2004; the form of Koenig & Likhachev 2002):
a forward search from the start to the goal that, after the map changes, repairs only the part
of its search the change affects. The start and goal are fixed; a robot that moves needs
D* Lite (:mod:`planners.search.incremental.dstar_lite`).

>>> import numpy as np
>>> from planners.grid.problem import make_problem
>>> from planners.kernels.state import UNLIMITED, FOUND
>>> grid = np.zeros((5, 7), dtype=bool)
>>> engine = LPAStarEngine(make_problem(grid, (0, 2), (6, 2), "8"))
>>> engine.advance(UNLIMITED) == FOUND, engine.route()[2]
(True, 6.0)
>>> engine.change_cells(blocked=[(3, y) for y in range(4)])
4
>>> engine.advance(UNLIMITED) == FOUND, round(engine.route()[2], 4)
(True, 7.6569)
"""

from __future__ import annotations

from planners.search.incremental.engine import IncrementalSearch


class LPAStarEngine(IncrementalSearch):
    """A resumable LPA* search of one query that takes map changes
    (:class:`planners.kernels.engine.IncrementalEngine`)."""

    forward = True
    planner = "LPA*"
