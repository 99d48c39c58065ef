"""What the paper's first-meeting stop costs: path length and expansions of the bidirectional
planners against A*, on Moving AI scenarios.

For each map, ``--queries`` scenarios evenly spaced through its ``.scen`` file are solved by
``astar`` and by each bidirectional variant; the table gives the median expansions and the
largest and median excess of the path cost over A*'s optimum.

Run with ``python -m benchmarks.bidirectional_stop`` from the repository root.
"""

from __future__ import annotations

import argparse
import statistics
import sys
from collections.abc import Sequence

import maps
import planners

VARIANTS = (
    ("astar", {}),
    ("bidirectional-astar", {}),
    ("bidirectional-astar", {"potential": "balanced"}),
    ("bidirectional-astar", {"stop": "first-meeting"}),
    ("bidirectional-jps", {}),
    ("bidirectional-jps", {"stop": "first-meeting"}),
)
DEFAULT_MAPS = ("random512-10-0", "maze512-1-0", "8room_000", "den312d", "ht_mansion_n")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks.bidirectional_stop", description=__doc__
    )
    parser.add_argument("--maps", nargs="+", default=list(DEFAULT_MAPS))
    parser.add_argument("--queries", type=int, default=40)
    args = parser.parse_args(argv)
    print("| map | planner | parameters | median expansions | max excess | median excess |")
    print("|---|---|---|---:|---:|---:|")
    for name in args.maps:
        grid = maps.load(name)
        scenarios = maps.entry(name).queries(grid)
        sample = scenarios[:: max(1, len(scenarios) // args.queries)][: args.queries]
        optimum = [planners.solve("astar", grid, q.start, q.goal).cost for q in sample]
        for planner, params in VARIANTS:
            results = [planners.solve(planner, grid, q.start, q.goal, **params) for q in sample]
            excess = [
                r.cost / c - 1 if c > 0 else 0.0 for r, c in zip(results, optimum, strict=True)
            ]
            label = ", ".join(f"{k}={v}" for k, v in params.items()) or "defaults"
            print(
                f"| {name} | {planner} | {label} | "
                f"{statistics.median(r.expansions for r in results):.0f} | "
                f"{100 * max(excess):.1f} % | {100 * statistics.median(excess):.1f} % |"
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
