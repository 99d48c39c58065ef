"""JPS speed: the cell-wise scan, the block scan and JPS+ side by side, with A*'s expansions.

For every map, its long queries — the longest scenarios of its Moving AI ``.scen`` file, or for
the ROS and Open-RMF maps the longest of seeded random pairs of cells in the largest connected
region — are solved by ``jps`` with ``scan="cell"`` (the cell-wise kernel), ``jps`` (block
scans), ``jps-plus`` and ``astar``, taking turns query by query and repeat by repeat (each
repeat in its own seeded random order), so that machine load hits them alike. A query's time
is the best of its repeats of ``SearchResult.time_s`` — the search alone: no argument checks,
no result building, no per-map tables — and a map's figure is the median over its queries.
Every query's costs must agree across the four planners.

The per-map tables are built before any query and never timed; their build times are reported
beside (a fresh copy of the map's padded grid, so the cache is not what is timed).

On the hotel levels the report also counts, per query, the nodes *every* A* with this
heuristic must expand whatever its tie-breaking — those with ``g* + h < C*`` — from the
test suite's independent Dijkstra (``tests.planners.reference``): the floor that better
tie-breaking can approach but not pass.

``--baseline DIR`` also runs the ``planners`` package found in ``DIR`` (for instance the code
before a change: ``git archive <commit> planners maps | tar -x -C DIR``) in a subprocess: its
``astar`` on the same queries, for its expansions, and its ``jps``, timed in turn with ours —
the subprocess solves one query per request, so it takes its turn in the same rotation. Its
``jps`` is reported by its own ``time_s`` and by the whole ``planners.solve`` call, beside
ours measured both ways (what ``time_s`` covers may differ between the two versions: the
whole call is like with like).

By default a query's repeats go round the planners in rotation, so that every run finds the
caches as the other planners left them: *cold*, like a planner called now and then. Each
repeat takes them in a fresh order: in one order rotated by one per repeat, a planner follows
the same one in almost every repeat, and what that one leaves (a process that waited on the
other's run, a sweep of a table) moved a planner's best run by more than the differences
measured here. With
``--in-a-row`` each planner runs its repeats of a query one after the other (the first planner
rotated query by query), so that its best run is *warm*, like a planner called in a tight loop
— as benchmarks that repeat one search commonly measure. On short searches the two differ by
several times (the cold run is bound by memory latency).

``--kernel-alone`` also times, for ours, the search kernel alone: each query's search run back
to back inside one compiled loop, in batches of at least 5 ms (the search state reset between
runs, inside the loop), so that no Python call, no dispatch and no cache left cold by another
planner is in the time — what a C++ library's own benchmark of a search measures. The
baseline's kernel is not timed so (its arguments differ from version to version).

``--versus NAMES`` (with ``--baseline``) also times these registry planners of ours and of the
baseline, with their default parameters, in the same rotation, and prints per map and planner
the ratio of the baseline's time to ours (``jps`` is always timed so); their costs and
expansions must be the baseline's. ``--baseline-cache DIR`` gives the baseline's processes a
numba cache to keep (by default a temporary one: the baseline compiles its kernels each run).

The fixed cost of a ``planners.solve`` call is measured on a tiny map beside pyastar2d's call.

Run with ``python -m benchmarks.jps_speed`` from the repository root.
"""

from __future__ import annotations

import argparse
import gc
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence

import numba
import numpy as np
from scipy import ndimage

import maps
import planners
from maps.grid import GridMap
from planners.grid.movement import MODEL_8, SQRT2
from planners.grid.problem import make_problem
from planners.kernels.state import NO_OTHER, _reset, new_counters
from planners.lookup import grid_planner_spec
from planners.search.jps.plus import jump_table
from planners.search.jps.scans import event_lines, stepping_lines
from planners.search.jps.search import JPSEngine, _jps_kernel
from tests.planners.reference import distances

MAPS = (
    "rmf-hotel-L1",
    "rmf-hotel-L2",
    "rmf-hotel-L3",
    "aws-hospital",
    "aws-bookstore",
    "lak303d",
    "den312d",
    "ht_mansion_n",
    "arena",
    "maze512-1-0",
    "8room_000",
    "random512-10-0",
)
CONFIGS = (
    ("jps cell", "jps", {"scan": "cell"}),
    ("jps block", "jps", {"scan": "block"}),
    ("jps-plus", "jps-plus", {}),
    ("astar", "astar", {}),
)
FLOOR_MAPS = ("rmf-hotel-L1", "rmf-hotel-L2", "rmf-hotel-L3")
CANDIDATES_PER_QUERY = 10  # random pairs drawn per long query kept, on maps without scenarios
COST_TOLERANCE = 1e-9
Query = tuple[tuple[int, int], tuple[int, int]]


def long_queries(name: str, grid: GridMap, n: int, seed: int) -> list[Query]:
    """The ``n`` longest queries of map ``name``: from its scenario file, or random pairs."""
    entry = maps.entry(name)
    if entry.scenario_path is not None and entry.scenario_path.suffix == ".scen":
        scenarios = maps.load_scenarios(entry.scenario_path, grid)
        order = sorted(range(len(scenarios)), key=lambda i: -scenarios[i].optimal_length)
        return [(scenarios[i].start, scenarios[i].goal) for i in order[:n]]
    # Without corner cutting a diagonal needs both side cells free: 4-connected regions.
    labels, _ = ndimage.label(~grid.occupancy)
    largest = np.argmax(np.bincount(labels.ravel())[1:]) + 1
    cells = np.argwhere(labels == largest)[:, ::-1]
    rng = np.random.default_rng(seed)
    pairs = cells[rng.integers(len(cells), size=(n * CANDIDATES_PER_QUERY, 2))]
    candidates = [(tuple(map(int, a)), tuple(map(int, b))) for a, b in pairs]
    costs = [planners.solve("jps-plus", grid, s, g).cost for s, g in candidates]
    order = sorted(range(len(candidates)), key=lambda i: -costs[i])
    return [candidates[i] for i in order[:n]]


def table_build_ms(grid: GridMap) -> tuple[float, float, float]:
    """Milliseconds to build the block scans' event words of the straight and of the stepping
    scans, and the JPS+ table (``"8"``), of a fresh padded grid."""
    problem = make_problem(grid, *_any_free_pair(grid), "8")
    free = problem.free.copy()
    free.setflags(write=False)
    t0 = time.perf_counter()
    event_lines(free, problem.padded_width, MODEL_8)
    t1 = time.perf_counter()
    stepping_lines(free, problem.padded_width, MODEL_8)
    t2 = time.perf_counter()
    jump_table(free, problem.padded_width, MODEL_8)
    t3 = time.perf_counter()
    return (t1 - t0) * 1e3, (t2 - t1) * 1e3, (t3 - t2) * 1e3


def must_expand(grid: GridMap, start: tuple[int, int], goal: tuple[int, int]) -> int:
    """Nodes with ``g* + h < C*`` (octile ``h``): every A* expands them, ties or not."""
    g_star = distances(grid.occupancy, "8", start)
    h, w = grid.occupancy.shape
    dx = np.abs(np.arange(w)[None, :] - goal[0])
    dy = np.abs(np.arange(h)[:, None] - goal[1])
    octile = np.maximum(dx, dy) + (SQRT2 - 1.0) * np.minimum(dx, dy)
    best = g_star[goal[1], goal[0]]
    return int(np.count_nonzero(g_star + octile < best - 1e-9 * (1.0 + best)))


def _any_free_pair(grid: GridMap) -> Query:
    y, x = (int(v) for v in np.argwhere(~grid.occupancy)[0])
    return (x, y), (x, y)


class BaselineJPS:
    """The planners of the ``planners`` package in ``directory``, in a subprocess that solves
    one query per request: ``(time_s, whole call in s, cost, expansions)``; its numba cache in
    ``cache`` (kept) or a temporary folder."""

    def __init__(self, directory: str, cache: str | None = None) -> None:
        self._cache = tempfile.TemporaryDirectory()
        env = {
            **os.environ,
            "PYTHONPATH": os.path.abspath(directory),
            "NUMBA_CACHE_DIR": cache or self._cache.name,
        }
        self._process = subprocess.Popen(
            [sys.executable, "-c", _BASELINE_SERVER],
            stdin=subprocess.PIPE,
            stdout=subprocess.PIPE,
            text=True,
            cwd=directory,
            env=env,
        )

    def solve(
        self, name: str, start: tuple[int, int], goal: tuple[int, int], planner: str = "jps"
    ) -> list[float]:
        """Solve one query on map ``name`` with ``planner``."""
        assert self._process.stdin is not None and self._process.stdout is not None
        self._process.stdin.write(json.dumps([planner, name, start, goal]) + "\n")
        self._process.stdin.flush()
        return json.loads(self._process.stdout.readline())

    def close(self) -> None:
        """End the subprocess."""
        if self._process.stdin is not None:
            self._process.stdin.close()
        self._process.wait()
        self._cache.cleanup()


_BASELINE_SERVER = """
import gc, json, sys, time
import maps, planners
grids = {}
for line in sys.stdin:
    planner, name, s, g = json.loads(line)
    if name not in grids:  # one GridMap per map, as ours: its padded grid is made once
        grids[name] = maps.load(name)
    grid = grids[name]
    gc.disable()
    t0 = time.perf_counter()
    r = planners.solve(planner, grid, tuple(s), tuple(g))
    wall = time.perf_counter() - t0
    gc.enable()
    print(json.dumps([r.time_s, wall, r.cost, r.expansions]), flush=True)
"""
BASE_PREFIX = "baseline "  # the label of a baseline planner's runs: prefix + name
BASE_LABEL = BASE_PREFIX + "jps"
ORDER_SEED = 20261222  # of the order in which a repeat's configurations run


def run_order(n_configs: int, repeat: int, query: int, in_a_row: bool) -> list[int]:
    """The order in which a query's configurations run: by default each repeat goes round all
    of them, each repeat in its own random order (seeded by the query and the repeat), so that
    every run finds the caches as the others left them (*cold*) and a configuration's best run
    does not depend on which one always ran before it; ``in_a_row``: each configuration's
    repeats one after the other, the first configuration rotated by one per query, so that the
    best run is *warm*."""
    if in_a_row:
        return [(k + query) % n_configs for k in range(n_configs) for _ in range(repeat)]
    return [
        int(k)
        for rep in range(repeat)
        for k in np.random.default_rng((ORDER_SEED, query, rep)).permutation(n_configs)
    ]


def time_queries(
    name: str, grid: GridMap, queries: Sequence[Query], repeat: int, base: BaselineJPS | None,
    in_a_row: bool = False, versus: Sequence[str] = (),
) -> dict[str, list]:  # fmt: skip
    """Per configuration: ``(best time_s, expansions, cost, best whole call)`` of every query,
    the runs in :func:`run_order`; with ``base``, the baseline's ``jps`` and each planner of
    ``versus`` (ours and the baseline's, labelled by :data:`BASE_PREFIX`) take their turns too."""
    configs: list[tuple[str, str, dict]] = list(CONFIGS)
    if base is not None:
        configs.append((BASE_LABEL, "jps", {}))
        labels = {label for label, _, _ in configs}
        for planner in versus:
            if planner != "jps":
                ours = [] if planner in labels else [(planner, planner, {})]
                configs += [*ours, (BASE_PREFIX + planner, planner, {})]
        for label, planner, _ in configs:  # their compilation and tables, before any clock
            if label.startswith(BASE_PREFIX):
                base.solve(name, *queries[0], planner)
    for label, planner, params in configs:  # the per-map tables, before any clock
        if not label.startswith(BASE_PREFIX):
            planners.solve(planner, grid, *queries[0], **params)
    out: dict[str, list] = {label: [] for label, _, _ in configs}
    for q, (s, g) in enumerate(queries):
        best = dict.fromkeys(out, float("inf"))
        wall = dict.fromkeys(out, float("inf"))
        last: dict[str, tuple[int, float]] = {}
        for k in run_order(len(configs), repeat, q, in_a_row):
            label, planner, params = configs[k]
            if label.startswith(BASE_PREFIX):
                assert base is not None
                time_s, call_s, cost, expansions = base.solve(name, s, g, planner)
                last[label] = (expansions, cost)
            else:
                gc.disable()
                try:
                    t0 = time.perf_counter()
                    result = planners.solve(planner, grid, s, g, **params)
                    call_s = time.perf_counter() - t0
                finally:
                    gc.enable()
                time_s = result.time_s
                last[label] = (result.expansions, result.cost)
            best[label] = min(best[label], time_s)
            wall[label] = min(wall[label], call_s)
        for label in out:
            out[label].append((best[label], *last[label], wall[label]))
    return out


@numba.njit
def _kernel_runs(
    runs, fresh, free, events, table, wp, start, goal, model, hmode, bias, st, came, nodes, keys,
    gs, touched, n_touched, path, counters, no_other, prune,
):  # fmt: skip
    """``runs`` searches of one query by the JPS kernel, the state reset before each (the
    counters to ``fresh``, a new engine's)."""
    for _ in range(runs):
        _reset(st, came, touched, n_touched)
        counters[:] = fresh
        _jps_kernel(
            free, events, table, wp, start, goal, model, hmode, bias, st, came, nodes, keys, gs,
            touched, n_touched, path, counters, 2**62, no_other, prune,
        )  # fmt: skip


KERNEL_BATCH_S = 5e-3  # the least duration of a batch of the kernel-alone timing


def kernel_alone_s(grid: GridMap, query: Query, scan: str) -> tuple[float, float]:
    """Seconds per search of ``jps`` (``scan``) on ``query`` by the kernel alone, hot: the best
    of three batches of searches in one compiled loop (:func:`_kernel_runs`), each batch at
    least :data:`KERNEL_BATCH_S` long; and the search's cost, to check it against the query's."""
    engine = JPSEngine(make_problem(grid, *query, "8"), scan=scan)
    p, tab, side = engine.problem, engine.tables, engine.side
    args = (
        new_counters(0), p.free, tab.events, tab.table, p.padded_width, p.start, p.goal,
        p.moves.code, p.moves.heuristic, p.priority_bias, side.state,
        side.came, side.nodes, side.keys, side.gs, side.touched, side.n_touched, side.path,
        engine.counters, NO_OTHER, engine.prune,
    )  # fmt: skip
    _kernel_runs(1, *args)  # compiled, and the caches filled
    t0 = time.perf_counter()
    _kernel_runs(1, *args)  # one warm run sizes the batches
    runs = max(1, int(KERNEL_BATCH_S / (time.perf_counter() - t0)))
    best = float("inf")
    for _ in range(3):
        t0 = time.perf_counter()
        _kernel_runs(runs, *args)
        best = min(best, (time.perf_counter() - t0) / runs)
    return best, float(side.state["g"][p.goal])


def kernel_table(grids: dict[str, GridMap], queries: dict[str, list[Query]],
                 times: dict[str, dict[str, list]]) -> list[str]:  # fmt: skip
    """Per map, the median over its queries of the kernel alone (µs) of ``jps`` and ``jps-plus``,
    beside the median ``time_s`` of the same queries (``times``: :func:`time_queries`' rows)."""
    lines = [
        "| map | jps kernel alone µs | jps time_s µs | jps-plus kernel alone µs | "
        "jps-plus time_s µs | costs agree |",
        "|---|---:|---:|---:|---:|---|",
    ]
    for name, grid in grids.items():
        cells, agree = [], True
        for label, scan in (("jps block", "block"), ("jps-plus", "plus")):
            alone = [kernel_alone_s(grid, q, scan) for q in queries[name]]
            rows = times[name][label]
            agree = agree and all(
                abs(c - r[2]) <= COST_TOLERANCE * (1 + c)
                for (_, c), r in zip(alone, rows, strict=True)
            )
            cells += [statistics.median(t for t, _ in alone), statistics.median(r[0] for r in rows)]
        lines.append(
            f"| {name} | " + " | ".join(f"{v * 1e6:.1f}" for v in cells)
            + f" | {'yes' if agree else 'NO'} |"
        )  # fmt: skip
    return lines


_BASELINE_SCRIPT = """
import json, sys
import maps, planners
out = {}
for name, queries in json.load(sys.stdin).items():
    grid = maps.load(name)
    rows = [planners.solve("astar", grid, tuple(s), tuple(g)) for s, g in queries]
    out[name] = [[r.expansions, r.cost] for r in rows]
print(json.dumps(out))
"""


def baseline_astar(
    directory: str, queries: dict[str, list[Query]], cache: str | None = None
) -> dict[str, list]:
    """``[expansions, cost]`` of the ``astar`` of the ``planners`` package in ``directory``
    (its numba cache in ``cache``, kept, or a temporary folder)."""
    with tempfile.TemporaryDirectory() as temporary:
        env = {
            **os.environ,
            "PYTHONPATH": os.path.abspath(directory),
            "NUMBA_CACHE_DIR": cache or temporary,
        }
        done = subprocess.run(
            [sys.executable, "-c", _BASELINE_SCRIPT],
            input=json.dumps(queries),
            capture_output=True,
            text=True,
            cwd=directory,
            env=env,
            check=True,
        )
    return json.loads(done.stdout)


def fixed_cost(calls: int) -> list[str]:
    """The per-call cost of ``planners.solve`` on a tiny map, beside pyastar2d's call."""
    grid = np.zeros((8, 8), dtype=bool)
    weights = np.ones((8, 8), dtype=np.float32)
    runs = {"planners.solve('astar')": [], "its time_s": [], "pyastar2d.astar_path": []}
    try:
        import pyastar2d
    except ImportError:
        pyastar2d = None
    for _ in range(calls):
        gc.disable()
        try:
            t0 = time.perf_counter()
            result = planners.solve("astar", grid, (0, 0), (7, 7))
            t1 = time.perf_counter()
            if pyastar2d is not None:
                pyastar2d.astar_path(weights, (0, 0), (7, 7), allow_diagonal=True)
            t2 = time.perf_counter()
        finally:
            gc.enable()
        runs["planners.solve('astar')"].append(t1 - t0)
        runs["its time_s"].append(result.time_s)
        if pyastar2d is not None:
            runs["pyastar2d.astar_path"].append(t2 - t1)
    lines = ["| call (8 × 8 empty map, corner to corner) | median µs |", "|---|---:|"]
    for label, values in runs.items():
        if values:
            lines.append(f"| {label} | {statistics.median(values) * 1e6:.1f} |")
    return lines


def _ratio(a: Sequence[float], b: Sequence[float]) -> float:
    return statistics.median(a) / statistics.median(b)


def report(name: str, grid: GridMap, results: dict[str, list], build: tuple[float, ...],
           base: list | None, floor: list[int] | None) -> tuple[str, dict[str, float]]:  # fmt: skip
    """One table row for a map, and the figures the targets are checked on."""
    t = {label: [r[0] for r in rows] for label, rows in results.items()}
    # The --versus planners search other graphs or costs: checked against their baselines.
    costs = np.array(
        [[r[2] for r in results[label]] for label in [*(c[0] for c in CONFIGS), BASE_LABEL]
         if label in results]
    )  # fmt: skip
    agree = bool(np.all(np.abs(costs - costs[-1]) <= COST_TOLERANCE * (1 + costs[-1])))
    astar_exp = statistics.median(r[1] for r in results["astar"])
    figures = {
        "block_vs_cell": _ratio(t["jps cell"], t["jps block"]),
        "plus_vs_block": _ratio(t["jps block"], t["jps-plus"]),
        "astar_expansions": astar_exp,
    }
    base_jps_cells = "— | — | —"
    if BASE_LABEL in results:
        calls = {label: [r[3] for r in rows] for label, rows in results.items()}
        figures["base_vs_jps"] = _ratio(t[BASE_LABEL], t["jps block"])
        figures["base_vs_jps_call"] = _ratio(calls[BASE_LABEL], calls["jps block"])
        base_jps_cells = (
            f"{statistics.median(t[BASE_LABEL]) * 1e3:.4f} | {figures['base_vs_jps']:.1f} | "
            f"{figures['base_vs_jps_call']:.2f}"
        )
    base_cells = "— | —"
    if base is not None:
        base_exp = statistics.median(e for e, _ in base)
        same = all(abs(c - r[2]) <= COST_TOLERANCE * (1 + c) for (_, c), r in
                   zip(base, results["astar"], strict=True))  # fmt: skip
        agree = agree and same
        figures["astar_reduction"] = base_exp / astar_exp
        base_cells = f"{base_exp:.0f} | {base_exp / astar_exp:.2f}"
    floor_cell = f"{statistics.median(floor):.0f}" if floor else "—"
    h, w = grid.occupancy.shape
    row = (
        f"| {name} | {w}×{h} | {len(t['astar'])} | "
        + " | ".join(f"{statistics.median(t[label]) * 1e3:.4f}" for label, _, _ in CONFIGS)
        + f" | {figures['block_vs_cell']:.1f} | {figures['plus_vs_block']:.2f} | "
        f"{base_jps_cells} | "
        f"{' / '.join(f'{ms:.1f}' for ms in build)} | {astar_exp:.0f} | {base_cells} | "
        f"{floor_cell} | "
        f"{'yes' if agree else 'NO'} |"
    )
    return row, figures


def versus_table(times: dict[str, dict[str, list]], versus: Sequence[str]) -> list[str]:
    """Per map and ``--versus`` planner: our median ``time_s`` and the baseline's, their ratio
    by ``time_s`` and by whole call, and whether every query's cost and expansions are the
    baseline's (``jps``: ours with block scans)."""
    lines = [
        "| map | planner | ours ms | baseline ms | baseline / ours (time_s) | "
        "baseline / ours (whole call) | same costs and expansions |",
        "|---|---|---:|---:|---:|---:|---|",
    ]
    for name, results in times.items():
        for planner in versus:
            ours = results["jps block" if planner == "jps" else planner]
            base = results[BASE_PREFIX + planner]
            same = all(
                abs(o[2] - b[2]) <= COST_TOLERANCE * (1 + b[2]) and o[1] == b[1]
                for o, b in zip(ours, base, strict=True)
            )
            lines.append(
                f"| {name} | {planner} | {statistics.median(r[0] for r in ours) * 1e3:.4f} | "
                f"{statistics.median(r[0] for r in base) * 1e3:.4f} | "
                f"{_ratio([r[0] for r in base], [r[0] for r in ours]):.3f} | "
                f"{_ratio([r[3] for r in base], [r[3] for r in ours]):.3f} | "
                f"{'yes' if same else 'NO'} |"
            )
    return lines


def targets(figures: dict[str, dict[str, float]]) -> list[str]:
    """The issue's targets, each with its measured value."""
    lines = []

    def check(label: str, value: float, met: bool) -> None:
        lines.append(f"- {'met' if met else 'NOT met'}: {label} (measured {value:.2f})")

    # Against the baseline's jps if it ran, else against the cell scan (the earlier kernel).
    against, key = "the cell scan", "block_vs_cell"
    if all("base_vs_jps" in f for f in figures.values()):
        against, key = "the baseline's jps (time_s)", "base_vs_jps"
    if "rmf-hotel-L1" in figures:
        v = figures["rmf-hotel-L1"][key]
        check(f"jps ≥ 40× faster than {against} on rmf-hotel-L1", v, v >= 40)
    slowest = min(figures, key=lambda m: figures[m][key])
    check(f"jps no slower than {against} anywhere (least: {slowest})",
          figures[slowest][key], figures[slowest][key] >= 1)  # fmt: skip
    if key == "base_vs_jps":
        slowest = min(figures, key=lambda m: figures[m]["base_vs_jps_call"])
        v = figures[slowest]["base_vs_jps_call"]
        check(f"jps no slower than the baseline's jps anywhere, whole call (least: {slowest})",
              v, v >= 1)  # fmt: skip
    for name in ("8room_000", "rmf-hotel-L1", "rmf-hotel-L2", "rmf-hotel-L3"):
        if name in figures:
            v = figures[name]["plus_vs_block"]
            check(f"jps-plus ≥ 1.4× faster than jps on {name}", v, v >= 1.4)
    for name in ("rmf-hotel-L1", "rmf-hotel-L2", "rmf-hotel-L3"):
        if name in figures and "astar_reduction" in figures[name]:
            v = figures[name]["astar_reduction"]
            check(f"astar expansions on {name} down ≥ 2× (baseline / ours)", v, v >= 2)
    return lines


def positive_int(text: str) -> int:
    """An argparse type: a whole number of at least 1."""
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"{value} must be at least 1")
    return value


def build_parser() -> argparse.ArgumentParser:
    """The benchmark's options."""
    parser = argparse.ArgumentParser(prog="python -m benchmarks.jps_speed")
    parser.add_argument("--maps", nargs="+", default=list(MAPS), choices=maps.catalog_names())
    parser.add_argument("--queries", type=positive_int, default=30, help="long queries per map")
    parser.add_argument("--repeat", type=positive_int, default=3, help="timed runs per query")
    parser.add_argument("--seed", type=int, default=17, help="seed of the random queries")
    parser.add_argument("--baseline", help="directory with an older planners package (A* only)")
    parser.add_argument(
        "--versus",
        default="jps",
        help="with --baseline: comma-separated planners timed against the baseline's",
    )
    parser.add_argument("--baseline-cache", help="a numba cache folder for the baseline to keep")
    parser.add_argument("--calls", type=positive_int, default=2000, help="tiny-map calls")
    parser.add_argument(
        "--in-a-row",
        action="store_true",
        help="each planner's repeats of a query one after the other (warm caches)",
    )
    parser.add_argument(
        "--kernel-alone",
        action="store_true",
        help="also time our jps kernels alone, back to back in one compiled loop (hot)",
    )
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the benchmark and print its report (markdown)."""
    args = build_parser().parse_args(argv)
    versus = [grid_planner_spec(n).name for n in args.versus.split(",")] if args.baseline else []
    compile_s = planners.warm_up(list(dict.fromkeys(["jps", "jps-plus", "astar", *versus])))
    grids = {name: maps.load(name) for name in args.maps}
    queries = {n: long_queries(n, g, args.queries, args.seed) for n, g in grids.items()}
    base = baseline_astar(args.baseline, queries, args.baseline_cache) if args.baseline else {}
    server = BaselineJPS(args.baseline, args.baseline_cache) if args.baseline else None
    rows, figures, times = [], {}, {}
    try:
        for name, grid in grids.items():
            print(f"timing {name} ...", file=sys.stderr, flush=True)
            build = table_build_ms(grid)
            results = time_queries(
                name, grid, queries[name], args.repeat, server, args.in_a_row, versus
            )
            times[name] = results
            floor = (
                [must_expand(grid, s, g) for s, g in queries[name]] if name in FLOOR_MAPS else None
            )
            row, figures[name] = report(name, grid, results, build, base.get(name), floor)
            rows.append(row)
    finally:
        if server is not None:
            server.close()
    head = " | ".join(f"{label} ms" for label, _, _ in CONFIGS)
    print(f"Kernels warmed up (compiled or loaded) in {compile_s:.2f} s, not timed below.")
    order = "one planner's in a row (warm)" if args.in_a_row else "in rotation (cold)"
    print(f"Median over the queries of the best of {args.repeat} runs of SearchResult.time_s, "
          f"the runs of a query {order}.")  # fmt: skip
    print("baseline / jps: ratios of the baseline's jps to ours, by time_s and by whole call.")
    print()
    print(f"| map | size | queries | {head} | block / cell | plus / block | baseline jps ms | "
          "baseline / jps (time_s) | baseline / jps (whole call) | "
          "tables ms (events / stepping / JPS+) | astar expansions | baseline astar expansions | "
          "baseline / ours | must expand (f < C*) | costs agree |")  # fmt: skip
    print("|---|---|---:|" + "---:|" * (len(CONFIGS) + 10) + "---|")
    print("\n".join(rows))
    print()
    print("\n".join(targets(figures)))
    print()
    if versus:
        print("Ours against the baseline, planner by planner (default parameters):")
        print()
        print("\n".join(versus_table(times, versus)))
        print()
    if args.kernel_alone:
        print(
            "The kernel alone: per query the best of 3 batches of searches in one compiled loop "
            "(hot), median over the queries; beside it the time_s above."
        )
        print()
        print("\n".join(kernel_table(grids, queries, times)))
        print()
    print("\n".join(fixed_cost(args.calls)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
