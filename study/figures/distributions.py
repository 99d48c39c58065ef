"""Distributions over queries: ECDF and box plots of a metric for every planner."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any, Literal

import numpy as np
import pandas as pd
from matplotlib import cbook
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.figure import Figure
from matplotlib.lines import Line2D
from matplotlib.ticker import FuncFormatter, LogLocator

from study import stats
from study.columns import label
from study.figures.layout import LEGEND_HANDLE_IN, LEGEND_ROW_IN, _panel_figure, _text_width_in
from study.figures.style import (
    FONT_PT,
    PAGE_IN,
    SMALL_PT,
    TINY_PT,
    _natural_key,
    _styles,
    configurations,
    lineup,
)

BOX_HEIGHT = 0.6


# Log axes spanning at most this factor label their minor ticks at 2 and 5 as well.
MINOR_LABEL_MAX_SPAN = 20.0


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
        Configurations, in the legend's order; by default every one in ``runs``, grouped
        (`style.lineup`).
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
    styles = _styles(names, configurations(runs))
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
        ax.set_xlabel(label(metric), fontsize=SMALL_PT)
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
    styles = _styles(names, configurations(runs))
    label_in = max(_text_width_in(n, TINY_PT) for n in names)
    fig, axes = _panel_figure(
        len(panels), panel_h_in=0.12 * len(names) + 0.1, left_in=label_in + 0.15, row_labels=True
    )
    for ax, (panel, values) in zip(axes, panels.items(), strict=True):
        rows = [i for i, n in enumerate(names) if n in values]
        _boxes(ax, [values[names[i]] for i in rows], rows, [styles[names[i]][0] for i in rows])
        _value_axis(ax, values, log)
        ax.set_title(panel, fontsize=FONT_PT)
        ax.set_xlabel(label(metric), fontsize=SMALL_PT)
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
    present = lineup(runs)  # grouped, as every figure and table orders them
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
