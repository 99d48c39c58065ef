"""Any-angle against the grid: Theta* and Lazy Theta* beside A* on the Moving AI scenarios.

For every shipped Moving AI map with a ``.scen`` file, ``--queries`` scenarios evenly spaced
through the file (so every length bucket is represented) are solved by ``astar``,
``theta-star`` and ``lazy-theta-star``, taking turns query by query and repeat by repeat (each
repeat in a rotated order), so that machine load hits them alike. Every path is checked
exactly (:func:`planners.validate_path`, :func:`planners.validate_polyline`) and A*'s length
must be the file's optimum.

Reported per map and planner: the median, smallest and largest ratio of the path's length to
the file's 8-connected optimum (no corner cutting, the ``"8"`` model), how many queries were
longer than that optimum (beyond the files' rounding to 6 significant digits), and the median
over queries of the best-of-repeats search time (``SearchResult.time_s``, the search alone)
with its ratio to A*'s.

Run with ``python -m benchmarks.any_angle`` from the repository root.
"""

from __future__ import annotations

import argparse
import statistics

import numpy as np

import maps
import planners

PLANNERS = ("astar", "theta-star", "lazy-theta-star")


def evenly_spaced(scenarios: list, n: int) -> list:
    """``n`` scenarios at even steps through the file (all of them if there are fewer)."""
    if len(scenarios) <= n:
        return scenarios
    return [scenarios[int(i)] for i in np.linspace(0, len(scenarios) - 1, n)]


def measure(grid, scenarios: list, repeats: int) -> dict[str, dict[str, list[float]]]:
    """Per planner: each query's length ratio to the optimum and best search time."""
    out = {p: {"ratio": [], "time": []} for p in PLANNERS}
    for sc in scenarios:
        best = dict.fromkeys(PLANNERS, float("inf"))
        lengths = {}
        for r in range(repeats):
            for name in PLANNERS[r % len(PLANNERS) :] + PLANNERS[: r % len(PLANNERS)]:
                result = planners.solve(name, grid, sc.start, sc.goal)
                best[name] = min(best[name], result.time_s)
                lengths[name] = result
        for name, result in lengths.items():
            if planners.PLANNERS[name].any_angle:
                length = planners.validate_polyline(
                    grid, result.path, start=sc.start, goal=sc.goal, cost=result.cost
                )
            else:
                length = planners.validate_path(
                    grid, result.path, start=sc.start, goal=sc.goal, cost=result.cost
                )
                if abs(length - sc.optimal_length) > max(1e-3, 1e-5 * sc.optimal_length):
                    raise SystemExit(f"{grid.name} {sc.name}: A* {length} != {sc.optimal_length}")
            out[name]["ratio"].append(length / sc.optimal_length)
            out[name]["time"].append(best[name])
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--queries", type=int, default=20, help="scenarios per map")
    parser.add_argument("--repeats", type=int, default=3, help="timed calls per query")
    args = parser.parse_args(argv)
    warm = planners.warm_up(PLANNERS)
    print(f"warm-up (compile or load) {warm:.2f} s, not timed below")
    print(f"{args.queries} scenarios per map, best of {args.repeats} calls, interleaved\n")
    print("| map | planner | queries | median ratio | min ratio | max ratio | > optimum "
          "| median ms | time / A* |")  # fmt: skip
    print("|---|---|---:|---:|---:|---:|---:|---:|---:|")
    all_ratios = {p: [] for p in PLANNERS}
    for entry in maps.catalog():
        if entry.family != "movingai" or not entry.scenario_path:
            continue
        grid = maps.load(entry.name)
        scenarios = [
            sc
            for sc in maps.load_scenarios(entry.scenario_path, grid)
            if sc.optimal_length and sc.optimal_length > 0
        ]
        scenarios = evenly_spaced(scenarios, args.queries)
        out = measure(grid, scenarios, args.repeats)
        astar_ms = statistics.median(out["astar"]["time"]) * 1e3
        for name in PLANNERS:
            ratios, ms = out[name]["ratio"], statistics.median(out[name]["time"]) * 1e3
            all_ratios[name] += ratios
            # The files round the optimum to 6 significant digits: longer means beyond that.
            longer = sum(r > 1 + 1e-5 for r in ratios)
            print(
                f"| {entry.name} | {name} | {len(ratios)} | {statistics.median(ratios):.4f} "
                f"| {min(ratios):.4f} | {max(ratios):.4f} | {longer} | {ms:.3f} "
                f"| {ms / astar_ms:.2f} |"
            )
    print()
    for name in PLANNERS[1:]:
        ratios = all_ratios[name]
        print(
            f"{name}: {len(ratios)} queries, median ratio to the 8-connected optimum "
            f"{statistics.median(ratios):.4f}, mean {statistics.fmean(ratios):.4f}, "
            f"max {max(ratios):.4f}"
        )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
