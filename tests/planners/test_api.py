"""The public API: registry, parameters, errors, results, budgets and determinism."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import numpy as np
import pytest

import maps
import planners
from planners import (
    PLANNERS,
    ParamSpec,
    PlannerConfigError,
    QueryError,
    Search,
    SearchResult,
    solve,
    validate_path,
    validate_polyline,
)


def open_grid(h: int = 12, w: int = 15) -> np.ndarray:
    occ = np.zeros((h, w), dtype=bool)
    occ[2:10, 7] = True
    return occ


# -- registry and parameters -------------------------------------------------------------------
def test_registry_names_are_the_public_api():
    assert list(PLANNERS) == [
        "dijkstra",
        "astar",
        "bidirectional-astar",
        "jps",
        "jps-plus",
        "bidirectional-jps",
        "safe-astar",
        "improved-hybrid-astar",
        "theta-star",
        "lazy-theta-star",
        "nav2-smac-2d",
        "nav2-theta-star",
        "lpa-star",
        "dstar-lite",
    ]
    # Not optimal with their defaults: the paper's two safety planners as the paper defines
    # them, and the any-angle planners (their parents are restricted to the search tree).
    not_optimal = {"safe-astar", "improved-hybrid-astar"} | {
        name for name, spec in PLANNERS.items() if spec.any_angle
    }
    for spec in PLANNERS.values():
        assert spec.param_names[0] == "movement"
        assert spec.is_optimal(spec.resolve({})) is (spec.name not in not_optimal)


def test_guarantees_are_data():
    for name in ("bidirectional-astar", "bidirectional-jps"):
        spec = PLANNERS[name]
        assert not spec.is_optimal(spec.resolve({"stop": "first-meeting"}))
        assert spec.is_optimal(spec.resolve({"stop": "optimal"}))


def test_unknown_planner_lists_the_valid_ones():
    with pytest.raises(PlannerConfigError, match="unknown planner 'a-star'") as info:
        solve("a-star", open_grid(), (0, 0), (1, 1))
    assert all(name in str(info.value) for name in PLANNERS)


def test_unknown_parameter_lists_the_valid_ones():
    with pytest.raises(PlannerConfigError, match="no parameter 'stp'") as info:
        solve("bidirectional-jps", open_grid(), (0, 0), (1, 1), stp="first-meeting")
    assert "movement, stop" in str(info.value)


@pytest.mark.parametrize(
    ("name", "params", "message"),
    [
        ("astar", {"movement": "6"}, "'4', '8', '8-corner-cutting'"),
        ("jps", {"movement": True}, "must be a str"),
        ("bidirectional-astar", {"stop": "first"}, "'optimal', 'first-meeting'"),
        ("bidirectional-astar", {"potential": "average"}, "'front-to-end', 'balanced'"),
    ],
)
def test_bad_values_list_the_valid_ones(name, params, message):
    with pytest.raises(PlannerConfigError, match=r"cannot be|must be") as info:
        solve(name, open_grid(), (0, 0), (1, 1), **params)
    assert message in str(info.value)


def test_movement_accepts_numbers_too():
    assert solve("astar", open_grid(), (0, 0), (3, 3), movement=4).cost == 6.0


@pytest.mark.parametrize(
    ("spec", "given", "expected"),
    [
        (ParamSpec("n", int, 1, "d", bounds=(1, 10)), "7", 7),
        (ParamSpec("n", int, 1, "d", bounds=(1, 10)), 3.0, 3),
        (ParamSpec("w", float, 1.0, "d", bounds=(0.0, None)), "2.5", 2.5),
        (ParamSpec("b", bool, False, "d"), "yes", True),
        (ParamSpec("b", bool, False, "d"), "off", False),
        (ParamSpec("b", bool, False, "d"), True, True),
    ],
)
def test_param_spec_coerces_command_line_strings(spec, given, expected):
    assert spec.coerce(given) == expected


@pytest.mark.parametrize(
    ("spec", "given"),
    [
        (ParamSpec("n", int, 1, "d", bounds=(1, 10)), "11"),
        (ParamSpec("n", int, 1, "d", bounds=(1, 10)), 2.5),
        (ParamSpec("n", int, 1, "d"), True),
        (ParamSpec("w", float, 1.0, "d", bounds=(0.0, None)), "-1"),
        (ParamSpec("w", float, 1.0, "d"), "fast"),
        (ParamSpec("b", bool, False, "d"), "maybe"),
    ],
)
def test_param_spec_rejects_bad_values(spec, given):
    with pytest.raises(PlannerConfigError, match=repr(spec.name)):
        spec.coerce(given)


# -- queries -----------------------------------------------------------------------------------
@pytest.mark.parametrize("name", list(PLANNERS))
@pytest.mark.parametrize(
    ("start", "goal", "message"),
    [
        ((-1, 0), (3, 3), r"start \(-1, 0\) is outside the 15x12 map"),
        ((0, 0), (15, 3), r"goal \(15, 3\) is outside"),
        ((0, 0), (7, 5), r"goal \(7, 5\) is on a blocked cell"),
        ((7, 2), (0, 0), r"start \(7, 2\) is on a blocked cell"),
        ((0.5, 0), (0, 0), "whole-number"),
        ((0, 0, 0), (0, 0), "must be a cell"),
    ],
)
def test_bad_start_or_goal_names_the_coordinate(name, start, goal, message):
    with pytest.raises(QueryError, match=message):
        solve(name, open_grid(), start, goal)


def test_query_error_names_the_map():
    grid = maps.load("arena")
    with pytest.raises(QueryError, match=r"\(0, 0\) is on a blocked cell of the map 'arena'"):
        solve("astar", grid, (0, 0), (1, 11))


def test_malformed_grids_are_config_errors():
    with pytest.raises(PlannerConfigError, match="2-D"):
        solve("astar", np.zeros(5, dtype=bool), (0, 0), (1, 0))
    with pytest.raises(PlannerConfigError, match="booleans"):
        solve("astar", np.zeros((2, 2)), (0, 0), (1, 0))


@pytest.mark.parametrize("name", list(PLANNERS))
def test_unreachable_goal_is_not_an_exception(name):
    occ = np.zeros((40, 40), dtype=bool)
    occ[:, 20] = True
    result = solve(name, occ, (0, 0), (39, 39))
    assert not result.solved and result.status == "no-path"
    assert result.path == () and result.waypoints == ()
    assert math.isinf(result.cost) and math.isinf(result.length_cells)
    assert result.expansions > 0


def test_accepts_gridmaps_bool_and_integer_arrays():
    occ = open_grid()
    expected = solve("astar", occ, (0, 0), (14, 11))
    assert solve("astar", maps.GridMap(occ), (0, 0), (14, 11)).path == expected.path
    assert solve("astar", occ.astype(np.uint8), (0, 0), (14, 11)).path == expected.path
    assert solve("astar", occ.tolist(), (0, 0), (14, 11)).path == expected.path


def test_numpy_integers_are_accepted_as_coordinates():
    result = solve("jps", open_grid(), (np.int64(0), np.int32(0)), (14, 11))
    assert result.start == (0, 0) and isinstance(result.start[0], int)


# -- results -----------------------------------------------------------------------------------
def test_result_fields():
    result = solve("bidirectional-astar", open_grid(), (0, 5), (14, 5), return_expanded=True)
    assert isinstance(result, SearchResult)
    assert result.planner == "bidirectional-astar" and result.optimal
    assert result.params == {
        "movement": "8",
        "stop": "optimal",
        "potential": "front-to-end",
        "smooth": False,
        "keep_clearance": True,
        "smoother": "shortcut-arcs",
        "min_turn_radius": 0.5,
        "min_turn_radius_m": 0.0,
        "ompl_simplifier": "none",
    }
    assert result.smoothed is None and result.smoothing_repairs == 0
    assert result.path[0] == (0, 5) and result.path[-1] == (14, 5)
    assert result.cost == result.length_cells  # no per-cell costs
    assert result.generated >= result.expansions - 1 > 0
    assert result.time_s > 0
    # both directions may close the same cell, so there are at most as many cells as expansions
    assert len(np.unique(result.expanded, axis=0)) == len(result.expanded) <= result.expansions
    assert not result.expanded.flags.writeable
    rows = result.expanded[:, 1] * 100 + result.expanded[:, 0]
    assert np.all(np.diff(rows) > 0)  # row-major, each cell once


def test_expanded_is_only_computed_on_request():
    assert solve("astar", open_grid(), (0, 0), (3, 3)).expanded is None


def test_to_dict_is_json():
    result = solve("jps", open_grid(), (0, 0), (14, 11))
    data = json.loads(json.dumps(result.to_dict()))
    assert data["path"][0] == [0, 0] and data["solved"] is True
    unreachable = np.zeros((3, 3), dtype=bool)
    unreachable[:, 1] = True
    data = json.loads(json.dumps(solve("jps", unreachable, (0, 0), (2, 2)).to_dict()))
    assert data["cost"] is None and data["solved"] is False and data["path"] == []


@pytest.mark.parametrize("name", list(PLANNERS))
def test_deterministic_within_a_process(name):
    rng = np.random.default_rng(7)
    occ = rng.random((60, 60)) < 0.3
    occ[0, 0] = occ[59, 59] = False
    a = solve(name, occ, (0, 0), (59, 59))
    b = solve(name, occ, (0, 0), (59, 59))
    assert a == b and hash(a) == hash(b)  # everything but the timing


def test_deterministic_across_processes():
    code = (
        "import numpy as np, planners\n"
        "occ = np.random.default_rng(3).random((50, 50)) < 0.3\n"
        "occ[0, 0] = occ[49, 49] = False\n"
        "for n in planners.PLANNERS:\n"
        "    r = planners.solve(n, occ, (0, 0), (49, 49))\n"
        "    print(n, r.path, r.expansions)\n"
    )
    runs = [
        subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
        for _ in range(2)
    ]
    assert runs[0].stdout == runs[1].stdout and runs[0].stdout


# -- budgets and slices ------------------------------------------------------------------------
@pytest.mark.parametrize("name", list(PLANNERS))
def test_budget_exhausted_is_its_own_outcome(name):
    occ = np.zeros((64, 64), dtype=bool)
    occ[5:60, 30] = True
    result = solve(name, occ, (0, 32), (63, 32), max_expansions=2)  # jps solves it in 3
    assert result.status == "budget-exhausted" and not result.solved
    assert result.expansions == 2 and result.path == ()


@pytest.mark.parametrize("name", list(PLANNERS))
def test_slices_give_the_same_search_as_one_run(name):
    rng = np.random.default_rng(11)
    occ = rng.random((50, 70)) < 0.25
    occ[0, 0] = occ[49, 69] = False
    whole = solve(name, occ, (0, 0), (69, 49))
    search = Search(name, occ, (0, 0), (69, 49))
    steps = 0
    while not search.step(7):
        steps += 1
        partial = search.result()
        assert partial.status == "budget-exhausted"
    sliced = search.result()
    assert steps > 0 or whole.expansions <= 7
    assert sliced.status == whole.status
    assert (sliced.path, sliced.expansions, sliced.generated) == (
        whole.path,
        whole.expansions,
        whole.generated,
    )
    assert search.step(5)  # a finished search stays finished


def test_bad_budgets():
    with pytest.raises(PlannerConfigError, match="at least 1"):
        solve("astar", open_grid(), (0, 0), (3, 3), max_expansions=0)
    with pytest.raises(PlannerConfigError, match="whole number"):
        Search("astar", open_grid(), (0, 0), (3, 3)).step(2.5)


def test_searches_reuse_their_arrays_safely():
    # Interleaved searches on one map, one kept alive: each must see clean arrays.
    occ = open_grid()
    kept = Search("astar", occ, (0, 0), (14, 11))
    first = solve("jps", occ, (0, 0), (14, 11))
    for _ in range(3):
        assert solve("jps", occ, (0, 0), (14, 11)).path == first.path
    kept.step(10**6)
    assert kept.result().cost == pytest.approx(first.cost)


def test_warm_up_reports_seconds():
    assert planners.warm_up(["astar"]) >= 0.0
    with pytest.raises(PlannerConfigError):
        planners.warm_up(["nope"])


def test_validate_path_accepts_what_planners_return():
    occ = open_grid()
    for name, spec in PLANNERS.items():
        result = solve(name, occ, (0, 0), (14, 11), movement="8-corner-cutting")
        validate = validate_polyline if spec.any_angle else validate_path
        cost = result.cost if spec.costs is None else None
        assert validate(occ, result.path, movement="8-corner-cutting", cost=cost) == pytest.approx(
            result.length_cells
        )
