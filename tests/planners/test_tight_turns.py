"""The smoothed curve's tight turns, counted by a compiled pass, are those of the numpy form
(:func:`planners.geometry.polyline.menger_curvatures` of
:func:`planners.geometry.polyline.resample`): the same curvature at every vertex, bit for bit, so
the same count at any bound."""

from __future__ import annotations

import numpy as np
import pytest

import maps
from planners import solve
from planners.geometry.polyline import menger_curvatures, resample
from planners.smoothing.smoothers import SAMPLE_STEP_CELLS, SMOOTHERS, _curvature_runs, tight_turns


def runs_of_numpy_form(points: np.ndarray, bound: float) -> int:
    tight = menger_curvatures(resample(points, SAMPLE_STEP_CELLS)) > bound
    return int(np.count_nonzero(tight[1:] & ~tight[:-1]) + (tight[:1].sum() if tight.size else 0))


def smoothed_curves() -> list[np.ndarray]:
    curves = []
    for name in ("paper-20x20", "paper-50x50"):
        grid = maps.load(name)
        for q in maps.entry(name).queries(grid)[:3]:
            for smoother in SMOOTHERS:
                result = solve("improved-hybrid-astar", grid, q.start, q.goal, smoother=smoother)
                curves.append(np.array(result.smoothed))
    return curves


def random_polylines() -> list[np.ndarray]:
    rng = np.random.default_rng(7)
    # pieces up to 3 cells long: resample divides most of them
    lines = [np.cumsum(rng.uniform(-2.0, 2.0, (n, 2)), axis=0) for n in (3, 4, 17, 60)]
    repeated = np.repeat(lines[2], 2, axis=0)  # coincident vertices: curvature 0
    return [*lines, repeated]


@pytest.mark.parametrize("kind", ["smoothed", "random"])
def test_the_compiled_count_is_the_numpy_forms_at_every_bound(kind):
    curves = smoothed_curves() if kind == "smoothed" else random_polylines()
    for points in curves:
        curvature = menger_curvatures(resample(points, SAMPLE_STEP_CELLS))
        # Bounds at each vertex's own curvature and one step below it: a vertex whose curvature
        # differed in its last bit would be tight on one side only.
        values = np.unique(curvature)
        bounds = [0.0, *values, *np.nextafter(values, -np.inf)]
        for bound in bounds:
            assert _curvature_runs(points, SAMPLE_STEP_CELLS, bound) == runs_of_numpy_form(
                points, bound
            ), (len(points), bound)


def test_short_and_read_only_inputs():
    for points in ([], [(0.5, 0.5)], [(0.5, 0.5), (9.5, 0.5)]):
        assert tight_turns(points, 0.5) == 0
    corner = np.array([(0.5, 0.5), (3.5, 0.5), (3.5, 3.5)])
    corner.setflags(write=False)  # as a result's smoothed curve
    assert tight_turns(corner, 0.5) == 1
