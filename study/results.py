"""A results folder: OMPL logs, the Planner Arena database and the Parquet table, unit by unit.

Layout of ``results/<experiment>/``::

    logs/<unit key>.log       one OMPL Benchmark log per unit, with our columns
    units/<unit key>.parquet  the same runs as typed rows, one file per unit
    paths/<unit key>.parquet  each planner's first-run path (and expanded cells), for figures
    results.db                every log, converted by OMPL's own converter (Planner Arena's)
    runs.parquet, paths.parquet  the whole tables in one file each (:meth:`ResultStore.consolidate`)

A unit is *committed* once its row in the database exists: the database is the commit point.
Committing a unit is idempotent and atomic with respect to every signal and crash:

1. its log and its Parquet parts are written under *staged* names (``.<name>.<pid>.staged``);
2. the log is converted by ``ompl.tools.readBenchmarkLog`` into a scratch database, which is
   merged into ``results.db`` in one ``BEGIN IMMEDIATE`` transaction that first looks for the
   unit's key — a unit already in the database is never inserted again, whoever wrote it;
3. the staged files are renamed to their final names (or deleted, if the unit was there with
   its files), and Planner Arena's views are recreated.

Ctrl-C and SIGTERM wait from the transaction to the end of step 3 (in the main thread, where
Python delivers them). A commit that stops anyway — a SIGKILL, a crash, an error — is decided
from the database, by the commit's own clean-up and again by :meth:`ResultStore.recover`
(which ``study run --resume`` calls first): staged files of a unit the database holds are
finished, renamed into place; those of a unit it does not hold are removed; a transaction
that never committed is rolled back from SQLite's journal; missing views are recreated. So a
unit is wholly in (database, log, Parquet parts) or wholly out, never twice. Where the
database and the files disagree in any other way, :meth:`ResultStore.recover` stops with a
:class:`ResultsError` that names the units: it never deletes a committed unit's files.
Damaged or unwritable files are :class:`ResultsError` too, one line naming the file.

Every text value (unit keys, map names, query ids, configuration names) is stored as text:
see :data:`study.columns.TEXT` for why OMPL's own type word would turn some into numbers.
"""

from __future__ import annotations

import contextlib
import io
import json
import logging
import os
import re
import signal
import sqlite3
import tempfile
import threading
from collections import Counter
from collections.abc import Callable, Iterator, Sequence
from pathlib import Path
from typing import Any

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from study.errors import UsageError
from study.units import UnitOutcome

logger = logging.getLogger(__name__)

LOGS_DIR = "logs"
UNITS_DIR = "units"
PATHS_DIR = "paths"
DATABASE = "results.db"
TABLE = "runs.parquet"
PATHS_TABLE = "paths.parquet"
MANIFEST = "manifest.json"
# How long a commit waits for another connection's write transaction (a second writer that
# defeated the folder lock, or a reader) before it fails.
BUSY_TIMEOUT_S = 120.0
# The tables of OMPL's converter, in the order their rows refer to each other.
_TABLES = ("experiments", "plannerConfigs", "enums", "runs", "progress")
# The views of OMPL's converter (``ompl.tools.computeViews``), which Planner Arena reads.
_VIEWS = frozenset({"bestPlannerConfigsPerExperiment", "bestPlannerConfigs"})
# The signals a commit holds back from its transaction to its files' final names.
_DEFERRED_SIGNALS = (signal.SIGINT, signal.SIGTERM)
# What to do about a damaged file of a results folder.
_RESTORE = "restore it from a copy, or run again into a new --out"
_STAGED = re.compile(r"^\.(?P<final>.+)\.\d+\.staged$")


class ResultsError(UsageError):
    """A folder that is not a study's results, is incomplete, or whose database and files
    disagree (or that older code wrote); the message names what and what to do."""


@contextlib.contextmanager
def _writing(path: Path) -> Iterator[None]:
    """Turn a failed write under ``path`` (read-only, full, not a folder) into one line."""
    try:
        yield
    except OSError as exc:
        where = exc.filename if exc.filename is not None else path
        raise ResultsError(
            f"{where}: cannot write ({exc.strerror or exc}): make it writable, or choose "
            "another --out"
        ) from exc


@contextlib.contextmanager
def _signals_deferred() -> Iterator[None]:
    """Hold Ctrl-C and SIGTERM back until the block ends, then deliver them (a SIGKILL cannot be
    held: :meth:`ResultStore.recover` finishes or undoes what it interrupts)."""
    if threading.current_thread() is not threading.main_thread():
        yield  # only the main thread receives signals, or may set their handlers
        return
    caught: list[int] = []
    previous = {}
    for signum in _DEFERRED_SIGNALS:
        handler = signal.getsignal(signum)
        if handler is not None:  # None: a handler set outside Python, which cannot be put back
            previous[signum] = signal.signal(signum, lambda number, frame: caught.append(number))
    try:
        yield
    finally:
        for signum, handler in previous.items():
            signal.signal(signum, handler)
        for signum in dict.fromkeys(caught):
            signal.raise_signal(signum)


def _settle(staged: Path, final: Path, committed: bool) -> None:
    """Finish or undo one staged file: renamed into place if its unit is in the database and the
    file is not there yet, else removed."""
    if committed and not final.exists():
        os.replace(staged, final)
    else:
        staged.unlink(missing_ok=True)


def read_manifest(folder: str | os.PathLike) -> dict[str, Any] | None:
    """The ``manifest.json`` of a results folder as a dict (``None`` if there is none).

    Raises
    ------
    ResultsError
        The file is not a JSON object; the message names it.
    """
    path = Path(folder) / MANIFEST
    if not path.exists():
        return None
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError) as exc:
        raise ResultsError(f"{path}: not readable as JSON ({exc}); {_RESTORE}") from exc
    if not isinstance(data, dict):
        raise ResultsError(
            f"{path}: a JSON {type(data).__name__}, not the object `study run` writes; {_RESTORE}"
        )
    return data


def _read_parquet(path: Path, *, footer_only: bool = False) -> Any:
    """A Parquet file of a results folder (or only its footer, to check it cheaply).

    Raises
    ------
    ResultsError
        The file is damaged; the message names it.
    """
    try:
        return pq.read_metadata(path) if footer_only else pd.read_parquet(path)
    except (OSError, pa.ArrowException) as exc:
        raise ResultsError(f"{path}: not a readable Parquet file ({exc}); {_RESTORE}") from exc


def _database_error(database: Path, exc: sqlite3.Error, *, writing: bool) -> ResultsError:
    """One line for a database that cannot be read or written, naming it and what to do."""
    code = getattr(exc, "sqlite_errorcode", None)
    if code == sqlite3.SQLITE_READONLY_ROLLBACK:
        return ResultsError(
            f"{database}: a commit was interrupted and is still in its journal; "
            "`study run … --resume` undoes it"
        )
    if code is not None and code & 0xFF in (sqlite3.SQLITE_NOTADB, sqlite3.SQLITE_CORRUPT):
        return ResultsError(f"{database}: damaged, not a readable SQLite database; {_RESTORE}")
    if writing:
        return ResultsError(
            f"{database}: cannot be written ({exc}): make it and its folder writable, or run "
            "again into a new --out"
        )
    return ResultsError(f"{database}: cannot be read ({exc}); {_RESTORE}")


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

    A failed write is a :class:`ResultsError` naming the file.

    >>> import tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     atomic_write_text(Path(folder) / "a.txt", "done")
    ...     sorted(p.name for p in Path(folder).iterdir())
    ['a.txt']
    """
    partial = _partial(path)
    with _writing(path):
        partial.write_text(text, encoding="utf-8")
        os.replace(partial, path)


def atomic_write_parquet(frame: pd.DataFrame, path: Path) -> None:
    """Write ``frame`` to ``path`` as Parquet, whole or not at all (a partial file replaced
    into place)."""
    partial = _partial(path)
    with _writing(path):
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
        ``database`` was written by older code that stored unit keys as numbers, or cannot be
        read or written.
    """
    try:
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
                if con.in_transaction:  # not after a COMMIT that went through
                    con.execute("ROLLBACK")
                raise
        finally:
            con.close()
    except sqlite3.Error as exc:
        raise _database_error(Path(database), exc, writing=True) from exc
    return present is None


def compute_views(database: str | os.PathLike) -> None:
    """(Re)create Planner Arena's views in ``database`` with OMPL's own function; they are
    queries, so recreating them never loses data."""
    from ompl import tools as ot  # as in convert_log: only writing needs OMPL

    try:
        with contextlib.redirect_stdout(io.StringIO()):
            ot.computeViews(str(database), False)
    except sqlite3.Error as exc:
        raise _database_error(Path(database), exc, writing=True) from exc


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

        Raises
        ------
        ResultsError
            A file or the database cannot be written; the unit is then not committed.
        """
        finals = self.unit_files(outcome.key)
        staged = tuple(_staged(final) for final in finals)
        try:
            with _writing(self.root):
                for final in finals:
                    final.parent.mkdir(parents=True, exist_ok=True)
                staged[0].write_text(outcome.log_text, encoding="utf-8")
                runs_frame(outcome.rows).to_parquet(staged[1], index=False)
                pd.DataFrame(outcome.paths).to_parquet(staged[2], index=False)
            with tempfile.TemporaryDirectory(prefix="study-commit-") as scratch:
                converted = Path(scratch) / "unit.db"
                convert_log(staged[0], converted)
                with _signals_deferred(), _writing(self.root):
                    inserted = merge_unit(self.database, converted, outcome.key)
                    for path, final in zip(staged, finals, strict=True):
                        _settle(path, final, committed=True)
                    if inserted:
                        compute_views(self.database)
        except BaseException:
            self._undo_or_finish(outcome.key, staged, finals)
            raise
        if not inserted:
            logger.warning("unit %s is in %s already; not committed again", outcome.key, self.root)
        return inserted

    def _undo_or_finish(self, key: str, staged: Sequence[Path], finals: Sequence[Path]) -> None:
        """After a commit that stopped: its staged files as the database decides."""
        try:
            committed = key in self.committed_keys()
        except Exception:  # the database cannot say: recover() decides on the next run
            return
        for path, final in zip(staged, finals, strict=True):
            _settle(path, final, committed)

    def _key_rows(self) -> list[tuple[Any, str]]:
        """Every experiment's unit key with its SQLite type, in insertion order."""
        if not self.database.exists():
            return []
        uri = f"{self.database.resolve().as_uri()}?mode=ro"
        try:
            with contextlib.closing(sqlite3.connect(uri, uri=True, timeout=BUSY_TIMEOUT_S)) as con:
                if "unit_key" not in _columns(con, "main", "experiments"):
                    return []
                return con.execute("SELECT unit_key, typeof(unit_key) FROM experiments").fetchall()
        except sqlite3.Error as exc:
            raise _database_error(self.database, exc, writing=False) from exc

    def _settle_database(self) -> None:
        """Roll an interrupted transaction back from SQLite's journal (which a read-only
        connection cannot), check that the database can be written, and recreate the views if
        a commit stopped before them."""
        if not self.database.exists():
            return
        try:
            con = sqlite3.connect(self.database, timeout=BUSY_TIMEOUT_S, isolation_level=None)
            try:
                con.execute("BEGIN IMMEDIATE")
                try:
                    # Rewriting the header's own value: fails at once on a read-only database.
                    version = con.execute("PRAGMA user_version").fetchone()[0]
                    con.execute(f"PRAGMA user_version = {int(version)}")
                    names = {
                        name
                        for (name,) in con.execute(
                            "SELECT name FROM sqlite_master WHERE type IN ('table', 'view')"
                        )
                    }
                finally:
                    if con.in_transaction:  # an I/O error may have rolled it back already
                        con.execute("ROLLBACK")
            finally:
                con.close()
        except sqlite3.Error as exc:
            raise _database_error(self.database, exc, writing=True) from exc
        if "runs" in names and not _VIEWS <= names:
            compute_views(self.database)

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

        Undoes a transaction that never committed (SQLite's journal), finishes commits that
        reached the database but not their final file names or views, removes the staged and
        partial files of units that never reached it, and checks what is left. Returns the
        files renamed or removed.

        Raises
        ------
        ResultsError
            The database holds a unit twice, a committed unit lacks a file, or files of a unit
            are not in the database; the message names the units and what to do. Also a
            damaged or unwritable database or Parquet part, named.
        """
        self._settle_database()
        committed = self.committed_keys()
        changed = []
        with _writing(self.root):
            for folder in (self.root / LOGS_DIR, self.root / UNITS_DIR, self.root / PATHS_DIR):
                if not folder.is_dir():
                    continue
                for path in sorted(folder.iterdir()):
                    if not path.name.startswith("."):
                        continue
                    match = _STAGED.match(path.name)
                    if match:
                        final = folder / match["final"]
                        _settle(path, final, committed=final.stem in committed)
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
        for key in sorted(committed):
            for part in (self.part_path(key), self.paths_part(key)):
                _read_parquet(part, footer_only=True)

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
        parts = [_read_parquet(part(key)) for key in committed]
        return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()

    def consolidate(self) -> None:
        """Write every committed run and path into :attr:`table` and :attr:`paths_table`."""
        atomic_write_parquet(self.read_runs(), self.table)
        atomic_write_parquet(self.read_paths(), self.paths_table)


def load_results(folder: str | Path) -> tuple[pd.DataFrame, pd.DataFrame, dict]:
    """``runs``, ``paths`` and the manifest of a results folder (written by ``study run``).

    ``runs`` gains ``unsafe_fraction``: the share of a path's samples inside the safety
    distance (``unsafe_samples / samples``), comparable between paths of different lengths.
    """
    store = ResultStore(folder)
    manifest = read_manifest(store.root)
    if manifest is None:
        raise ResultsError(f"{store.root / MANIFEST}: not found; is {folder} a `study run` folder?")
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
