"""The study's reports: :func:`~study.report.build_report` (results → document, nothing drawn)
and :func:`~study.report.write_report` (the files: Table II, figures, ``report.md``,
``report.html``).

The two are loaded on first use, so that the formatting module :mod:`study.report.human` can be
imported by the paper's tables, which the report itself imports.
"""

from __future__ import annotations

import importlib

_EXPORTS = {
    "Report": "study.report.build",
    "build_report": "study.report.build",
    "write_report": "study.report.write",
}


def __getattr__(name: str):
    if name in _EXPORTS:
        return getattr(importlib.import_module(_EXPORTS[name]), name)
    raise AttributeError(f"module 'study.report' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted([*globals(), *_EXPORTS])


__all__ = ["Report", "build_report", "write_report"]
