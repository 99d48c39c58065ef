"""Writing a report: Table II as CSV and Markdown, every figure as PNG and PDF, ``report.md``
and a self-contained ``report.html``; on request, the results page of the documentation and
the summary in a README (:mod:`study.report.page`)."""

from __future__ import annotations

import json
from pathlib import Path

from study.errors import UsageError
from study.figures import save_figure
from study.report.build import build_report
from study.report.document import FIGURE_DIR
from study.report.ompl_progress import load_progress
from study.report.page import check_summary_file, runs_words, write_page, write_summary
from study.results import atomic_write_text, load_results
from study.stats import Rule

# Written into a report folder other than the results folder, naming the results folder it
# reports on: a later report of those results may overwrite the folder, nothing else may.
MARKER = ".study-report.json"


def write_report(
    folder: str | Path,
    out: str | Path | None = None,
    rule: Rule = Rule(),
    *,
    page: str | Path | None = None,
    summary: str | Path | None = None,
    command: str = "study report",
) -> list[Path]:
    """Write the report of the results folder ``folder`` into ``out`` (default: ``folder``).

    An ``out`` other than ``folder`` must be new, empty, or a folder that an earlier report of
    the same results folder wrote: the report marks it with ``.study-report.json``.

    Parameters
    ----------
    folder, out : str or pathlib.Path
        The results folder, and where the report goes.
    rule : Rule
        When a difference is called real.
    page : str or pathlib.Path, optional
        A results page to write as well (:func:`study.report.page.write_page`), its figures
        copied beside it.
    summary : str or pathlib.Path, optional
        A Markdown file whose summary block to rewrite
        (:func:`study.report.page.apply_summary`), linking ``page`` where there is one.
    command : str
        The command that writes the report, as the page and the summary name it.

    Returns
    -------
    list of pathlib.Path
        Every file written: ``.study-report.json`` in such an ``out``, ``table2.csv`` and
        ``table2.md`` for results of the paper's maps, the report's CSV tables
        (``tables/*.csv``), ``figures/<name>.png`` and ``.pdf``, ``report.md`` and
        ``report.html``; then the page and its figures, and ``summary``.

    Raises
    ------
    ResultsError
        ``folder`` is not a study's results, or holds no committed runs.
    UsageError
        ``out`` is a file, or holds files this report did not write; the page cannot be
        written; ``summary`` lacks the markers.
    """
    runs, paths, manifest = load_results(folder)
    check_summary_file(summary, manifest["experiment"]["name"])
    out = Path(out or folder)
    written = _prepare_out(Path(folder), out)
    report = build_report(runs, paths, manifest, rule, progress=load_progress(folder))
    if report.table2 is not None:
        report.table2.to_csv(out / "table2.csv", index=False)
        (out / "table2.md").write_text(report.table2_document.markdown())
        written += [out / "table2.csv", out / "table2.md"]
    for name, frame in report.document.attachments.items():
        (out / name).parent.mkdir(parents=True, exist_ok=True)
        table = frame() if callable(frame) else frame
        table.to_csv(out / name, index=False)
        written.append(out / name)
    for block in report.document.figures():
        written += save_figure(block.draw(), out / FIGURE_DIR, block.name)
    (out / "report.md").write_text(report.document.markdown())
    (out / "report.html").write_text(report.document.html(out))
    written += [out / "report.md", out / "report.html"]
    if page is not None:
        written += write_page(report, manifest, out, Path(page), command=command)
    if summary is not None:
        page = None if page is None else Path(page)
        what = runs_words(runs)
        written.append(write_summary(summary, report, what, manifest, page=page, command=command))
    return written


def _prepare_out(folder: Path, out: Path) -> list[Path]:
    """Check that the report may be written into ``out`` and create it; the marker written."""
    if out.exists() and not out.is_dir():
        raise UsageError(f"{out} is a file, not a folder: choose a folder for the report (--out)")
    if out.resolve() == folder.resolve():
        return []
    results = str(folder.resolve())
    try:
        if out.is_dir() and any(out.iterdir()):
            other = _report_of(out)
            if other is None:
                raise UsageError(
                    f"{out} is not empty and holds no report of {folder}: choose a new or "
                    "empty folder with --out (a report would overwrite report.md, figures/ …)"
                )
            if other != results:
                raise UsageError(
                    f"{out} holds the report of {other}, not of {folder}: choose a new or "
                    "empty folder with --out"
                )
        out.mkdir(parents=True, exist_ok=True)
        atomic_write_text(out / MARKER, json.dumps({"report_of": results}) + "\n")
    except OSError as exc:
        raise UsageError(f"cannot write the report into {out}: {exc.strerror}") from None
    return [out / MARKER]


def _report_of(out: Path) -> str | None:
    """The results folder whose report ``out`` holds (``None``: none, or not readable)."""
    try:
        return json.loads((out / MARKER).read_text())["report_of"]
    except (OSError, ValueError, KeyError, TypeError):
        return None
