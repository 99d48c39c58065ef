"""The planner-choice view: time to solution against path quality, every planner of one map."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from study import stats
from study.columns import HIGHER_IS_BETTER, label
from study.figures.layout import _frozen, _legend_below
from study.figures.style import (
    FONT_PT,
    PAGE_IN,
    REFERENCE_LINE,
    SMALL_PT,
    budget_bound,
    configurations,
    planner_styles,
)

# Every planner's time through OMPL's clock, so that grid and sampling planners compare alike.
TIME_METRIC = "ompl_time_s"


QUALITY_METRICS = ("length_cells", "min_clearance_cells")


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


def pareto_figure(runs: pd.DataFrame, map_name: str, *, title: str | None = None) -> Figure:
    """Time to solution against path length and against minimum clearance, every planner.

    One point per configuration (the medians over the map's queries of its per-query values),
    in its colour and marker (`style.planner_styles`); a hollow marker where the time is
    budget-bound (`style.budget_bound`: an anytime planner runs to its limit, so its time is
    the budget, not a time to solution). The dashed line joins the configurations that no other
    beats on both axes (the Pareto front). The time axis is logarithmic.

    Parameters
    ----------
    runs : pandas.DataFrame
        The runs table (every map; the colours are fixed by all of its configurations).
    map_name : str
        The map (or map family, in a family view) whose runs are drawn.
    title : str, optional
        The figure's title; by default the map's name.

    Returns
    -------
    matplotlib.figure.Figure
        Two axes, a legend below them.
    """
    looks = planner_styles(configurations(runs))
    on_map = runs[runs["map"] == map_name]
    if on_map.empty:
        raise ValueError(f"no runs on map {map_name!r}")
    points = pareto_points(on_map, (TIME_METRIC, *QUALITY_METRICS))
    bound = budget_bound(on_map)
    names = [n for n in looks if n in points.index]
    fig = Figure(figsize=(PAGE_IN, 2.3 + 0.16 * -(-len(names) // 4)), layout="constrained")
    axes = fig.subplots(1, len(QUALITY_METRICS), squeeze=False)[0]
    for ax, metric in zip(axes, QUALITY_METRICS, strict=True):
        _panel(ax, points.loc[names], metric, looks, bound)
    _legend_below(fig, _handles(names, looks, bound))
    fig.suptitle(
        title or f"{map_name}: median over queries; hollow = time is the budget",
        fontsize=FONT_PT,
    )
    return _frozen(fig)


def _handles(names: Sequence[str], looks: dict, bound: frozenset[str]) -> list[Line2D]:
    """The legend's entry of each configuration: its marker, hollow where budget-bound."""
    return [
        Line2D(
            [],
            [],
            ls="none",
            marker=looks[n].marker,
            ms=4.5,
            color=looks[n].colour,
            markerfacecolor="none" if n in bound else looks[n].colour,
            label=f"{n} (budget-bound)" if n in bound else n,
        )
        for n in names
    ]


def _panel(ax: Axes, points: pd.DataFrame, metric: str, looks: dict, bound: frozenset[str]) -> None:
    x = points[TIME_METRIC].to_numpy(float) * 1e3
    y = points[metric].to_numpy(float)
    for name, xi, yi in zip(points.index, x, y, strict=True):
        look = looks[name]
        ax.plot(
            xi,
            yi,
            ls="none",
            marker=look.marker,
            ms=5,
            color=look.colour,
            markerfacecolor="none" if name in bound else look.colour,
            zorder=3,
        )
    # The front of the planners whose time is a time to solution.
    timed = np.array([n not in bound for n in points.index])
    if timed.sum() > 1:
        front = frontier(x[timed], y[timed], higher_is_better=metric in HIGHER_IS_BETTER)
        ax.plot(x[timed][front], y[timed][front], ls="--", lw=0.8, color=REFERENCE_LINE, zorder=2)
    ax.set_xscale("log")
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
) -> Figure:
    """Length against least clearance for one robot, every configuration of one map.

    One point per configuration: its median over the queries it solved of the length over the
    shortest path found on the query (x) and of the least clearance in metres (y), the marker's
    area growing with the logarithm of its median time to solution (hollow where that time is
    budget-bound). The robot's inscribed radius is a horizontal line: below it the robot's
    body meets an obstacle; the dashed line joins the configurations no other beats on both.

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

    Returns
    -------
    matplotlib.figure.Figure
    """
    looks = planner_styles(planners)
    names = [n for n in looks if n in points.index]
    points = points.loc[names]
    fig = Figure(figsize=(PAGE_IN, 3.2 + 0.16 * -(-len(names) // 4)), layout="constrained")
    ax = fig.subplots()
    x = points["length_ratio"].to_numpy(float)
    y = points["min_clearance_m"].to_numpy(float)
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
    if len(names) > 1:
        # Shorter (lower x) and clearer (higher y) is better.
        front = frontier(x, y, higher_is_better=True)
        ax.plot(x[front], y[front], ls="--", lw=0.8, color=REFERENCE_LINE, zorder=2)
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
    ax.set_xlabel("path length / shortest found on the query (median)", fontsize=SMALL_PT)
    ax.set_ylabel(f"{label('min_clearance_m')}, median", fontsize=SMALL_PT)
    ax.tick_params(which="both", labelsize=SMALL_PT)
    ax.grid(color="#e5e5e5", lw=0.5)
    _legend_below(fig, _handles(names, looks, bound))
    fig.suptitle(title, fontsize=FONT_PT)
    return _frozen(fig)
