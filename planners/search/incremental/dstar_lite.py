"""D* Lite (Koenig & Likhachev 2002), optimised version: a backward search from the goal, so that
the start — the robot's cell — can move along the path between searches while the search
state is kept, and map changes are repaired on the next search.

When the robot moves from ``s`` to ``s'``, every key already on the open list was computed with
the heuristic to ``s``; by the triangle inequality of a consistent heuristic it exceeds its
value with ``s'`` by at most ``h(s, s')``. Adding ``h(s, s')`` to the key modifier ``k_m``
of every key computed from then on keeps the old keys lower bounds of the new ones, so the
open list need not be reordered; a node taken first with a key below its current one is just
requeued. ``k_m`` grows at each move (the paper adds it at the next map change, for the same
effect: a move alone never changes a consistent search's answer).

>>> import numpy as np
>>> from planners.grid.problem import make_problem
>>> from planners.kernels.state import UNLIMITED, FOUND
>>> grid = np.zeros((5, 7), dtype=bool)
>>> engine = DStarLiteEngine(make_problem(grid, (0, 2), (6, 2), "8"))
>>> engine.advance(UNLIMITED) == FOUND, engine.route()[2]
(True, 6.0)
>>> engine.move_start((1, 2))
>>> engine.change_cells(blocked=[(3, y) for y in range(4)])
4
>>> engine.advance(UNLIMITED) == FOUND, round(engine.route()[2], 4)
(True, 7.2426)
"""

from __future__ import annotations

from dataclasses import replace

from planners.errors import QueryError
from planners.kernels.heuristic import heuristic
from planners.search.incremental.engine import IncrementalSearch


class DStarLiteEngine(IncrementalSearch):
    """A resumable D* Lite search of one query that takes map changes and robot moves
    (:class:`planners.kernels.engine.MovingStartEngine`)."""

    forward = False
    planner = "D* Lite"

    def move_start(self, cell: tuple[int, int]) -> None:
        """Put the robot on the free cell ``cell``: the route is then planned from there.

        Any free cell is accepted; the search repairs least when it is the next cell of the
        route. A blocked cell is refused (one-line :class:`planners.QueryError`).
        """
        new = int(self._indices([cell], "the robot's")[0])
        if not self._free[new]:
            raise QueryError(f"cannot move the robot to {tuple(cell)}: the cell is blocked")
        old = self.problem.start
        if new == old:
            return
        wp = self.problem.padded_width
        self._km += heuristic(
            self.problem.moves.heuristic, old % wp, old // wp, new % wp, new // wp
        )
        self._begin_repair()
        self.problem = replace(self.problem, free=self._view, start=new)
