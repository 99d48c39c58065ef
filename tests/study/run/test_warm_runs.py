"""Everything a run uses is loaded on the unit's own grid before the Benchmark's first run."""

from __future__ import annotations

import multiprocessing

import pandas as pd

import planners.query.search
import study.run.measure as unit_module
from planners.ompl import GridPlanner
from planners.smoothing.smoothers import SMOOTHERS as SMOOTHER_TABLE
from study.run.unit_benchmark import run_unit
from study.units import PlannerConfig
from tests.study.run.test_unit import paper_unit

SMOOTHERS = tuple(SMOOTHER_TABLE)
CONFIGS = (
    *(PlannerConfig(f"astar-{s}", "astar", {"smooth": True, "smoother": s}) for s in SMOOTHERS),
    PlannerConfig("astar-max", "astar", {"ompl_simplifier": "simplify-max"}),
    PlannerConfig("rrtc", "ompl-rrtconnect"),
)


def test_smoothers_simplifiers_and_metrics_run_on_the_map_before_the_first_run(monkeypatch):
    """numba compiles or loads a kernel again for each new type of argument (the map's
    read-only array among them): only a call on the unit's own grid keeps that out of the
    first run's smoothing time (58–66 ms against 0.19 ms later, seconds with a cold cache)."""
    calls: list[tuple[str, tuple[int, ...]]] = []
    smooth_path, simplify = planners.query.search.smooth_path, GridPlanner._simplify
    path_metrics, before = unit_module.path_metrics, unit_module.RunCollector.before

    def smoothing(smoother, occupancy, *args, **kwargs):
        calls.append((smoother, occupancy.shape))
        return smooth_path(smoother, occupancy, *args, **kwargs)

    def simplifying(self, path):
        calls.append(("simplifier", ()))
        return simplify(self, path)

    def measuring(grid, *args, **kwargs):
        calls.append(("metrics", grid.shape))
        return path_metrics(grid, *args, **kwargs)

    def starting_a_run(self, planner):
        calls.append(("run", ()))
        return before(self, planner)

    monkeypatch.setattr(planners.query.search, "smooth_path", smoothing)
    monkeypatch.setattr(GridPlanner, "_simplify", simplifying)
    monkeypatch.setattr(unit_module, "path_metrics", measuring)
    monkeypatch.setattr(unit_module.RunCollector, "before", starting_a_run)
    rows = pd.DataFrame(run_unit(paper_unit("paper-20x20", CONFIGS, runs=2)).rows)
    assert len(rows) == 2 * len(CONFIGS) and rows["error"].isna().all()
    untimed = calls[: calls.index(("run", ()))]
    for smoother in SMOOTHERS:
        assert (smoother, (20, 20)) in untimed, untimed
    assert ("simplifier", ()) in untimed
    assert ("metrics", (20, 20)) in untimed


def timed_columns(unit):
    """``unit``'s runs' timings, measured in this fresh interpreter (spawned: nothing that
    ran before in the test session has loaded a kernel for it)."""
    rows = pd.DataFrame(run_unit(unit).rows)
    return rows[["planner_config", "run", "ompl_time_s", "smoothing_time_s", "error"]]


def test_a_querys_first_run_is_no_slower_than_its_others():
    """The first run of each configuration paid for every kernel it loaded before the warm
    runs: shortcut-arcs' smoothing 58-66 ms in run 0 against 0.19 ms in run 1."""
    unit = paper_unit("paper-20x20", CONFIGS[:3], runs=4)
    with multiprocessing.get_context("spawn").Pool(1) as pool:
        rows = pool.apply(timed_columns, (unit,))
    assert rows["error"].isna().all()
    for column in ("smoothing_time_s", "ompl_time_s"):
        times = rows.pivot(index="planner_config", columns="run", values=column)
        first, others = times[0], times.drop(columns=0)
        # A margin for the load of a shared machine (a few ms), far under a kernel's loading.
        assert (first <= 5 * others.median(axis=1) + 0.005).all(), times
