"""What OMPL's clock holds for a grid planner besides its search and smoothing, taken apart.

The study's grid planners run inside OMPL's Benchmark through :class:`planners.ompl.GridPlanner`,
and OMPL's ``time`` of a run is what the report's time to solution shows beside RRT* and PRM.
This runs the paper experiment's units (``study/experiment/paper.yaml``: its three maps, the
map's query and the random ones, its seed, runs and time limit) for the configurations
``astar``, ``jps``, ``hybrid-shortcut-arcs`` and ``improved-hybrid-astar`` through
:func:`study.run.unit_benchmark.run_unit` — the study's own Benchmark loop: its request, its pre-
and post-run events and all its post-processing between runs — and times every run's parts.

Each code variant runs in processes of its own: this checkout, and each ``--baseline DIR`` /
``--variant LABEL=DIR``, a folder holding another ``planners`` package imported in its place
(``PYTHONPATH=DIR``; ``maps`` and ``study`` stay this checkout's). The variants take turns,
``--repeats`` times (the order rotates); each process first runs the first unit once,
untimed (the explicit warm-up: imports, numba's cache, the map's prepared tables), then every
unit. A folder copied with ``cp -a`` keeps the kernels' numba cache valid; ``git archive``
resets the files' times, and numba then compiles the kernels again in the folder (minutes).

Columns, in milliseconds; per query the median over its runs and repeats, then per map the
median over its queries (``worst`` is the largest per-query median):

* ``OMPL`` — OMPL's ``time`` of the run;
* ``search`` — the search inside the run (the result's ``time_s``, the study's ``search time in
  run``); ``smoothing`` — the smoother's and OMPL simplifier's time (the study's ``smoothing
  time``);
* ``adapter`` — ``OMPL - search - smoothing``: everything else in OMPL's clock, the measure
  this benchmark is about (``worst``: its worst query);
* its parts: ``enter`` — from the end of the pre-run event to the planner's ``solve`` (OMPL
  starts its run clock, the termination condition's helper thread, the call into Python);
  ``set-up`` — :class:`planners.Search` made (the engine, its pooled arrays); ``result`` —
  :meth:`planners.Search.result` less the smoothing and the path's reconstruction (which
  ``search`` holds): the turn count of a smoothed curve and the result's fields; ``path`` —
  the rest of ``solve`` (start and goal states, the limit's polls, the OMPL path's states
  built through the binding, the solution handed to OMPL); ``exit`` — from ``solve``'s return
  to OMPL's clock stopping (the termination condition's thread ended, the memory read). The
  parts add up to ``adapter`` within the step calls' own overhead (microseconds);
* ``ours`` — ``set-up + result + path``: the part of ``adapter`` that the grid planner's own
  code spends (``enter`` and ``exit`` are OMPL's, below);
* ``CPU`` — the thread CPU time of ``solve`` (against its wall time: ``search + smoothing +
  set-up + result + path``), which tells work from waiting.

``exit`` is OMPL's termination condition: the Benchmark hands ``solve`` a condition whose helper
thread, started with the run, sleeps about a millisecond at a time between its looks at the
time limit, and the condition's end waits for the sleep under way. A run whose helper thread
has gone to sleep therefore ends at the thread's next wake-up, whatever planner it runs; on a
machine with no free core the thread may not have started by the time ``solve`` returns, and
the run ends with ``solve``. A cut in ``solve``'s work shows in OMPL's time only where it
moves the run across a wake-up. The tick table shows both: OMPL's time of a Python planner
that does nothing but spin for a given time and return a straight path, in a Benchmark of the
experiment's request, and how many of its runs ended more than :data:`TICK_LATE_MS` after the
spin, at a wake-up.

Then the tick table, whether the results are the same in every variant (each run's status,
and the exact states of its OMPL path), where ``solve`` ran (OMPL calls it on the thread that
called ``benchmark()``, so there is no hand-over of the GIL between threads), and the first
variant's ``enter`` and ``exit`` again at a switch interval of 0.1 ms against Python's 5 ms: a
wait for the GIL would shrink with it.

Run with ``python -m benchmarks.adapter_cost [--repeats N] [--queries K] [--baseline DIR]``
from the repository root.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from collections import defaultdict
from collections.abc import Sequence
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
EXPERIMENT = "paper"
CONFIGS = ("astar", "jps", "hybrid-shortcut-arcs", "improved-hybrid-astar")
THIS = "this checkout"
# The adapter's target: OMPL's time less the search and the smoothing, median per query.
TARGET_MS = 0.5
# The switch interval of the GIL check (Python's default is 5 ms).
SHORT_SWITCH_S = 1e-4
PARTS = ("enter", "setup", "result", "path", "exit")
COLUMNS = ("ompl", "search", "smoothing", "adapter", *PARTS, "ours", "cpu")
# What the tick probe's planner spins for before it returns (ms), and its runs of each.
TICK_SPINS_MS = (0.0, 0.2, 0.5, 0.8, 1.3, 2.0)
TICK_RUNS = 50
# A run that ends this much later than its spin ended at a wake-up (the sleeps are about 1 ms;
# the rest of a run is about 0.05 ms).
TICK_LATE_MS = 0.25
HEADINGS = {
    "ompl": "OMPL",
    "search": "search",
    "smoothing": "smoothing",
    "adapter": "adapter",
    "enter": "enter",
    "setup": "set-up",
    "result": "result",
    "path": "path",
    "exit": "exit",
    "ours": "ours",
    "cpu": "CPU",
}


# --------------------------------------------------------------------------- worker process


def _instrument(marks: dict[str, Any], records: list[dict[str, Any]]) -> None:
    """Time the parts of every grid planner's run: wrap OMPL's run events, the planner's
    ``solve`` and :class:`planners.Search`'s set-up, steps and result (whichever ``planners``
    this process imported)."""
    from ompl import tools as ot

    from planners.ompl import GridPlanner
    from planners.query import search

    clock = time.perf_counter
    # Searches run outside solve too (the study's search timing before the Benchmark).
    marks.update(setup=0.0, steps=0.0, result=0.0)

    def timed(owner: type, name: str, key: str) -> None:
        original = getattr(owner, name)

        def wrapper(*args, **kwargs):
            t0 = clock()
            try:
                return original(*args, **kwargs)
            finally:
                marks[key] += clock() - t0

        setattr(owner, name, wrapper)

    timed(search.Search, "_begin", "setup")
    timed(search.Search, "step", "steps")
    timed(search.Search, "result", "result")

    solve = GridPlanner.solve

    def timed_solve(self, ptc):
        marks.update(setup=0.0, steps=0.0, result=0.0)
        marks["main thread"] = threading.current_thread() is threading.main_thread()
        marks["python threads"] = threading.active_count()
        c0 = time.thread_time()
        marks["enter"] = clock()
        try:
            return solve(self, ptc)
        finally:
            marks["exit"] = clock()
            marks["cpu"] = time.thread_time() - c0
            marks["in solve"] = {k: marks[k] for k in ("setup", "steps", "result")}

    GridPlanner.solve = timed_solve

    set_pre, set_post = ot.Benchmark.setPreRunEvent, ot.Benchmark.setPostRunEvent

    def pre_event(self, event):
        def pre(planner):
            event(planner)
            marks["pre end"] = clock()

        return set_pre(self, pre)

    def post_event(self, event):
        def post(planner, run):
            if isinstance(planner, GridPlanner):
                records.append(_record(marks, planner, run))
            event(planner, run)

        return set_post(self, post)

    ot.Benchmark.setPreRunEvent = pre_event
    ot.Benchmark.setPostRunEvent = post_event


def _record(marks: dict[str, Any], planner, run) -> dict[str, Any]:
    """One run's times (seconds) and outcome, read in the post-run event."""
    result = planner.last_result
    search = result.time_s if result is not None else 0.0
    smoother = result.smoothing_time_s if result is not None else 0.0
    parts = marks["in solve"]
    body = marks["exit"] - marks["enter"]
    ompl = float(run["time REAL"])
    pdef = planner.getProblemDefinition()
    digest = ""
    if pdef.hasExactSolution():
        states = [(s[0], s[1]) for s in pdef.getSolutionPath().getStates()]
        digest = hashlib.sha256(json.dumps(states).encode()).hexdigest()[:16]
    return {
        "map": marks["unit"][0],
        "query": marks["unit"][1],
        "planner": planner.getName(),
        "status": int(run["status ENUM"]),
        "states": digest,
        "ompl": ompl,
        "search": search,
        "smoothing": smoother + planner.simplify_time_s,
        "adapter": ompl - search - smoother - planner.simplify_time_s,
        "enter": marks["enter"] - marks["pre end"],
        "setup": parts["setup"],
        # Search.result's wall time holds the smoothing and the path's reconstruction, which
        # the search's time_s holds beside its steps.
        "result": parts["result"] - smoother - (search - parts["steps"]),
        "path": body - parts["setup"] - parts["steps"] - parts["result"] - planner.simplify_time_s,
        "exit": ompl - (marks["exit"] - marks["pre end"]),
        "ours": body - search - smoother - planner.simplify_time_s,  # set-up + result + path
        "cpu": marks["cpu"],
        "main thread": marks["main thread"],
        "python threads": marks["python threads"],
    }


def tick_probe(time_limit_s: float, memory_limit_mb: float) -> list[dict[str, Any]]:
    """OMPL's time of each run of a Python planner that spins for each of
    :data:`TICK_SPINS_MS` and returns the straight path, in one Benchmark of the study's
    request (``time_limit_s``, ``memory_limit_mb``, its progress period) on an empty square."""
    from ompl import base as ob
    from ompl import geometric as og
    from ompl import tools as ot
    from ompl import util as ou

    from study.run.convergence import PROGRESS_PERIOD_S

    ou.setLogLevel(ou.LOG_WARN)  # the wheel logs each planner's set-up to stdout

    class Spin(ob.Planner):
        def __init__(self, si, spin_ms: float) -> None:
            super().__init__(si, f"spin {spin_ms:g} ms")
            self.spin_s = spin_ms / 1e3

        def solve(self, ptc):
            t0 = time.perf_counter()
            while time.perf_counter() - t0 < self.spin_s:
                pass
            inputs = self.getPlannerInputStates()
            path = og.PathGeometric(
                self.getSpaceInformation(), inputs.nextStart(), inputs.nextGoal()
            )
            self.getProblemDefinition().addSolutionPath(path, False, 0.0, self.getName())
            return ob.PlannerStatus(ob.PlannerStatus.EXACT_SOLUTION)

    space = ob.RealVectorStateSpace(2)
    space.setBounds(0.0, 10.0)
    ss = og.SimpleSetup(space)
    ss.setStateValidityChecker(lambda state: True)
    si = ss.getSpaceInformation()
    start, goal = si.allocState(), si.allocState()
    start[0] = start[1] = 1.5
    goal[0] = goal[1] = 8.5
    ss.setStartAndGoalStates(start, goal)
    benchmark = ot.Benchmark(ss, "tick")
    for spin_ms in TICK_SPINS_MS:
        benchmark.addPlanner(Spin(si, spin_ms))
    request = ot.Request(
        maxTime=time_limit_s,
        maxMem=memory_limit_mb,
        runCount=TICK_RUNS,
        timeBetweenUpdates=PROGRESS_PERIOD_S,
        displayProgress=False,
        saveConsoleOutput=False,
        simplify=False,
    )
    benchmark.benchmark(request)
    experiment = benchmark.getRecordedExperimentData()
    out = [
        {"spin": spin_ms, "ompl": [float(run["time REAL"]) for run in planner.runs]}
        for spin_ms, planner in zip(TICK_SPINS_MS, experiment.planners, strict=True)
    ]
    del experiment  # before the Benchmark: it keeps the Benchmark alive (nanobind's leak report)
    return out


def worker(job_file: Path) -> int:
    """Run the job's units with every grid planner's runs timed; write the records."""
    job = json.loads(job_file.read_text())
    sys.setswitchinterval(job["switch_interval_s"])
    from study.experiment import load_experiment
    from study.run.unit_benchmark import run_unit

    units = load_experiment(EXPERIMENT).units(
        planners=job["configs"], max_queries=job["queries"], runs=job["runs"]
    )
    if job["tick"]:
        tick = tick_probe(float(units[0].time_limit_s), float(units[0].memory_limit_mb))
        Path(job["out"]).write_text(json.dumps(tick))
        return 0
    marks: dict[str, Any] = {}
    records: list[dict[str, Any]] = []
    _instrument(marks, records)
    marks["unit"] = ("warm-up", "")
    run_unit(units[0])
    records.clear()
    for unit in units:
        marks["unit"] = (unit.map, unit.query_id)
        run_unit(unit)
    Path(job["out"]).write_text(json.dumps(records))
    return 0


# --------------------------------------------------------------------------- driver


def _variant(text: str) -> tuple[str, Path]:
    label, sep, folder = text.partition("=")
    if not sep or not label or not folder:
        raise argparse.ArgumentTypeError(f"{text!r}: expected LABEL=DIR")
    return label, Path(folder)


def _check_folder(label: str, folder: Path) -> str | None:
    """Why ``folder`` cannot stand in for ``planners``, or None."""
    if not (folder / "planners" / "ompl" / "adapter.py").is_file():
        return (
            f"{label}: {folder} has no planners/ompl/adapter.py "
            "(expected a folder that holds a planners package)"
        )
    return None


def run_variant(
    label: str,
    folder: Path | None,
    args: argparse.Namespace,
    scratch: Path,
    switch_interval_s: float,
    *,
    tick: bool = False,
) -> list[dict[str, Any]]:
    """One worker process's records for the variant in ``folder`` (None: this checkout), or
    with ``tick`` its :func:`tick_probe`."""
    out = scratch / f"records-{time.monotonic_ns()}.json"
    job = scratch / f"job-{time.monotonic_ns()}.json"
    job.write_text(
        json.dumps(
            {
                "configs": list(args.planners),
                "queries": args.queries,
                "runs": args.runs,
                "switch_interval_s": switch_interval_s,
                "tick": tick,
                "out": str(out),
            }
        )
    )
    env = dict(os.environ)
    paths = [str(ROOT)] if folder is None else [str(folder.resolve()), str(ROOT)]
    env["PYTHONPATH"] = os.pathsep.join(paths)
    done = subprocess.run(
        [sys.executable, "-P", "-m", "benchmarks.adapter_cost", "--worker", str(job)],
        cwd=scratch,
        env=env,
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode != 0:
        last = (done.stderr.strip().splitlines() or ["no output"])[-1]
        raise RuntimeError(f"{label}: the worker failed ({last})")
    records = json.loads(out.read_text())
    if not tick:
        for record in records:
            record["variant"] = label
    return records


def _summary(records: list[dict[str, Any]]) -> dict[tuple, dict[str, float]]:
    """Per (variant, map, planner): each column's median over queries of the per-query
    medians (ms), and the adapter's worst query."""
    per_query: dict[tuple, list[dict[str, Any]]] = defaultdict(list)
    for r in records:
        per_query[(r["variant"], r["map"], r["planner"], r["query"])].append(r)
    medians: dict[tuple, list[dict[str, float]]] = defaultdict(list)
    for (variant, map_name, planner, _), runs in per_query.items():
        medians[(variant, map_name, planner)].append(
            {c: 1e3 * statistics.median(r[c] for r in runs) for c in COLUMNS}
        )
    out = {}
    for key, queries in medians.items():
        row = {c: statistics.median(q[c] for q in queries) for c in COLUMNS}
        row["worst"] = max(q["adapter"] for q in queries)
        row["queries"] = len(queries)
        out[key] = row
    return out


def _identity(records: list[dict[str, Any]], variants: list[str]) -> list[str]:
    """Where a variant's runs differ from the first variant's: status or path states."""
    outcome: dict[tuple, dict[str, set]] = defaultdict(lambda: defaultdict(set))
    for r in records:
        outcome[(r["map"], r["query"], r["planner"])][r["variant"]].add((r["status"], r["states"]))
    problems = []
    for key, by_variant in sorted(outcome.items()):
        reference = by_variant.get(variants[0], set())
        if len(reference) != 1:
            problems.append(f"{'/'.join(key)}: {variants[0]}'s runs differ among themselves")
        for variant in variants[1:]:
            if by_variant.get(variant) != reference:
                problems.append(f"{'/'.join(key)}: {variant} differs from {variants[0]}")
    return problems


def report(
    args: argparse.Namespace,
    records: list[dict[str, Any]],
    variants: list[str],
    gil: list[dict[str, Any]],
    tick: list[dict[str, Any]],
) -> None:
    summary = _summary(records)
    maps_in_order = list(dict.fromkeys(r["map"] for r in records))
    print(
        f"{EXPERIMENT} experiment's units, configurations {', '.join(args.planners)}; "
        f"{args.repeats} repeats per variant, runs per query as the experiment "
        f"({args.runs or 'its own'}); times in ms: per query the median over its runs and "
        "repeats, per map the median over queries (worst: the largest per-query median)."
    )
    print()
    heads = [HEADINGS[c] for c in COLUMNS]
    print(
        f"| map | planner | variant | queries | {' | '.join(heads[:4])} | worst | "
        f"{' | '.join(heads[4:])} |"
    )
    print("|---|---|---|---:|" + "---:|" * (len(COLUMNS) + 1))
    for map_name in maps_in_order:
        for planner in args.planners:
            for variant in variants:
                row = summary.get((variant, map_name, planner))
                if row is None:
                    continue
                cells = [f"{row[c]:.3f}" for c in COLUMNS]
                print(
                    f"| {map_name} | {planner} | {variant} | {row['queries']} | "
                    f"{' | '.join(cells[:4])} | {row['worst']:.3f} | {' | '.join(cells[4:])} |"
                )
    print()
    for variant in variants:
        rows = {k: v for k, v in summary.items() if k[0] == variant}
        worst = max(rows.values(), key=lambda r: r["worst"])
        met = all(r["worst"] <= TARGET_MS for r in rows.values())
        where = next(k for k, v in rows.items() if v is worst)
        print(
            f"- {variant}: adapter ≤ {TARGET_MS} ms on every query's median: "
            f"{'met' if met else 'not met'} (worst {worst['worst']:.3f} ms, "
            f"{where[2]} on {where[1]})"
        )
        ours = max(rows.values(), key=lambda r: r["ours"])
        where = next(k for k, v in rows.items() if v is ours)
        print(
            f"  - its own code's part (ours = set-up + result + path), median per map: "
            f"{'at most' if ours['ours'] <= TARGET_MS else 'above'} {TARGET_MS} ms "
            f"(largest {ours['ours']:.3f} ms, {where[2]} on {where[1]})"
        )
    problems = _identity(records, variants)
    runs = sum(1 for r in records if r["variant"] == variants[0])
    if problems:
        print(f"- results differ between the variants in {len(problems)} places:")
        for line in problems[:10]:
            print(f"  - {line}")
    else:
        print(
            f"- results identical in every variant: each run's status and OMPL path states "
            f"({runs} runs per variant)"
        )
    on_main = all(r["main thread"] for r in records)
    threads = max(r["python threads"] for r in records)
    where = "always" if on_main else "not always"
    print(
        f"- solve ran on the thread that called benchmark(): {where}; "
        f"Python threads alive during the solves: at most {threads}"
    )
    if tick:
        print()
        print(
            f"OMPL's tick: a Python planner that spins, then returns; OMPL's time (ms) over "
            f"{TICK_RUNS} runs in a Benchmark of the experiment's request"
        )
        print()
        print("| spin | OMPL, min | OMPL, median | ended at a wake-up | their OMPL, median |")
        print("|---:|---:|---:|---:|---:|")
        for row in tick:
            times = [1e3 * t for t in row["ompl"]]
            late = [t for t in times if t > row["spin"] + TICK_LATE_MS]
            print(
                f"| {row['spin']:g} | {min(times):.3f} | {statistics.median(times):.3f} | "
                f"{len(late)} of {len(times)} | "
                f"{f'{statistics.median(late):.3f}' if late else '-'} |"
            )
    if gil:
        print()
        first = variants[0]
        both = [r for r in records if r["variant"] == first] + gil
        gil_summary = _summary(both)
        print(
            f"GIL check, {first}: enter and exit (ms) at Python's switch interval "
            f"({sys.getswitchinterval() * 1e3:g} ms) and at {SHORT_SWITCH_S * 1e3:g} ms"
        )
        print()
        print("| map | planner | enter | enter, short | exit | exit, short |")
        print("|---|---|---:|---:|---:|---:|")
        for map_name in maps_in_order:
            for planner in args.planners:
                a = gil_summary.get((first, map_name, planner))
                b = gil_summary.get((f"{first}, short switch", map_name, planner))
                if a and b:
                    print(
                        f"| {map_name} | {planner} | {a['enter']:.3f} | {b['enter']:.3f} | "
                        f"{a['exit']:.3f} | {b['exit']:.3f} |"
                    )


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="python -m benchmarks.adapter_cost", description=__doc__.split("\n")[0]
    )
    parser.add_argument("--repeats", type=int, default=3, help="worker processes per variant")
    parser.add_argument(
        "--queries", type=int, default=None, help="the first N queries of each map (default all)"
    )
    parser.add_argument(
        "--runs", type=int, default=None, help="runs per query (default: the experiment's)"
    )
    parser.add_argument(
        "--planners",
        nargs="+",
        default=list(CONFIGS),
        metavar="CONFIG",
        help="the paper experiment's grid configurations to time (default: %(default)s)",
    )
    parser.add_argument(
        "--baseline",
        type=Path,
        metavar="DIR",
        help="a folder holding the planners package to compare with (as --variant baseline=DIR)",
    )
    parser.add_argument(
        "--variant",
        type=_variant,
        action="append",
        default=[],
        metavar="LABEL=DIR",
        help="another folder holding a planners package (repeatable)",
    )
    parser.add_argument(
        "--no-gil-check", action="store_true", help="skip the run at a short switch interval"
    )
    parser.add_argument(
        "--no-tick", action="store_true", help="skip the probe of OMPL's termination thread"
    )
    parser.add_argument("--worker", type=Path, help=argparse.SUPPRESS)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    if args.worker is not None:
        return worker(args.worker)
    for name in ("repeats", "queries", "runs"):
        value = getattr(args, name)
        if value is not None and value < 1:
            parser.error(f"--{name} must be at least 1, got {value}")
    unknown = sorted(set(args.planners) - set(CONFIGS))
    if unknown:
        parser.error(f"--planners {' '.join(unknown)}: not one of {', '.join(CONFIGS)}")
    folders: list[tuple[str, Path | None]] = []
    if args.baseline is not None:
        folders.append(("baseline", args.baseline))
    folders += args.variant
    for label, folder in folders:
        problem = _check_folder(label, folder)
        if problem:
            parser.error(problem)
    folders.append((THIS, None))
    labels = [label for label, _ in folders]
    if len(set(labels)) != len(labels):
        parser.error(f"variant labels must differ: {', '.join(labels)}")
    print(f"load average at the start: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    try:
        records, gil, tick = _measure(args, folders)
    except RuntimeError as exc:  # a worker's failure, already in one line
        print(f"adapter_cost: {exc}", file=sys.stderr)
        return 1
    print(f"load average at the end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print()
    report(args, records, labels, gil, tick)
    return 0


def _measure(
    args: argparse.Namespace, folders: list[tuple[str, Path | None]]
) -> tuple[list[dict[str, Any]], list[dict[str, Any]], list[dict[str, Any]]]:
    """Every variant's records, ``--repeats`` rounds in rotating order, the GIL check's, and
    the tick probe's (in this checkout: the probe runs no grid planner)."""
    records: list[dict[str, Any]] = []
    gil: list[dict[str, Any]] = []
    tick: list[dict[str, Any]] = []
    with tempfile.TemporaryDirectory(prefix="adapter-cost-") as scratch:
        for repeat in range(args.repeats):
            shift = repeat % len(folders)
            for label, folder in folders[shift:] + folders[:shift]:
                records += run_variant(label, folder, args, Path(scratch), sys.getswitchinterval())
        if not args.no_gil_check:
            label, folder = folders[0]
            for record in run_variant(label, folder, args, Path(scratch), SHORT_SWITCH_S):
                record["variant"] = f"{label}, short switch"
                gil.append(record)
        if not args.no_tick:
            tick = run_variant(THIS, None, args, Path(scratch), sys.getswitchinterval(), tick=True)
    return records, gil, tick


if __name__ == "__main__":
    sys.exit(main())
