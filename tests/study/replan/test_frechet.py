"""The discrete Fréchet distance against its recursive definition (Eiter & Mannila 1994)."""

from __future__ import annotations

import functools
import math

import numpy as np
import pytest

from study.replan.frechet import frechet


def recursive_frechet(p, q) -> float:
    """c(i, j) = max(d(p_i, q_j), min(c(i-1, j), c(i-1, j-1), c(i, j-1))), as written."""

    @functools.cache
    def c(i, j):
        d = math.dist(p[i], q[j])
        if i == 0 and j == 0:
            return d
        if i == 0:
            return max(c(0, j - 1), d)
        if j == 0:
            return max(c(i - 1, 0), d)
        return max(min(c(i - 1, j), c(i - 1, j - 1), c(i, j - 1)), d)

    return c(len(p) - 1, len(q) - 1)


@pytest.mark.parametrize("seed", range(40))
def test_frechet_equals_the_recursive_definition_on_small_paths(seed):
    rng = np.random.default_rng(seed)
    p = rng.integers(0, 8, size=(int(rng.integers(1, 9)), 2))
    q = rng.integers(0, 8, size=(int(rng.integers(1, 9)), 2))
    expected = recursive_frechet([tuple(v) for v in p.tolist()], [tuple(v) for v in q.tolist()])
    assert frechet(p, q) == pytest.approx(expected, abs=1e-12)
    assert frechet(q, p) == pytest.approx(expected, abs=1e-12)


def test_frechet_of_known_cases():
    line = np.array([[0, 0], [1, 0], [2, 0], [3, 0]])
    assert frechet(line, line) == 0.0
    assert frechet(line, line + np.array([0, 2])) == 2.0
    # Walked backwards, the ends must be matched to the far ends: 3.
    assert frechet(line, line[::-1]) == 3.0
    with pytest.raises(ValueError, match="non-empty"):
        frechet(line, np.zeros((0, 2)))
