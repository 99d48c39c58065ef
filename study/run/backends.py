"""Where units run: local worker processes (the default), or a Dask cluster.

A backend takes units — plain descriptions, never OMPL objects — and yields each unit's
:class:`~study.units.UnitOutcome` or :class:`UnitFailure` as it finishes, in completion
order. What runs a unit is always :func:`execute`, so the results do not depend on the backend.

Both backends run every unit in a process of its own, a :class:`UnitProcess` — the local
backend on this machine, the Dask backend inside a task on a worker's machine — and watch it the
same way. The process is forked by a :class:`ForkServer`: an interpreter that has imported
OMPL and the project and loaded the units' kernels once, so that a unit starts in a few
milliseconds instead of the seconds those take. The server never creates an OMPL generator
nor seeds one (a forked child inherits its parent's OMPL random state), so each child sets its
unit's seed before any generator exists, as a fresh interpreter does; the server does not
compute :func:`study.run.provenance.provenance` either, which each unit records of its own
time. The local backend keeps one server for each :meth:`LocalBackend.run`, a Dask worker
process one for all the units it runs. Without a server (``fork_server=False``, a platform
without ``os.pidfd_open``, or a server that cannot start) a unit runs in a fresh interpreter.
The watcher polls the process every :data:`POLL_S` seconds and stops it with ``SIGKILL``

* at its deadline (:func:`unit_deadline_s`, or the backend's ``deadline``): a planner that
  never returns, deaf to OMPL's termination condition, holds only its own process;
* when its resident memory has grown by more than the unit's ``memory_limit_mb`` since it
  started the unit (a forked process from its own start: the pages it shares with its server
  do not count): OMPL's own ``maxMem`` is only a termination condition, which a planner that
  does not poll it never sees (``tests/study/run/test_dask_faults.py`` shows both).

Either way, and when the process dies (a crash, the kernel's out-of-memory killer), only that
unit fails: the watcher reports it as a :class:`UnitFailure` naming the reason, the runner
retries it once, and the worker — local or Dask — goes on with the next unit in a new process.
A unit process also dies with its parent, the watching process or the fork server (Linux's
parent-death signal); a fork server ends when the connection to the process that started it
closes, which the kernel does when that process dies, however it dies. So a killed driver or
Dask worker leaves no unit behind. A fork server that dies is replaced by a new one at the
next unit (the log says so); a unit it was running fails as a crash does.

A unit process imports nothing from its working directory — the folder ``study run`` or
``dask worker`` was started in — where a stray ``uuid.py`` would run in every unit and a copy
of ``study/`` would replace the code the manifest names: it (or its fork server) starts with
``-P`` (no working directory first on ``sys.path``) and takes its parent's import path
(:func:`_import_path`) before it imports the project. The environment is its parent's,
``PYTHONPATH`` and ``NUMBA_CACHE_DIR`` included.

Why a server of our own over a socket, not ``multiprocessing``'s ``forkserver``: a Dask worker
is a daemonic ``multiprocessing`` process, which may not start ``multiprocessing`` children;
the forkserver's own process re-imports the driver's ``__main__`` and takes its whole
``sys.path``, working directory included; and its children are the forkserver's, so their
exit status and a kill that cannot reach a reused process id would need the same pidfd and
reaping protocol as here.
"""

from __future__ import annotations

import contextlib
import ctypes
import logging
import mmap
import os
import pickle
import signal
import socket
import subprocess
import sys
import tempfile
import threading
import time
import traceback
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import CancelledError
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Any, NoReturn
from uuid import uuid4

import planners
from planners.registry import PLANNERS
from study.run.unit_benchmark import run_unit
from study.units import Unit, UnitOutcome

logger = logging.getLogger(__name__)

# Seconds between two looks at a running unit's deadline and memory. A process that allocates
# at r MB/s can overshoot its memory limit by about r * POLL_S before it is stopped.
POLL_S = 0.1
# How a unit process starts: a fresh interpreter that takes the import path given after its
# job file, then runs `_unit_main` on the job file.
_UNIT_COMMAND = (
    "import sys; sys.path[:] = sys.argv[2:]; "
    "from study.run.backends import _unit_main; _unit_main()"
)
# How a fork server starts: the same, with its end of the connection's descriptor first.
_SERVER_COMMAND = (
    "import sys; sys.path[:] = sys.argv[2:]; from study.run.backends import _serve; _serve()"
)
# Seconds a closed fork server may take to end before it is killed.
SERVER_CLOSE_S = 10.0
# Where units can be forked: a pidfd names a process that is not this one's child.
FORK_SERVER_AVAILABLE = hasattr(os, "pidfd_open") and hasattr(signal, "pidfd_send_signal")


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
    """A fresh unit process's whole life: :func:`_run_job` of the job file ``sys.argv[1]``."""
    _run_job(sys.argv[1], None)


def _run_job(job_file: str, parent_pid: int | None) -> NoReturn:
    """Run the unit of ``job_file`` and leave the outcome (or the error) in its result file,
    having recorded its resident memory first; then end this process.

    ``parent_pid`` is the process whose death kills this one (default: the job's watcher).
    """
    with open(job_file, "rb") as f:
        job = pickle.load(f)
    _die_with_parent(job["parent_pid"] if parent_pid is None else parent_pid)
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
        return f"the worker process {_ended(code)}"
    return f"the worker process {_ended(code)} without a result"


def _ended(code: int | None) -> str:
    """How a process with exit status ``code`` ended (negative: killed by that signal)."""
    if code is not None and code < 0:
        try:
            return f"was killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"was killed by signal {-code}"
    return f"exited with status {code}"


def _serve() -> None:
    """A fork server's whole life (see :class:`ForkServer`): answer its connection,
    descriptor ``sys.argv[1]``, until it closes, then end (its children die with it)."""
    connection = Connection(int(sys.argv[1]))
    # Ctrl-C reaches the whole process group; the backend closes its server itself.
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    warm: set[str] = set()
    try:
        while True:
            request = connection.recv()
            if request[0] == "reap":  # ("reap", pid), once the process has ended or is killed
                _, status = os.waitpid(request[1], 0)
                connection.send(os.waitstatus_to_exitcode(status))
                continue
            # ("warm", grid planners) or ("fork", grid planners, job file)
            _warm_up([name for name in request[1] if name not in warm])
            warm.update(request[1])
            if request[0] == "warm":
                connection.send(None)
                continue
            server_pid = os.getpid()
            pid = os.fork()
            if pid == 0:
                try:
                    connection.close()
                    _run_job(request[2], server_pid)
                except BaseException:  # shown as a fresh interpreter would show it
                    traceback.print_exc()
                finally:
                    os._exit(1)
            connection.send(pid)
    except (EOFError, OSError):  # the connection closed: the backend, or its process, is gone
        pass
    os._exit(0)  # no finalisation, as a unit process (see _run_job)


def _grid_planners(units: Iterable[Unit]) -> list[str]:
    """The grid planners of ``units``: only names the grid registry knows (any other error is
    the unit's own to report)."""
    return sorted({c.planner for unit in units for c in unit.planners if c.planner in PLANNERS})


def _warm_up(grid_planners: list[str]) -> None:
    """Load kernels in a fork server, for its children to inherit them."""
    if not grid_planners:
        return
    try:
        planners.warm_up(grid_planners)
    except Exception:  # the unit's own warm-up meets the same error and reports it
        logger.debug("warm-up of %s failed in the fork server", grid_planners, exc_info=True)


class ForkServerLost(RuntimeError):
    """The fork server ended, or its connection broke, before it answered."""


class ForkServer:
    """A process that has imported OMPL and the project and forks one unit process per unit.

    It starts as a unit process does — ``python -P`` with this process's import path and
    environment — and loads the kernels of each unit's grid planners before forking the unit,
    once for all its children. It never creates or seeds an OMPL generator: each child sets
    its unit's seed first. Each child dies with the server (its parent-death signal); the
    server ends when its connection closes (:meth:`close`, or this process's death). It keeps
    each ended child unreaped until :meth:`reap`, so that the child's id names it until its
    watcher has its exit status.

    Attributes
    ----------
    process : subprocess.Popen
        The server.
    forked : int
        How many unit processes it has forked.
    """

    def __init__(self) -> None:
        ours, theirs = socket.socketpair()
        try:
            self.process = subprocess.Popen(
                [
                    sys.executable,
                    "-P",
                    "-c",
                    _SERVER_COMMAND,
                    str(theirs.fileno()),
                    *_import_path(),
                ],
                stdin=subprocess.DEVNULL,
                pass_fds=(theirs.fileno(),),
            )
        except OSError:
            ours.close()
            raise
        finally:
            theirs.close()
        self._connection = Connection(ours.detach())
        self._lock = threading.Lock()  # one request at a time (a Dask worker may have threads)
        self.forked = 0

    def fork(self, job_file: Path, unit: Unit) -> _ForkedProcess:
        """Fork a process that runs ``unit``'s job file (as :func:`_run_job`).

        Raises
        ------
        ForkServerLost
            The server is gone.
        """
        pid = self._request(("fork", _grid_planners([unit]), str(job_file)))
        self.forked += 1
        return _ForkedProcess(self, pid)

    def warm_up(self, grid_planners: list[str]) -> None:
        """Have the server load the kernels of ``grid_planners`` now, rather than before the
        first unit that needs them (which waits for it).

        Raises
        ------
        ForkServerLost
            The server is gone.
        """
        self._request(("warm", grid_planners))

    def reap(self, pid: int) -> int:
        """The exit status of the ended process ``pid`` (negative: killed by that signal)."""
        return self._request(("reap", pid))

    def alive(self) -> bool:
        """Whether the server still runs."""
        return self.process.poll() is None

    def close(self) -> None:
        """End the server (and any unit process it still has), and wait for it."""
        self._connection.close()
        try:
            self.process.wait(timeout=SERVER_CLOSE_S)
        except subprocess.TimeoutExpired:
            self.process.kill()
            self.process.wait()

    def _request(self, message: tuple) -> Any:
        with self._lock:
            try:
                self._connection.send(message)
                return self._connection.recv()
            except (EOFError, OSError) as exc:
                raise ForkServerLost(
                    f"the fork server (pid {self.process.pid}) is gone: {type(exc).__name__}: {exc}"
                ) from exc


class _ForkedProcess:
    """A unit process forked by a :class:`ForkServer`, with the part of ``subprocess.Popen``'s
    interface :class:`UnitProcess` uses. It is held through a pidfd, readable once the
    process has ended, which names the process until the server has reaped it."""

    def __init__(self, server: ForkServer, pid: int) -> None:
        self.pid = pid
        self.returncode: int | None = None
        self.server_lost = False
        self._server = server
        self.sentinel = os.pidfd_open(pid)

    def poll(self) -> int | None:
        if self.returncode is None and wait([self.sentinel], timeout=0):
            self._reap()
        return self.returncode

    def kill(self) -> None:
        if self.returncode is None:
            with contextlib.suppress(ProcessLookupError):
                signal.pidfd_send_signal(self.sentinel, signal.SIGKILL)

    def wait(self) -> int:
        if self.returncode is None:
            wait([self.sentinel])
            self._reap()
        return self.returncode

    def _reap(self) -> None:
        try:
            self.returncode = self._server.reap(self.pid)
        except ForkServerLost:
            # Its parent-death signal has killed it with the server.
            self.server_lost = True
            self.returncode = -signal.SIGKILL


class _UnitStarter:
    """Starts units in processes forked by a :class:`ForkServer` (started at the first unit,
    started again when it has died), or in fresh interpreters when ``fork_server`` is false,
    unavailable here, or the server cannot start.

    A server loads the kernels of ``warm`` as it starts: a request to the server waits for
    it, and a local backend's watching of its running units waits with it.
    """

    def __init__(self, fork_server: bool = True, warm: list[str] | None = None) -> None:
        self._use_server = fork_server and FORK_SERVER_AVAILABLE
        self._warm = warm or []
        self._server: ForkServer | None = None
        self._lock = threading.Lock()

    def start(self, unit: Unit, scratch: Path, deadline_s: float) -> UnitProcess:
        """A :class:`UnitProcess` running ``unit``: forked by the server, by a new one where
        the server died since its last answer (a killed server can still look alive while it
        ends), in a fresh interpreter where that one is lost too or there is no server."""
        for attempt in range(2):
            server = self._live_server()
            if server is None:
                break
            try:
                return UnitProcess(unit, scratch, deadline_s, server=server)
            except ForkServerLost as exc:
                if attempt:
                    logger.warning(
                        "unit %s starts in a fresh interpreter: %s", unit.benchmark_name, exc
                    )
                else:  # let it end, so that _live_server sees it gone and replaces it
                    server.close()
        return UnitProcess(unit, scratch, deadline_s)

    def close(self) -> None:
        """End the fork server, if one runs."""
        with self._lock:
            if self._server is not None:
                self._server.close()
                self._server = None

    def _live_server(self) -> ForkServer | None:
        with self._lock:
            if not self._use_server:
                return None
            if self._server is not None and not self._server.alive():
                logger.warning(
                    "the fork server (pid %d) %s; starting a new one",
                    self._server.process.pid,
                    _ended(self._server.process.returncode),
                )
                self._server.close()
                self._server = None
            if self._server is None:
                try:
                    self._server = ForkServer()
                    self._server.warm_up(self._warm)  # its first answer: it has started
                except (OSError, ForkServerLost) as exc:  # do not pay for another one
                    logger.warning("no fork server (%s): units start in fresh interpreters", exc)
                    self._use_server = False
                    if self._server is not None:
                        self._server.close()
                        self._server = None
            return self._server


class UnitProcess:
    """One unit running in a process of its own, watched for its deadline and its memory.

    Parameters
    ----------
    unit : Unit
        What to run.
    scratch : Path
        A private folder for the job and result files.
    deadline_s : float
        Seconds from now after which the process is stopped.
    server : ForkServer, optional
        The server that forks the process (default: a fresh interpreter).

    Attributes
    ----------
    sentinel : int
        A file descriptor that becomes readable when the process ends
        (for :func:`multiprocessing.connection.wait`).

    Raises
    ------
    ForkServerLost
        ``server`` is gone (no process was started).
    """

    def __init__(
        self, unit: Unit, scratch: Path, deadline_s: float, server: ForkServer | None = None
    ) -> None:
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
        if server is not None:
            self.process: subprocess.Popen | _ForkedProcess = server.fork(self._job, unit)
            self.sentinel = self.process.sentinel
            self._deadline = time.monotonic() + deadline_s
            return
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
        if getattr(self.process, "server_lost", False):
            return self._failed("its fork server died, and the unit process with it")
        return self._failed(_exit_reason(code))

    def _failed(self, reason: str) -> UnitFailure:
        logger.warning("unit %s: %s", self.unit.benchmark_name, reason)
        return UnitFailure(self.unit.key(), reason)


# This process's fork server for run_in_process (a Dask worker's, for all its units).
_PROCESS_STARTER = _UnitStarter()
# The same without a server: every unit in a fresh interpreter.
_FRESH_STARTER = _UnitStarter(fork_server=False)


def run_in_process(
    unit: Unit,
    deadline_s: float,
    *,
    cancelled: Callable[[], bool] = lambda: False,
    fork_server: bool = True,
) -> UnitOutcome | UnitFailure:
    """Run ``unit`` in a watched process of its own and wait for it (the Dask backend's task).

    The caller — a Dask worker's thread — never runs OMPL itself, so a hung or runaway unit
    cannot hang it or take it down: the unit's process is stopped and the failure returned.
    ``cancelled`` is asked at every poll; once it says so, the process is stopped too. With
    ``fork_server``, the process is forked by this process's :class:`ForkServer`, which serves
    every later call too; else it is a fresh interpreter.
    """
    starter = _PROCESS_STARTER if fork_server else _FRESH_STARTER
    with tempfile.TemporaryDirectory(prefix="study-unit-") as scratch:
        job = starter.start(unit, Path(scratch), deadline_s)
        try:
            while (outcome := job.check()) is None:
                if cancelled():
                    return UnitFailure(unit.key(), "cancelled; unit process stopped")
                wait([job.sentinel], timeout=POLL_S)
            return outcome
        finally:
            job.stop()


def _dask_task(
    unit: Unit, deadline_s: float, fork_server: bool = True
) -> UnitOutcome | UnitFailure:
    """What a Dask worker runs for a unit: :func:`run_in_process`, stopped when the task is
    cancelled — its driver cancelled it, died or lost the scheduler — so that the unit does
    not hold the worker until its end."""
    from distributed import get_worker

    worker = get_worker()
    key = worker.get_current_task()

    def cancelled() -> bool:
        task = worker.state.tasks.get(key)
        return task is None or task.state == "cancelled"

    return run_in_process(unit, deadline_s, cancelled=cancelled, fork_server=fork_server)


class LocalBackend:
    """Units in their own processes on this machine, ``workers`` at a time.

    Parameters
    ----------
    workers : int
        How many units run at once (default: the number of CPUs).
    deadline : callable
        Seconds a unit may take (default :func:`unit_deadline_s`); a unit process past it is
        stopped and its unit reported as a failure — a hung planner must not stall a study.
    fork_server : bool
        Fork the unit processes from a :class:`ForkServer`, one for each :meth:`run` (default);
        else start each in a fresh interpreter.
    """

    def __init__(
        self,
        workers: int | None = None,
        *,
        deadline: Callable[[Unit], float] = unit_deadline_s,
        fork_server: bool = True,
    ) -> None:
        self.workers = max(1, int(workers or os.cpu_count() or 1))
        self._deadline = deadline
        self._fork_server = fork_server

    def describe(self) -> str:
        """What the manifest records about the backend."""
        return f"local, {self.workers} worker process(es), {_processes(self._fork_server)}"

    def close(self) -> None:
        """Nothing to release: every unit process ends with its unit."""

    def run(self, units: Iterable[Unit]) -> Iterator[tuple[Unit, UnitOutcome | UnitFailure]]:
        """Run ``units``; yield ``(unit, outcome or failure)`` as each one finishes.

        Closing the iterator early (or an interrupt in the driver) stops the unit processes
        and the fork server.
        """
        pending = deque(units)
        running: list[UnitProcess] = []
        # Every kernel of the run, before any unit runs.
        starter = _UnitStarter(self._fork_server, warm=_grid_planners(pending))
        with tempfile.TemporaryDirectory(prefix="study-units-") as scratch:
            try:
                while pending or running:
                    while pending and len(running) < self.workers:
                        unit = pending.popleft()
                        running.append(starter.start(unit, Path(scratch), self._deadline(unit)))
                    wait([job.sentinel for job in running], timeout=POLL_S)
                    for job in list(running):
                        outcome = job.check()
                        if outcome is not None:
                            running.remove(job)
                            yield job.unit, outcome
            finally:
                for job in running:
                    job.stop()
                starter.close()


def _processes(fork_server: bool) -> str:
    """How a backend starts its unit processes, for its description."""
    if fork_server and FORK_SERVER_AVAILABLE:
        return "one process per unit, forked from a fork server"
    return "one fresh process per unit"


class BackendError(RuntimeError):
    """A backend that cannot start, such as an unreachable Dask scheduler."""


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
        raise BackendError(
            "the Dask configuration requires encryption (distributed.comm.require-encryption): "
            f"the scheduler's address must be tls://HOST:PORT, not {address}"
        )
    if not tls:
        return
    if not (security.tls_ca_file and security.tls_client_cert):
        raise BackendError(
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
        raise BackendError(message) from exc


class DaskBackend:
    """Units on a Dask distributed cluster (``dask scheduler`` + ``dask worker`` processes).

    The driver sends each unit (plain data) and receives its outcome; workers need only this
    project installed. Start workers with one thread each (``--nthreads 1``): OMPL's Benchmark
    holds the GIL, so threads in one worker would only slow each other's timed runs. Each task
    runs its unit in a watched process of its own (:func:`run_in_process`), forked by the
    worker process's :class:`ForkServer`, as the local backend does: the same deadline, the same
    memory limit, the same seeding, and a Dask worker that a hung or runaway unit can neither
    hang nor take down. A cancelled task (the driver stopped, died or lost the scheduler) stops
    its unit's process.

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
    fork_server : bool
        Fork the unit processes from a fork server in each worker process (default); else
        start each in a fresh interpreter.
    """

    def __init__(
        self,
        address: Any,
        *,
        connect_timeout_s: float = 20.0,
        deadline: Callable[[Unit], float] = unit_deadline_s,
        fork_server: bool = True,
    ) -> None:
        from distributed import Client

        if isinstance(address, str):
            _check_security(address)
        try:
            self._client = Client(address, timeout=f"{connect_timeout_s}s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise BackendError(f"cannot reach the Dask scheduler at {address}: {exc}") from exc
        self._address = getattr(address, "scheduler_address", address)
        self._deadline = deadline
        self._fork_server = fork_server

    def describe(self) -> str:
        """What the manifest records about the backend."""
        workers = len(self._client.scheduler_info().get("workers", {}))
        return (
            f"dask, scheduler {self._address}, {workers} worker(s), {_processes(self._fork_server)}"
        )

    def run(self, units: Iterable[Unit]) -> Iterator[tuple[Unit, UnitOutcome | UnitFailure]]:
        """Run ``units`` on the cluster; yield ``(unit, outcome or failure)`` as each finishes.

        Raises
        ------
        SchedulerLost
            As soon as the connection to the scheduler is lost: within
            :data:`SCHEDULER_POLL_S` of the client noticing it, or when a finished unit's
            result can no longer be fetched from the scheduler.
        """
        from distributed import as_completed
        from distributed.comm.core import CommClosedError

        self._check_connected()
        futures = {
            self._client.submit(
                _dask_task,
                unit,
                self._deadline(unit),
                self._fork_server,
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
                        outcome = future.result()
                    except (CommClosedError, CancelledError) as exc:
                        # The result could not be fetched, or the client cancelled the future
                        # on losing the scheduler: the loss, which the client's status may not
                        # show yet, not a failure of the unit.
                        raise SchedulerLost(str(self._address)) from exc
                    except Exception as exc:  # a worker's exception, or KilledWorker
                        outcome = UnitFailure(unit.key(), f"{type(exc).__name__}: {exc}")
                    yield unit, outcome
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
