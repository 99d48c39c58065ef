"""``study run``: run an experiment into a results folder, locally or on a Dask cluster."""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from study.commands import COMMANDS
from study.commands._args import positive_int
from study.errors import UsageError
from study.experiment import ExperimentError, load_experiment, shipped_experiments
from study.run.backends import BackendError, DaskBackend, LocalBackend, SchedulerLost
from study.run.progress_bar import Progress, format_duration
from study.run.runner import Narrowing, estimate_s, plan, run_study


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``study run``."""
    shipped = ", ".join(shipped_experiments())
    parser = subparsers.add_parser(
        "run",
        help=COMMANDS["run"],
        description=(
            "Run every (map, query) unit of EXPERIMENT as an OMPL Benchmark of all its planner "
            "configurations, and write DIR: logs/ (OMPL logs), results.db (Planner Arena's "
            "SQLite format), runs.parquet (one row per run), manifest.json. Each unit is "
            "committed as it finishes: an interrupted run loses only the units in flight and "
            "--resume continues it."
        ),
    )
    parser.add_argument(
        "experiment", metavar="EXPERIMENT", help=f"a shipped experiment ({shipped}) or a YAML file"
    )
    parser.add_argument(
        "--out", type=Path, metavar="DIR", help="results folder (default: results/<experiment>/)"
    )
    parser.add_argument(
        "--workers",
        type=positive_int,
        metavar="N",
        help="local worker processes (default: the number of CPUs)",
    )
    parser.add_argument(
        "--scheduler",
        metavar="ADDRESS",
        help=(
            "run on a Dask cluster instead, e.g. tcp://10.0.0.5:8786, or tls://10.0.0.5:8786 "
            "with the certificates in Dask's configuration (see the README: whoever can reach "
            "the scheduler can run code on its workers)"
        ),
    )
    parser.add_argument("--resume", action="store_true", help="continue an interrupted run in DIR")
    parser.add_argument(
        "--dry-run", action="store_true", help="print the plan and an estimated time; run nothing"
    )
    parser.add_argument(
        "--planners",
        metavar="NAME,NAME",
        help="only these planner configurations of the experiment",
    )
    parser.add_argument(
        "--max-queries", type=positive_int, metavar="N", help="only the first N queries of each map"
    )
    parser.add_argument(
        "--runs",
        type=positive_int,
        metavar="N",
        help="runs per (query, planner) instead of the file's",
    )
    parser.set_defaults(func=run)


def _narrowing(args: argparse.Namespace) -> Narrowing:
    names = None
    if args.planners is not None:
        names = tuple(name.strip() for name in args.planners.split(",") if name.strip())
        if not names:
            raise UsageError("--planners needs at least one configuration name")
    return Narrowing(names, args.max_queries, args.runs)


def _print_plan(units, workers: int) -> None:
    maps: dict[str, int] = {}
    for unit in units:
        maps[unit.map] = maps.get(unit.map, 0) + 1
    runs = sum(u.runs * len(u.planners) for u in units)
    for name, count in maps.items():
        print(f"  {name}: {count} queries")
    configs = ", ".join(c.name for c in units[0].planners) if units else "none"
    print(f"planner configurations: {configs}")
    print(f"{len(units)} units, {runs} runs")
    estimate = format_duration(estimate_s(units, workers))
    print(f"estimated time on {workers} worker(s): about {estimate}")


def run(args: argparse.Namespace) -> int:
    """Run (or plan) the experiment; prints a summary."""
    experiment = load_experiment(args.experiment)
    narrowing = _narrowing(args)
    out = args.out or Path("results") / experiment.name
    units = plan(experiment, narrowing)
    if args.scheduler and args.workers:
        raise UsageError("--workers sets local processes; with --scheduler the cluster decides")
    if args.dry_run:
        print(f"{experiment.name} ({experiment.path}) -> {out}")
        _print_plan(units, args.workers or LocalBackend().workers)
        return 0
    backend = DaskBackend(args.scheduler) if args.scheduler else LocalBackend(args.workers)
    try:
        summary = run_study(
            experiment,
            out,
            backend,
            narrowing=narrowing,
            resume=args.resume,
            progress=lambda units, runs: Progress(units, runs),
            units=units,
        )
    except SchedulerLost as lost:
        print(
            f"study run: {lost}; the committed units are kept; continue on it (or a new "
            f"cluster's scheduler) with: {_resume_command(args, out)}",
            file=sys.stderr,
        )
        return 1
    finally:
        backend.close()
    print(
        f"{experiment.name}: {summary.units_committed} units committed "
        f"({summary.units_already_done} already done, {summary.units_failed} failed), "
        f"{summary.runs} runs in {format_duration(summary.wall_s)} -> {out}"
    )
    for failure in summary.failures:
        print(f"  failed: {failure['benchmark']}: {failure['error']}", file=sys.stderr)
    return 1 if summary.failures else 0


def _resume_command(args: argparse.Namespace, out: Path) -> str:
    """The ``study run`` command that continues this run in ``out``."""
    words = ["study", "run", args.experiment, "--out", str(out)]
    for option, value in (
        ("--planners", args.planners),
        ("--max-queries", args.max_queries),
        ("--runs", args.runs),
        ("--scheduler", args.scheduler),
    ):
        if value is not None:
            words += [option, str(value)]
    return shlex.join([*words, "--resume"])


USER_ERRORS = (ExperimentError, BackendError, UsageError)
