"""``study solve`` checks the path for a robot's body and trip on a map with a metric resolution."""

from __future__ import annotations

import json

import pytest

from tests.study.commands.test_solve import run

# Across the AWS small house (a ROS map, 5 cm cells): A*'s shortest path hugs the walls.
HOUSE = ("solve", "aws-small-house", "--start", "73,266", "--goal", "345,283", "--planner")


def test_a_metric_map_gets_the_indoor_robots_body_and_trip(capsys):
    status, out, _ = run(capsys, *HOUSE, "astar")
    assert status == 0
    summary, body, trip = out.splitlines()
    assert summary.startswith("astar on aws-small-house: solved, cost 280.6985")
    assert body.startswith("body (Pudu BellaBot): blocked, worst overlap ")
    assert "turns in place 10 (450.0°)" in body
    assert trip.startswith("trip (Pudu BellaBot): ") and " 10 stops, " in trip
    status, none, _ = run(capsys, *HOUSE, "astar", "--robot", "none")
    (alone,) = none.splitlines()
    assert alone.rsplit(",", 1)[0] == summary.rsplit(",", 1)[0]  # all but the time


def test_the_json_result_carries_the_robot(capsys):
    _, out, _ = run(capsys, *HOUSE, "improved-hybrid-astar", "--json", "--robot", "indoor")
    data = json.loads(out)["robot"]
    assert data["name"] == "Pudu BellaBot" and data["drive"] == "differential"
    assert data["sweep"]["turns_in_place"] == 0 and data["trip"]["stops"] == 0
    assert (
        data["trip"]["time_s"] > 0 and data["trip"]["peak_lateral_acceleration_mps2"] <= 0.5 + 1e-9
    )


def test_a_map_without_a_resolution_has_no_robot_unless_asked(capsys):
    argv = ("solve", "arena", "--start", "1,11", "--goal", "40,40", "--planner", "jps")
    status, out, _ = run(capsys, *argv)
    assert status == 0 and len(out.splitlines()) == 1
    status, out, err = run(capsys, *argv, "--robot", "indoor")
    assert status == 2 and not out
    assert err.strip().splitlines()[-1] == (
        "study solve: error: --robot indoor: arena is a movingai map, whose cells have no size "
        "in metres; a robot needs a ros, rmf, image, npy map"
    )


@pytest.mark.parametrize(
    ("robot", "message"),
    [
        ("paper", "--robot paper: the experiment's robot has no footprint_m"),
        ("no/such.yaml", "--robot: "),
        ("nosuch", "no such file or shipped experiment; shipped experiments: indoor"),
    ],
)
def test_a_bad_robot_is_one_line(capsys, robot, message):
    status, out, err = run(capsys, *HOUSE, "astar", "--robot", robot)
    lines = [line for line in err.splitlines() if "compiling" not in line]
    assert status == 2 and not out and len(lines) == 1
    assert message in lines[0]
