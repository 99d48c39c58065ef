"""Planner parameters that no map or arithmetic can take: lengths beyond the map's diagonal,
factors that overflow the costs, infinities and NaNs. Each is one line naming the parameter as
the user wrote it, refused before anything it sizes is made, without a warning."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import planners
from maps.grid import GridMap
from planners import PlannerConfigError
from study import cli

# A 10 x 10 map of 0.5 m cells with one obstacle: its diagonal is 14.14 cells, 7.07 m.
OCC = np.zeros((10, 10), dtype=bool)
OCC[5, 5] = True
DIAGONAL_CELLS = math.hypot(10, 10)


def grid() -> GridMap:
    return GridMap(OCC, resolution_m=0.5, name="ten")


@pytest.mark.parametrize(
    ("planner", "params", "shown"),
    [
        ("safe-astar", {"safety_distance": 4000}, "'safety_distance' = 4000 cells"),
        ("safe-astar", {"safety_distance": 10**6}, "'safety_distance' = 1000000 cells"),
        ("safe-astar", {"safety_distance_m": 1e308}, "'safety_distance_m' = 1e+308 m"),
        ("nav2-smac-2d", {"inflation_radius_m": 1e308}, "'inflation_radius_m' = 1e+308 m"),
        (
            "nav2-smac-2d",
            {"robot_radius_m": 1e3, "inflation_radius_m": 1e3},
            "'robot_radius_m' = 1000.0 m",
        ),
    ],
)
def test_a_length_beyond_the_map_s_diagonal_is_refused_before_allocating(
    no_large_security_matrix, planner, params, shown
):
    unit = shown.rsplit(" ", 1)[1]
    limit = DIAGONAL_CELLS * (0.5 if unit == "m" else 1.0)
    with pytest.raises(PlannerConfigError) as info:
        planners.solve(planner, grid(), (0, 0), (9, 9), **params)
    assert str(info.value) == (
        f"parameter {shown} is longer than the diagonal of the 10x10 map 'ten', "
        f"{limit:.6g} {unit}: a length beyond it means nothing on this map"
    )


def test_a_plain_array_s_diagonal_is_in_cells_of_1_m(no_large_security_matrix):
    with pytest.raises(PlannerConfigError, match=r"'safety_distance_m' = 15.0 m .* 14.1421 m"):
        planners.solve("safe-astar", OCC, (0, 0), (9, 9), safety_distance_m=15.0)


@pytest.mark.parametrize(
    ("planner", "param", "value", "expected"),
    [
        ("safe-astar", "d", "1e308", "'d' = '1e308' is outside its range [0.0, 1000000.0]"),
        ("safe-astar", "d", "inf", "'d' must be a finite float, got 'inf'"),
        ("safe-astar", "d", "1e400", "'d' must be a finite float, got '1e400'"),
        ("safe-astar", "d", "nan", "'d' must be a finite float, got 'nan'"),
        ("safe-astar", "d", math.nan, "'d' must be a finite float, got nan"),
        ("safe-astar", "safety_distance", math.inf, "'safety_distance' must be a int, got inf"),
        ("nav2-smac-2d", "cost_travel_multiplier", "1e308", "'cost_travel_multiplier' = '1e308'"),
        ("nav2-smac-2d", "cost_scaling_factor", "1e308", "'cost_scaling_factor' = '1e308'"),
        ("nav2-smac-2d", "robot_radius_m", "nan", "'robot_radius_m' must be a finite float"),
        ("nav2-theta-star", "w_euc_cost", "1e308", "'w_euc_cost' = '1e308' is outside"),
        ("nav2-theta-star", "w_traversal_cost", "inf", "'w_traversal_cost' must be a finite"),
    ],
)
def test_an_overflowing_value_is_one_line_naming_the_parameter(planner, param, value, expected):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(PlannerConfigError) as info:
            planners.PLANNERS[planner].resolve({param: value})
    assert str(info.value).startswith(f"parameter {expected}")


def test_a_steep_inflation_decay_costs_no_overflow_warning():
    # exp(factor * distance) inside the robot's radius overflows; those cells cost 253 anyway.
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        result = planners.solve(
            "nav2-smac-2d", grid(), (0, 0), (9, 9), cost_scaling_factor=1e5, robot_radius_m=0.1
        )
    assert result.solved


@pytest.mark.parametrize("given", [{"x" * 10**6: 1}, {"movement": "x" * 10**6}])
def test_a_huge_parameter_gives_a_short_message(given):
    with pytest.raises(PlannerConfigError) as info:
        planners.PLANNERS["astar"].resolve(given)
    assert len(str(info.value)) < 500


def run_cli(capsys, *argv):
    status = cli.main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


@pytest.mark.parametrize(
    ("planner", "param", "expected"),
    [
        (
            "safe-astar",
            "safety_distance=1000000",
            "parameter 'safety_distance' = 1000000 cells is longer than the diagonal of the "
            "10x10 map 'paper-10x10', 14.1421 cells: a length beyond it means nothing on this map",
        ),
        (
            "safe-astar",
            "d=1e308",
            "parameter 'd' = '1e308' is outside its range [0.0, 1000000.0]",
        ),
        (
            "nav2-smac-2d",
            "inflation_radius_m=1e308",
            "parameter 'inflation_radius_m' = 1e+308 m is longer than the diagonal of the "
            "10x10 map 'paper-10x10', 7.07107 m: a length beyond it means nothing on this map",
        ),
    ],
)
def test_study_solve_refuses_in_one_line(
    capsys, no_large_security_matrix, planner, param, expected
):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        status, out, err = run_cli(
            capsys,
            *("solve", "paper-10x10", "--start", "0,0", "--goal", "9,9"),
            *("--planner", planner, "--param", param),
        )
    assert (status, out, err) == (2, "", f"study solve: error: {expected}\n")
