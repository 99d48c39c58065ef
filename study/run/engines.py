"""Where units run: local worker processes (the default), or a Dask cluster.

An engine takes units — plain descriptions, never OMPL objects — and yields each unit's
:class:`~study.run.unit.UnitOutcome` or :class:`UnitFailure` as it finishes, in completion
order. What runs on a worker is always :func:`execute`, so the results do not depend on the
engine.

The local engine gives every unit a fresh *spawned* process (a forked child would inherit the
parent's OMPL random state), which sets the unit's seed before any
OMPL generator exists. A process per unit also means that a worker that dies — a crash, an
out-of-memory kill — costs only its own unit, which is reported as a failure.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import pickle
import signal
import sys
import tempfile
import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from dataclasses import dataclass
from multiprocessing.connection import wait
from pathlib import Path
from typing import Any
from uuid import uuid4

from study.run.unit import run_unit
from study.units import Unit, UnitOutcome

logger = logging.getLogger(__name__)


@dataclass(frozen=True)
class UnitFailure:
    """A unit that produced no outcome: its key and what went wrong, in one line."""

    key: str
    error: str


def execute(unit: Unit) -> UnitOutcome:
    """Run one unit on this worker (every engine calls this)."""
    return run_unit(unit)


def _child(unit: Unit, result_path: str) -> None:
    """A worker process's whole life: run the unit, leave the outcome (or the error) in a file."""
    # Ctrl-C reaches the whole process group; the driver stops the workers itself.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        payload: UnitOutcome | UnitFailure = execute(unit)
    except Exception as exc:  # reported to the driver as this unit's failure
        payload = UnitFailure(unit.key(), f"{type(exc).__name__}: {exc}")
    partial = f"{result_path}.partial"
    with open(partial, "wb") as f:
        pickle.dump(payload, f, protocol=pickle.HIGHEST_PROTOCOL)
    os.replace(partial, result_path)
    # End without interpreter finalisation: OMPL 2.0.1's BIT* keeps its SpaceInformation in a
    # C++ reference cycle after a Benchmark, which nanobind reports as leaks at a normal exit
    # (the memory goes back to the system with the process either way).
    logging.shutdown()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)


def _exit_reason(code: int | None) -> str:
    if code is not None and code < 0:
        try:
            return f"the worker process was killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"the worker process was killed by signal {-code}"
    return f"the worker process exited with status {code} without a result"


def unit_deadline_s(unit: Unit) -> float:
    """How long a unit may take before its worker is stopped: three times its time budget
    (every run at the time limit, plus a second of overhead), plus two minutes to start.

    >>> from study.units import PlannerConfig
    >>> configs = (PlannerConfig("a", "astar"), PlannerConfig("b", "jps"))
    >>> unit_deadline_s(Unit("e", "paper-10x10", "q", (0, 9), (9, 0), configs, seed=1, runs=5,
    ...                      time_limit_s=1.0))  # 120 + 3 * (2 * 5 * (1 + 1))
    180.0
    """
    budget = len(unit.planners) * unit.runs * (unit.time_limit_s + 1.0)
    return 120.0 + 3.0 * budget


@dataclass
class _Running:
    process: multiprocessing.process.BaseProcess
    unit: Unit
    result: Path
    deadline: float


class LocalEngine:
    """Units in spawned worker processes on this machine, ``workers`` at a time.

    Parameters
    ----------
    workers : int
        How many units run at once (default: the number of CPUs).
    deadline : callable
        Seconds a unit may take (default :func:`unit_deadline_s`); a worker past it is
        stopped and its unit reported as a failure — a hung planner must not stall a study.
    """

    def __init__(
        self, workers: int | None = None, *, deadline: Callable[[Unit], float] = unit_deadline_s
    ) -> None:
        self.workers = max(1, int(workers or os.cpu_count() or 1))
        self._deadline = deadline
        self._context = multiprocessing.get_context("spawn")

    def describe(self) -> str:
        """What the manifest records about the engine."""
        return f"local, {self.workers} worker process(es), spawn, one unit per process"

    def close(self) -> None:
        """Nothing to release: every worker process ends with its unit."""

    def run(self, units: Iterable[Unit]) -> Iterator[tuple[Unit, UnitOutcome | UnitFailure]]:
        """Run ``units``; yield ``(unit, outcome or failure)`` as each one finishes.

        Closing the iterator early (or an interrupt in the driver) terminates the workers.
        """
        pending = deque(units)
        running: dict[int, _Running] = {}
        with tempfile.TemporaryDirectory(prefix="study-units-") as scratch:
            try:
                while pending or running:
                    while pending and len(running) < self.workers:
                        job = self._start(pending.popleft(), Path(scratch))
                        running[job.process.sentinel] = job
                    first_deadline = min(job.deadline for job in running.values())
                    ready = wait(list(running), timeout=max(0.0, first_deadline - time.monotonic()))
                    for sentinel in ready:
                        job = running.pop(sentinel)
                        job.process.join()
                        yield job.unit, self._collect(job.unit, job.process.exitcode, job.result)
                    for sentinel, job in list(running.items()):
                        if time.monotonic() > job.deadline:
                            del running[sentinel]
                            job.process.kill()
                            job.process.join()
                            limit = self._deadline(job.unit)
                            yield (
                                job.unit,
                                UnitFailure(
                                    job.unit.key(),
                                    f"no result within {limit:.0f} s; worker stopped",
                                ),
                            )
            finally:
                for job in running.values():
                    job.process.terminate()
                for job in running.values():
                    job.process.join()

    def _start(self, unit: Unit, scratch: Path) -> _Running:
        result = scratch / f"{unit.key()}.pickle"
        process = self._context.Process(
            target=_child, args=(unit, str(result)), name=f"unit-{unit.key()}"
        )
        process.start()
        return _Running(process, unit, result, time.monotonic() + self._deadline(unit))

    @staticmethod
    def _collect(unit: Unit, exitcode: int | None, result: Path) -> UnitOutcome | UnitFailure:
        if result.exists():
            with open(result, "rb") as f:
                outcome = pickle.load(f)
            result.unlink()
            return outcome
        failure = UnitFailure(unit.key(), _exit_reason(exitcode))
        logger.warning("unit %s: %s", unit.benchmark_name, failure.error)
        return failure


class EngineError(RuntimeError):
    """An engine that cannot start, such as an unreachable Dask scheduler."""


class DaskEngine:
    """Units on a Dask distributed cluster (``dask scheduler`` + ``dask worker`` processes).

    The driver sends each unit (plain data) and receives its outcome; workers need only this
    project installed. Start workers with one thread each (``--nthreads 1``): OMPL's Benchmark
    holds the GIL, so threads in one worker would only slow each other's timed runs. A worker
    runs many units, each setting its seed first; OMPL then reseeds every new generator, so
    stochastic runs follow from the recorded seed as in a fresh process.

    Parameters
    ----------
    address : str
        The scheduler, e.g. ``tcp://10.0.0.5:8786`` — or a ``distributed.Client``-compatible
        cluster object (tests pass a ``LocalCluster``).
    connect_timeout_s : float
        How long to try to reach the scheduler.
    """

    def __init__(self, address: Any, *, connect_timeout_s: float = 20.0) -> None:
        from distributed import Client

        try:
            self._client = Client(address, timeout=f"{connect_timeout_s}s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise EngineError(f"cannot reach the Dask scheduler at {address}: {exc}") from exc
        self._address = getattr(address, "scheduler_address", address)

    def describe(self) -> str:
        """What the manifest records about the engine."""
        workers = len(self._client.scheduler_info().get("workers", {}))
        return f"dask, scheduler {self._address}, {workers} worker(s)"

    def run(self, units: Iterable[Unit]) -> Iterator[tuple[Unit, UnitOutcome | UnitFailure]]:
        """Run ``units`` on the cluster; yield ``(unit, outcome or failure)`` as each finishes."""
        from distributed import as_completed

        futures = {
            self._client.submit(
                execute, unit, pure=False, key=f"unit-{unit.key()}-{uuid4().hex}"
            ): unit
            for unit in units
        }
        try:
            for future in as_completed(futures):
                unit = futures[future]
                try:
                    yield unit, future.result()
                except Exception as exc:  # a worker's exception, or KilledWorker
                    yield unit, UnitFailure(unit.key(), f"{type(exc).__name__}: {exc}")
        finally:
            self._client.cancel(list(futures))

    def close(self) -> None:
        """Disconnect from the scheduler."""
        self._client.close()
