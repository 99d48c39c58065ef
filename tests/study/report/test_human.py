"""The report's number formats: human units, never scientific notation."""

from __future__ import annotations

import math

from hypothesis import given
from hypothesis import strategies as st

from study.report import human

finite = st.floats(min_value=-1e12, max_value=1e12, allow_nan=False).filter(lambda v: v != 0)


@given(finite)
def test_three_significant_digits_in_positional_notation(value):
    text = human.sig(value)
    assert "e" not in text.lower()
    digits = text.replace(human.MINUS, "").replace(",", "").replace(".", "").lstrip("0")
    if abs(value) < 1000:
        assert len(digits) == 3, text
    parsed = float(text.replace(human.MINUS, "-").replace(",", ""))
    assert math.isclose(parsed, value, rel_tol=5.1e-3), text


@given(st.floats(min_value=1e-9, max_value=1e4))
def test_durations_pick_their_unit(seconds):
    text = human.duration(seconds)
    number, unit = text.split(" ")
    assert "e" not in number
    scale = {"µs": 1e-6, "ms": 1e-3, "s": 1.0}[unit]
    if unit != "s" and seconds >= 1e-6:  # 999.96 ms rounds to "1,000 ms"
        assert 1 <= float(number.replace(",", "")) <= 1000, text
    assert math.isclose(float(number.replace(",", "")) * scale, seconds, rel_tol=5.1e-3)


def test_lengths_clearances_and_percentages():
    assert human.cells(0.5, 0.05) == "0.500 cells (0.0250 m)"
    assert human.metric_value("min_clearance_cells", 1.0, None) == "1.00 cells"
    assert human.metric_value("search_time_s", 9.169e-05) == "91.7 µs"
    assert human.metric_value("expanded_nodes", 1234.0) == "1,234"
    assert human.metric_value("unsafe_fraction", 0.125) == "12.5 %"
    assert human.percent(-0.2) == "0 %" and human.percent(-61.5) == "−62 %"
    assert human.p_value(1e-9) == "< 0.0001" and human.missing(float("nan"))
