"""The examples in the planners' docstrings run and give what they show."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = [
    "planners",
    "planners.api",
    "planners.registry",
    "planners.validation",
    "planners.arcs",
    "planners.nav2_simple",
    "planners.smoothers",
    "planners.polyline",
]


@pytest.mark.parametrize("name", MODULES)
def test_docstring_examples(name):
    result = doctest.testmod(importlib.import_module(name), optionflags=doctest.ELLIPSIS)
    assert result.attempted > 0 and result.failed == 0
