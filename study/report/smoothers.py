"""Smoothers compared on the same cell paths: configurations whose searches are identical and
whose paths differ only in how the cell path was smoothed.

Two configurations share their cell paths when their ``search_config`` (the planner and its
resolved search parameters, recorded with every run) is equal; a group of at least two such
configurations with different ``smoothing`` is a smoother ablation, whatever the experiment
calls them. Each smoother's metrics are medians over the queries on which every smoother of
the group returned an exactly valid path, so that all are measured on the same cell paths; the
number of queries with a valid path is given beside them, because a smoother whose curve
clips a corner loses the run.
"""

from __future__ import annotations

import pandas as pd

from study import stats
from study.columns import label
from study.report import human
from study.report.tables import map_order, resolutions

SMOOTHER_METRICS = (
    "length_cells",
    "total_turning_rad",
    "max_curvature",
    "min_clearance_cells",
    "smoothing_time_s",
    # The robot's trip along the path, where the experiment's robot has limits.
    "travel_time_s",
)


def smoother_groups(runs: pd.DataFrame) -> list[list[str]]:
    """The configurations that share a search and differ in smoothing, one list per search
    (configurations in the order the runs list them; groups of one smoothing left out).

    >>> runs = pd.DataFrame({
    ...     "planner_config": ["a", "a-smooth", "b", "c"],
    ...     "search_config": ['{"p": 1}', '{"p": 1}', '{"p": 2}', ""],
    ...     "smoothing": ["none", "paper", "none", ""],
    ... })
    >>> smoother_groups(runs)
    [['a', 'a-smooth']]
    """
    if "search_config" not in runs or "smoothing" not in runs:
        return []
    configs = runs.drop_duplicates("planner_config")
    configs = configs[configs["search_config"].fillna("") != ""]
    groups = []
    for _, members in configs.groupby("search_config", sort=False):
        if members["smoothing"].nunique() > 1:
            groups.append(members["planner_config"].tolist())
    return groups


def smoother_frame(runs: pd.DataFrame, group: list[str]) -> pd.DataFrame:
    """Per map and configuration of ``group``: its smoothing, the queries with an exactly
    valid path out of the group's queries, and the medians of :data:`SMOOTHER_METRICS` over
    the queries every configuration of the group solved (as numbers)."""
    rows = []
    on_group = runs[runs["planner_config"].isin(group)]
    for map_name in map_order(on_group):
        on_map = on_group[on_group["map"] == map_name]
        queries = on_map["query_id"].nunique()
        solved = on_map[on_map["solved"]].groupby("planner_config")["query_id"].unique()
        common = set(on_map["query_id"])
        for config in group:
            common &= set(solved.get(config, ()))
        shared = on_map[on_map["query_id"].isin(common)]
        smoothing = on_map.groupby("planner_config")["smoothing"].first()
        medians = {
            metric: stats.per_query(shared, metric).groupby("planner_config")[metric].median()
            for metric in SMOOTHER_METRICS
            if metric in on_group and on_group[metric].notna().any()
        }
        for config in group:
            rows.append(
                {
                    "map": map_name,
                    "planner_config": config,
                    "smoothing": smoothing[config],
                    "valid_queries": len(solved.get(config, ())),
                    "queries": queries,
                    "common_queries": len(common),
                    **{m: values.get(config, float("nan")) for m, values in medians.items()},
                }
            )
    return pd.DataFrame(rows)


def smoother_table(runs: pd.DataFrame, frame: pd.DataFrame) -> pd.DataFrame:
    """``frame`` (:func:`smoother_frame`) in human units, one row per map and configuration."""
    metres = resolutions(runs)
    text = pd.DataFrame(
        {
            "map": frame["map"],
            "configuration": [f"`{c}`" for c in frame["planner_config"]],
            "smoothing": frame["smoothing"],
            "valid paths": [
                f"{v} of {n}" for v, n in zip(frame["valid_queries"], frame["queries"], strict=True)
            ],
        }
    )
    for metric in SMOOTHER_METRICS:
        if metric in frame:
            text[label(metric)] = [
                human.metric_value(metric, v, metres.get(m))
                for m, v in zip(frame["map"], frame[metric], strict=True)
            ]
    return text


def smoother_words(frame: pd.DataFrame) -> str:
    """What the table shows per map: the least total turning, the fastest smoother, the
    quickest trip (where the robot has limits), the smoothers whose median clearance is below
    the unsmoothed cell path's, and every
    configuration that lost a query to an invalid path."""
    sentences = []
    for map_name, rows in frame.groupby("map", sort=False):
        rows = rows.set_index("planner_config")
        n = int(rows["common_queries"].iloc[0])
        if n == 0:
            sentences.append(f"{map_name}: no query on which every smoother has a valid path")
            continue
        parts = []
        if rows["total_turning_rad"].notna().any():
            least = rows["total_turning_rad"].idxmin()
            parts.append(
                f"least turning `{least}` ({human.sig(rows.loc[least, 'total_turning_rad'])} rad)"
            )
        smoothed = rows[rows["smoothing"] != "none"]
        if smoothed["smoothing_time_s"].notna().any():
            fastest = smoothed["smoothing_time_s"].idxmin()
            parts.append(
                f"fastest smoother `{fastest}` "
                f"({human.duration(smoothed.loc[fastest, 'smoothing_time_s'])})"
            )
        if "travel_time_s" in rows and rows["travel_time_s"].notna().any():
            quickest = rows["travel_time_s"].idxmin()
            parts.append(
                f"quickest trip `{quickest}` "
                f"({human.duration(rows.loc[quickest, 'travel_time_s'])})"
            )
        cell_path = rows.index[rows["smoothing"] == "none"]
        if len(cell_path) and rows["min_clearance_cells"].notna().any():
            floor = rows.loc[cell_path[0], "min_clearance_cells"]
            closer = rows.index[rows["min_clearance_cells"] < floor - 1e-9]
            if len(closer):
                parts.append(
                    f"closer to obstacles than the cell path ({human.sig(floor)} cells): "
                    + ", ".join(
                        f"`{c}` ({human.sig(rows.loc[c, 'min_clearance_cells'])})" for c in closer
                    )
                )
        lost = [
            f"`{c}` {int(r.queries - r.valid_queries)}"
            for c, r in rows.iterrows()
            if r.valid_queries < r.queries
        ]
        if lost:
            parts.append("queries without a valid path: " + ", ".join(lost))
        sentences.append(f"{map_name} ({n} common queries): " + "; ".join(parts))
    return "Medians over the queries every smoother solved. " + ". ".join(sentences) + "."
