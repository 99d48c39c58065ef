"""Fixtures shared by the whole test suite."""

from __future__ import annotations

import time
from pathlib import Path

import pytest

# sitecustomize registers the fault tests' planners in whatever process imports it; only the
# fault tests' own processes may (doctest collection would import it into this one).
collect_ignore = ["faultsite"]

# The configurations of the small Moving AI and indoor runs: two exact grid planners, the
# paper's method and one OMPL planner, all of them configurations of both experiments.
SMALL_PLANNERS = ("astar", "jps", "improved-hybrid-astar", "ompl-rrtconnect")
SMALL_EXPERIMENTS = ("movingai", "indoor")


@pytest.fixture(scope="session")
def study_results(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A small results tree made by the real study, built once per test session.

    The returned folder holds one ``study run`` results folder per experiment (each with
    ``logs/``, ``units/``, ``paths/``, ``results.db``, ``runs.parquet``, ``paths.parquet`` and
    ``manifest.json``), so it can stand in for the repository's ``results/`` (the notebooks read
    it through ``STUDY_RESULTS``):

    ``paper/``
        ``study reproduce --quick``: the paper experiment on its three maps with every one of
        its configurations (grid planners, ablations, OMPL planners), narrowed to 3 queries per
        map (the paper's query and two random ones) and 1 run each, *and* its report:
        ``table2.csv``, ``table2.md``, ``report.md``, ``report.html`` and ``figures/``
        (``fig1`` … ``fig9``, ``ablation``, ECDF and box plots; PNG and PDF). About a minute.
    ``movingai/``
        The ``movingai`` experiment on all 16 of its maps, narrowed to `SMALL_PLANNERS`, the
        first of each map's sampled ``.scen`` queries and 1 run: 16 units, 64 runs.
    ``indoor/``
        The ``indoor`` experiment on its 7 building maps (4 ROS, 3 Open-RMF hotel levels),
        narrowed the same way: 7 units, 28 runs.

    ``movingai/`` and ``indoor/`` have no report (``study.report.write_report`` makes one).
    The two take about 30 s together on two cores. Treat the tree as read-only: it is shared by
    every test of the session (under pytest-xdist, each worker builds its own).
    """
    # Imported here, so that collecting the tests that do not use the fixture stays light.
    from study.cli import main
    from study.experiment import load_experiment
    from study.run.engines import LocalEngine
    from study.run.runner import Narrowing, run_study

    root = tmp_path_factory.mktemp("study-results")
    took = {}
    started = time.perf_counter()
    status = main(["reproduce", "--quick", "--out", str(root / "paper")])
    assert status == 0, f"study reproduce --quick exited with {status}"
    took["paper"] = time.perf_counter() - started
    for name in SMALL_EXPERIMENTS:
        started = time.perf_counter()
        summary = run_study(
            load_experiment(name),
            root / name,
            LocalEngine(2),
            narrowing=Narrowing(planners=SMALL_PLANNERS, max_queries=1, runs=1),
        )
        assert not summary.failures, f"{name}: units failed: {summary.failures}"
        took[name] = time.perf_counter() - started
    print("study_results:", root, ", ".join(f"{k} {v:.0f} s" for k, v in took.items()))
    return root
