"""Speed of our ``astar`` and ``jps`` against the peer libraries, side by side in one run.

For every map, a fixed sample of its Moving AI scenarios (evenly spaced through the file, so
every length bucket is represented) is solved by every solver; each query is timed as the best
of ``--repeat`` calls, with the garbage collector paused as :mod:`timeit` does, and the solvers
take turns query by query so that machine load hits them alike. Setup (loading, building a
peer's graph, compiling our kernels) is never timed. The pure-Python ``pathfinding`` answers
only the first ``--slow-queries`` of the sample, and every ratio is taken over the queries both
solvers answered.

Columns: the median query time, the median expansions (where the library reports them), the
median path length under our movement model (√2 diagonals), and the share of queries whose path
is optimal under our model: a legal 8-connected path without corner cutting whose length is the
scenario's optimum within 1e-3.

Run with ``make bench`` or ``python -m benchmarks.peer_speed`` from the repository root.
"""

from __future__ import annotations

import argparse
import gc
import math
import statistics
import sys
import time
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

import maps
import planners
from benchmarks.peers import PEERS, Solver, ours

MAPS_512 = ("maze512-1-0", "random512-10-0", "8room_000")
MAPS_MID = (
    "arena",
    "den312d",
    "ht_mansion_n",
    "lak303d",
    "maze-128-128-10",
    "room-64-64-8",
    "random-64-64-10",
    "warehouse-10-20-10-2-1",
)
OURS = ("astar", "jps")
SLOW = {"pathfinding"}
LENGTH_TOLERANCE = 1e-3


@dataclass(frozen=True)
class Row:
    """One solver on one query."""

    map: str
    solver: str
    query: int
    time_s: float
    expansions: int | None
    length: float
    optimal: bool


def sample(scenarios: Sequence[maps.Scenario], n: int) -> list[maps.Scenario]:
    """``n`` scenarios evenly spaced through the file (which is ordered by bucket)."""
    if n >= len(scenarios):
        return list(scenarios)
    picks = np.linspace(0, len(scenarios) - 1, n).round().astype(int)
    return [scenarios[i] for i in picks]


def _timed(solver: Solver, start, goal, repeat: int):
    best = math.inf
    for _ in range(repeat):
        gc.disable()
        try:
            t0 = time.perf_counter()
            answer = solver.run(start, goal)
            best = min(best, time.perf_counter() - t0)
        finally:
            gc.enable()
        path, expansions = solver.read(answer)
    return best, path, expansions


def _judge(grid, path: np.ndarray, scenario: maps.Scenario) -> tuple[float, bool]:
    """Length under our model (√2 diagonals, any step of at most one cell) and optimality."""
    if len(path) == 0:
        return math.inf, False
    steps = np.abs(np.diff(path, axis=0))
    length = float(np.sum(np.where(steps.sum(axis=1) == 2, math.sqrt(2.0), 1.0)))
    try:
        planners.validate_path(
            grid, [tuple(c) for c in path.tolist()], start=scenario.start, goal=scenario.goal
        )
    except planners.PathValidationError:
        return length, False
    return length, abs(length - scenario.optimal_length) <= LENGTH_TOLERANCE


def run_map(name: str, peers: Sequence[str], n_queries: int, n_slow: int, repeat: int) -> list[Row]:
    """Time every solver on a sample of map ``name``'s scenarios."""
    grid = maps.load(name)
    entry = maps.entry(name)
    queries = sample(maps.load_scenarios(entry.scenario_path, grid), n_queries)
    solvers = [ours(p)(grid) for p in OURS] + [PEERS[p](grid) for p in peers]
    slow_picks = set(np.linspace(0, len(queries) - 1, min(n_slow, len(queries))).round())
    rows = []
    for i, scenario in enumerate(queries):
        for solver in solvers:
            if solver.name in SLOW and i not in slow_picks:
                continue
            reps = 1 if solver.name in SLOW else repeat
            t, path, expansions = _timed(solver, scenario.start, scenario.goal, reps)
            length, optimal = _judge(grid, path, scenario)
            rows.append(Row(name, solver.name, i, t, expansions, length, optimal))
    return rows


def _median(values) -> float:
    values = list(values)
    return statistics.median(values) if values else math.nan


def speed_ratio(rows: Sequence[Row], slower: str, faster: str) -> float:
    """Median time of ``slower`` over median time of ``faster``, on the queries both ran."""
    a = {r.query: r.time_s for r in rows if r.solver == slower}
    b = {r.query: r.time_s for r in rows if r.solver == faster}
    common = sorted(a.keys() & b.keys())
    return _median(a[q] for q in common) / _median(b[q] for q in common)


def summary_table(rows: Sequence[Row]) -> list[str]:
    """Markdown: one line per map and solver."""
    lines = [
        "| map | solver | queries | median ms | median expansions | median length | optimal |",
        "|---|---|---:|---:|---:|---:|---:|",
    ]
    for name in dict.fromkeys(r.map for r in rows):
        for solver in dict.fromkeys(r.solver for r in rows if r.map == name):
            sel = [r for r in rows if r.map == name and r.solver == solver]
            exp = [r.expansions for r in sel if r.expansions is not None]
            lines.append(
                f"| {name} | {solver} | {len(sel)} | {_median(r.time_s for r in sel) * 1e3:.3f} | "
                f"{f'{_median(exp):.0f}' if exp else '—'} | "
                f"{_median(r.length for r in sel):.2f} | "
                f"{100 * sum(r.optimal for r in sel) / len(sel):.0f} % |"
            )
    return lines


def ratio_table(rows: Sequence[Row], peers: Sequence[str]) -> list[str]:
    """Markdown: how many times faster our planners are than each peer (peer time / ours)."""
    head = " | ".join(f"{p} / {o}" for o in OURS for p in peers)
    lines = [f"| map | {head} |", "|---|" + "---:|" * (len(OURS) * len(peers))]
    for name in dict.fromkeys(r.map for r in rows):
        sel = [r for r in rows if r.map == name]
        cells = [f"{speed_ratio(sel, p, f'ours {o}'):.2f}" for o in OURS for p in peers]
        lines.append(f"| {name} | " + " | ".join(cells) + " |")
    return lines


def target_checks(rows: Sequence[Row]) -> list[tuple[str, float, bool]]:
    """The issue's speed targets on the 512 × 512 maps: ``(target, measured, met)``."""
    checks = []
    for name in MAPS_512:
        sel = [r for r in rows if r.map == name]
        solvers = {r.solver for r in sel}
        if "ours astar" not in solvers:
            continue
        if "tcod" in solvers:
            v = speed_ratio(sel, "tcod", "ours astar")
            checks.append((f"{name}: astar ≥ 2× faster than tcod", v, v >= 2))
        if "pathfinding" in solvers:
            v = speed_ratio(sel, "pathfinding", "ours astar")
            checks.append((f"{name}: astar ≥ 25× faster than pathfinding", v, v >= 25))
        if "pyastar2d" in solvers:
            v = speed_ratio(sel, "ours astar", "pyastar2d")
            checks.append((f"{name}: astar time ≤ 3× pyastar2d's", v, v <= 3))
            v = speed_ratio(sel, "ours jps", "pyastar2d")
            limit = 1.5 if name.startswith("random") else 1.0
            met = v <= limit if limit > 1 else v < 1
            word = "≤ 1.5×" if limit > 1 else "<"
            checks.append((f"{name}: jps time {word} pyastar2d's", v, met))
        share = [r.optimal for r in sel if r.solver == "ours jps"]
        checks.append((f"{name}: jps paths optimal", sum(share) / len(share), all(share)))
    return checks


def report(rows: Sequence[Row], peers: Sequence[str], compile_s: float) -> str:
    """The whole benchmark report as markdown."""
    lines = [
        f"Our kernels: warm-up (compile or load from cache) {compile_s:.2f} s, not timed below.",
        "Times are the median over the queries of the best of the timed calls of each query;",
        "pathfinding answers fewer queries, so its medians are over those only.",
        "",
        *summary_table(rows),
        "",
    ]
    if peers:
        lines += [
            "How many times faster ours is than each peer (peer's median time / ours, on the",
            "queries both answered; below 1, the peer is faster):",
            "",
            *ratio_table(rows, peers),
            "",
        ]
    lines += ["Targets (512 × 512 maps):", ""]
    for target, value, met in target_checks(rows):
        lines.append(f"- {'met' if met else 'NOT met'}: {target} (measured {value:.2f})")
    return "\n".join(lines)


def positive_int(text: str) -> int:
    """An argparse type: a whole number of at least 1."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} must be at least 1")
    return value


def build_parser(parser: argparse.ArgumentParser | None = None) -> argparse.ArgumentParser:
    """The benchmark's options."""
    parser = parser or argparse.ArgumentParser(prog="python -m benchmarks.peer_speed")
    parser.add_argument(
        "--maps", nargs="+", default=[*MAPS_512, *MAPS_MID], help="catalogue map names"
    )
    parser.add_argument(
        "--peers", nargs="*", default=list(PEERS), choices=list(PEERS), help="peer libraries"
    )
    parser.add_argument("--queries", type=positive_int, default=40, help="scenarios per map")
    parser.add_argument(
        "--slow-queries",
        type=positive_int,
        default=5,
        help="of those, how many pathfinding answers",
    )
    parser.add_argument(
        "--repeat", type=positive_int, default=5, help="timed calls per query (best)"
    )
    parser.add_argument("--out", help="also write the report (markdown) to this file")
    return parser


def run(args: argparse.Namespace) -> int:
    """Run the benchmark with parsed options; prints the report.

    Raises
    ------
    ValueError
        If a map is not in the catalogue or has no Moving AI scenario file.
    """
    for name in args.maps:
        scenarios = maps.entry(name).scenario_path if name in maps.catalog_names() else None
        if scenarios is None or scenarios.suffix != ".scen":
            with_scenarios = [e.name for e in maps.catalog() if e.family == "movingai"]
            raise ValueError(
                f"--maps {name!r}: the benchmark needs a Moving AI map with scenarios; "
                f"choose from {', '.join(with_scenarios)}"
            )
    compile_s = planners.warm_up(OURS)
    rows: list[Row] = []
    for name in args.maps:
        print(f"timing {name} ...", file=sys.stderr, flush=True)
        rows += run_map(name, args.peers, args.queries, args.slow_queries, args.repeat)
    text = report(rows, args.peers, compile_s)
    print(text)
    if args.out:
        with open(args.out, "w", encoding="utf-8") as fh:
            fh.write(text + "\n")
    return 0


def main(argv: list[str] | None = None) -> int:
    """``python -m benchmarks.peer_speed``: a user's mistake is one line and status 2."""
    args = build_parser().parse_args(argv)
    try:
        return run(args)
    except ValueError as exc:
        print(f"peer_speed: error: {exc}", file=sys.stderr)
    except ImportError as exc:
        print(
            f"peer_speed: error: a peer library is missing ({exc.name}); install the 'bench' extra",
            file=sys.stderr,
        )
    return 2


if __name__ == "__main__":
    sys.exit(main())
