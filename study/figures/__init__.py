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

from study.figures.ablation import ablation_figure
from study.figures.convergence import convergence_figure
from study.figures.distributions import box_figure, ecdf_figure
from study.figures.layout import save_figure
from study.figures.maps import (
    comparison_figure,
    draw_map,
    paths_figure,
    safety_figure,
    search_figure,
)
from study.figures.pareto import pareto_figure, robot_figure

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
