"""What :func:`planners.solve_many` costs beside its searches, and beside a loop of ``solve``.

Two query sets, as the target of :func:`planners.solve_many` names them: ``--queries`` (200)
Moving AI scenarios of a 512 × 512 map (``--map``, default ``random512-10-0``), evenly spaced
through its ``.scen`` file so that every length bucket is represented, and as many one-step
queries on ``paper-10x10`` — seeded random free cells, each with a free right-hand neighbour as
its goal (the search is then almost nothing: the call's fixed cost is what is measured).

Per map and planner, each way of running all the queries is timed ``--repeats`` times, the
ways taking turns repeat by repeat, each run with the garbage collector paused; a figure is
the median over the repeats:

* ``batch ms`` — one whole ``solve_many`` call; ``Σ time_s ms`` — the sum of its per-query
  ``time_s`` (the searches alone); ``batch / Σ`` — their ratio, whose target is at most 1.5;
* ``+paths ms`` — the whole call with ``return_paths=True``;
* ``loop ms`` — a Python loop of ``planners.solve`` over the same queries, and ``loop / batch``;
* ``loop Σ time_s ms`` — the sum of the loop's own ``time_s`` (what ``solve`` reports), and
  ``batch / loop Σ`` — the batch's whole call over that.

Warm-up is explicit: before any clock, every way runs once per map and planner, untimed (the
kernels and the batch loops are compiled or loaded from numba's cache, the per-map tables made);
its seconds are printed. Every query's cost, solved flag and expansions from ``solve_many``
must equal those of ``solve``, else the run stops.

Run with ``python -m benchmarks.solve_many [--map NAME] [--planners A,B] [--queries N]
[--repeats N]`` from the repository root.
"""

from __future__ import annotations

import argparse
import gc
import statistics
import sys
import time
from collections.abc import Callable, Sequence

import numpy as np

import maps
import planners
from benchmarks.peer_speed import positive_int, sample
from maps.grid import GridMap

# The grid planners the loops run (the Nav2 planners and safety_rule="reject" go through
# solve()'s code one query at a time, so there is nothing to measure for them).
PLANNERS = (
    "astar",
    "jps",
    "jps-plus",
    "bidirectional-astar",
    "bidirectional-jps",
    "safe-astar",
    "improved-hybrid-astar",
    "theta-star",
    "lazy-theta-star",
)
TARGET = 1.5  # the whole call over the searches' summed time_s
ONE_STEP_MAP = "paper-10x10"
SEED = 20261222

Queries = tuple[np.ndarray, np.ndarray]


def scenario_queries(name: str, n: int) -> tuple[GridMap, Queries]:
    """``n`` scenarios of Moving AI map ``name``, evenly spaced through its file."""
    grid = maps.load(name)
    path = maps.entry(name).scenario_path
    if path is None or path.suffix != ".scen":
        raise SystemExit(f"--map {name!r} has no Moving AI scenario file")
    picked = sample(maps.load_scenarios(path, grid), n)
    return grid, (np.array([s.start for s in picked]), np.array([s.goal for s in picked]))


def one_step_queries(n: int) -> tuple[GridMap, Queries]:
    """``n`` seeded random one-step queries ``(x, y) → (x + 1, y)`` between free cells."""
    grid = maps.load(ONE_STEP_MAP)
    free = ~grid.occupancy
    ys, xs = np.nonzero(free[:, :-1] & free[:, 1:])
    picks = np.random.default_rng(SEED).integers(0, xs.size, n)
    starts = np.column_stack([xs[picks], ys[picks]])
    return grid, (starts, starts + np.array([1, 0]))


def _timed(run: Callable[[], object]) -> tuple[float, object]:
    gc.disable()
    try:
        t0 = time.perf_counter()
        answer = run()
        return time.perf_counter() - t0, answer
    finally:
        gc.enable()


def measure(planner: str, grid: GridMap, queries: Queries, repeats: int) -> dict[str, float]:
    """Median seconds of each way of running ``queries`` with ``planner``, and the warm-up."""
    starts, goals = queries
    cells = [(tuple(s), tuple(g)) for s, g in zip(starts.tolist(), goals.tolist(), strict=True)]

    def loop() -> list[planners.SearchResult]:
        return [planners.solve(planner, grid, s, g) for s, g in cells]

    ways: dict[str, Callable[[], object]] = {
        "batch": lambda: planners.solve_many(planner, grid, starts, goals),
        "paths": lambda: planners.solve_many(planner, grid, starts, goals, return_paths=True),
        "loop": loop,
    }
    t0 = time.perf_counter()
    first = {name: way() for name, way in ways.items()}
    warm_s = time.perf_counter() - t0
    check(planner, first["batch"], first["loop"])
    times: dict[str, list[float]] = {name: [] for name in ways}
    sums: dict[str, list[float]] = {"batch": [], "loop": []}
    for _ in range(repeats):
        for name, way in ways.items():
            elapsed, answer = _timed(way)
            times[name].append(elapsed)
            if name == "batch":
                sums[name].append(float(answer.time_s.sum()))
            elif name == "loop":
                sums[name].append(sum(r.time_s for r in answer))
    out = {name: statistics.median(values) for name, values in times.items()}
    out.update({f"{name} sum": statistics.median(values) for name, values in sums.items()})
    out["ratio"] = statistics.median(
        t / s for t, s in zip(times["batch"], sums["batch"], strict=True)
    )
    out["warm-up"] = warm_s
    return out


def check(planner: str, batch: planners.BatchResult, loop: list[planners.SearchResult]) -> None:
    """Every query's cost, solved flag and expansions agree between the two ways."""
    for i, r in enumerate(loop):
        same = (
            batch.solved[i] == r.solved
            and batch.expansions[i] == r.expansions
            and (batch.cost[i] == r.cost or not r.solved)
        )
        if not same:
            raise SystemExit(
                f"{planner}, query {i}: solve_many gave cost {batch.cost[i]}, expansions "
                f"{batch.expansions[i]}; solve gave {r.cost}, {r.expansions}"
            )


def table(rows: list[tuple[str, str, dict[str, float]]]) -> list[str]:
    """The report's Markdown table."""
    lines = [
        "| map | planner | batch ms | Σ time_s ms | batch / Σ | +paths ms | loop ms | "
        "loop / batch | loop Σ time_s ms | batch / loop Σ |",
        "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for map_name, planner, m in rows:
        ms = {k: v * 1e3 for k, v in m.items()}
        lines.append(
            f"| {map_name} | {planner} | {ms['batch']:.3f} | {ms['batch sum']:.3f} | "
            f"{m['ratio']:.2f} | {ms['paths']:.3f} | {ms['loop']:.3f} | "
            f"{m['loop'] / m['batch']:.1f} | {ms['loop sum']:.3f} | "
            f"{m['batch'] / m['loop sum']:.2f} |"
        )
    return lines


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--map", default="random512-10-0", help="a 512 x 512 Moving AI map")
    parser.add_argument(
        "--planners", default=",".join(PLANNERS), help="comma-separated registry names"
    )
    parser.add_argument("--queries", type=positive_int, default=200, help="queries per map")
    parser.add_argument("--repeats", type=positive_int, default=5, help="timed runs per way")
    args = parser.parse_args(argv)
    names = [registry_name for registry_name in args.planners.split(",") if registry_name]
    for name in names:
        if name not in planners.PLANNERS:
            parser.error(f"unknown planner {name!r}; valid: {', '.join(planners.PLANNERS)}")
    sets = {
        args.map: scenario_queries(args.map, args.queries),
        ONE_STEP_MAP: one_step_queries(args.queries),
    }
    rows = []
    warm = []
    for map_name, (grid, queries) in sets.items():
        for name in names:
            m = measure(name, grid, queries, args.repeats)
            rows.append((map_name, name, m))
            warm.append(f"{map_name} {name} {m['warm-up']:.2f} s")
    print(
        f"{args.queries} queries per map; medians over {args.repeats} repeats; warm-up "
        "(untimed, every way once): " + ", ".join(warm) + ".\n"
    )
    print("\n".join(table(rows)))
    missed = [f"{m} {p} ({r['ratio']:.2f})" for m, p, r in rows if r["ratio"] > TARGET]
    print(
        f"\nbatch / Σ time_s at most {TARGET}: "
        + ("met everywhere" if not missed else "missed by " + ", ".join(missed))
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
