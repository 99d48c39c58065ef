"""Incremental searches: LPA* and D* Lite (Koenig & Likhachev 2002) on A*'s graph, which keep
their search across map changes (and, for D* Lite, robot moves) and repair it instead of
searching again. :mod:`planners.kernels.engine` states what they add to the
engine interface and the rules they keep.

A repair is cheap when the change lies far from the search's root — near the robot for D* Lite
(rooted at the goal), near the goal for LPA* (rooted at the start) — and dear when it lies near
the root: every node whose distance ran through the changed cells is raised and lowered again,
and the repair can then expand more nodes than a fresh A* from the robot's cell would.
"""

from planners.search.incremental.dstar_lite import DStarLiteEngine
from planners.search.incremental.lpa_star import LPAStarEngine

__all__ = ["DStarLiteEngine", "LPAStarEngine"]
