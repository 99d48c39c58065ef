"""The paper's Table II on our reconstructions of its maps: traditional A* against the improved
hybrid A* and every ablation between them, side by side in one run.

For each paper map and its query, every configuration's search is timed ``--repeat`` times as the
study times it (:func:`study.run.search_timing.time_searches`: a block of its own per
configuration, 5 ms of untimed searches and then the timed ones, nothing but searches
between the clocks), and solved ``--repeat`` times more for its smoothing;
the table gives the median search time (the search alone), the median one-step search on the
same map (the per-call floor under every query's time), the median smoothing time, the
expansions (the paper's "number of search nodes", both directions counted),
the cell path's length, the smoothed curve's length where there is one, and the minimum
clearance of the final path. The paper's own values stand beside them.

Run with ``python -m benchmarks.paper_maps`` from the repository root.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
from collections.abc import Sequence

import numpy as np

import maps
import planners
from study.metrics import path_metrics
from study.paper import TABLE_II
from study.run.search_timing import time_searches

# name -> (planner, parameters); the ablations switch the hybrid's components one at a time.
# The paper's method smooths with the paper's spline (the planner's own default is ours).
PAPER = {"smoother": "paper"}
CONFIGS: dict[str, tuple[str, dict]] = {
    "astar (traditional)": ("astar", {}),
    "safe-astar": ("safe-astar", {}),
    "bidirectional-astar": ("bidirectional-astar", {}),
    "jps": ("jps", {}),
    "bidirectional-jps": ("bidirectional-jps", {"stop": "first-meeting"}),
    "hybrid without safety": ("improved-hybrid-astar", {"safety": False, **PAPER}),
    "hybrid without smoothing": ("improved-hybrid-astar", {"smooth": False}),
    "hybrid without JPS": ("improved-hybrid-astar", {"jps": False, **PAPER}),
    "hybrid without bidirectional": ("improved-hybrid-astar", {"bidirectional": False, **PAPER}),
    "improved-hybrid-astar (paper)": ("improved-hybrid-astar", PAPER),
    "hybrid, meeting-bound stop": ("improved-hybrid-astar", {"stop": "optimal", **PAPER}),
    "hybrid, reject rule": ("improved-hybrid-astar", {"safety_rule": "reject", **PAPER}),
    "hybrid, spline without clearance repair": (
        "improved-hybrid-astar",
        {"keep_clearance": False, **PAPER},
    ),
    "hybrid, shortcut-arcs smoother": ("improved-hybrid-astar", {"smoother": "shortcut-arcs"}),
}


def run(repeat: int) -> list[dict]:
    """Every configuration on every paper map; one dict per (map, configuration)."""
    planners.warm_up()
    rows = []
    for paper in TABLE_II:
        grid = maps.load(paper.map_name)
        (query,) = maps.entry(paper.map_name).queries()
        searches = time_searches(
            CONFIGS, grid, query.start, query.goal, runs=repeat, time_limit_s=math.inf, seed=1
        )
        smooth_times: dict[str, list[float]] = {name: [] for name in CONFIGS}
        results = {}
        for _ in range(repeat):
            for name, (planner, params) in CONFIGS.items():
                result = planners.solve(planner, grid, query.start, query.goal, **params)
                smooth_times[name].append(result.smoothing_time_s)
                results[name] = result
        for name, result in results.items():
            points = result.smoothed if result.smoothed is not None else np.add(result.path, 0.5)
            metrics = path_metrics(grid, points)
            rows.append(
                {
                    "map": paper.map_name,
                    "config": name,
                    "time_ms": 1e3 * statistics.median(searches[name].runs),
                    "floor_ms": 1e3 * statistics.median(searches[name].floor),
                    "smooth_ms": 1e3 * statistics.median(smooth_times[name]),
                    "nodes": result.expansions,
                    "length": result.length_cells,
                    "smoothed_length": metrics.length_cells
                    if result.smoothed is not None
                    else None,
                    "min_clearance": metrics.min_clearance_cells,
                    "repairs": result.smoothing_repairs,
                }
            )
    return rows


def format_table(rows: list[dict]) -> str:
    """The rows as a Markdown table, the paper's Table II values in the last column."""
    paper = {r.map_name: r for r in TABLE_II}
    out = [
        "| map | configuration | search ms | one-step search ms | smoothing ms | nodes | "
        "length (cells) | smoothed length | min clearance (cells) | "
        "paper: time s / nodes / length |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---|",
    ]
    for row in rows:
        ref = paper[row["map"]]
        column = {"astar (traditional)": 0, "improved-hybrid-astar (paper)": 1}.get(row["config"])
        quoted = (
            f"{ref.time_s[column]} / {ref.nodes[column]} / {ref.length[column]}"
            if column is not None
            else ""
        )
        smoothed = "—" if row["smoothed_length"] is None else f"{row['smoothed_length']:.2f}"
        out.append(
            f"| {row['map']} | {row['config']} | {row['time_ms']:.3f} | {row['floor_ms']:.3f} | "
            f"{row['smooth_ms']:.3f} | "
            f"{row['nodes']} | {row['length']:.2f} | {smoothed} | {row['min_clearance']:.2f} | "
            f"{quoted} |"
        )
    return "\n".join(out)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m benchmarks.paper_maps", description=__doc__)
    parser.add_argument("--repeat", type=int, default=51, help="timed solves per configuration")
    args = parser.parse_args(argv)
    if args.repeat < 1:
        parser.error("--repeat must be at least 1")
    print(format_table(run(args.repeat)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
