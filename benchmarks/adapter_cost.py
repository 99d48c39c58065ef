"""What OMPL's clock holds for a grid planner besides its search and smoothing, taken apart.

The study's grid planners run inside OMPL's Benchmark through :class:`planners.ompl.GridPlanner`,
and OMPL's ``time`` of a run is what the report's time to solution shows beside RRT* and PRM.
This runs the paper experiment's units (``study/experiment/paper.yaml``: its three maps, the
map's query and the random ones, its seed, runs and time limit) for the configurations
``astar``, ``jps``, ``hybrid-shortcut-arcs`` and ``improved-hybrid-astar`` through
:func:`study.run.unit.run_unit` — the study's own Benchmark loop: its request, its pre- and
post-run events and all its post-processing between runs — and times every run's parts.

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
* ``CPU`` — the thread CPU time of ``solve`` (against its wall time: ``search + smoothing +
  set-up + result + path``), which tells work from waiting.

Then whether the results are the same in every variant (each run's status, and the exact
states of its OMPL path), where ``solve`` ran (OMPL calls it on the thread that called
``benchmark()``, so there is no hand-over of the GIL between threads), and the first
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
COLUMNS = ("ompl", "search", "smoothing", "adapter", *PARTS, "cpu")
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
    "cpu": "CPU",
}


# --------------------------------------------------------------------------- worker process


def _instrument(marks: dict[str, Any], records: list[dict[str, Any]]) -> None:
    """Time the parts of every grid planner's run: wrap OMPL's run events, the planner's
    ``solve`` and :class:`planners.Search`'s set-up, steps and result (whichever ``planners``
    this process imported)."""
    from ompl import tools as ot

    from planners import api
    from planners.ompl import GridPlanner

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

    timed(api.Search, "_begin", "setup")
    timed(api.Search, "step", "steps")
    timed(api.Search, "result", "result")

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
        "cpu": marks["cpu"],
        "main thread": marks["main thread"],
        "python threads": marks["python threads"],
    }


def worker(job_file: Path) -> int:
    """Run the job's units with every grid planner's runs timed; write the records."""
    job = json.loads(job_file.read_text())
    sys.setswitchinterval(job["switch_interval_s"])
    from study.experiment import load_experiment
    from study.run.unit import run_unit

    units = load_experiment(EXPERIMENT).units(
        planners=job["configs"], max_queries=job["queries"], runs=job["runs"]
    )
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
) -> list[dict[str, Any]]:
    """One worker process's records for the variant in ``folder`` (None: this checkout)."""
    out = scratch / f"records-{time.monotonic_ns()}.json"
    job = scratch / f"job-{time.monotonic_ns()}.json"
    job.write_text(
        json.dumps(
            {
                "configs": list(args.planners),
                "queries": args.queries,
                "runs": args.runs,
                "switch_interval_s": switch_interval_s,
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
        records, gil = _measure(args, folders)
    except RuntimeError as exc:  # a worker's failure, already in one line
        print(f"adapter_cost: {exc}", file=sys.stderr)
        return 1
    print(f"load average at the end: {' '.join(f'{x:.2f}' for x in os.getloadavg())}")
    print()
    report(args, records, labels, gil)
    return 0


def _measure(
    args: argparse.Namespace, folders: list[tuple[str, Path | None]]
) -> tuple[list[dict[str, Any]], list[dict[str, Any]]]:
    """Every variant's records, ``--repeats`` rounds in rotating order, and the GIL check's."""
    records: list[dict[str, Any]] = []
    gil: list[dict[str, Any]] = []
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
    return records, gil


if __name__ == "__main__":
    sys.exit(main())
