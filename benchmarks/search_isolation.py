"""Do identical searches get the same search time, whatever their configuration does after them?

``improved-hybrid-astar`` and ``hybrid-no-smoothing`` run the same search (same expansions, same
cells); only the first smooths its path afterwards. This runs the paper experiment's units
(every query of the three paper maps) through :func:`study.run.unit_benchmark.run_unit`, exactly as
the study does, with those two configurations and A*, and prints per map the median over queries of
the per-query ratio of median search times:

* ``search time`` — the study's column, timed apart from the runs (:mod:`study.run.search_timing`);
* ``search time in run`` — the same search timed inside the Benchmark's run, after the previous
  run's post-processing: what the study reported before.

It also prints each configuration's untimed warm-up search against the median of the timed ones
(the first configuration's warm-up is the query's cold run), and the one-step floor beside the
query's own search time. Run with ``python -m benchmarks.search_isolation [--runs N]
[--queries N]`` from the repository root.
"""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

import pandas as pd

from study.experiment import load_experiment
from study.experiment.expand import expand
from study.run.unit_benchmark import run_unit

# In the experiment's order: A* before the hybrid, the identical search without the spline after.
CONFIGS = ("astar", "improved-hybrid-astar", "hybrid-no-smoothing")
PAIRS = (
    ("improved-hybrid-astar", "hybrid-no-smoothing"),
    ("improved-hybrid-astar", "astar"),
    ("hybrid-no-smoothing", "astar"),
)


def runs_table(runs: int, queries: int | None) -> pd.DataFrame:
    """The paper experiment's rows for :data:`CONFIGS`, ``runs`` runs per configuration."""
    units = expand(load_experiment("paper"), planners=list(CONFIGS), runs=runs, max_queries=queries)
    rows = [row for unit in units for row in run_unit(unit).rows]
    return pd.DataFrame(rows)


def summary(table: pd.DataFrame) -> pd.DataFrame:
    """Per map and pair: the median over queries of each query's ratio of median times."""
    medians = table.groupby(["map", "query_id", "planner_config"])[
        ["search_time_s", "search_time_in_run_s"]
    ].median()
    out = []
    for a, b in PAIRS:
        ratio = medians.xs(a, level="planner_config") / medians.xs(b, level="planner_config")
        per_map = ratio.groupby("map").median()
        for map_name, row in per_map.iterrows():
            out.append(
                {
                    "map": map_name,
                    "pair": f"{a} / {b}",
                    "queries": int(ratio.loc[map_name].shape[0]),
                    "search time": row["search_time_s"],
                    "search time in run": row["search_time_in_run_s"],
                }
            )
    return pd.DataFrame(out)


def warm_up_and_floor(table: pd.DataFrame) -> pd.DataFrame:
    """Per map and configuration: the warm-up over the median run, and the floor in ms."""
    per_query = table.groupby(["map", "query_id", "planner_config"]).agg(
        warm_up=("warm_up_search_time_s", "first"),
        median=("search_time_s", "median"),
        floor=("floor_search_time_s", "median"),
    )
    per_query["warm-up / median"] = per_query["warm_up"] / per_query["median"]
    grouped = per_query.groupby(["map", "planner_config"])
    return pd.DataFrame(
        {
            "warm-up / median": grouped["warm-up / median"].median(),
            "search ms": 1e3 * grouped["median"].median(),
            "one-step floor ms": 1e3 * grouped["floor"].median(),
        }
    ).reset_index()


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks.search_isolation", description=__doc__.split("\n")[0]
    )
    parser.add_argument("--runs", type=int, default=7, help="runs per configuration and query")
    parser.add_argument("--queries", type=int, default=None, help="queries per map (all)")
    args = parser.parse_args(argv)
    if args.runs < 1:
        parser.error("--runs must be at least 1")
    table = runs_table(args.runs, args.queries)
    print("Median per-query ratio of median search times:\n")
    print(summary(table).to_string(index=False, float_format="%.3f"))
    print("\nWarm-up search and one-step floor:\n")
    print(warm_up_and_floor(table).to_string(index=False, float_format="%.3f"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
