"""Where units run: local worker processes (the default), or a Dask cluster.

An engine takes units — plain descriptions, never OMPL objects — and yields each unit's
:class:`~study.units.UnitOutcome` or :class:`UnitFailure` as it finishes, in completion
order. What runs a unit is always :func:`execute`, so the results do not depend on the engine.

Both engines run every unit in a fresh process of its own, a :class:`UnitProcess` — the local
engine on this machine, the Dask engine inside a task on a worker's machine — and watch it the
same way. A fresh interpreter per unit sets the unit's seed before any OMPL generator exists
(a forked child would inherit its parent's OMPL random state). The watcher polls the process
every :data:`POLL_S` seconds and stops it with ``SIGKILL``

* at its deadline (:func:`unit_deadline_s`, or the engine's ``deadline``): a planner that
  never returns, deaf to OMPL's termination condition, holds only its own process;
* when its resident memory has grown by more than the unit's ``memory_limit_mb`` since it
  started the unit: OMPL's own ``maxMem`` is only a termination condition, which a planner that
  does not poll it never sees (``tests/study/run/test_dask_faults.py`` shows both).

Either way, and when the process dies (a crash, the kernel's out-of-memory killer), only that
unit fails: the watcher reports it as a :class:`UnitFailure` naming the reason, the runner
retries it once, and the worker — local or Dask — goes on with the next unit in a new process.
A unit process also dies with the process watching it (Linux's parent-death signal), so that
a killed driver or Dask worker leaves no unit behind.

A unit process imports nothing from its working directory — the folder ``study run`` or
``dask worker`` was started in — where a stray ``uuid.py`` would run in every unit and a copy
of ``study/`` would replace the code the manifest names: it starts with ``-P`` (no working
directory first on ``sys.path``) and takes its parent's import path (:func:`_import_path`)
before it imports the project. The environment is its parent's, ``PYTHONPATH`` and
``NUMBA_CACHE_DIR`` included.
"""

from __future__ import annotations

import ctypes
import logging
import mmap
import os
import pickle
import signal
import subprocess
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

# Seconds between two looks at a running unit's deadline and memory. A process that allocates
# at r MB/s can overshoot its memory limit by about r * POLL_S before it is stopped.
POLL_S = 0.1
# How a unit process starts: a fresh interpreter that takes the import path given after its
# job file, then runs `_unit_main` on the job file.
_UNIT_COMMAND = (
    "import sys; sys.path[:] = sys.argv[2:]; from study.run.engines import _unit_main; _unit_main()"
)


@dataclass(frozen=True)
class UnitFailure:
    """A unit that produced no outcome: its key and what went wrong, in one line."""

    key: str
    error: str


def execute(unit: Unit) -> UnitOutcome:
    """Run one unit in this process (every unit process calls this)."""
    return run_unit(unit)


def unit_deadline_s(unit: Unit) -> float:
    """How long a unit may take before its process is stopped: three times its time budget
    (every run at the time limit, plus a second of overhead), plus two minutes to start.

    >>> from study.units import PlannerConfig
    >>> configs = (PlannerConfig("a", "astar"), PlannerConfig("b", "jps"))
    >>> unit_deadline_s(Unit("e", "paper-10x10", "q", (0, 9), (9, 0), configs, seed=1, runs=5,
    ...                      time_limit_s=1.0))  # 120 + 3 * (2 * 5 * (1 + 1))
    180.0
    """
    budget = len(unit.planners) * unit.runs * (unit.time_limit_s + 1.0)
    return 120.0 + 3.0 * budget


def resident_mb(pid: int) -> float | None:
    """The resident memory of process ``pid`` in MB — what OMPL's ``memory`` column and
    ``maxMem`` measure — or ``None`` where it cannot be read (the process has ended, or the
    system has no ``/proc``)."""
    try:
        with open(f"/proc/{pid}/statm") as f:
            pages = int(f.read().split()[1])
    except (OSError, ValueError, IndexError):
        return None
    return pages * mmap.PAGESIZE / 2**20


def _import_path() -> list[str]:
    """This process's ``sys.path`` for a unit process to import from, without the entries that
    stand for the working directory: ``''`` (``python -c`` puts it first) and, in a process
    started with ``python -m`` (and no ``-P``), the working directory's path that it put first.

    Any other entry — ``PYTHONPATH``, user site-packages, a path added at run time — is kept,
    so that the unit process imports the code this process runs.
    """
    path = [entry for entry in sys.path if entry]
    started_as_module = getattr(sys.modules.get("__main__"), "__spec__", None) is not None
    if started_as_module and not sys.flags.safe_path and os.getcwd() in path:
        path.remove(os.getcwd())
    return path


def _die_with_parent(parent_pid: int) -> None:
    """Have the kernel kill this process when its parent dies (Linux; elsewhere a no-op)."""
    if not sys.platform.startswith("linux"):
        return
    pr_set_pdeathsig = 1
    ctypes.CDLL(None, use_errno=True).prctl(pr_set_pdeathsig, signal.SIGKILL)
    if os.getppid() != parent_pid:  # the parent died before the request took effect
        os._exit(1)


def _unit_main() -> None:
    """A unit process's whole life: run the unit of the job file ``sys.argv[1]`` and leave the
    outcome (or the error) in its result file, having recorded its resident memory first."""
    with open(sys.argv[1], "rb") as f:
        job = pickle.load(f)
    _die_with_parent(job["parent_pid"])
    # Ctrl-C reaches the whole process group; the watcher stops its unit processes itself.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    unit = pickle.loads(job["unit"])
    result = Path(job["result"])
    _write_atomically(result.with_suffix(".rss"), repr(resident_mb(os.getpid())).encode())
    try:
        payload: UnitOutcome | UnitFailure = execute(unit)
    except Exception as exc:  # reported to the watcher as this unit's failure
        payload = UnitFailure(unit.key(), f"{type(exc).__name__}: {exc}")
    _write_atomically(result, pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL))
    # End without interpreter finalisation: OMPL 2.0.1's BIT* keeps its SpaceInformation in a
    # C++ reference cycle after a Benchmark, which nanobind reports as leaks at a normal exit
    # (the memory goes back to the system with the process either way).
    logging.shutdown()
    sys.stdout.flush()
    sys.stderr.flush()
    os._exit(0)


def _write_atomically(path: Path, data: bytes) -> None:
    partial = path.with_name(f"{path.name}.partial")
    partial.write_bytes(data)
    os.replace(partial, path)


def _exit_reason(code: int | None) -> str:
    if code is not None and code < 0:
        try:
            return f"the worker process was killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"the worker process was killed by signal {-code}"
    return f"the worker process exited with status {code} without a result"


class UnitProcess:
    """One unit running in a fresh interpreter, watched for its deadline and its memory.

    Parameters
    ----------
    unit : Unit
        What to run.
    scratch : Path
        A private folder for the job and result files.
    deadline_s : float
        Seconds from now after which the process is stopped.

    Attributes
    ----------
    sentinel : int
        A file descriptor that becomes readable when the process ends
        (for :func:`multiprocessing.connection.wait`).
    """

    def __init__(self, unit: Unit, scratch: Path, deadline_s: float) -> None:
        self.unit = unit
        self.deadline_s = deadline_s
        stem = scratch / f"{unit.key()}-{uuid4().hex}"
        self._job, self._result = stem.with_suffix(".job"), stem.with_suffix(".result")
        self._baseline_mb: float | None = None
        job = {
            "parent_pid": os.getpid(),
            "unit": pickle.dumps(unit, protocol=pickle.HIGHEST_PROTOCOL),
            "result": str(self._result),
        }
        self._job.write_bytes(pickle.dumps(job, protocol=pickle.HIGHEST_PROTOCOL))
        # The child holds the write end of a pipe until it ends: the read end is the sentinel.
        self.sentinel, alive = os.pipe()
        try:
            self.process = subprocess.Popen(
                [sys.executable, "-P", "-c", _UNIT_COMMAND, str(self._job), *_import_path()],
                stdin=subprocess.DEVNULL,
                pass_fds=(alive,),
            )
        except OSError:
            os.close(self.sentinel)
            raise
        finally:
            os.close(alive)
        self._deadline = time.monotonic() + deadline_s

    def check(self) -> UnitOutcome | UnitFailure | None:
        """The unit's outcome or failure once the process has ended or has been stopped for
        overrunning its deadline or its memory limit; ``None`` while it runs within both."""
        code = self.process.poll()
        if code is not None:
            return self._collect(code)
        if time.monotonic() > self._deadline:
            self.stop()
            return self._failed(f"no result within {self.deadline_s:.0f} s; unit process stopped")
        grown = self._growth_mb()
        if grown is not None and grown > self.unit.memory_limit_mb:
            self.stop()
            return self._failed(
                f"memory limit {self.unit.memory_limit_mb:g} MB exceeded (the unit's process "
                f"grew by {grown:.0f} MB); unit process stopped"
            )
        return None

    def stop(self) -> None:
        """Kill the process (if it still runs), reap it and release the sentinel."""
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait()
        if self.sentinel >= 0:
            os.close(self.sentinel)
            self.sentinel = -1

    def _growth_mb(self) -> float | None:
        """MB of resident memory gained since the process began its unit (``None`` before)."""
        if self._baseline_mb is None:
            try:
                self._baseline_mb = float(self._result.with_suffix(".rss").read_text())
            except (OSError, ValueError):
                return None
        now = resident_mb(self.process.pid)
        return None if now is None else now - self._baseline_mb

    def _collect(self, code: int) -> UnitOutcome | UnitFailure:
        self.stop()
        if self._result.exists():
            with open(self._result, "rb") as f:
                return pickle.load(f)
        return self._failed(_exit_reason(code))

    def _failed(self, reason: str) -> UnitFailure:
        logger.warning("unit %s: %s", self.unit.benchmark_name, reason)
        return UnitFailure(self.unit.key(), reason)


def run_in_process(
    unit: Unit, deadline_s: float, *, cancelled: Callable[[], bool] = lambda: False
) -> UnitOutcome | UnitFailure:
    """Run ``unit`` in a watched process of its own and wait for it (the Dask engine's task).

    The caller — a Dask worker's thread — never runs OMPL itself, so a hung or runaway unit
    cannot hang it or take it down: the unit's process is stopped and the failure returned.
    ``cancelled`` is asked at every poll; once it says so, the process is stopped too.
    """
    with tempfile.TemporaryDirectory(prefix="study-unit-") as scratch:
        job = UnitProcess(unit, Path(scratch), deadline_s)
        try:
            while (outcome := job.check()) is None:
                if cancelled():
                    return UnitFailure(unit.key(), "cancelled; unit process stopped")
                wait([job.sentinel], timeout=POLL_S)
            return outcome
        finally:
            job.stop()


def _dask_task(unit: Unit, deadline_s: float) -> UnitOutcome | UnitFailure:
    """What a Dask worker runs for a unit: :func:`run_in_process`, stopped when the task is
    cancelled — its driver cancelled it, died or lost the scheduler — so that the unit does
    not hold the worker until its end."""
    from distributed import get_worker

    worker = get_worker()
    key = worker.get_current_task()

    def cancelled() -> bool:
        task = worker.state.tasks.get(key)
        return task is None or task.state == "cancelled"

    return run_in_process(unit, deadline_s, cancelled=cancelled)


class LocalEngine:
    """Units in their own processes on this machine, ``workers`` at a time.

    Parameters
    ----------
    workers : int
        How many units run at once (default: the number of CPUs).
    deadline : callable
        Seconds a unit may take (default :func:`unit_deadline_s`); a unit process past it is
        stopped and its unit reported as a failure — a hung planner must not stall a study.
    """

    def __init__(
        self, workers: int | None = None, *, deadline: Callable[[Unit], float] = unit_deadline_s
    ) -> None:
        self.workers = max(1, int(workers or os.cpu_count() or 1))
        self._deadline = deadline

    def describe(self) -> str:
        """What the manifest records about the engine."""
        return f"local, {self.workers} worker process(es), one fresh process per unit"

    def close(self) -> None:
        """Nothing to release: every unit process ends with its unit."""

    def run(self, units: Iterable[Unit]) -> Iterator[tuple[Unit, UnitOutcome | UnitFailure]]:
        """Run ``units``; yield ``(unit, outcome or failure)`` as each one finishes.

        Closing the iterator early (or an interrupt in the driver) stops the unit processes.
        """
        pending = deque(units)
        running: list[UnitProcess] = []
        with tempfile.TemporaryDirectory(prefix="study-units-") as scratch:
            try:
                while pending or running:
                    while pending and len(running) < self.workers:
                        unit = pending.popleft()
                        running.append(UnitProcess(unit, Path(scratch), self._deadline(unit)))
                    wait([job.sentinel for job in running], timeout=POLL_S)
                    for job in list(running):
                        outcome = job.check()
                        if outcome is not None:
                            running.remove(job)
                            yield job.unit, outcome
            finally:
                for job in running:
                    job.stop()


class EngineError(RuntimeError):
    """An engine that cannot start, such as an unreachable Dask scheduler."""


class SchedulerLost(RuntimeError):
    """The Dask scheduler stopped answering during a run: the units in flight are lost, the
    committed ones are kept, and ``--resume`` (on this or a new cluster) continues the run.

    Parameters
    ----------
    address : str
        The scheduler the run was using.
    """

    def __init__(self, address: str) -> None:
        super().__init__(f"the Dask scheduler at {address} is unreachable (connection lost)")
        self.address = address


# Seconds between two looks at the scheduler connection while units run on the cluster.
SCHEDULER_POLL_S = 0.25
# Dask's configuration of the driver's TLS certificates (its client role).
_TLS_KEYS = (
    "distributed.comm.tls.ca-file",
    "distributed.comm.tls.client.cert",
    "distributed.comm.tls.client.key",
)


def _environment_variable(key: str) -> str:
    """The variable that sets Dask configuration ``key``.

    >>> _environment_variable("distributed.comm.tls.ca-file")
    'DASK_DISTRIBUTED__COMM__TLS__CA_FILE'
    """
    return "DASK_" + key.upper().replace(".", "__").replace("-", "_")


def _check_security(address: str) -> None:
    """Refuse, in one line, a scheduler address that the driver's Dask configuration cannot
    reach as it asks: a ``tls://`` address without the certificates, or with ones that do not
    load, or another scheme where the configuration requires encryption.

    ``distributed.Client`` reads the same configuration (``Security()``) when it is given no
    ``security``, as here; without these checks it fails with a traceback.
    """
    from distributed.comm.addressing import parse_address
    from distributed.security import Security

    security = Security()
    tls = parse_address(address)[0] == "tls"
    if security.require_encryption and not tls:
        raise EngineError(
            "the Dask configuration requires encryption (distributed.comm.require-encryption): "
            f"the scheduler's address must be tls://HOST:PORT, not {address}"
        )
    if not tls:
        return
    if not (security.tls_ca_file and security.tls_client_cert):
        raise EngineError(
            f"the Dask scheduler at {address} uses TLS, and no certificates are configured: set "
            f"{', '.join(_TLS_KEYS)} in the Dask configuration (or the environment variables "
            f"{', '.join(map(_environment_variable, _TLS_KEYS))})"
        )
    try:
        security.get_connection_args("client")
    except OSError as exc:  # a missing file, or an ssl.SSLError
        files = (security.tls_ca_file, security.tls_client_cert, security.tls_client_key)
        # The configuration may hold a certificate's PEM text instead of its file's name.
        shown = ["(PEM text)" if value and "\n" in value else value for value in files]
        named = ", ".join(f"{key} {value}" for key, value in zip(_TLS_KEYS, shown, strict=True))
        message = f"the TLS certificates for {address} do not load ({named}): {exc}"
        raise EngineError(message) from exc


class DaskEngine:
    """Units on a Dask distributed cluster (``dask scheduler`` + ``dask worker`` processes).

    The driver sends each unit (plain data) and receives its outcome; workers need only this
    project installed. Start workers with one thread each (``--nthreads 1``): OMPL's Benchmark
    holds the GIL, so threads in one worker would only slow each other's timed runs. Each task
    runs its unit in a fresh watched process (:func:`run_in_process`), as the local engine
    does: the same deadline, the same memory limit, the same seeding, and a Dask worker that a
    hung or runaway unit can neither hang nor take down. A cancelled task (the driver stopped,
    died or lost the scheduler) stops its unit's process.

    Parameters
    ----------
    address : str
        The scheduler, e.g. ``tcp://10.0.0.5:8786``, or ``tls://10.0.0.5:8786`` with the TLS
        certificates in Dask's configuration (``distributed.comm.tls.*``) — or a
        ``distributed.Client``-compatible cluster object (tests pass a ``LocalCluster``).
    connect_timeout_s : float
        How long to try to reach the scheduler.
    deadline : callable
        Seconds a unit may take (default :func:`unit_deadline_s`), computed here and sent with
        the unit.
    """

    def __init__(
        self,
        address: Any,
        *,
        connect_timeout_s: float = 20.0,
        deadline: Callable[[Unit], float] = unit_deadline_s,
    ) -> None:
        from distributed import Client

        if isinstance(address, str):
            _check_security(address)
        try:
            self._client = Client(address, timeout=f"{connect_timeout_s}s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise EngineError(f"cannot reach the Dask scheduler at {address}: {exc}") from exc
        self._address = getattr(address, "scheduler_address", address)
        self._deadline = deadline

    def describe(self) -> str:
        """What the manifest records about the engine."""
        workers = len(self._client.scheduler_info().get("workers", {}))
        return f"dask, scheduler {self._address}, {workers} worker(s), one fresh process per unit"

    def run(self, units: Iterable[Unit]) -> Iterator[tuple[Unit, UnitOutcome | UnitFailure]]:
        """Run ``units`` on the cluster; yield ``(unit, outcome or failure)`` as each finishes.

        Raises
        ------
        SchedulerLost
            As soon as the connection to the scheduler is lost (within
            :data:`SCHEDULER_POLL_S` of the client noticing it).
        """
        from distributed import as_completed

        self._check_connected()
        futures = {
            self._client.submit(
                _dask_task,
                unit,
                self._deadline(unit),
                pure=False,
                key=f"unit-{unit.key()}-{uuid4().hex}",
            ): unit
            for unit in units
        }
        finished = as_completed(futures)
        try:
            while not finished.is_empty():
                batch = finished.next_batch(block=False)
                if not batch:
                    self._check_connected()
                    time.sleep(SCHEDULER_POLL_S)
                for future in batch:
                    # The client cancels every future when it loses the scheduler.
                    self._check_connected()
                    unit = futures[future]
                    try:
                        yield unit, future.result()
                    except Exception as exc:  # a worker's exception, or KilledWorker
                        yield unit, UnitFailure(unit.key(), f"{type(exc).__name__}: {exc}")
        finally:
            if self._client.status == "running":
                self._client.cancel(list(futures))

    def _check_connected(self) -> None:
        if self._client.status != "running":
            raise SchedulerLost(str(self._address))

    def close(self) -> None:
        """Disconnect from the scheduler (at once if it is already lost)."""
        if self._client.status == "running":
            self._client.close()
            return
        # Closing stops the client's attempts to reconnect, which it logs as an error with a
        # traceback; the run has already reported the loss in one line.
        client_log = logging.getLogger("distributed.client")
        client_log.disabled = True
        try:
            self._client.close(timeout=1.0)
        finally:
            client_log.disabled = False
