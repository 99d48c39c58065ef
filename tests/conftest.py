"""Fixtures shared by the whole test suite."""

from __future__ import annotations

import hashlib
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import pytest

# sitecustomize registers the fault tests' planners in whatever process imports it; only the
# fault tests' own processes may (doctest collection would import it into this one).
collect_ignore = ["faultsite"]

# The xdist group of every test that reads `study_results`.
RESULTS_GROUP = "study_results"
ROOT = Path(__file__).resolve().parents[1]
# A folder of the main process that its xdist workers write to (they inherit the variable):
# each worker's test groups for the scheduler.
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
    config.stash[TREE_AT_START] = _tree_state()
    if config.getoption("numprocesses", None):
        import planners

        print("conftest: compiling (or loading) every planner's kernels before the workers start")
        seconds = planners.warm_up()
        print(f"conftest: kernels ready in {seconds:.1f} s")


def pytest_sessionfinish(session: pytest.Session) -> None:
    """In the main process, once every worker is done: the shared folder removed, and the
    session failed if it changed the checkout (`_tree_state`)."""
    if _is_worker(session.config) or SHARED_VARIABLE not in os.environ:
        return
    shutil.rmtree(os.environ.pop(SHARED_VARIABLE), ignore_errors=True)
    before, after = session.config.stash.get(TREE_AT_START, None), _tree_state()
    if before is None or after is None or before == after:
        return
    changed = sorted(set(before[0]) ^ set(after[0])) or ["(the contents of tracked files)"]
    reporter = session.config.pluginmanager.get_plugin("terminalreporter")
    message = (
        "the test session changed the checkout (git status differs from its start): "
        + ", ".join(changed)
        + "; a test must write into temporary folders or ignored build outputs only"
    )
    if reporter is not None:
        reporter.write_line(f"conftest: {message}", red=True, bold=True)
    session.exitstatus = pytest.ExitCode.TESTS_FAILED


# The checkout as git sees it when the session starts (main process only).
TREE_AT_START = pytest.StashKey["tuple[tuple[str, ...], str] | None"]()


def _tree_state() -> tuple[tuple[str, ...], str] | None:
    """``git status`` of the checkout (every untracked file listed) and a hash of its diff
    against HEAD, or ``None`` outside a git checkout.

    Taken in the main process at the start and end of the session, so that it sees what every
    xdist worker wrote; the diff's hash catches a file that was already modified and is
    written again.
    """
    try:
        status = subprocess.run(
            ["git", "status", "--porcelain=v1", "--untracked-files=all"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        diff = subprocess.run(
            ["git", "diff", "--binary", "HEAD"], cwd=ROOT, capture_output=True, check=True
        ).stdout
    except (OSError, subprocess.CalledProcessError):
        return None
    return tuple(status.splitlines()), hashlib.sha256(diff).hexdigest()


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


@dataclass(frozen=True)
class DocsBuild:
    """The documentation site built once per session by `make docs-html`.

    Attributes
    ----------
    html : pathlib.Path
        The built site.
    returncode : int
        The build's exit status (warnings are errors).
    log : str
        What the build printed.
    seconds : float
        How long it took.
    """

    html: Path
    returncode: int
    log: str
    seconds: float

    def require(self) -> Path:
        """The built site; fails the calling test if the build did not succeed."""
        if self.returncode != 0:
            pytest.fail(f"the docs build failed ({self.returncode}):\n{self.log[-6000:]}")
        return self.html


# The executed notebooks the docs build renders (docs/_ext/notebooks.py).
EXECUTED_NOTEBOOKS = ROOT / "docs" / "tutorials" / "notebooks"


@pytest.fixture(scope="session")
def docs_site(study_results: Path, tmp_path_factory: pytest.TempPathFactory) -> DocsBuild:
    """The docs built with ``make docs-html`` (warnings as errors) into a temporary folder, the
    notebooks executed against `study_results`; built once per session (with the
    `study_results` tests, on one worker under xdist)."""
    html = tmp_path_factory.mktemp("docs") / "html"
    started = time.perf_counter()
    build = subprocess.run(
        # PY: the Python running the tests (the venv's, with the project and its docs extra).
        ["make", "-s", "docs-html", f"DOCS_OUT={html}", f"PY={sys.executable}"],
        cwd=ROOT,
        env={**os.environ, "STUDY_RESULTS": str(study_results)},
        capture_output=True,
        text=True,
    )
    seconds = time.perf_counter() - started
    print(f"docs_site: built in {seconds:.0f} s (exit status {build.returncode})")
    return DocsBuild(html, build.returncode, build.stdout + build.stderr, seconds)
