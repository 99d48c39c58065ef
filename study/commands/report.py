"""``study report``: statistics, tables and figures of a results folder."""

from __future__ import annotations

import argparse
import shlex
from pathlib import Path

from study.commands import COMMANDS
from study.commands._args import number_type, utf8_path
from study.errors import UsageError
from study.report import write_report
from study.results import ResultsError
from study.stats import Rule

_probability = number_type(float, lambda v: 0.0 < v < 1.0, "a number between 0 and 1")
_fraction = number_type(float, lambda v: v >= 0.0, "a number >= 0 (0.05 = 5 %)")


def add_rule_options(parser: argparse.ArgumentParser) -> None:
    """``--alpha`` and ``--threshold``: when the report calls a difference real."""
    default = Rule()
    parser.add_argument(
        "--alpha",
        type=_probability,
        default=default.alpha,
        help=f"significance level after Holm's correction (default {default.alpha})",
    )
    parser.add_argument(
        "--threshold",
        type=_fraction,
        default=default.threshold,
        help=f"smallest median ratio change that counts (default {default.threshold} = 5 %%)",
    )


def rule_from(args: argparse.Namespace) -> Rule:
    """The :class:`study.stats.Rule` of the parsed ``--alpha`` and ``--threshold``."""
    return Rule(alpha=args.alpha, threshold=args.threshold)


def add_page_option(parser: argparse.ArgumentParser, default: str) -> None:
    """``--page FILE``: the results page of the documentation to write as well."""
    parser.add_argument(
        "--page",
        type=Path,
        metavar="FILE",
        help="also write FILE, a results page for the documentation (MyST Markdown: the "
        "report's first part under a header naming the code, run, machine and command), its "
        f"figures copied into FILE's stem + '-figures/' beside it ({default})",
    )


def add_readme_option(parser: argparse.ArgumentParser, default: str) -> None:
    """``--readme FILE``: the Markdown file whose summary of the results to rewrite."""
    parser.add_argument(
        "--readme",
        type=Path,
        metavar="FILE",
        help="rewrite the results' summary between FILE's lines "
        "<!-- results-summary:EXPERIMENT:start --> and <!-- results-summary:EXPERIMENT:end --> "
        f"(EXPERIMENT: the results' experiment name; {default})",
    )


def command_words(args: argparse.Namespace, *words: object) -> str:
    """The command as a reader would type it again: ``study``, ``words``, and the options of
    :func:`add_rule_options`, :func:`add_page_option` and :func:`add_readme_option` that were
    given."""
    default = Rule()
    words = ["study", *words]
    if args.alpha != default.alpha:
        words += ["--alpha", f"{args.alpha:g}"]
    if args.threshold != default.threshold:
        words += ["--threshold", f"{args.threshold:g}"]
    if args.page is not None:
        words += ["--page", args.page]
    if args.readme is not None:
        words += ["--readme", args.readme]
    return shlex.join(str(w) for w in words)


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``study report``."""
    parser = subparsers.add_parser(
        "report",
        help=COMMANDS["report"],
        description=(
            "Read a `study run` results folder (runs.parquet, paths.parquet, manifest.json) "
            "and write report.md, a self-contained report.html and figures/ (PNG and PDF): "
            "success rates, medians with their intervals, paired comparisons; for the "
            "paper's maps also table2.csv/table2.md, the paper's claims checked and its "
            "figures. Runs no planner."
        ),
    )
    parser.add_argument("results", type=Path, metavar="RESULTS_DIR", help="a `study run` folder")
    parser.add_argument(
        "--out", type=Path, metavar="DIR", help="where to write (default: RESULTS_DIR)"
    )
    add_page_option(parser, "default: none; the indoor study's is docs/results/indoor.md")
    add_readme_option(parser, "default: none")
    add_rule_options(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Write the report; prints the files written."""
    for option, path in (("--out", args.out), ("--page", args.page), ("--readme", args.readme)):
        if path is not None:
            utf8_path(path, option, "choose a path whose name is UTF-8")
    extra = ["--out", args.out] if args.out is not None else []
    command = command_words(args, "report", args.results, *extra)
    for path in write_report(
        args.results,
        args.out,
        rule_from(args),
        page=args.page,
        summary=args.readme,
        command=command,
    ):
        print(path)
    return 0


USER_ERRORS = (ResultsError, UsageError)
