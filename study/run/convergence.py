"""How a run's solution came and improved: time to the first solution, length at fixed budgets.

An anytime planner (RRT*, Informed RRT*, PRM, PRM*, BIT*) runs until its time limit whatever it
has found, so its run time is the budget, not a measurement. What it measures is how soon it
has a path and how good the path is after a given planning time. Both come from its best cost
over time (the best path's length in cells, infinite before the first one): the solutions it
was seen to find, each at its time (:mod:`study.run.measure`), or else OMPL's progress samples,
which the Benchmark takes every ``PROGRESS_PERIOD_S`` from the start of the run:

* ``first solution time`` — the first time with a finite best cost;
* ``length at B ms cells`` — the best cost at the last time no later than ``B`` (empty when
  the planner had no path by then, or when ``B`` is beyond the run's time limit).

Every other planner stops at its first solution: its run time (OMPL's ``time``) is its time to
solution, and its path length counts at every budget it reached.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

from study.columns import BUDGETS_MS, COLUMNS, length_at

# OMPL's Benchmark samples the progress properties this often (its Request's timeBetweenUpdates).
PROGRESS_PERIOD_S = 0.005
# The progress property that holds the best path's cost: REAL for most planners, DOUBLE for BIT*.
BEST_COST_KEYS = ("best cost REAL", "best cost DOUBLE")


def _log_name(ms: int) -> str:
    return COLUMNS[length_at(ms)].log_name


def _finite(text: str | None) -> float:
    try:
        value = float(text) if text not in (None, "") else math.inf
    except ValueError:
        return math.inf
    return value if math.isfinite(value) else math.inf


def best_cost_series(samples: Sequence[Mapping[str, str]]) -> list[tuple[float, float]]:
    """``(time, best cost)`` of each progress sample, in time order (cost ``inf`` before the
    first path; samples without a best cost are left out).

    >>> best_cost_series([{"time REAL": "0.01", "best cost REAL": "inf"},
    ...                   {"time REAL": "0.02", "best cost REAL": "7.5"}])
    [(0.01, inf), (0.02, 7.5)]
    """
    series = []
    for sample in samples:
        key = next((k for k in BEST_COST_KEYS if k in sample), None)
        if key is None or "time REAL" not in sample:
            continue
        series.append((float(sample["time REAL"]), _finite(sample[key])))
    return sorted(series)


def anytime_values(
    series: Sequence[tuple[float, float]], *, time_limit_s: float
) -> dict[str, float | None]:
    """An anytime run's ``first solution time`` and ``length at B ms cells`` from its best
    cost over time: ``(time, best cost)`` pairs, in time order (:func:`best_cost_series` of
    its progress samples, or the solutions it was seen to find).

    >>> values = anytime_values([(0.004, math.inf), (0.009, 9.0), (0.060, 8.0)],
    ...                         time_limit_s=0.06)
    >>> values["first solution time"], values["length at 10ms cells"]
    (0.009, 9.0)
    >>> values["length at 50ms cells"], values["length at 100ms cells"]
    (9.0, None)
    """
    first = next((t for t, cost in series if math.isfinite(cost)), None)
    out: dict[str, float | None] = {"first solution time": first}
    for ms in BUDGETS_MS:
        budget = ms / 1000
        seen = [cost for t, cost in series if t <= budget]
        best = seen[-1] if seen and budget <= time_limit_s else math.inf
        out[_log_name(ms)] = best if math.isfinite(best) else None
    return out


def single_solution_values(
    *, solved: bool, time_s: float, length_cells: float | None, time_limit_s: float
) -> dict[str, float | None]:
    """The same values for a planner that stops at its first solution.

    >>> single_solution_values(solved=True, time_s=0.02, length_cells=12.0, time_limit_s=0.25)
    {'first solution time': 0.02, 'length at 10ms cells': None, 'length at 50ms cells': 12.0, \
'length at 100ms cells': 12.0, 'length at 250ms cells': 12.0}
    """
    out: dict[str, float | None] = {"first solution time": time_s if solved else None}
    for ms in BUDGETS_MS:
        reached = solved and time_s <= ms / 1000 and ms / 1000 <= time_limit_s
        out[_log_name(ms)] = length_cells if reached else None
    return out
