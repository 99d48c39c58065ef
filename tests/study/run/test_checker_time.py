"""A run's checker time is its planner's own checks' time: exact, never negative."""

from __future__ import annotations

import itertools

import pandas as pd

import planners.ompl.setup as ompl_setup
from study.run.unit_benchmark import run_unit
from study.units import PlannerConfig
from tests.study.run.test_unit import paper_unit

CONFIGS = (
    PlannerConfig("astar", "astar"),
    PlannerConfig("astar-max", "astar", {"ompl_simplifier": "simplify-max"}),
    PlannerConfig("rrtc", "ompl-rrtconnect"),
    PlannerConfig("rrt", "ompl-rrt"),
)


def growing_clock():
    """A clock whose n-th reading is ``n + (n - 1) + ... + 1``: each call of it comes 1 s
    further after the previous one than that one did, so later checks take longer, whatever
    the machine does: a check the Benchmark made after the run takes longer than any of the
    run's, and replaying it later still would take longer again."""
    readings = itertools.accumulate(itertools.count())
    return lambda: float(next(readings))


def test_checker_time_is_the_planners_checks_and_never_negative(monkeypatch):
    monkeypatch.setattr(ompl_setup, "_clock", growing_clock())
    rows = pd.DataFrame(run_unit(paper_unit("paper-50x50", CONFIGS, runs=3)).rows)
    assert rows["solved"].all()
    checks = rows["state_checks"] + rows["motion_checks"]
    assert (rows["checker_time_s"] >= 0).all(), rows[["planner_config", "checker_time_s"]]
    assert (rows["checker_time_s"] >= checks).all()  # each check took at least 1 s
    sampling = rows[rows["planner_config"].isin(["rrtc", "rrt"])]
    assert (sampling["motion_checks"] > 0).all() and sampling["motion_checks"].sum() > 1000
