"""``study reproduce``: the paper's study, from planners to Table II, figures and report."""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from study.commands import COMMANDS
from study.commands._args import positive_int, utf8_path
from study.commands.report import (
    add_page_option,
    add_readme_option,
    add_rule_options,
    command_words,
    rule_from,
)
from study.errors import UsageError
from study.experiment import load_experiment
from study.report import write_report
from study.report.page import has_summary_markers, summary_markers
from study.results import ResultsError
from study.run.backends import LocalBackend
from study.run.folder_lock import writer_lock
from study.run.progress_bar import Progress
from study.run.runner import Narrowing, identity, run_study, stored_identity

# --quick: the paper query and two random queries per map, one run each (about a minute).
QUICK = Narrowing(max_queries=3, runs=1)

# A checkout's results page and README, relative to the folder the command runs in: written by
# default when the full study is reported from its default folder there.
PAGE = Path("docs") / "results" / "paper.md"


README = Path("README.md")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``study reproduce``."""
    parser = subparsers.add_parser(
        "reproduce",
        help=COMMANDS["reproduce"],
        description=(
            "Run the `paper` experiment (every configuration on the paper's three maps) and "
            "write into DIR: the results (OMPL logs, results.db, runs.parquet), table2.csv, "
            "table2.md, figures/fig1..fig9 and more (PNG and PDF), report.md and report.html. "
            "Units already in DIR from the same experiment are kept, so an interrupted "
            "reproduction continues where it stopped. Run in a checkout (a folder with docs/) "
            f"without --quick or --out, it also writes the results page {PAGE.as_posix()} and "
            f"the summary between the paper's results-summary markers of {README}, if it has "
            "them."
        ),
    )
    parser.add_argument(
        "--quick",
        action="store_true",
        help="three queries per map and one run each (default DIR: results/paper-quick)",
    )
    parser.add_argument(
        "--reuse", action="store_true", help="run nothing: report from the results in DIR"
    )
    parser.add_argument(
        "--out", type=Path, metavar="DIR", help="default: results/paper (or results/paper-quick)"
    )
    parser.add_argument("--workers", type=positive_int, metavar="N", help="local worker processes")
    add_page_option(parser, f"default: {PAGE.as_posix()} as the description says")
    add_readme_option(parser, f"here: paper; default: {README} as the description says")
    add_rule_options(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run (unless --reuse) and report; prints a summary and the files written."""
    # Where the page and the summary go is checked before the run, not after it.
    page, readme = targets(args)
    experiment = load_experiment("paper")
    narrowing = QUICK if args.quick else Narrowing()
    out = args.out or Path("results") / ("paper-quick" if args.quick else "paper")
    stored = stored_identity(out)
    if args.reuse:
        check_reusable(out, stored, identity(experiment, narrowing))
    else:
        if stored is not None and stored != identity(experiment, narrowing):
            # Results of other code or settings are kept aside, never mixed in or deleted;
            # not while another process writes them.
            with writer_lock(out):
                aside = out.with_name(f"{out.name}.previous-{time.strftime('%Y%m%d-%H%M%S')}")
                out.rename(aside)
            print(f"{out} held a run of other code or settings; moved it to {aside}")
        backend = LocalBackend(args.workers)
        summary = run_study(
            experiment,
            out,
            backend,
            narrowing=narrowing,
            resume=True,
            progress=lambda units, runs: Progress(units, runs),
        )
        print(
            f"paper: {summary.units_committed} units run, {summary.units_already_done} kept "
            f"from before, {summary.units_failed} failed -> {out}"
        )
    for path in write_report(
        out, rule=rule_from(args), page=page, summary=readme, command=_command(args)
    ):
        print(path)
    return 1 if not args.reuse and summary.failures else 0


def targets(args: argparse.Namespace) -> tuple[Path | None, Path | None]:
    """The results page and the README to write: those given, or, for the full study reported
    from its default folder in a checkout (a folder with ``docs/``), :data:`PAGE` and
    :data:`README` (the README only where it has the summary's markers)."""
    for option, path in (("--page", args.page), ("--readme", args.readme)):
        if path is not None:
            utf8_path(path, option, "choose a path whose name is UTF-8")
    checkout = not args.quick and args.out is None and PAGE.parents[1].is_dir()
    page = args.page or (PAGE if checkout else None)
    readme = args.readme
    if readme is not None and not has_summary_markers(readme, "paper"):
        start, end = summary_markers("paper")
        raise UsageError(
            f"--readme {readme}: not a readable file with the lines {start} and {end}, between "
            "which the summary goes"
        )
    if readme is None and checkout and has_summary_markers(README, "paper"):
        readme = README
    return page, readme


def _command(args: argparse.Namespace) -> str:
    words = [
        "reproduce",
        *(["--quick"] if args.quick else []),
        *(["--reuse"] if args.reuse else []),
    ]
    if args.out is not None:
        words += ["--out", args.out]
    return command_words(args, *words)


def check_reusable(out: Path, stored: dict | None, wanted: dict) -> None:
    """Refuse to report from ``out`` unless it holds a run of the experiment file and the
    narrowing of ``wanted`` (the code may differ: the report names the code that ran).

    Parameters
    ----------
    out : Path
        The results folder.
    stored : dict or None
        Its :func:`~study.run.runner.stored_identity`.
    wanted : dict
        The paper run's :func:`~study.run.runner.identity` with these options.

    Raises
    ------
    ResultsError
        ``out`` holds no results.
    UsageError
        They are of another experiment, another version of its file, or other settings.
    """
    if stored is None:
        raise ResultsError(f"{out}: no results to reuse; run `study reproduce` first")
    before, now = stored.get("experiment") or {}, wanted["experiment"]
    if before.get("name") != now["name"]:
        raise UsageError(
            f"{out} holds a run of the experiment {before.get('name')!r}, not {now['name']!r}: "
            "choose the folder of a `study reproduce` run with --out"
        )
    if before.get("sha256") != now["sha256"]:
        raise UsageError(
            f"{out} holds a run of another version of {now['file']} (SHA-256 "
            f"{str(before.get('sha256'))[:16]}…, now {now['sha256'][:16]}…): run `study "
            "reproduce` without --reuse to run the current one"
        )
    if stored.get("narrowing") != wanted["narrowing"]:
        raise UsageError(
            f"{out} holds a run with other settings (narrowing {stored.get('narrowing')}; "
            f"with these options {wanted['narrowing']}): add or drop --quick, or choose "
            "another --out"
        )


USER_ERRORS = (ResultsError, UsageError)
