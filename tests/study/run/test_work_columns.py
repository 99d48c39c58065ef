"""The checks every run asked of our Python checkers, in the rows and the database."""

from __future__ import annotations

import math
import sqlite3

from study.results import ResultStore
from study.run.unit_benchmark import run_unit
from study.units import PlannerConfig
from tests.study.run.test_unit import paper_unit


def test_runs_count_their_checks_and_fill_the_valid_segment_fraction(tmp_path):
    configs = (PlannerConfig("astar", "astar"), PlannerConfig("rrtstar", "ompl-rrtstar"))
    outcome = run_unit(paper_unit("paper-20x20", configs, runs=2, time_limit_s=0.1))
    rows = {}
    for row in outcome.rows:
        rows.setdefault(row["planner_config"], []).append(row)
    for row in rows["rrtstar"]:
        assert row["motion_checks"] > 100 and row["cells_examined"] >= row["motion_checks"]
        assert 0 < row["checker_time_s"] < row["ompl_time_s"]
        assert row["checker_share"] == row["checker_time_s"] / row["ompl_time_s"]
        assert 0 < row["valid_segment_fraction"] < 1  # OMPL's own would read 0
    for row in rows["astar"]:
        # The grid planner checks cells itself; only OMPL's reading of start and goal reaches
        # the checkers, and the Benchmark's checks of the solution path are left out.
        assert (row["state_checks"], row["motion_checks"], row["cells_examined"]) == (2, 0, 0)
        assert math.isnan(row["valid_segment_fraction"])
    store = ResultStore(tmp_path)
    store.commit(outcome)
    with sqlite3.connect(store.database) as db:
        got = dict(
            db.execute(
                "SELECT p.name, MIN(r.valid_segment_fraction IS NULL) FROM runs r "
                "JOIN plannerConfigs p ON r.plannerid = p.id GROUP BY p.name"
            ).fetchall()
        )
    assert got == {"geometric_astar": 1, "geometric_rrtstar": 0}
