"""The per-map tables of the JPS scans: packed bit lines and JPS+ jump distances, checked
against the grid and against the online cell scans they stand in for."""

from __future__ import annotations

import numpy as np
import pytest

import maps
import planners
from planners import MOVEMENTS, PlannerConfigError
from planners.grid.movement import MODEL_4, model_code
from planners.grid.problem import make_problem
from planners.grid.tables import SPARE_BITS, bit_lines
from planners.search.jps.plus import jump_table
from planners.search.jps.scans import direction_code, event_lines, jump, stepping_lines

_EIGHT = [(dx, dy) for dy in (-1, 0, 1) for dx in (-1, 0, 1) if dx or dy]


def random_grid(seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    h, w = (int(v) for v in rng.integers(1, 140, size=2))
    occ = rng.random((h, w)) < rng.uniform(0.0, 0.5)
    occ[0, 0] = False
    return occ


@pytest.mark.parametrize("seed", range(5))
def test_bit_lines_hold_the_padded_grid(seed):
    occ = random_grid(seed)
    problem = make_problem(occ, (0, 0), (0, 0), "8")
    wp = problem.padded_width
    rows, cols = bit_lines(problem.free, wp)
    grid = problem.free.reshape(-1, wp)

    def unpack(lines, length):
        bits = np.unpackbits(lines.view(np.uint8), axis=1, bitorder="little").astype(bool)
        assert not bits[:, :SPARE_BITS].any() and not bits[:, SPARE_BITS + length :].any()
        return bits[:, SPARE_BITS : SPARE_BITS + length]

    assert (unpack(rows, wp) == grid).all()
    assert (unpack(cols, grid.shape[0]) == grid.T).all()


@pytest.mark.parametrize("movement", MOVEMENTS)
@pytest.mark.parametrize("seed", range(4))
def test_jps_plus_table_is_the_online_scan(movement, seed):
    # Every entry: +k where the cell scan (no target) finds a jump point k steps on; otherwise
    # -(legal steps before the dead end).
    occ = random_grid(seed)
    problem = make_problem(occ, (0, 0), (0, 0), movement)
    wp, model = problem.padded_width, model_code(movement)
    table = jump_table(problem.free, wp, model)
    free = problem.free
    no_target = np.uint64(free.size + wp)  # a cell no scan reaches
    for c in np.flatnonzero(free):
        y, x = divmod(int(c), wp)
        for dx, dy in _EIGHT if model != MODEL_4 else [d for d in _EIGHT if 0 in d]:
            k = jump(free, None, None, wp, model, np.uint64(c), x, y, dx, dy, no_target, -1, -1)
            entry = int(table[c, direction_code(dx, dy)])
            if k:
                assert entry == k, (x, y, dx, dy)
            else:
                assert entry <= 0 and _legal_steps(occ, x - 1, y - 1, dx, dy, movement) == -entry


def _legal_steps(occ, x, y, dx, dy, movement):
    h, w = occ.shape
    n = 0
    while True:
        nx, ny = x + dx, y + dy
        if not (0 <= nx < w and 0 <= ny < h) or occ[ny, nx]:
            return n
        if dx and dy and movement == "8" and (occ[y, nx] or occ[ny, x]):
            return n
        x, y, n = nx, ny, n + 1


def open_grid(seed: int) -> np.ndarray:
    """Mostly open (long diagonals, across several 64-cell words), with a few walls, blocks
    and single cells: the stepping scans' events of every kind."""
    rng = np.random.default_rng(seed)
    h, w = (int(v) for v in rng.integers(60, 150, size=2))
    occ = rng.random((h, w)) < rng.uniform(0.0, 0.03)
    for _ in range(int(rng.integers(0, 6))):
        x0, y0 = int(rng.integers(0, w)), int(rng.integers(0, h))
        occ[y0 : y0 + int(rng.integers(1, 30)), x0 : x0 + int(rng.integers(1, 4))] = True
    return occ


@pytest.mark.parametrize("movement", MOVEMENTS)
@pytest.mark.parametrize("seed", range(3))
def test_block_stepping_scans_are_the_cell_scans(movement, seed):
    # From every free cell along every stepping direction (diagonals; "4": verticals), the
    # scan on the stepping lines' events stops where the cell scan does, for a target the
    # scans cannot reach and for targets in the rows and columns they pass.
    occ = open_grid(seed) if seed else random_grid(7)
    rng = np.random.default_rng(seed)
    problem = make_problem(occ, (0, 0), (0, 0), movement)
    free, wp, model = problem.free, problem.padded_width, model_code(movement)
    events = (*event_lines(free, wp, model), stepping_lines(free, wp, model))
    cells = np.flatnonzero(free)
    targets = [0, *rng.choice(cells, size=min(6, cells.size), replace=False)]  # 0: blocked
    steps = [(0, 1), (0, -1)] if model == MODEL_4 else [d for d in _EIGHT if all(d)]
    for target in targets:
        ty, tx = divmod(int(target), wp)
        goal = (np.uint64(target), tx, ty)
        for c in rng.choice(cells, size=min(3000, cells.size), replace=False):
            y, x = divmod(int(c), wp)
            for dx, dy in steps:
                at = (wp, model, np.uint64(c), x, y, dx, dy, *goal)
                cell = jump(free, None, None, *at)
                block = jump(free, events, None, *at)
                assert cell == block, (x, y, dx, dy, tx, ty)


def test_jps_plus_table_is_made_once_per_map():
    grid = maps.load("paper-20x20")
    problem = make_problem(grid, (0, 0), (0, 0), "8")
    first = jump_table(problem.free, problem.padded_width, 1)
    again = make_problem(grid, (1, 0), (0, 0), "8")
    assert jump_table(again.free, again.padded_width, 1) is first
    assert not first.flags.writeable


def test_jps_plus_is_declared_uniform_cost_only():
    spec = planners.PLANNERS["jps-plus"]
    assert spec.uniform_cost and spec.is_optimal(spec.resolve({}))
    with pytest.raises(PlannerConfigError, match=r"^planner 'jps-plus' assumes uniform cell costs"):
        occ = np.zeros((4, 4), dtype=bool)
        spec.make_engine(make_problem(occ, (0, 0), (3, 3), "8", enter_cost=np.ones((4, 4))), {})
