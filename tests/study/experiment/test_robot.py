"""The experiment's robot: parsed and checked like every setting, given to the planners that take
its size, recorded with every unit."""

from __future__ import annotations

import numpy as np
import pytest

import maps
from study.experiment import ExperimentError, load_experiment
from tests.study.experiment.test_experiment import write

NAV2 = "{n: {planner: nav2-smac-2d}, t: {planner: nav2-theta-star}, a: {planner: astar}}"


def test_the_robot_reaches_the_planners_that_take_its_size_and_every_unit(tmp_path):
    path = write(
        tmp_path,
        robot="{name: 'Test bot', radius_m: 0.4, inflation_radius_m: 0.9, cost_scaling_factor: 3}",
        planners=NAV2,
    )
    (unit,) = load_experiment(path).units()
    assert (unit.robot, unit.robot_radius_m, unit.inflation_radius_m) == ("Test bot", 0.4, 0.9)
    assert unit.cost_scaling_factor == 3.0
    by_name = {c.name: c.param_dict for c in unit.planners}
    for name in ("n", "t"):
        assert by_name[name]["robot_radius_m"] == 0.4
        assert by_name[name]["inflation_radius_m"] == 0.9
        assert by_name[name]["cost_scaling_factor"] == 3.0
    # A* has no robot parameter: nothing is added to it.
    assert "robot_radius_m" not in by_name["a"]


def test_nav2_defaults_and_a_configuration_of_its_own(tmp_path):
    path = write(
        tmp_path,
        robot="{radius_m: 0.2}",
        planners="{n: {planner: nav2-smac-2d, robot_radius_m: 0.3}, t: {planner: nav2-theta-star}}",
    )
    experiment = load_experiment(path)
    assert experiment.robot.inflation_radius_m == 0.55
    assert experiment.robot.cost_scaling_factor == 10.0
    (unit,) = experiment.units()
    params = {c.name: c.param_dict for c in unit.planners}
    # The configuration's own radius wins; the unit still records the experiment's robot.
    assert params["n"]["robot_radius_m"] == 0.3 and params["t"]["robot_radius_m"] == 0.2
    assert unit.robot_radius_m == 0.2 and unit.robot == ""


def test_no_robot_leaves_units_without_one(tmp_path):
    (unit,) = load_experiment(write(tmp_path)).units()
    assert unit.robot == "" and unit.robot_radius_m is None
    assert unit.inflation_radius_m is None and unit.cost_scaling_factor is None


def test_the_robot_changes_the_unit_key(tmp_path):
    a = load_experiment(write(tmp_path, name="a.yaml", robot="{radius_m: 0.2}")).units()[0]
    b = load_experiment(write(tmp_path, name="b.yaml", robot="{radius_m: 0.3}")).units()[0]
    assert a.key() != b.key()


@pytest.mark.parametrize(
    ("robot", "expected"),
    [
        ("{name: x}", "robot.radius_m: missing (the robot's inscribed radius in metres)"),
        ("{radius_m: 0}", "robot.radius_m: expected a number > 0, got 0"),
        ("{radius_m: -0.1}", "robot.radius_m: expected a number > 0, got -0.1"),
        ("{radius_m: .nan}", "robot.radius_m: expected a number > 0, got nan"),
        ("{radius_m: '0.27'}", "robot.radius_m: expected a number > 0, got '0.27'"),
        (
            "{radius_m: 0.27, radius_cm: 27}",
            "robot.radius_cm: unknown key (did you mean 'radius_m'?)",
        ),
        (
            "{radius_m: 0.3, inflation_radius_m: 0.2}",
            "robot.inflation_radius_m: 0.2 m is below the robot's radius_m 0.3 m",
        ),
        (
            "{radius_m: 0.3, cost_scaling_factor: 0}",
            "robot.cost_scaling_factor: expected a number > 0, got 0",
        ),
        ("{radius_m: 0.3, name: [a]}", "robot.name: expected text, got ['a']"),
        ("0.27", "robot: expected a mapping of name, radius_m, inflation_radius_m"),
    ],
)
def test_a_robot_mistake_is_one_line_naming_the_key(tmp_path, robot, expected):
    path = write(tmp_path, robot=robot)
    with pytest.raises(ExperimentError) as info:
        load_experiment(path)
    message = str(info.value)
    assert "\n" not in message and message.startswith(f"{path}: ")
    assert expected in message
    assert len(info.value.problems) == 1


def test_the_shipped_experiments_plan_for_the_hotel_robot():
    for name in ("paper", "indoor"):
        robot = load_experiment(name).robot
        assert robot.name == "Pudu BellaBot" and robot.radius_m == 0.27


def _clearance_m(grid, cell):
    """The exact distance (m) from a cell's centre to the nearest blocked or off-map square,
    by brute force over every such square."""
    x, y = cell[0] + 0.5, cell[1] + 0.5
    occ = np.pad(np.asarray(grid.occupancy, dtype=bool), 1, constant_values=True)
    rows, cols = np.nonzero(occ)
    # Padded square (c, r) covers [c - 1, c) x [r - 1, r) in the map's cell units.
    dx = np.maximum(np.maximum((cols - 1) - x, x - cols), 0.0)
    dy = np.maximum(np.maximum((rows - 1) - y, y - rows), 0.0)
    return float(np.hypot(dx, dy).min()) * grid.resolution_m


def test_random_queries_stand_where_the_robot_fits(tmp_path):
    path = write(
        tmp_path,
        maps="[paper-50x50]",
        queries="{random: {count: 12, seed: 3, min_distance_cells: 10, clearance_m: 1.0}}",
    )
    units = load_experiment(path).units()
    grid = maps.load("paper-50x50")
    assert len(units) == 12
    for unit in units:
        for cell in (unit.start, unit.goal):
            assert _clearance_m(grid, cell) >= 1.0 - 1e-9
    # The same seed without the clearance draws other cells, some near a wall.
    plain = load_experiment(
        write(
            tmp_path,
            name="plain.yaml",
            maps="[paper-50x50]",
            queries="{random: {count: 12, seed: 3, min_distance_cells: 10}}",
        )
    ).units()
    near = [c for u in plain for c in (u.start, u.goal) if _clearance_m(grid, c) < 1.0]
    assert near


def test_a_clearance_no_cell_has_is_one_line(tmp_path):
    path = write(tmp_path, queries="{random: {count: 2, seed: 1, clearance_m: 50}}")
    with pytest.raises(ExperimentError) as info:
        load_experiment(path).units()
    message = str(info.value)
    assert "\n" not in message
    assert "found only 0 of 2 pairs of cells 50 m clear" in message
    assert "lower the count, the clearance or the minimum distance" in message
    bad = write(tmp_path, name="bad.yaml", queries="{random: {count: 2, clearance_m: -1}}")
    with pytest.raises(ExperimentError, match=r"queries.random.clearance_m: expected a number > 0"):
        load_experiment(bad)
