"""Anytime runs' first solutions and cost-over-time curves from the planner's own best cost, not
from OMPL's 5 ms progress samples."""

from __future__ import annotations

import math
import sqlite3

import numpy as np
import pandas as pd
import pytest

from study.report.ompl_progress import load_progress
from study.results import ResultStore
from study.run.measure import progress_rows
from study.run.unit_benchmark import run_unit
from study.units import PlannerConfig, Unit

# OMPL's Benchmark samples progress every 5 ms: the floor under every sampled first solution.
SAMPLE_PERIOD_S = 0.005
ANYTIME = (
    PlannerConfig("rrtstar", "ompl-rrtstar"),
    PlannerConfig("informed", "ompl-informed-rrtstar"),
    PlannerConfig("bitstar", "ompl-bitstar"),
    PlannerConfig("prm", "ompl-prm"),
)


def open_map_unit(tmp_path, planners=ANYTIME, **kwargs) -> Unit:
    """A query across an empty 16 × 16 map, which RRT*, Informed RRT* and BIT* solve with a
    straight line in their first milliseconds: inside OMPL's first progress period."""
    path = tmp_path / "open.map"
    path.write_text("type octile\nheight 16\nwidth 16\nmap\n" + ("." * 16 + "\n") * 16)
    options = {"experiment": "test", "seed": 5, "runs": 4, "time_limit_s": 0.12} | kwargs
    return Unit(
        map=str(path), query_id="q", start=(1, 1), goal=(14, 14), planners=planners, **options
    )


@pytest.fixture(scope="module")
def open_map_runs(tmp_path_factory):
    return pd.DataFrame(run_unit(open_map_unit(tmp_path_factory.mktemp("open"))).rows)


def test_every_solved_anytime_run_has_its_first_solution(open_map_runs):
    runs = open_map_runs
    assert runs["solved"].all()
    # BIT*'s runs among them: it proves the straight line optimal and returns before OMPL's
    # first sample.
    assert runs["first_solution_time_s"].notna().all(), runs[["planner_config", "ompl_time_s"]]
    assert (runs["first_solution_time_s"] > 0).all()
    assert (runs["first_solution_time_s"] <= runs["ompl_time_s"]).all()
    # ... and the length of its path after 10 ms, which only improves later on.
    at_10, at_50 = runs["length_at_10ms_cells"], runs["length_at_50ms_cells"]
    bit = runs["planner_config"] == "bitstar"
    # (exactly where its first solution came within the budget: a loaded machine can delay it)
    first = runs["first_solution_time_s"]
    assert bit.any() and (at_10[bit].notna() == (first[bit] <= 0.010)).all()
    seen = at_10.notna()
    assert (at_10[seen] >= at_50[seen]).all()
    assert (at_50 >= runs["length_cells"] * (1 - 1e-6)).all()  # PRM's: six decimals
    assert (runs["length_cells"] >= math.hypot(13, 13) * (1 - 1e-9)).all()


def test_a_first_solution_under_a_progress_period_is_recorded_as_such(open_map_runs):
    watched = open_map_runs[open_map_runs["planner_config"] != "prm"]
    # The planners that tell their best cost have it from the planner, not from the samples:
    # under the first progress period, which no sampled value can be (the straight line comes
    # in well under a millisecond of planning; the least of each planner's runs leaves room
    # for the runs a loaded machine delayed).
    by_planner = watched.groupby("planner_config")["first_solution_time_s"].min()
    assert (by_planner < SAMPLE_PERIOD_S).all(), by_planner
    # PRM, which does not tell its best cost, keeps the sampled value.
    prm = open_map_runs[open_map_runs["planner_config"] == "prm"]
    assert (prm["first_solution_time_s"] >= SAMPLE_PERIOD_S * 0.9).all()


def test_every_solved_anytime_run_has_its_solutions_in_the_progress_table(tmp_path):
    unit = open_map_unit(
        tmp_path,
        (PlannerConfig("rrtstar", "ompl-rrtstar"), PlannerConfig("bitstar", "ompl-bitstar")),
    )
    store = ResultStore(tmp_path / "results")
    outcome = run_unit(unit)
    store.commit(outcome)
    rows = pd.DataFrame(outcome.rows)
    assert rows["solved"].all()
    with sqlite3.connect(store.database) as db:
        ids = pd.read_sql_query(
            "SELECT r.id AS run_id, c.name AS name FROM runs r "
            "JOIN plannerConfigs c ON c.id = r.plannerid ORDER BY r.id",
            db,
        )
    ids["planner_config"] = ids["name"].str.removeprefix("geometric_")
    ids["run"] = ids.groupby("planner_config").cumcount()
    progress = load_progress(store.root).merge(ids[["run_id", "run"]], on="run_id")
    for (config, run), curve in progress.groupby(["planner_config", "run"]):
        row = rows[(rows["planner_config"] == config) & (rows["run"] == run)].iloc[0]
        finite = curve[np.isfinite(curve["best_cost"])].sort_values("time_s")
        # The curve starts at the run's first solution ...
        assert finite["time_s"].iloc[0] == pytest.approx(row["first_solution_time_s"])
        # ... only improves, and ends at the returned path's length.
        assert finite["best_cost"].is_monotonic_decreasing
        assert finite["best_cost"].iloc[-1] == pytest.approx(row["length_cells"], rel=1e-6)
    # Every run has a curve, BIT*'s that end before OMPL's first sample among them.
    assert len(progress.groupby(["planner_config", "run"])) == len(rows)


def test_two_solutions_at_one_time_give_one_progress_row_with_the_better_cost():
    # A change a poll saw after the run's end is put at its end, where the returned path can
    # be too: the database keeps one row per run and time, so the row must be the better.
    samples = [{"time REAL": "0.005", "best cost REAL": "9.0", "iterations INTEGER": "40"}]
    keys = ["time REAL", "best cost REAL", "iterations INTEGER"]
    solutions = [(0.001, 9.0), (0.007, 8.5), (0.007, 8.25)]
    rows = progress_rows(samples, solutions, keys, "best cost REAL")
    times = [row["time REAL"] for row in rows]
    assert times == ["0.001", "0.005", "0.007"]
    assert rows[-1]["best cost REAL"] == "8.25" and rows[-1]["iterations INTEGER"] == ""
