"""The results folder: text stays text, every unit is committed once, kills leave no debris."""

from __future__ import annotations

import dataclasses
import re
import sqlite3

import pandas as pd
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from study.results import ResultsError, ResultStore, _staged, convert_log, merge_unit
from study.run.unit_benchmark import run_unit
from study.units import PlannerConfig, Unit, UnitOutcome

# Text that a type-inferring reader would take for a number.
NUMBER_LIKE = [
    "1234567890123456",
    "58662635026559e4",
    "0e0",
    "inf",
    "nan",
    "1_000",
    "-1",
    "0x10",
    "0012",
    "8",
    "1.5",
    "-0",
]
NAMES = st.sampled_from(NUMBER_LIKE) | st.from_regex(r"[0-9a-f]{16}", fullmatch=True)


@pytest.fixture(scope="module")
def outcome() -> UnitOutcome:
    """A real unit's outcome, its configurations named like numbers."""
    configs = (PlannerConfig("0e0", "astar"), PlannerConfig("1_000", "jps"))
    unit = Unit("test", "paper-10x10", "paper", (0, 9), (9, 0), configs, seed=3, runs=2)
    return run_unit(unit)


def renamed(outcome: UnitOutcome, key: str, map_name: str, query_id: str) -> UnitOutcome:
    """The same runs recorded under another unit key, map name and query id."""
    lines = {"unit_key": key, "map": map_name, "query_id": query_id}
    text = outcome.log_text
    for name, value in lines.items():
        text = re.sub(rf"^{name} TEXT = .*$", f"{name} TEXT = {value}", text, count=1, flags=re.M)
    text = re.sub(
        r"^Experiment .*$", f"Experiment test/{map_name}/{query_id}", text, count=1, flags=re.M
    )
    identity = {"unit_key": key, "map": map_name, "query_id": query_id}
    return dataclasses.replace(
        outcome,
        key=key,
        log_text=text,
        rows=[row | identity for row in outcome.rows],
        paths=[path | identity for path in outcome.paths],
    )


def database_types(store: ResultStore) -> set[tuple[str, str]]:
    with sqlite3.connect(store.database) as con:
        return set(
            con.execute(
                "SELECT typeof(unit_key), typeof(map) FROM experiments UNION "
                "SELECT typeof(query_id), typeof(movement) FROM experiments"
            ).fetchall()
        )


@settings(
    max_examples=12,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture, HealthCheck.too_slow],
)
@given(keys=st.lists(NAMES, min_size=1, max_size=4, unique=True), map_name=NAMES, query=NAMES)
def test_number_like_names_stay_text_and_units_stay_single(
    outcome, tmp_path_factory, keys, map_name, query
):
    store = ResultStore(tmp_path_factory.mktemp("store"))
    for key in keys:
        assert store.commit(renamed(outcome, key, map_name, query))
    # committing again (a second writer, a resumed run) changes nothing
    log_before = store.log_path(keys[0]).read_text()
    assert not store.commit(renamed(outcome, keys[0], map_name, query))
    assert store.log_path(keys[0]).read_text() == log_before
    assert store.committed_keys() == set(keys)
    assert all(isinstance(key, str) for key in store.committed_keys())
    assert database_types(store) == {("text", "text")}
    with sqlite3.connect(store.database) as con:
        assert con.execute("SELECT COUNT(*) FROM experiments").fetchone()[0] == len(keys)
        runs = con.execute("SELECT COUNT(*) FROM runs").fetchone()[0]
        configs = {row[0] for row in con.execute("SELECT DISTINCT name FROM plannerConfigs")}
    assert runs == len(keys) * len(outcome.rows)
    assert configs == {"geometric_0e0", "geometric_1_000"}
    # a kill before the database leaves staged files, which resuming removes
    killed = renamed(outcome, "killed-early", map_name, query)
    for final in store.unit_files(killed.key):
        _staged(final).write_text("half a unit")
    assert len(store.recover()) == 3 and store.committed_keys() == set(keys)
    store.consolidate()
    table = pd.read_parquet(store.table)
    assert sorted(table["unit_key"].unique()) == sorted(keys)
    assert set(table["map"]) == {map_name} and set(table["query_id"]) == {query}
    assert set(table["planner_config"]) == {"0e0", "1_000"}
    assert len(table) == len(keys) * len(outcome.rows)


def test_a_kill_between_database_and_rename_is_finished_on_resume(outcome, tmp_path):
    store = ResultStore(tmp_path)
    unit = renamed(outcome, "58662635026559e4", "paper-10x10", "paper")
    finals = store.unit_files(unit.key)
    for final in finals:
        final.parent.mkdir(parents=True, exist_ok=True)
    # the commit's first two steps, then the kill
    _staged(finals[0]).write_text(unit.log_text)
    pd.DataFrame(unit.rows).to_parquet(_staged(finals[1]))
    pd.DataFrame(unit.paths).to_parquet(_staged(finals[2]))
    convert_log(_staged(finals[0]), tmp_path / "scratch.db")
    assert merge_unit(store.database, tmp_path / "scratch.db", unit.key)
    with pytest.raises(ResultsError, match="finishes an interrupted commit"):
        store.read_runs()
    assert sorted(p.name for p in store.recover()) == sorted(_staged(f).name for f in finals)
    assert all(final.exists() for final in finals)
    assert len(store.read_runs()) == len(unit.rows)


def test_disagreements_stop_resume_and_name_the_units(outcome, tmp_path):
    store = ResultStore(tmp_path)
    unit = renamed(outcome, "1234567890123456", "paper-10x10", "paper")
    assert store.commit(unit)
    store.part_path(unit.key).unlink()
    with pytest.raises(ResultsError, match=r"1234567890123456 have no units/ file"):
        store.recover()
    assert store.log_path(unit.key).exists()  # never deleted
    stray = store.log_path("0e0")
    stray.write_text(unit.log_text)
    with pytest.raises(ResultsError, match=r"logs/0e0\.log are not in results\.db"):
        store.verify()
    assert stray.exists()


def test_databases_of_older_code_are_refused_in_one_line(outcome, tmp_path):
    # What the converter made of a log whose text values were typed STRING: numeric affinity.
    store = ResultStore(tmp_path)
    old = outcome.log_text.replace(" TEXT = ", " STRING = ")
    old = re.sub(
        r"^unit_key STRING = .*$", "unit_key STRING = 58662635026559e4", old, count=1, flags=re.M
    )
    log = tmp_path / "old.log"
    log.write_text(old)
    convert_log(log, store.database)
    with pytest.raises(ResultsError, match=r"586626350265590016 are stored as numbers") as error:
        store.committed_keys()
    assert "\n" not in str(error.value)
    convert_log(log, tmp_path / "scratch.db")
    with pytest.raises(ResultsError, match="older version of the study"):
        merge_unit(store.database, tmp_path / "scratch.db", "anything")
