"""Texts and values as OMPL's log carries them: the one rule for every text written there,
and the Benchmark's name of a unit."""

from __future__ import annotations

import math
import re
from typing import Any

import numpy as np

from study.units import (
    Unit,
)

# What ends a line where the converter reads the log (Python's universal newlines).
_LINE_BREAK = re.compile(r"\r\n|\r|\n")


def utf8_text(text: str) -> str:
    r"""``text`` as UTF-8 can carry it (SQLite, Parquet, OMPL's log): the bytes of a file name
    that are not UTF-8, which Python holds as surrogate escapes, written as ``\xNN``.

    >>> utf8_text(b"room-\xff.map".decode("utf-8", "surrogateescape")), utf8_text("room 1.map")
    ('room-\\xff.map', 'room 1.map')
    """
    try:
        raw = text.encode("utf-8", "surrogateescape")
    except UnicodeEncodeError:  # a lone surrogate that stands for no byte
        return text.encode("utf-8", "backslashreplace").decode("utf-8")
    return raw.decode("utf-8", "backslashreplace")


def log_text(text: str) -> str:
    r"""A text as OMPL's log can carry it: the one rule for every text written there.

    :func:`utf8_text`; one line, because the converter reads the log line by line (a line
    break, ``\r`` included, becomes a space); no ";", the run values' separator (it becomes
    ","); no " = ", at which the converter splits a property and keeps only the part before a
    second one (it becomes " - "). The Parquet rows keep the text whole (only
    :func:`utf8_text`).

    >>> log_text("hall = east;\r\nlevel 2")
    'hall - east, level 2'
    """
    one_line = _LINE_BREAK.sub(" ", utf8_text(text).replace(";", ","))
    return one_line.replace(" = ", " - ")


def benchmark_name(unit: Unit) -> str:
    """The OMPL Benchmark's name of ``unit`` (:attr:`study.units.Unit.benchmark_name`) as its
    log carries it: :func:`log_text` with every blank as "_", because the converter keeps only
    the last word of the name's line.

    >>> from study.units import PlannerConfig
    >>> configs = (PlannerConfig("a", "astar"),)
    >>> benchmark_name(Unit("e", "my maps/a = b.map", "q", (0, 0), (1, 1), configs, seed=1))
    'e/my_maps/a_-_b.map/q'
    """
    return "".join("_" if char.isspace() else char for char in log_text(unit.benchmark_name))


def log_value(value: Any) -> str:
    """A run property's text: empty for missing values, else :func:`log_text`."""
    if value is None or (isinstance(value, float) and not math.isfinite(value)):
        return ""
    if isinstance(value, bool | np.bool_):
        return "1" if value else "0"
    if isinstance(value, float):
        return repr(value)
    return log_text(str(value))
