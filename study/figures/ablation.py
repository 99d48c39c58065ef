"""The ablation chart: each component's contribution, as the ratio of the method without it
to the full method."""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import FixedLocator, FuncFormatter, NullLocator

from study import stats
from study.figures.layout import _frozen
from study.figures.style import (
    FONT_PT,
    PAGE_IN,
    PALETTE,
    REFERENCE_LINE,
    SMALL_PT,
    _metric_name,
    _natural_key,
)

# The ablation's ratio axes reach at least this factor either side of 1.
MIN_RATIO_REACH = 1.3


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
) -> Figure:
    """Each component's contribution: the ablated method against the full one, per map.

    For every metric (one panel each), every ablation (one row each) and every map (one marker
    colour each): the ratio ablation / full of `study.stats.reduction` (the Hodges–Lehmann
    centre of the per-query log-ratios, whose percentage is ``100 · (1 - ratio)``), with its
    interval as whiskers. Above 1 the ablation has the larger value: for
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
                r = stats.reduction(on_map, metric, full, name, confidence=confidence)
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
        f"ratio to {full} over queries, {confidence:.0%} interval",
        fontsize=FONT_PT,
    )
    return _frozen(fig)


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
