"""The study's reports: :func:`build_report` (results → document, nothing drawn) and
:func:`write_report` (the files: Table II, figures, ``report.md``, ``report.html``)."""

from study.report.build import Report, build_report
from study.report.write import write_report

__all__ = ["Report", "build_report", "write_report"]
