"""Experiment files written to break the loader: alias bombs, huge values, sizes and time
limits that no map or run can use. Each is one short line of ExperimentError (exit status 2
on the command line), refused before anything it sizes is made."""

from __future__ import annotations

import math
import os
import shutil

import pytest

import maps
from study import cli
from study.experiment import load_experiment
from study.run.runner import plan
from tests.study.experiment.test_experiment import error_of, experiment_text, write

# What an error message may hold: the first 20 problems, each naming the key, a bounded form
# of the value and the choices. Far below the megabytes that the values themselves print to.
MAX_MESSAGE = 10_000

# paper-10x10: 10 x 10 cells of 0.5 m.
PAPER_DIAGONAL_CELLS = math.hypot(10, 10)


def bomb(levels: int, width: int) -> str:
    """YAML lines whose last anchor stands for ``width ** levels`` strings."""
    lines = [f"a0: &a0 [{', '.join(['lol'] * width)}]"]
    lines += [f"a{i}: &a{i} [{', '.join([f'*a{i - 1}'] * 10)}]" for i in range(1, levels)]
    return "\n".join(lines) + "\n"


def run_cli(capsys, *argv):
    status = cli.main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def test_a_billion_laughs_is_one_short_line(tmp_path):
    # Nine levels of ten: a kilobyte of YAML standing for a billion strings.
    text = bomb(9, 10) + "description: *a8\n"
    path = write(tmp_path, text=f"name: demo\nseed: 1\n{text}")
    error = error_of(path)
    assert "alias" in str(error) and len(str(error)) < MAX_MESSAGE


def test_an_alias_bomb_past_the_node_limit_is_refused_before_it_is_read(tmp_path):
    # Three million strings: past the limit, yet small enough to print on the old code.
    path = write(tmp_path, text="name: demo\nseed: 1\n" + bomb(6, 30) + "description: *a5\n")
    error = error_of(path)
    assert "aliases expand to more than 2,000,000 values" in str(error)
    assert len(str(error)) < MAX_MESSAGE


def test_a_legal_anchor_still_works(tmp_path):
    path = write(
        tmp_path,
        planners="{a: &cfg {planner: safe-astar, safety_distance: 2}, b: *cfg,"
        " c: {<<: *cfg, d: 3}}",
    )
    configs = {c.name: c.param_dict for c in load_experiment(path).planner_configs}
    assert configs == {
        "a": {"safety_distance": 2},
        "b": {"safety_distance": 2},
        "c": {"safety_distance": 2, "d": 3.0},
    }


# A legal document of half a million strings of 50 characters: 25 MB when printed.
HUGE = (
    "x: &x [" + ", ".join(["y" * 50] * 1000) + "]\n" + "y: &y [" + ", ".join(["*x"] * 500) + "]\n"
)


@pytest.mark.parametrize(
    ("changes", "key"),
    [
        ({"description": "*y"}, "description:"),
        ({"name": "*y"}, "name:"),
        ({"movement": "*y"}, "movement:"),
        ({"simplify": "*y"}, "simplify:"),
        ({"runs": "*y"}, "runs:"),
        ({"time_limit_s": "*y"}, "time_limit_s:"),
        ({"safety": "{penalty: *y}"}, "safety.penalty:"),
        ({"maps": "*y"}, "maps[0]:"),
        ({"maps": "[{map: *y}]"}, "maps[0]:"),
        ({"queries": "{pairs: *y}"}, "queries.pairs[0]:"),
        ({"queries": "{pairs: [{id: a, start: *y, goal: [0, 0]}]}"}, "queries.pairs[0].start:"),
        ({"planners": "{a: *y}"}, "planners.a:"),
        ({"planners": "{a: {planner: *y}}"}, "planners.a.planner:"),
        ({"planners": "{a: {planner: astar, smooth: *y}}"}, "planners.a.smooth:"),
        ({"metrics": "*y"}, "metrics[0]:"),
    ],
)
def test_a_huge_value_in_a_wrongly_typed_key_gives_a_short_message(tmp_path, changes, key):
    message = str(error_of(write(tmp_path, text=HUGE + experiment_text(x=None, **changes))))
    assert key in message and len(message) < MAX_MESSAGE


def test_a_huge_key_is_cut_short(tmp_path):
    # An explicit key: a plain one may not be longer than 1024 characters.
    path = write(tmp_path, text=f"name: demo\nseed: 1\n? {'k' * 500_000}\n: 1\n")
    message = str(error_of(path))
    assert "unknown key" in message and len(message) < MAX_MESSAGE


@pytest.mark.parametrize(
    "number",
    [
        "0x" + "f" * 5_000,  # a hexadecimal literal: read whatever its length
        "1" * 5_000,  # a decimal one: past Python's limit on reading integers
    ],
)
def test_a_whole_number_too_long_to_print_is_one_line(tmp_path, number):
    message = str(error_of(write(tmp_path, runs=number)))
    assert "invalid YAML" in message and len(message) < MAX_MESSAGE


@pytest.mark.parametrize(
    ("value", "shown"),
    [("86400.5", "86400.5"), ("1.0e+10", "10000000000.0"), ("1.0e+300", "1e+300")],
)
def test_a_time_limit_beyond_a_day_is_refused(tmp_path, value, shown):
    error = error_of(write(tmp_path, time_limit_s=value))
    assert error.problems == (f"time_limit_s: expected a number > 0 and <= 86400, got {shown}",)


def test_a_random_query_count_beyond_the_limit_is_refused_before_drawing(tmp_path):
    error = error_of(write(tmp_path, queries="{random: {count: 100000000}}"))
    assert error.problems == (
        "queries.random.count: expected a whole number >= 1 and <= 10,000, got 100000000",
    )


def test_an_infinite_whole_number_parameter_is_one_line(tmp_path):
    error = error_of(write(tmp_path, planners="{s: {planner: safe-astar, safety_distance: .inf}}"))
    assert error.problems == (
        "planners.s.safety_distance: parameter 'safety_distance' must be a int, got inf",
    )


@pytest.mark.parametrize(
    ("changes", "key", "value"),
    [
        (
            {"planners": "{s: {planner: safe-astar, safety_distance: 4000}}"},
            "planners.s",
            "'safety_distance' = 4000 cells",
        ),
        (
            {"planners": "{s: {planner: safe-astar, safety_distance: 1000000}}"},
            "planners.s",
            "'safety_distance' = 1000000 cells",
        ),
        (
            {"safety": "{distance_cells: 4000}", "planners": "{s: {planner: safe-astar}}"},
            "safety",
            "'safety.distance_cells' = 4000 cells",
        ),
        (
            {"safety": "{distance_m: 1000.0}", "planners": "{s: {planner: safe-astar}}"},
            "safety",
            "'safety.distance_m' = 1000.0 m",
        ),
        (
            {"planners": "{s: {planner: improved-hybrid-astar, safety_distance_m: 1.0e+300}}"},
            "planners.s",
            "'safety_distance_m' = 1e+300 m",
        ),
        (
            {"planners": "{r: {planner: ompl-rrt, range: 1000}}"},
            "planners.r",
            "'range' = 1000.0 cells",
        ),
        (
            {"planners": "{n: {planner: nav2-smac-2d, inflation_radius_m: 500.0}}"},
            "planners.n",
            "'inflation_radius_m' = 500.0 m",
        ),
    ],
)
def test_a_length_beyond_the_map_s_diagonal_is_refused_by_dry_run(
    tmp_path, capsys, no_large_security_matrix, changes, key, value
):
    path = write(tmp_path, **changes)
    status, out, err = run_cli(capsys, "run", str(path), "--out", str(tmp_path / "o"), "--dry-run")
    unit = "m" if value.endswith(" m") else "cells"
    limit = PAPER_DIAGONAL_CELLS * (0.5 if unit == "m" else 1.0)
    assert status == 2 and out == "" and err.count("\n") == 1
    assert err == (
        f"study run: error: {path}: {key} on maps[0] (paper-10x10): parameter {value} is "
        f"longer than the diagonal of the 10x10 map 'paper-10x10', {limit:.6g} {unit}: a "
        "length beyond it means nothing on this map\n"
    )
    assert not (tmp_path / "o").exists()


def test_random_queries_on_a_map_whose_file_name_is_not_utf8(tmp_path):
    """The queries' seed is made from the map's name, bytes that are not UTF-8 included (they
    reach Python as surrogates, which a plain ``encode`` refuses with a traceback)."""
    folder = os.fsencode(tmp_path / "grids")
    os.mkdir(folder)
    shutil.copyfile(maps.entry("empty-8-8").path, os.path.join(folder, b"caf\xe9.map"))
    path = tmp_path / "names.yaml"
    path.write_text(
        f"name: names\nseed: 1\nmaps: ['{os.fsdecode(folder)}/*.map']\n"
        "queries: {random: {count: 2, min_distance_cells: 2}}\n"
        "planners: {a: {planner: astar}}\n"
    )
    units = plan(load_experiment(path))
    assert len(units) == 2 and units[0].start != units[1].start
