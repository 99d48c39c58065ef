"""The planner-choice view: time to solution against path quality, every planner of one map.

A map's thirty-odd configurations share a handful of hues (one family per group), so the
figures name on the plot itself the ones a reader looks for: the front (the configurations that
no other beats on both axes) and those the report names (the paper's method, the fastest, the
shortest …); the legend says only what labels cannot: the groups' markers, hollow, the front's
line. :mod:`study.figures.interactive` draws the same points for the HTML report, where hovering
names every one.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

import numpy as np
import pandas as pd
from adjustText import adjust_text
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from study import stats
from study.columns import HIGHER_IS_BETTER, label
from study.figures.layout import _frozen, _legend_below
from study.figures.style import (
    FONT_PT,
    GROUPS,
    PAGE_IN,
    REFERENCE_LINE,
    SMALL_PT,
    TINY_PT,
    PlannerStyle,
    budget_bound,
    configurations,
    planner_styles,
)

# Every planner's time through OMPL's clock, so that grid and sampling planners compare alike.
TIME_METRIC = "ompl_time_s"


QUALITY_METRICS = ("length_cells", "min_clearance_cells")

# The robot figure's axes (columns of :func:`study.report.robot.robot_frame`): shorter (lower
# x) and clearer (higher y) is better.
ROBOT_AXES = ("length_ratio", "min_clearance_m")

# Between the names of configurations drawn at the same point, which share a label.
LABEL_SEPARATOR = ", "

# Label placement: a fixed number of iterations (not adjustText's default time limit), so that
# the same figure gets the same labels on a loaded machine as on an idle one.
_ADJUST_ITERATIONS = 500


def pareto_points(runs: pd.DataFrame, metrics: Sequence[str]) -> pd.DataFrame:
    """Per configuration of ``runs`` (one map): the median over queries of each metric's
    per-query value (`study.stats.per_query`), and the number of queries it solved."""
    frames = []
    for metric in metrics:
        values = stats.per_query(runs, metric)
        frames.append(values.groupby("planner_config")[metric].median())
    table = pd.concat(frames, axis=1)
    solved = runs[runs["solved"]].groupby("planner_config")["query_id"].nunique()
    return table.assign(queries=solved).dropna(subset=list(metrics))


def frontier(x: np.ndarray, y: np.ndarray, *, higher_is_better: bool) -> np.ndarray:
    """Indices of the points that no other point beats on both (lower ``x``; lower ``y``, or
    higher with ``higher_is_better``), in order of ``x``.

    >>> frontier(np.array([1, 2, 3, 4.0]), np.array([5, 3, 4, 1.0]), higher_is_better=False)
    array([0, 1, 3])
    """
    order = np.lexsort((-y if higher_is_better else y, x))
    kept, best = [], None
    for i in order:
        value = -y[i] if higher_is_better else y[i]
        if best is None or value < best:
            kept.append(i)
            best = value
    return np.array(kept, dtype=int)


def front_of(
    points: pd.DataFrame, x: str, y: str, *, excluded: frozenset[str] = frozenset()
) -> list[str]:
    """The configurations of ``points`` (indexed by configuration) on the front of ``x``
    (lower is better) against ``y`` (`study.columns.HIGHER_IS_BETTER` says which way), in
    order of ``x``, with every configuration that ties a front point exactly; those in
    ``excluded`` (budget-bound times) neither join it nor push others off it.

    >>> points = pd.DataFrame({"t": [1.0, 2, 3, 2], "length_cells": [5.0, 3, 4, 3]},
    ...                       index=list("abcd"))
    >>> front_of(points, "t", "length_cells")
    ['a', 'b', 'd']
    """
    kept = points[~points.index.isin(excluded)]
    if kept.empty:
        return []
    xs, ys = kept[x].to_numpy(float), kept[y].to_numpy(float)
    corners = {(xs[i], ys[i]) for i in frontier(xs, ys, higher_is_better=y in HIGHER_IS_BETTER)}
    on = [i for i in np.argsort(xs, kind="stable") if (xs[i], ys[i]) in corners]
    return [kept.index[i] for i in on]


def pareto_figure(
    runs: pd.DataFrame,
    map_name: str,
    *,
    title: str | None = None,
    named: Sequence[str] = (),
) -> Figure:
    """Time to solution against path length and against minimum clearance, every planner.

    One point per configuration (the medians over the map's queries of its per-query values),
    in its colour and marker (`style.planner_styles`); a hollow marker where the time is
    budget-bound (`style.budget_bound`: an anytime planner runs to its limit, so its time is
    the budget, not a time to solution). The dashed line joins the configurations that no other
    beats on both axes (the Pareto front); those and ``named`` are labelled with their names,
    placed clear of each other. The time axis is logarithmic.

    Parameters
    ----------
    runs : pandas.DataFrame
        The runs table (every map; the colours are fixed by all of its configurations).
    map_name : str
        The map (or map family, in a family view) whose runs are drawn.
    title : str, optional
        The figure's title; by default the map's name.
    named : sequence of str, optional
        Configurations to label besides the front (those the text names); any not drawn on
        this map are left out.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes, a legend of the groups and marks below them.
    """
    looks = planner_styles(configurations(runs))
    on_map = runs[runs["map"] == map_name]
    if on_map.empty:
        raise ValueError(f"no runs on map {map_name!r}")
    points = pareto_points(on_map, (TIME_METRIC, *QUALITY_METRICS))
    bound = budget_bound(on_map)
    names = [n for n in looks if n in points.index]
    points = points.loc[names]
    fig = Figure(figsize=(PAGE_IN, 3.6), layout="constrained")
    axes = fig.subplots(1, len(QUALITY_METRICS), squeeze=False)[0]
    fronts = {}
    for ax, metric in zip(axes, QUALITY_METRICS, strict=True):
        fronts[metric] = front_of(points, TIME_METRIC, metric, excluded=bound)
        _panel(ax, points, metric, looks, bound, fronts[metric])
    _legend_below(fig, _legend(names, looks, bound, front=True))
    fig.suptitle(title or f"{map_name}: median over queries", fontsize=FONT_PT)
    _frozen(fig)
    # Labels are placed once the layout has fixed the axes: placement works in display units.
    for ax, metric in zip(axes, QUALITY_METRICS, strict=True):
        shown = _labelled(names, fronts[metric], named)
        x = points[TIME_METRIC].to_numpy(float) * 1e3
        _label(ax, points.loc[shown], x, points[metric].to_numpy(float), looks, TIME_METRIC, metric)
    return fig


def _labelled(names: Sequence[str], front: Sequence[str], named: Sequence[str]) -> list[str]:
    """The configurations to label: the front and ``named``, in the order of ``names``."""
    wanted = set(front) | set(named)
    return [n for n in names if n in wanted]


def _label(
    ax: Axes,
    shown: pd.DataFrame,
    x_all: np.ndarray,
    y_all: np.ndarray,
    looks: dict[str, PlannerStyle],
    x: str,
    y: str,
) -> None:
    """Name each of ``shown``'s configurations beside its point (configurations on the same
    point share one label, their names joined by commas), the names pushed apart from each
    other and from every point drawn (``x_all``, ``y_all``, in the axes' units)."""
    scale = 1e3 if x == TIME_METRIC else 1.0
    at: dict[tuple[float, float], list[str]] = {}
    for name, row in shown.iterrows():
        at.setdefault((row[x] * scale, row[y]), []).append(name)
    texts = [
        ax.text(
            xi,
            yi,
            LABEL_SEPARATOR.join(names),
            fontsize=TINY_PT,
            color=looks[names[0]].colour if len(names) == 1 else REFERENCE_LINE,
            zorder=4,
            # Readable over the markers it may have to pass.
            bbox={"boxstyle": "round,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.75},
        )
        for (xi, yi), names in at.items()
    ]
    if not texts:
        return
    adjust_text(
        texts,
        x=x_all,
        y=y_all,
        ax=ax,
        iter_lim=_ADJUST_ITERATIONS,
        # Markers are several points wide: keep the names further off them and each other.
        expand=(1.3, 1.8),
        force_static=(0.3, 0.6),
        force_text=(0.5, 1.0),
        arrowprops={"arrowstyle": "-", "color": REFERENCE_LINE, "lw": 0.4},
    )
    _separate(ax, texts)


# Rounds of _separate before it gives up (each moves every label still overlapping once).
_SEPARATE_ROUNDS = 50


def _separate(ax: Axes, texts: list) -> None:
    """Move apart the labels adjustText left overlapping (its iterations end where they end,
    which depends on the data): the later label of an overlapping pair goes just above the
    earlier one, or just below it where above would leave the axes."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg  # not a name of this module

    canvas = ax.figure.canvas
    renderer = (
        canvas if hasattr(canvas, "get_renderer") else FigureCanvasAgg(ax.figure)
    ).get_renderer()
    frame = ax.get_window_extent(renderer)
    to_data = ax.transData.inverted()
    for _ in range(_SEPARATE_ROUNDS):
        boxes = [t.get_window_extent(renderer) for t in texts]
        moved = False
        for i, j in itertools.combinations(range(len(texts)), 2):
            a, b = boxes[i], boxes[j]
            if not a.overlaps(b):
                continue
            dy = a.y1 - b.y0 + 1.0
            if b.y1 + dy > frame.y1:
                dy = a.y0 - b.y1 - 1.0
            x, y = ax.transData.transform(texts[j].get_position())
            texts[j].set_position(to_data.transform((x, y + dy)))
            boxes[j] = texts[j].get_window_extent(renderer)
            moved = True
        if not moved:
            return


def _legend(
    names: Sequence[str], looks: dict[str, PlannerStyle], bound: frozenset[str], *, front: bool
) -> list[Line2D]:
    """What the labels do not say: each group's marker and hues, hollow, the front's line."""
    present = {looks[n].group.key for n in names}
    handles = [
        Line2D(
            [],
            [],
            ls="none",
            marker=group.marker,
            ms=4.5,
            color=group.colours[0],
            label=f"{group.title} ({sum(looks[n].group is group for n in names)})",
        )
        for group in GROUPS
        if group.key in present
    ]
    if bound & set(names):
        handles.append(
            Line2D(
                [],
                [],
                ls="none",
                marker="o",
                ms=4.5,
                color=REFERENCE_LINE,
                markerfacecolor="none",
                label="hollow: the time is the budget",
            )
        )
    if front:
        handles.append(
            Line2D([], [], ls="--", lw=0.8, color=REFERENCE_LINE, label="front (labelled)")
        )
    return handles


def _panel(
    ax: Axes,
    points: pd.DataFrame,
    metric: str,
    looks: dict[str, PlannerStyle],
    bound: frozenset[str],
    front: Sequence[str],
) -> None:
    for name, row in points.iterrows():
        look = looks[name]
        ax.plot(
            row[TIME_METRIC] * 1e3,
            row[metric],
            ls="none",
            marker=look.marker,
            ms=5,
            color=look.colour,
            markerfacecolor="none" if name in bound else look.colour,
            zorder=3,
        )
    # The front of the planners whose time is a time to solution.
    if len(front) > 1:
        ax.plot(
            points.loc[front, TIME_METRIC] * 1e3,
            points.loc[front, metric],
            ls="--",
            lw=0.8,
            color=REFERENCE_LINE,
            zorder=2,
        )
    ax.set_xscale("log")
    ax.margins(x=0.06, y=0.12)  # room for the names of the points at the edges
    ax.set_xlabel("time to solution, OMPL's clock (ms)", fontsize=SMALL_PT)
    ax.set_ylabel(label(metric), fontsize=SMALL_PT)
    better = "higher" if metric in HIGHER_IS_BETTER else "lower"
    ax.set_title(f"{label(metric)}: {better} is better; left is faster", fontsize=SMALL_PT)
    ax.tick_params(which="both", labelsize=SMALL_PT)
    ax.grid(color="#e5e5e5", lw=0.5)


def marker_areas(times_s: np.ndarray, smallest: float = 12.0, largest: float = 160.0) -> np.ndarray:
    """Marker areas (points²) growing with the logarithm of the time, from ``smallest`` for the
    fastest to ``largest`` for the slowest.

    >>> marker_areas(np.array([0.001, 0.01, 0.1])).tolist()
    [12.0, 86.0, 160.0]
    """
    logs = np.log10(np.asarray(times_s, dtype=float))
    span = np.nanmax(logs) - np.nanmin(logs)
    if not np.isfinite(span) or span == 0:
        return np.full(logs.shape, (smallest + largest) / 2)
    return smallest + (largest - smallest) * (logs - np.nanmin(logs)) / span


def robot_figure(
    points: pd.DataFrame,
    radius_m: float,
    planners: dict[str, str],
    bound: frozenset[str],
    *,
    title: str,
    named: Sequence[str] = (),
) -> Figure:
    """Length against least clearance for one robot, every configuration of one map.

    One point per configuration: its median over the queries it solved of the length over the
    shortest path found on the query (x) and of the least clearance in metres (y), the marker's
    area growing with the logarithm of its median time to solution (hollow where that time is
    budget-bound). The robot's inscribed radius is a horizontal line: below it the robot's
    body meets an obstacle; the dashed line joins the configurations no other beats on both.
    The front's configurations and ``named`` are labelled with their names.

    Parameters
    ----------
    points : pandas.DataFrame
        Indexed by configuration, with ``length_ratio``, ``min_clearance_m`` and
        ``ompl_time_s`` (:func:`study.report.robot.robot_frame` of one map).
    radius_m : float
        The robot's inscribed radius.
    planners : dict of str to str
        Configuration → planner of every configuration of the results (fixes the colours).
    bound : frozenset of str
        The budget-bound configurations.
    title : str
        The figure's title.
    named : sequence of str, optional
        Configurations to label besides the front (those the text names).

    Returns
    -------
    matplotlib.figure.Figure
    """
    looks = planner_styles(planners)
    names = [n for n in looks if n in points.index]
    points = points.loc[names]
    fig = Figure(figsize=(PAGE_IN, 4.0), layout="constrained")
    ax = fig.subplots()
    x_name, y_name = ROBOT_AXES
    x = points[x_name].to_numpy(float)
    y = points[y_name].to_numpy(float)
    areas = marker_areas(points["ompl_time_s"].to_numpy(float))
    for name, xi, yi, area in zip(names, x, y, areas, strict=True):
        look = looks[name]
        ax.scatter(
            xi,
            yi,
            s=area,
            marker=look.marker,
            color=look.colour,
            facecolors="none" if name in bound else look.colour,
            zorder=3,
        )
    front = front_of(points, x_name, y_name)
    if len(front) > 1:
        ax.plot(
            points.loc[front, x_name],
            points.loc[front, y_name],
            ls="--",
            lw=0.8,
            color=REFERENCE_LINE,
            zorder=2,
        )
    ax.axhline(radius_m, color="#b2182b", lw=0.9, zorder=1)
    ax.annotate(
        f"robot's radius {radius_m:g} m: below it the robot meets an obstacle",
        (1.0, radius_m),
        xycoords=("axes fraction", "data"),
        ha="right",
        va="bottom",
        fontsize=SMALL_PT,
        color="#b2182b",
    )
    ax.margins(x=0.06, y=0.12)
    ax.set_xlabel("path length / shortest found on the query (median)", fontsize=SMALL_PT)
    ax.set_ylabel(f"{label('min_clearance_m')}, median", fontsize=SMALL_PT)
    ax.tick_params(which="both", labelsize=SMALL_PT)
    ax.grid(color="#e5e5e5", lw=0.5)
    handles = _legend(names, looks, bound, front=True)
    handles.append(
        Line2D([], [], ls="none", marker="o", ms=2, color=REFERENCE_LINE, label="smaller: faster")
    )
    _legend_below(fig, handles)
    fig.suptitle(title, fontsize=FONT_PT)
    _frozen(fig)
    _label(ax, points.loc[_labelled(names, front, named)], x, y, looks, x_name, y_name)
    return fig
