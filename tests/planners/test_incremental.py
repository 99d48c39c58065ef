"""LPA* and D* Lite: after every map change (and every robot move) the repaired search's cost
is a fresh A*'s on the current map and its path is legal; the interface's rules hold."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import planners
from maps.catalog import entry, load
from planners import MOVEMENTS, QueryError, validate_path
from planners.errors import PlannerConfigError
from planners.grid.movement import moves
from planners.grid.problem import make_problem
from planners.kernels.engine import Engine, IncrementalEngine, MovingStartEngine
from planners.kernels.paths import cells_of
from planners.kernels.state import EXPANSIONS, FOUND, NO_PATH, RUNNING, STATUS, UNLIMITED
from planners.search.astar import AStarEngine
from planners.search.incremental import DStarLiteEngine, LPAStarEngine

ENGINES = {"lpa-star": LPAStarEngine, "dstar-lite": DStarLiteEngine}
# Each example is an episode of up to eight events, each checked against a fresh A*: 60
# examples cover all three movement models and both engines several times over in seconds.
SETTINGS = settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])


def path_of(engine) -> list[tuple[int, int]]:
    cells, _, _ = engine.route()
    return [tuple(int(v) for v in c) for c in cells_of(cells, engine.problem.padded_width)]


def check_against_astar(engine, occ, start, goal, movement) -> str:
    """Run the engine's repair to the end and compare it with a fresh A* from ``start``;
    return the status both agree on."""
    status = engine.advance(UNLIMITED)
    fresh = planners.solve("astar", occ, start, goal, movement=movement)
    if not fresh.solved:
        assert status == NO_PATH
        return "no-path"
    assert status == FOUND
    path = path_of(engine)
    cost = engine.route()[2]
    assert cost == pytest.approx(fresh.cost, rel=1e-9)
    validate_path(occ, path, movement=movement, start=start, goal=goal, cost=cost)
    return "solved"


def random_episode(engine_kind, movement, occ, start, goal, rng, n_events):
    """Seeded events on ``occ`` (changed in place): blocks of cells, often on the path ahead,
    and unblocks of blocked cells (the map's own obstacles too), never on the robot or the
    goal; D* Lite's robot walks a few cells of its route before each event. Returns the
    statuses seen."""
    engine = ENGINES[engine_kind](make_problem(occ.copy(), start, goal, movement))
    h, w = occ.shape
    statuses = [check_against_astar(engine, occ, start, goal, movement)]
    for _ in range(n_events):
        if engine_kind == "dstar-lite" and statuses[-1] == "solved":
            path = path_of(engine)
            start = path[min(int(rng.integers(0, 4)), len(path) - 1)]
            engine.move_start(start)
        if rng.random() < 0.65:
            if statuses[-1] == "solved" and rng.random() < 0.7:
                path = path_of(engine)
                cx, cy = path[int(rng.integers(0, len(path)))]
            else:
                cx, cy = int(rng.integers(0, w)), int(rng.integers(0, h))
            bw, bh = int(rng.integers(1, 4)), int(rng.integers(1, 4))
            xs, ys = np.meshgrid(np.arange(cx, min(cx + bw, w)), np.arange(cy, min(cy + bh, h)))
            cells = [
                (x, y)
                for x, y in zip(xs.ravel(), ys.ravel(), strict=True)
                if (x, y) not in (start, goal)
            ]
            engine.change_cells(blocked=cells)
            for x, y in cells:
                occ[y, x] = True
        else:
            ys, xs = np.nonzero(occ)
            if xs.size == 0:
                continue
            pick = rng.choice(xs.size, size=min(xs.size, int(rng.integers(1, 8))), replace=False)
            cells = list(zip(xs[pick].tolist(), ys[pick].tolist(), strict=True))
            engine.change_cells(freed=cells)
            occ[ys[pick], xs[pick]] = False
        statuses.append(check_against_astar(engine, occ, start, goal, movement))
    return statuses


class PaperSearch:
    """LPA* / D* Lite as the paper writes them (optimised D* Lite, Fig. 4; LPA* is the same
    with ``k_m = 0`` and the root at the start), in plain Python on ``(x, y)`` cells with a
    dictionary for the open list, uniform move costs and the engines' stop rule
    (``g = rhs`` at the target) and key order (``(k1, k2)``, rounded to the heap's tie quantum,
    then the cell in row-major order): an independent oracle for the number of expansions."""

    def __init__(self, occ, root, target, movement):
        self.occ, self.root, self.target, self.movement = occ.copy(), root, target, movement
        self.g, self.rhs, self.open, self.km = {}, {root: 0.0}, {}, 0.0
        self.update(root)

    def h(self, a, b):
        dx, dy = abs(a[0] - b[0]), abs(a[1] - b[1])
        if self.movement == "4":
            return float(dx + dy)
        return dx + (math.sqrt(2) - 1) * dy if dx > dy else dy + (math.sqrt(2) - 1) * dx

    def free(self, c):
        h, w = self.occ.shape
        return 0 <= c[0] < w and 0 <= c[1] < h and not self.occ[c[1], c[0]]

    def edges(self, s):
        """``(neighbour, cost)`` of every legal move between ``s`` and a neighbour."""
        for dx, dy in moves(self.movement):
            n = (s[0] + dx, s[1] + dy)
            if not (self.free(s) and self.free(n)):
                continue
            if dx and dy and self.movement == "8":
                if not (self.free((s[0] + dx, s[1])) and self.free((s[0], s[1] + dy))):
                    continue
            yield n, math.sqrt(2) if dx and dy else 1.0

    def key(self, s):
        m = min(self.g.get(s, math.inf), self.rhs.get(s, math.inf))
        return tuple(
            v if v == math.inf else math.floor(v * 2.0**24 + 0.5) * 2.0**-24
            for v in (m + self.h(s, self.target) + self.km, m)
        )

    def update(self, s):
        if self.g.get(s, math.inf) != self.rhs.get(s, math.inf):
            self.open[s] = self.key(s)
        else:
            self.open.pop(s, None)

    def recompute(self, s):
        if s != self.root:
            self.rhs[s] = min(
                (c + self.g.get(n, math.inf) for n, c in self.edges(s)), default=math.inf
            )

    def search(self):
        """ComputeShortestPath; returns the number of expansions."""
        expansions = 0
        inf = (math.inf, math.inf)
        t = self.target
        while True:
            u = min(self.open, key=lambda s: (*self.open[s], s[1], s[0]), default=None)
            top = inf if u is None else self.open[u]
            if not (top < self.key(t) or self.rhs.get(t, math.inf) != self.g.get(t, math.inf)):
                return expansions
            if top < self.key(u):
                self.open[u] = self.key(u)
                continue
            expansions += 1
            g_old = self.g.get(u, math.inf)
            if g_old > self.rhs[u]:
                self.g[u] = self.rhs[u]
                del self.open[u]
                for s, c in self.edges(u):
                    if s != self.root:
                        self.rhs[s] = min(self.rhs.get(s, math.inf), c + self.g[u])
                    self.update(s)
            else:
                self.g[u] = math.inf
                for s, c in [*self.edges(u), (u, math.inf)]:
                    if self.rhs.get(s, math.inf) == c + g_old:
                        self.recompute(s)
                    self.update(s)

    def change(self, cells, blocked):
        for x, y in cells:
            self.occ[y, x] = blocked
        for x, y in cells:
            for s in [(x, y), *((x + dx, y + dy) for dx, dy in moves("8"))]:
                self.recompute(s)
                self.update(s)

    def move(self, cell):
        self.km += self.h(self.target, cell)
        self.target = cell


@settings(max_examples=40, deadline=None)  # each example replays one episode in plain Python
@given(
    seed=st.integers(0, 2**32 - 1),
    movement=st.sampled_from(MOVEMENTS),
    engine_kind=st.sampled_from(sorted(ENGINES)),
)
def test_expansions_are_those_of_the_papers_algorithm(seed, movement, engine_kind):
    rng = np.random.default_rng(seed)
    h, w = int(rng.integers(3, 14)), int(rng.integers(3, 14))
    occ = rng.random((h, w)) < 0.25
    start, goal = (0, 0), (w - 1, h - 1)
    occ[0, 0] = occ[h - 1, w - 1] = False
    engine = ENGINES[engine_kind](make_problem(occ, start, goal, movement))
    dstar = engine_kind == "dstar-lite"
    paper = (
        PaperSearch(occ, goal, start, movement)
        if dstar
        else PaperSearch(occ, start, goal, movement)
    )
    restarted = True
    for _ in range(6):
        # A call that changed nothing leaves the counters of the last repair in place.
        before = 0 if restarted else int(engine.counters[EXPANSIONS])
        status = engine.advance(UNLIMITED)
        assert int(engine.counters[EXPANSIONS]) - before == paper.search()
        g = paper.g.get(paper.target, math.inf)
        assert status == (FOUND if g < math.inf else NO_PATH)
        restarted = False
        if status == FOUND:
            assert engine.route()[2] == g
            if dstar:
                path = path_of(engine)
                robot = path[min(2, len(path) - 1)]
                restarted = robot != paper.target
                engine.move_start(robot)
                paper.move(robot)
        cells = {(int(rng.integers(0, w)), int(rng.integers(0, h))) for _ in range(3)}
        cells -= {paper.target, paper.root}
        blocked = bool(rng.random() < 0.6)
        changed = engine.change_cells(**{"blocked" if blocked else "freed": sorted(cells)})
        restarted = restarted or changed > 0
        paper.change(sorted(cells), blocked)


@SETTINGS
@given(
    seed=st.integers(0, 2**32 - 1),
    movement=st.sampled_from(MOVEMENTS),
    engine_kind=st.sampled_from(sorted(ENGINES)),
)
def test_cost_equals_a_fresh_astar_after_every_change(seed, movement, engine_kind):
    rng = np.random.default_rng(seed)
    h, w = int(rng.integers(2, 20)), int(rng.integers(2, 20))
    occ = rng.random((h, w)) < rng.uniform(0.0, 0.35)
    free = np.argwhere(~occ)
    if len(free) == 0:
        occ[0, 0] = False
        free = np.argwhere(~occ)
    (sy, sx), (gy, gx) = free[rng.integers(0, len(free), size=2)]
    start, goal = (int(sx), int(sy)), (int(gx), int(gy))
    random_episode(engine_kind, movement, occ, start, goal, rng, int(rng.integers(1, 9)))


@pytest.mark.parametrize("engine_kind", sorted(ENGINES))
@pytest.mark.parametrize("movement", MOVEMENTS)
@pytest.mark.parametrize("name", ["room-64-64-8", "random-64-64-10"])
def test_cost_equals_a_fresh_astar_on_moving_ai_maps(name, movement, engine_kind):
    grid = load(name)
    rng = np.random.default_rng([7, MOVEMENTS.index(movement), len(engine_kind)])
    # A start and goal far apart, from the map's own Moving AI scenarios.
    far = [s for s in entry(name).queries(grid) if s.optimal_length > 40]
    query = far[int(rng.integers(0, len(far)))]
    occ = grid.occupancy.copy()
    statuses = random_episode(engine_kind, movement, occ, query.start, query.goal, rng, 12)
    assert "solved" in statuses


def building(door_open=True):
    """A room (x 0..10, y 0..10) with two doors — (2, 11) south, the short way, and (11, 5)
    east — and a goal wing behind a wall (y = 20, x >= 14) entered only at its far end
    (14, 29): finding the way into the wing is most of any search's work."""
    occ = np.zeros((30, 40), dtype=bool)
    occ[0:12, 11] = True
    occ[11, 0:12] = True
    occ[11, 2] = not door_open
    occ[5, 11] = False
    occ[20, 14:40] = True
    occ[20:29, 14] = True
    return occ


@pytest.mark.parametrize("driven", [0, 2, 4])
def test_a_closed_door_is_repaired_with_fewer_expansions_than_a_fresh_astar(driven):
    goal = (36, 25)
    engine = DStarLiteEngine(make_problem(building(), (5, 5), goal, "8"))
    assert engine.advance(UNLIMITED) == FOUND
    initial = int(engine.counters[EXPANSIONS])
    assert (2, 11) in path_of(engine)  # the short way
    robot = path_of(engine)[driven]  # the robot has driven a few cells towards the door
    engine.move_start(robot)
    assert engine.change_cells(blocked=[(2, 11)]) == 1
    closed = building(door_open=False)
    assert check_against_astar(engine, closed, robot, goal, "8") == "solved"
    assert (11, 5) in path_of(engine)  # the long way, through the east door
    fresh = planners.solve("astar", closed, robot, goal, movement="8")
    repair = int(engine.counters[EXPANSIONS])
    # A node may be expanded twice in one repair: raised (under-consistent), then lowered.
    assert 0 < engine.expanded().size <= repair < fresh.expansions
    assert repair < initial  # the repair's own count, not added to the first search's


@pytest.mark.parametrize("engine_kind", sorted(ENGINES))
@pytest.mark.parametrize("movement", MOVEMENTS)
def test_a_cut_corridor_has_no_path_until_it_is_reopened(engine_kind, movement):
    occ = np.zeros((6, 12), dtype=bool)
    occ[[0, 5], :] = True  # a corridor four cells high
    wall = [(6, y) for y in range(1, 5)]
    engine = ENGINES[engine_kind](make_problem(occ, (1, 2), (10, 3), movement))
    assert engine.advance(UNLIMITED) == FOUND
    engine.change_cells(blocked=wall)
    assert engine.advance(UNLIMITED) == NO_PATH
    engine.change_cells(freed=wall[2:3])
    occ_now = occ.copy()
    for x, y in wall:
        occ_now[y, x] = True
    occ_now[3, 6] = False
    assert check_against_astar(engine, occ_now, (1, 2), (10, 3), movement) == "solved"


@pytest.mark.parametrize("engine_kind", sorted(ENGINES))
def test_a_blocked_goal_is_no_path_until_freed(engine_kind):
    occ = np.zeros((5, 5), dtype=bool)
    engine = ENGINES[engine_kind](make_problem(occ, (0, 0), (4, 4), "8"))
    assert engine.advance(UNLIMITED) == FOUND
    engine.change_cells(blocked=[(4, 4)])
    assert engine.advance(UNLIMITED) == NO_PATH
    engine.change_cells(freed=[(4, 4)])
    assert check_against_astar(engine, occ, (0, 0), (4, 4), "8") == "solved"


@pytest.mark.parametrize("engine_kind", sorted(ENGINES))
def test_a_change_that_changes_nothing_moves_no_path(engine_kind):
    occ = np.zeros((8, 8), dtype=bool)
    occ[2:6, 4] = True
    engine = ENGINES[engine_kind](make_problem(occ, (0, 4), (7, 4), "8"))
    assert engine.advance(UNLIMITED) == FOUND
    before, counters = engine.route(), engine.counters.copy()
    # Already blocked, already free: no change.
    assert engine.change_cells(blocked=[(4, 3)], freed=[(0, 0)]) == 0
    assert engine.counters[STATUS] == FOUND
    np.testing.assert_array_equal(engine.counters, counters)
    assert engine.advance(UNLIMITED) == FOUND
    np.testing.assert_array_equal(engine.route()[0], before[0])


@pytest.mark.parametrize("engine_kind", sorted(ENGINES))
def test_the_robots_cell_cannot_be_blocked(engine_kind):
    occ = np.zeros((5, 5), dtype=bool)
    engine = ENGINES[engine_kind](make_problem(occ, (1, 1), (4, 4), "8"))
    engine.advance(UNLIMITED)
    with pytest.raises(QueryError, match=r"cannot block \(1, 1\): it is the robot's cell"):
        engine.change_cells(blocked=[(1, 1), (2, 2)])
    assert engine.problem.free.sum() == 25  # refused whole: (2, 2) stays free
    if engine_kind == "dstar-lite":
        engine.change_cells(blocked=[(2, 1)])
        with pytest.raises(QueryError, match=r"cannot move the robot to \(2, 1\): .* blocked"):
            engine.move_start((2, 1))
        engine.move_start((1, 2))
        with pytest.raises(QueryError, match=r"cannot block \(1, 2\)"):
            engine.change_cells(blocked=[(1, 2)])


@pytest.mark.parametrize(
    ("blocked", "freed", "message"),
    [
        ([(5, 0)], [], r"blocked cell \(5, 0\) is outside the 5x5 map"),
        ([], [(0, -1)], r"freed cell \(0, -1\) is outside"),
        ([(2, 2)], [(2, 2)], r"cell \(2, 2\) is both blocked and freed"),
        ([(0.5, 1)], [], "must be whole-number cells"),
    ],
)
def test_bad_changes_are_refused_in_one_line(blocked, freed, message):
    engine = DStarLiteEngine(make_problem(np.zeros((5, 5), dtype=bool), (0, 0), (4, 4), "8"))
    with pytest.raises(QueryError, match=message) as caught:
        engine.change_cells(blocked=blocked, freed=freed)
    assert "\n" not in str(caught.value)


def test_a_priority_bias_is_refused():
    occ = np.zeros((4, 4), dtype=bool)
    problem = make_problem(occ, (0, 0), (3, 3), "8", priority_bias=np.ones((4, 4)))
    with pytest.raises(PlannerConfigError, match="does not support a priority_bias"):
        LPAStarEngine(problem)


@pytest.mark.parametrize("engine_kind", sorted(ENGINES))
@pytest.mark.parametrize("movement", MOVEMENTS)
def test_per_cell_costs_match_astar_after_changes(engine_kind, movement):
    rng = np.random.default_rng([11, MOVEMENTS.index(movement)])
    occ = rng.random((16, 16)) < 0.2
    occ[0, 0] = occ[15, 15] = False
    enter = rng.uniform(0, 3, occ.shape)
    scale = rng.uniform(1, 2, occ.shape)
    engine = ENGINES[engine_kind](
        make_problem(occ, (0, 0), (15, 15), movement, enter_cost=enter, step_scale=scale)
    )
    for _ in range(6):
        status = engine.advance(UNLIMITED)
        fresh = AStarEngine(
            make_problem(occ, (0, 0), (15, 15), movement, enter_cost=enter, step_scale=scale)
        )
        assert status == fresh.advance(UNLIMITED)
        if status == FOUND:
            assert engine.route()[2] == pytest.approx(fresh.route()[2], rel=1e-9)
        cells = [tuple(int(v) for v in c) for c in rng.integers(0, 16, size=(4, 2))]
        cells = [c for c in cells if c not in ((0, 0), (15, 15))]
        if rng.random() < 0.6:
            engine.change_cells(blocked=cells)
            occ[[y for _, y in cells], [x for x, _ in cells]] = True
        else:
            engine.change_cells(freed=cells)
            occ[[y for _, y in cells], [x for x, _ in cells]] = False


@pytest.mark.parametrize("engine_kind", sorted(ENGINES))
def test_slices_give_the_same_search_as_one_run(engine_kind):
    whole = ENGINES[engine_kind](make_problem(building(), (5, 5), (36, 25), "8"))
    sliced = ENGINES[engine_kind](make_problem(building(), (5, 5), (36, 25), "8"))
    for engine in (whole, sliced):
        engine.advance(UNLIMITED)
        engine.change_cells(blocked=[(2, 11)])
    assert whole.advance(UNLIMITED) == FOUND
    while (status := sliced.advance(7)) == RUNNING:
        pass
    assert status == FOUND
    np.testing.assert_array_equal(sliced.route()[0], whole.route()[0])
    np.testing.assert_array_equal(sliced.counters, whole.counters)
    np.testing.assert_array_equal(sliced.expanded(), whole.expanded())


def test_the_engines_implement_the_interfaces():
    problem = make_problem(np.zeros((3, 3), dtype=bool), (0, 0), (2, 2), "8")
    lpa, dstar = LPAStarEngine(problem), DStarLiteEngine(problem)
    for engine in (lpa, dstar):
        assert isinstance(engine, Engine) and isinstance(engine, IncrementalEngine)
        assert engine.problem is problem
    assert isinstance(dstar, MovingStartEngine) and not isinstance(lpa, MovingStartEngine)
