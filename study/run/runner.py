"""Run an experiment: plan its units, run them on a backend, commit each one as it finishes.

The results folder (:class:`study.results.ResultStore`) holds every committed unit and a
``manifest.json`` describing the run: the experiment file and its hash, the narrowing options,
the backend, the code and machine (:func:`study.run.provenance.provenance`), start and end times,
counts and failures. A unit counts as done only when it is committed, so an interrupted run
loses at most the units in flight, and ``resume=True`` runs exactly the units not yet
committed. A unit that fails is retried once; if it fails again it is recorded in the manifest
and the run goes on.
"""

from __future__ import annotations

import contextlib
import json
import logging
import os
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, Protocol

import planners
from maps.grid import GridMap
from planners.lookup import planner_spec
from study.errors import UsageError
from study.experiment import Experiment
from study.results import MANIFEST, ResultStore, atomic_write_text, read_manifest
from study.run.backends import UnitFailure
from study.run.folder_lock import LOCK_NAME, writer_lock
from study.run.log_text import utf8_text
from study.run.progress_bar import Progress
from study.run.provenance import provenance
from study.units import Unit, load_unit_map

logger = logging.getLogger(__name__)

# Attempts per unit: the first run and one retry.
ATTEMPTS = 2
# Seconds a unit's process needs to start: forked from the fork server, which has imported the
# project and loaded the kernels (benchmarks.unit_start: 0.11-0.26 s a unit on 2 cores).
UNIT_START_S = 0.2


class Backend(Protocol):
    """What :func:`run_study` needs of a backend (:mod:`study.run.backends`)."""

    def describe(self) -> str: ...

    def run(self, units: Sequence[Unit]): ...

    def close(self) -> None: ...


@dataclass(frozen=True)
class Narrowing:
    """Command-line narrowing of an experiment, recorded in the manifest.

    Attributes
    ----------
    planners : tuple of str or None
        Only these planner configurations.
    max_queries : int or None
        The first N queries of each map.
    runs : int or None
        Runs per (query, planner) instead of the experiment's.
    """

    planners: tuple[str, ...] | None = None
    max_queries: int | None = None
    runs: int | None = None


@dataclass
class Summary:
    """What a run did."""

    out: Path
    units_planned: int
    units_already_done: int
    units_committed: int = 0
    runs: int = 0
    failures: list[dict[str, Any]] = field(default_factory=list)
    wall_s: float = 0.0

    @property
    def units_failed(self) -> int:
        """Units that failed on every attempt."""
        return len(self.failures)


def plan(experiment: Experiment, narrowing: Narrowing = Narrowing()) -> list[Unit]:
    """The experiment's units, narrowed, each once (in the experiment's order).

    >>> from study.experiment import load_experiment
    >>> units = plan(load_experiment("paper"), Narrowing(planners=("astar",), max_queries=2))
    >>> len(units), [u.query_id for u in units[:2]]
    (6, ['paper', 'random-0'])
    """
    units = experiment.units(
        planners=narrowing.planners, max_queries=narrowing.max_queries, runs=narrowing.runs
    )
    seen: set[str] = set()
    unique = []
    for unit in units:
        if unit.key() not in seen:
            seen.add(unit.key())
            unique.append(unit)
    return unique


def _run_estimate_s(planner: str, time_limit_s: float, grid: GridMap) -> float:
    spec = planner_spec(planner)
    if not spec.grid:
        # Anytime planners use the whole limit (plus OMPL's overhead); the others usually stop
        # at their first solution, here guessed at a tenth of the limit.
        return time_limit_s * (1.3 if spec.anytime else 0.1)
    # Grid planners: compiled search over at most every cell, about 0.2 µs a cell, plus
    # OMPL's per-run overhead and the path metrics.
    return min(time_limit_s, 0.005 + 2e-7 * grid.height * grid.width)


def estimate_s(units: Sequence[Unit], workers: int) -> float:
    """A rough wall time for ``units`` on ``workers`` parallel workers, in seconds."""
    grids: dict[tuple, GridMap] = {}
    total = 0.0
    for unit in units:
        ref = (unit.map_file, unit.map_options, unit.resolution_m)
        if ref not in grids:
            grids[ref] = load_unit_map(unit)
        total += UNIT_START_S + unit.runs * sum(
            _run_estimate_s(c.planner, unit.time_limit_s, grids[ref]) for c in unit.planners
        )
    return total / max(1, workers)


IDENTITY_KEYS = ("experiment", "narrowing", "code")


def identity(experiment: Experiment, narrowing: Narrowing) -> dict[str, Any]:
    """What must match between a run and its resumption: the experiment file, the narrowing
    and the code — its commit and uncommitted changes (units of two versions of the planners
    must not be mixed)."""
    facts = provenance()
    return {
        "experiment": {
            "name": experiment.name,
            "file": str(experiment.path),
            "sha256": experiment.text_sha256,
        },
        "narrowing": json.loads(json.dumps(asdict(narrowing))),
        "code": {"commit": facts["commit"], "diff_sha256": facts["diff_sha256"]},
    }


def stored_identity(folder: str | os.PathLike) -> dict[str, Any] | None:
    """The identity recorded in a results folder's manifest (``None`` without one).

    Raises
    ------
    ResultsError
        The manifest is not a JSON object (:func:`study.results.read_manifest`).
    """
    data = read_manifest(folder)
    if data is None:
        return None
    return {key: data.get(key) for key in IDENTITY_KEYS}


def _has_results(folder: Path) -> bool:
    return folder.is_dir() and any(p.name != LOCK_NAME for p in folder.iterdir())


def _check_out_dir(store: ResultStore, wanted: dict[str, Any], resume: bool) -> None:
    manifest = store.root / MANIFEST
    if not resume:
        if _has_results(store.root):
            raise UsageError(
                f"{store.root} is not empty: pass --resume to continue the run there, or "
                "choose another --out"
            )
        return
    if not manifest.exists():
        if _has_results(store.root):
            raise UsageError(f"{store.root} has no {MANIFEST}: it is not a study's results")
        return
    check_same_run(store.root, wanted)


def check_same_run(root: Path, wanted: dict[str, Any]) -> None:
    """Refuse to resume in ``root`` a run whose stored identity is not ``wanted``
    (:func:`identity`), naming the first part that differs.

    Raises
    ------
    UsageError
        The experiment file, the narrowing or the code differ.
    """
    before = stored_identity(root) or {}
    for key in IDENTITY_KEYS:
        if before.get(key) != wanted[key]:
            raise UsageError(
                f"{root} holds a run of a different {key} ({before.get(key)}; now "
                f"{wanted[key]}): resume it with the same file, options and code, or choose "
                "another --out"
            )


def run_study(
    experiment: Experiment,
    out: str | os.PathLike,
    backend: Backend,
    *,
    narrowing: Narrowing = Narrowing(),
    resume: bool = False,
    progress: Callable[[int, int], Progress] | None = None,
    units: Sequence[Unit] | None = None,
) -> Summary:
    """Run ``experiment`` on ``backend`` into the results folder ``out``.

    Parameters
    ----------
    experiment : Experiment
        From :func:`study.experiment.load_experiment`.
    out : path
        The results folder; must be empty or absent unless ``resume``.
    backend : Backend
        A :class:`study.run.backends.LocalBackend` or :class:`study.run.backends.DaskBackend`.
    narrowing : Narrowing
        Command-line narrowing, recorded in the manifest.
    resume : bool
        Continue a run in ``out``: only units not committed there run (the experiment file
        and the narrowing must be the same as before).
    progress : callable, optional
        Makes the progress display from the units and runs still to do, e.g.
        :class:`study.run.progress_bar.Progress`.
    units : sequence of Unit, optional
        The planned units, if the caller already has them (:func:`plan`).

    Returns
    -------
    Summary

    Raises
    ------
    UsageError
        A non-empty ``out`` without ``resume``, one holding a different run, or one that
        cannot be written (its path not UTF-8, under a file, read-only). A refusal leaves
        ``out`` as it was.
    FolderBusyError
        Another live process is writing ``out`` (:mod:`study.run.folder_lock`).
    ResultsError
        ``out``'s database and files disagree (:meth:`study.results.ResultStore.recover`), or
        one of them is damaged or cannot be written.
    """
    t0 = time.perf_counter()
    if utf8_text(os.fspath(out)) != os.fspath(out):
        # SQLite and Arrow take file names as UTF-8 text.
        raise UsageError(
            f"--out {utf8_text(os.fspath(out))}: the path is not UTF-8, which the results' "
            "files need: choose another --out"
        )
    store = ResultStore(out)
    wanted = identity(experiment, narrowing)
    units = list(units) if units is not None else plan(experiment, narrowing)
    with writer_lock(store.root):
        _check_out_dir(store, wanted, resume)
        changed = store.recover()
        if changed:
            logger.info("finished or removed %d file(s) of interrupted commits", len(changed))
        done = store.committed_keys()
        todo = [unit for unit in units if unit.key() not in done]
        summary = Summary(store.root, len(units), len(units) - len(todo))
        manifest = {
            **wanted,
            "command": sys.argv,
            # The results format keeps its key name: older folders read alike.
            "engine": backend.describe(),
            "provenance": provenance(),
            "started_at": datetime.now(UTC).isoformat(timespec="seconds"),
            "finished_at": None,
            "complete": False,
            "counts": {"units_planned": len(units), "runs_planned": sum(_runs(u) for u in units)},
        }
        _write_manifest(store, manifest)
        grid_planners = sorted(
            {c.planner for u in todo for c in u.planners if planner_spec(c.planner).grid}
        )
        if grid_planners:
            # Compile once here, so that parallel workers load the kernels from the cache.
            planners.warm_up(grid_planners)
        display = progress(len(todo), sum(_runs(u) for u in todo)) if progress else None
        failures: dict[str, str] = {}
        attempt_units = todo
        for attempt in range(1, ATTEMPTS + 1):
            retry = []
            with contextlib.closing(backend.run(attempt_units)) as outcomes:
                for unit, outcome in outcomes:
                    if isinstance(outcome, UnitFailure):
                        failures[unit.key()] = outcome.error
                        if attempt < ATTEMPTS:
                            logger.warning(
                                "%s failed (%s); retrying", unit.benchmark_name, outcome.error
                            )
                            retry.append(unit)
                            continue
                    else:
                        failures.pop(unit.key(), None)
                        if store.commit(outcome):
                            summary.units_committed += 1
                            summary.runs += len(outcome.rows)
                    if display is not None:
                        display.update(
                            0 if isinstance(outcome, UnitFailure) else len(outcome.rows),
                            failed=isinstance(outcome, UnitFailure),
                        )
            attempt_units = retry
            if not retry:
                break
        if display is not None:
            display.close()
        by_key = {unit.key(): unit for unit in units}
        summary.failures = [
            {"unit_key": key, "benchmark": by_key[key].benchmark_name, "error": error}
            for key, error in failures.items()
        ]
        store.consolidate()
        summary.wall_s = time.perf_counter() - t0
        manifest.update(
            finished_at=datetime.now(UTC).isoformat(timespec="seconds"),
            complete=not summary.failures,
            failures=summary.failures,
            wall_s=round(summary.wall_s, 3),
        )
        manifest["counts"].update(
            units_already_done=summary.units_already_done,
            units_committed=summary.units_committed,
            units_failed=summary.units_failed,
            units_in_results=len(store.committed_keys()),
            runs_committed=summary.runs,
        )
        _write_manifest(store, manifest)
        return summary


def _write_manifest(store: ResultStore, manifest: dict[str, Any]) -> None:
    atomic_write_text(store.root / MANIFEST, json.dumps(manifest, indent=2, default=str) + "\n")


def _runs(unit: Unit) -> int:
    return unit.runs * len(unit.planners)
