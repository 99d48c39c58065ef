"""The cells a path passes: one exact function, against a dense-sampling oracle, the exact
collision check's rules, and its users (the safety metrics and the safety figures).

The oracle samples the polyline every ``ORACLE_STEP`` cell and takes the cells the samples lie
in. It is right only away from grid vertices and grid lines, where a path either crosses a cell
over more than a step or misses it; the random polylines keep ``MARGIN`` away from them. At an
exact grid vertex the rule is defined, not sampled: with corner cutting the path passes only the
cells it crosses; without, also the other cells around every grid vertex it goes through.
"""

from __future__ import annotations

import itertools
import re

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from maps import GridMap
from planners.costs.security import obstacle_influence
from planners.geometry.traversal import colliding_segments
from study import metrics
from study.figures import maps as map_figures
from study.metrics import path_metrics
from study.path_cells import passed_map_cells, path_cells, unsafe_path_cells

ORACLE_STEP = 2e-4
MARGIN = 2e-3


def oracle_cells(points, step=ORACLE_STEP):
    """The cells of the polyline's points every ``step`` cell, in order, each once (a sample on
    a grid vertex, a single point of four cells, is left out; within 1e-9, because rounding of
    the interpolation puts a sample meant for the vertex a hair into one of them)."""
    samples = [points[:1]]
    for a, b in itertools.pairwise(points):
        n = max(1, int(np.ceil(np.hypot(*(b - a)) / step)))
        t = np.linspace(0.0, 1.0, n + 1)[1:, None]
        samples.append(a + t * (b - a))
    samples = np.concatenate(samples)
    samples = samples[~np.all(np.abs(samples - np.round(samples)) < 1e-9, axis=1)]
    cells = np.floor(samples).astype(np.int64)
    _, first = np.unique(cells, axis=0, return_index=True)
    return cells[np.sort(first)]


def distance_to_grid_vertices(a, b):
    """The least distance between the segment ``ab`` and any grid vertex near it."""
    lo, hi = np.floor(np.minimum(a, b)) - 1, np.ceil(np.maximum(a, b)) + 1
    xs, ys = np.meshgrid(np.arange(lo[0], hi[0] + 1), np.arange(lo[1], hi[1] + 1))
    v = np.stack([xs.ravel(), ys.ravel()], axis=1)
    d = b - a
    t = np.clip(((v - a) @ d) / (d @ d), 0.0, 1.0)
    return float(np.hypot(*(a + t[:, None] * d - v).T).min())


def generic(points):
    """Whether the polyline keeps ``MARGIN`` away from grid vertices, and its vertices from grid
    lines: where sampling cannot miss a cell it passes."""
    off_lines = np.abs(points - np.round(points)).min() > MARGIN
    return off_lines and all(
        distance_to_grid_vertices(a, b) > MARGIN for a, b in itertools.pairwise(points)
    )


def random_grid(rng):
    h, w = rng.integers(4, 25, size=2)
    return GridMap(rng.random((h, w)) < rng.uniform(0.0, 0.4))


@given(seed=st.integers(0, 2**32 - 1))
@settings(max_examples=200, deadline=None)
def test_two_piece_polylines_match_dense_sampling(seed):
    rng = np.random.default_rng(seed)
    grid = random_grid(rng)
    points = rng.uniform((0, 0), (grid.width, grid.height), size=(3, 2))
    if not generic(points):
        return
    expected = oracle_cells(points).tolist()
    # away from grid vertices the two corner rules agree, and the order is the path's
    assert path_cells(points).tolist() == expected
    assert path_cells(points, corner_cutting=False).tolist() == expected


@given(
    seed=st.integers(0, 2**32 - 1),
    direction=st.tuples(st.integers(-3, 3), st.integers(-3, 3)).filter(lambda d: 0 not in d),
    before=st.integers(0, 11),
    after=st.integers(0, 11),
)
@settings(max_examples=300, deadline=None)
def test_through_a_grid_vertex(seed, direction, before, after):
    """A piece through a grid vertex exactly (coordinates on a 1/8 grid, so no rounding), then a
    random one: with corner cutting the path passes the cells it crosses, without it also the
    cells it only touches at a vertex."""
    rng = np.random.default_rng(seed)
    vertex = rng.integers(2, 20, size=2).astype(float)
    d = np.asarray(direction, dtype=float) / 8.0
    a, b = vertex - (2 * before + 1) * d, vertex + (2 * after + 1) * d  # off grid lines
    c = b + rng.uniform(-3, 3, size=2)
    if not generic(np.array([b, c])):
        return
    points = np.array([a, b, c])
    crossed = oracle_cells(points)
    assert path_cells(points).tolist() == crossed.tolist()
    # every grid vertex on the first piece, by exact integer arithmetic in eighths
    a8, b8 = np.rint(a * 8).astype(int), np.rint(b * 8).astype(int)
    touched = set(map(tuple, crossed.tolist()))
    for x in range(int(np.floor(min(a[0], b[0]))), int(np.ceil(max(a[0], b[0]))) + 1):
        for y in range(int(np.floor(min(a[1], b[1]))), int(np.ceil(max(a[1], b[1]))) + 1):
            p8 = np.array([8 * x, 8 * y])
            cross = (b8 - a8)[0] * (p8 - a8)[1] - (b8 - a8)[1] * (p8 - a8)[0]
            between = np.all(p8 >= np.minimum(a8, b8)) and np.all(p8 <= np.maximum(a8, b8))
            if cross == 0 and between:
                touched |= {(x - i, y - j) for i in (0, 1) for j in (0, 1)}
    strict = path_cells(points, corner_cutting=False)
    assert len(strict) == len(touched) and set(map(tuple, strict.tolist())) == touched


def test_by_hand():
    # a grid diagonal: the cells it crosses, or all four around each vertex it goes through
    assert path_cells([(0.5, 0.5), (2.5, 2.5)]).tolist() == [[0, 0], [1, 1], [2, 2]]
    assert sorted(path_cells([(0.5, 0.5), (1.5, 1.5)], corner_cutting=False).tolist()) == [
        [0, 0],
        [0, 1],
        [1, 0],
        [1, 1],
    ]
    # along a grid line, both rules: the cells on both sides of it
    for rule in (True, False):
        cells = path_cells([(0.5, 1.0), (2.5, 1.0)], corner_cutting=rule).tolist()
        assert sorted(cells) == [[0, 0], [0, 1], [1, 0], [1, 1], [2, 0], [2, 1]]
    # a point, a repeated point, a path that comes back: each cell once, in first-reached order
    assert path_cells([(3.2, 4.7)]).tolist() == [[3, 4]]
    assert path_cells([(0.5, 0.5), (0.5, 0.5), (1.5, 0.5), (0.5, 0.5)]).tolist() == [[0, 0], [1, 0]]


@given(seed=st.integers(0, 2**32 - 1), corner_cutting=st.booleans())
@settings(max_examples=200, deadline=None)
def test_a_path_is_free_exactly_when_the_cells_it_passes_are(seed, corner_cutting):
    """The exact collision check (planners.geometry.traversal) and the cells agree, under both
    rules, on grid moves between cell centres (through grid vertices) and on random pieces."""
    rng = np.random.default_rng(seed)
    grid = random_grid(rng)
    start = rng.integers((0, 0), (grid.width, grid.height))
    moves = rng.integers(-1, 2, size=(int(rng.integers(1, 8)), 2))
    centres = start + 0.5 + np.cumsum(np.vstack([[0, 0], moves]), axis=0)
    jitter = rng.uniform((0, 0), (grid.width, grid.height), size=(int(rng.integers(2, 5)), 2))
    for points in (centres, jitter):
        if np.any(np.all(np.diff(points, axis=0) == 0, axis=1)):
            continue  # a repeated point: the collision check has no piece to test
        free = not colliding_segments(grid.occupancy, points, corner_cutting).any()
        cells = path_cells(points, corner_cutting=corner_cutting)
        on_map = np.all((cells >= 0) & (cells < (grid.width, grid.height)), axis=1)
        cells_free = on_map.all() and not grid.occupancy[cells[:, 1], cells[:, 0]].any()
        assert free == cells_free


def test_metrics_and_figures_read_the_same_cells():
    assert map_figures.unsafe_path_cells is unsafe_path_cells
    assert metrics.unsafe_path_cells is unsafe_path_cells
    assert metrics.passed_map_cells is passed_map_cells


@given(seed=st.integers(0, 2**32 - 1), s=st.integers(1, 2))
@settings(max_examples=40, deadline=None)
def test_the_safety_figure_marks_what_the_metrics_count(seed, s):
    """The figure's caption and marks, the ``unsafe_cells`` column, and the safety cost, on
    random polylines."""
    rng = np.random.default_rng(seed)
    grid = random_grid(rng)
    points = rng.uniform((0, 0), (grid.width, grid.height), size=(int(rng.integers(2, 6)), 2))
    m = path_metrics(grid, points, safety_distance_cells=s, safety_factor=5.0)
    unsafe = unsafe_path_cells(grid, points, safety_distance_cells=s)
    assert m.unsafe_cells == len(unsafe)
    record = {"points_x": points[:, 0].tolist(), "points_y": points[:, 1].tolist()}
    fig = map_figures.safety_figure(grid, record, safety_distance_cells=s, title="t")
    caption = fig.axes[0].get_title().splitlines()[1]
    assert int(re.match(r"(\d+) unsafe", caption).group(1)) == m.unsafe_cells
    marks = [line for line in fig.axes[0].lines if line.get_label() == "unsafe node"]
    drawn = sorted(zip(*(marks[0].get_data() if marks else ([], [])), strict=True))
    assert drawn == sorted((x + 0.5, y + 0.5) for x, y in unsafe.tolist())
    # the safety cost: m · d over the passed cells after the start, the goal included
    influence = obstacle_influence(grid, 2 * s + 1)
    passed = passed_map_cells(grid, points)
    assert m.safety_cost == 5.0 * influence[passed[:, 1], passed[:, 0]].sum()
    start, goal = np.floor(points[[0, -1]]).astype(int)
    inner = [c for c in passed.tolist() if c != goal.tolist()]
    assert m.unsafe_cells == sum(influence[y, x] > 0 for x, y in inner)
    assert start.tolist() not in passed.tolist()


def test_the_safety_cost_of_a_grid_path_is_its_penalty():
    """A grid path's cells (diagonals touch two more cells at a vertex) charged once each."""
    occ = np.zeros((6, 6), bool)
    occ[2, 3] = True
    grid = GridMap(occ)
    cells = [(0, 0), (1, 1), (2, 2), (2, 3), (3, 4), (4, 4)]
    m = path_metrics(grid, np.asarray(cells) + 0.5, safety_factor=5.0)
    influence = obstacle_influence(grid, 3)
    assert m.safety_cost == 5.0 * sum(influence[y, x] for x, y in cells[1:])
    assert m.unsafe_cells == sum(influence[y, x] > 0 for x, y in cells[1:-1])
