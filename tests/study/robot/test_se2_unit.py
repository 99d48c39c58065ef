"""The planners over the robot's pose in a unit, beside a grid planner: the same log and rows."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

import maps
from planners.errors import PlannerConfigError
from study.run.unit_benchmark import run_unit
from study.units import PlannerConfig, Unit

CONFIGS = (
    PlannerConfig("astar", "astar"),
    PlannerConfig("rrtstar-se2", "ompl-rrtstar-se2"),
    PlannerConfig("ompl-rrtstar", "ompl-rrtstar"),
    PlannerConfig("rrtconnect-se2", "ompl-rrtconnect-se2"),
)
BODY = {"robot_footprint_m": ((0.2, 0.15), (-0.2, 0.15), (-0.2, -0.15), (0.2, -0.15))}


def house_unit(**kwargs) -> Unit:
    """paper-20x20 (rooms and doorways, 0.5 m cells) for a 0.4 x 0.3 m differential drive."""
    (q,) = maps.entry("paper-20x20").queries()
    robot = {
        "robot": "box",
        "robot_radius_m": 0.15,
        "inflation_radius_m": 0.55,
        "cost_scaling_factor": 10.0,
        "robot_drive": "differential",
        **BODY,
    }
    options = {"experiment": "t", "seed": 3, "runs": 2, "time_limit_s": 0.5, "planners": CONFIGS}
    return Unit(
        map="paper-20x20", query_id=q.name, start=q.start, goal=q.goal, **(options | robot | kwargs)
    )


def test_se2_planners_run_beside_the_grid_planners_with_the_body_columns():
    outcome = run_unit(house_unit())
    rows = pd.DataFrame(outcome.rows)
    # one log, one row per run, in the unit's order of configurations
    assert rows.groupby("planner_config", sort=False).size().to_dict() == {
        c.name: 2 for c in CONFIGS
    }
    for config in CONFIGS:
        assert f"geometric_{config.name}\n" in outcome.log_text
    body = [
        "footprint_feasible",
        "body_clearance_m",
        "worst_overlap_m2",
        "turns_in_place",
        "turn_in_place_rad",
    ]
    assert rows[body].notna().all().all()
    se2 = rows[rows["planner"].str.endswith("-se2")]
    solved = se2[se2["solved"]]
    assert len(solved) >= 2 and solved["footprint_feasible"].all()
    assert (
        solved["length_cells"] >= np.hypot(*np.subtract(house_unit().goal, house_unit().start))
    ).all()
    # their work is their footprint checks
    assert (se2["motion_checks"] > 0).all() and (se2["cells_examined"] == 0).all()
    assert {p["planner_config"] for p in outcome.paths} == {c.name for c in CONFIGS}


def test_an_se2_planner_needs_a_footprint():
    unit = house_unit(robot_footprint_m=(), robot_drive="")
    with pytest.raises(PlannerConfigError, match=r"'rrtstar-se2' .* needs a footprint_m$"):
        run_unit(unit)


def test_a_car_like_robot_plans_its_curves_in_the_unit():
    configs = (
        PlannerConfig("astar", "astar"),
        PlannerConfig("car", "ompl-rrtconnect-se2", (("min_turning_radius_m", 0.4),)),
    )
    unit = house_unit(robot_drive="car-like", planners=configs, runs=1, time_limit_s=10.0)
    outcome = run_unit(unit)
    rows = pd.DataFrame(outcome.rows).set_index("planner_config")
    car = rows.loc["car"]
    (path,) = [p for p in outcome.paths if p["planner_config"] == "car"]
    # the centre's path is the curves sampled (about a centimetre apart on 0.5 m cells)
    assert len(path["points_x"]) > 100
    assert car["solved"] and car["footprint_feasible"] and car["turns_in_place"] == 0
    # its length is its curves' (sampled), at least the straight line's
    assert car["length_cells"] >= np.hypot(*np.subtract(house_unit().goal, house_unit().start))
