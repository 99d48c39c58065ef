"""A report as a page of the documentation, and its findings in a few lines for a README.

The page (:func:`write_page`) is MyST Markdown that Sphinx builds: a header naming the code,
the run, the machine and the command that wrote it, then the report's first part as the
report itself has it (:meth:`study.report.document.Document.body_markdown`: the claims and
their verdicts, Table II, the figures and the words made from the numbers), its figures copied
into a folder beside the page. Nothing on it is typed by hand, so a number on the page is
always one that a command wrote.

The summary (:func:`summary_markdown`) is what a README says of the results: a sentence on
what was run, one line per claim with its verdict and the robot section's answer, written
between two marker comments of a Markdown file named by the experiment
(:func:`summary_markers`) by :func:`apply_summary`, which leaves the rest of the file as it was.
"""

from __future__ import annotations

import os
import shutil
from datetime import UTC, datetime
from pathlib import Path

import pandas as pd

from study.errors import UsageError
from study.report.build import Report
from study.results import atomic_write_text


def summary_markers(experiment: str) -> tuple[str, str]:
    """The lines between which an experiment's summary goes, so that one README can hold the
    summaries of several studies.

    >>> summary_markers("indoor")
    ('<!-- results-summary:indoor:start -->', '<!-- results-summary:indoor:end -->')
    """
    return (
        f"<!-- results-summary:{experiment}:start -->",
        f"<!-- results-summary:{experiment}:end -->",
    )


def figures_folder(page: Path) -> Path:
    """The folder of a page's figures: ``paper.md``'s are in ``paper-figures/`` beside it."""
    return page.with_name(f"{page.stem}-figures")


def narrowing_words(narrowing: dict | None) -> str:
    """A run's narrowing (the manifest's ``narrowing``) in words.

    >>> narrowing_words({"planners": None, "max_queries": 3, "runs": 1})
    'the first 3 queries of each map, 1 run each'
    >>> narrowing_words({"planners": None, "max_queries": None, "runs": None})
    'none (the whole experiment)'
    """
    narrowing = narrowing or {}
    parts = []
    if narrowing.get("planners"):
        parts.append("only " + ", ".join(f"`{p}`" for p in narrowing["planners"]))
    if narrowing.get("max_queries"):
        parts.append(f"the first {narrowing['max_queries']} queries of each map")
    if narrowing.get("runs"):
        runs = narrowing["runs"]
        parts.append(f"{runs} run{'s' if runs != 1 else ''} each")
    return ", ".join(parts) if parts else "none (the whole experiment)"


def _header(manifest: dict, command: str, written: datetime) -> list[str]:
    """The facts a reader needs to trust or redo the page, from the run's manifest."""
    prov = manifest.get("provenance", {})
    experiment = manifest["experiment"]
    state = "with uncommitted changes" if prov.get("dirty") else "no uncommitted changes"
    narrowing = narrowing_words(manifest.get("narrowing"))
    return [
        f"- **Written by**: `{command}`, {written.strftime('%Y-%m-%d %H:%M')} UTC",
        f"- **Code**: commit `{str(prov.get('commit', 'unknown'))[:12]}` ({state})",
        f"- **Run**: experiment `{experiment['name']}` (`{Path(experiment['file']).name}`, "
        f"SHA-256 `{experiment['sha256'][:16]}…`), narrowing: {narrowing}; "
        f"from {manifest.get('started_at')} to {manifest.get('finished_at')}; backend: "
        f"{manifest.get('engine')}",
        f"- **Machine**: `{prov.get('host')}`, {prov.get('cpu')}, {prov.get('cpu_count')} "
        f"cores; {prov.get('platform')}",
        f"- **Software**: Python {prov.get('python_version')}, OMPL {prov.get('ompl_version')}, "
        f"numpy {prov.get('numpy_version')}, numba {prov.get('numba_version')}",
    ]


def page_markdown(
    report: Report, manifest: dict, *, command: str, figures: str, written: datetime
) -> str:
    """The results page of ``report`` (made from the results whose manifest is ``manifest``).

    Parameters
    ----------
    report : Report
        :func:`study.report.build_report` of the results.
    manifest : dict
        The results' ``manifest.json``.
    command : str
        The command that wrote the page, as a reader would type it.
    figures : str
        The folder of the page's figures, relative to the page.
    written : datetime
        When the page was written (UTC).

    Returns
    -------
    str
        MyST Markdown: a title, the header, the report's first part.
    """
    name = manifest["experiment"]["name"]
    lines = [f"# The {name} study", ""]
    lines += [
        f"Results of the `{name}` experiment, written by the command that ran or reported them; "
        "the report beside the results (`report.html`, `report.md`) has the appendix: every "
        "table, the CSV files and the other figures.",
        "",
        *_header(manifest, command, written),
        "",
    ]
    return "\n".join(lines) + "\n" + report.document.body_markdown(figures)


def write_page(
    report: Report,
    manifest: dict,
    report_folder: Path,
    page: Path,
    *,
    command: str,
    written: datetime | None = None,
) -> list[Path]:
    """Write ``page`` (:func:`page_markdown`) and copy its figures from ``report_folder`` (where
    :func:`study.report.write_report` drew them) into :func:`figures_folder`, removing the
    PNG files there that the page no longer shows.

    Returns
    -------
    list of pathlib.Path
        The figures copied and the page.

    Raises
    ------
    UsageError
        The page or its figures' folder cannot be written.
    """
    page = Path(page)
    folder = figures_folder(page)
    blocks = report.document.figures(body=True)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        copied = []
        for block in blocks:
            target = folder / f"{block.name}.png"
            shutil.copyfile(Path(report_folder) / block.png, target)
            copied.append(target)
        for stale in set(folder.glob("*.png")) - set(copied):
            stale.unlink()
        text = page_markdown(
            report,
            manifest,
            command=command,
            figures=folder.name,
            written=written or datetime.now(UTC),
        )
        atomic_write_text(page, text)
    except OSError as exc:
        raise UsageError(
            f"cannot write the results page {page}: {exc.strerror or exc}: choose another "
            "file with --page"
        ) from None
    return [*copied, page]


def runs_words(runs: pd.DataFrame) -> str:
    """What a runs table holds, in words.

    >>> runs_words(pd.DataFrame({"unit_key": ["a", "a", "b"], "map": ["m", "m", "n"],
    ...                          "planner_config": ["x", "y", "x"]}))
    '2 queries on 2 maps, 2 planner configurations, 3 runs'
    """
    return (
        f"{runs['unit_key'].nunique():,} queries on {runs['map'].nunique()} maps, "
        f"{runs['planner_config'].nunique()} planner configurations, {len(runs):,} runs"
    )


def summary_markdown(
    report: Report, what: str, manifest: dict, *, command: str, link: str | None = None
) -> str:
    """A few lines on what the results find: what was run, where the results hold the
    paper's claims each claim with its verdict (the lines of the report's claims table), and
    the report's findings in words.

    Parameters
    ----------
    report : Report
        :func:`study.report.build_report` of the results.
    what : str
        What was run, in words (:func:`runs_words` of a runs table).
    manifest : dict
        Their ``manifest.json``.
    command : str
        The command that writes the summary.
    link : str, optional
        The results page, relative to the file the summary goes into.
    """
    where = (
        f" [The results page]({link}) has every number, the code and the machine." if link else ""
    )
    lines = [
        f"The `{manifest['experiment']['name']}` study as `{command}` last wrote it: {what}."
        + where
    ]
    if report.claims is not None:
        lines[0] += (
            " The paper's claims, each decided as it is stated, on the paper's maps as "
            "reconstructed here:"
        )
        lines += ["", *(f"- **{row.verdict}**: {row.claim}." for row in report.claims.itertuples())]
    for finding in report.findings:
        lines += ["", finding]
    return "\n".join(lines) + "\n"


def has_summary_markers(file: Path, experiment: str) -> bool:
    """Whether the Markdown file ``file`` exists and has both of the experiment's
    :func:`summary_markers`."""
    try:
        text = Path(file).read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError):
        return False
    return all(marker in text for marker in summary_markers(experiment))


def apply_summary(file: Path, summary: str, experiment: str) -> None:
    """Put ``summary`` between the experiment's :func:`summary_markers` in the Markdown file
    ``file`` (each on a line of its own), replacing what was there and leaving the rest of the
    file unchanged.

    Raises
    ------
    UsageError
        ``file`` cannot be read or written, or lacks the markers (or has them out of order,
        or more than once).
    """
    file = Path(file)
    start, end = summary_markers(experiment)
    try:
        text = file.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise UsageError(f"cannot read {file}: {getattr(exc, 'strerror', None) or exc}") from None
    if text.count(start) != 1 or text.count(end) != 1:
        raise UsageError(
            f"{file}: expected the lines {start} and {end} once each, to write the results' "
            "summary between them"
        )
    before, rest = text.split(start)
    if end not in rest:
        raise UsageError(f"{file}: {end} comes before {start}")
    after = rest.split(end)[1]
    try:
        atomic_write_text(file, f"{before}{start}\n{summary}{end}{after}")
    except OSError as exc:
        raise UsageError(f"cannot write {file}: {exc.strerror}") from None


def write_summary(
    file: Path, report: Report, what: str, manifest: dict, *, page: Path | None, command: str
) -> Path:
    """Rewrite ``file``'s summary of the results (:func:`summary_markdown` between the
    experiment's :func:`summary_markers`), linking the results page ``page`` if there is one,
    relative to ``file``; returns ``file``."""
    file = Path(file)
    link = None
    if page is not None:
        link = Path(os.path.relpath(Path(page).resolve(), file.resolve().parent)).as_posix()
    text = summary_markdown(report, what, manifest, command=command, link=link)
    apply_summary(file, text, manifest["experiment"]["name"])
    return file


def check_summary_file(file: Path | None, experiment: str) -> None:
    """Refuse, before anything runs or is written, a summary file without the experiment's
    :func:`summary_markers`.

    Raises
    ------
    UsageError
        ``file`` is not a readable Markdown file with both markers.
    """
    if file is not None and not has_summary_markers(Path(file), experiment):
        start, end = summary_markers(experiment)
        raise UsageError(
            f"{file}: not a readable file with the lines {start} and {end}, between which "
            f"the {experiment} study's summary goes"
        )
