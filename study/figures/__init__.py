"""The study's figures: pure functions from result tables (and a map) to a matplotlib Figure.

The map figures follow the paper's conventions (Cao et al., Figs. 1–4 and 7–9): free cells
white, obstacles black, searched nodes pink, the planned path a green line, start and goal
marked, and in the safety figures the unsafe path nodes marked "X". The map is drawn as the
picture of the grid: cell ``(x, y)`` is the square ``[x, x + 1) × [y, y + 1)`` with row 0 at the
top, exactly as ``GridMap.occupancy`` and Moving AI lay it out.

Inputs are the results folder's tables (see `study.results`): the runs table, one row per run,
and the paths table, one row per (unit, planner configuration) with the first run's path
(``points_x``, ``points_y``, cell units) and, for grid planners, the cells it took off an open
list (``expanded_x``, ``expanded_y``). No function here runs a planner.

Every function builds a `matplotlib.figure.Figure` directly and never touches pyplot or
matplotlib's global settings, so figures can be made in any thread or process, under any
backend; `save_figure` writes them. Sizes are those of a two-column paper (`style.COLUMN_IN` for
one column, `style.PAGE_IN` for the full width), with fonts of 7–8 pt.
"""

import importlib

# Each name loads its module on first use, so that a command that needs one figure module
# (``study solve --png`` needs only the map pictures) does not import the statistics behind
# the others.
_MODULES = {
    "ablation_figure": "ablation",
    "box_figure": "distributions",
    "comparison_figure": "maps",
    "convergence_figure": "convergence",
    "draw_map": "maps",
    "ecdf_figure": "distributions",
    "pareto_figure": "pareto",
    "paths_figure": "maps",
    "robot_figure": "pareto",
    "safety_figure": "maps",
    "save_figure": "layout",
    "search_figure": "maps",
}


def __getattr__(name: str):
    if name not in _MODULES:
        raise AttributeError(f"module 'study.figures' has no attribute {name!r}")
    value = getattr(importlib.import_module(f"study.figures.{_MODULES[name]}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(__all__)


__all__ = [
    "ablation_figure",
    "box_figure",
    "comparison_figure",
    "convergence_figure",
    "draw_map",
    "ecdf_figure",
    "pareto_figure",
    "paths_figure",
    "robot_figure",
    "safety_figure",
    "save_figure",
    "search_figure",
]
