"""The anytime planners' convergence: their best cost over time, beside the grid planners."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.lines import Line2D

from study import stats
from study.figures.layout import _frozen, _legend_below
from study.figures.style import (
    FONT_PT,
    PAGE_IN,
    REFERENCE_LINE,
    SMALL_PT,
    _natural_key,
    configurations,
    planner_group,
    planner_styles,
)

# Points of the common time grid on which every run's best cost is read.
GRID_POINTS = 80
# What a query's shortest path is, in the report's words (normalisers).
SHORTEST_WORDS = "the query's shortest path (the least median length of any configuration on it)"


def normalisers(runs: pd.DataFrame, by: str | None = None) -> tuple[pd.Series, str]:
    """Each query's length that costs are divided by, so that queries of different lengths
    combine: configuration ``by``'s path length on it (the median of its solved runs) where
    ``by`` is given and ``runs`` has it, else the query's shortest path — the least, over
    every configuration that solved it, of its median length — which every experiment has.

    Returns
    -------
    (pandas.Series, str)
        The lengths indexed by ``(map, query_id)``, and the words for what they are.

    Examples
    --------
    >>> runs = pd.DataFrame({"map": "m", "query_id": ["q0", "q0", "q0", "q1"],
    ...                      "planner_config": ["a", "a", "b", "b"], "run": [0, 1, 0, 0],
    ...                      "solved": True, "length_cells": [10.0, 12.0, 10.5, 7.0]})
    >>> lengths, words = normalisers(runs)
    >>> lengths.to_dict(), words
    ({('m', 'q0'): 10.5, ('m', 'q1'): 7.0}, "the query's shortest path (the least median \
length of any configuration on it)")
    >>> normalisers(runs, "a")[0].to_dict()
    {('m', 'q0'): 11.0}
    """
    if by is not None and by in set(runs["planner_config"]):
        per_query = stats.per_query(runs[runs["planner_config"] == by], "length_cells")
        return per_query.set_index(["map", "query_id"])["length_cells"], f"{by}'s path length"
    per_query = stats.per_query(runs, "length_cells")
    shortest = per_query.groupby(["map", "query_id"])["length_cells"].min()
    return shortest, SHORTEST_WORDS


def cost_over_time(progress: pd.DataFrame, times: np.ndarray) -> np.ndarray:
    """Each run's best cost at each of ``times``: the last value recorded at or before it
    (``inf`` before its first solution). One row per run of ``progress`` (by ``run_id``).

    >>> rows = pd.DataFrame({"run_id": [1, 1], "time_s": [0.1, 0.2], "best_cost": [5.0, 4.0]})
    >>> cost_over_time(rows, np.array([0.05, 0.1, 0.15, 0.3]))
    array([[inf,  5.,  5.,  4.]])
    """
    rows = []
    for _, run in progress.groupby("run_id", sort=True):
        t = run["time_s"].to_numpy(float)
        cost = np.minimum.accumulate(run["best_cost"].to_numpy(float))
        at = np.searchsorted(t, times, side="right") - 1
        rows.append(np.where(at >= 0, cost[np.clip(at, 0, None)], math.inf))
    return np.array(rows) if rows else np.zeros((0, len(times)))


@dataclass(frozen=True)
class Curve:
    """One anytime planner's normalised best cost over time on one map: quartiles over every
    run of every query (``inf`` where fewer than that share of the runs has a solution)."""

    times_s: np.ndarray
    q1: np.ndarray
    median: np.ndarray
    q3: np.ndarray
    runs: int

    def first_at_or_below(self, level: float) -> float:
        """The first time the median is at most ``level`` (NaN if never)."""
        hit = np.flatnonzero(self.median <= level)
        return float(self.times_s[hit[0]]) if hit.size else math.nan


def convergence_curves(
    progress: pd.DataFrame,
    runs: pd.DataFrame,
    *,
    normaliser: str | None = "improved-hybrid-astar",
) -> tuple[dict[str, dict[str, Curve]], str]:
    """Every anytime planner's :class:`Curve` on every map of ``progress``.

    Each run's best cost is divided by its query's length (:func:`normalisers`, by the
    configuration ``normaliser`` where it ran, else by the query's shortest path), read on a
    common logarithmic time grid (:func:`cost_over_time`) and summarised over every run of
    every query of the map ("inverted CDF" quantiles, which never interpolate towards an
    unsolved run's ``inf``). Queries without a normalising length are left out.

    Returns
    -------
    (dict, str)
        map → configuration → curve, maps and configurations in the report's order; and the
        words for what costs were divided by.
    """
    lengths, words = normalisers(runs, normaliser)
    order = planner_styles(configurations(runs))
    curves: dict[str, dict[str, Curve]] = {}
    for map_name in sorted(set(progress["map"]), key=_natural_key):
        on_map = progress[progress["map"] == map_name]
        if map_name not in lengths.index.get_level_values(0):
            continue
        scale = lengths.loc[map_name]
        low = max(float(on_map["time_s"].min()), 1e-4)
        times = np.geomspace(low, max(float(on_map["time_s"].max()), low), GRID_POINTS)
        curves[map_name] = {}
        for name in [n for n in order if n in set(on_map["planner_config"])]:
            rows = on_map[on_map["planner_config"] == name]
            rows = rows.assign(best_cost=rows["best_cost"] / rows["query_id"].map(scale))
            costs = cost_over_time(rows.dropna(subset=["best_cost"]), times)
            if len(costs):
                q1, med, q3 = np.quantile(costs, [0.25, 0.5, 0.75], axis=0, method="inverted_cdf")
                curves[map_name][name] = Curve(times, q1, med, q3, len(costs))
    return curves, words


def convergence_figure(
    progress: pd.DataFrame,
    runs: pd.DataFrame,
    *,
    normaliser: str | None = "improved-hybrid-astar",
) -> Figure:
    """Per map, each anytime planner's best cost over time against the grid planners.

    The curves of :func:`convergence_curves`: the median over every run of every query of the
    map as a line, the interquartile range as a band; where fewer than half the runs have a
    solution, the median is undefined and nothing is drawn. The grid planners (one answer
    each) are points at their median time and normalised length over queries.

    Parameters
    ----------
    progress : pandas.DataFrame
        The progress rows (:func:`study.report.ompl_progress.load_progress`).
    runs : pandas.DataFrame
        The runs table (the grid planners' points, the lengths, the colours).
    normaliser : str or None
        The configuration whose path length each query's costs are divided by (where the
        results have it; else, and with ``None``, each query's shortest path).

    Returns
    -------
    matplotlib.figure.Figure
        One axes per map with progress rows.

    Raises
    ------
    ValueError
        If ``progress`` has no rows.
    """
    if progress.empty:
        raise ValueError("no progress rows: no anytime planner was run")
    looks = planner_styles(configurations(runs))
    curves, words = convergence_curves(progress, runs, normaliser=normaliser)
    lengths, _ = normalisers(runs, normaliser)
    map_names = list(curves)
    cols = max(1, min(3, len(map_names)))
    rows = max(1, -(-len(map_names) // cols))
    anytime = list(dict.fromkeys(n for c in curves.values() for n in c))
    grid = [n for n in looks if planner_group(configurations(runs)[n]).key != "sampling"]
    fig = Figure(figsize=(PAGE_IN, 1.9 * rows + 0.5), layout="constrained")
    axes = fig.subplots(rows, cols, squeeze=False).ravel()
    for ax in axes[len(map_names) :]:
        ax.set_visible(False)
    for ax, map_name in zip(axes, map_names, strict=False):
        for name, curve in curves[map_name].items():
            look = looks[name]
            ms = curve.times_s * 1e3
            ax.plot(
                ms,
                np.where(np.isfinite(curve.median), curve.median, np.nan),
                color=look.colour,
                ls=look.line,
                lw=1.1,
            )
            ok = np.isfinite(curve.q1) & np.isfinite(curve.q3)
            ax.fill_between(
                ms,
                np.where(ok, curve.q1, np.nan),
                np.where(ok, curve.q3, np.nan),
                color=look.colour,
                alpha=0.18,
                lw=0,
            )
        _grid_points(ax, runs[runs["map"] == map_name], grid, looks, lengths.loc[map_name])
        ax.axhline(1.0, color=REFERENCE_LINE, lw=0.6, ls=":", zorder=0)
        ax.set_xscale("log")
        ax.set_title(map_name, fontsize=FONT_PT)
        ax.set_xlabel("time (ms)", fontsize=SMALL_PT)
        ax.set_ylabel("cost / query's length", fontsize=SMALL_PT)
        ax.tick_params(which="both", labelsize=SMALL_PT)
        ax.grid(color="#e5e5e5", lw=0.5)
    handles = [
        Line2D([], [], color=looks[n].colour, ls=looks[n].line, lw=1.2, label=n) for n in anytime
    ]
    shown = set(runs.loc[runs["map"].isin(map_names), "planner_config"])
    handles += [
        Line2D([], [], ls="none", marker=looks[n].marker, ms=4, color=looks[n].colour, label=n)
        for n in grid
        if n in shown
    ]
    _legend_below(fig, handles)
    fig.suptitle(
        f"best cost ÷ {words}: median (line) and IQR (band) over runs and queries; "
        "grid planners as points",
        fontsize=FONT_PT,
    )
    return _frozen(fig)


def _grid_points(ax, on_map: pd.DataFrame, grid: list[str], looks: dict, scale: pd.Series) -> None:
    times = stats.per_query(on_map, "ompl_time_s").set_index(["planner_config", "query_id"])
    lengths = stats.per_query(on_map, "length_cells").set_index(["planner_config", "query_id"])
    for name in grid:
        if name not in times.index.get_level_values(0):
            continue
        t = times.loc[name, "ompl_time_s"]
        cost = lengths.loc[name, "length_cells"] / scale.reindex(lengths.loc[name].index)
        if cost.notna().any():
            look = looks[name]
            ax.plot(
                float(t.median()) * 1e3,
                float(cost.median()),
                ls="none",
                marker=look.marker,
                ms=4,
                color=look.colour,
                zorder=3,
            )
