"""Unit processes forked by a fork server keep every guarantee of a fresh interpreter.

The same units give the same rows forked as in fresh interpreters (the seeds: the server has
created no OMPL generator before it forks); a crashing unit fails alone and the server forks
the next one; a server that dies takes its unit with it and is replaced; a killed driver leaves
neither server nor unit process behind. The hung and hogging units, through the server, are in
``tests/study/run/test_dask_faults.py``, the working-directory decoys in
``tests/study/run/test_unit_isolation.py``.
"""

from __future__ import annotations

import logging
import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable

import pandas as pd
import pytest

from study.run.backends import (
    POLL_S,
    ForkServer,
    LocalBackend,
    UnitFailure,
    UnitProcess,
    _UnitStarter,
)
from study.run.provenance import provenance
from study.units import PlannerConfig, Unit, UnitOutcome
from tests import fault_planners
from tests.study.run.test_dask_faults import (
    RUN_S,
    fork_servers,
    live_processes,
    unit_processes,
    write_experiment,
)
from tests.study.run.test_runner import comparable

# Imported by every process started with the crash site on PYTHONPATH: the fault planners,
# and one that kills its own process with SIGSEGV (a crash in native code).
CRASH_SITE = """\
import os
import signal

from ompl import base as ob

from planners.baselines import BASELINES, BaselineSpec
from planners.ompl.baselines import FACTORIES
from tests.fault_planners import register


class CrashingPlanner(ob.Planner):
    def __init__(self, si):
        super().__init__(si, "test-crash")

    def solve(self, ptc):
        os.kill(os.getpid(), signal.SIGSEGV)


register()
BASELINES["test-crash"] = BaselineSpec("test-crash", "crashes (tests only)", "CrashingPlanner")
FACTORIES["test-crash"] = CrashingPlanner
"""
HUNG = Unit(
    "fork", "paper-10x10", "paper", (0, 9), (9, 0), (PlannerConfig("hang", "test-hang"),), seed=1
)
NORMAL = Unit(
    "fork", "paper-20x20", "paper", (1, 18), (18, 1), (PlannerConfig("astar", "astar"),), seed=2
)
HANG_ONLY = """\
name: hang
seed: 5
runs: 1
time_limit_s: 0.5
maps: [paper-10x10]
queries:
  map: true
planners:
  hang: {planner: test-hang}
"""


def results(rows: list[dict]) -> pd.DataFrame:
    """A unit's rows without timing and without the provenance columns (which describe a tree
    that other work may edit while the tests run)."""
    frame = comparable(pd.DataFrame(rows))
    return frame.drop(columns=[c for c in provenance() if c in frame.columns])


def test_forked_units_give_the_rows_and_seeds_of_fresh_interpreters():
    configs = (
        PlannerConfig("astar", "astar"),
        PlannerConfig("dijkstra", "dijkstra"),
        PlannerConfig("rrtc", "ompl-rrtconnect"),
    )
    units = [
        Unit("fork", "paper-20x20", "paper", (1, 18), (18, 1), configs, seed=3, runs=2,
             time_limit_s=0.1),
        Unit("fork", "paper-50x50", "paper", (2, 47), (45, 3), configs, seed=4, runs=2,
             time_limit_s=0.1),
    ]  # fmt: skip
    forked = dict(LocalBackend(1).run(units))
    fresh = dict(LocalBackend(1, fork_server=False).run(units))
    for unit in units:
        assert isinstance(forked[unit], UnitOutcome) and isinstance(fresh[unit], UnitOutcome)
        pd.testing.assert_frame_equal(
            results(forked[unit].rows), results(fresh[unit].rows), obj=unit.key()
        )
        # OMPL's first seed of the process: another one if the server had started (or
        # seeded) OMPL's generators before it forked.
        assert seed_line(forked[unit]) == seed_line(fresh[unit])


def seed_line(outcome: UnitOutcome) -> str:
    """The line of a unit's OMPL log that names the first seed its process used."""
    (line,) = [line for line in outcome.log_text.splitlines() if "is the random seed" in line]
    return line


def finish(job: UnitProcess) -> UnitOutcome | UnitFailure:
    """Wait for ``job``'s outcome (its deadline bounds the wait)."""
    while (outcome := job.check()) is None:
        time.sleep(POLL_S)
    return outcome


@pytest.fixture()
def crash_site(tmp_path, monkeypatch):
    """The crashing planner (and the fault planners) in every Python process started here."""
    site = tmp_path / "crash-site"
    site.mkdir()
    (site / "sitecustomize.py").write_text(CRASH_SITE)
    paths = fault_planners.environment()["PYTHONPATH"].split(os.pathsep)
    monkeypatch.setenv("PYTHONPATH", os.pathsep.join([str(site), *paths[1:]]))


def test_a_crashing_unit_fails_alone_and_the_server_forks_the_next(crash_site, tmp_path):
    crashing = Unit(
        "fork", "paper-10x10", "paper", (0, 9), (9, 0), (PlannerConfig("c", "test-crash"),), 1
    )
    server = ForkServer()
    try:
        failure = finish(UnitProcess(crashing, tmp_path, 120.0, server=server))
        assert failure == UnitFailure(crashing.key(), "the worker process was killed by SIGSEGV")
        outcome = finish(UnitProcess(NORMAL, tmp_path, 120.0, server=server))
        assert isinstance(outcome, UnitOutcome) and outcome.rows[0]["solved"]
        assert server.alive() and server.forked == 2
    finally:
        server.close()
    assert not server.alive()


def wait_for(condition: Callable[[], object], what: str) -> None:
    deadline = time.monotonic() + RUN_S
    while not condition():
        assert time.monotonic() < deadline, f"{what} within {RUN_S} s"
        time.sleep(0.05)


def test_a_dead_server_fails_its_unit_and_a_new_one_forks_the_next(crash_site, tmp_path, caplog):
    starter = _UnitStarter()  # what either backend starts its units with
    try:
        hung = starter.start(HUNG, tmp_path, 300.0)  # only the server's death ends it
        (server,) = fork_servers({os.getpid()})
        os.kill(server, signal.SIGKILL)
        failure = finish(hung)
        assert failure == UnitFailure(
            HUNG.key(), "its fork server died, and the unit process with it"
        )
        with caplog.at_level(logging.WARNING, logger="study.run.backends"):
            outcome = finish(starter.start(NORMAL, tmp_path, 120.0))
        assert isinstance(outcome, UnitOutcome)
        replaced = f"the fork server (pid {server}) was killed by SIGKILL; starting a new one"
        assert replaced in caplog.text
        (new,) = fork_servers({os.getpid()})
        assert new != server
    finally:
        starter.close()
    assert not unit_processes({os.getpid()}) and not fork_servers({os.getpid()})


def test_a_server_that_still_looks_alive_when_it_is_gone_is_replaced(tmp_path, caplog, monkeypatch):
    # A killed server can still look alive while its exit is under way: the request to fork
    # then fails, and the unit is forked by a new server, not run in a fresh interpreter.
    starter = _UnitStarter()
    try:
        assert isinstance(finish(starter.start(NORMAL, tmp_path, 120.0)), UnitOutcome)
        (server,) = fork_servers({os.getpid()})
        os.kill(server, signal.SIGKILL)
        alive = ForkServer.alive
        looks = iter([True])  # its first look: alive
        monkeypatch.setattr(ForkServer, "alive", lambda self: next(looks, None) or alive(self))
        with caplog.at_level(logging.WARNING, logger="study.run.backends"):
            outcome = finish(starter.start(NORMAL, tmp_path, 120.0))
        assert isinstance(outcome, UnitOutcome)
        replaced = f"the fork server (pid {server}) was killed by SIGKILL; starting a new one"
        assert replaced in caplog.text and "fresh interpreter" not in caplog.text
        (new,) = fork_servers({os.getpid()})
        assert new != server
    finally:
        starter.close()


def test_a_killed_driver_leaves_no_server_and_no_unit_process(tmp_path):
    experiment = write_experiment(tmp_path, HANG_ONLY)
    command = [sys.executable, "-m", "study.cli", "run", str(experiment), "--out"]
    driver = subprocess.Popen(
        [*command, str(tmp_path / "out"), "--workers", "1"],
        env=fault_planners.environment(),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        wait_for(lambda: unit_processes({driver.pid}), "the hung unit's process started")
        left = {*fork_servers({driver.pid}), *unit_processes({driver.pid})}
    finally:
        driver.kill()
        driver.wait()
    assert len(left) == 2  # the server and its unit
    wait_for(lambda: not left & set(live_processes()), "the server and its unit ended")
