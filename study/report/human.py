"""Numbers as a person reads them: the one formatting module of every table of the report.

Times in µs, ms or s with three significant digits; lengths and clearances in cells, with
metres beside them where the map's resolution is known; reductions as percentages; counts
with thousands separators; never scientific notation.

>>> duration(9.169e-05), duration(0.0123), duration(2.5)
('91.7 µs', '12.3 ms', '2.50 s')
>>> cells(23.14, 0.5), cells(23.14), percent(-61.5), count(12345.0)
('23.1 cells (11.6 m)', '23.1 cells', '−62 %', '12,345')
>>> p_value(3.2e-07), p_value(0.0412), ratio(0.4823)
('< 0.0001', '0.041', '0.482×')
"""

from __future__ import annotations

import math

from study.columns import COLUMNS

SIGNIFICANT = 3
MINUS = "\u2212"  # a typographic minus: "−62 %" reads as a number, "-62 %" as a dash
NO_VALUE = "—"
# The smallest p the tables print; below it, "< 0.0001" (an exact p that small is noise).
P_FLOOR = 1e-4


def missing(value: object) -> bool:
    """Whether ``value`` is no number (None, NaN, pandas' NA)."""
    try:
        return value is None or math.isnan(float(value))  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return True


def sig(value: float, digits: int = SIGNIFICANT) -> str:
    """``value`` with ``digits`` significant digits in positional notation (whole numbers of
    ``digits`` digits or more are rounded to units, with thousands separators).

    >>> sig(0.000123456), sig(1.0), sig(123456.7), sig(-0.5)
    ('0.000123', '1.00', '123,457', '−0.500')
    """
    if missing(value):
        return NO_VALUE
    value = float(value)
    if math.isinf(value):
        return "∞" if value > 0 else f"{MINUS}∞"
    if value == 0:
        return "0"
    magnitude = math.floor(math.log10(abs(value)))
    decimals = max(0, digits - 1 - magnitude)
    text = f"{value:,.{decimals}f}"
    # Rounding can reach the next power of ten (9.996 → 10.00): one decimal fewer then.
    if (
        decimals
        and len(text.replace("-", "").replace(",", "").replace(".", "").lstrip("0")) > digits
    ):
        text = f"{value:,.{decimals - 1}f}"
    return text.replace("-", MINUS)


def duration(seconds: float) -> str:
    """A time in µs below a millisecond, ms below a second, else s."""
    if missing(seconds):
        return NO_VALUE
    seconds = float(seconds)
    if abs(seconds) < 1e-3:
        return f"{sig(seconds * 1e6)} µs"
    if abs(seconds) < 1.0:
        return f"{sig(seconds * 1e3)} ms"
    return f"{sig(seconds)} s"


def cells(value: float, resolution_m: float | None = None) -> str:
    """A length or clearance in cells, and in metres where the resolution is known."""
    if missing(value):
        return NO_VALUE
    text = f"{sig(value)} cells"
    if resolution_m is not None and not missing(resolution_m):
        text += f" ({sig(float(value) * float(resolution_m))} m)"
    return text


def percent(value: float, digits: int = 0) -> str:
    """A percentage (of a reduction or a share) with a typographic minus."""
    if missing(value):
        return NO_VALUE
    if math.isinf(float(value)):
        return f"{sig(value)} %"
    text = f"{float(value):.{digits}f}"
    if float(text) == 0:  # no "−0 %"
        text = text.lstrip("-")
    return f"{text} %".replace("-", MINUS)


def count(value: float) -> str:
    """A count: whole, with thousands separators (a median of counts may end in .5)."""
    if missing(value):
        return NO_VALUE
    value = float(value)
    return f"{value:,.0f}" if value == round(value) else f"{value:,.1f}"


def ratio(value: float) -> str:
    """A ratio of two planners' values, ``0.482×``."""
    return NO_VALUE if missing(value) else f"{sig(value)}×"


def p_value(p: float) -> str:
    """A p-value with two significant digits, or ``< 0.0001``."""
    if missing(p):
        return NO_VALUE
    return f"< {P_FLOOR:g}" if float(p) < P_FLOOR else sig(p, 2)


def interval(low: float, high: float, fmt=sig) -> str:
    """An interval ``lo–hi`` in the format ``fmt``."""
    return f"{fmt(low)} to {fmt(high)}"


# Why a ratio has no interval, by its kind (`study.stats.ShiftEstimate`).
NO_INTERVAL = {
    "too few": "too few queries for an interval",
    "empty": "no interval: the test accepts no ratio",
    "no data": "no queries",
}


def ratio_interval(low: float, high: float, kind: str, fmt=sig) -> str:
    """A ratio's interval (of the kinds of `study.stats.ShiftEstimate`), or why it has none.

    >>> ratio_interval(0.5, 0.8, "exact"), ratio_interval(0.0, math.inf, "too few")
    ('0.500 to 0.800', 'too few queries for an interval')
    """
    return NO_INTERVAL[kind] if kind in NO_INTERVAL else interval(low, high, fmt)


def metric_value(metric: str, value: float, resolution_m: float | None = None) -> str:
    """``value`` of the runs-table column ``metric`` in its human unit (its column's ``unit``)."""
    unit = COLUMNS[metric].unit if metric in COLUMNS else ""
    if unit == "s":
        return duration(value)
    if unit == "cells":
        return cells(value, resolution_m)
    if unit == "count":
        return count(value)
    if unit == "m":
        return NO_VALUE if missing(value) else f"{sig(value)} m"
    if unit == "rad":
        return NO_VALUE if missing(value) else f"{sig(value)} rad"
    if unit == "MB":
        return NO_VALUE if missing(value) else f"{sig(value)} MB"
    if metric.endswith("_fraction"):
        return NO_VALUE if missing(value) else percent(100 * float(value), 1)
    return sig(value)
