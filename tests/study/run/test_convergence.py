"""Time to first solution and length at fixed budgets, from progress samples or the run time."""

from __future__ import annotations

import math

import numpy as np
import pytest

from study.columns import BUDGETS_MS, length_at
from study.run.convergence import anytime_values, best_cost_series, single_solution_values
from study.run.unit_benchmark import run_unit
from study.units import PlannerConfig
from tests.study.run.test_unit import paper_unit


def samples(*pairs, key="best cost REAL"):
    return [{"time REAL": repr(t), key: c, "iterations INTEGER": "1"} for t, c in pairs]


def test_series_reads_both_type_words_and_sorts_by_time():
    got = best_cost_series(samples((0.2, "5"), (0.1, "inf"), key="best cost DOUBLE"))
    assert got == [(0.1, math.inf), (0.2, 5.0)]
    assert best_cost_series([{"time REAL": "0.1", "iterations INTEGER": "3"}]) == []


def test_anytime_values_take_the_last_sample_within_each_budget():
    got = anytime_values(
        best_cost_series(
            samples((0.005, "inf"), (0.012, "20"), (0.049, "18"), (0.051, "17"), (0.3, "16"))
        ),
        time_limit_s=0.25,
    )
    assert got["first solution time"] == 0.012
    assert got["length at 10ms cells"] is None  # no path yet
    assert got["length at 50ms cells"] == 18.0
    assert got["length at 100ms cells"] == got["length at 250ms cells"] == 17.0


def test_budgets_beyond_the_time_limit_are_not_measured():
    got = anytime_values(best_cost_series(samples((0.004, "9"), (0.2, "8"))), time_limit_s=0.05)
    assert got["length at 10ms cells"] == got["length at 50ms cells"] == 9.0
    assert got["length at 100ms cells"] is None and got["length at 250ms cells"] is None
    assert anytime_values([], time_limit_s=1.0)["first solution time"] is None


def test_a_single_solution_counts_from_its_time_on():
    got = single_solution_values(solved=True, time_s=0.06, length_cells=7.0, time_limit_s=1.0)
    assert [got[f"length at {ms}ms cells"] for ms in BUDGETS_MS] == [None, None, 7.0, 7.0]
    failed = single_solution_values(solved=False, time_s=0.01, length_cells=None, time_limit_s=1)
    assert failed["first solution time"] is None
    assert all(failed[f"length at {ms}ms cells"] is None for ms in BUDGETS_MS)


def test_rows_hold_convergence_for_anytime_and_single_solution_planners():
    configs = (
        PlannerConfig("astar", "astar"),
        PlannerConfig("rrtstar", "ompl-rrtstar"),
        PlannerConfig("rrtc", "ompl-rrtconnect"),
    )
    unit = paper_unit("paper-20x20", configs, runs=2, time_limit_s=0.12)
    rows = {}
    for row in run_unit(unit).rows:
        rows.setdefault(row["planner_config"], []).append(row)
    for row in rows["rrtstar"]:
        assert row["anytime"] is True and row["solved"]
        assert 0 < row["first_solution_time_s"] <= row["ompl_time_s"]
        lengths = [row[length_at(ms)] for ms in BUDGETS_MS if ms / 1000 <= 0.12]
        seen = [v for v in lengths if not np.isnan(v)]
        assert seen == sorted(seen, reverse=True)  # the best path only improves
        assert seen[-1] >= row["length_cells"] - 1e-6
        assert np.isnan(row[length_at(250)])  # beyond the limit
    for name in ("astar", "rrtc"):
        for row in rows[name]:
            assert row["anytime"] is False
            assert row["first_solution_time_s"] == pytest.approx(row["ompl_time_s"])
            reached = [ms for ms in BUDGETS_MS if row["ompl_time_s"] <= ms / 1000 <= 0.12]
            for ms in reached:
                assert row[length_at(ms)] == pytest.approx(row["length_cells"])
