"""Fixtures shared by the whole test suite."""

from __future__ import annotations

import json
import math
import os
import shutil
import tempfile
import time
from pathlib import Path

import pytest

# sitecustomize registers the fault tests' planners in whatever process imports it; only the
# fault tests' own processes may (doctest collection would import it into this one).
collect_ignore = ["faultsite"]

# The xdist group of every test that reads `study_results`.
RESULTS_GROUP = "study_results"
# The README's figures, which the notebook tests regenerate.
README_FIGURES = Path(__file__).resolve().parents[1] / "docs" / "figures"
# A folder of the main process that its xdist workers write to (they inherit the variable):
# the staged README figures, and each worker's test groups for the scheduler.
SHARED_VARIABLE = "STUDY_TESTS_SHARED"


def _is_worker(config: pytest.Config) -> bool:
    return hasattr(config, "workerinput")


def _shared() -> Path:
    return Path(os.environ[SHARED_VARIABLE])


def pytest_configure(config: pytest.Config) -> None:
    """In the main process: the shared folder; under xdist, every kernel compiled once.

    Done before the workers start, the kernels are compiled (or loaded) once, in this process,
    instead of by every worker at once (each compiling the same code, each holding gigabytes
    while it does); the workers then load them from numba's cache.
    """
    if _is_worker(config):
        return
    os.environ[SHARED_VARIABLE] = tempfile.mkdtemp(prefix="study-tests-")
    (_shared() / "readme-figures").mkdir()
    if config.getoption("numprocesses", None):
        import planners

        print("conftest: compiling (or loading) every planner's kernels before the workers start")
        seconds = planners.warm_up()
        print(f"conftest: kernels ready in {seconds:.1f} s")


@pytest.fixture
def readme_figures() -> Path:
    """The folder for regenerated README figures; copied to ``docs/figures/`` at the end.

    Not written there at once: a tracked file that changes while the suite runs changes the
    code's provenance, and a test resuming a run in the other worker would then be refused it
    as "a run of a different code".
    """
    return _shared() / "readme-figures"


def pytest_sessionfinish(session: pytest.Session) -> None:
    """In the main process, once every worker is done: the staged figures into place."""
    if _is_worker(session.config) or SHARED_VARIABLE not in os.environ:
        return
    shared = Path(os.environ.pop(SHARED_VARIABLE))
    for figure in sorted((shared / "readme-figures").glob("*.png")):
        README_FIGURES.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(figure, README_FIGURES / figure.name)
    shutil.rmtree(shared, ignore_errors=True)


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Group the tests for ``pytest -n 2 --dist loadgroup`` (``make test``).

    Each worker builds the session and module fixtures of the tests it runs. So every test that
    reads `study_results` is in one group (one worker builds the tree once), and every other
    test in the group of its file (one worker builds a module's fixtures once). The results
    group goes first: the other worker runs the rest of the suite while the tree is built.
    Without xdist the groups are unused and only the order changes.
    """
    first, rest = [], []
    for item in items:
        if "study_results" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.xdist_group(RESULTS_GROUP))
            first.append(item)
        else:
            item.add_marker(pytest.mark.xdist_group(item.nodeid.split("::")[0]))
            rest.append(item)
    items[:] = first + rest
    if _is_worker(config):
        groups = {item.nodeid: _group(item) for item in items}
        worker = config.workerinput["workerid"]
        (_shared() / f"groups-{worker}.json").write_text(json.dumps(groups))


def _group(item: pytest.Item) -> str:
    return item.get_closest_marker("xdist_group").args[0]


@pytest.hookimpl(optionalhook=True, tryfirst=True)
def pytest_xdist_make_scheduler(config: pytest.Config, log):
    """``--dist loadgroup`` that reads the groups from the workers' files.

    pytest-xdist 3.8 passes a test's group to its scheduler by appending it to the test's id,
    which pytest 9.2's ids no longer allow, so its own loadgroup sends every test alone.
    """
    if config.getvalue("dist") != "loadgroup":
        return None
    from xdist.scheduler import LoadScopeScheduling

    class GroupScheduling(LoadScopeScheduling):
        """One work unit per group, in the order of the collection."""

        groups: dict[str, str] | None = None

        def _split_scope(self, nodeid: str) -> str:
            if self.groups is None:
                # Every worker collected the same tests (the scheduler checks), so any one.
                written = sorted(_shared().glob("groups-*.json"))
                self.groups = json.loads(written[0].read_text())
            return self.groups[nodeid]

    return GroupScheduling(config, log)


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
    every test of the session. Under pytest-xdist (``make test``) the tests that use it run on
    one worker (see `pytest_collection_modifyitems`), so it is built once there too.
    """
    # Imported here, so that collecting the tests that do not use the fixture stays light.
    from study.cli import main
    from study.experiment import load_experiment
    from study.run.backends import LocalBackend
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
            LocalBackend(2),
            narrowing=Narrowing(planners=SMALL_PLANNERS, max_queries=1, runs=1),
        )
        assert not summary.failures, f"{name}: units failed: {summary.failures}"
        took[name] = time.perf_counter() - started
    print("study_results:", root, ", ".join(f"{k} {v:.0f} s" for k, v in took.items()))
    return root


@pytest.fixture
def no_large_security_matrix(monkeypatch):
    """Fail a test at once, before allocating, if a security matrix larger than one for the
    diagonal of a 10 x 10 map (paper-10x10's) is asked for: a safety distance not checked."""
    import planners.costs.security

    made = planners.costs.security.comparison_matrix
    largest = 2 * math.ceil(math.hypot(10, 10)) + 1

    def bounded(k):
        assert k <= largest, f"a {k} x {k} security matrix was asked for"
        return made(k)

    monkeypatch.setattr(planners.costs.security, "comparison_matrix", bounded)
