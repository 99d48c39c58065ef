"""Incremental searches: LPA* and D* Lite (Koenig & Likhachev 2002) on A*'s graph, which keep
their search across map changes (and, for D* Lite, robot moves) and repair it instead of
searching again. :mod:`~planners.search.incremental.protocol` states what they add to the
engine interface and the rules they keep.
"""

from planners.search.incremental.dstar_lite import DStarLiteEngine
from planners.search.incremental.lpa_star import LPAStarEngine
from planners.search.incremental.protocol import IncrementalEngine, MovingStartEngine

__all__ = ["DStarLiteEngine", "IncrementalEngine", "LPAStarEngine", "MovingStartEngine"]
