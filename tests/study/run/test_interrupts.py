"""Signals and kills during a unit's commit: the unit is wholly in or wholly out, and
``study run --resume`` always finishes the run with the rows of an uninterrupted one."""

from __future__ import annotations

import os
import shutil
import signal
import sqlite3
import tempfile
import time
from pathlib import Path

import pandas as pd
import pytest
from ompl import tools as ot

import study.results
from study.cli import main
from study.columns import TIMING
from study.experiment import load_experiment
from study.results import ResultStore
from study.run.backends import execute
from study.run.runner import run_study

# Two units (the map's own query and a random one), one run of two grid planners each.
EXPERIMENT = """\
name: interrupts
seed: 3
runs: 1
time_limit_s: 0.5
maps: [paper-10x10]
queries:
  map: true
  random: {count: 1, seed: 1, min_distance_cells: 4}
planners:
  astar: {planner: astar}
  bidirectional: {planner: bidirectional-astar}
"""
UNITS = 2
VIEWS = {"bestPlannerConfigsPerExperiment", "bestPlannerConfigs"}
# The code's identity in each row: a process started later sees other people's edits of the
# working tree (`--resume` compares it; the rows need not).
CODE = {"commit", "dirty", "diff_sha256"}


class InProcessBackend:
    """Runs each unit in this process: the commit under test is the real one, without the
    seconds a fresh unit process takes to start."""

    def describe(self) -> str:
        return "in-process test backend"

    def run(self, units):
        for unit in units:
            yield unit, execute(unit)

    def close(self) -> None:
        pass


@pytest.fixture(scope="module")
def folder():
    """Where the runs go, and the commits' scratch databases: a memory file system where there
    is one, because OMPL's converter syncs its scratch database after every statement."""
    shm = Path("/dev/shm")
    root = Path(tempfile.mkdtemp(prefix="study-interrupts-", dir=shm if shm.is_dir() else None))
    with pytest.MonkeyPatch.context() as monkeypatch:
        monkeypatch.setattr(tempfile, "tempdir", str(root))
        yield root
    shutil.rmtree(root)


@pytest.fixture(scope="module")
def experiment_file(folder) -> Path:
    path = folder / "interrupts.yaml"
    path.write_text(EXPERIMENT)
    return path


@pytest.fixture(scope="module")
def reference(experiment_file, folder) -> ResultStore:
    """The experiment run without interruption."""
    out = folder / "reference"
    summary = run_study(load_experiment(experiment_file), out, InProcessBackend())
    assert summary.units_committed == UNITS and not summary.failures
    return ResultStore(out)


def in_process_backend(monkeypatch: pytest.MonkeyPatch) -> None:
    """`study run` on the in-process backend."""
    monkeypatch.setattr("study.commands.run.LocalBackend", lambda workers=None: InProcessBackend())


@pytest.fixture()
def in_process(monkeypatch):
    """`study run` on the in-process backend."""
    in_process_backend(monkeypatch)


def comparable(frame: pd.DataFrame) -> pd.DataFrame:
    keep = [c for c in frame.columns if c not in TIMING | CODE]
    return frame[keep].sort_values(["unit_key", "planner_config", "run"]).reset_index(drop=True)


def dot_files(out: Path) -> list[str]:
    return sorted(
        p.name
        for d in ("logs", "units", "paths")
        if (out / d).is_dir()
        for p in (out / d).iterdir()
        if p.name.startswith(".")
    )


def assert_wholly_in_or_out(out: Path) -> None:
    """Every unit the database holds has its three files, and there is nothing else."""
    store = ResultStore(out)
    store.verify()
    assert dot_files(out) == []
    assert not (out / "results.db-journal").exists()


def assert_same_as(out: Path, reference: ResultStore) -> None:
    store = ResultStore(out)
    assert store.committed_keys() == reference.committed_keys()
    assert_wholly_in_or_out(out)
    with sqlite3.connect(store.database) as con:
        units = con.execute("SELECT COUNT(*) FROM experiments").fetchone()[0]
        runs = con.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
        views = {row[0] for row in con.execute("SELECT name FROM sqlite_master WHERE type='view'")}
    assert units == UNITS and runs == len(reference.read_runs()) and VIEWS <= views
    pd.testing.assert_frame_equal(
        comparable(pd.read_parquet(out / "runs.parquet")), comparable(reference.read_runs())
    )
    assert len(store.read_paths()) == len(reference.read_paths())


# Named points of a commit, in order; `arm` makes the process signal itself at one of them.
POINTS = (
    "log staged",  # the staged log written, not yet the Parquet parts
    "parts staged",  # every staged file written, the log not yet converted
    "converted",  # the scratch database made, the transaction not begun
    "transaction open",  # BEGIN IMMEDIATE done
    "rows copied",  # just before COMMIT
    "committed",  # just after COMMIT
    "renamed one",  # the log renamed into place, not yet the Parquet parts
    "renamed",  # every file in place, Planner Arena's views not yet recreated
    "views",  # the views recreated, the commit about to return
)


class _Connection:
    """A sqlite3 connection that reports the statements it runs to ``fire``."""

    def __init__(self, con, fire):
        self._con, self._fire = con, fire

    def execute(self, sql, *args):
        if sql == "COMMIT":
            self._fire("rows copied")
        cursor = self._con.execute(sql, *args)
        self._fire({"BEGIN IMMEDIATE": "transaction open", "COMMIT": "committed"}.get(sql))
        return cursor

    def __getattr__(self, name):
        return getattr(self._con, name)


def arm(monkeypatch, point: str, signum: int, unit: int) -> None:
    """Send ``signum`` to this process at ``point`` of the commit of the ``unit``-th unit."""
    assert point in POINTS
    commits = [0]

    def fire(reached):
        if reached == point and commits[0] == unit:
            os.kill(os.getpid(), signum)

    def around(name_before, wrapped, name_after=None):
        def call(*args, **kwargs):
            fire(name_before)
            result = wrapped(*args, **kwargs)
            fire(name_after)
            return result

        return call

    commit, connect, replace = study.results.ResultStore.commit, sqlite3.connect, os.replace

    def counted_commit(self, outcome):
        commits[0] += 1
        return commit(self, outcome)

    def watched_replace(src, dst, *args, **kwargs):
        replace(src, dst, *args, **kwargs)
        if Path(dst).parent.name == "logs":
            fire("renamed one")

    monkeypatch.setattr(study.results.ResultStore, "commit", counted_commit)
    monkeypatch.setattr(study.results, "runs_frame", around("log staged", study.results.runs_frame))
    monkeypatch.setattr(
        study.results, "convert_log", around("parts staged", study.results.convert_log, "converted")
    )
    monkeypatch.setattr(ot, "computeViews", around("renamed", ot.computeViews, "views"))
    monkeypatch.setattr(os, "replace", watched_replace)

    def watched_connect(*args, **kwargs):
        con = connect(*args, **kwargs)
        # A page cache of one page: SQLite writes the database's pages before COMMIT, as it does
        # while a COMMIT runs, so that a kill leaves a journal that must be rolled back.
        con.execute("PRAGMA cache_size = 1")
        return _Connection(con, fire)

    monkeypatch.setattr(study.results.sqlite3, "connect", watched_connect)


def run_interrupted(experiment_file: Path, out: Path, point: str, signum: int, unit: int) -> int:
    """`study run` in a forked child that signals itself at ``point``; its exit code."""
    pid = os.fork()
    if pid == 0:  # the child: never returns into pytest
        status = 1
        try:
            with pytest.MonkeyPatch.context() as monkeypatch:
                in_process_backend(monkeypatch)
                arm(monkeypatch, point, signum, unit)
                status = main(["run", str(experiment_file), "--out", str(out)])
        finally:
            os._exit(status)
    _, status = os.waitpid(pid, 0)
    return os.waitstatus_to_exitcode(status)


# Every point for Ctrl-C and SIGKILL, in the first unit (a new database) and a later one;
# SIGTERM, which the command line turns into Ctrl-C, at the edges of the held-back stretch.
CASES = [
    *(
        (point, signum, unit)
        for signum in (signal.SIGINT, signal.SIGKILL)
        for unit in (1, 2)
        for point in POINTS
    ),
    *((point, signal.SIGTERM, 2) for point in ("converted", "transaction open", "views")),
]


@pytest.mark.parametrize(
    ("point", "signum", "unit"),
    CASES,
    ids=[f"{signal.Signals(s).name}-unit{u}-{p.replace(' ', '-')}" for p, s, u in CASES],
)
def test_a_signal_at_any_point_of_a_commit_is_finished_or_undone_by_resume(
    experiment_file, reference, in_process, folder, point, signum, unit
):
    out = folder / f"{signal.Signals(signum).name}-{unit}-{point}"
    code = run_interrupted(experiment_file, out, point, signum, unit)
    store = ResultStore(out)
    if signum == signal.SIGKILL:
        assert code == -signal.SIGKILL
    else:
        # Ctrl-C and SIGTERM end the run with the folder consistent: the unit in flight is
        # wholly in (a signal from its transaction on waits for the commit's end) or wholly out.
        assert code == 130
        assert_wholly_in_or_out(out)
        held = POINTS.index(point) >= POINTS.index("transaction open")
        assert len(store.committed_keys()) == unit - (not held)
    assert main(["run", str(experiment_file), "--out", str(out), "--resume"]) == 0
    assert_same_as(out, reference)


def test_a_signal_found_by_polling_is_finished_or_undone_by_resume(
    experiment_file, reference, folder
):
    """As the interrupts were found: `study run` on one worker process (in a forked child, which
    shares this process's view of the code, so that a tree edited meanwhile does not make
    `--resume` refuse the folder), signalled as soon as a later unit's staged files appear;
    then `--resume`."""
    for signum in (signal.SIGINT, signal.SIGKILL):
        out = folder / f"polled-{signal.Signals(signum).name}"
        pid = os.fork()
        if pid == 0:  # the child: never returns into pytest
            status = 1
            try:
                os.setsid()  # a process group of its own, which a terminal's Ctrl-C reaches
                status = main(["run", str(experiment_file), "--out", str(out), "--workers", "1"])
            finally:
                os._exit(status)
        try:
            while os.waitpid(pid, os.WNOHANG) == (0, 0):
                database = out / "results.db"
                if database.exists() and database.stat().st_size and dot_files(out):
                    os.killpg(pid, signum)
                    break
                time.sleep(0.0005)
            else:
                pytest.fail("the run ended before a unit's commit could be signalled")
            _, status = os.waitpid(pid, 0)
        except BaseException:
            os.killpg(pid, signal.SIGKILL)
            os.waitpid(pid, 0)
            raise
        assert os.waitstatus_to_exitcode(status) in (130, -signal.SIGKILL)
        with pytest.MonkeyPatch.context() as monkeypatch:
            in_process_backend(monkeypatch)
            assert main(["run", str(experiment_file), "--out", str(out), "--resume"]) == 0
        assert_same_as(out, reference)
