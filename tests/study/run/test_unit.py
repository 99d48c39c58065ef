"""Units as OMPL Benchmarks: our columns in the log, the database, the Parquet table, backends."""

from __future__ import annotations

import os
import shutil
import sqlite3
import subprocess
import sys
import textwrap

import numpy as np
import pandas as pd
import pytest

import maps
from planners import PLANNERS, solve
from planners.baselines import BASELINES
from planners.ompl import GridPlanner, make_ompl_planner
from study.cli import main
from study.columns import TIMING
from study.experiment import load_experiment
from study.results import ResultStore, load_results, runs_frame
from study.run.backends import LocalBackend, UnitFailure, _exit_reason
from study.run.log_rows import STATUS_NAMES
from study.run.log_text import benchmark_name, log_text, utf8_text
from study.run.runner import plan
from study.run.unit_benchmark import run_unit
from study.units import PlannerConfig, Unit

PAPER_MAPS = ["paper-10x10", "paper-20x20", "paper-50x50"]
GRID_CONFIGS = tuple(PlannerConfig(name, name) for name in PLANNERS)


def paper_unit(map_name: str, planners=GRID_CONFIGS, **kwargs) -> Unit:
    (q,) = maps.entry(map_name).queries()
    options = {"experiment": "test", "seed": 11, "runs": 2, "time_limit_s": 1.0} | kwargs
    return Unit(
        map=map_name, query_id=q.name, start=q.start, goal=q.goal, planners=planners, **options
    )


@pytest.fixture(scope="module")
def paper_store(tmp_path_factory):
    """The grid planners and two baselines on the three paper maps, run by the local backend."""
    store = ResultStore(tmp_path_factory.mktemp("results"))
    configs = (*GRID_CONFIGS, PlannerConfig("rrtc", "ompl-rrtconnect"))
    units = [paper_unit(name, configs) for name in PAPER_MAPS]
    outcomes = dict(LocalBackend(2).run(units))
    for unit in units:
        assert not isinstance(outcomes[unit], UnitFailure), outcomes[unit]
        store.commit(outcomes[unit])
    return store, units


def test_status_names_follow_ompl():
    assert STATUS_NAMES[6] == "exact solution" and STATUS_NAMES[4] == "timeout"
    assert STATUS_NAMES[7] == "crash" and len(STATUS_NAMES) == 10


def test_grid_planners_in_benchmark_match_the_core(paper_store):
    store, units = paper_store
    runs = store.read_runs()
    assert len(runs) == 3 * (len(PLANNERS) + 1) * 2
    assert runs["solved"].all() and runs["path_valid"].all()
    for unit in units:
        grid = maps.load(unit.map)
        for name in PLANNERS:
            core = solve(name, grid, unit.start, unit.goal)
            rows = runs[(runs["map"] == unit.map) & (runs["planner_config"] == name)]
            assert len(rows) == 2 and (rows["status"] == "exact solution").all()
            assert (rows["expanded_nodes"] == core.expansions).all()
            assert (rows["graph_states"] == core.expansions).all()  # not OMPL's 0
            assert (rows["generated_nodes"] == core.generated).all()
            for column in (
                "search_time_s",
                "search_time_in_run_s",
                "warm_up_search_time_s",
                "floor_search_time_s",
            ):
                assert (rows[column] > 0).all(), column
            # OMPL's clock is the search in the run, the smoothing and the rest, each its column
            parts = rows["search_time_in_run_s"] + rows["smoothing_time_s"]
            assert rows["overhead_time_s"].to_numpy() == pytest.approx(
                (rows["ompl_time_s"] - parts).to_numpy(), abs=1e-9
            )
            assert (rows["overhead_time_s"] > 0).all()
            if core.smoothed is None:
                assert rows["length_cells"].to_numpy() == pytest.approx(core.length_cells)
            else:
                curve = np.hypot(*np.diff(core.smoothed, axis=0).T).sum()
                assert rows["length_cells"].to_numpy() == pytest.approx(curve)
            assert rows["solution_length"].to_numpy() == pytest.approx(
                rows["length_cells"].to_numpy(), rel=1e-5
            )


def test_deterministic_rows_repeat_exactly(paper_store):
    store, _ = paper_store
    runs = store.read_runs()
    grid_rows = runs[runs["planner"].isin(list(PLANNERS))]
    same = grid_rows.drop(columns=[*TIMING, "run", "run_seed"], errors="ignore").groupby(
        ["map", "planner_config"]
    )
    assert (same.nunique(dropna=False) <= 1).all().all()


def test_every_baseline_returns_only_exactly_valid_paths():
    # The paper units have no footprint: the body's planners are tests/study/robot/test_se2*.py's.
    plane = [n for n, b in BASELINES.items() if not b.needs_footprint]
    configs = tuple(
        PlannerConfig(
            name,
            name,
            {"range": 3.0} if any(p.name == "range" for p in BASELINES[name].params) else {},
        )
        for name in plane
    )
    # in worker processes: BIT* leaves a C++ reference cycle that nanobind reports at exit
    units = [paper_unit(name, configs, runs=1, time_limit_s=0.2) for name in PAPER_MAPS]
    for _, outcome in LocalBackend(2).run(units):
        rows = pd.DataFrame(outcome.rows)
        assert set(rows["planner_config"]) == set(plane)
        exact = rows[rows["status"] == "exact solution"]
        assert len(exact) >= len(plane) - 1, rows[["planner_config", "status"]]
        assert exact["path_valid"].all() and exact["solved"].all()
        assert exact["expanded_nodes"].isna().all()  # ours only


def test_time_limit_in_benchmark_is_a_prompt_timeout(tmp_path):
    occupancy = np.zeros((1500, 1500), dtype=bool)
    occupancy[100:, 750] = True  # a long wall: Dijkstra must flood most of the map
    path = tmp_path / "wall.npy"
    np.save(path, occupancy)
    unit = Unit(
        "test",
        str(path),
        "far",
        (10, 1400),
        (1490, 1400),
        (PlannerConfig("dijkstra", "dijkstra"),),
        seed=1,
        map_options={"resolution_m": 1.0},
        time_limit_s=0.02,
    )
    (row,) = run_unit(unit).rows
    assert row["status"] == "timeout" and not row["solved"]
    assert 0 < row["expanded_nodes"] and np.isnan(row["length_cells"])
    # OMPL's helper thread looks at the limit every 0.1 s at the latest
    assert row["ompl_time_s"] < 0.5


def test_a_crashing_planner_is_a_crash_row_and_the_others_still_run():
    def factory(name, si, grid, *, display_name, **params):
        if display_name == "broken":
            # the goal lies off this 1 x 1 map, so the search raises inside solve
            return GridPlanner(si, np.zeros((1, 1), bool), name, display_name=display_name)
        return make_ompl_planner(name, si, grid, display_name=display_name, **params)

    configs = (PlannerConfig("astar", "astar"), PlannerConfig("broken", "astar"))
    rows = pd.DataFrame(run_unit(paper_unit("paper-10x10", configs), planner_factory=factory).rows)
    broken = rows[rows["planner_config"] == "broken"]
    assert (broken["status"] == "crash").all() and not broken["solved"].any()
    assert broken["error"].str.startswith("QueryError: start (0, 9) is outside").all()
    good = rows[rows["planner_config"] == "astar"]
    assert len(good) == 2 and good["solved"].all() and good["error"].isna().all()


def test_database_opens_in_planner_arena_and_agrees_with_parquet(paper_store):
    from plannerarena.database import load_database

    store, units = paper_store
    data = load_database(store.database)
    assert data["problem_names"] == [u.benchmark_name for u in units]
    assert {"map", "query id", "unit key", "rng seed", "movement", "d", "penalty"} <= set(
        data["parameters"]
    )
    assert {
        "expanded nodes",
        "generated nodes",
        "search time",
        "min clearance cells",
        "unsafe samples",
        "safety cost",
        "total turning rad",
        "max curvature",
        "smoothing repairs",
        "path valid",
    } <= set(data["attributes"])
    assert set(data["planner_configs"]["planner"].to_list()) == {*PLANNERS, "rrtc"}

    with sqlite3.connect(store.database) as con:
        db = pd.read_sql_query(
            "SELECT e.unit_key, p.name AS planner, r.* FROM runs r "
            "JOIN plannerConfigs p ON r.plannerid = p.id "
            "JOIN experiments e ON r.experimentid = e.id ORDER BY r.id",
            con,
        )
    db["planner"] = db["planner"].str.removeprefix("geometric_")
    db["run"] = db.groupby(["unit_key", "planner"]).cumcount()
    db = db.add_prefix("db_")
    table = store.read_runs()
    joined = table.merge(
        db,
        left_on=["unit_key", "planner_config", "run"],
        right_on=["db_unit_key", "db_planner", "db_run"],
    )
    assert len(joined) == len(table) == len(db)
    for ours, theirs in [
        ("ompl_time_s", "time"),
        ("search_time_s", "search_time"),
        ("expanded_nodes", "expanded_nodes"),
        ("length_cells", "length_cells"),
        ("min_clearance_cells", "min_clearance_cells"),
        ("status_code", "status"),
    ]:
        a = joined[ours].astype(float).to_numpy()
        b = joined[f"db_{theirs}"].astype(float).to_numpy()
        np.testing.assert_allclose(a, b, rtol=1e-5, equal_nan=True)


def test_parallel_equals_sequential_and_seeds_reproduce(paper_store):
    store, units = paper_store
    unit = units[1]
    again = runs_frame(dict(LocalBackend(1).run([unit]))[unit].rows)
    first = store.read_runs()
    first = first[first["unit_key"] == unit.key()].reset_index(drop=True)
    columns = [c for c in first.columns if c not in TIMING and not c.startswith("simplif")]
    # the baselines too: RRT-Connect's paths follow from the recorded seed
    pd.testing.assert_frame_equal(first[columns], again[columns])


def test_backend_reports_failures_per_unit():
    bad = Unit("test", "no-such-map.map", "q", (0, 0), (1, 1), GRID_CONFIGS[:1], seed=1)
    ((unit, failure),) = list(LocalBackend(1).run([bad]))
    assert unit == bad and isinstance(failure, UnitFailure)
    assert failure.error.startswith("MapFormatError: no-such-map.map")
    assert _exit_reason(-9) == "the worker process was killed by SIGKILL"


def test_a_benchmark_run_leaves_nothing_on_stderr(tmp_path):
    script = textwrap.dedent(
        f"""
        from study.run.backends import LocalBackend
        from study.results import ResultStore
        from study.units import PlannerConfig, Unit

        def main():
            configs = (PlannerConfig("hybrid", "improved-hybrid-astar"),
                       PlannerConfig("rrtc", "ompl-rrtconnect"), PlannerConfig("prm", "ompl-prm"),
                       PlannerConfig("bitstar", "ompl-bitstar"))
            unit = Unit("t", "paper-50x50", "paper", (2, 47), (45, 3), configs, seed=3,
                        time_limit_s=0.1)
            store = ResultStore({str(tmp_path)!r})
            for _, outcome in LocalBackend(1).run([unit]):
                store.commit(outcome)
            print(len(store.read_runs()))

        if __name__ == "__main__":
            main()
        """
    )
    proc = subprocess.run(
        [sys.executable, "-c", script], capture_output=True, text=True, check=False, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stderr == ""
    assert proc.stdout.strip() == "4"


def test_first_run_paths_and_expanded_cells_are_kept(paper_store):
    store, units = paper_store
    paths, runs = store.read_paths(), store.read_runs()
    assert len(paths) == 3 * (len(PLANNERS) + 1)
    first = runs[runs["run"] == 0].set_index(["unit_key", "planner_config"])
    for record in paths.itertuples():
        unit = next(u for u in units if u.key() == record.unit_key)
        assert (record.points_x[0], record.points_y[0]) == (
            unit.start[0] + 0.5,
            unit.start[1] + 0.5,
        )
        assert (record.points_x[-1], record.points_y[-1]) == (
            unit.goal[0] + 0.5,
            unit.goal[1] + 0.5,
        )
        row = first.loc[(record.unit_key, record.planner_config)]
        assert record.status == row["status"] == "exact solution"
        if record.planner in PLANNERS:
            cells = len(record.expanded_x)
            assert cells == len(record.expanded_y) and 0 < cells <= row["expanded_nodes"]
            if "bidirectional" not in record.planner and record.planner != "improved-hybrid-astar":
                assert cells == row["expanded_nodes"]  # both directions may expand one cell
        else:
            assert record.expanded_x is None


def test_a_stochastic_planner_does_not_depend_on_the_other_planners():
    rrtc = PlannerConfig("rrtc", "ompl-rrtconnect")
    alone = paper_unit("paper-50x50", (rrtc,), runs=3, time_limit_s=0.5)
    crowded = paper_unit(
        "paper-50x50",
        (PlannerConfig("rrt", "ompl-rrt"), rrtc, PlannerConfig("prm", "ompl-prm")),
        runs=3,
        time_limit_s=0.2,
    )
    lengths = {}
    for unit, outcome in LocalBackend(2).run([alone, crowded]):
        rows = [r for r in outcome.rows if r["planner_config"] == "rrtc"]
        lengths[len(unit.planners)] = [(r["run_seed"], r["length_cells"]) for r in rows]
    assert lengths[1] == lengths[3]
    assert len({seed for seed, _ in lengths[1]}) == 3  # each run its own seed


# File names that OMPL's log cannot carry as they are: a line break, " = " (where the converter
# splits a property), a blank (where it cuts the experiment name) and bytes that are not UTF-8.
AWKWARD_NAMES = [b"two\nlines.map", b"hall = east.map", b"room 2.map", b"caf\xe9-\xff.map"]
NAMES_EXPERIMENT = """\
name: names
seed: 2
runs: 1
time_limit_s: 0.5
maps: [{folder}/*.map]
queries:
  pairs: [{{id: across, start: [0, 0], goal: [7, 7]}}]
planners:
  astar: {{planner: astar}}
"""


def test_awkward_map_file_names_run_resume_and_read_back(tmp_path, capsys):
    source = maps.entry("empty-8-8").path
    folder = os.fsencode(tmp_path / "grids")
    os.mkdir(folder)
    for name in AWKWARD_NAMES:
        shutil.copyfile(source, os.path.join(folder, name))
    experiment = tmp_path / "names.yaml"
    experiment.write_text(NAMES_EXPERIMENT.format(folder=os.fsdecode(folder)))
    run = ["run", str(experiment), "--out", str(tmp_path / "out"), "--workers", "1"]
    assert main(run) == 0
    assert main([*run, "--resume"]) == 0
    assert "4 units committed" in capsys.readouterr().out

    runs, paths, _ = load_results(tmp_path / "out")
    files = [os.fsdecode(os.path.join(folder, name)) for name in AWKWARD_NAMES]
    # the Parquet tables keep each name whole, as UTF-8 can (bytes that are not UTF-8 as \xNN)
    assert sorted(runs["map"]) == sorted(paths["map"]) == sorted(map(utf8_text, files))
    assert runs["solved"].all()
    assert utf8_text(files[3]).endswith("caf\\xe9-\\xff.map")
    with sqlite3.connect(tmp_path / "out" / "results.db") as con:
        stored = con.execute("SELECT name, map, unit_key FROM experiments").fetchall()
    units = {unit.key(): unit for unit in plan(load_experiment(experiment))}
    # the database: every name whole under the log's one rule, a different name for each map
    assert sorted(name for name, _, _ in stored) == sorted(
        benchmark_name(unit) for unit in units.values()
    )
    assert len({name for name, _, _ in stored}) == len(AWKWARD_NAMES)
    assert {key: name for _, name, key in stored} == {
        key: log_text(unit.map) for key, unit in units.items()
    }
    assert "\n" not in "".join(name for name, _, _ in stored)
