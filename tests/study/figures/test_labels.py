"""The planner-choice figures name their front and the configurations the report names on the
plot itself, the names clear of each other, with a legend of what names cannot say."""

from __future__ import annotations

import itertools

import pandas as pd
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg

from study.columns import HIGHER_IS_BETTER
from study.figures.pareto import (
    LABEL_SEPARATOR,
    QUALITY_METRICS,
    ROBOT_AXES,
    TIME_METRIC,
    pareto_points,
)
from study.figures.style import GROUPS, budget_bound
from study.paper import IMPROVED, TRADITIONAL
from study.report import build_report
from study.report.robot import robot_frame, robot_of
from study.results import load_results


@pytest.fixture(scope="module")
def paper(study_results):
    runs, paths, manifest = load_results(study_results / "paper")
    figures = {
        block.name: block for block in build_report(runs, paths, manifest).document.figures()
    }
    return runs, figures


def undominated(points: pd.DataFrame, x: str, y: str) -> set[str]:
    """The configurations no other is at least as good as on both axes and better on one."""
    sign = -1 if y in HIGHER_IS_BETTER else 1
    return {
        a
        for a in points.index
        if not any(
            points.loc[b, x] <= points.loc[a, x]
            and sign * points.loc[b, y] <= sign * points.loc[a, y]
            and (points.loc[b, x], points.loc[b, y]) != (points.loc[a, x], points.loc[a, y])
            for b in points.index
        )
    }


def labels_on(ax) -> list:
    """The labels drawn on ``ax`` (not the robot's radius, not the empty arrows)."""
    return [t for t in ax.texts if t.get_text() and not t.get_text().startswith("robot's")]


def names_in(texts) -> list[str]:
    """The configurations the labels name (those on one point share a label)."""
    return [n for t in texts for n in t.get_text().split(LABEL_SEPARATOR)]


def check_placement(fig, ax, texts) -> None:
    renderer = FigureCanvasAgg(fig).get_renderer()
    boxes = [t.get_window_extent(renderer) for t in texts]
    for (a, box_a), (b, box_b) in itertools.combinations(zip(texts, boxes, strict=True), 2):
        assert not box_a.overlaps(box_b), (a.get_text(), b.get_text())
    page = fig.bbox
    for text, box in zip(texts, boxes, strict=True):
        assert page.x0 <= box.x0 and box.x1 <= page.x1, text.get_text()
        assert page.y0 <= box.y0 and box.y1 <= page.y1, text.get_text()


def test_the_pareto_figures_name_their_front_and_the_named_configurations(paper):
    runs, figures = paper
    names = [n for n in figures if n.startswith("pareto-")]
    assert len(names) == 3
    for name in names:
        map_name = name.removeprefix("pareto-")
        on_map = runs[runs["map"] == map_name]
        points = pareto_points(on_map, (TIME_METRIC, *QUALITY_METRICS))
        timed = points[~points.index.isin(budget_bound(on_map))]
        fig = figures[name].draw()
        for ax, metric in zip(fig.axes, QUALITY_METRICS, strict=True):
            texts = labels_on(ax)
            shown = set(names_in(texts))
            assert undominated(timed, TIME_METRIC, metric) <= shown
            assert {IMPROVED, TRADITIONAL} <= shown
            # The fastest, the shortest and the widest, which the words below the figure name.
            assert timed[TIME_METRIC].idxmin() in shown
            assert points["length_cells"].idxmin() in shown
            assert points["min_clearance_cells"].idxmax() in shown
            assert len(shown) == len(names_in(texts)) < len(points)
            check_placement(fig, ax, texts)
        legend = [t.get_text() for t in fig.legends[0].get_texts()]
        assert len(legend) <= len(GROUPS) + 2 < len(points)
        assert not set(legend) & set(points.index)


def test_the_robot_figures_name_their_front_and_the_recommended_configurations(paper):
    runs, figures = paper
    robot = robot_of(runs)
    overall = robot_frame(runs, robot)
    solved = overall[overall["solved"] > 0]
    safest = overall["planner_config"].iloc[0]
    shortest = solved.loc[solved["length_ratio"].idxmin(), "planner_config"]
    names = [n for n in figures if n.startswith("robot-")]
    assert len(names) == 3
    for name in names:
        on_map = runs[runs["map"] == name.removeprefix("robot-")]
        points = robot_frame(on_map, robot).set_index("planner_config")
        points = points[points["solved"] > 0]
        fig = figures[name].draw()
        (ax,) = fig.axes
        texts = labels_on(ax)
        shown = set(names_in(texts))
        assert undominated(points, *ROBOT_AXES) <= shown
        assert {IMPROVED, TRADITIONAL, safest, shortest} <= shown
        assert len(shown) == len(names_in(texts)) < len(points)
        check_placement(fig, ax, texts)
        legend = [t.get_text() for t in fig.legends[0].get_texts()]
        assert len(legend) <= len(GROUPS) + 3 < len(points)
        assert not set(legend) & set(points.index)
