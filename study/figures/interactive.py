"""The planner-choice views for the HTML report, interactive: hovering a point names its
configuration and gives its numbers (Bokeh).

The same points, fronts, colours and markers as the static figures of
:mod:`study.figures.pareto`, which this module reuses; only the drawing differs. A figure is a
Bokeh model; :func:`embed` makes the HTML of one and :func:`library` the script that every
embedded model needs, inlined once per page so that the page works offline and stays one file
(Bokeh's core script alone, without its widgets, tables or maths).

>>> points = pd.DataFrame({"length_ratio": [1.0, 1.2], "min_clearance_m": [0.3, 0.5],
...                        "ompl_time_s": [0.01, 0.02], "solved": [3, 3], "clear": [2, 3],
...                        "queries": [3, 3]}, index=["astar", "improved-hybrid-astar"])
>>> plot = robot_plot(points, 0.27, {n: n for n in points.index}, frozenset(), title="t")
>>> sorted(r.name for r in plot.renderers if r.name)
['front', 'grid', 'paper']
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np
import pandas as pd
from bokeh.embed import components
from bokeh.layouts import row
from bokeh.models import ColumnDataSource, HoverTool, Model, Span
from bokeh.plotting import figure
from bokeh.resources import Resources

from study.columns import HIGHER_IS_BETTER, label
from study.figures.pareto import (
    QUALITY_METRICS,
    ROBOT_AXES,
    TIME_METRIC,
    front_of,
    marker_areas,
    pareto_points,
)
from study.figures.style import (
    GROUPS,
    REFERENCE_LINE,
    PlannerStyle,
    budget_bound,
    configurations,
    planner_styles,
)
from study.report import human

# Bokeh's names for the groups' matplotlib markers.
_MARKERS = {"o": "circle", "s": "square", "D": "diamond", "^": "triangle"}

PLOT_HEIGHT_PX = 360


def library() -> str:
    """The ``<script>`` of Bokeh's core library, inlined (no network), for a page's head."""
    return Resources(mode="inline", components=["bokeh"]).render_js()


def embed(model: Model) -> str:
    """The HTML of one model: its ``<div>`` and the ``<script>`` that draws it there (the page
    must hold :func:`library` before it)."""
    script, div = components(model)
    return div + script


def _points_source(
    points: pd.DataFrame, looks: Mapping[str, PlannerStyle], bound: frozenset[str]
) -> dict[str, list]:
    """The columns every point carries for hovering: its name, group and look (hollow where
    its time is budget-bound)."""
    names = list(points.index)
    return {
        "configuration": names,
        "group": [looks[n].group.title for n in names],
        "colour": [looks[n].colour for n in names],
        "fill": [0.0 if n in bound else 0.85 for n in names],
        "budget": [", budget-bound: its time is its limit" if n in bound else "" for n in names],
    }


def _scatter(plot, points: pd.DataFrame, columns: dict, looks, x: np.ndarray, y: np.ndarray):
    """One scatter renderer per group (its marker), named by the group's key."""
    names = list(points.index)
    renderers = []
    for group in GROUPS:
        rows = [i for i, n in enumerate(names) if looks[n].group is group]
        if not rows:
            continue
        data = {key: [values[i] for i in rows] for key, values in columns.items()}
        data.update(x=x[rows], y=y[rows])
        renderers.append(
            plot.scatter(
                "x",
                "y",
                source=ColumnDataSource(data),
                marker=_MARKERS[group.marker],
                size="size" if "size" in data else 9,
                line_color="colour",
                fill_color="colour",
                fill_alpha="fill",
                line_width=1.5,
                legend_label=group.title,
                name=group.key,
            )
        )
    return renderers


def _front_line(plot, xs: Sequence[float], ys: Sequence[float]) -> None:
    if len(xs) > 1:
        plot.line(
            list(xs),
            list(ys),
            line_dash="dashed",
            line_color=REFERENCE_LINE,
            legend_label="front",
            name="front",
        )


def _finish(plot, renderers, tooltips: list[tuple[str, str]]) -> None:
    plot.add_tools(HoverTool(renderers=renderers, tooltips=tooltips))
    plot.legend.location = "top_right"
    plot.legend.label_text_font_size = "8pt"
    plot.legend.click_policy = "hide"
    plot.title.text_font_size = "10pt"


def pareto_plot(runs: pd.DataFrame, map_name: str, *, title: str | None = None) -> Model:
    """The interactive :func:`study.figures.pareto.pareto_figure`: two panels, time to
    solution against path length and against minimum clearance, every configuration of one
    map; hovering a point names it and gives its medians and its queries solved.

    Parameters
    ----------
    runs : pandas.DataFrame
        The runs table (every map; the colours are fixed by all of its configurations).
    map_name : str
        The map (or map family) whose runs are drawn.
    title : str, optional
        The first panel's title; by default the map's name.

    Returns
    -------
    bokeh.model.Model
        A row of two plots.
    """
    looks = planner_styles(configurations(runs))
    on_map = runs[runs["map"] == map_name]
    if on_map.empty:
        raise ValueError(f"no runs on map {map_name!r}")
    points = pareto_points(on_map, (TIME_METRIC, *QUALITY_METRICS))
    points = points.loc[[n for n in looks if n in points.index]]
    bound = budget_bound(on_map)
    columns = _points_source(points, looks, bound)
    columns["time"] = [human.duration(v) for v in points[TIME_METRIC]]
    columns["queries"] = [str(int(q)) for q in points["queries"]]
    for metric in QUALITY_METRICS:
        columns[metric] = [human.sig(v) for v in points[metric]]
    tooltips = [
        ("configuration", "@configuration (@group@budget)"),
        ("time to solution", "@time"),
        *[(label(m), f"@{m}") for m in QUALITY_METRICS],
        ("queries solved", "@queries"),
    ]
    plots = []
    x = points[TIME_METRIC].to_numpy(float) * 1e3
    for i, metric in enumerate(QUALITY_METRICS):
        better = "higher" if metric in HIGHER_IS_BETTER else "lower"
        heading = f"{label(metric)}: {better} is better; left is faster"
        plot = figure(
            title=f"{title or map_name} — {heading}" if i == 0 else heading,
            x_axis_type="log",
            x_axis_label="time to solution, OMPL's clock (ms)",
            y_axis_label=label(metric),
            height=PLOT_HEIGHT_PX,
            sizing_mode="stretch_width",
            tools="pan,wheel_zoom,box_zoom,reset",
        )
        y = points[metric].to_numpy(float)
        renderers = _scatter(plot, points, columns, looks, x, y)
        front = front_of(points, TIME_METRIC, metric, excluded=bound)
        _front_line(plot, points.loc[front, TIME_METRIC] * 1e3, points.loc[front, metric])
        _finish(plot, renderers, tooltips)
        plots.append(plot)
    return row(plots, sizing_mode="stretch_width")


def robot_plot(
    points: pd.DataFrame,
    radius_m: float,
    planners: Mapping[str, str],
    bound: frozenset[str],
    *,
    title: str,
) -> Model:
    """The interactive :func:`study.figures.pareto.robot_figure`: length over the shortest
    found against least clearance, the marker's size by time to solution, the robot's radius
    drawn; hovering a point names its configuration and gives its numbers.

    Parameters
    ----------
    points : pandas.DataFrame
        Indexed by configuration, with ``length_ratio``, ``min_clearance_m``, ``ompl_time_s``,
        ``solved``, ``clear`` and ``queries`` (:func:`study.report.robot.robot_frame` of one
        map).
    radius_m : float
        The robot's inscribed radius.
    planners : mapping of str to str
        Configuration → planner of every configuration of the results (fixes the colours).
    bound : frozenset of str
        The budget-bound configurations.
    title : str
        The plot's title.

    Returns
    -------
    bokeh.model.Model
    """
    looks = planner_styles(planners)
    points = points.loc[[n for n in looks if n in points.index]]
    columns = _points_source(points, looks, bound)
    x_name, y_name = ROBOT_AXES
    # Bokeh's size is a diameter in pixels; matplotlib's area is in points².
    columns["size"] = list(np.sqrt(marker_areas(points["ompl_time_s"].to_numpy(float))) * 1.3)
    columns["time"] = [human.duration(v) for v in points["ompl_time_s"]]
    columns["length"] = [human.ratio(v) for v in points[x_name]]
    columns["clearance"] = [human.sig(v) for v in points[y_name]]
    columns["clear_on"] = [
        f"{int(c)} of {int(q)}" for c, q in zip(points["clear"], points["queries"], strict=True)
    ]
    plot = figure(
        title=f"{title} (marker size: time to solution)",
        x_axis_label="path length / shortest found on the query (median)",
        y_axis_label=f"{label('min_clearance_m')}, median",
        height=PLOT_HEIGHT_PX + 60,
        sizing_mode="stretch_width",
        tools="pan,wheel_zoom,box_zoom,reset",
    )
    x, y = points[x_name].to_numpy(float), points[y_name].to_numpy(float)
    renderers = _scatter(plot, points, columns, looks, x, y)
    front = front_of(points, x_name, y_name)
    _front_line(plot, points.loc[front, x_name], points.loc[front, y_name])
    plot.add_layout(Span(location=radius_m, dimension="width", line_color="#b2182b"))
    _finish(
        plot,
        renderers,
        [
            ("configuration", "@configuration (@group@budget)"),
            ("robot clear on", "@clear_on queries"),
            ("least clearance", "@clearance m"),
            ("length / shortest found", "@length"),
            ("time to solution", "@time"),
        ],
    )
    return plot
