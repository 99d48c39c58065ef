"""The anytime planners' progress: OMPL's ``progress`` table of a results folder's database.

OMPL's Benchmark samples each anytime planner's progress properties every 0.05 s of a run
(RRT*'s ``best cost``, its iterations …) into the ``progress`` table, one row per (run, time).
Its ``best_cost`` is the path length of the best solution so far in the state space's units
(cells), empty before the first one.
"""

from __future__ import annotations

import math
import sqlite3
from pathlib import Path

import pandas as pd

from study.results import DATABASE

# OMPL stores a configuration as "<space type>_<name>" (geometric_ompl-rrtstar).
_CONFIG_PREFIX = "geometric_"

_QUERY = """
SELECT e.map AS map, e.query_id AS query_id, c.name AS planner_config, p.runid AS run_id,
       p.time AS time_s, p.best_cost AS best_cost
FROM progress p
JOIN runs r ON r.id = p.runid
JOIN experiments e ON e.id = r.experimentid
JOIN plannerConfigs c ON c.id = r.plannerid
ORDER BY p.runid, p.time
"""


def load_progress(folder: str | Path) -> pd.DataFrame:
    """The progress rows of a results folder with their map, query and configuration.

    Returns
    -------
    pandas.DataFrame
        ``map``, ``query_id``, ``planner_config``, ``run_id`` (the database's run id),
        ``time_s`` (since the run's start) and ``best_cost`` (cells; ``inf`` before the
        first solution); empty, with those columns, where the database has no progress
        table or no rows in it.
    """
    columns = ["map", "query_id", "planner_config", "run_id", "time_s", "best_cost"]
    path = Path(folder) / DATABASE
    if not path.exists():
        return pd.DataFrame(columns=columns)
    with sqlite3.connect(f"file:{path}?mode=ro", uri=True) as db:
        tables = {row[0] for row in db.execute("SELECT name FROM sqlite_master")}
        if "progress" not in tables:
            return pd.DataFrame(columns=columns)
        has_cost = any(row[1] == "best_cost" for row in db.execute("PRAGMA table_info(progress)"))
        if not has_cost:
            return pd.DataFrame(columns=columns)
        frame = pd.read_sql_query(_QUERY, db)
    frame["planner_config"] = frame["planner_config"].str.removeprefix(_CONFIG_PREFIX)
    frame["map"] = frame["map"].astype(str)
    frame["query_id"] = frame["query_id"].astype(str)
    frame["best_cost"] = frame["best_cost"].astype(float).fillna(math.inf)
    return frame[columns]
