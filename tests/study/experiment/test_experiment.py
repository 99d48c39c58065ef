"""Experiment files: the shipped ones expand as documented, and every mistake is reported."""

from __future__ import annotations

import hashlib
import math
import textwrap
from collections import deque

import pytest

import maps
import planners
from planners.baselines import BASELINES
from study.experiment import (
    EXPERIMENTS_DIR,
    ExperimentError,
    load_experiment,
    shipped_experiments,
)
from study.units import derive_seed

# Units, planner configurations per unit and runs of each shipped experiment.
SHIPPED = {
    "paper": (63, 31, 5),
    "movingai": (160, 10, 3),
    "indoor": (70, 17, 3),
    "replanning": (24, 7, 1),
}

# A small valid experiment, one top-level key a line, to which each test makes a few changes.
BASE = {
    "name": "demo",
    "seed": "7",
    "runs": "2",
    "time_limit_s": "0.5",
    "maps": "[paper-10x10]",
    "queries": "{map: true}",
    "planners": "{astar: {planner: astar}}",
}


def experiment_text(**changes):
    """BASE with ``changes`` (a value of None drops the key), as YAML."""
    settings = {**BASE, **changes}
    return "".join(f"{key}: {value}\n" for key, value in settings.items() if value is not None)


# A 6 x 6 map cut in two by a diagonal wall: the halves touch only corner to corner, so they
# are one region with corner cutting and two without.
DIAGONAL = """\
name: diagonal
resolution_m: 0.25
grid: |
  ..#...
  ...#..
  ....#.
  .....#
  ......
  ......
queries:
  - {name: across, start: [0, 0], goal: [5, 0]}
"""


@pytest.fixture(scope="module")
def shipped_units():
    return {name: load_experiment(name).units() for name in SHIPPED}


def write(tmp_path, text=None, name="exp.yaml", **changes):
    """Write an experiment file: ``text``, or BASE with ``changes``."""
    path = tmp_path / name
    path.write_text(textwrap.dedent(text) if text is not None else experiment_text(**changes))
    return path


def error_of(path, *, expand=False):
    with pytest.raises(ExperimentError) as info:
        experiment = load_experiment(path)
        if expand:
            experiment.units()
    message = str(info.value)
    assert "\n" not in message and message.startswith(f"{path}")
    return info.value


def grid_of(unit):
    grid = maps.load(unit.map_file, **dict(unit.map_options))
    return grid if unit.resolution_m is None else grid.at_resolution(unit.resolution_m)


def bfs_connected(grid, start, goal, *, corner_cutting=False):
    """An independent connectivity check: breadth-first search over free cells."""
    steps = [(1, 0), (-1, 0), (0, 1), (0, -1)]
    if corner_cutting:
        steps += [(1, 1), (1, -1), (-1, 1), (-1, -1)]
    seen = {start}
    todo = deque([start])
    while todo:
        x, y = todo.popleft()
        if (x, y) == goal:
            return True
        for dx, dy in steps:
            nxt = (x + dx, y + dy)
            if nxt not in seen and grid.in_bounds(*nxt) and grid.is_free(*nxt):
                seen.add(nxt)
                todo.append(nxt)
    return False


def test_shipped_experiments_are_listed():
    assert shipped_experiments() == sorted(SHIPPED)
    for name in SHIPPED:
        assert load_experiment(name).path == EXPERIMENTS_DIR / f"{name}.yaml"


@pytest.mark.parametrize("name", sorted(SHIPPED))
def test_shipped_experiment_expands(name, shipped_units):
    units = shipped_units[name]
    count, configs, runs = SHIPPED[name]
    assert len(units) == count
    assert {len(u.planners) for u in units} == {configs}
    assert {u.runs for u in units} == {runs}
    keys = [u.key() for u in units]
    assert len(set(keys)) == len(keys)
    experiment = load_experiment(name)
    assert [u.key() for u in experiment.units()] == keys
    grids = {}
    for unit in units:
        if unit.map not in grids:
            grids[unit.map] = grid_of(unit)
        grid = grids[unit.map]
        assert grid.is_free(*unit.start) and grid.is_free(*unit.goal), unit.benchmark_name
        assert unit.seed == derive_seed(
            experiment.seed, unit.map_file, unit.map_options, unit.query_id
        )
    assert len({u.benchmark_name for u in units}) == len(units)


def test_paper_experiment(shipped_units):
    experiment = load_experiment("paper")
    units = shipped_units["paper"]
    assert [u.map for u in units[::21]] == ["paper-10x10", "paper-20x20", "paper-50x50"]
    assert [u.query_id for u in units[:21]] == ["paper", *(f"random-{i}" for i in range(20))]
    assert units[0].start == maps.entry("paper-10x10").queries()[0].start
    configs = {c.name: (c.planner, c.param_dict) for c in units[0].planners}
    assert configs["hybrid-no-jps"] == (
        "improved-hybrid-astar",
        {"jps": False, "smoother": "paper", "safety_distance": 1, "d": 5.0, "penalty": "paper"},
    )
    assert configs["bidirectional-jps-first-meeting"][1]["stop"] == "first-meeting"
    assert configs["safe-astar-cost"][1]["penalty"] == "cost"
    # the movement model is the unit's, set when it runs (planners.lookup.with_movement)
    assert configs["astar"] == ("astar", {}) and units[0].movement == "8"
    assert configs["ompl-bitstar"] == ("ompl-bitstar", {})
    for unit in units:
        if unit.query_id.startswith("random-"):
            side = maps.load(unit.map).width
            assert math.dist(unit.start, unit.goal) >= 0.33 * side - 1e-9
            assert bfs_connected(maps.load(unit.map), unit.start, unit.goal)
    baselines = [c.planner for c in experiment.planner_configs if c.planner.startswith("ompl-")]
    assert sorted(baselines) == sorted(n for n, b in BASELINES.items() if not b.needs_footprint)


def test_movingai_experiment_covers_the_family(shipped_units):
    units = shipped_units["movingai"]
    family = [e.name for e in maps.catalog() if e.family == "movingai"]
    assert list(dict.fromkeys(u.map for u in units)) == family
    assert all(u.query_id.startswith("scen-") for u in units)
    assert all(u.reference_length is not None and u.reference_length > 0 for u in units)


def test_indoor_experiment_uses_metres(shipped_units):
    units = shipped_units["indoor"]
    assert {u.resolution_m for u in units} == {0.1}
    assert {u.safety_distance_cells for u in units} == {3}
    configs = {c.name: c.param_dict for c in units[0].planners}
    assert configs["improved-hybrid-astar"]["safety_distance"] == 3
    assert configs["safe-astar-cost"]["penalty"] == "cost"
    assert configs["hybrid-meeting-bound-stop"]["stop"] == "optimal"
    grids = {}
    for unit in units:
        assert math.dist(unit.start, unit.goal) >= 50 - 1e-9
        if unit.map not in grids:
            grids[unit.map] = grid_of(unit)
        grid = grids[unit.map]
        assert planners.solve("astar", grid, unit.start, unit.goal).solved, unit.benchmark_name


def test_a_different_seed_changes_the_unit_seeds(tmp_path):
    text = (EXPERIMENTS_DIR / "paper.yaml").read_text()
    path = write(tmp_path, text.replace("seed: 2024", "seed: 2025"))
    ours = load_experiment(path).units(planners=["astar"], max_queries=1)
    shipped = load_experiment("paper").units(planners=["astar"], max_queries=1)
    assert [u.start for u in ours] == [u.start for u in shipped]
    assert all(a.seed != b.seed for a, b in zip(ours, shipped, strict=True))


# -- narrowing ---------------------------------------------------------------------------------
def test_narrowing():
    experiment = load_experiment("paper")
    units = experiment.units(planners=["jps", "astar"], max_queries=2, runs=1)
    assert len(units) == 6
    assert [u.query_id for u in units[:2]] == ["paper", "random-0"]
    assert {tuple(c.name for c in u.planners) for u in units} == {("astar", "jps")}
    assert {u.runs for u in units} == {1}
    assert len(experiment.units(planners="astar", max_queries=1)) == 3


def test_narrowing_mistakes_are_errors():
    experiment = load_experiment("paper")
    with pytest.raises(ExperimentError, match=r"no configuration 'a-star'; valid: astar, "):
        experiment.units(planners=["a-star"])
    with pytest.raises(ExperimentError, match="no configuration selected"):
        experiment.units(planners=[])
    with pytest.raises(ExperimentError, match=r"max_queries: expected a whole number >= 1"):
        experiment.units(max_queries=0)
    with pytest.raises(ExperimentError, match=r"runs: expected a whole number >= 1"):
        experiment.units(runs=1.5)


# -- mistakes ----------------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("changes", "expected"),
    [
        (
            {"planner": "{x: {planner: astar}}"},
            ["planner: unknown key (did you mean 'planners'?)", "valid keys: name, description"],
        ),
        (
            {"maps": "[paper-10x11]"},
            ["maps[0]: 'paper-10x11' is not a catalogue map or file", "'paper-10x10'"],
        ),
        ({"maps": "[no-such-*]"}, ["maps[0]: 'no-such-*' matches no catalogue map and no file"]),
        (
            {"planners": "{x: {planner: a-star}}"},
            [
                "planners.x.planner: unknown planner 'a-star'",
                "astar, bidirectional-astar",
                "ompl-prm",
            ],
        ),
        (
            {"planners": "{x: {planner: ompl-prm, range: 2}}"},
            ["planners.x.range: planner 'ompl-prm' has no parameter 'range'", "parameters: none"],
        ),
        (
            {"planners": "{hybrid-s2: {planner: improved-hybrid-astar, safety_distnce: 2}}"},
            [
                "planners.hybrid-s2.safety_distnce:",
                "(did you mean 'safety_distance'?)",
                "valid parameters: movement, bidirectional, jps, safety, stop, safety_distance,",
            ],
        ),
        (
            {"planners": "{x: {planner: astar, smooth: maybe}}"},
            ["planners.x.smooth: parameter 'smooth' must be a bool, got 'maybe'"],
        ),
        (
            {"planners": "{x: {planner: safe-astar, safety_distance: 0}}"},
            ["planners.x.safety_distance: parameter 'safety_distance' = 0 is outside its range"],
        ),
        (
            {"planners": "{x: {planner: astar, movement: '4'}}"},
            ["planners.x.movement: the movement model is the experiment's"],
        ),
        ({"planners": "{}"}, ["planners: expected a non-empty mapping", "ompl-rrtstar"]),
        ({"runs": "five"}, ["runs: expected a whole number >= 1, got 'five'"]),
        ({"time_limit_s": "0"}, ["time_limit_s: expected a number > 0 and <= 86400, got 0"]),
        ({"seed": "-1"}, ["seed: expected a whole number >= 0, got -1"]),
        ({"movement": "6"}, ["movement: unknown movement '6'; valid: 4, 8, 8-corner-cutting"]),
        (
            {"safety": "{distance_cells: 0}"},
            ["safety.distance_cells: expected a whole number >= 1, got 0"],
        ),
        (
            {"safety": "{d: 5, penlty: cost}"},
            ["safety.penlty: unknown key (did you mean 'penalty'?)", "valid keys: distance_cells"],
        ),
        (
            {"metrics": "[length]"},
            ["metrics[0]: unknown metric 'length'", "length_cells, length_m"],
        ),
        ({"queries": "{map: false}"}, ["queries: selects no query"]),
        (
            {"queries": "{random: {count: 0}}"},
            ["queries.random.count: expected a whole number >= 1"],
        ),
        (
            {"queries": "{pairs: [{id: a, start: [0, 9], goal: [9]}]}"},
            ["queries.pairs[0].goal: expected a cell [x, y] of whole numbers >= 0, got [9]"],
        ),
        (
            {"safety": "{penalty: cost}", "planners": "{h: {planner: improved-hybrid-astar}}"},
            ["planners.h: penalty='cost' needs", "the experiment's safety.penalty"],
        ),
    ],
)
def test_a_mistake_names_the_file_the_key_and_the_choices(tmp_path, changes, expected):
    path = write(tmp_path, **changes)
    error = error_of(path)
    assert len(error.problems) == 1
    assert str(error).startswith(f"{path}: ")
    for fragment in expected:
        assert fragment in str(error)


def test_malformed_yaml_names_the_line(tmp_path):
    path = write(tmp_path, runs="2: 3")
    error = error_of(path)
    assert str(error).startswith(f"{path}:3: invalid YAML")
    assert error.line == 3


def test_a_repeated_key_is_an_error(tmp_path):
    path = write(tmp_path, planners="{astar: {planner: astar}, astar: {planner: jps}}")
    assert str(error_of(path)).startswith(f"{path}:7: invalid YAML: key 'astar' appears twice")


def test_missing_file_and_required_keys(tmp_path):
    with pytest.raises(ExperimentError, match="shipped experiments: indoor, movingai, paper"):
        load_experiment("no-such-experiment")
    with pytest.raises(ExperimentError, match="file not found"):
        load_experiment(tmp_path / "missing.yaml")
    error = error_of(write(tmp_path, "description: nothing else\n"))
    keys = [p.split(":")[0] for p in error.problems]
    assert keys == ["name", "seed", "maps", "queries", "planners"]


def test_every_mistake_is_reported_together(tmp_path):
    path = write(
        tmp_path,
        runs="0",
        colour="blue",
        maps="[paper-10x10, nowhere.map]",
        planners="{a: {planner: astar, smoth: true}, b: {planner: rrt}}",
    )
    error = error_of(path)
    keys = [p.split(":")[0] for p in error.problems]
    assert keys == ["colour", "runs", "maps[1]", "planners.a.smoth", "planners.b.planner"]
    assert "(did you mean 'smooth'?)" in error.problems[3]
    assert "(did you mean 'ompl-rrt'?)" in error.problems[4]
    assert str(error).count(f"{path}: ") == 5


def test_a_pair_on_a_blocked_or_missing_cell_names_map_and_query(tmp_path):
    pairs = "[{id: wall, start: [1, 1], goal: [9, 0]}, {id: far, start: [0, 0], goal: [0, 10]}]"
    error = error_of(write(tmp_path, queries=f"{{pairs: {pairs}}}"), expand=True)
    assert error.problems == (
        "queries.pairs[0] (wall) on maps[0] (paper-10x10): start (1, 1) is a blocked cell",
        "queries.pairs[1] (far) on maps[0] (paper-10x10): goal (0, 10) is off the 10x10 map "
        "(width x height)",
    )


def test_pairs_apply_to_every_map(tmp_path):
    queries = "{map: true, pairs: [{id: corner, start: [0, 9], goal: [9, 0]}]}"
    units = load_experiment(write(tmp_path, maps="[paper-*]", queries=queries)).units()
    assert [(u.map, u.query_id) for u in units] == [
        (m, q) for m in ("paper-10x10", "paper-20x20", "paper-50x50") for q in ("paper", "corner")
    ]


# -- random queries ----------------------------------------------------------------------------
def test_random_queries_are_reproducible_far_apart_and_connected(tmp_path):
    queries = "{random: {count: 15, seed: 4, min_distance_cells: 12}}"
    path = write(tmp_path, maps="[paper-50x50]", queries=queries)
    units = load_experiment(path).units()
    assert [u.query_id for u in units] == [f"random-{i}" for i in range(15)]
    again = load_experiment(path).units()
    assert [(u.start, u.goal) for u in again] == [(u.start, u.goal) for u in units]
    assert len({frozenset((u.start, u.goal)) for u in units}) == 15
    grid = maps.load("paper-50x50")
    for unit in units:
        assert math.dist(unit.start, unit.goal) >= 12
        assert bfs_connected(grid, unit.start, unit.goal)
        assert planners.solve("dijkstra", grid, unit.start, unit.goal).solved
    other = write(tmp_path, path.read_text().replace("seed: 4", "seed: 5"), name="other.yaml")
    assert [u.start for u in load_experiment(other).units()] != [u.start for u in units]


@pytest.mark.parametrize(("movement", "crosses"), [("8", False), ("8-corner-cutting", True)])
def test_random_queries_follow_the_movement_model(tmp_path, movement, crosses):
    (tmp_path / "diagonal.yaml").write_text(DIAGONAL)
    queries = "{random: {count: 40, seed: 2}}"
    path = write(tmp_path, maps="[diagonal.yaml]", queries=queries, movement=f"'{movement}'")
    units = load_experiment(path).units()
    grid = maps.load(tmp_path / "diagonal.yaml")
    # Cells right of the wall (x > y + 2) form the smaller region.
    sides = [(u.start[0] > u.start[1] + 2, u.goal[0] > u.goal[1] + 2) for u in units]
    assert any(a != b for a, b in sides) == crosses
    for unit in units:
        assert unit.start != unit.goal
        assert bfs_connected(grid, unit.start, unit.goal, corner_cutting=crosses)


def test_too_few_random_pairs_name_the_map(tmp_path):
    path = write(tmp_path, queries="{random: {count: 3, min_distance_cells: 20}}")
    error = error_of(path, expand=True)
    assert "queries.random on maps[0] (paper-10x10): found only 0 of 3 pairs" in str(error)


# -- maps, metres and files --------------------------------------------------------------------
def test_distance_m_converts_per_map_resolution(tmp_path):
    (tmp_path / "diagonal.yaml").write_text(DIAGONAL)
    settings = {
        "maps": "[paper-10x10, diagonal.yaml]",
        "planners": "{hybrid: {planner: improved-hybrid-astar}, "
        "fixed: {planner: safe-astar, safety_distance: 1}}",
        "safety": "{distance_m: 0.6}",
    }
    units = load_experiment(write(tmp_path, **settings)).units()
    # 0.6 m is 1.2 cells of 0.5 m (2 cells) and 2.4 cells of 0.25 m (3 cells).
    cells = {u.map: u.safety_distance_cells for u in units}
    assert cells == {"paper-10x10": 2, "diagonal.yaml": 3}
    for unit in units:
        configs = {c.name: c.param_dict for c in unit.planners}
        assert configs["hybrid"]["safety_distance"] == unit.safety_distance_cells
        assert configs["fixed"]["safety_distance"] == 1
    # After resampling to 0.1 m cells, 0.6 m is 6 cells on both maps.
    pairs = "{pairs: [{id: a, start: [0, 0], goal: [3, 3]}]}"
    path = write(tmp_path, **settings, queries=pairs, resolution_m="0.1", name="fine.yaml")
    assert {u.safety_distance_cells for u in load_experiment(path).units()} == {6}


def test_file_maps_globs_and_options(tmp_path):
    (tmp_path / "maps").mkdir()
    for name in ("b", "a"):
        (tmp_path / "maps" / f"{name}.yaml").write_text(DIAGONAL.replace("diagonal", name))
    path = write(
        tmp_path,
        maps="['maps/*.yaml', {map: arena, options: {water: free}}]",
        queries="{map: true, scen: {sample: 2, seed: 3}}",
    )
    units = load_experiment(path).units()
    files = [str((tmp_path / "maps" / n).resolve()) for n in ("a.yaml", "b.yaml")]
    assert [(u.map_source, u.query_id) for u in units[:2]] == [(f, "across") for f in files]
    # Named as the glob found them, relative to the experiment's folder.
    assert [u.map for u in units[:2]] == ["maps/a.yaml", "maps/b.yaml"]
    arena = units[2:]
    assert {(u.map, u.map_source) for u in arena} == {("arena [water=free]", "arena")}
    assert dict(arena[0].map_options) == {"water": "free"}
    assert len(arena) == len(maps.entry("arena").queries()) + 2
    assert [u.query_id[:5] for u in arena[-2:]] == ["scen-", "scen-"]
    assert all(u.reference_length is not None for u in arena)


def test_a_map_listed_twice_is_an_error(tmp_path):
    error = error_of(write(tmp_path, maps="[paper-*, paper-10x10]"))
    assert error.problems == ("maps[1]: paper-10x10 is already listed by maps[0]",)


def test_own_queries_refuse_a_changed_resolution(tmp_path):
    error = error_of(write(tmp_path, resolution_m="0.25"), expand=True)
    assert "queries.map/queries.scen on maps[0] (paper-10x10)" in str(error)
    assert "0.5 m grid" in str(error)


def test_reference_lengths_only_for_their_movement_model(tmp_path):
    path = write(tmp_path, maps="[arena]", queries="{scen: {sample: 3}}", movement="'4'")
    units = load_experiment(path).units()
    assert len(units) == 3 and all(u.reference_length is None for u in units)
    assert {u.movement for u in units} == {"4"}


def test_settings_reach_the_units(tmp_path):
    path = write(tmp_path, metrics="[length_cells, safety_cost]", simplify="true")
    experiment = load_experiment(path)
    (unit,) = experiment.units()
    assert experiment.text_sha256 == hashlib.sha256(path.read_bytes()).hexdigest()
    assert unit.metrics == ("length_cells", "safety_cost")
    assert unit.simplify and unit.runs == 2 and unit.time_limit_s == 0.5
    assert unit.experiment == "demo" and unit.seed == derive_seed(7, "paper-10x10", (), "paper")
    assert (unit.safety_distance_cells, unit.safety_factor) == (1, 5.0)


def test_seeds_do_not_depend_on_where_the_files_are(tmp_path):
    for folder in ("a", "b"):
        (tmp_path / folder).mkdir()
        (tmp_path / folder / "m.map").write_text(
            "type octile\nheight 3\nwidth 4\nmap\n....\n....\n....\n"
        )
        (tmp_path / folder / "e.yaml").write_text(
            "name: e\nseed: 1\nmaps: [m.map]\n"
            "queries: {pairs: [{id: q, start: [0, 0], goal: [3, 2]}]}\n"
            "planners: {astar: {planner: astar}}\n"
        )
    (a,), (b,) = (load_experiment(tmp_path / f / "e.yaml").units() for f in ("a", "b"))
    assert a.map_source != b.map_source and a.seed == b.seed
    # The same name in the results too, wherever the files are.
    assert a.map == b.map == "m.map"
