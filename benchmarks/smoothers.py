"""The smoothing ablation: every smoother on the same cell paths, side by side in one run.

The cell paths are the improved hybrid A*'s (``smooth=False``) on each paper map's query, on a
few Moving AI scenarios and on a long query across the Open-RMF hotel's first level at 0.05 m.
Each path is smoothed by

* nothing (the cell centres),
* ``paper`` — the paper's cubic spline with its repairs
(:func:`planners.smoothing.spline.smooth_cells`),
* ``shortcut-arcs`` — the shortcut with circular corners
  (:func:`planners.smoothing.arcs.smooth_shortcut_arcs`),
* ``nav2-simple`` — Nav2's simple smoother
(:func:`planners.smoothing.nav2_simple.smooth_nav2_simple`),
* ``ompl`` — OMPL's ``og.PathSimplifier``: ``partialShortcutPath`` (OMPL 1.x's
  ``shortcutPath``, same parameters and defaults) then ``smoothBSpline``, on a
  ``SpaceInformation`` with the exact grid motion validator (:func:`planners.ompl.make_setup`);
  the B-spline is kept only if ``PathGeometric.check()`` passes (OMPL 2.0.1's standalone
  ``smoothBSpline`` can leave states inside obstacles), otherwise
  the shortcut path is the result.

Every curve is measured alike, on the curve resampled so that no two points are more than
0.1 cell apart (:data:`planners.smoothing.smoothers.SAMPLE_STEP_CELLS`, the metrics' step): length,
total turning, maximum curvature (:func:`study.metrics.max_curvature`: 1/R on an arc of radius R,
more than 5 at a corner turning by more than 30°) and least clearance
(:func:`study.metrics.path_metrics`), and whether it is exactly collision-free
(:func:`planners.geometry.traversal.colliding_segments`).

Timing: each smoother's own function, its exact checks included, nothing else (OMPL's path is
built from the cells before the clock starts). All kernels are run once before any timing. The
smoothers take turns within each of ``--repeat`` rounds, and the table gives the median and the
fastest round (the machine's load average is printed: on a shared machine the median moves with
it). OMPL's
shortcutting is random: its RNG is seeded once (``--seed``), and the shape columns are those of
the first round.

Run with ``python -m benchmarks.smoothers`` from the repository root.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from ompl import geometric as og
from ompl import util as ou
from scipy import ndimage

import maps
import planners
from planners.geometry.polyline import resample
from planners.geometry.traversal import colliding_segments
from planners.ompl import make_setup
from planners.smoothing.arcs import smooth_shortcut_arcs
from planners.smoothing.nav2_simple import smooth_nav2_simple
from planners.smoothing.smoothers import SAMPLE_STEP_CELLS
from planners.smoothing.spline import smooth_cells
from study.metrics import path_metrics

SMOOTHERS = ("none", "paper", "shortcut-arcs", "nav2-simple", "ompl")
MOVING_AI = (("arena", 3), ("den312d", 3))  # (map, how many scenarios, spread over its file)
HOTEL = ("rmf-hotel-L1", 0.05)


@dataclass(frozen=True)
class Query:
    """One cell path to smooth."""

    label: str
    grid: maps.GridMap
    start: tuple[int, int]
    goal: tuple[int, int]
    cells: np.ndarray


def queries() -> list[Query]:
    """The paper maps' queries, a few Moving AI scenarios and one long hotel query."""
    picked: list[tuple[str, maps.GridMap, tuple, tuple]] = []
    for name in ("paper-10x10", "paper-20x20", "paper-50x50"):
        (q,) = maps.entry(name).queries()
        picked.append((f"{name} paper query", maps.load(name), q.start, q.goal))
    for name, count in MOVING_AI:
        grid = maps.load(name)
        scen = maps.entry(name).queries(grid)
        for i, q in enumerate(scen[len(scen) // (2 * count) :: len(scen) // count][:count]):
            picked.append((f"{name} #{i + 1}", grid, q.start, q.goal))
    name, resolution = HOTEL
    grid = maps.load(name, resolution_m=resolution)
    start, goal = _far_apart(grid)
    picked.append((f"{name} at {resolution} m", grid, start, goal))
    out = []
    for label, grid, start, goal in picked:
        result = planners.solve("improved-hybrid-astar", grid, start, goal, smooth=False)
        out.append(Query(label, grid, start, goal, np.asarray(result.path)))
    return out


def _far_apart(grid: maps.GridMap) -> tuple[tuple[int, int], tuple[int, int]]:
    """The free cells of the largest free region with the least and the greatest ``x + y``."""
    labels, _ = ndimage.label(~grid.occupancy)
    largest = np.argmax(np.bincount(labels.ravel())[1:]) + 1
    rows, cols = np.nonzero(labels == largest)
    a, b = np.argmin(rows + cols), np.argmax(rows + cols)
    return (int(cols[a]), int(rows[a])), (int(cols[b]), int(rows[b]))


def _ompl(query: Query) -> Callable[[], tuple[np.ndarray, float]]:
    """OMPL's simplifier on ``query``: a function that smooths a fresh copy and times it."""
    ss = make_setup(query.grid, query.start, query.goal)
    si = ss.getSpaceInformation()
    si.setup()
    base = og.PathGeometric(si)
    state = si.allocState()
    for x, y in query.cells:
        state[0], state[1] = x + 0.5, y + 0.5
        base.append(state)

    def run() -> tuple[np.ndarray, float]:
        path = og.PathGeometric(base)
        simplifier = og.PathSimplifier(si)
        t0 = time.perf_counter()
        simplifier.partialShortcutPath(path)
        spline = og.PathGeometric(path)
        simplifier.smoothBSpline(spline)
        result = spline if spline.check() else path
        elapsed = time.perf_counter() - t0
        return np.array([[s[0], s[1]] for s in result.getStates()]), elapsed

    return run


def _timed(function: Callable[[], np.ndarray]) -> Callable[[], tuple[np.ndarray, float]]:
    def run() -> tuple[np.ndarray, float]:
        t0 = time.perf_counter()
        points = function()
        return points, time.perf_counter() - t0

    return run


def smoothers(query: Query) -> dict[str, Callable[[], tuple[np.ndarray, float]]]:
    """Each smoother as a function returning its curve and its time."""
    occ = query.grid.occupancy
    cells = query.cells
    return {
        "none": _timed(lambda: cells + 0.5),
        "paper": _timed(lambda: smooth_cells(occ, cells, keep_clearance=True).points),
        "shortcut-arcs": _timed(lambda: smooth_shortcut_arcs(occ, cells).points),
        "nav2-simple": _timed(
            lambda: smooth_nav2_simple(occ, cells, resolution_m=query.grid.resolution_m).points
        ),
        "ompl": _ompl(query),
    }


def run(repeat: int, seed: int) -> list[dict]:
    """Every smoother on every query; one dict per (query, smoother)."""
    ou.RNG.setSeed(seed)
    planners.warm_up(["improved-hybrid-astar"])
    rows = []
    for query in queries():
        runs = smoothers(query)
        for function in runs.values():  # warm-up: compile or load every kernel
            function()
        times: dict[str, list[float]] = {name: [] for name in runs}
        first: dict[str, np.ndarray] = {}
        for _ in range(repeat):
            for name, function in runs.items():
                points, elapsed = function()
                times[name].append(elapsed)
                first.setdefault(name, points)
        for name in runs:
            points = first[name]
            m = path_metrics(query.grid, resample(points, SAMPLE_STEP_CELLS))
            rows.append(
                {
                    "query": query.label,
                    "cells": len(query.cells),
                    "smoother": name,
                    "length": m.length_cells,
                    "turning": m.total_turning_rad,
                    "curvature": m.max_curvature,
                    "clearance": m.min_clearance_cells,
                    "free": not colliding_segments(query.grid.occupancy, points, False).any(),
                    "ms": 1e3 * statistics.median(times[name]),
                    "best_ms": 1e3 * min(times[name]),
                }
            )
    return rows


def table(rows: list[dict]) -> str:
    """The rows as a Markdown table."""
    lines = [
        "| query (cells) | smoother | length | total turning (rad) | max curvature (1/cell) | "
        "min clearance (cells) | exactly free | median ms | fastest ms |",
        "|---|---|---:|---:|---:|---:|---|---:|---:|",
    ]
    for r in rows:
        lines.append(
            f"| {r['query']} ({r['cells']}) | {r['smoother']} | {r['length']:.2f} | "
            f"{r['turning']:.2f} | {r['curvature']:.2f} | {r['clearance']:.2f} | "
            f"{'yes' if r['free'] else 'no'} | {r['ms']:.3f} | {r['best_ms']:.3f} |"
        )
    return "\n".join(lines)


def targets(rows: list[dict]) -> str:
    """The speed targets of the shortcut-and-arcs smoother, met or not."""
    out = []
    for prefix, limit in (("paper-50x50", 0.5), (HOTEL[0], 5.0)):
        (row,) = [
            r for r in rows if r["query"].startswith(prefix) and r["smoother"] == "shortcut-arcs"
        ]
        verdict = "met" if row["ms"] <= limit else "NOT met"
        out.append(
            f"- {row['query']}: median {row['ms']:.3f} ms, fastest {row['best_ms']:.3f} ms "
            f"(target ≤ {limit} ms): {verdict} by the median"
        )
    return "\n".join(out)


def main(argv: Sequence[str] | None = None) -> int:
    """Command line: ``python -m benchmarks.smoothers [--repeat N] [--seed S]``."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=21, help="timed rounds (default 21)")
    parser.add_argument("--seed", type=int, default=1, help="OMPL's RNG seed (default 1)")
    args = parser.parse_args(argv)
    if args.repeat < 1:
        parser.error(f"--repeat must be at least 1, got {args.repeat}")
    load_before = os.getloadavg()[0]
    rows = run(args.repeat, args.seed)
    print(
        f"Curves measured on the common step ({SAMPLE_STEP_CELLS} cell); times are the median "
        f"and the fastest of {args.repeat} interleaved rounds, each smoother's own call with its "
        f"exact checks. Machine load (1-minute average) {load_before:.1f} before the run, "
        f"{os.getloadavg()[0]:.1f} after, on {os.cpu_count()} CPUs."
    )
    print()
    print(table(rows))
    print()
    print("Speed targets of shortcut-arcs:")
    print(targets(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
