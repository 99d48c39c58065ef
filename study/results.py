"""A results folder: OMPL logs, the Planner Arena database and the Parquet table, unit by unit.

Layout of ``results/<experiment>/``::

    logs/<unit key>.log       one OMPL Benchmark log per unit, with our columns
    units/<unit key>.parquet  the same runs as typed rows, one file per unit
    paths/<unit key>.parquet  each planner's first-run path (and expanded cells), for figures
    results.db                every log, converted by OMPL's own converter (Planner Arena's)
    runs.parquet, paths.parquet  the whole tables in one file each (:meth:`ResultStore.consolidate`)

A unit is *committed* once its row in the database exists. Committing a unit is idempotent and
crash-safe:

1. its log and its Parquet parts are written under *staged* names (``.<name>.<pid>.staged``);
2. the log is converted by ``ompl.tools.readBenchmarkLog`` into a scratch database, which is
   merged into ``results.db`` in one ``BEGIN IMMEDIATE`` transaction that first looks for the
   unit's key — a unit already in the database is never inserted again, whoever wrote it;
3. the staged files are renamed to their final names (or deleted, if the unit was there).

A process killed at any moment leaves either a committed unit (perhaps with its files still
staged, which :meth:`ResultStore.recover` renames), or staged debris of an uncommitted unit,
which it removes — never half a unit and never a unit twice. Where the database and the files
disagree in any other way, :meth:`ResultStore.recover` stops with a :class:`ResultsError` that
names the units: it never deletes a committed unit's files.

Every text value (unit keys, map names, query ids, configuration names) is stored as text:
see :data:`study.run.unit.TEXT` for why OMPL's own type word would turn some into numbers.
"""

from __future__ import annotations

import contextlib
import io
import json
import logging
import os
import re
import sqlite3
import tempfile
from collections import Counter
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from study.errors import UsageError
from study.units import UnitOutcome

logger = logging.getLogger(__name__)

LOGS_DIR = "logs"
UNITS_DIR = "units"
PATHS_DIR = "paths"
DATABASE = "results.db"
TABLE = "runs.parquet"
PATHS_TABLE = "paths.parquet"
# How long a commit waits for another connection's write transaction (a second writer that
# defeated the folder lock, or a reader) before it fails.
BUSY_TIMEOUT_S = 120.0
# The tables of OMPL's converter, in the order their rows refer to each other.
_TABLES = ("experiments", "plannerConfigs", "enums", "runs", "progress")
_STAGED = re.compile(r"^\.(?P<final>.+)\.\d+\.staged$")


class ResultsError(UsageError):
    """A folder that is not a study's results, is incomplete, or whose database and files
    disagree (or that older code wrote); the message names what and what to do."""


def runs_frame(rows: Sequence[dict[str, Any]]) -> pd.DataFrame:
    """Rows as a DataFrame: floats as ``float64`` with ``NaN`` for missing values (what numpy
    and scipy expect); integers, booleans and strings that can be missing (``expanded_nodes``
    of an OMPL planner) as pandas' nullable ``Int64``, ``boolean`` and ``string``.

    >>> runs_frame([{"expanded_nodes": 5}, {"expanded_nodes": pd.NA}]).dtypes["expanded_nodes"]
    Int64Dtype()
    """
    frame = pd.DataFrame(list(rows))
    mixed = [name for name, dtype in frame.dtypes.items() if pd.api.types.is_object_dtype(dtype)]
    frame[mixed] = frame[mixed].convert_dtypes()
    return frame


def _partial(path: Path) -> Path:
    # A dot name that recover() recognises; the pid keeps two writers apart.
    return path.with_name(f".{path.name}.{os.getpid()}.partial")


def _staged(path: Path) -> Path:
    return path.with_name(f".{path.name}.{os.getpid()}.staged")


def atomic_write_text(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` under a temporary name, then rename: never half a file.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     atomic_write_text(Path(folder) / "a.txt", "done")
    ...     sorted(p.name for p in Path(folder).iterdir())
    ['a.txt']
    """
    partial = _partial(path)
    partial.write_text(text)
    os.replace(partial, path)


def _atomic_parquet(frame: pd.DataFrame, path: Path) -> None:
    partial = _partial(path)
    frame.to_parquet(partial, index=False)
    os.replace(partial, path)


def convert_log(log: str | os.PathLike, database: str | os.PathLike) -> None:
    """Convert one OMPL log into a new SQLite database with OMPL's own converter.

    The converter prints a line per log and planner; that chatter is dropped, because the
    command line owns the console.
    """
    from ompl import tools as ot  # the one step that needs OMPL: readers of results never do

    with contextlib.redirect_stdout(io.StringIO()):
        ot.readBenchmarkLog(str(database), [str(log)], False)


def _quote(name: str) -> str:
    return '"' + name.replace('"', '""') + '"'


def _columns(con: sqlite3.Connection, schema: str, table: str) -> dict[str, str]:
    """Column name -> declared type of ``schema.table`` (empty if there is no such table)."""
    rows = con.execute(f"PRAGMA {schema}.table_info({_quote(table)})").fetchall()
    return {row[1]: row[2] for row in rows}


def has_text_affinity(declared: str) -> bool:
    """Whether SQLite stores values of a column declared ``declared`` as text (its affinity).

    >>> has_text_affinity("TEXT"), has_text_affinity("VARCHAR(512)"), has_text_affinity("STRING")
    (True, True, False)
    """
    upper = declared.upper()
    return "INT" not in upper and any(word in upper for word in ("CHAR", "CLOB", "TEXT"))


def _copy_schema(con: sqlite3.Connection) -> None:
    """Give ``main`` every table and column of ``staged`` that it lacks."""
    created = {
        name: sql
        for name, sql in con.execute(
            "SELECT name, sql FROM staged.sqlite_master WHERE type='table'"
        )
    }
    for table in _TABLES:
        if table not in created:
            continue
        have = _columns(con, "main", table)
        if not have:
            # The converter's own statement, run against main (unqualified names go there).
            con.execute(created[table])
            continue
        for name, declared in _columns(con, "staged", table).items():
            if name not in have:
                con.execute(
                    f"ALTER TABLE main.{_quote(table)} ADD COLUMN {_quote(name)} {declared}"
                )


def _check_key_column(con: sqlite3.Connection, database: Path) -> None:
    declared = _columns(con, "main", "experiments").get("unit_key")
    if declared is not None and not has_text_affinity(declared):
        raise ResultsError(
            f"{database}: written by an older version of the study, which stored unit keys as "
            f"{declared} (some keys became numbers); run again into a new --out"
        )


def _copy_rows(con: sqlite3.Connection) -> None:
    """Append ``staged``'s rows to ``main``, renumbering the ids that rows refer to."""

    def data_columns(table: str, skip: tuple[str, ...]) -> list[str]:
        return [c for c in _columns(con, "staged", table) if c not in skip]

    experiment_ids = {}
    columns = data_columns("experiments", ("id",))
    names = ", ".join(map(_quote, columns))
    for (old,) in con.execute("SELECT id FROM staged.experiments ORDER BY id").fetchall():
        cursor = con.execute(
            f"INSERT INTO main.experiments ({names}) SELECT {names} FROM staged.experiments "
            "WHERE id = ?",
            (old,),
        )
        experiment_ids[old] = cursor.lastrowid
    planner_ids = {}
    for old, name, settings in con.execute(
        "SELECT id, name, settings FROM staged.plannerConfigs"
    ).fetchall():
        found = con.execute(
            "SELECT id FROM main.plannerConfigs WHERE name = ? AND settings = ?", (name, settings)
        ).fetchone()
        if found is None:
            found = (
                con.execute(
                    "INSERT INTO main.plannerConfigs (name, settings) VALUES (?, ?)",
                    (name, settings),
                ).lastrowid,
            )
        planner_ids[old] = found[0]
    con.execute(
        "INSERT OR IGNORE INTO main.enums (name, value, description) "
        "SELECT name, value, description FROM staged.enums"
    )
    columns = data_columns("runs", ("id", "experimentid", "plannerid"))
    names = ", ".join(map(_quote, columns))
    con.execute("CREATE TEMP TABLE run_ids (old INTEGER PRIMARY KEY, new INTEGER)")
    runs = con.execute("SELECT id, experimentid, plannerid FROM staged.runs ORDER BY id").fetchall()
    for old, experiment, planner in runs:
        cursor = con.execute(
            f"INSERT INTO main.runs (experimentid, plannerid, {names}) "
            f"SELECT ?, ?, {names} FROM staged.runs WHERE id = ?",
            (experiment_ids[experiment], planner_ids[planner], old),
        )
        con.execute("INSERT INTO temp.run_ids VALUES (?, ?)", (old, cursor.lastrowid))
    columns = data_columns("progress", ("runid",))
    if columns:
        names = ", ".join(map(_quote, columns))
        picked = ", ".join(f"p.{_quote(c)}" for c in columns)
        con.execute(
            f"INSERT INTO main.progress (runid, {names}) SELECT m.new, {picked} "
            "FROM staged.progress AS p JOIN temp.run_ids AS m ON p.runid = m.old"
        )
    con.execute("DROP TABLE temp.run_ids")


def merge_unit(database: str | os.PathLike, staged: str | os.PathLike, key: str) -> bool:
    """Merge the converted log of unit ``key`` into ``database``, unless the unit is there.

    The look-up and the insertion are one ``BEGIN IMMEDIATE`` transaction, so two processes
    committing the same unit at once insert it once. Returns whether this call inserted it.

    Raises
    ------
    ResultsError
        ``database`` was written by older code that stored unit keys as numbers.
    """
    con = sqlite3.connect(database, timeout=BUSY_TIMEOUT_S, isolation_level=None)
    try:
        con.execute("PRAGMA foreign_keys = ON")
        con.execute("ATTACH DATABASE ? AS staged", (os.fspath(staged),))
        con.execute("BEGIN IMMEDIATE")
        try:
            _check_key_column(con, Path(database))
            _copy_schema(con)
            present = con.execute(
                "SELECT 1 FROM main.experiments WHERE CAST(unit_key AS TEXT) = ?", (key,)
            ).fetchone()
            if present is None:
                _copy_rows(con)
            con.execute("COMMIT")
        except BaseException:
            con.execute("ROLLBACK")
            raise
    finally:
        con.close()
    if present is None:
        from ompl import tools as ot  # as in convert_log: only writing needs OMPL

        with contextlib.redirect_stdout(io.StringIO()):
            # Planner Arena's views; they are queries, so recreating them never loses data.
            ot.computeViews(str(database), False)
    return present is None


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

    def unit_files(self, key: str) -> tuple[Path, Path, Path]:
        """The three files of a committed unit: its log, its runs and its paths."""
        return self.log_path(key), self.part_path(key), self.paths_part(key)

    def commit(self, outcome: UnitOutcome) -> bool:
        """Make a finished unit part of the results (see the module docstring).

        Returns ``False``, and leaves every file as it was, if the unit is committed already.
        """
        finals = self.unit_files(outcome.key)
        for final in finals:
            final.parent.mkdir(parents=True, exist_ok=True)
        log, part, paths = (_staged(final) for final in finals)
        try:
            log.write_text(outcome.log_text)
            runs_frame(outcome.rows).to_parquet(part, index=False)
            pd.DataFrame(outcome.paths).to_parquet(paths, index=False)
            with tempfile.TemporaryDirectory(prefix="study-commit-") as scratch:
                converted = Path(scratch) / "unit.db"
                convert_log(log, converted)
                inserted = merge_unit(self.database, converted, outcome.key)
            if inserted:
                for staged, final in zip((log, part, paths), finals, strict=True):
                    os.replace(staged, final)
        finally:
            for staged in (log, part, paths):
                staged.unlink(missing_ok=True)
        if not inserted:
            logger.warning("unit %s is in %s already; not committed again", outcome.key, self.root)
        return inserted

    def _key_rows(self) -> list[tuple[Any, str]]:
        """Every experiment's unit key with its SQLite type, in insertion order."""
        if not self.database.exists():
            return []
        uri = f"{self.database.resolve().as_uri()}?mode=ro"
        with contextlib.closing(sqlite3.connect(uri, uri=True, timeout=BUSY_TIMEOUT_S)) as con:
            if "unit_key" not in _columns(con, "main", "experiments"):
                return []
            return con.execute("SELECT unit_key, typeof(unit_key) FROM experiments").fetchall()

    def committed_keys(self) -> set[str]:
        """The keys of the units in the database.

        Raises
        ------
        ResultsError
            A key that is not text: the database was written by older code.
        """
        return set(self._text_keys())

    def _text_keys(self) -> list[str]:
        """Every experiment's unit key, a key that is in the database twice listed twice."""
        rows = self._key_rows()
        numbers = sorted(str(key) for key, kind in rows if kind != "text")
        if numbers:
            raise ResultsError(
                f"{self.database}: unit key(s) {', '.join(numbers)} are stored as numbers (written "
                "by an older version of the study); run again into a new --out"
            )
        return [key for key, _ in rows]

    def recover(self) -> list[Path]:
        """Bring the folder to a consistent state after a kill, or say why it cannot be.

        Finishes commits that reached the database but not their final file names, removes the
        staged and partial files of units that never reached it, and checks what is left.
        Returns the files renamed or removed.

        Raises
        ------
        ResultsError
            The database holds a unit twice, a committed unit lacks a file, or files of a unit
            are not in the database; the message names the units and what to do.
        """
        committed = self.committed_keys()
        changed = []
        for folder in (self.root / LOGS_DIR, self.root / UNITS_DIR, self.root / PATHS_DIR):
            if not folder.is_dir():
                continue
            for path in sorted(folder.iterdir()):
                if not path.name.startswith("."):
                    continue
                match = _STAGED.match(path.name)
                final = folder / match["final"] if match else None
                if final is not None and final.stem in committed and not final.exists():
                    os.replace(path, final)  # the commit reached the database
                else:
                    path.unlink()
                changed.append(path)
        self.verify()
        return changed

    def verify(self) -> None:
        """Check that the database and the files agree, unit by unit (see :meth:`recover`)."""
        keys = self._text_keys()
        committed = set(keys)
        problems = []
        counts = Counter(keys)
        twice = sorted(key for key, count in counts.items() if count > 1)
        if twice:
            problems.append(f"unit(s) {', '.join(twice)} are in {DATABASE} more than once")
        for folder, path_of in (
            (LOGS_DIR, self.log_path),
            (UNITS_DIR, self.part_path),
            (PATHS_DIR, self.paths_part),
        ):
            missing = sorted(key for key in committed if not path_of(key).exists())
            if missing:
                problems.append(f"committed unit(s) {', '.join(missing)} have no {folder}/ file")
            here = self.root / folder
            strays = sorted(
                p.name
                for p in (here.iterdir() if here.is_dir() else ())
                if not p.name.startswith(".") and p.stem not in committed
            )
            if strays:
                problems.append(f"{folder}/{', '.join(strays)} are not in {DATABASE}")
        if problems:
            raise ResultsError(
                f"{self.root}: {'; '.join(problems)}; the folder was changed by hand or by "
                "older code: restore it, or run again into a new --out"
            )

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
            raise ResultsError(
                f"{self.root}: committed unit(s) {', '.join(missing)} have no {folder}/ file "
                "(`study run … --resume` finishes an interrupted commit)"
            )
        parts = [pd.read_parquet(part(key)) for key in committed]
        return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()

    def consolidate(self) -> None:
        """Write every committed run and path into :attr:`table` and :attr:`paths_table`."""
        _atomic_parquet(self.read_runs(), self.table)
        _atomic_parquet(self.read_paths(), self.paths_table)


def load_results(folder: str | Path) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """``runs``, ``paths`` and the manifest of a results folder (written by ``study run``).

    ``runs`` gains ``unsafe_fraction``: the share of a path's samples inside the safety
    distance (``unsafe_samples / samples``), comparable between paths of different lengths.
    """
    store = ResultStore(folder)
    manifest_path = store.root / "manifest.json"
    if not manifest_path.exists():
        raise ResultsError(f"{manifest_path}: not found; is {folder} a `study run` folder?")
    manifest = json.loads(manifest_path.read_text())
    # The committed units themselves, not runs.parquet: that is rewritten only at a run's end.
    runs, paths = store.read_runs(), store.read_paths()
    if runs.empty:
        raise ResultsError(f"{folder}: no committed runs to report on")
    runs["unsafe_fraction"] = runs["unsafe_samples"].astype(float) / runs["samples"].astype(float)
    return runs, paths, manifest


def first_path(paths: pd.DataFrame, map_name: str, query_id: str, config: str) -> pd.Series | None:
    """The first run's path record of ``config`` on a query (``None`` if it is not there).

    >>> paths = pd.DataFrame({"map": ["m"], "query_id": ["q"], "planner_config": ["astar"]})
    >>> first_path(paths, "m", "q", "astar")["planner_config"], first_path(paths, "m", "q", "jps")
    ('astar', None)
    """
    rows = paths[
        (paths["map"] == map_name)
        & (paths["query_id"] == query_id)
        & (paths["planner_config"] == config)
    ]
    return rows.iloc[0] if len(rows) else None
