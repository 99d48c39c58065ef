"""The Dask backend against a real cluster on loopback, and the faults it must survive.

Each cluster is what the README starts: ``dask scheduler`` and ``dask worker ADDR --nthreads 1
--nworkers 2``, here bound to 127.0.0.1. Every process a test starts is stopped by its id in a
``finally``; every wait is bounded. Results are checked unit by unit — the database and the
Parquet table — against an uninterrupted run of the local backend.

The hung and the hogging planners exist only in the tests (:mod:`tests.fault_planners`): every
process here is started with :func:`tests.fault_planners.environment`, which registers them,
and this process registers them while these tests run.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import re
import shlex
import signal
import sqlite3
import subprocess
import sys
import time
from collections.abc import Iterator, Mapping
from dataclasses import replace
from pathlib import Path

import pandas as pd
import pytest
from distributed.client import FutureCancelledError
from distributed.comm.core import CommClosedError

from planners.baselines import BASELINES
from planners.ompl.baselines import FACTORIES
from study.cli import main
from study.experiment import load_experiment
from study.results import ResultStore
from study.run.backends import DaskBackend, LocalBackend, SchedulerLost, UnitFailure, _dask_task
from study.run.runner import plan, run_study
from study.units import PlannerConfig, Unit
from tests import fault_planners
from tests.study.run import test_runner
from tests.study.run.test_runner import comparable

DASK = Path(sys.executable).with_name("dask")
# Bounds on every wait, in seconds.
START_S = 90
RUN_S = 240

# Four units (two maps, their own query and one random one), RRT-Connect among the planners.
EXPERIMENT = test_runner.EXPERIMENT.replace("count: 2", "count: 1")
# One unit per paper map: the 10 x 10 one hangs, the 20 x 20 one allocates without bound, the
# 50 x 50 one is normal (tests/fault_planners.py).
FAULTS = """\
name: faults
seed: 5
runs: 1
time_limit_s: 0.5
memory_limit_mb: 200
maps: [paper-10x10, paper-20x20, paper-50x50]
queries:
  map: true
planners:
  astar: {planner: astar}
  hang: {planner: test-hang}
  hog: {planner: test-hog}
"""
HUNG_DEADLINE_S = 3.0


def faults_deadline(unit: Unit) -> float:
    """A short deadline for the hung unit, a generous one for the others."""
    return HUNG_DEADLINE_S if unit.map == "paper-10x10" else 120.0


@pytest.fixture(scope="module", autouse=True)
def _fault_planners_registered():
    """The fault planners in this process for these tests only (the others list BASELINES)."""
    with pytest.MonkeyPatch.context() as patch:
        for name, baseline in fault_planners.FAULT_BASELINES.items():
            patch.setitem(BASELINES, name, baseline)
            patch.setitem(FACTORIES, name, fault_planners.FAULT_FACTORIES[name])
        yield


class Cluster:
    """A ``dask scheduler`` and a ``dask worker`` with two worker processes, on loopback.

    Parameters
    ----------
    folder : Path
        Where the logs and the workers' local directory go.
    env : mapping
        Variables added to every process's environment (such as Dask's configuration).
    cwd : Path
        The folder the processes are started in (default: this process's).
    """

    def __init__(
        self, folder: Path, *, env: Mapping[str, str] | None = None, cwd: Path | None = None
    ) -> None:
        self.folder = folder
        self.cwd = cwd
        self.processes: list[subprocess.Popen] = []
        extra = dict(env or {})
        # The scheduler never runs a planner; the workers' unit processes need the test ones.
        self.scheduler = self._start(
            "scheduler", {**os.environ, **extra}, "scheduler", *self._scheduler_args()
        )
        self.address = self._read_address()
        self.workers = self._start(
            "worker",
            {**fault_planners.environment(), **extra},
            "worker",
            self.address,
            "--nthreads",
            "1",
            "--nworkers",
            "2",
            "--host",
            "127.0.0.1",
            "--no-dashboard",
            "--local-directory",
            str(folder / "work"),
        )
        self.worker_pids()  # waits for both

    def _scheduler_args(self) -> tuple[str, ...]:
        self._scheduler_file = self.folder / "scheduler.json"
        return (
            "--host",
            "127.0.0.1",
            "--port",
            "0",
            "--no-dashboard",
            "--scheduler-file",
            str(self._scheduler_file),
        )

    def _start(self, log: str, env: Mapping[str, str], *args: str) -> subprocess.Popen:
        with open(self.folder / f"{log}.log", "ab") as out:
            process = subprocess.Popen(
                [str(DASK), *args],
                stdout=out,
                stderr=subprocess.STDOUT,
                env=env,
                cwd=self.cwd,
                start_new_session=True,  # its own process group: stopped with its children
            )
        self.processes.append(process)
        return process

    def _read_address(self) -> str:
        deadline = time.monotonic() + START_S
        while time.monotonic() < deadline:
            assert self.scheduler.poll() is None, "dask scheduler exited at start"
            with contextlib.suppress(FileNotFoundError, json.JSONDecodeError, KeyError):
                return json.loads(self._scheduler_file.read_text())["address"]
            time.sleep(0.1)
        raise AssertionError("dask scheduler did not start")

    def worker_pids(self, count: int = 2) -> dict[str, int]:
        """The worker processes' ids by worker address, once ``count`` of them are up."""
        from distributed import Client

        with Client(self.address, timeout="20s") as client:
            client.wait_for_workers(count, timeout=START_S)
            return client.run(os.getpid)

    def stop(self) -> None:
        """Stop every process started here (and the unit processes under them)."""
        for process in reversed(self.processes):
            with contextlib.suppress(ProcessLookupError):
                os.killpg(process.pid, signal.SIGKILL)
            process.wait(timeout=30)


@contextlib.contextmanager
def cluster(folder: Path, **options) -> Iterator[Cluster]:
    """A :class:`Cluster` in ``folder`` (made if need be), stopped on the way out."""
    folder.mkdir(parents=True, exist_ok=True)
    started = None
    try:
        started = Cluster(folder, **options)
        yield started
    finally:
        if started is not None:
            started.stop()


def live_processes() -> dict[int, tuple[int, bytes]]:
    """Every process that has not ended (zombies left out): its parent's id and command line."""
    found = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            with contextlib.suppress(OSError, AttributeError):
                status = (entry / "status").read_text()
                if re.search(r"^State:\s+Z", status, re.M):
                    continue
                ppid = int(re.search(r"^PPid:\s+(\d+)", status, re.M).group(1))
                found[int(entry.name)] = (ppid, (entry / "cmdline").read_bytes())
    return found


def fork_servers(
    parents: set[int], processes: dict[int, tuple[int, bytes]] | None = None
) -> list[int]:
    """Process ids of the fork servers started by ``parents`` (among ``processes``, default
    :func:`live_processes`)."""
    processes = live_processes() if processes is None else processes
    return [
        pid
        for pid, (ppid, cmdline) in processes.items()
        if ppid in parents and b"_serve()" in cmdline
    ]


def unit_processes(parents: set[int]) -> list[int]:
    """Process ids of unit processes still running for ``parents``: the fresh interpreters they
    started, and the processes their fork servers forked (Linux ``/proc``)."""
    processes = live_processes()
    servers = set(fork_servers(parents, processes))
    return [
        pid
        for pid, (ppid, cmdline) in processes.items()
        if ppid in servers or (ppid in parents and b"_unit_main" in cmdline)
    ]


@pytest.fixture(scope="module")
def shared_cluster(tmp_path_factory):
    with cluster(tmp_path_factory.mktemp("cluster")) as started:
        yield started


def write_experiment(folder: Path, text: str) -> Path:
    path = folder / "experiment.yaml"
    path.write_text(text)
    return path


@pytest.fixture(scope="module")
def experiment_file(tmp_path_factory) -> Path:
    return write_experiment(tmp_path_factory.mktemp("experiment"), EXPERIMENT)


@pytest.fixture(scope="module")
def reference(experiment_file, tmp_path_factory) -> ResultStore:
    """The experiment run without interruption by the local backend."""
    out = tmp_path_factory.mktemp("reference") / "out"
    assert main(["run", str(experiment_file), "--out", str(out), "--workers", "2"]) == 0
    return ResultStore(out)


def runs_per_unit(store: ResultStore) -> dict[str, int]:
    """How many runs the database holds for each unit."""
    with sqlite3.connect(store.database) as con:
        query = (
            "SELECT e.unit_key, COUNT(r.id) FROM experiments e "
            "JOIN runs r ON r.experimentid = e.id GROUP BY e.id"
        )
        return dict(con.execute(query).fetchall())


def assert_same_units(out: Path, reference: ResultStore, keys: set[str] | None = None) -> None:
    """``out`` holds exactly the reference's units (or ``keys`` of them), each once, with the
    same runs in the database and the same rows in Parquet."""
    keys = reference.committed_keys() if keys is None else keys
    with sqlite3.connect(ResultStore(out).database) as con:
        experiments = [row[0] for row in con.execute("SELECT unit_key FROM experiments")]
    counts, expected = runs_per_unit(ResultStore(out)), runs_per_unit(reference)
    assert sorted(experiments) == sorted(keys), "each unit once in the database"
    assert counts == {key: expected[key] for key in keys}
    ours = pd.read_parquet(out / "runs.parquet")
    theirs = reference.read_runs()
    assert sorted(set(ours["unit_key"])) == sorted(keys)
    for key in sorted(keys):
        pd.testing.assert_frame_equal(
            comparable(ours[ours["unit_key"] == key]),
            comparable(theirs[theirs["unit_key"] == key]),
            obj=f"unit {key}",
        )


@contextlib.contextmanager
def driver_after_two_commits(
    experiment_file: Path, out: Path, *options: str, **popen
) -> Iterator[subprocess.Popen]:
    """A ``study run`` process, once two units are committed; killed on the way out."""
    command = [sys.executable, "-m", "study.cli", "run", str(experiment_file), "--out", str(out)]
    driver = subprocess.Popen(
        [*command, *options],
        env=fault_planners.environment(),
        stdout=subprocess.DEVNULL,
        **{"stderr": subprocess.DEVNULL, **popen},
    )
    try:
        store = ResultStore(out)
        deadline = time.monotonic() + RUN_S
        while len(store.committed_keys()) < 2:
            assert driver.poll() is None, "the run ended before the fault"
            assert time.monotonic() < deadline, f"no two commits within {RUN_S} s"
            time.sleep(0.05)
        yield driver
    finally:
        driver.kill()
        driver.wait()


def test_a_killed_worker_process_costs_only_its_units(
    shared_cluster, experiment_file, reference, tmp_path
):
    out = tmp_path / "out"
    with driver_after_two_commits(
        experiment_file, out, "--scheduler", shared_cluster.address
    ) as driver:
        victim = next(iter(shared_cluster.worker_pids().values()))
        os.kill(victim, signal.SIGKILL)
        assert driver.wait(timeout=RUN_S) == 0
    assert_same_units(out, reference)
    assert victim not in shared_cluster.worker_pids().values()  # the nanny started a new one


def test_a_killed_driver_resumes_on_the_same_cluster(
    shared_cluster, experiment_file, reference, tmp_path
):
    out = tmp_path / "out"
    with driver_after_two_commits(
        experiment_file, out, "--scheduler", shared_cluster.address
    ) as driver:
        driver.send_signal(signal.SIGKILL)
        driver.wait(timeout=30)
    before = ResultStore(out).committed_keys()
    assert 2 <= len(before) < len(reference.committed_keys())
    options = ["--scheduler", shared_cluster.address, "--resume"]
    assert main(["run", str(experiment_file), "--out", str(out), *options]) == 0
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["counts"]["units_already_done"] == len(before)
    assert_same_units(out, reference)


def test_a_lost_scheduler_is_one_line_and_the_run_resumes_on_a_new_cluster(
    shared_cluster, experiment_file, reference, tmp_path
):
    out = tmp_path / "out"
    with cluster(tmp_path / "first") as first:
        options = ("--scheduler", first.address)
        with driver_after_two_commits(
            experiment_file, out, *options, stderr=subprocess.PIPE, text=True
        ) as driver:
            first.scheduler.send_signal(signal.SIGKILL)
            lost = time.monotonic()
            _, stderr = driver.communicate(timeout=60)
            reported_s = time.monotonic() - lost
    print(f"scheduler loss reported {reported_s:.2f} s after the SIGKILL")
    assert driver.returncode == 1
    assert reported_s < 10
    # Nothing but the one line (besides the notice of compiling kernels and the progress
    # lines): no unit reported as failed because its result could not be fetched from the
    # lost scheduler.
    lines = [
        line
        for line in stderr.splitlines()
        if not (line.startswith("study: compiling") or re.match(r"\d+/\d+ units, ", line))
    ]
    assert len(lines) == 1, stderr
    (line,) = lines
    assert line.startswith(f"study run: the Dask scheduler at {first.address} is unreachable")
    resume = line.split("with: ", 1)[1]
    assert resume.endswith("--resume") and f"--out {out}" in resume
    committed = ResultStore(out).committed_keys()
    assert 2 <= len(committed) < len(reference.committed_keys())
    args = shlex.split(resume)[1:]  # the printed command, pointed at another cluster
    args[args.index("--scheduler") + 1] = shared_cluster.address
    assert main(args) == 0
    assert_same_units(out, reference)
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["counts"]["units_already_done"] == len(committed)


@pytest.mark.parametrize(
    "loss",
    [
        CommClosedError("in <TCP ConnectionPool.gather>: ConnectionResetError"),
        FutureCancelledError("unit-x", reason="scheduler-connection-lost"),
    ],
    ids=["result-not-fetched", "future-cancelled"],
)
def test_a_result_lost_with_the_scheduler_is_the_loss_not_a_unit_failure(
    shared_cluster, experiment_file, tmp_path, monkeypatch, caplog, loss
):
    """The client's status still says "running" just after the scheduler is lost, while a
    finished unit's result can no longer be fetched (or its future is cancelled): the run
    stops as for the loss, with no unit recorded or retried as failed."""
    from distributed import Future

    def lost(self, timeout=None):
        raise loss

    monkeypatch.setattr(Future, "result", lost)
    backend = DaskBackend(shared_cluster.address)
    try:
        with caplog.at_level(logging.WARNING, logger="study.run.runner"):
            with pytest.raises(SchedulerLost, match=re.escape(shared_cluster.address)):
                run_study(load_experiment(experiment_file), tmp_path / "out", backend)
    finally:
        backend.close()
    assert not [record for record in caplog.records if "failed" in record.getMessage()]
    assert not ResultStore(tmp_path / "out").committed_keys()


@pytest.fixture(scope="module")
def faults_file(tmp_path_factory) -> Path:
    return write_experiment(tmp_path_factory.mktemp("faults"), FAULTS)


@pytest.fixture(scope="module")
def faults_local(faults_file, tmp_path_factory):
    """The fault experiment on the local backend, uninterrupted."""
    out = tmp_path_factory.mktemp("faults-local") / "out"
    backend = LocalBackend(2, deadline=faults_deadline)
    with pytest.MonkeyPatch.context() as patch:  # the unit processes need the test planners
        patch.setenv("PYTHONPATH", fault_planners.environment()["PYTHONPATH"])
        summary = run_study(load_experiment(faults_file), out, backend)
    return summary, ResultStore(out)


def assert_faults_recorded(summary, out: Path, experiment_file: Path) -> None:
    """The hung and hogging units failed with their reasons; the normal one is committed."""
    units = {unit.map: unit for unit in plan(load_experiment(experiment_file))}
    errors = {failure["benchmark"]: failure["error"] for failure in summary.failures}
    assert set(errors) == {"faults/paper-10x10/paper", "faults/paper-20x20/paper"}
    assert errors["faults/paper-10x10/paper"] == (
        f"no result within {HUNG_DEADLINE_S:.0f} s; unit process stopped"
    )
    assert re.fullmatch(
        r"memory limit 200 MB exceeded \(the unit's process grew by 2\d\d MB\); "
        r"unit process stopped",
        errors["faults/paper-20x20/paper"],
    )
    manifest = json.loads((out / "manifest.json").read_text())
    assert not manifest["complete"] and manifest["failures"] == summary.failures
    assert ResultStore(out).committed_keys() == {units["paper-50x50"].key()}


def test_hung_and_hogging_units_fail_alone_on_the_local_backend(faults_local, faults_file):
    summary, store = faults_local
    assert_faults_recorded(summary, store.root, faults_file)
    assert summary.units_committed == 1
    table = pd.read_parquet(store.root / "runs.parquet")
    assert list(table["planner_config"]) == ["astar", "hang", "hog"]
    manifest = json.loads((store.root / "manifest.json").read_text())
    assert manifest["engine"].endswith("one process per unit, forked from a fork server")
    # The hung and hogging processes were stopped; the server ended with the run.
    assert not unit_processes({os.getpid()}) and not fork_servers({os.getpid()})


def test_hung_and_hogging_units_fail_alone_on_dask(
    shared_cluster, faults_file, faults_local, tmp_path, caplog
):
    _, local = faults_local
    out = tmp_path / "out"
    workers = shared_cluster.worker_pids()
    backend = DaskBackend(shared_cluster.address, deadline=faults_deadline)
    try:
        with caplog.at_level(logging.WARNING, logger="study.run.runner"):
            summary = run_study(load_experiment(faults_file), out, backend)
    finally:
        backend.close()
    assert_faults_recorded(summary, out, faults_file)
    retried = [r.getMessage() for r in caplog.records if "retrying" in r.getMessage()]
    assert len(retried) == 2  # each failing unit once, then recorded
    assert_same_units(out, local)
    # The hung unit's process was stopped, the hog's did not take its worker down.
    assert shared_cluster.worker_pids() == workers
    assert not unit_processes(set(workers.values()))
    # A worker process forks all its units from one server, which it keeps.
    owners = [live_processes()[pid][0] for pid in fork_servers(set(workers.values()))]
    assert owners and len(owners) == len(set(owners))


def test_a_hung_unit_on_a_dask_worker_is_stopped_at_its_deadline_or_when_cancelled(
    shared_cluster,
):
    from distributed import Client

    hung = Unit(
        "faults", "paper-10x10", "paper", (0, 9), (9, 0), (PlannerConfig("hang", "test-hang"),), 1
    )
    workers = set(shared_cluster.worker_pids().values())
    normal = replace(hung, planners=(PlannerConfig("astar", "astar"),))
    with Client(shared_cluster.address, timeout="20s") as client:
        # Not timed: a worker's first unit (imports, first process start).
        warm = [client.submit(_dask_task, normal, 60.0, pure=False) for _ in range(2)]
        assert all(isinstance(outcome.rows, list) for outcome in client.gather(warm))
        started = time.monotonic()
        failure = client.submit(_dask_task, hung, HUNG_DEADLINE_S, pure=False).result(timeout=60)
        took = time.monotonic() - started
        print(f"hung unit: failure returned {took:.2f} s after submission (deadline 3 s)")
        assert failure == UnitFailure(hung.key(), "no result within 3 s; unit process stopped")
        assert HUNG_DEADLINE_S <= took < HUNG_DEADLINE_S + 3
        # A cancelled task (a driver that stopped or died) stops its unit long before that.
        future = client.submit(_dask_task, hung, 300.0, pure=False)
        deadline = time.monotonic() + 60
        while not unit_processes(workers):
            assert time.monotonic() < deadline, "the unit process did not start"
            time.sleep(0.05)
        future.cancel()
        cancelled = time.monotonic()
        while unit_processes(workers):
            assert time.monotonic() < cancelled + 5, "a cancelled unit still runs"
            time.sleep(0.05)
        print(f"cancelled unit: process gone {time.monotonic() - cancelled:.2f} s after cancel")


def test_ompl_max_mem_stops_only_a_planner_that_polls(tmp_path):
    """What OMPL's ``maxMem`` enforces: a termination condition, seen only by a planner that
    polls it, which then stops as for a time-out. The backends' own limit is tested above."""
    script = (
        "from study.run.unit_benchmark import run_unit\n"
        "from study.units import PlannerConfig, Unit\n"
        "unit = Unit('t', 'paper-50x50', 'paper', (2, 47), (45, 3),\n"
        "            (PlannerConfig('hog', 'test-hog-polling'),), seed=1, time_limit_s=20.0,\n"
        "            memory_limit_mb=200.0)\n"
        "(row,) = run_unit(unit).rows\n"
        "print(row['status'], row['ompl_time_s'], row['memory_mb'])\n"
    )
    proc = subprocess.run(
        [sys.executable, "-c", script],
        env=fault_planners.environment(),
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    status, took, memory = proc.stdout.split()[-3:]
    print(
        f"polling hog under maxMem 200 MB: status {status} after {float(took):.2f} s, "
        f"OMPL memory {float(memory):.0f} MB"
    )
    # Stopped long before its 20 s time limit, as a time-out, above the limit (the column is
    # the process's whole resident memory, the limit counts from the Benchmark's start).
    assert status == "timeout" and float(took) < 10 and float(memory) > 200
