"""The study's figures: pure functions from result tables (and a map) to a matplotlib Figure.

The map figures follow the paper's conventions (Cao et al., Figs. 1–4 and 7–9): free cells
white, obstacles black, searched nodes pink, the planned path a green line, start and goal
marked, and in the safety figures the unsafe path nodes marked "X". The map is drawn as the
picture of the grid: cell ``(x, y)`` is the square ``[x, x + 1) × [y, y + 1)`` with row 0 at the
top, exactly as ``GridMap.occupancy`` and Moving AI lay it out.

Inputs are the results folder's tables (see `study.storage`): the runs table, one row per run,
and the paths table, one row per (unit, planner configuration) with the first run's path
(``points_x``, ``points_y``, cell units) and, for grid planners, the cells it took off an open
list (``expanded_x``, ``expanded_y``). No function here runs a planner.

Every function builds a `matplotlib.figure.Figure` directly and never touches pyplot or
matplotlib's global settings, so figures can be made in any thread or process, under any
backend; `save_figure` writes them. Sizes are those of a two-column paper: `COLUMN_IN` for one
column, `PAGE_IN` for the full width, with fonts of 7–8 pt.
"""

from __future__ import annotations

import itertools
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pandas as pd
from matplotlib import cbook
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties
from matplotlib.lines import Line2D
from matplotlib.patches import Patch
from matplotlib.textpath import text_to_path
from matplotlib.ticker import FixedLocator, FuncFormatter, LogLocator, MaxNLocator, NullLocator

from maps.grid import GridMap
from planners.security import obstacle_influence
from study import stats

# The paper's colours, chosen once. The paper marks its start cell green too (Fig. 3), but here
# the path is green, so the start is blue to stay distinct from it.
FREE = "#ffffff"
OBSTACLE = "#000000"
SEARCHED = "#ff99cc"
PATH = "#00a000"
START = "#1f4fd8"
GOAL = "#e31a1c"
UNSAFE = "#ff7f00"
GRID_LINE = "#b4b4b4"
REFERENCE_LINE = "#666666"

# Distinct colours for many planners on one map or one plot; line styles repeat them.
PALETTE = (
    "#1f77b4",
    "#d62728",
    "#2ca02c",
    "#9467bd",
    "#ff7f0e",
    "#8c564b",
    "#e377c2",
    "#17becf",
    "#bcbd22",
    "#7f7f7f",
    "#393b79",
    "#637939",
)
LINE_STYLES = ("-", "--", ":", "-.")

COLUMN_IN = 3.5
PAGE_IN = 7.16
FONT_PT = 8.0
SMALL_PT = 7.0
TINY_PT = 6.0

# Grid lines separate the cells of maps up to this many cells a side; beyond, they would be
# denser than the pixels.
GRID_LINES_MAX_CELLS = 60
PNG_DPI = 150
BOX_HEIGHT = 0.6

# Margins of the panel figures in inches: title above, tick labels and axis label below, the
# gap between panels with their own y tick labels; a legend row.
PANEL_TOP_IN = 0.25
PANEL_BOTTOM_IN = 0.42
PANEL_RIGHT_IN = 0.12
PANEL_WSPACE_IN = 0.3
LEGEND_ROW_IN = 0.14
LEGEND_HANDLE_IN = 0.5  # a legend entry's line and the spaces around it

# The ablation's ratio axes reach at least this factor either side of 1.
MIN_RATIO_REACH = 1.3
# Log axes spanning at most this factor label their minor ticks at 2 and 5 as well.
MINOR_LABEL_MAX_SPAN = 20.0

# Margins of the map figures in inches: tick labels and axis label on the left and below (the
# legend below adds its rows), and the tallest a map panel may be.
MAP_LEFT_IN = 0.45
MAP_RIGHT_IN = 0.1
MAP_BOTTOM_IN = 0.4
MAP_MAX_HEIGHT_IN = 4.5
MAP_LEGEND_ROW_IN = 0.16

METRIC_LABELS: dict[str, str] = {
    "search_time_s": "search time (s)",
    "ompl_time_s": "planning time with OMPL (s)",
    "smoothing_time_s": "smoothing time (s)",
    "expanded_nodes": "searched nodes",
    "generated_nodes": "generated nodes",
    "length_cells": "path length (cells)",
    "length_m": "path length (m)",
    "min_clearance_cells": "minimum clearance (cells)",
    "mean_clearance_cells": "mean clearance (cells)",
    "min_clearance_m": "minimum clearance (m)",
    "unsafe_samples": "unsafe samples (count)",
    "safety_cost": "safety cost (Σ m·d)",
    "total_turning_rad": "total turning (rad)",
    "max_curvature": "maximum curvature (1/cell)",
}
"""Axis labels, with units, of the runs table's metric columns."""

Cells = np.ndarray  # shape (N, 2) of int: (x, y)


def draw_map(
    ax: Axes,
    grid: GridMap,
    *,
    expanded: Any = None,
    path: Any = None,
    start: tuple[int, int] | None = None,
    goal: tuple[int, int] | None = None,
    unsafe: Any = None,
    grid_lines: bool | None = None,
    legend: bool = True,
) -> list[Artist]:
    """Draw ``grid`` on ``ax`` in the paper's conventions, with a search and its path.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        The axes to draw on; its limits, aspect and y direction are set here.
    grid : GridMap
        The map: free cells white, blocked cells black, row 0 at the top.
    expanded : array_like of int, shape (N, 2), optional
        ``(x, y)`` cells searched (taken off an open list), filled pink.
    path : array_like of float, shape (N, 2), optional
        The path's vertices in cell units, drawn as a green polyline (a cell path's vertices are
        the cell centres, ``(x + 0.5, y + 0.5)``).
    start, goal : tuple of int, optional
        ``(x, y)`` cells, marked at their centres.
    unsafe : array_like of int, shape (N, 2), optional
        ``(x, y)`` cells marked "X" (path cells too close to an obstacle).
    grid_lines : bool, optional
        Grey lines between the cells; by default on maps of at most `GRID_LINES_MAX_CELLS`
        cells a side.
    legend : bool
        Put a legend of what is drawn below the map (figures with several maps pass False and
        make one legend of the returned handles).

    Returns
    -------
    list of matplotlib.artist.Artist
        Legend handles of what was drawn: obstacle, searched node, path, unsafe node, start,
        goal (those present).

    Raises
    ------
    ValueError
        If the path or a searched or unsafe cell lies off the map (a record drawn on the
        wrong map).

    Examples
    --------
    >>> from matplotlib.figure import Figure
    >>> ax = Figure().add_subplot()
    >>> grid = GridMap(np.eye(4, dtype=bool)[::-1])
    >>> handles = draw_map(ax, grid, path=[(0.5, 0.5), (2.5, 2.5)], start=(0, 0), goal=(2, 2))
    >>> [h.get_label() for h in handles]
    ['obstacle', 'path', 'start', 'goal']
    >>> ax.get_ylim()  # row 0 at the top
    (np.float64(4.0), np.float64(0.0))
    """
    h, w = grid.shape
    rgb = np.empty((h, w, 3), dtype=np.uint8)
    rgb[...] = _rgb8(FREE)
    rgb[grid.occupancy] = _rgb8(OBSTACLE)
    searched = _as_cells(expanded, grid, "searched")
    if searched is not None and len(searched):
        # Searched cells are free; a blocked one would be an error of the planner, shown black.
        hit = np.zeros((h, w), dtype=bool)
        hit[searched[:, 1], searched[:, 0]] = True
        rgb[hit & ~grid.occupancy] = _rgb8(SEARCHED)
    # extent puts cell (x, y) on [x, x + 1) × [y, y + 1) with y growing downwards.
    ax.imshow(rgb, extent=(0, w, h, 0), origin="upper", zorder=0)
    if grid_lines is None:
        grid_lines = max(h, w) <= GRID_LINES_MAX_CELLS
    if grid_lines:
        ax.add_collection(_grid_lines(h, w))
    handles: list[Any] = [Patch(facecolor=OBSTACLE, label="obstacle")]
    if searched is not None:
        handles.append(Patch(facecolor=SEARCHED, edgecolor=GRID_LINE, label="searched node"))
    points = _as_points(path)
    if points is not None and len(points):
        x, y = points.T
        if x.min() < 0 or y.min() < 0 or x.max() > w or y.max() > h:
            raise ValueError(f"the path leaves the {w} x {h} map {grid.name!r}")
        lw = 1.6 if max(h, w) <= GRID_LINES_MAX_CELLS else 1.1
        handles += ax.plot(*points.T, color=PATH, lw=lw, solid_capstyle="round", label="path")
    marked = _as_cells(unsafe, grid, "unsafe")
    if marked is not None and len(marked):
        handles += ax.plot(
            *(marked.T + 0.5),
            ls="none",
            marker="x",
            ms=5,
            mew=1.4,
            color=UNSAFE,
            label="unsafe node",
            zorder=4,
        )
    for cell, colour, marker, size, label in (
        (start, START, "s", 6, "start"),
        (goal, GOAL, "*", 10, "goal"),
    ):
        if cell is not None:
            handles += ax.plot(
                cell[0] + 0.5,
                cell[1] + 0.5,
                ls="none",
                marker=marker,
                ms=size,
                color=colour,
                mec="white",
                mew=0.6,
                label=label,
                zorder=5,
            )
    ax.set_xlim(0, w)
    ax.set_ylim(h, 0)
    ax.set_aspect("equal")
    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_locator(MaxNLocator(nbins=6, integer=True))
    ax.tick_params(labelsize=SMALL_PT, length=2, pad=1)
    ax.set_xlabel("x (cells)", fontsize=SMALL_PT, labelpad=1)
    ax.set_ylabel("y (cells)", fontsize=SMALL_PT, labelpad=1)
    if legend:
        ax.legend(
            handles=handles,
            loc="upper center",
            bbox_to_anchor=(0.5, -0.1),
            ncol=3,
            fontsize=SMALL_PT,
            frameon=False,
            handlelength=1.5,
            columnspacing=1.0,
        )
    return handles


def search_figure(
    grid: GridMap,
    record: Mapping[str, Any] | pd.Series,
    *,
    title: str,
    start: tuple[int, int] | None = None,
    goal: tuple[int, int] | None = None,
) -> Figure:
    """One planner's search on one map: the cells it searched and its path (the paper's Figs. 1–2).

    Parameters
    ----------
    grid : GridMap
        The map the record was planned on.
    record : mapping or pandas.Series
        One row of the paths table (``points_x``, ``points_y``, ``expanded_x``,
        ``expanded_y``; ``status`` where present).
    title : str
        The panel's title; a second line states the searched nodes and the path length.
    start, goal : tuple of int, optional
        ``(x, y)`` cells; by default the cells of the path's first and last points.

    Returns
    -------
    matplotlib.figure.Figure
        One axes.

    Examples
    --------
    >>> grid = GridMap(np.zeros((3, 3), bool))
    >>> record = {"points_x": [0.5, 2.5], "points_y": [0.5, 0.5],
    ...           "expanded_x": [0, 1, 2], "expanded_y": [0, 0, 0]}
    >>> fig = search_figure(grid, record, title="A*")
    >>> fig.axes[0].get_title().splitlines()[1]
    '3 searched nodes · path length 2.00 cells'
    """
    points, expanded = _record_points(record), _record_expanded(record)
    start, goal = _ends(points, start, goal)
    fig, (ax,) = _map_figure(grid, 1, title_lines=_lines(title) + 1, legend_rows=2)
    handles = draw_map(
        ax, grid, expanded=expanded, path=points, start=start, goal=goal, legend=False
    )
    ax.set_title(f"{title}\n{_search_caption(record, points, expanded)}", fontsize=FONT_PT)
    _map_legend(fig, handles, ncol=3)
    return fig


def safety_figure(
    grid: GridMap,
    record: Mapping[str, Any] | pd.Series,
    *,
    safety_distance_cells: int = 1,
    title: str,
    start: tuple[int, int] | None = None,
    goal: tuple[int, int] | None = None,
) -> Figure:
    """A path with its unsafe nodes marked "X" (the paper's Fig. 3 before, Fig. 4 after).

    A path cell is *unsafe* if the paper's security weight square matrix of side
    ``2 · safety_distance_cells + 1`` centred on it covers an obstacle or the map's edge: its
    obstacle influence ``m`` (`planners.security.obstacle_influence`) is above 0. The path
    cells are those whose interior the path's polyline passes through; the start and goal
    cells are left out, as the query fixes them whatever the planner does.

    Parameters
    ----------
    grid : GridMap
        The map the record was planned on.
    record : mapping or pandas.Series
        One row of the paths table.
    safety_distance_cells : int
        The safety distance ``s`` in cells (the paper's is 1: a 3 × 3 matrix).
    title : str
        The panel's title; a second line states the number of unsafe path cells.
    start, goal : tuple of int, optional
        ``(x, y)`` cells; by default the cells of the path's first and last points.

    Returns
    -------
    matplotlib.figure.Figure
        One axes.

    Examples
    --------
    >>> grid = GridMap(np.pad(np.zeros((3, 3), bool), 1, constant_values=True))
    >>> record = {"points_x": [1.5, 3.5], "points_y": [1.5, 1.5]}
    >>> fig = safety_figure(grid, record, title="A*")
    >>> fig.axes[0].get_title().splitlines()[1]
    '1 unsafe path cell (m > 0, safety distance 1 cell)'
    """
    points = _record_points(record)
    unsafe = unsafe_path_cells(grid, points, safety_distance_cells=safety_distance_cells)
    start, goal = _ends(points, start, goal)
    fig, (ax,) = _map_figure(grid, 1, title_lines=_lines(title) + 1, legend_rows=2)
    handles = draw_map(ax, grid, path=points, start=start, goal=goal, unsafe=unsafe, legend=False)
    if len(points):
        n, s = len(unsafe), safety_distance_cells
        caption = (
            f"{n} unsafe path cell{'' if n == 1 else 's'} "
            f"(m > 0, safety distance {s} cell{'' if s == 1 else 's'})"
        )
    else:
        caption = _no_path(record)
    ax.set_title(f"{title}\n{caption}", fontsize=FONT_PT)
    _map_legend(fig, handles, ncol=3)
    return fig


def comparison_figure(
    grid: GridMap,
    left: Mapping[str, Any] | pd.Series,
    right: Mapping[str, Any] | pd.Series,
    *,
    titles: tuple[str, str] = (
        "(a) traditional A*",
        "(b) improved hybrid A*",
    ),
    start: tuple[int, int] | None = None,
    goal: tuple[int, int] | None = None,
) -> Figure:
    """Two searches of one query side by side, traditional against improved (Figs. 7–9).

    Parameters
    ----------
    grid : GridMap
        The map both records were planned on.
    left, right : mapping or pandas.Series
        Rows of the paths table, drawn in the left and the right panel.
    titles : tuple of str
        The panels' titles; each gets a second line with its searched nodes and path length.
    start, goal : tuple of int, optional
        ``(x, y)`` cells; by default the ends of the first path there is.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes and one legend below them.
    """
    records = (left, right)
    points = [_record_points(r) for r in records]
    start, goal = _ends(next((p for p in points if len(p)), points[0]), start, goal)
    lines = max(_lines(t) for t in titles) + 1
    fig, axes = _map_figure(grid, 2, title_lines=lines, legend_rows=1)
    handles: dict[str, Artist] = {}
    for ax, record, pts, title in zip(axes, records, points, titles, strict=True):
        expanded = _record_expanded(record)
        drawn = draw_map(
            ax, grid, expanded=expanded, path=pts, start=start, goal=goal, legend=False
        )
        ax.set_title(f"{title}\n{_search_caption(record, pts, expanded)}", fontsize=FONT_PT)
        for handle in drawn:
            handles.setdefault(handle.get_label(), handle)
    order = ("obstacle", "searched node", "path", "start", "goal")
    _map_legend(fig, [handles[k] for k in order if k in handles], ncol=5)
    return fig


def ablation_figure(
    runs: pd.DataFrame,
    *,
    full: str = "improved-hybrid-astar",
    ablations: Mapping[str, str],
    metrics: Sequence[str] = (
        "expanded_nodes",
        "search_time_s",
        "min_clearance_cells",
        "length_cells",
    ),
    confidence: float = 0.95,
    n_resamples: int = stats.N_RESAMPLES,
    seed: int = 0,
) -> Figure:
    """Each component's contribution: the ablated method against the full one, per map.

    For every metric (one panel each), every ablation (one row each) and every map (one marker
    colour each): the median over the map's queries of the per-query ratio ablation / full,
    with its percentile-bootstrap interval as whiskers (`study.stats.reduction`, whose
    percentage is ``100 · (1 - ratio)``). Above 1 the ablation has the larger value: for
    searched nodes, time and length the component helps; for clearance it hurts. The x axis is
    logarithmic, so that halving and doubling lie equally far from 1. A ratio of 0 or infinity
    (a metric that is 0 for one of the two) has no place on it and is left out, as is an
    infinite interval bound; a map with a single query has no interval.

    Parameters
    ----------
    runs : pandas.DataFrame
        The runs table.
    full : str
        The configuration with every component on.
    ablations : mapping of str to str
        Configuration name → label, e.g. ``{"hybrid-no-safety": "without the safety matrix"}``,
        in the order of the rows.
    metrics : sequence of str
        Metric columns, one panel each.
    confidence : float
        Confidence level of the whiskers.
    n_resamples : int
        Bootstrap resamples.
    seed : int
        Seed of the bootstrap.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per metric.

    Raises
    ------
    ValueError
        If ``full`` or an ablation has no run in ``runs``, or ``ablations`` is empty.
    """
    if not ablations:
        raise ValueError("ablations must name at least one configuration")
    present = set(runs["planner_config"].unique())
    missing = [c for c in (full, *ablations) if c not in present]
    if missing:
        raise ValueError(f"no runs of configuration(s) {missing}; the table has {sorted(present)}")
    map_names = sorted(runs["map"].unique(), key=_natural_key)
    names = list(ablations)
    # The statistics need only these columns and configurations; a slim table keeps the many
    # calls cheap.
    slim = runs.loc[
        runs["planner_config"].isin([full, *names]),
        [*stats.KEYS, "run", "solved", *dict.fromkeys(metrics)],
    ]
    by_map = {m: slim[slim["map"] == m] for m in map_names}
    fig = Figure(figsize=(PAGE_IN, 1.1 + 0.3 * len(names)), layout="constrained")
    axes = fig.subplots(1, len(metrics), sharey=True, squeeze=False)[0]
    offsets = np.linspace(-0.25, 0.25, len(map_names)) if len(map_names) > 1 else np.zeros(1)
    for ax, metric in zip(axes, metrics, strict=True):
        plotted: list[float] = []
        for colour, offset, map_name in zip(
            itertools.cycle(PALETTE), offsets, map_names, strict=False
        ):
            on_map = by_map[map_name]
            configs = set(on_map["planner_config"].unique())
            for row, name in enumerate(names):
                if full not in configs or name not in configs:
                    continue
                r = stats.reduction(
                    on_map,
                    metric,
                    full,
                    name,
                    confidence=confidence,
                    n_resamples=n_resamples,
                    seed=seed,
                )
                # percent = 100 (1 - ratio); its low end is the ratio's high end.
                ratios = (1 - r.percent / 100, 1 - r.high / 100, 1 - r.low / 100)
                plotted += _ratio_point(ax, row + offset, *ratios, colour)
        ax.axvline(1.0, color=REFERENCE_LINE, lw=0.8, ls="--", zorder=0)
        _ratio_axis(ax.xaxis, plotted)
        ax.set_title(_metric_name(metric), fontsize=FONT_PT)
        ax.set_xlabel("ratio ablation / full", fontsize=SMALL_PT)
        ax.tick_params(which="both", labelsize=SMALL_PT)
        ax.grid(axis="x", which="major", color="#dddddd", lw=0.5)
    axes[0].set_yticks(range(len(names)), [ablations[n] for n in names])
    axes[0].set_ylim(len(names) - 0.5, -0.5)
    handles = [
        Line2D([], [], marker="o", ms=4, lw=1.0, color=c, label=m)
        for c, m in zip(itertools.cycle(PALETTE), map_names, strict=False)
    ]
    fig.legend(
        handles=handles,
        loc="outside lower center",
        ncol=len(handles),
        fontsize=SMALL_PT,
        frameon=False,
        handletextpad=0.3,
    )
    fig.suptitle(
        f"median per-query ratio to {full}, {confidence:.0%} bootstrap interval",
        fontsize=FONT_PT,
    )
    return _frozen(fig)


def ecdf_figure(
    runs: pd.DataFrame,
    metric: str,
    *,
    planners: Sequence[str] | None = None,
    log: bool = True,
    by: Literal["map", "map_family"] = "map",
) -> Figure:
    """The distribution of a metric over queries: one empirical CDF per planner configuration.

    One value per query and configuration (`study.stats.per_query`: the median of the solved
    runs), one panel per map or map family. Configurations without a value for the metric
    (``search_time_s`` of an OMPL planner) are left out.

    Parameters
    ----------
    runs : pandas.DataFrame
        The runs table.
    metric : str
        The metric column.
    planners : sequence of str, optional
        Configurations, in the legend's order; by default every one in ``runs``, in the
        order they first appear.
    log : bool
        A logarithmic x axis (symmetric-logarithmic if some value is 0).
    by : {"map", "map_family"}
        What a panel pools.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per panel.
    """
    panels, names = _distribution_data(runs, metric, planners, by)
    styles = _styles(names)
    # The legend goes below several panels; beside a single one, which is too narrow for it.
    column_in = max(_text_width_in(n, TINY_PT) for n in names) + LEGEND_HANDLE_IN
    panel_h = 1.6
    if len(panels) == 1:
        ncol = 1 if len(names) * LEGEND_ROW_IN <= panel_h else 2
        fig, axes = _panel_figure(1, panel_h_in=panel_h, left_in=0.5, right_in=ncol * column_in)
    else:
        ncol = max(1, int((PAGE_IN - 0.2) // column_in))
        legend_in = 0.08 + LEGEND_ROW_IN * math.ceil(len(names) / ncol)
        fig, axes = _panel_figure(len(panels), panel_h_in=panel_h, left_in=0.5, legend_in=legend_in)
    for ax, (panel, values) in zip(axes, panels.items(), strict=True):
        for name in names:
            x = values.get(name)
            if x is not None:
                colour, ls = styles[name]
                ax.ecdf(x, color=colour, ls=ls, lw=1.1, label=name)
        _value_axis(ax, values, log)
        ax.set_ylim(0, 1.02)
        ax.set_title(panel, fontsize=FONT_PT)
        ax.set_xlabel(METRIC_LABELS.get(metric, metric), fontsize=SMALL_PT)
        ax.tick_params(which="both", labelsize=SMALL_PT)
        ax.grid(color="#e5e5e5", lw=0.5)
    for ax in axes[:: min(3, len(axes))]:
        ax.set_ylabel("share of queries", fontsize=SMALL_PT)
    handles = [Line2D([], [], color=styles[n][0], ls=styles[n][1], lw=1.1, label=n) for n in names]
    if len(panels) == 1:
        box = axes[0].get_position()
        place = {"loc": "center left", "bbox_to_anchor": (box.x1 + 0.02, (box.y0 + box.y1) / 2)}
    else:
        place = {"loc": "lower center", "bbox_to_anchor": (0.5, 0.0)}
    fig.legend(
        handles=handles,
        ncol=ncol,
        fontsize=TINY_PT,
        frameon=False,
        handlelength=2.2,
        borderaxespad=0.2,
        **place,
    )
    return fig


def box_figure(
    runs: pd.DataFrame,
    metric: str,
    *,
    planners: Sequence[str] | None = None,
    log: bool = True,
    by: Literal["map", "map_family"] = "map",
) -> Figure:
    """The spread of a metric over queries: one box per planner configuration, one panel per map.

    Boxes span the quartiles of the per-query values (`study.stats.per_query`), the line is
    the median, whiskers reach the furthest value within 1.5 IQR and points beyond are drawn
    singly. Configurations without a value for the metric are left out.

    Parameters
    ----------
    runs : pandas.DataFrame
        The runs table.
    metric : str
        The metric column.
    planners : sequence of str, optional
        Configurations, top to bottom; by default every one in ``runs``, in the order they
        first appear.
    log : bool
        A logarithmic value axis (symmetric-logarithmic if some value is 0).
    by : {"map", "map_family"}
        What a panel pools.

    Returns
    -------
    matplotlib.figure.Figure
        One axes per panel.
    """
    panels, names = _distribution_data(runs, metric, planners, by)
    styles = _styles(names)
    label_in = max(_text_width_in(n, TINY_PT) for n in names)
    fig, axes = _panel_figure(
        len(panels), panel_h_in=0.12 * len(names) + 0.1, left_in=label_in + 0.15, row_labels=True
    )
    for ax, (panel, values) in zip(axes, panels.items(), strict=True):
        rows = [i for i, n in enumerate(names) if n in values]
        _boxes(ax, [values[names[i]] for i in rows], rows, [styles[names[i]][0] for i in rows])
        _value_axis(ax, values, log)
        ax.set_title(panel, fontsize=FONT_PT)
        ax.set_xlabel(METRIC_LABELS.get(metric, metric), fontsize=SMALL_PT)
        ax.tick_params(which="both", labelsize=SMALL_PT)
        ax.grid(axis="x", color="#e5e5e5", lw=0.5)
    for i, ax in enumerate(axes):
        # Only the first panel of a row names the rows; the others get no y ticks at all,
        # which would cost as much to draw as the labels.
        if i % 3:
            ax.set_yticks([])
        else:
            ax.set_yticks(range(len(names)), names, fontsize=TINY_PT)
        ax.set_ylim(len(names) - 0.5, -0.5)
    return fig


def paths_figure(
    grid: GridMap,
    records: pd.DataFrame | Iterable[Mapping[str, Any]],
    *,
    title: str,
    start: tuple[int, int] | None = None,
    goal: tuple[int, int] | None = None,
) -> Figure:
    """Every planner's path for one query on one map, each in its own colour.

    Parameters
    ----------
    grid : GridMap
        The map.
    records : pandas.DataFrame or iterable of mappings
        Rows of the paths table for one query; each is labelled with its ``planner_config``.
        Records without a path are named in the caption.
    title : str
        The panel's title.
    start, goal : tuple of int, optional
        ``(x, y)`` cells; by default the ends of the first path there is.

    Returns
    -------
    matplotlib.figure.Figure
        One axes, a page wide with the legend to the right of the map (a legend of many
        planners below a column-wide map would be taller than the map).
    """
    rows = list(records.to_dict("records") if isinstance(records, pd.DataFrame) else records)
    labelled = [(str(r.get("planner_config", f"path {i}")), r) for i, r in enumerate(rows)]
    styles = _styles([name for name, _ in labelled])
    points = {name: _record_points(r) for name, r in labelled}
    solved = [name for name in points if len(points[name])]
    ends = points[solved[0]] if solved else np.zeros((0, 2))
    start, goal = _ends(ends, start, goal)
    caption = f"no path: {', '.join(n for n in points if n not in solved)}"
    lines = _lines(title) + (len(solved) < len(points))
    entries = len(solved) + 3  # and obstacle, start, goal
    column_in = max(_text_width_in(n, TINY_PT) for n in [*solved, "obstacle"]) + LEGEND_HANDLE_IN
    # As few legend columns as fit beside the map.
    ncol = next(
        (
            k
            for k in (1, 2)
            if math.ceil(entries / k) * LEGEND_ROW_IN <= _map_panel_in(grid, 1, k * column_in)[1]
        ),
        3,
    )
    fig, (ax,) = _map_figure(grid, 1, title_lines=lines, legend_rows=0, right_in=ncol * column_in)
    drawn = draw_map(ax, grid, start=start, goal=goal, legend=False)
    lw = 1.3 if max(grid.shape) <= GRID_LINES_MAX_CELLS else 0.9
    handles = []
    for name in solved:
        colour, ls = styles[name]
        handles += ax.plot(*points[name].T, color=colour, ls=ls, lw=lw, label=name, zorder=3)
    ax.set_title(title if len(solved) == len(points) else f"{title}\n{caption}", fontsize=FONT_PT)
    box = ax.get_position()
    fig.legend(
        handles=[*drawn, *handles],
        loc="center left",
        bbox_to_anchor=(box.x1 + 0.05 / fig.get_figwidth(), (box.y0 + box.y1) / 2),
        ncol=ncol,
        fontsize=TINY_PT,
        frameon=False,
        handlelength=2.0,
        borderaxespad=0.0,
    )
    return fig


def save_figure(fig: Figure, folder: str | Path, name: str) -> list[Path]:
    """Write ``fig`` as ``<folder>/<name>.png`` (`PNG_DPI` dpi) and ``<name>.pdf``.

    The PDF carries no creation date, so the same figure gives the same file.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    folder : str or pathlib.Path
        Created if missing.
    name : str
        The file name without a suffix.

    Returns
    -------
    list of pathlib.Path
        The PNG and the PDF, in that order.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    png, pdf = folder / f"{name}.png", folder / f"{name}.pdf"
    fig.savefig(png, dpi=PNG_DPI, format="png")
    fig.savefig(pdf, format="pdf", metadata={"CreationDate": None})
    return [png, pdf]


def unsafe_path_cells(grid: GridMap, points: Any, *, safety_distance_cells: int = 1) -> Cells:
    """The path cells with an obstacle influence ``m > 0``, start and goal cells left out.

    Parameters
    ----------
    grid : GridMap
        The map.
    points : array_like of float, shape (N, 2)
        The path's vertices in cell units.
    safety_distance_cells : int
        The safety distance ``s``: the security matrix is ``(2s + 1) × (2s + 1)``, and cells
        off the map count as obstacles (the paper's hotel walls).

    Returns
    -------
    numpy.ndarray of int, shape (K, 2)
        ``(x, y)`` cells in the order the path reaches them.

    Examples
    --------
    >>> grid = GridMap(np.zeros((5, 5), bool))
    >>> unsafe_path_cells(grid, [(0.5, 2.5), (4.5, 2.5)]).tolist()  # along the middle row
    []
    >>> unsafe_path_cells(grid, [(0.5, 0.5), (4.5, 0.5)]).tolist()  # along the top edge
    [[1, 0], [2, 0], [3, 0]]
    """
    pts = _as_points(points)
    if pts is None or not len(pts):
        return np.zeros((0, 2), dtype=np.int64)
    cells = _path_cells(pts)
    ends = np.floor(pts[[0, -1]]).astype(np.int64)
    inner = ~((cells[:, None, :] == ends[None, :, :]).all(axis=2).any(axis=1))
    inside = (
        (cells[:, 0] >= 0)
        & (cells[:, 1] >= 0)
        & (cells[:, 0] < grid.width)
        & (cells[:, 1] < grid.height)
    )
    cells = cells[inner & inside]
    m = obstacle_influence(grid, 2 * safety_distance_cells + 1)
    return cells[m[cells[:, 1], cells[:, 0]] > 0]


# -- helpers -----------------------------------------------------------------------------------


def _rgb8(colour: str) -> np.ndarray:
    return np.round(np.array(to_rgb(colour)) * 255).astype(np.uint8)


def _grid_lines(h: int, w: int) -> LineCollection:
    vertical = [((x, 0), (x, h)) for x in range(w + 1)]
    horizontal = [((0, y), (w, y)) for y in range(h + 1)]
    return LineCollection(vertical + horizontal, colors=GRID_LINE, linewidths=0.3, zorder=1)


def _missing(value: Any) -> bool:
    return value is None or (np.ndim(value) == 0 and bool(pd.isna(value)))


def _as_points(points: Any) -> np.ndarray | None:
    if _missing(points):
        return None
    return np.asarray(points, dtype=np.float64).reshape(-1, 2)


def _as_cells(cells: Any, grid: GridMap, what: str) -> Cells | None:
    if _missing(cells):
        return None
    out = np.asarray(cells, dtype=np.int64).reshape(-1, 2)
    off = (out[:, 0] < 0) | (out[:, 1] < 0) | (out[:, 0] >= grid.width) | (out[:, 1] >= grid.height)
    if off.any():
        x, y = out[np.argmax(off)]
        raise ValueError(
            f"{what} cell ({x}, {y}) lies off the {grid.width} x {grid.height} map {grid.name!r}"
        )
    return out


def _record_points(record: Mapping[str, Any]) -> np.ndarray:
    xs, ys = record.get("points_x"), record.get("points_y")
    if _missing(xs) or _missing(ys):
        return np.zeros((0, 2))
    return np.column_stack([np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)])


def _record_expanded(record: Mapping[str, Any]) -> Cells | None:
    xs, ys = record.get("expanded_x"), record.get("expanded_y")
    if _missing(xs) or _missing(ys):
        return None
    return np.column_stack([np.asarray(xs, dtype=np.int64), np.asarray(ys, dtype=np.int64)])


def _ends(
    points: np.ndarray, start: tuple[int, int] | None, goal: tuple[int, int] | None
) -> tuple[tuple[int, int] | None, tuple[int, int] | None]:
    if len(points):
        first, last = (tuple(int(v) for v in np.floor(p)) for p in points[[0, -1]])
        start = first if start is None else start
        goal = last if goal is None else goal
    return start, goal


def _polyline_length(points: np.ndarray) -> float:
    return float(np.hypot(*np.diff(points, axis=0).T).sum()) if len(points) > 1 else 0.0


def _no_path(record: Mapping[str, Any]) -> str:
    status = record.get("status")
    return "no path" if _missing(status) else f"no path ({status})"


def _search_caption(record: Mapping[str, Any], points: np.ndarray, expanded: Cells | None) -> str:
    # The count is of expansions, as the runs table's expanded_nodes and the paper's Table II.
    parts = [] if expanded is None else [f"{len(expanded)} searched nodes"]
    if len(points):
        parts.append(f"path length {_polyline_length(points):.2f} cells")
    else:
        parts.append(_no_path(record))
    return " · ".join(parts)


def _path_cells(points: np.ndarray) -> Cells:
    """The cells whose interior the polyline passes through, in order, each once.

    Each piece is cut where it crosses a grid line; the middle of every part of positive length
    lies inside one cell. A diagonal through a grid vertex thus never counts the two cells it
    only touches, which sampling the polyline could not promise.
    """
    cells: list[tuple[int, int]] = [tuple(int(v) for v in np.floor(points[0]))]
    for (x0, y0), (x1, y1) in itertools.pairwise(points.tolist()):
        cuts = {0.0, 1.0}
        for a0, a1 in ((x0, x1), (y0, y1)):
            if a1 != a0:
                lo, hi = min(a0, a1), max(a0, a1)
                cuts.update((k - a0) / (a1 - a0) for k in range(math.floor(lo) + 1, math.ceil(hi)))
        ts = sorted(cuts)
        for ta, tb in itertools.pairwise(ts):
            if tb - ta > 1e-9:
                t = 0.5 * (ta + tb)
                cells.append((math.floor(x0 + t * (x1 - x0)), math.floor(y0 + t * (y1 - y0))))
    return np.array(list(dict.fromkeys(cells)), dtype=np.int64).reshape(-1, 2)


def _lines(text: str) -> int:
    return text.count("\n") + 1


def _map_figure(
    grid: GridMap,
    panels: int,
    *,
    title_lines: int,
    legend_rows: int,
    right_in: float = 0.0,
) -> tuple[Figure, list[Axes]]:
    """A figure of map panels laid out by hand: fixed margins and the map's own aspect.

    The page fixes the width (one column for one panel, the page for more or for a legend of
    ``right_in`` inches on the right), the map's aspect the height, so the panels fill the
    figure exactly; an automatic layout would leave bands around axes of fixed aspect and
    costs a full text layout per draw. ``legend_rows`` reserves room for a legend below.
    """
    width = _map_width_in(panels, right_in)
    panel_w, panel_h = _map_panel_in(grid, panels, right_in)
    top = 0.08 + 0.14 * title_lines
    bottom = MAP_BOTTOM_IN + MAP_LEGEND_ROW_IN * legend_rows
    height = top + panel_h + bottom
    fig = Figure(figsize=(width, height))
    used = panels * (MAP_LEFT_IN + panel_w) + MAP_RIGHT_IN + right_in
    x = (width - used) / 2 + MAP_LEFT_IN
    axes = []
    for _ in range(panels):
        rect = (x / width, bottom / height, panel_w / width, panel_h / height)
        axes.append(fig.add_axes(rect))
        x += panel_w + MAP_LEFT_IN
    return fig, axes


def _map_width_in(panels: int, right_in: float) -> float:
    return COLUMN_IN if panels == 1 and not right_in else PAGE_IN


def _map_panel_in(grid: GridMap, panels: int, right_in: float) -> tuple[float, float]:
    """Width and height in inches of each of ``panels`` map panels of `_map_figure`."""
    width = _map_width_in(panels, right_in)
    h, w = grid.shape
    panel_w = (width - MAP_LEFT_IN * panels - MAP_RIGHT_IN - right_in) / panels
    panel_h = panel_w * h / w
    if panel_h > MAP_MAX_HEIGHT_IN:  # a tall map: keep the height, narrow the panels
        panel_h, panel_w = MAP_MAX_HEIGHT_IN, MAP_MAX_HEIGHT_IN * w / h
    return panel_w, panel_h


def _map_legend(
    fig: Figure, handles: Sequence[Artist], *, ncol: int, fontsize: float = SMALL_PT
) -> None:
    fig.legend(
        handles=handles,
        loc="lower center",
        bbox_to_anchor=(0.5, 0.0),
        ncol=ncol,
        fontsize=fontsize,
        frameon=False,
        handlelength=1.6,
        columnspacing=1.2,
        borderaxespad=0.2,
    )


def _panel_figure(
    n: int,
    *,
    panel_h_in: float,
    left_in: float,
    legend_in: float = 0.0,
    right_in: float = 0.0,
    row_labels: bool = False,
) -> tuple[Figure, list[Axes]]:
    """``n`` panels, three to a row, laid out by hand with fixed margins.

    Constrained layout would measure every tick label before each of the two saves, which is
    most of the time such a figure takes; the margins here are what the labels need at the
    module's font sizes. ``legend_in`` inches are kept free below the panels, ``right_in`` to
    their right (which makes a single panel a page wide). With ``row_labels`` only the first
    panel of a row has y tick labels, so the panels stand closer together.
    """
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    width = COLUMN_IN if n == 1 and not right_in else PAGE_IN
    wspace = 0.12 if row_labels else PANEL_WSPACE_IN
    panel_w = (width - left_in - PANEL_RIGHT_IN - right_in - (cols - 1) * wspace) / cols
    row_in = PANEL_TOP_IN + panel_h_in + PANEL_BOTTOM_IN
    height = rows * row_in + legend_in
    fig = Figure(figsize=(width, height))
    axes: list[Axes] = []
    for i in range(n):
        row, col = divmod(i, cols)
        x = left_in + col * (panel_w + wspace)
        y = height - (row + 1) * row_in + PANEL_BOTTOM_IN
        rect = (x / width, y / height, panel_w / width, panel_h_in / height)
        axes.append(fig.add_axes(rect))
    return fig, axes


def _text_width_in(text: str, size_pt: float) -> float:
    width, _, _ = text_to_path.get_text_width_height_descent(
        text, FontProperties(size=size_pt), ismath=False
    )
    # Rendered text is up to about 5 % wider than its outline (hinting); a margin covers it.
    return 1.1 * width / 72.0


def _frozen(fig: Figure) -> Figure:
    """Run the figure's constrained layout once and keep the result.

    Saving a PNG and a PDF would lay the figure out twice more; the layout is in fractions of
    the figure, so it holds at any dpi.
    """
    engine = fig.get_layout_engine()
    if engine is not None:
        engine.execute(fig)
        fig.set_layout_engine("none")
    return fig


def _natural_key(text: str) -> list[Any]:
    # paper-10x10 before paper-20x20 before paper-100x100.
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", str(text))]


def _styles(names: Sequence[str]) -> dict[str, tuple[str, str]]:
    n = len(PALETTE)
    return {
        name: (PALETTE[i % n], LINE_STYLES[(i // n) % len(LINE_STYLES)])
        for i, name in enumerate(names)
    }


def _distribution_data(
    runs: pd.DataFrame, metric: str, planners: Sequence[str] | None, by: str
) -> tuple[dict[str, dict[str, np.ndarray]], list[str]]:
    """Per-query values by panel and configuration, and the configurations that have any."""
    if by not in ("map", "map_family"):
        raise ValueError(f"by must be 'map' or 'map_family', not {by!r}")
    values = stats.per_query(runs, metric)
    if by == "map_family":
        family = runs.drop_duplicates("map").set_index("map")["map_family"]
        values = values.assign(map_family=values["map"].map(family))
    present = [str(p) for p in runs["planner_config"].unique()]  # in order of appearance
    order = present if planners is None else list(dict.fromkeys(planners))
    unknown = [p for p in order if p not in present]
    if unknown:
        raise ValueError(f"no runs of configuration(s) {unknown}")
    with_values = set(values["planner_config"])
    names = [p for p in order if p in with_values]
    if not names:
        raise ValueError(f"no configuration has a value of {metric!r}")
    panels: dict[str, dict[str, np.ndarray]] = {}
    for panel in sorted(runs[by].unique(), key=_natural_key):
        part = values[values[by] == panel]
        groups = {str(k): g[metric].to_numpy(float) for k, g in part.groupby("planner_config")}
        panels[str(panel)] = {n: groups[n] for n in names if n in groups}
    return panels, names


def _value_axis(ax: Axes, values: Mapping[str, np.ndarray], log: bool) -> None:
    """Make the x axis logarithmic for ``values`` if ``log``, symmetric-log if some are 0."""
    if not log:
        return
    data = np.concatenate(list(values.values())) if values else np.zeros(0)
    positive = data[data > 0]
    if positive.size and positive.size == data.size:
        ax.set_xscale("log")
        _plain_log_labels(ax.xaxis)
        return
    # Zeros (no unsafe sample, say) have no logarithm: linear up to the smallest positive.
    linthresh = float(positive.min()) if positive.size else 1.0
    ax.set_xscale("symlog", linthresh=linthresh)
    _plain_log_labels(ax.xaxis, minor_ticks=False)
    if data.size and data.min() >= 0:
        # A metric that is never negative: zeros just off the edge, no negative range.
        ax.autoscale_view()
        ax.set_xlim(-0.2 * linthresh, ax.get_xlim()[1])


def _plain_log_labels(axis: Any, *, minor_ticks: bool = True) -> None:
    """Label a logarithmic axis with plain numbers (0.001, 2, 500).

    Matplotlib's default labels, 10 to a power, go through mathtext, whose parsing costs most
    of a distribution figure's drawing time. Over less than `MINOR_LABEL_MAX_SPAN` (a view with
    at most one power of ten in it) the minor ticks at 2 and 5 are labelled too.
    """
    axis.set_major_formatter(FuncFormatter(lambda x, _pos: f"{x:g}"))

    def minor(x: float, _pos: int | None) -> str:
        low, high = sorted(axis.get_view_interval())
        if x <= 0 or low <= 0 or high / low > MINOR_LABEL_MAX_SPAN:
            return ""
        leading = x / 10 ** math.floor(math.log10(x) + 1e-9)
        return f"{x:g}" if round(leading) in (2, 5) else ""

    axis.set_minor_formatter(FuncFormatter(minor))
    if minor_ticks:
        # At 2 and 5 only: every tick is a costly object, and 3, 4, 6 … add little.
        axis.set_minor_locator(LogLocator(subs=(2.0, 5.0)))


def _boxes(
    ax: Axes, data: Sequence[np.ndarray], rows: Sequence[int], colours: Sequence[str]
) -> None:
    """Horizontal box plots drawn as one bar container, one line collection and one marker line.

    The same statistics as ``Axes.boxplot`` (`matplotlib.cbook.boxplot_stats`: quartiles,
    whiskers at the furthest value within 1.5 IQR, the rest as fliers), without its six
    artists a box, which dominate the drawing time of a figure with dozens of boxes.
    """
    if not rows:
        return
    st = cbook.boxplot_stats(list(data))
    q1, q3 = np.array([b["q1"] for b in st]), np.array([b["q3"] for b in st])
    bars = ax.barh(
        rows,
        q3 - q1,
        left=q1,
        height=BOX_HEIGHT,
        color=colours,
        alpha=0.55,
        edgecolor="k",
        linewidth=0.6,
        zorder=2,
    )
    for bar in bars:
        bar.sticky_edges.x.clear()  # bars stick to 0; a box of zeros needs the margin too
    half = BOX_HEIGHT / 2
    segments = []
    for y, b in zip(rows, st, strict=True):
        segments += [
            ((b["whislo"], y), (b["q1"], y)),
            ((b["q3"], y), (b["whishi"], y)),
            ((b["whislo"], y - half / 2), (b["whislo"], y + half / 2)),
            ((b["whishi"], y - half / 2), (b["whishi"], y + half / 2)),
        ]
    ax.add_collection(LineCollection(segments, colors="k", linewidths=0.6, zorder=1))
    medians = [((b["med"], y - half), (b["med"], y + half)) for y, b in zip(rows, st, strict=True)]
    ax.add_collection(LineCollection(medians, colors="k", linewidths=1.1, zorder=3))
    fliers = [(f, y) for y, b in zip(rows, st, strict=True) for f in b["fliers"]]
    if fliers:
        ax.plot(*np.array(fliers).T, ls="none", marker=".", ms=2.5, mec="none", mfc="#444444")
    ax.autoscale_view()


def _ratio_point(
    ax: Axes, y: float, ratio: float, low: float, high: float, colour: str
) -> list[float]:
    """Draw one ratio with its interval; return the values drawn (for the axis limits)."""
    if not (math.isfinite(ratio) and ratio > 0):
        return []
    ends = [v for v in (low, high) if math.isfinite(v) and v > 0]
    if len(ends) == 2:
        ax.plot(ends, [y, y], color=colour, lw=1.0, solid_capstyle="butt")
    ax.plot(ratio, y, ls="none", marker="o", ms=4, color=colour, zorder=3)
    return [ratio, *ends] if len(ends) == 2 else [ratio]


def _ratio_axis(axis: Any, values: Sequence[float]) -> None:
    """A logarithmic ratio axis symmetric about 1, ticked at round ratios.

    Symmetric, so that a halving and a doubling lie equally far from the reference line; the
    ticks are round ratios as dense as the range allows (0.8, 1, 1.25 on a narrow one, which
    holds no power of ten but 1).
    """
    reach = max([max(v, 1 / v) for v in values], default=1.0)
    limit = max(reach, MIN_RATIO_REACH) * 1.12
    if limit <= 1.6:
        ticks: Sequence[float] = (0.8, 1.0, 1.25)
    elif limit <= 12:
        ticks = (0.1, 0.2, 0.5, 1.0, 2.0, 5.0, 10.0)
    else:
        ticks = [10.0**k for k in range(-12, 13)]
    axis.axes.set_xscale("log")
    axis.axes.set_xlim(1 / limit, limit)
    axis.set_major_locator(FixedLocator([t for t in ticks if 1 / limit <= t <= limit]))
    axis.set_major_formatter(FuncFormatter(lambda x, _pos: f"{x:g}"))
    axis.set_minor_locator(NullLocator())


def _metric_name(metric: str) -> str:
    # The label without its unit, for ratios, which have none.
    return re.sub(r"\s*\([^)]*\)$", "", METRIC_LABELS.get(metric, metric))
