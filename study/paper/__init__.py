"""The paper's published numbers, quoted for comparison (never used as results).

Cao, Xu, Yao and Zhi, "An Improved Hybrid A* Algorithm of Path Planning for Hotel Service
Robot", Table II and section III.B (MATLAB 2016b on an Intel Core i5-4210H).
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class TableIIRow:
    """One row of the paper's Table II: traditional A* against the improved hybrid A*."""

    map_name: str
    time_s: tuple[float, float]
    nodes: tuple[int, int]
    length: tuple[float, float]


# (traditional, improved) for each quantity, exactly as printed in Table II.
TABLE_II = (
    TableIIRow("paper-10x10", (0.082, 0.027), (61, 12), (14.5, 23.1)),
    TableIIRow("paper-20x20", (0.198, 0.046), (139, 33), (28.6, 29.9)),
    TableIIRow("paper-50x50", (1.211, 0.065), (787, 42), (82.7, 87.0)),
)

# The reductions the abstract states, in percent, for 10x10, 20x20 and 50x50.
CLAIMED_TIME_REDUCTION_PCT = (67, 77, 95)
CLAIMED_NODE_REDUCTION_PCT = (80, 76, 95)

# The paper experiment's configurations that the paper's tables, claims and figures compare.
TRADITIONAL = "astar"


IMPROVED = "improved-hybrid-astar"


UNSMOOTHED = "hybrid-no-smoothing"


PAPER_QUERY = "paper"


# The improved method with one component switched off (configurations of the paper experiment).
ABLATIONS = {
    "hybrid-no-bidirectional": "without bidirectional search",
    "hybrid-no-jps": "without JPS",
    "hybrid-no-safety": "without the security matrix",
    "hybrid-no-smoothing": "without the spline",
}
# The improved method under another reading of a rule the paper leaves open.
READINGS = {
    "hybrid-edge-free": "the map's edge as free space in the security matrix",
    "hybrid-meeting-bound-stop": "the meeting-bound stop instead of the first meeting",
    "hybrid-safety-reject": "cells inside the safety distance rejected, not penalised",
}
