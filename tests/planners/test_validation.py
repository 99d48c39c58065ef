"""``validate_path`` must catch every kind of illegal path, and nothing else."""

from __future__ import annotations

import math

import numpy as np
import pytest

from planners import PathValidationError, validate_path

OCC = np.array(
    [
        [0, 0, 0, 0],
        [0, 1, 0, 0],
        [0, 0, 0, 1],
    ],
    dtype=bool,
)


def test_legal_path_returns_its_cost():
    path = [(0, 0), (1, 0), (2, 0), (3, 1), (2, 1), (2, 2)]
    assert validate_path(OCC, path) == pytest.approx(4 + math.sqrt(2))
    assert validate_path(OCC, path, start=(0, 0), goal=(2, 2), cost=4 + math.sqrt(2)) > 0


def test_single_cell_path():
    assert validate_path(OCC, [(3, 0)], start=(3, 0), goal=(3, 0), cost=0.0) == 0.0


@pytest.mark.parametrize(
    ("path", "kwargs", "message"),
    [
        ([], {}, "empty"),
        ([(0, 0.5)], {}, "integer cells"),
        ([(0, 0), (1, 0)], {"start": (1, 0)}, "starts at"),
        ([(0, 0), (1, 0)], {"goal": (0, 0)}, "ends at"),
        ([(0, 0), (-1, 0)], {}, r"cell 1 \(-1, 0\) is outside the 4x3 map"),
        ([(0, 0), (0, 3)], {}, "outside"),
        ([(0, 1), (1, 1)], {}, r"cell 1 \(1, 1\) is blocked"),
        ([(0, 0), (2, 0)], {}, "not a move"),
        ([(0, 0), (0, 0)], {}, "not a move"),
        ([(2, 1), (3, 0)], {"movement": "4"}, "not a move of model '4'"),
        ([(0, 0), (1, 1)], {}, "blocked"),
        ([(1, 0), (0, 1)], {}, "cuts the corner"),
        ([(2, 1), (3, 2)], {}, "blocked"),
        ([(2, 2), (3, 1)], {}, "cuts the corner"),
        ([(0, 0), (1, 0)], {"cost": 1.5}, "differs"),
        ([(0, 0)], {"movement": "6"}, "unknown movement"),
    ],
)
def test_illegal_paths(path, kwargs, message):
    with pytest.raises(PathValidationError, match=message):
        validate_path(OCC, path, **kwargs)


def test_corner_cutting_model_allows_the_squeeze():
    assert validate_path(OCC, [(1, 0), (0, 1)], movement="8-corner-cutting") == pytest.approx(
        math.sqrt(2)
    )
    with pytest.raises(PathValidationError, match="cuts the corner"):
        validate_path(OCC, [(1, 0), (0, 1)], movement="8")


def test_enter_cost_is_charged_for_every_cell_entered():
    extra = np.arange(12, dtype=float).reshape(3, 4)
    path = [(0, 0), (1, 0), (2, 0)]
    assert validate_path(OCC, path, enter_cost=extra, cost=2 + 1 + 2) == 5.0
