"""The fixed cost of one :func:`planners.solve` call, beside pyastar2d's call on the same map.

On tiny empty maps (3×3, 10×10, 20×20) the search itself is a few expansions, so a call's time
is almost all fixed cost: argument checks, the problem's set-up, the engine's pooled arrays,
the kernel's dispatch and the building of the :class:`planners.SearchResult`. Two queries per
map: the one-step query ``(0, 0) → (1, 0)`` and a short one ``(0, 0) → (n - 1, n - 1)``
(the diagonal; 2 cells on 3×3).

Per map and query, every solver is called ``--calls`` times, the solvers taking turns call by
call so that machine load hits them alike; each call is timed alone with ``perf_counter``
and the garbage collector paused, as :mod:`timeit` does. Before the clocks, ``--warm-up``
calls of every solver, untimed (our kernels are compiled by then too). Printed per solver:

* ``call µs`` — the median time of the whole call;
* ``/ pyastar2d`` — that median over pyastar2d's median on the same map and query;
* ``search µs`` — the median of the result's ``time_s`` (= :meth:`planners.Search.search_time_s`,
  the expansions and the path's reconstruction, the part the study records);
* ``fixed µs`` — the median over calls of ``call − time_s``: everything but the search.

pyastar2d (C++) searches an easier graph (corner cutting, diagonals of cost 1) and returns a
bare array: it is the floor a Python call to a compiled search can reach, not a like-for-like
search. Ours: ``astar``, ``jps``, ``improved-hybrid-astar`` with ``smooth=False`` and
``bidirectional-astar``, on a :class:`maps.GridMap` (``--array`` passes the raw ndarray
instead, for which nothing per map can be cached).

Then whether each of ours meets the target of a fixed cost of at most 10 µs on the
10×10 one-step query (with pyastar2d's whole call there beside it), and where the fixed cost
goes on that query: one call of
:func:`planners.solve` taken apart into the stages ``planners.query.search.solve_at_once`` runs (the
parameters' and map's prepared entry, the cell checks and the problem, the engine, the search,
the result, the return of the engine's pooled arrays), each timed in turn, and, for
comparison, one whole call.

Run with ``python -m benchmarks.solve_overhead [--calls N] [--warm-up N] [--array]`` from the
repository root.
"""

from __future__ import annotations

import argparse
import gc
import statistics
import sys
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

import planners
from maps.grid import GridMap
from planners.grid.problem import check_cell, pose
from planners.kernels.state import release_now
from planners.lookup import grid_planner_spec
from planners.query.prepared import prepared
from planners.query.route import build_result, counts, found_path

SIZES = (3, 10, 20)
OURS: dict[str, dict[str, Any]] = {
    "astar": {},
    "jps": {},
    "improved-hybrid-astar": {"smooth": False},
    "bidirectional-astar": {},
}
PEER = "pyastar2d"
# The target for the part of a call that is not the search, and where it is read.
TARGET_FIXED_US = 10.0
TARGET_QUERY = (10, "one-step")


def queries(n: int) -> dict[str, tuple[tuple[int, int], tuple[int, int]]]:
    """The one-step and the short query on an ``n × n`` map."""
    return {"one-step": ((0, 0), (1, 0)), "diagonal": ((0, 0), (n - 1, n - 1))}


def callers(
    grid: GridMap | np.ndarray, start: tuple[int, int], goal: tuple[int, int]
) -> dict[str, Callable[[], Any]]:
    """One argument-free call per solver; ours return a SearchResult."""
    import pyastar2d  # the optional 'bench' extra; main() checks that it is there

    occupancy = grid.occupancy if isinstance(grid, GridMap) else grid
    weights = np.where(occupancy, np.inf, 1.0).astype(np.float32)
    rc_start, rc_goal = (start[1], start[0]), (goal[1], goal[0])
    calls: dict[str, Callable[[], Any]] = {
        PEER: lambda: pyastar2d.astar_path(weights, rc_start, rc_goal, allow_diagonal=True)
    }
    for name, params in OURS.items():
        calls[name] = lambda name=name, params=params: planners.solve(
            name, grid, start, goal, **params
        )
    return calls


def measure(calls: dict[str, Callable[[], Any]], n_calls: int, n_warm: int) -> dict[str, dict]:
    """Per solver: call times and (ours) search times, solvers interleaved call by call."""
    for _ in range(n_warm):
        for call in calls.values():
            call()
    times: dict[str, list[float]] = {name: [] for name in calls}
    searches: dict[str, list[float]] = {name: [] for name in calls}
    clock = time.perf_counter
    for _ in range(n_calls):
        for name, call in calls.items():
            gc.disable()
            try:
                t0 = clock()
                answer = call()
                elapsed = clock() - t0
            finally:
                gc.enable()
            times[name].append(elapsed)
            if name != PEER:
                searches[name].append(answer.time_s)
    return {
        name: {
            "call": statistics.median(times[name]),
            "search": statistics.median(searches[name]) if searches[name] else None,
            "fixed": (
                statistics.median(t - s for t, s in zip(times[name], searches[name], strict=True))
                if searches[name]
                else None
            ),
        }
        for name in calls
    }


def stages(
    planner: str, params: dict[str, Any], grid: GridMap | np.ndarray, n_calls: int, n_warm: int
) -> dict[str, float]:
    """Median seconds of each stage of one :func:`planners.solve` call, taken apart as
    ``planners.query.search.solve_at_once`` runs it (its private helpers, called in its order)."""
    start, goal = queries(10)["one-step"]
    clock = time.perf_counter
    times: dict[str, list[float]] = {}

    def one_call() -> list[tuple[str, float]]:
        t0 = clock()
        spec = grid_planner_spec(planner)
        prep = prepared(spec, grid, params)
        t1 = clock()
        s = check_cell("start", start, prep.occupancy, prep.name)
        g = check_cell("goal", goal, prep.occupancy, prep.name)
        problem = pose(prep.template, s, g)
        t2 = clock()
        engine = prep.config.new_engine(problem)
        t3 = clock()
        status = int(engine.advance(2**62))
        route = engine.route()
        t4 = clock()
        found = found_path(spec, problem, route)
        expansions, generated = counts(engine.counters)
        result = build_result(
            spec, prep.config.params, prep.config.optimal, s, g, status, found,
            expansions, generated, t4 - t3,
        )  # fmt: skip
        t5 = clock()
        release_now(engine)
        t6 = clock()
        planners.solve(planner, grid, start, goal, **params)
        t7 = clock()
        if not result.solved:  # kept alive to here, as a call's result is
            raise SystemExit(f"{planner} found no path: nothing to time")
        return [
            ("parameters and map: grid_planner_spec, prepared", t1 - t0),
            ("two cell checks and the problem (pose)", t2 - t1),
            ("the engine (its pooled arrays)", t3 - t2),
            ("search: advance and route (time_s)", t4 - t3),
            ("result: path arrays, counters, SearchResult", t5 - t4),
            ("returning the engine's arrays to the pool", t6 - t5),
            ("the whole solve() call, for comparison", t7 - t6),
        ]

    for i in range(n_warm + n_calls):
        gc.disable()
        try:
            row = one_call()
        finally:
            gc.enable()
        if i >= n_warm:
            for label, value in row:
                times.setdefault(label, []).append(value)
    return {label: statistics.median(values) for label, values in times.items()}


def check(calls: dict[str, Callable[[], Any]]) -> None:
    """Every solver of ours finds a path (a benchmark of failures would time nothing)."""
    for name, call in calls.items():
        if name != PEER and not call().solved:
            raise SystemExit(f"{name} found no path: nothing to time")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=3000, help="timed calls per solver")
    parser.add_argument("--warm-up", type=int, default=200, help="untimed calls per solver first")
    parser.add_argument("--array", action="store_true", help="pass a raw ndarray, not a GridMap")
    args = parser.parse_args(argv)
    if args.calls < 1 or args.warm_up < 1:
        parser.error("--calls and --warm-up must be at least 1")
    try:
        import pyastar2d  # noqa: F401
    except ImportError:
        parser.error("pyastar2d is not installed: pip install -e '.[bench]'")
    t0 = time.perf_counter()
    planners.warm_up(list(OURS))
    print(f"kernels compiled or loaded in {time.perf_counter() - t0:.2f} s (not timed below)")
    kind = "raw ndarray" if args.array else "GridMap"
    print(
        f"{kind} input; medians over {args.calls} calls per solver, interleaved, "
        f"after {args.warm_up} untimed warm-up calls each\n"
    )
    print("| map | query | solver | call µs | / pyastar2d | search µs | fixed µs |")
    print("|---|---|---|---:|---:|---:|---:|")
    target: dict[str, dict] = {}
    for n in SIZES:
        occupancy = np.zeros((n, n), dtype=bool)
        grid: GridMap | np.ndarray = (
            occupancy if args.array else GridMap(occupancy, name=f"{n}x{n}")
        )
        for label, (start, goal) in queries(n).items():
            calls = callers(grid, start, goal)
            check(calls)
            stats = measure(calls, args.calls, args.warm_up)
            if (n, label) == TARGET_QUERY:
                target = stats
            peer = stats[PEER]["call"]
            for name, s in stats.items():
                search = "—" if s["search"] is None else f"{1e6 * s['search']:.1f}"
                fixed = "—" if s["fixed"] is None else f"{1e6 * s['fixed']:.1f}"
                print(
                    f"| {n}x{n} | {label} | {name} | {1e6 * s['call']:.1f} | "
                    f"{s['call'] / peer:.2f} | {search} | {fixed} |"
                )
            sys.stdout.flush()
    print(
        f"\nTarget: fixed cost ≤ {TARGET_FIXED_US:g} µs on the {TARGET_QUERY[0]}x"
        f"{TARGET_QUERY[0]} {TARGET_QUERY[1]} query; pyastar2d's whole call there "
        f"{1e6 * target[PEER]['call']:.1f} µs"
    )
    for name in OURS:
        fixed = 1e6 * target[name]["fixed"]
        verdict = "met" if fixed <= TARGET_FIXED_US else "NOT met"
        print(f"- {verdict}: {name} (measured {fixed:.1f} µs)")
    print("\nWhere a call's time goes: 10x10 one-step query, medians of each stage (µs)\n")
    names = list(OURS)
    grid = np.zeros((10, 10), dtype=bool)
    grid = grid if args.array else GridMap(grid, name="10x10")
    table = {name: stages(name, OURS[name], grid, args.calls, args.warm_up) for name in names}
    print("| stage | " + " | ".join(names) + " |")
    print("|---|" + "---:|" * len(names))
    for label in table[names[0]]:
        cells = " | ".join(f"{1e6 * table[name][label]:.1f}" for name in names)
        print(f"| {label} | {cells} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
