"""The study runner: `study run`, local and Dask backends, commits that survive a kill, resume."""

from __future__ import annotations

import dataclasses
import io
import itertools
import json
import os
import re
import shutil
import signal
import sqlite3
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from study.cli import main
from study.columns import TIMING
from study.experiment import load_experiment
from study.results import ResultStore
from study.run.backends import BackendError, DaskBackend, LocalBackend, UnitFailure, execute
from study.run.progress_bar import Progress
from study.run.runner import Narrowing, plan, run_study
from study.units import PlannerConfig, Unit

EXPERIMENT = """\
name: small
seed: 5
runs: 2
time_limit_s: 0.1
maps: [paper-10x10, paper-20x20]
queries:
  map: true
  random: {count: 2, seed: 1, min_distance_cells: 4}
planners:
  astar: {planner: astar}
  hybrid: {planner: improved-hybrid-astar}
  rrtc: {planner: ompl-rrtconnect}
"""


@pytest.fixture()
def experiment_file(tmp_path):
    path = tmp_path / "small.yaml"
    path.write_text(EXPERIMENT)
    return path


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    """The small experiment run without interruption by the local backend."""
    folder = tmp_path_factory.mktemp("reference")
    path = folder / "small.yaml"
    path.write_text(EXPERIMENT)
    out = folder / "out"
    assert main(["run", str(path), "--out", str(out), "--workers", "2"]) == 0
    return load_experiment(path), ResultStore(out)


def comparable(frame: pd.DataFrame) -> pd.DataFrame:
    keep = [c for c in frame.columns if c not in TIMING]
    order = ["map", "query_id", "planner_config", "run"]
    return frame[keep].sort_values(order).reset_index(drop=True)


def test_a_local_run_writes_every_unit_once(reference, capsys):
    experiment, store = reference
    units = plan(experiment)
    assert len(units) == 2 * 3
    manifest = json.loads((store.root / "manifest.json").read_text())
    assert manifest["complete"] and manifest["experiment"]["sha256"] == experiment.text_sha256
    assert manifest["counts"]["units_committed"] == 6 and manifest["counts"]["runs_committed"] == 36
    assert manifest["provenance"]["ompl_version"] == "2.0.1"
    with sqlite3.connect(store.database) as con:
        keys = [row[0] for row in con.execute("SELECT unit_key FROM experiments")]
    assert sorted(keys) == sorted(u.key() for u in units)
    table = pd.read_parquet(store.table)
    assert len(table) == 36 and table["solved"].all()
    assert sorted(store.log_path(k).name for k in keys) == sorted(
        p.name for p in (store.root / "logs").iterdir()
    )


def test_dry_run_counts_match_the_real_run(reference, experiment_file, tmp_path, capsys):
    _, store = reference
    out = tmp_path / "never"
    assert main(["run", str(experiment_file), "--out", str(out), "--dry-run"]) == 0
    text = capsys.readouterr().out
    units, runs = map(int, re.search(r"(\d+) units, (\d+) runs", text).groups())
    counts = json.loads((store.root / "manifest.json").read_text())["counts"]
    assert (units, runs) == (counts["units_planned"], counts["runs_planned"])
    assert "estimated time on" in text and not out.exists()


def test_dask_cluster_gives_the_same_rows(reference, tmp_path):
    from distributed import LocalCluster

    experiment, store = reference
    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster:
        backend = DaskBackend(cluster)
        try:
            summary = run_study(experiment, tmp_path / "dask", backend)
        finally:
            backend.close()
    assert summary.units_committed == 6 and not summary.failures
    ours = comparable(ResultStore(tmp_path / "dask").read_runs())
    theirs = comparable(store.read_runs())
    # RRT-Connect too: its runs follow from the unit's seed in a reused worker process
    pd.testing.assert_frame_equal(ours, theirs)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (EXPERIMENT.replace("runs: 2", "rusn: 2"), "rusn"),
        (EXPERIMENT.replace("paper-20x20", "paper-20x21"), "paper-20x21"),
        (EXPERIMENT.replace("planner: astar", "planner: a-star"), "a-star"),
        (EXPERIMENT.replace("{planner: astar}", "{planner: astar, stop: optimal}"), "stop"),
        (EXPERIMENT.replace("runs: 2", "runs: many"), "runs"),
        (EXPERIMENT.replace("time_limit_s: 0.1", "time_limit_s: -1"), "time_limit_s"),
        (EXPERIMENT + "  bad: {planner: astar\n", "bad.yaml:14: invalid YAML"),
    ],
)
def test_invalid_experiments_are_one_line_errors_and_write_nothing(tmp_path, capsys, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    out = tmp_path / "out"
    assert main(["run", str(path), "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("study run: error: ")
    assert str(path) in err and message in err
    assert not out.exists()


def test_bad_options_are_one_line_errors(experiment_file, tmp_path, capsys):
    out = str(tmp_path / "out")
    assert main(["run", str(experiment_file), "--out", out, "--planners", "astar,nope"]) == 2
    assert "nope" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main(["run", str(experiment_file), "--runs", "0"])
    with pytest.raises(BackendError, match=r"cannot reach the Dask scheduler at tcp://127\.0"):
        DaskBackend("tcp://127.0.0.1:9", connect_timeout_s=1.0)


def test_narrowing_is_applied_and_recorded(experiment_file, tmp_path, capsys):
    out = tmp_path / "narrow"
    args = ["--planners", "astar", "--max-queries", "1", "--runs", "1", "--workers", "1"]
    assert main(["run", str(experiment_file), "--out", str(out), *args]) == 0
    table = pd.read_parquet(out / "runs.parquet")
    assert set(table["planner_config"]) == {"astar"} and len(table) == 2
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["narrowing"] == {"planners": ["astar"], "max_queries": 1, "runs": 1}


class FlakyEngine:
    """Runs units in this process; fails chosen units a given number of times first."""

    def __init__(self, failures: dict[str, int]):
        self.failures = failures
        self.attempts: dict[str, int] = {}

    def describe(self) -> str:
        return "flaky test backend"

    def run(self, units):
        for unit in units:
            self.attempts[unit.map] = self.attempts.get(unit.map, 0) + 1
            if self.attempts[unit.map] <= self.failures.get(unit.map, 0):
                yield unit, UnitFailure(unit.key(), "worker lost")
            else:
                yield unit, execute(unit)

    def close(self) -> None:
        pass


def test_a_failed_unit_is_retried_once_then_recorded(tmp_path):
    path = tmp_path / "two.yaml"
    path.write_text(
        EXPERIMENT.replace("random: {count: 2, seed: 1, min_distance_cells: 4}", "").replace(
            "  rrtc: {planner: ompl-rrtconnect}\n", ""
        )
    )
    experiment = load_experiment(path)
    backend = FlakyEngine({"paper-10x10": 1, "paper-20x20": 2})
    summary = run_study(experiment, tmp_path / "out", backend)
    assert backend.attempts == {"paper-10x10": 2, "paper-20x20": 2}
    assert summary.units_committed == 1 and summary.units_failed == 1
    (failure,) = summary.failures
    assert failure["benchmark"] == "small/paper-20x20/paper" and failure["error"] == "worker lost"
    manifest = json.loads((tmp_path / "out" / "manifest.json").read_text())
    assert not manifest["complete"] and manifest["failures"] == summary.failures
    assert set(pd.read_parquet(tmp_path / "out" / "runs.parquet")["map"]) == {"paper-10x10"}


def test_a_unit_past_its_deadline_is_stopped():
    unit = Unit(
        "t",
        "paper-20x20",
        "paper",
        (1, 18),
        (18, 1),
        (PlannerConfig("rrtstar", "ompl-rrtstar"),),
        seed=1,
        runs=5,
        time_limit_s=2.0,
    )
    t0 = time.monotonic()
    ((_, failure),) = list(LocalBackend(1, deadline=lambda u: 1.0).run([unit]))
    assert isinstance(failure, UnitFailure) and "no result within 1 s" in failure.error
    assert time.monotonic() - t0 < 8


def test_progress_lines_without_a_terminal():
    stream = io.StringIO()
    progress = Progress(2, 10, stream=stream, interval_s=0.0)
    progress.update(5)
    progress.update(0, failed=True)
    lines = stream.getvalue().splitlines()
    assert lines[0].startswith("1/2 units, 5/10 runs,") and "0 failed" in lines[0]
    assert lines[1].startswith("2/2 units, 5/10 runs,") and "1 failed" in lines[1]


def test_plan_narrowing_errors(experiment_file):
    experiment = load_experiment(experiment_file)
    assert len(plan(experiment, Narrowing(max_queries=1))) == 2
    with pytest.raises(ValueError, match="nope"):
        plan(experiment, Narrowing(planners=("nope",)))


def test_resume_refuses_results_of_other_code(reference, tmp_path, capsys):
    experiment, store = reference
    copy = tmp_path / "copy"
    shutil.copytree(store.root, copy)
    manifest = json.loads((copy / "manifest.json").read_text())
    manifest["code"]["diff_sha256"] = "f" * 64  # other uncommitted changes on the same commit
    (copy / "manifest.json").write_text(json.dumps(manifest))
    assert main(["run", str(experiment.path), "--out", str(copy), "--resume"]) == 2
    assert "different code" in capsys.readouterr().err


NUMBER_LIKE = re.compile(r"^[0-9]+(e[0-9]+)?$")


def renamed_for_a_numeric_key(experiment_file, folder) -> tuple[Path, str]:
    """The small experiment under a name that gives one of its units a key that looks like a
    number (as 58662635026559e4 did in a user's run of the paper experiment), and that key.
    The name is not part of any seed, so the runs are the uninterrupted reference's."""
    units = plan(load_experiment(experiment_file))
    for i in itertools.count():
        name = f"small-{i}"
        keys = [dataclasses.replace(u, experiment=name).key() for u in units]
        numeric = [k for k in keys if NUMBER_LIKE.match(k)]
        if numeric:
            break
    path = Path(folder) / f"{name}.yaml"
    path.write_text(EXPERIMENT.replace("name: small\n", f"name: {name}\n", 1))
    return path, numeric[0]


def test_kill_second_writer_and_resume_keep_every_unit_once(reference, experiment_file, tmp_path):
    experiment, numeric_key = renamed_for_a_numeric_key(experiment_file, tmp_path)
    out = tmp_path / "killed"
    run = ["run", str(experiment), "--out", str(out)]
    command = [sys.executable, "-m", "study.cli", *run]
    first = subprocess.Popen(
        [*command, "--workers", "1"],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,  # so that the kill takes the worker process with the driver
    )
    killed = ResultStore(out)
    try:
        deadline = time.monotonic() + 240
        while len(killed.committed_keys()) < 2 and time.monotonic() < deadline:
            assert first.poll() is None, "the run ended before it could be killed"
            time.sleep(0.01)  # units fork in a tenth of a second: stop it soon after
        # Stopped, the first writer is alive and holds the folder however long the second
        # takes to start: a second writer, with or without --resume, is refused and names it.
        os.killpg(first.pid, signal.SIGSTOP)
        for extra in ([], ["--resume"]):
            second = subprocess.run(
                [*command, *extra], capture_output=True, text=True, timeout=120, check=False
            )
            assert second.returncode == 2 and second.stderr.count("\n") == 1
            assert f"is being written by process {first.pid} on " in second.stderr
    finally:
        os.killpg(first.pid, signal.SIGKILL)
        first.wait()
    before = killed.committed_keys()
    assert 2 <= len(before) < 6
    assert main(run) == 2  # no --resume: refused
    # the killed driver's lock is free: --resume takes the folder over and finishes it
    assert main([*run, "--resume"]) == 0
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["counts"]["units_already_done"] == len(before)
    with sqlite3.connect(killed.database) as con:
        keys = con.execute("SELECT unit_key, typeof(unit_key) FROM experiments").fetchall()
        runs = con.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
    assert len(keys) == len({k for k, _ in keys}) == 6 and runs == 36
    assert {kind for _, kind in keys} == {"text"} and numeric_key in killed.committed_keys()
    _, store = reference
    ours = pd.read_parquet(out / "runs.parquet")
    assert set(ours["unit_key"]) == {k for k, _ in keys}
    pd.testing.assert_frame_equal(
        comparable(ours.drop(columns=["experiment", "unit_key"])),
        comparable(store.read_runs().drop(columns=["experiment", "unit_key"])),
    )
