"""The robot section decides on the footprint where the robot has one, with the inscribed
radius's reading beside it, on planted runs whose answers are known."""

from __future__ import annotations

import pandas as pd
import pytest

from study.report.robot import rank_agreement, recommendation, robot_frame, robot_of


def planted() -> pd.DataFrame:
    """Three queries; ``wide`` keeps its footprint clear on all three, ``hugging`` passes the
    disc test on all three (clearance above the radius) but its footprint meets an obstacle on
    two; ``hugging`` is shorter and ``wide`` slower to travel."""
    rows = []
    for q in range(3):
        for config, clearance, feasible, length, travel in (
            ("wide", 0.5, True, 12.0, 30.0 + q),
            ("hugging", 0.3, q == 0, 10.0, 20.0 + q),
        ):
            rows.append(
                {
                    "map": "m",
                    "query_id": f"q{q}",
                    "planner_config": config,
                    "planner": "astar",
                    "run": 0,
                    "solved": True,
                    "robot": "Box",
                    "robot_radius_m": 0.27,
                    "min_clearance_m": clearance,
                    "length_cells": length,
                    "ompl_time_s": 0.001,
                    "footprint_feasible": feasible,
                    "travel_time_s": travel,
                }
            )
    return pd.DataFrame(rows)


def test_the_footprint_decides_and_the_disc_reading_stands_beside_it():
    runs = planted()
    robot = robot_of(runs)
    assert robot.body
    frame = robot_frame(runs, robot).set_index("planner_config")
    assert frame.loc["wide", "clear"] == 3 and frame.loc["hugging", "clear"] == 1
    assert frame.loc["hugging", "disc_clear"] == 3
    assert frame.index[0] == "wide"
    text = recommendation(runs, robot)
    assert "`wide` keeps the robot clear of every obstacle (its footprint" in text
    assert "would keep it clear on 3 of 3" in text
    # hugging's two paths the disc passes and the footprint does not
    assert "passes 2 query paths whose footprint meets an obstacle" in text


def test_without_a_footprint_the_disc_decides():
    runs = planted().drop(columns=["footprint_feasible", "travel_time_s"])
    robot = robot_of(runs)
    assert not robot.body
    frame = robot_frame(runs, robot).set_index("planner_config")
    assert frame.loc["hugging", "clear"] == 3 == frame.loc["wide", "clear"]
    assert "minimum clearance at least 0.270 m" in recommendation(runs, robot)


def test_rankings_by_length_and_by_travel_time_agree_as_kendall_s_tau_says():
    runs = planted()
    view = runs.assign(travel_time_s=runs["travel_time_s"] * 0 + [5.0, 9.0] * 3)
    # wide: longer and (now) faster; hugging: shorter and slower: the orders are reversed
    assert rank_agreement(view) == pytest.approx({"m": -1.0})
    assert rank_agreement(runs) == pytest.approx({"m": 1.0})


def test_rankings_are_compared_on_the_queries_every_configuration_solved():
    runs = planted()
    # hugging fails q1 and q2, where wide's paths are short and slow: over its own queries
    # wide would be the shorter and the slower (tau -1); on q0, the one both solved, it is
    # longer and slower (the same order).
    hugging = runs["planner_config"] == "hugging"
    runs = runs[~(hugging & runs["query_id"].isin(["q1", "q2"]))].copy()
    wide_late = (runs["planner_config"] == "wide") & runs["query_id"].isin(["q1", "q2"])
    runs.loc[wide_late, ["length_cells", "travel_time_s"]] = [5.0, 50.0]
    assert rank_agreement(runs) == pytest.approx({"m": 1.0})


def test_the_words_say_how_a_path_of_poses_is_swept_where_a_planner_plans_them():
    runs = planted()
    robot = robot_of(runs)
    assert "turning in place at its corners)" in recommendation(runs, robot)
    runs.loc[runs["planner_config"] == "wide", "planner"] = "ompl-rrtstar-se2"
    text = recommendation(runs, robot)
    assert "or to the planned headings on a path of poses" in text
