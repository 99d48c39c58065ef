"""``study arena``: results folders whose names hold URI syntax (``#``, ``?``, ``%``, spaces)
or bytes that are not UTF-8."""

from __future__ import annotations

import contextlib
import os
import sqlite3
from pathlib import Path

import pytest

from study.cli import main
from study.commands.arena import ARENA_TABLES, arena_database
from study.results import DATABASE


def arena_folder(folder: Path) -> Path:
    """``folder`` with a database of Planner Arena's five tables (empty: enough to be checked)."""
    folder.mkdir()
    with contextlib.closing(sqlite3.connect(folder / DATABASE)) as db:
        for table in ARENA_TABLES:
            db.execute(f'CREATE TABLE "{table}" (id INTEGER)')
    return folder


@pytest.mark.parametrize("name", ["run #1", "which? run", "%41 b"])
def test_a_folder_named_with_uri_syntax_is_read_where_it_is(tmp_path, name):
    folder = arena_folder(tmp_path / name)
    before = sorted(tmp_path.rglob("*"))
    assert arena_database(folder) == folder / DATABASE
    assert sorted(tmp_path.rglob("*")) == before  # no stray file where the URI was cut


def test_a_folder_named_in_other_bytes_than_utf8_is_one_line(tmp_path, capsys):
    folder = arena_folder(tmp_path / os.fsdecode(b"run-\xff"))
    assert main(["arena", str(folder)]) == 2
    assert capsys.readouterr().err == (
        f"study arena: error: RESULTS_DIR {tmp_path}/run-\\xff is not a UTF-8 path: Planner "
        "Arena cannot open it; rename the folder\n"
    )
