"""The robot's question answered from the numbers: which configuration keeps the robot clear on
the most queries, at what cost, and whether the difference is significant."""

from __future__ import annotations

import re

import pandas as pd
from hypothesis import given, settings
from hypothesis import strategies as st

from study.report.robot import (
    Robot,
    per_query_view,
    recommendation,
    robot_frame,
    robot_of,
    robot_table,
)

ROBOT = Robot("Bot", 0.3)


def _runs(values: dict[str, list[tuple[float, float, float] | None]], runs: int = 2):
    """Rows of configurations over queries q0, q1, …: (clearance m, length cells, time s) per
    query, None for a failed query."""
    rows = []
    for config, per_query in values.items():
        for q, value in enumerate(per_query):
            for run in range(runs):
                clearance, length, time = value or (float("nan"),) * 3
                rows.append(
                    {
                        "map": f"m{q % 2}",
                        "query_id": f"q{q}",
                        "planner_config": config,
                        "planner": "ompl-rrtstar" if config == "rrt*" else "astar",
                        "run": run,
                        "solved": value is not None,
                        "min_clearance_m": clearance,
                        "length_cells": length,
                        "ompl_time_s": time,
                        "robot": ROBOT.name,
                        "robot_radius_m": ROBOT.radius_m,
                    }
                )
    return pd.DataFrame(rows)


def test_the_robot_of_the_results():
    runs = _runs({"a": [(0.5, 10, 0.01)]})
    assert robot_of(runs) == ROBOT
    assert ROBOT.title == "the Bot (inscribed radius 0.300 m)"
    two = pd.concat([runs, runs.assign(robot_radius_m=0.4)])
    assert robot_of(two) is None
    assert robot_of(runs.drop(columns=["robot", "robot_radius_m"])) is None


def test_a_path_exactly_at_the_radius_keeps_the_robot_clear():
    runs = _runs({"a": [(0.3, 10, 0.01), (0.3 - 1e-6, 10, 0.01)]})
    view = per_query_view(runs, ROBOT).set_index("query_id")
    assert view.loc["q0", "clear"] and not view.loc["q1", "clear"]


def test_safest_first_then_shorter_then_faster():
    runs = _runs(
        {
            "short": [(0.05, 10, 0.001)] * 4,
            "safe-slow": [(0.4, 12, 0.05)] * 4,
            "safe-fast": [(0.4, 12, 0.01)] * 4,
            "safe-long": [(0.4, 14, 0.001)] * 4,
        }
    )
    frame = robot_frame(runs, ROBOT)
    assert list(frame["planner_config"]) == ["safe-fast", "safe-slow", "safe-long", "short"]
    assert list(frame["clear"]) == [4, 4, 4, 0]
    assert frame.set_index("planner_config").loc["safe-long", "length_ratio"] == 1.4


def test_the_paragraph_states_the_numbers_and_the_test():
    # 12 queries: "nav2" keeps the robot clear on 10 (fails 2), "theta" on 1; A* on none.
    nav2 = [(0.35, 11, 0.02)] * 10 + [None, None]
    theta = [(0.31, 9.5, 0.004)] + [(0.1, 9.5, 0.004)] * 11
    astar = [(0.05, 10, 0.002)] * 12
    runs = _runs({"astar": astar, "theta": theta, "nav2": nav2})
    text = recommendation(runs, ROBOT)
    assert "over 12 queries on 2 maps, `nav2` keeps the robot clear" in text
    assert "on the most queries: 10 of 12 (it finds no path on 2)" in text
    assert "median least clearance of 0.350 m" in text
    # Its length is over the shortest found on each query (Theta*'s 9.5 cells).
    assert "paths a median 1.16× the shortest found on each query, in a median 20.0 ms" in text
    # nav2 clear, theta not on 9 queries; theta clear, nav2 not on none.
    assert re.search(r"significantly more often than the next, `theta` \(1 of 12; sign test", text)
    assert "on the 9 queries where one of the two does and the other not: 9 against 0" in text
    assert "The shortest paths, `theta`'s (median 1.00×), keep it clear on 1 of 12" in text
    assert "On 2 of the 12 queries no configuration keeps the robot clear" in text


def test_too_few_differing_queries_are_inconclusive():
    runs = _runs({"a": [(0.4, 10, 0.01)] * 3, "b": [(0.4, 10, 0.02)] * 2 + [(0.1, 10, 0.02)]})
    assert "more often, inconclusively (too few queries differ to decide), than the next" in (
        recommendation(runs, ROBOT)
    )


def test_a_tie_says_what_broke_it():
    clear, unclear = (0.4, 12, 0.01), (0.1, 10, 0.001)
    # Both keep the robot clear on 3 queries; "fails" returns no path on the fourth, "hugs"
    # returns one the robot cannot follow: "fails" comes first.
    runs = _runs({"hugs": [clear] * 3 + [unclear], "fails": [clear] * 3 + [None]})
    text = recommendation(runs, ROBOT)
    assert "`fails` keeps the robot clear" in text
    assert "`hugs` keeps it clear as often (3 of 4, 10.0 ms); `fails` comes first for fewer" in text
    assert "paths the robot cannot follow (0 against 1)" in text
    runs = _runs({"long": [(0.4, 12, 0.001)] * 2, "short": [(0.4, 11, 0.01)] * 2})
    assert "for shorter paths (1.00× against 1.09×)" in recommendation(runs, ROBOT)


def test_a_budget_bound_time_says_so():
    runs = _runs({"rrt*": [(0.4, 10, 0.25)] * 2, "a": [(0.1, 10, 0.001)] * 2})
    assert "in a median 250 ms, its time limit" in recommendation(runs, ROBOT)
    table = robot_table(robot_frame(runs, ROBOT))
    assert list(table["time to solution, median"]) == ["250 ms, its time limit", "1.00 ms"]


@settings(max_examples=40, deadline=None)
@given(
    st.lists(
        st.lists(
            st.one_of(
                st.none(),
                st.tuples(st.floats(0.0, 1.0), st.floats(1.0, 50.0), st.floats(1e-4, 1.0)),
            ),
            min_size=4,
            max_size=4,
        ),
        min_size=1,
        max_size=4,
    )
)
def test_the_recommended_configuration_is_clear_most_often(per_config):
    runs = _runs({f"c{i}": values for i, values in enumerate(per_config)}, runs=1)
    frame = robot_frame(runs, ROBOT)
    clear = per_query_view(runs, ROBOT).groupby("planner_config")["clear"].sum()
    assert frame["clear"].iloc[0] == max(clear.max() if len(clear) else 0, 0)
    assert (frame["clear"] <= frame["solved"]).all()
    assert (frame["solved"] <= frame["queries"]).all()
    text = recommendation(runs, ROBOT)
    if frame["solved"].sum():
        assert f"`{frame['planner_config'].iloc[0]}` keeps the robot clear" in text
