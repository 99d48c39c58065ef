"""Writing a report: Table II as CSV and Markdown, every figure as PNG and PDF, ``report.md``
and a self-contained ``report.html``."""

from __future__ import annotations

from pathlib import Path

from study.figures import save_figure
from study.report.build import build_report
from study.report.document import FIGURE_DIR
from study.report.progress import load_progress
from study.results import load_results
from study.stats import Rule


def write_report(
    folder: str | Path, out: str | Path | None = None, rule: Rule = Rule()
) -> list[Path]:
    """Write the report of the results folder ``folder`` into ``out`` (default: ``folder``).

    Returns every file written: ``table2.csv`` and ``table2.md`` for results of the paper's
    maps, the report's CSV tables (``tables/*.csv``), ``figures/<name>.png`` and ``.pdf``,
    ``report.md`` and ``report.html``.

    Raises
    ------
    ResultsError
        ``folder`` is not a study's results, or holds no committed runs.
    """
    runs, paths, manifest = load_results(folder)
    report = build_report(runs, paths, manifest, rule, progress=load_progress(folder))
    out = Path(out or folder)
    out.mkdir(parents=True, exist_ok=True)
    written: list[Path] = []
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
    return [*written, out / "report.md", out / "report.html"]
