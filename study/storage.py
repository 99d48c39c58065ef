"""A results folder: OMPL logs, the Planner Arena database and the Parquet table, unit by unit.

Layout of ``results/<experiment>/``::

    logs/<unit key>.log       one OMPL Benchmark log per unit, with our columns
    units/<unit key>.parquet  the same runs as typed rows, one file per unit
    paths/<unit key>.parquet  each planner's first-run path (and expanded cells), for figures
    results.db                every log, converted by OMPL's own converter (Planner Arena's)
    runs.parquet, paths.parquet  the whole tables in one file each (:meth:`ResultStore.consolidate`)

A unit is *committed* once its row in the database exists: its log and its Parquet parts are
written first (each under a temporary name, then renamed), then the log is appended to the
database by ``ompl.tools.readBenchmarkLog``, which inserts a whole log in one transaction. A
process killed at any moment leaves either a committed unit or debris that
:meth:`ResultStore.discard_uncommitted` removes, never half a unit.
"""

from __future__ import annotations

import contextlib
import io
import os
import sqlite3
from collections.abc import Callable, Iterable, Sequence
from pathlib import Path
from typing import Any

import pandas as pd
from ompl import tools as ot

from study.benchmark import UnitOutcome

LOGS_DIR = "logs"
UNITS_DIR = "units"
PATHS_DIR = "paths"
DATABASE = "results.db"
TABLE = "runs.parquet"
PATHS_TABLE = "paths.parquet"


def runs_frame(rows: Sequence[dict[str, Any]]) -> pd.DataFrame:
    """Rows as a DataFrame: floats as ``float64`` with ``NaN`` for missing values (what numpy
    and scipy expect); integers, booleans and strings that can be missing (``expanded_nodes``
    of an OMPL planner) as pandas' nullable ``Int64``, ``boolean`` and ``string``."""
    frame = pd.DataFrame(list(rows))
    mixed = [name for name, dtype in frame.dtypes.items() if pd.api.types.is_object_dtype(dtype)]
    frame[mixed] = frame[mixed].convert_dtypes()
    return frame


def _partial(path: Path) -> Path:
    # A dot name that discard_uncommitted recognises; the pid keeps two writers apart.
    return path.with_name(f".{path.name}.{os.getpid()}.partial")


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` under a temporary name, then rename: never half a file."""
    partial = _partial(path)
    partial.write_text(text)
    os.replace(partial, path)


def _atomic_parquet(frame: pd.DataFrame, path: Path) -> None:
    partial = _partial(path)
    frame.to_parquet(partial, index=False)
    os.replace(partial, path)


def logs_to_database(database: str | os.PathLike, logs: Iterable[str | os.PathLike]) -> None:
    """Append OMPL logs to a Planner Arena database with OMPL's converter, then its views.

    The converter prints a line per log and planner; that chatter is dropped, because the
    command line owns the console.
    """
    with contextlib.redirect_stdout(io.StringIO()):
        ot.readBenchmarkLog(str(database), [str(p) for p in logs], False)
        ot.computeViews(str(database), False)


class ResultStore:
    """The results folder of one experiment (see the module docstring for its layout).

    Parameters
    ----------
    root : path
        The folder; created on the first commit.
    """

    def __init__(self, root: str | os.PathLike) -> None:
        self.root = Path(root)

    @property
    def database(self) -> Path:
        """The SQLite database in Planner Arena's format."""
        return self.root / DATABASE

    @property
    def table(self) -> Path:
        """The consolidated Parquet table."""
        return self.root / TABLE

    def log_path(self, key: str) -> Path:
        """Where the log of unit ``key`` goes."""
        return self.root / LOGS_DIR / f"{key}.log"

    def part_path(self, key: str) -> Path:
        """Where the Parquet rows of unit ``key`` go."""
        return self.root / UNITS_DIR / f"{key}.parquet"

    def paths_part(self, key: str) -> Path:
        """Where the first-run paths of unit ``key`` go."""
        return self.root / PATHS_DIR / f"{key}.parquet"

    @property
    def paths_table(self) -> Path:
        """The consolidated paths table."""
        return self.root / PATHS_TABLE

    def commit(self, outcome: UnitOutcome) -> None:
        """Make a finished unit part of the results: its log, its rows, then the database."""
        log, part = self.log_path(outcome.key), self.part_path(outcome.key)
        paths = self.paths_part(outcome.key)
        for folder in (log.parent, part.parent, paths.parent):
            folder.mkdir(parents=True, exist_ok=True)
        atomic_write_text(log, outcome.log_text)
        _atomic_parquet(runs_frame(outcome.rows), part)
        _atomic_parquet(pd.DataFrame(outcome.paths), paths)
        logs_to_database(self.database, [log])

    def committed_keys(self) -> set[str]:
        """The keys of the units in the database."""
        if not self.database.exists():
            return set()
        with contextlib.closing(sqlite3.connect(self.database)) as con:
            columns = {row[1] for row in con.execute("PRAGMA table_info(experiments)")}
            if "unit_key" not in columns:
                return set()
            return {row[0] for row in con.execute("SELECT unit_key FROM experiments")}

    def discard_uncommitted(self) -> list[Path]:
        """Remove what a killed run left behind: partial files, and logs and parts of units
        that never reached the database. Returns the removed paths."""
        committed = self.committed_keys()
        removed = []
        for folder in (self.root / LOGS_DIR, self.root / UNITS_DIR, self.root / PATHS_DIR):
            if not folder.is_dir():
                continue
            for path in sorted(folder.iterdir()):
                if path.name.startswith(".") or path.stem not in committed:
                    path.unlink()
                    removed.append(path)
        return removed

    def read_runs(self) -> pd.DataFrame:
        """Every committed run, one row each, units in key order."""
        return self._read_parts(self.part_path)

    def read_paths(self) -> pd.DataFrame:
        """Every committed unit's first-run paths, units in key order."""
        return self._read_parts(self.paths_part)

    def _read_parts(self, part: Callable[[str], Path]) -> pd.DataFrame:
        committed = sorted(self.committed_keys())
        missing = [key for key in committed if not part(key).exists()]
        if missing:
            folder = part("*").parent.name
            raise FileNotFoundError(
                f"{self.root}: committed unit(s) {', '.join(missing)} have no {folder}/ part"
            )
        parts = [pd.read_parquet(part(key)) for key in committed]
        return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()

    def consolidate(self) -> None:
        """Write every committed run and path into :attr:`table` and :attr:`paths_table`."""
        _atomic_parquet(self.read_runs(), self.table)
        _atomic_parquet(self.read_paths(), self.paths_table)
