"""The anytime planners' first solutions, per map: medians over queries, not over runs."""

from __future__ import annotations

import pandas as pd

from study.columns import length_at
from study.report.build import _first_solutions


def test_first_solutions_are_per_map_medians_of_per_query_medians():
    rows = []
    # On map "a", query q0 has runs at 1, 2 and 30 ms (its median 2 ms) and q1 nine at 4 ms:
    # the median over the two queries is 3 ms; over the twelve runs it would be 4 ms.
    for query, times in {"q0": [1, 2, 30], "q1": [4] * 9}.items():
        for run, ms in enumerate(times):
            rows.append(("a", query, run, ms / 1000, 10.0))
    rows.append(("b", "q0", 0, 0.050, 20.0))
    runs = pd.DataFrame(
        rows, columns=["map", "query_id", "run", "first_solution_time_s", length_at(250)]
    ).assign(planner_config="rrt*", solved=True, time_limit_s=0.25)
    table = _first_solutions(runs, ["rrt*"]).set_index("configuration")
    assert table.loc["`rrt*`", "a"] == "3.00 ms; 10.0 cells at 250 ms"
    assert table.loc["`rrt*`", "b"] == "50.0 ms; 20.0 cells at 250 ms"
    assert _first_solutions(runs, []) is None
