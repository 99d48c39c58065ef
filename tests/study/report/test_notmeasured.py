"""What was not measured: each limit said once, from the results' own columns."""

from __future__ import annotations

import pandas as pd

from study.report.notmeasured import checker_handicap, not_measured


def _runs(with_sampling: bool) -> pd.DataFrame:
    planners = ["astar", "ompl-rrtconnect"] if with_sampling else ["astar"]
    return pd.DataFrame(
        {
            "map": "paper-10x10",
            "planner_config": planners,
            "planner": planners,
            "checker_share": [float("nan"), 0.4][: len(planners)],
            "state_checks": [0, 100][: len(planners)],
            "motion_checks": [0, 50][: len(planners)],
            "checker_time_s": [0.0, 0.003][: len(planners)],
            "cells_examined": [0, 900][: len(planners)],
            "unit_key": "k",
            "unit_warm_up_s": 0.5,
            "host": "h",
            "cpu": "c",
            "cpu_count": 2,
            "platform": "p",
        }
    )


def test_the_checker_numbers_are_given_once_and_referred_to():
    runs = _runs(with_sampling=True)
    numbers = checker_handicap(runs)
    assert "a median 40 %" in numbers
    bullets = not_measured(runs, {"engine": "local"})
    # The limit is stated; its numbers stay beside the time table, not repeated here.
    (checkers,) = [b for b in bullets if "Python" in b]
    assert 'under "Time to solution"' in checkers and "40 %" not in checkers
    assert not [b for b in not_measured(_runs(with_sampling=False), {}) if "Python" in b]
