"""``study report``: statistics, tables and figures of a results folder."""

from __future__ import annotations

import argparse
from pathlib import Path

from study.report import ResultsError, write_report


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``study report``."""
    parser = subparsers.add_parser(
        "report",
        help="write report.md, report.html and figures for a results folder",
        description=(
            "Read a `study run` results folder (runs.parquet, paths.parquet, manifest.json) "
            "and write report.md, a self-contained report.html and figures/ (PNG and PDF): "
            "success rates, medians with bootstrap intervals, paired comparisons; for the "
            "paper's maps also table2.csv/table2.md, the paper's claims checked and its "
            "figures. Runs no planner."
        ),
    )
    parser.add_argument("results", type=Path, metavar="RESULTS_DIR", help="a `study run` folder")
    parser.add_argument(
        "--out", type=Path, metavar="DIR", help="where to write (default: RESULTS_DIR)"
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Write the report; prints the files written."""
    for path in write_report(args.results, args.out):
        print(path)
    return 0


USER_ERRORS = (ResultsError,)
