"""The smoother table: configurations of one search grouped whatever their names, compared on
the queries every one of them solved."""

from __future__ import annotations

import math

import pandas as pd

from study.report.smoothers import smoother_frame, smoother_groups, smoother_table, smoother_words

SEARCH = '{"planner": "improved-hybrid-astar"}'


def _runs() -> pd.DataFrame:
    rows = []
    # Three smoothings of one search and an unrelated configuration; the odd names are on
    # purpose: grouping is by the recorded search, never by name.
    configs = {
        "0e0": ("none", SEARCH),
        "spline x": ("paper", SEARCH),
        "arcs": ("shortcut-arcs", SEARCH),
        "other": ("none", '{"planner": "astar"}'),
    }
    values = {
        # config: (length, turning, clearance, smoothing time) per query q0..q2
        "0e0": [(10, 3.0, 0.5, 0.0), (12, 4.0, 0.5, 0.0), (14, 5.0, 0.5, 0.0)],
        "spline x": [(9, 2.0, 0.3, 0.010), (11, 2.5, 0.3, 0.020), (13, 9.0, 0.3, 0.030)],
        "arcs": [(9, 1.0, 0.5, 0.001), (11, 1.5, 0.5, 0.002), (13, 1.0, 0.5, 0.003)],
        "other": [(10, 3.0, 0.5, 0.0)] * 3,
    }
    for config, (smoothing, search) in configs.items():
        for q, (length, turning, clearance, t) in enumerate(values[config]):
            for run in range(2):
                # "spline x" loses query q2: its curve met a blocked cell.
                solved = not (config == "spline x" and q == 2)
                rows.append(
                    {
                        "map": "m",
                        "query_id": f"q{q}",
                        "planner_config": config,
                        "run": run,
                        "solved": solved,
                        "smoothing": smoothing,
                        "search_config": search,
                        "length_cells": length,
                        "total_turning_rad": turning,
                        "max_curvature": 1.0,
                        "min_clearance_cells": clearance,
                        "smoothing_time_s": t,
                    }
                )
    return pd.DataFrame(rows)


def test_groups_are_one_search_with_several_smoothings():
    runs = _runs()
    assert smoother_groups(runs) == [["0e0", "spline x", "arcs"]]
    assert smoother_groups(runs.drop(columns="search_config")) == []


def test_medians_are_over_the_queries_every_smoother_solved():
    runs = _runs()
    frame = smoother_frame(runs, smoother_groups(runs)[0]).set_index("planner_config")
    assert set(frame["common_queries"]) == {2} and set(frame["queries"]) == {3}
    assert frame.loc["spline x", "valid_queries"] == 2 and frame.loc["arcs", "valid_queries"] == 3
    # q2 is left out for all: the cell path's median length is over q0 and q1 only.
    assert frame.loc["0e0", "length_cells"] == 11
    assert frame.loc["arcs", "total_turning_rad"] == 1.25
    assert math.isclose(frame.loc["spline x", "smoothing_time_s"], 0.015)


def test_the_words_say_what_the_numbers_show():
    runs = _runs()
    frame = smoother_frame(runs, smoother_groups(runs)[0])
    words = smoother_words(frame)
    assert "least turning `arcs` (1.25 rad)" in words
    assert "fastest smoother `arcs` (1.50 ms)" in words
    assert "closer to obstacles than the cell path (0.500 cells): `spline x` (0.300)" in words
    assert "queries without a valid path: `spline x` 1" in words
    table = smoother_table(runs, frame)
    assert list(table["valid paths"]) == ["3 of 3", "2 of 3", "3 of 3"]
    assert {"path length (cells)", "total turning (rad)", "smoothing time (s)"} <= set(table)


def test_a_robot_s_trip_time_is_a_column_and_the_quickest_is_named():
    # The robot's trip along each path: the arcs' curve is the quickest, the spline's slowest.
    trip = {"0e0": 30.0, "spline x": 35.0, "arcs": 25.0, "other": 30.0}
    runs = _runs().assign(travel_time_s=lambda r: r["planner_config"].map(trip))
    frame = smoother_frame(runs, ["0e0", "spline x", "arcs"])
    assert frame.set_index("planner_config")["travel_time_s"].to_dict() == {
        "0e0": 30.0,
        "spline x": 35.0,
        "arcs": 25.0,
    }
    assert "travel time (s)" in smoother_table(runs, frame).columns
    assert "quickest trip `arcs` (25.0 s)" in smoother_words(frame)


def test_without_a_robot_s_limits_there_is_no_trip_column():
    runs = _runs().assign(travel_time_s=float("nan"))
    frame = smoother_frame(runs, ["0e0", "spline x", "arcs"])
    assert "travel_time_s" not in frame and "quickest trip" not in smoother_words(frame)
