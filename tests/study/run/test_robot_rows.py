"""Every row records the grid's cell size and the robot the experiment plans for; the database
records the robot as experiment properties."""

from __future__ import annotations

import math
import sqlite3

import maps
from study.results import ResultStore
from study.run.unit_benchmark import run_unit
from study.units import PlannerConfig, Unit, load_unit_map


def _unit(**robot) -> Unit:
    (query,) = maps.entry("paper-20x20").queries()
    return Unit(
        experiment="robot-test",
        map="paper-20x20",
        query_id=query.name,
        start=query.start,
        goal=query.goal,
        planners=(
            PlannerConfig("astar", "astar"),
            PlannerConfig(
                "nav2", "nav2-smac-2d", {"robot_radius_m": robot.get("robot_radius_m", 0.1)}
            ),
        ),
        seed=3,
        runs=1,
        time_limit_s=1.0,
        resolution_m=0.25,
        **robot,
    )


def test_rows_and_database_record_the_robot_and_the_cell_size(tmp_path):
    unit = _unit(
        robot="Bot = with; odd name",
        robot_radius_m=0.3,
        inflation_radius_m=0.6,
        cost_scaling_factor=4.0,
    )
    outcome = run_unit(unit)
    assert len(outcome.rows) == 2
    for row in outcome.rows:
        # The map is resampled from 0.5 m to 0.25 m cells: the row says which it planned on.
        assert row["cell_size_m"] == 0.25
        assert row["robot"] == "Bot = with; odd name"
        assert (row["robot_radius_m"], row["inflation_radius_m"]) == (0.3, 0.6)
        assert row["cost_scaling_factor"] == 4.0
    store = ResultStore(tmp_path / "r")
    store.commit(outcome)
    runs = store.read_runs()
    assert set(runs["robot_radius_m"]) == {0.3} and set(runs["cell_size_m"]) == {0.25}
    with sqlite3.connect(store.database) as con:
        robot, radius = con.execute("SELECT robot, robot_radius_m FROM experiments").fetchone()
    # OMPL's converter would cut a property at " = " and the log at ";": both replaced.
    assert robot == "Bot - with, odd name" and radius == 0.3


def test_rows_without_a_robot_say_so():
    (row, _) = run_unit(_unit()).rows
    assert row["robot"] == "" and math.isnan(row["robot_radius_m"])
    assert math.isnan(row["inflation_radius_m"]) and math.isnan(row["cost_scaling_factor"])
    assert row["cell_size_m"] == 0.25


def test_the_database_carries_odd_map_and_query_names_whole_but_for_the_log_s_separators(
    tmp_path,
):
    path = tmp_path / "hotel = L1; v2.map"
    path.write_text("type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n")
    unit = Unit(
        experiment="odd = study",
        map=str(path),
        query_id="q = 1",
        start=(0, 0),
        goal=(3, 2),
        planners=(PlannerConfig("astar", "astar"),),
        seed=3,
        runs=1,
        time_limit_s=1.0,
    )
    outcome = run_unit(unit)
    (row,) = outcome.rows
    assert (row["map"], row["query_id"]) == (str(path), "q = 1")
    store = ResultStore(tmp_path / "r")
    store.commit(outcome)
    with sqlite3.connect(store.database) as con:
        got = con.execute("SELECT study, map, query_id FROM experiments").fetchone()
    assert got == ("odd - study", str(path).replace(" = ", " - ").replace(";", ","), "q - 1")


def test_a_robot_with_a_body_gets_the_footprint_and_the_trip_of_each_run_s_path():
    from study.robot.body import Body, Footprint, Limits
    from study.robot.motion import map_metres
    from study.robot.sweep import sweep
    from study.robot.trip import trip

    limits = (0.8, 0.5, 1.0, 1.0, 0.4)
    footprint = ((0.2, 0.15), (-0.2, 0.15), (-0.2, -0.15), (0.2, -0.15))
    unit = _unit(
        robot="box",
        robot_radius_m=0.15,
        inflation_radius_m=0.3,
        cost_scaling_factor=10.0,
        robot_footprint_m=footprint,
        robot_drive="differential",
        robot_limits=limits,
    )
    outcome = run_unit(unit)
    body = Body(Footprint(footprint), "differential", Limits(*limits), "box")
    grid = load_unit_map(unit)
    by_config = {path["planner_config"]: path for path in outcome.paths}
    for row in outcome.rows:
        path = by_config[row["planner_config"]]
        metres = map_metres(grid, list(zip(path["points_x"], path["points_y"], strict=True)))
        swept, timed = sweep(grid, body, metres), trip(metres, body)
        assert row["footprint_feasible"] == swept.feasible
        assert math.isclose(row["body_clearance_m"], swept.min_clearance_m)
        assert row["turns_in_place"] == swept.turns_in_place
        assert math.isclose(row["travel_time_s"], timed.time_s)
        assert row["stops"] == timed.stops
        assert row["travel_time_s"] > row["length_cells"] * 0.25 / 0.8  # never above top speed


def test_a_disc_robot_has_no_body_columns():
    disc = {"inflation_radius_m": 0.6, "cost_scaling_factor": 4.0}
    (row, _) = run_unit(_unit(robot="disc", robot_radius_m=0.3, **disc)).rows
    assert "footprint_feasible" not in row or row["footprint_feasible"] is None
    assert math.isnan(row.get("travel_time_s", math.nan))
