"""The column vocabulary: names that survive OMPL's log converter and SQLite."""

from __future__ import annotations

import re

from study.columns import COLUMNS, LOG_TYPES, PARQUET_RENAMES

# OMPL's converter writes "ALTER TABLE runs ADD <name> <type>" with the log name's spaces as _.
SQL_NAME = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def test_every_log_name_is_a_bare_sql_identifier_once_its_spaces_are_underscores():
    for group, names in LOG_TYPES.items():
        for name in names:
            assert SQL_NAME.fullmatch(name.replace(" ", "_")), (group, name)


def test_every_database_name_maps_back_to_its_column():
    for column in COLUMNS.values():
        if column.log_name:
            database = column.log_name.replace(" ", "_")
            assert PARQUET_RENAMES.get(database, database) == column.name
