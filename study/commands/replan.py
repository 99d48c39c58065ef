"""``study replan``: run an experiment's replanning episodes into a results folder and write
their report."""

from __future__ import annotations

import argparse
import dataclasses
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
from study.experiment import ExperimentError, load_experiment
from study.replan.episodes import build_episodes
from study.replan.store import load_replanning, run_replanning
from study.report.build import Report
from study.report.document import FIGURE_DIR, Document
from study.report.page import check_summary_file, write_page, write_summary
from study.report.replanning import replanning_section
from study.results import read_manifest
from study.run.runner import Narrowing
from study.stats import Rule

# --quick: the random episodes of each map's first query only (the hand-written ones all run).
QUICK_QUERIES = 1


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``study replan``."""
    parser = subparsers.add_parser(
        "replan",
        help=COMMANDS["replan"],
        description=(
            "Run every replanning episode of EXPERIMENT (its `episodes` section) with every "
            "planner configuration, each driving its own robot, and write DIR: replans.parquet "
            "(one row per configuration, episode and tick), replan_events.parquet, "
            "episodes.parquet (one row per configuration and episode), manifest.json, and "
            "report.md / report.html with its figures. Each episode is committed as it "
            "finishes: --resume continues an interrupted run."
        ),
    )
    parser.add_argument(
        "experiment", metavar="EXPERIMENT", help="a shipped experiment or a YAML file"
    )
    parser.add_argument(
        "--out", type=Path, metavar="DIR", help="results folder (default: results/<experiment>/)"
    )
    parser.add_argument("--resume", action="store_true", help="continue an interrupted run in DIR")
    parser.add_argument(
        "--quick",
        action="store_true",
        help="only the random episodes of each map's first query (the hand-written ones all run)",
    )
    parser.add_argument(
        "--max-queries",
        type=positive_int,
        metavar="N",
        help="only the random episodes of the first N queries of each map",
    )
    parser.add_argument(
        "--planners",
        metavar="NAME,NAME",
        help="only these configurations (hysteresis ones by name, e.g. astar+hysteresis-1.1)",
    )
    add_page_option(parser, "default: none; the shipped study's is docs/results/replanning.md")
    add_readme_option(parser, "default: none")
    add_rule_options(parser)
    parser.set_defaults(func=run)


def _narrow(episodes, names: tuple[str, ...] | None):
    if names is None:
        return episodes
    valid = [c.name for c in episodes[0].configurations] if episodes else []
    unknown = [n for n in names if n not in valid]
    if unknown:
        raise UsageError(
            f"--planners: no configuration {', '.join(map(repr, unknown))}; "
            f"valid: {', '.join(valid)}"
        )
    return [
        dataclasses.replace(e, configurations=tuple(c for c in e.configurations if c.name in names))
        for e in episodes
    ]


def write_replanning_report(
    folder: Path,
    title: str,
    rule: Rule = Rule(),
    *,
    page: Path | None = None,
    summary: Path | None = None,
    command: str = "study replan",
) -> list[Path]:
    """``report.md`` and ``report.html`` (and their figure) of a replanning results folder;
    with ``page`` its results page (:func:`study.report.page.write_page`), with ``summary``
    the summary in that Markdown file (:func:`study.report.page.write_summary`)."""
    from study.figures import save_figure

    ticks, changes, episodes = load_replanning(folder)
    doc = Document(f"{title}: replanning episodes")
    answer = replanning_section(doc, ticks, changes, episodes, rule)
    written = []
    for name, frame in doc.attachments.items():
        (folder / name).parent.mkdir(parents=True, exist_ok=True)
        frame.to_csv(folder / name, index=False)
        written.append(folder / name)
    for block in doc.figures():
        written += save_figure(block.draw(), folder / FIGURE_DIR, block.name)
    (folder / "report.md").write_text(doc.markdown())
    (folder / "report.html").write_text(doc.html(folder))
    written += [folder / "report.md", folder / "report.html"]
    report = Report(doc, findings=(answer,) if answer else ())
    manifest = read_manifest(folder)
    if page is not None:
        written += write_page(report, manifest, folder, page, command=command)
    if summary is not None:
        n = episodes[["map", "episode"]].drop_duplicates().shape[0]
        what = (
            f"{n:,} replanning episodes on {episodes['map'].nunique()} maps, "
            f"{episodes['configuration'].nunique()} configurations"
        )
        written.append(write_summary(summary, report, what, manifest, page=page, command=command))
    return written


def run(args: argparse.Namespace) -> int:
    """Run the episodes, then write the report; prints a summary line."""
    for option, path in (("--out", args.out), ("--page", args.page), ("--readme", args.readme)):
        if path is not None:
            utf8_path(path, option, "choose a path whose name is UTF-8")
    experiment = load_experiment(args.experiment)
    # Before the episodes run: a summary file without the markers is a usage mistake.
    check_summary_file(args.readme, experiment.name)
    if args.quick and args.max_queries:
        raise UsageError("--quick is --max-queries 1: give one of them")
    max_queries = QUICK_QUERIES if args.quick else args.max_queries
    names = None
    if args.planners is not None:
        names = tuple(n.strip() for n in args.planners.split(",") if n.strip())
        if not names:
            raise UsageError("--planners needs at least one configuration name")
    episodes = _narrow(build_episodes(experiment, max_random=max_queries), names)
    out = args.out or Path("results") / experiment.name
    done = []
    manifest = run_replanning(
        experiment,
        episodes,
        out,
        narrowing=Narrowing(names, max_queries, None),
        resume=args.resume,
        progress=done.append,
    )
    words = [*(["--quick"] if args.quick else []), *(["--out", out] if args.out else [])]
    if args.max_queries:
        words += ["--max-queries", args.max_queries]
    if args.planners is not None:
        words += ["--planners", args.planners]
    command = command_words(args, "replan", args.experiment, *words)
    for path in write_replanning_report(
        Path(out),
        experiment.name,
        rule_from(args),
        page=args.page,
        summary=args.readme,
        command=command,
    ):
        print(path)
    configs = len(episodes[0].configurations) if episodes else 0
    print(
        f"{experiment.name}: {len(episodes)} episodes x {configs} configurations "
        f"({manifest['episodes_already_done']} already done) in {manifest['wall_s']:.1f} s "
        f"-> {out}"
    )
    return 0


USER_ERRORS = (ExperimentError, UsageError)
