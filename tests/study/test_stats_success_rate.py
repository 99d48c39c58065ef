"""A success rate's interval counts queries, not repeats: one query is one trial."""

from __future__ import annotations

import math

import pandas as pd
import pytest
from scipy import stats as scipy_stats

from study.stats import success_rate


def _one_query(solved: list[bool]) -> pd.DataFrame:
    return pd.DataFrame(
        {
            "map": "m",
            "query_id": "q0",
            "planner_config": "astar",
            "run": range(len(solved)),
            "solved": solved,
        }
    )


def _wilson(successes: float, n: float) -> tuple[float, float]:
    # Wilson (1927)
    p, z = successes / n, scipy_stats.norm.ppf(0.975)
    centre = (p + z**2 / (2 * n)) / (1 + z**2 / n)
    half = z / (1 + z**2 / n) * math.sqrt(p * (1 - p) / n + z**2 / (4 * n**2))
    return centre - half, centre + half


def test_identical_repeats_of_one_query_are_one_trial():
    # five identical runs of one query: the interval of one success in one trial
    # (0.207 to 1), not of five independent ones (0.566 to 1)
    row = success_rate(_one_query([True] * 5)).iloc[0]
    assert (row["successes"], row["trials"], row["queries"]) == (5, 5, 1)
    assert row["effective_trials"] == 1.0
    assert (row["ci_low"], row["ci_high"]) == pytest.approx(_wilson(1, 1))
    assert row["ci_low"] == pytest.approx(0.2065, abs=1e-4)
    assert row["ci_kind"] == "one query"


def test_varying_repeats_of_one_query_are_one_trial_too():
    # 3 of 5 runs solved: the rate is 0.6, but one query says nothing about the next one
    row = success_rate(_one_query([True, False, True, True, False])).iloc[0]
    assert row["rate"] == 0.6 and row["effective_trials"] == 1.0
    assert (row["ci_low"], row["ci_high"]) == pytest.approx(_wilson(0.6, 1))
    assert row["ci_kind"] == "one query"


def test_two_queries_are_clustered_as_before():
    runs = pd.concat([_one_query([True] * 5), _one_query([True] * 5).assign(query_id="q1")])
    row = success_rate(runs).iloc[0]
    assert row["effective_trials"] == pytest.approx(2.0) and row["ci_kind"] == "wilson"
    assert (row["ci_low"], row["ci_high"]) == pytest.approx(_wilson(2, 2))
