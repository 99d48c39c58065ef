"""The exception types of the planner layer.

Each message names the offending value and, where there is a choice, lists the valid ones, so
that the command line can print it as a single line.
"""

from __future__ import annotations


class PlannerConfigError(ValueError):
    """An unknown planner or parameter name, or a parameter value outside its allowed set."""


class QueryError(ValueError):
    """A start or goal that is not a free cell of the map (off the map, blocked, not integral)."""


class PathValidationError(ValueError):
    """A path that is not a legal path of the movement model on the map, or whose cost is wrong."""
