"""The planners' groups and looks, the time-against-quality view and the convergence curves."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest
from hypothesis import given
from hypothesis import strategies as st
from matplotlib.colors import to_hex

from planners.baselines import BASELINES
from planners.registry import PLANNERS
from study import figures
from study.figures import style
from study.figures.convergence import convergence_curves, cost_over_time
from study.figures.pareto import frontier
from tests.study.figures.test_figures import LINEUP, runs_table


@pytest.fixture(scope="module")
def runs() -> pd.DataFrame:
    return runs_table().assign(time_limit_s=1.0, reference_length_cells=np.nan)


def test_every_registry_planner_has_its_group(monkeypatch):
    assert style.planner_group("improved-hybrid-astar").key == "paper"
    assert {style.planner_group(n).key for n in BASELINES} == {"sampling"}
    assert {style.planner_group(n).key for n in style.GRID_BASELINES} == {"grid"}
    assert style.GRID_BASELINES <= set(PLANNERS)
    # A grid planner registered later (an any-angle planner, say) is a field baseline.
    monkeypatch.setitem(PLANNERS, "theta-star", replace(PLANNERS["astar"], name="theta-star"))
    assert style.planner_group("theta-star").key == "field"
    looks = style.planner_styles({"t": "theta-star", "a": "astar", "h": "improved-hybrid-astar"})
    assert list(looks) == ["h", "a", "t"]
    assert [looks[n].marker for n in looks] == ["o", "s", "D"]


def test_a_configuration_keeps_its_colour_whatever_else_is_drawn(runs):
    looks = style.planner_styles(style.configurations(runs))
    assert list(looks) == list(LINEUP)
    assert len({look.colour for look in looks.values()}) == len(looks)
    ecdf = figures.ecdf_figure(runs, "search_time_s")  # the sampling planner has no value
    colours = {line.get_label(): to_hex(line.get_color()) for line in ecdf.axes[0].lines}
    assert colours == {n: looks[n].colour for n in LINEUP if n != "ompl-rrtstar"}
    pareto = figures.pareto_figure(runs, "test-10x10")
    drawn = {
        to_hex(line.get_color()) for line in pareto.axes[0].lines if line.get_marker() != "None"
    }
    assert {looks[n].colour for n in LINEUP} <= drawn


def test_an_anytime_planner_is_budget_bound_and_hollow(runs):
    assert style.budget_bound(runs) == {"ompl-rrtstar"}
    fig = figures.pareto_figure(runs, "room-64")
    hollow = [
        line.get_markerfacecolor()
        for line in fig.axes[0].lines
        if to_hex(line.get_color())
        == style.planner_styles(style.configurations(runs))["ompl-rrtstar"].colour
    ]
    assert hollow == ["none"]
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "hollow: the time is the budget" in legend


@given(st.lists(st.tuples(st.integers(0, 20), st.integers(0, 20)), min_size=1, max_size=30))
def test_the_front_is_exactly_the_undominated_points(points):
    xy = np.array(points, dtype=float)
    for higher in (False, True):
        y = -xy[:, 1] if higher else xy[:, 1]
        undominated = {
            (xy[i, 0], xy[i, 1])
            for i in range(len(xy))
            if not any(
                xy[j, 0] <= xy[i, 0] and y[j] <= y[i] and (xy[j, 0] < xy[i, 0] or y[j] < y[i])
                for j in range(len(xy))
            )
        }
        kept = frontier(xy[:, 0], xy[:, 1], higher_is_better=higher)
        assert {(xy[i, 0], xy[i, 1]) for i in kept} == undominated
        assert np.all(np.diff(xy[kept, 0]) > 0)


def test_cost_over_time_is_the_best_cost_so_far():
    rows = pd.DataFrame(
        {
            "run_id": [1, 1, 1, 2],
            "time_s": [0.1, 0.2, 0.3, 0.25],
            "best_cost": [np.inf, 5.0, 6.0, 3.0],  # a later, larger value never counts
        }
    )
    got = cost_over_time(rows, np.array([0.1, 0.2, 0.26, 0.4]))
    np.testing.assert_array_equal(got, [[np.inf, 5, 5, 5], [np.inf, np.inf, 3, 3]])


def test_convergence_divides_each_query_by_the_hybrids_length(runs):
    hybrid = runs[(runs["planner_config"] == "improved-hybrid-astar") & (runs["map"] == "room-64")]
    lengths = hybrid.groupby("query_id")["length_cells"].median()
    rows = []
    for run_id, (query, length) in enumerate(lengths.items()):
        # Every run halves its cost at 0.2 s: 2 × then 1 × the hybrid's length.
        for t, factor in ((0.1, 2.0), (0.2, 1.0)):
            rows.append(("room-64", query, "ompl-rrtstar", run_id, t, factor * length))
    progress = pd.DataFrame(
        rows, columns=["map", "query_id", "planner_config", "run_id", "time_s", "best_cost"]
    )
    curves, words = convergence_curves(progress, runs)
    assert words == "improved-hybrid-astar's path length"
    curve = curves["room-64"]["ompl-rrtstar"]
    assert curve.runs == len(lengths)
    np.testing.assert_allclose(curve.median[[0, -1]], [2.0, 1.0])
    assert curve.first_at_or_below(1.0) == pytest.approx(0.2)
    fig = figures.convergence_figure(progress, runs)
    ax = fig.axes[0]
    assert ax.get_title() == "room-64" and ax.get_xscale() == "log"
    points = [line for line in ax.lines if line.get_marker() not in ("None", None, "")]
    assert len(points) == 3  # the grid planners: the method, its ablation and A*
    with pytest.raises(ValueError, match="no progress rows"):
        figures.convergence_figure(progress.iloc[:0], runs)


def test_a_table_without_planners_names_each_configuration_by_itself():
    table = pd.DataFrame({"planner_config": ["b", "a", "b"], "length_cells": [1.0, 2.0, 3.0]})
    assert style.configurations(table) == {"b": "b", "a": "a"}
    assert sorted(style.lineup(table)) == ["a", "b"]
