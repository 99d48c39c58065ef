"""Hand-made episodes with known answers: a door closing on the short way, a pillar with
noise, ticks on which nothing changes (replanning on change and every tick), events on the
robot's own cell."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import planners
from planners import validate_path
from study.replan.runner import run_episode
from tests.study.replan.handmade import (
    DOOR_A,
    DOOR_B,
    PLANNERS,
    cart,
    configurations,
    door_episode,
    episode,
    pillar_episode,
    rect,
)


def cells(path) -> set[tuple[int, int]]:
    return {tuple(c) for c in np.asarray(path).tolist()}


@pytest.mark.parametrize("planner", PLANNERS)
def test_a_door_closing_on_the_short_way_sends_every_planner_the_long_way(planner):
    ep = door_episode(configurations([planner]))
    run = run_episode(ep, ep.configurations[0])
    assert run.summary["reached"]
    driven = cells(run.executed)
    assert DOOR_B in driven and DOOR_A not in driven
    # The path it drives is legal on the final map (the door closed).
    final = np.asarray(ep.grid.occupancy).copy()
    final[DOOR_A[1], DOOR_A[0]] = True
    validate_path(final, [tuple(c) for c in run.executed.tolist()], movement="8")
    assert run.summary["executed_length_m"] >= run.summary["optimum_length_m"] - 1e-9


def test_dstar_lite_repairs_the_closed_door_with_fewer_expansions_than_a_fresh_astar():
    ep = door_episode(configurations(["dstar-lite"]))
    run = run_episode(ep, ep.configurations[0])
    (replan,) = [t for t in run.ticks if t["replanned"] and t["tick"] > 0]
    assert replan["tick"] == 1 and replan["changed_cells"] == 1
    assert replan["expansions"] < replan["astar_expansions"]
    assert run.summary["expansions"] < run.summary["astar_expansions"]
    # The repair reused the search: a D* Lite started afresh on that tick's map does more.
    closed = np.asarray(ep.grid.occupancy).copy()
    closed[DOOR_A[1], DOOR_A[0]] = True
    robot = (replan["robot_x"], replan["robot_y"])
    fresh = planners.solve("dstar-lite", closed, robot, ep.goal)
    assert replan["expansions"] < fresh.expansions / 2


@pytest.mark.parametrize("planner", ["astar", "dstar-lite"])
def test_a_planner_without_hysteresis_oscillates_round_the_pillar_and_one_with_it_does_not(
    planner,
):
    ep = pillar_episode(configurations([planner], hysteresis=1.1))
    plain, steady = (run_episode(ep, c) for c in ep.configurations)
    assert plain.summary["reached"] and steady.summary["reached"]
    assert plain.summary["oscillations"] >= 1
    assert plain.summary["switches"] >= 2
    assert steady.summary["oscillations"] == 0 and steady.summary["switches"] == 0
    assert steady.summary["path_moves"] == 0
    kept = [t["kept"] for t in steady.ticks if t["replanned"] and t["tick"] > 0]
    assert kept and all(kept)


@pytest.mark.parametrize("planner", PLANNERS)
def test_a_tick_on_which_nothing_changed_moves_no_path(planner):
    occ = np.zeros((20, 40), dtype=bool)
    occ[5:15, 20] = True
    # Cells far from every path change at tick 4: only that tick replans.
    ep = episode(occ, (1, 10), (38, 10), [rect("far", 0, 0, 1, 0, at=4)], configurations([planner]))
    run = run_episode(ep, ep.configurations[0])
    assert run.summary["reached"]
    replanned = [t["tick"] for t in run.ticks if t["replanned"]]
    assert replanned == [0, 4]
    planned = None
    for row in run.ticks:
        if row["replanned"]:
            planned = np.asarray(row["path"]).reshape(-1, 2)
            continue
        assert row["changed_cells"] == 0 and "moved" not in row
        # The robot is on the path it last planned, which its remaining path still is.
        robot = (row["robot_x"], row["robot_y"])
        assert robot in cells(planned)
        remaining = planned[[tuple(c) for c in planned.tolist()].index(robot) :]
        assert row["path_length_m"] == pytest.approx(
            np.hypot(*np.diff(remaining, axis=0).T).sum() * 0.1
        )


def test_a_rectangle_that_would_cover_the_robot_spares_its_cell():
    occ = np.zeros((9, 30), dtype=bool)
    # At tick 1 the robot has driven 5 cells, to (6, 4): the rectangle's first column.
    group = rect("group", 6, 3, 14, 5, at=1)
    ep = episode(occ, (1, 4), (28, 4), [group], configurations(["astar"]))
    run = run_episode(ep, ep.configurations[0])
    (change,) = run.changes
    robot = (run.ticks[1]["robot_x"], run.ticks[1]["robot_y"])
    assert robot == (6, 4)
    assert change["spared"] == 1
    assert robot not in cells(np.asarray(change["cells"]).reshape(-1, 2))
    # It backs out of the rectangle and drives round it.
    assert run.summary["reached"]
    later = run.executed[run.executed.tolist().index([6, 4]) + 1 :]
    assert not cells(later) & cells(group.cells)


def test_a_cart_that_would_cover_the_robot_is_pushed_ahead_along_the_path():
    occ = np.zeros((9, 40), dtype=bool)
    # 1 m long (10 cells) placed 0.2 m ahead: it would cover the robot, so it moves on.
    ep = episode(
        occ, (1, 4), (38, 4), [cart("cart", 1.0, 0.3, 0.2, at=1)], configurations(["astar"])
    )
    run = run_episode(ep, ep.configurations[0])
    (change,) = run.changes
    robot = (run.ticks[1]["robot_x"], run.ticks[1]["robot_y"])
    placed = cells(np.asarray(change["cells"]).reshape(-1, 2))
    assert robot not in placed and change["spared"] == 0
    assert change["shift_m"] > 0
    assert run.summary["reached"]
    assert not placed & cells(run.executed[run.executed.tolist().index(list(robot)) :])


def wall_episode(configs, replan="every-tick"):
    """Open ground with a wall between start and goal; one cell far from every path changes
    at tick 4: every other tick's map is the tick before's."""
    occ = np.zeros((20, 40), dtype=bool)
    occ[5:15, 20] = True
    return episode(occ, (1, 10), (38, 10), [rect("far", 0, 0, 1, 0, at=4)], configs, replan=replan)


@pytest.mark.parametrize("planner", PLANNERS)
def test_replanning_every_tick_counts_each_move_and_those_of_an_unchanged_map(planner):
    ep = wall_episode(configurations([planner]))
    run = run_episode(ep, ep.configurations[0])
    assert run.summary["reached"] and all(t["replanned"] for t in run.ticks)
    moved_unchanged = 0
    for before, row in zip(run.ticks, run.ticks[1:], strict=False):
        old = np.asarray(before["path"]).reshape(-1, 2)
        robot = [row["robot_x"], row["robot_y"]]
        remaining = old[old.tolist().index(robot) :]
        new = np.asarray(row["path"]).reshape(-1, 2)
        # A move is exactly a new path other than the old remaining one.
        assert row["moved"] == (not np.array_equal(new, remaining))
        assert row["map_changed"] == (row["tick"] == 4)
        moved_unchanged += row["moved"] and not row["map_changed"]
    assert run.summary["path_moves_unchanged"] == moved_unchanged
    assert run.summary["replan"] == "every-tick"


def test_ties_move_dijkstra_s_path_on_a_map_that_did_not_change():
    """The measure sees what it is for: a planner whose ties fall anew from each new start."""
    ep = wall_episode(configurations(["dijkstra"]))
    assert run_episode(ep, ep.configurations[0]).summary["path_moves_unchanged"] > 0


@pytest.mark.parametrize("make", [wall_episode, pillar_episode, door_episode])
def test_dstar_lite_and_every_hysteresis_move_no_path_on_a_map_that_did_not_change(make):
    """D* Lite follows the same goal-rooted values from a cell of its old path, and hysteresis
    keeps a remaining path that is still free and no longer than the new one allows."""
    configs = (
        configurations(["dstar-lite"]) + configurations(PLANNERS, hysteresis=1.1)[len(PLANNERS) :]
    )
    ep = make(configs)
    if make is not wall_episode:
        ep = dataclasses.replace(ep, replan="every-tick")
    for config in ep.configurations:
        summary = run_episode(ep, config).summary
        assert summary["reached"], config.name
        assert summary["path_moves_unchanged"] == 0, config.name
