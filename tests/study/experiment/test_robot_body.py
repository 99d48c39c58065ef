"""The experiment's robot's body: footprint, drive and limits parsed and checked like every key."""

from __future__ import annotations

import pytest

from study.experiment import ExperimentError, load_experiment
from study.robot import Footprint, Limits
from tests.study.experiment.test_experiment import write

SQUARE = "[[0.2, 0.2], [-0.2, 0.2], [-0.2, -0.2], [0.2, -0.2]]"
LIMITS = (
    "{max_speed_mps: 1, max_acceleration_mps2: 0.5, max_angular_speed_radps: 1, "
    "max_angular_acceleration_radps2: 2, max_lateral_acceleration_mps2: 0.3}"
)


def test_the_indoor_robot_is_the_bellabot_body_with_its_limits():
    robot = load_experiment("indoor").robot
    body = robot.body()
    assert body.footprint == Footprint.rectangle(0.565, 0.537)
    assert body.drive == "differential" and body.name == "Pudu BellaBot"
    assert body.limits.max_speed_mps == 1.2
    # the Nav2 planners keep the radius the file gives
    assert robot.radius_m == 0.27


def test_a_disc_robot_has_no_body():
    assert load_experiment("paper").robot.body() is None


def test_the_radius_is_the_footprints_inscribed_one_unless_given(tmp_path):
    path = write(tmp_path, robot=f"{{footprint_m: {SQUARE}, drive: car-like, limits: {LIMITS}}}")
    robot = load_experiment(path).robot
    assert robot.radius_m == pytest.approx(0.2)
    assert robot.drive == "car-like" and robot.limits == Limits(1, 0.5, 1, 2, 0.3)
    given = write(tmp_path, name="given.yaml", robot=f"{{radius_m: 0.25, footprint_m: {SQUARE}}}")
    assert load_experiment(given).robot.radius_m == 0.25


@pytest.mark.parametrize(
    ("robot", "expected"),
    [
        (
            "{footprint_m: [[0.2, 0], [0, 0.2]]}",
            "robot.footprint_m: expected a list of at least 3 [x, y] corners in metres, got 2",
        ),
        (
            "{footprint_m: [[0.2, 0.2], [-0.2, -0.2], [-0.2, 0.2], [0.2, -0.2]]}",
            "robot.footprint_m: the polygon is not simple (Self-intersection",
        ),
        (
            "{footprint_m: [[0.1, 0.1], [0.2, 0.2], [-0.3, -0.3]]}",
            "robot.footprint_m: the corners enclose no area",
        ),
        (
            "{footprint_m: [[282, 268], [-282, 268], [-282, -268], [282, -268]]}",
            "robot.footprint_m: corner 0 [282, 268] is more than 10 m from the robot's centre: "
            "the footprint is in metres",
        ),
        (
            "{footprint_m: [[1, 1], [2, 1], [2, 2]]}",
            "robot.footprint_m: the robot's centre (0, 0), about which it turns in place, is "
            "not inside the footprint",
        ),
        ("{footprint_m: [[0.2, 0.2], [0, x], [1, 1]]}", "robot.footprint_m: corner 1: expected"),
        ("{footprint_m: 0.3}", "robot.footprint_m: expected a list of at least 3 [x, y] corners"),
        (
            f"{{footprint_m: {SQUARE}, drive: omni}}",
            "robot.drive: unknown drive 'omni'; valid: differential, car-like",
        ),
        (
            "{radius_m: 0.3, drive: differential}",
            "robot.drive: needs robot.footprint_m: the drive and limits are of the robot's body",
        ),
        (
            f"{{radius_m: 0.3, limits: {LIMITS}}}",
            "robot.limits: needs robot.footprint_m",
        ),
        (
            f"{{footprint_m: {SQUARE}, limits: {{max_speed_mps: 1}}}}",
            "robot.limits: missing max_acceleration_mps2, max_angular_speed_radps, "
            "max_angular_acceleration_radps2, max_lateral_acceleration_mps2",
        ),
        (
            f"{{footprint_m: {SQUARE}, limits: {LIMITS.replace('speed_mps: 1', 'speed_mps: 0')}}}",
            "robot.limits.max_speed_mps: expected a number > 0, got 0",
        ),
        (
            f"{{footprint_m: {SQUARE}, limits: {LIMITS.replace('0.3}', '-1}')}}}",
            "robot.limits.max_lateral_acceleration_mps2: expected a number > 0, got -1",
        ),
        (
            f"{{footprint_m: {SQUARE}, limits: {LIMITS[:-1]}, max_jerk_mps3: 1}}}}",
            "robot.limits.max_jerk_mps3: unknown key",
        ),
        (
            f"{{radius_m: 0.5, footprint_m: {SQUARE}}}",
            "robot.radius_m: 0.5 m is more than the footprint reaches from the robot's centre "
            "(0.2828 m)",
        ),
    ],
)
def test_a_body_mistake_is_one_line_naming_the_key(tmp_path, robot, expected):
    path = write(tmp_path, robot=robot)
    with pytest.raises(ExperimentError) as info:
        load_experiment(path)
    message = str(info.value)
    assert "\n" not in message and message.startswith(f"{path}: ")
    assert expected in message
    assert len(info.value.problems) == 1


def test_a_planner_of_the_body_without_a_footprint_is_refused_when_the_file_is_read(tmp_path):
    path = write(
        tmp_path,
        robot="{radius_m: 0.2}",
        planners="{a: {planner: astar}, body: {planner: ompl-rrtstar-se2}}",
    )
    with pytest.raises(ExperimentError) as error:
        load_experiment(path)
    message = str(error.value)
    assert "\n" not in message
    assert "planners.body: planner 'ompl-rrtstar-se2' plans the robot's body in SE(2)" in message


def test_a_car_s_turning_radius_reaches_the_planners_of_its_pose(tmp_path):
    robot = f"{{footprint_m: {SQUARE}, drive: car-like, min_turning_radius_m: 0.8}}"
    path = write(tmp_path, robot=robot, planners="{body: {planner: ompl-rrtstar-se2}}")
    experiment = load_experiment(path)
    assert experiment.robot.min_turning_radius_m == 0.8
    (config,) = experiment.units()[0].planners
    assert config.param_dict["min_turning_radius_m"] == 0.8


@pytest.mark.parametrize(
    ("robot", "expected"),
    [
        (
            f"{{footprint_m: {SQUARE}, min_turning_radius_m: 0.8}}",
            "robot.min_turning_radius_m: is a car-like drive's; this robot's drive is differential",
        ),
        ("{radius_m: 0.2, min_turning_radius_m: 0.8}", "robot.min_turning_radius_m: needs"),
        (
            f"{{footprint_m: {SQUARE}, drive: car-like, min_turning_radius_m: -1}}",
            "robot.min_turning_radius_m: expected a number > 0",
        ),
    ],
)
def test_a_turning_radius_only_for_a_car_s_body(tmp_path, robot, expected):
    with pytest.raises(ExperimentError, match=expected.replace("(", r"\(")):
        load_experiment(write(tmp_path, robot=robot))
