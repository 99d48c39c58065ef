"""The paper's Table II regenerated from results, beside the paper's values, and the ablation
table of its method."""

from __future__ import annotations

import math

import pandas as pd

from study import stats
from study.paper import (
    ABLATIONS,
    CLAIMED_NODE_REDUCTION_PCT,
    CLAIMED_TIME_REDUCTION_PCT,
    IMPROVED,
    PAPER_QUERY,
    READINGS,
    TABLE_II,
    TRADITIONAL,
)
from study.report import human
from study.report.tables import resolutions


def _median(runs: pd.DataFrame, map_name: str, config: str, metric: str) -> float:
    if metric not in runs:  # results of code that did not measure it
        return math.nan
    rows = runs[
        (runs["map"] == map_name)
        & (runs["query_id"] == PAPER_QUERY)
        & (runs["planner_config"] == config)
        & runs["solved"]
    ]
    return float(rows[metric].astype(float).median()) if len(rows) else math.nan


def _reduction_pct(before: float, after: float) -> float:
    return 100.0 * (1.0 - after / before) if before else math.nan


def table2(runs: pd.DataFrame) -> pd.DataFrame:
    """Table II on the paper's query of each paper map, ours beside the paper's.

    Times are in milliseconds (the paper's seconds × 1000): ours are the search alone, timed
    apart from the runs (:mod:`study.run.search_timing`), the median over the runs of the
    query; beside them the one-step query's, the floor any query's time stands on. Lengths are
    in cells. The last two columns give the node reduction over *all* queries of the map
    (`study.stats.reduction`, with its 95 % interval).
    """
    rows = []
    per_cell = resolutions(runs)
    for paper, claimed_time, claimed_nodes in zip(
        TABLE_II, CLAIMED_TIME_REDUCTION_PCT, CLAIMED_NODE_REDUCTION_PCT, strict=True
    ):
        m = paper.map_name
        ours = {
            (config, metric): _median(runs, m, config, metric)
            for config in (TRADITIONAL, IMPROVED)
            for metric in (
                "search_time_s",
                "floor_search_time_s",
                "smoothing_time_s",
                "expanded_nodes",
                "length_cells",
                "min_clearance_cells",
            )
        }
        everywhere = stats.reduction(runs, "expanded_nodes", TRADITIONAL, IMPROVED, map=m)
        rows.append(
            {
                "map": m,
                "A* time ms": 1e3 * ours[TRADITIONAL, "search_time_s"],
                "paper A* time ms": 1e3 * paper.time_s[0],
                "hybrid time ms": 1e3 * ours[IMPROVED, "search_time_s"],
                "paper hybrid time ms": 1e3 * paper.time_s[1],
                # What any call costs on this map: a one-step query timed beside the query.
                "A* one-step ms": 1e3 * ours[TRADITIONAL, "floor_search_time_s"],
                "hybrid one-step ms": 1e3 * ours[IMPROVED, "floor_search_time_s"],
                # The paper's times are its method's whole; ours with the spline as well.
                "hybrid search + smoothing ms": 1e3
                * (ours[IMPROVED, "search_time_s"] + ours[IMPROVED, "smoothing_time_s"]),
                "time reduction %": _reduction_pct(
                    ours[TRADITIONAL, "search_time_s"], ours[IMPROVED, "search_time_s"]
                ),
                "paper time reduction %": float(claimed_time),
                "A* nodes": ours[TRADITIONAL, "expanded_nodes"],
                "paper A* nodes": paper.nodes[0],
                "hybrid nodes": ours[IMPROVED, "expanded_nodes"],
                "paper hybrid nodes": paper.nodes[1],
                "node reduction %": _reduction_pct(
                    ours[TRADITIONAL, "expanded_nodes"], ours[IMPROVED, "expanded_nodes"]
                ),
                "paper node reduction %": float(claimed_nodes),
                "A* length": ours[TRADITIONAL, "length_cells"],
                "paper A* length": paper.length[0],
                "hybrid length": ours[IMPROVED, "length_cells"],
                "paper hybrid length": paper.length[1],
                "A* min clearance": ours[TRADITIONAL, "min_clearance_cells"],
                "hybrid min clearance": ours[IMPROVED, "min_clearance_cells"],
                "node reduction % all queries": everywhere.percent,
                "node reduction % all queries low": everywhere.low,
                "node reduction % all queries high": everywhere.high,
                "queries": everywhere.n,
                "resolution m": per_cell.get(m),
            }
        )
    return pd.DataFrame(rows)


# The readable Table II: heading, our column, the paper's column, how a value reads.
def _ms(value: float) -> str:
    return human.duration(value / 1e3)


_TABLE2_PAIRS = (
    ("search time, A* (paper)", "A* time ms", "paper A* time ms", _ms),
    ("search time, hybrid (paper)", "hybrid time ms", "paper hybrid time ms", _ms),
    ("time reduction (paper)", "time reduction %", "paper time reduction %", human.percent),
    ("nodes, A* (paper)", "A* nodes", "paper A* nodes", human.count),
    ("nodes, hybrid (paper)", "hybrid nodes", "paper hybrid nodes", human.count),
    ("node reduction (paper)", "node reduction %", "paper node reduction %", human.percent),
)
# Lengths: ours in cells and metres, the paper's as its table gives them (grid units).
_TABLE2_LENGTHS = (
    ("length, A* (paper)", "A* length", "paper A* length"),
    ("length, hybrid (paper)", "hybrid length", "paper hybrid length"),
)


def _cells_and_metres(value: float, resolution_m: float | None) -> str:
    """``15.1 cells, 7.54 m`` (the metres where the resolution is known)."""
    if human.missing(resolution_m):
        return f"{human.sig(value)} cells"
    return f"{human.sig(value)} cells, {human.sig(value * resolution_m)} m"


def table2_markdown(table: pd.DataFrame) -> pd.DataFrame:
    """Table II for reading: ours and the paper's side by side in one cell each, in human
    units (lengths and clearances in cells and, where the runs recorded the map's resolution,
    metres; the paper's lengths as its table gives them)."""
    out = pd.DataFrame({"map": table["map"]})
    for heading, ours, paper, fmt in _TABLE2_PAIRS:
        out[heading] = [
            f"{fmt(a)} ({fmt(b)})" if not human.missing(a) else human.NO_VALUE
            for a, b in zip(table[ours], table[paper], strict=True)
        ]
    for heading, ours, paper in _TABLE2_LENGTHS:
        out[heading] = [
            f"{_cells_and_metres(a, r)} ({human.sig(b)})"
            if not human.missing(a)
            else human.NO_VALUE
            for a, b, r in zip(table[ours], table[paper], table["resolution m"], strict=True)
        ]
    out["one-step search, A* / hybrid"] = [
        f"{_ms(a)} / {_ms(b)}"
        for a, b in zip(table["A* one-step ms"], table["hybrid one-step ms"], strict=True)
    ]
    out["hybrid search + smoothing"] = [_ms(v) for v in table["hybrid search + smoothing ms"]]
    out["min clearance, A* / hybrid"] = [
        f"{human.sig(a)} / {human.cells(b, r)}"
        for a, b, r in zip(
            table["A* min clearance"],
            table["hybrid min clearance"],
            table["resolution m"],
            strict=True,
        )
    ]
    out["node reduction, all queries (95 % CI)"] = [
        f"{human.percent(p)} ({human.percent(lo)} to {human.percent(hi)}), n = {n}"
        for p, lo, hi, n in zip(
            table["node reduction % all queries"],
            table["node reduction % all queries low"],
            table["node reduction % all queries high"],
            table["queries"],
            strict=True,
        )
    ]
    return out


def ablation_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Each component's contribution, and each other reading's effect: the ratio of the
    ablation (or reading) to the full method, the Hodges–Lehmann estimate of the per-query
    log-ratios of `study.stats.compare`."""
    rows = []
    present = set(runs["planner_config"])
    for map_name in sorted(set(runs["map"]) & {p.map_name for p in TABLE_II}):
        for config, label in {**ABLATIONS, **READINGS}.items():
            if config not in present or IMPROVED not in present:
                continue
            row = {"map": map_name, "configuration": config, "component": label}
            for metric in (
                "expanded_nodes",
                "search_time_s",
                "min_clearance_cells",
                "length_cells",
            ):
                pair = stats.compare(
                    runs, metric, map=map_name, planners=[IMPROVED, config]
                ).pairs.iloc[0]
                row[f"{metric} ratio"] = pair["ratio"]
            rows.append(row)
    return pd.DataFrame(rows)
