"""``study arena``: a results folder's database in Planner Arena, served on loopback.

Planner Arena (OMPL's web front end for benchmark databases, the ``plannerarena`` package)
reads the database named by the ``DATABASE`` environment variable when its module is
imported, and needs all five of OMPL's tables (``experiments``, ``plannerConfigs``, ``runs``,
``progress``, ``enums``). Its own launcher always binds port 8888, so this command serves its
app with uvicorn on the port asked for.

Planner Arena 1.0.1's Progress tab filters the progress rows by the problem parameters (our
experiments' columns after OMPL's twelve: map, query, start, goal …) after a join that has
dropped those columns, and shows an error instead of the plot. A study's experiment is one
(map, query), so each parameter has one value per problem and the filter keeps every row: the
command filters only on the columns the rows have (:func:`_filter_on_present_columns`).
"""

from __future__ import annotations

import argparse
import errno
import importlib
import os
import socket
import sqlite3
import warnings
from pathlib import Path

from study.commands import COMMANDS
from study.commands._args import number_type, utf8_path
from study.errors import UsageError
from study.results import DATABASE

HOST = "127.0.0.1"
DEFAULT_PORT = 8888  # Planner Arena's own
ARENA_TABLES = ("experiments", "plannerConfigs", "runs", "progress", "enums")

_port = number_type(int, lambda v: 1 <= v <= 65535, "a port number from 1 to 65535")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``study arena``."""
    parser = subparsers.add_parser(
        "arena",
        help=COMMANDS["arena"],
        description=(
            "Serve Planner Arena on the loopback interface with DATABASE set to "
            "RESULTS_DIR/results.db, and print its URL; Ctrl-C stops it. Planner Arena shows "
            "every planner configuration's runs (Overall performance) and the anytime "
            "planners' progress (best cost, iterations … over time)."
        ),
    )
    parser.add_argument("results", type=Path, metavar="RESULTS_DIR", help="a `study run` folder")
    parser.add_argument(
        "--port",
        type=_port,
        default=DEFAULT_PORT,
        help=f"the port on {HOST} (default {DEFAULT_PORT}, Planner Arena's)",
    )
    parser.set_defaults(func=run)


def arena_database(folder: Path) -> Path:
    """The database of results folder ``folder``, checked to be one Planner Arena can load.

    Raises
    ------
    UsageError
        The folder or its database is missing, or the database lacks one of the five tables.
    """
    if not folder.is_dir():
        raise UsageError(f"no results folder {folder}")
    database = folder / DATABASE
    if not database.is_file():
        raise UsageError(f"no {DATABASE} in {folder}: is it a `study run` folder?")
    try:
        # Read-only needs a URI, whose path part must be quoted (# ? % are URI syntax).
        with sqlite3.connect(f"{database.absolute().as_uri()}?mode=ro", uri=True) as db:
            tables = {row[0] for row in db.execute("SELECT name FROM sqlite_master")}
    except sqlite3.DatabaseError as exc:
        raise UsageError(f"{database} is not an SQLite database ({exc})") from None
    missing = [t for t in ARENA_TABLES if t not in tables]
    if missing:
        raise UsageError(
            f"{database} lacks the table(s) {', '.join(missing)} that Planner Arena needs "
            f"(it needs {', '.join(ARENA_TABLES)})"
        )
    return database


def _check_port_free(port: int) -> None:
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        # As uvicorn binds: a port whose last connections are closing (TIME_WAIT) is free.
        probe.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        try:
            probe.bind((HOST, port))
        except OSError as exc:
            if exc.errno == errno.EADDRINUSE:
                raise UsageError(
                    f"port {port} on {HOST} is in use; choose another with --port"
                ) from None
            raise UsageError(f"cannot listen on {HOST}:{port}: {exc.strerror}") from None


def run(args: argparse.Namespace) -> int:
    """``study arena``: serve a results folder's database in Planner Arena on this machine."""
    # Planner Arena opens the database by a name in text.
    utf8_path(args.results, "RESULTS_DIR", "Planner Arena cannot open it; rename the folder")
    database = arena_database(args.results)
    _check_port_free(args.port)
    # Planner Arena reads DATABASE when its app module is imported: set it first.
    os.environ["DATABASE"] = str(database.resolve())
    # Planner Arena 1.0.1 uses an API that its Shiny deprecates, once per session.
    warnings.filterwarnings("ignore", message="render.download is deprecated")
    try:
        import uvicorn

        app = importlib.import_module("plannerarena.app").app
    except ImportError:
        raise UsageError(
            "Planner Arena is not installed: pip install plannerarena==1.0.1 (part of the "
            "project's test extras: pip install -e '.[test]')"
        ) from None
    _filter_on_present_columns(importlib.import_module("plannerarena.progress"))
    print(f"Planner Arena on {database}: http://{HOST}:{args.port}/ (Ctrl-C stops it)", flush=True)
    uvicorn.run(app, host=HOST, port=args.port, log_level="warning")
    return 0


def _filter_on_present_columns(progress_module) -> None:
    """Make the Progress tab's parameter filter skip the parameters its rows lack."""
    original = progress_module.problem_parameter_filter

    def on_present_columns(frame, values):
        return original(frame, {k: v for k, v in values.items() if k in frame.columns})

    progress_module.problem_parameter_filter = on_present_columns


USER_ERRORS = (UsageError,)
