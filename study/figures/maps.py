"""Maps with searched cells and paths in the paper's conventions (its Figs. 1–4 and 7–9).

:func:`draw_map` is the one map drawer: every figure of a map, and the pictures of
``study maps show`` and ``study solve --png``, are drawn by it in the colours of
:mod:`study.figures.style`.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.artist import Artist
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.patches import Patch
from matplotlib.ticker import MaxNLocator
from PIL import Image, ImageDraw

from maps.grid import GridMap
from study.figures.layout import (
    LEGEND_HANDLE_IN,
    LEGEND_ROW_IN,
    _lines,
    _map_figure,
    _map_panel_in,
    _text_width_in,
)
from study.figures.style import (
    FONT_PT,
    FREE,
    GOAL,
    GRID_LINE,
    OBSTACLE,
    PATH,
    SEARCHED,
    SMALL_PT,
    SMOOTHED,
    START,
    TINY_PT,
    UNSAFE,
    _rgb8,
    _styles,
)
from study.path_cells import Cells, as_points, is_missing, unsafe_path_cells

# A picture's size by default, and the scale from which it separates cells by lines.
PICTURE_PIXELS = 800
GRID_LINE_MIN_SCALE = 8
# Grid lines separate the cells of maps up to this many cells a side; beyond, they would be
# denser than the pixels.
GRID_LINES_MAX_CELLS = 60


def map_raster(grid: GridMap, searched: Cells | None = None) -> np.ndarray:
    """The map as an RGB array, one pixel a cell: free white, blocked black, searched pink.

    >>> map_raster(GridMap(np.eye(2, dtype=bool)))[:, :, 0]
    array([[  0, 255],
           [255,   0]], dtype=uint8)
    """
    rgb = np.empty((*grid.shape, 3), dtype=np.uint8)
    rgb[...] = _rgb8(FREE)
    rgb[grid.occupancy] = _rgb8(OBSTACLE)
    if searched is not None and len(searched):
        # Searched cells are free; a blocked one would be an error of the planner, shown black.
        hit = np.zeros(grid.shape, dtype=bool)
        hit[searched[:, 1], searched[:, 0]] = True
        rgb[hit & ~grid.occupancy] = _rgb8(SEARCHED)
    return rgb


def map_picture(
    grid: GridMap,
    *,
    scale: int | None = None,
    expanded: Any = None,
    path_cells: Any = None,
    start: tuple[int, int] | None = None,
    goal: tuple[int, int] | None = None,
    curve: Any = None,
) -> Image.Image:
    """The map as a picture at a whole number of pixels a cell (``study maps show --png`` and
    ``study solve --png``), in the colours of :func:`draw_map`.

    Parameters
    ----------
    grid : GridMap
        The map.
    scale : int, optional
        Pixels per cell; by default about ``PICTURE_PIXELS`` across the longer side, at least 1.
        At ``GRID_LINE_MIN_SCALE`` pixels or more, grey lines separate the free cells.
    expanded, path_cells : array_like of int, shape (N, 2), optional
        Searched cells (pink) and the path's cells (green).
    start, goal : tuple of int, optional
        Cells filled blue and red.
    curve : array_like of float, shape (N, 2), optional
        A smoothed path in cell units, drawn as a line over the cells.

    Examples
    --------
    >>> map_picture(GridMap(np.zeros((3, 5), dtype=bool)), scale=2).size
    (10, 6)
    """
    if scale is None:
        scale = max(1, PICTURE_PIXELS // max(grid.shape))
    if scale < 1:
        raise ValueError(f"scale must be at least 1 pixel per cell, got {scale}")
    rgb = map_raster(grid, _as_cells(expanded, grid, "searched"))
    for cells, colour in ((path_cells, PATH), (None if start is None else [start], START)):
        marked = _as_cells(cells, grid, "path")
        if marked is not None and len(marked):
            rgb[marked[:, 1], marked[:, 0]] = _rgb8(colour)
    if goal is not None:
        ((x, y),) = _as_cells([goal], grid, "goal")
        rgb[y, x] = _rgb8(GOAL)
    rgb = rgb.repeat(scale, axis=0).repeat(scale, axis=1)
    if scale >= GRID_LINE_MIN_SCALE:
        free = ~grid.occupancy.repeat(scale, axis=0).repeat(scale, axis=1)
        lines = np.zeros(free.shape, dtype=bool)
        lines[::scale, :] = True
        lines[:, ::scale] = True
        rgb[lines & free] = _rgb8(GRID_LINE)
    image = Image.fromarray(rgb, mode="RGB")
    points = as_points(curve)
    if points is not None and len(points) > 1:
        line = [(float(x) * scale, float(y) * scale) for x, y in points]
        ImageDraw.Draw(image).line(line, fill=SMOOTHED, width=max(1, scale // 4))
    return image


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
    searched = _as_cells(expanded, grid, "searched")
    rgb = map_raster(grid, searched)
    # extent puts cell (x, y) on [x, x + 1) × [y, y + 1) with y growing downwards.
    ax.imshow(rgb, extent=(0, w, h, 0), origin="upper", zorder=0)
    if grid_lines is None:
        grid_lines = max(h, w) <= GRID_LINES_MAX_CELLS
    if grid_lines:
        ax.add_collection(_grid_lines(h, w))
    handles: list[Any] = [Patch(facecolor=OBSTACLE, label="obstacle")]
    if searched is not None:
        handles.append(Patch(facecolor=SEARCHED, edgecolor=GRID_LINE, label="searched node"))
    points = as_points(path)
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
    obstacle influence ``m`` (`planners.costs.security.obstacle_influence`) is above 0. The path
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
    planners = {name: str(r.get("planner", name)) for name, r in labelled}
    styles = _styles(list(planners), planners)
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


def _grid_lines(h: int, w: int) -> LineCollection:
    vertical = [((x, 0), (x, h)) for x in range(w + 1)]
    horizontal = [((0, y), (w, y)) for y in range(h + 1)]
    return LineCollection(vertical + horizontal, colors=GRID_LINE, linewidths=0.3, zorder=1)


def _as_cells(cells: Any, grid: GridMap, what: str) -> Cells | None:
    if is_missing(cells):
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
    if is_missing(xs) or is_missing(ys):
        return np.zeros((0, 2))
    return np.column_stack([np.asarray(xs, dtype=float), np.asarray(ys, dtype=float)])


def _record_expanded(record: Mapping[str, Any]) -> Cells | None:
    xs, ys = record.get("expanded_x"), record.get("expanded_y")
    if is_missing(xs) or is_missing(ys):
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
    return "no path" if is_missing(status) else f"no path ({status})"


def _search_caption(record: Mapping[str, Any], points: np.ndarray, expanded: Cells | None) -> str:
    # The count is of expansions, as the runs table's expanded_nodes and the paper's Table II.
    parts = [] if expanded is None else [f"{len(expanded)} searched nodes"]
    if len(points):
        parts.append(f"path length {_polyline_length(points):.2f} cells")
    else:
        parts.append(_no_path(record))
    return " · ".join(parts)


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
