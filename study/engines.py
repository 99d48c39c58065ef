"""Where units run: local worker processes (the default), or a Dask cluster.

An engine takes units — plain descriptions, never OMPL objects — and yields each unit's
:class:`~study.benchmark.UnitOutcome` or :class:`UnitFailure` as it finishes, in completion
order. What runs on a worker is always :func:`execute`, so the results do not depend on the
engine.

The local engine follows OMPL-NOTES §5: every unit gets a fresh *spawned* process (a forked
child would inherit the parent's OMPL random state), which sets the unit's seed before any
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
from collections import deque
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from multiprocessing.connection import wait
from pathlib import Path

from study.benchmark import UnitOutcome, run_unit
from study.units import Unit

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


class LocalEngine:
    """Units in spawned worker processes on this machine, ``workers`` at a time.

    Parameters
    ----------
    workers : int
        How many units run at once (default: the number of CPUs).
    """

    def __init__(self, workers: int | None = None) -> None:
        self.workers = max(1, int(workers or os.cpu_count() or 1))
        self._context = multiprocessing.get_context("spawn")

    def describe(self) -> str:
        """What the manifest records about the engine."""
        return f"local, {self.workers} worker process(es), spawn, one unit per process"

    def run(self, units: Iterable[Unit]) -> Iterator[tuple[Unit, UnitOutcome | UnitFailure]]:
        """Run ``units``; yield ``(unit, outcome or failure)`` as each one finishes.

        Closing the iterator early (or an interrupt in the driver) terminates the workers.
        """
        pending = deque(units)
        running: dict[int, tuple[multiprocessing.process.BaseProcess, Unit, Path]] = {}
        with tempfile.TemporaryDirectory(prefix="study-units-") as scratch:
            try:
                while pending or running:
                    while pending and len(running) < self.workers:
                        unit = pending.popleft()
                        result = Path(scratch) / f"{unit.key()}.pickle"
                        process = self._context.Process(
                            target=_child, args=(unit, str(result)), name=f"unit-{unit.key()}"
                        )
                        process.start()
                        running[process.sentinel] = (process, unit, result)
                    for sentinel in wait(list(running)):
                        process, unit, result = running.pop(sentinel)
                        process.join()
                        yield unit, self._collect(unit, process.exitcode, result)
            finally:
                for process, _, _ in running.values():
                    process.terminate()
                for process, _, _ in running.values():
                    process.join()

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
