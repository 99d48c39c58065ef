"""Running one configuration's robot through one episode, tick by tick.

At each tick ``t`` (from 0 to the episode's ``max_ticks``):

1. the events of ``t`` change the robot's map (:class:`study.replan.events.EpisodeMap`);
2. the configuration replans from the robot's cell to the goal
   (:mod:`study.replan.planning`) and, for comparison, a fresh A* plans the same query on the
   same map: at every tick with the episode's ``replan: every-tick`` (a navigation stack's
   periodic replanning: a planner whose path moves on a map that did not change shows it,
   counted apart as a change on an unchanged map), or, with ``on-change``, at tick 0 and at
   every tick whose events changed a cell (the remaining path of a tick on which nothing
   changed is then kept as it is);
3. the robot advances ``step_m`` metres along its path: to the last cell of the path no
   further than that (what is left over carries to the next tick). Without a path it waits.

The episode ends when the robot reaches the goal or after ``max_ticks``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

import planners
from study.replan.episodes import Configuration, Episode
from study.replan.events import Change, EpisodeMap, path_lengths_m
from study.replan.frechet import frechet
from study.replan.homotopy import oscillations, switched_sides
from study.replan.planning import path_length, replanner
from study.robot.trip import trip


@dataclass
class EpisodeRun:
    """One configuration's run of one episode: a row per tick, a row per event change, the
    episode's summary (see :mod:`study.replan.store` for the columns) and the cells the robot
    drove through, start first."""

    ticks: list[dict[str, Any]] = field(default_factory=list)
    changes: list[dict[str, Any]] = field(default_factory=list)
    summary: dict[str, Any] = field(default_factory=dict)
    executed: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=np.int64))


def run_episode(episode: Episode, configuration: Configuration) -> EpisodeRun:
    """Drive ``configuration``'s robot through ``episode`` (see the module docstring)."""
    res = episode.grid.resolution_m
    world = EpisodeMap(episode)
    planner = replanner(configuration, episode.goal, episode.movement)
    keys = {
        "map": episode.map,
        "episode": episode.id,
        "configuration": configuration.name,
        "planner": configuration.config.planner,
    }
    out = EpisodeRun()
    robot, path, carry = tuple(episode.start), None, 0.0
    executed = [np.asarray(robot)]
    switch_ticks: dict[str, list[int]] = {}
    reached = robot == tuple(episode.goal)
    tick = 0
    for tick in range(episode.max_ticks + 1):
        if reached:
            break
        changes, blocked, freed = world.tick(tick, robot, path)
        out.changes += [_change_row(keys, tick, c) for c in changes]
        row = {
            **keys,
            "tick": tick,
            "robot_x": robot[0],
            "robot_y": robot[1],
            "changed_cells": len(blocked) + len(freed),
            "replanned": False,
        }
        changed = bool(len(blocked) or len(freed))
        row["map_changed"] = changed
        if tick == 0 or changed or episode.replan == "every-tick":
            occupancy = world.occupancy
            plan = planner.plan(occupancy, robot, blocked, freed, path)
            reference = planners.solve(
                "astar", occupancy, robot, episode.goal, movement=episode.movement
            )
            row.update(
                replanned=True,
                solved=plan.path is not None,
                time_s=plan.time_s,
                expansions=plan.expansions,
                astar_expansions=reference.expansions,
                astar_time_s=reference.time_s,
                kept=plan.kept,
            )
            row.update(_change_measures(path, plan.path, res, world, tick, switch_ticks))
            path = plan.path
        row["path"] = [] if path is None or not row["replanned"] else path.ravel().tolist()
        row["path_length_m"] = math.nan if path is None else path_length(path) * res
        out.ticks.append(row)
        if path is None:
            continue
        along = path_lengths_m(path, res)
        budget = episode.step_m + carry
        k = int(np.searchsorted(along, budget + 1e-9, side="right")) - 1
        carry = budget - along[k]
        executed += list(path[1 : k + 1])
        path = path[k:]
        robot = (int(path[0][0]), int(path[0][1]))
        reached = robot == tuple(episode.goal)
    out.executed = np.array(executed, dtype=np.int64)
    out.summary = _summary(
        episode, keys, out.ticks, out.executed, world, reached, tick, switch_ticks
    )
    return out


def _change_row(keys: dict, tick: int, change: Change) -> dict[str, Any]:
    return {
        **keys,
        "tick": tick,
        "event": change.event,
        "kind": change.kind,
        "action": change.action,
        "cells": change.cells.ravel().tolist(),
        "flipped": change.flipped,
        "shift_m": change.shift_m,
        "spared": change.spared,
    }


def _change_measures(old, new, res, world: EpisodeMap, tick: int, switch_ticks) -> dict:
    """How far the path moved and round which placed obstacles it switched sides."""
    if old is None or new is None:
        return {"moved": False, "frechet_m": math.nan, "switches": 0}
    moved = old.shape != new.shape or not np.array_equal(old, new)
    switches = 0
    if moved:
        for event, cells in world.standing().items():
            if switched_sides(old, new, cells):
                switch_ticks.setdefault(event, []).append(tick)
                switches += 1
    return {
        "moved": moved,
        "frechet_m": frechet(old, new) * res if moved else 0.0,
        "switches": switches,
    }


def _trip_s(points_cells: np.ndarray, episode: Episode) -> float:
    body = episode.body
    if body is None or body.limits is None or len(points_cells) < 2:
        return math.nan
    result = trip(points_cells * episode.grid.resolution_m, body)
    return result.time_s if result.drivable else math.nan


def _summary(episode, keys, ticks, executed, world, reached, last_tick, switch_ticks) -> dict:
    res = episode.grid.resolution_m
    replans = [t for t in ticks if t["replanned"] and t["tick"] > 0]
    times = np.array([t["time_s"] for t in replans])
    final = world.occupancy
    optimum = None
    if not final[episode.start[1], episode.start[0]]:
        optimum = planners.solve(
            "astar", final, episode.start, episode.goal, movement=episode.movement
        )
    optimum_cells = (
        np.asarray(optimum.path) if optimum is not None and optimum.solved else np.zeros((0, 2))
    )
    executed_m = path_length(executed) * res
    optimum_m = path_length(optimum_cells) * res if len(optimum_cells) else math.nan
    moved = [t for t in replans if t.get("moved")]
    executed_s, optimum_s = _trip_s(executed, episode), _trip_s(optimum_cells, episode)
    return {
        **keys,
        "reached": bool(reached),
        "ticks": int(last_tick),
        "replans": len(replans),
        "latency_median_s": float(np.median(times)) if len(times) else math.nan,
        "latency_p99_s": float(np.percentile(times, 99)) if len(times) else math.nan,
        "expansions": int(sum(t["expansions"] for t in replans)),
        "astar_expansions": int(sum(t["astar_expansions"] for t in replans)),
        "replan": episode.replan,
        "path_moves": len(moved),
        # Of those, the moves on a tick whose map did not change: the path's own instability.
        "path_moves_unchanged": sum(1 for t in moved if not t["map_changed"]),
        "frechet_median_m": float(np.median([t["frechet_m"] for t in moved])) if moved else 0.0,
        "frechet_max_m": float(max((t["frechet_m"] for t in moved), default=0.0)),
        "switches": int(sum(t["switches"] for t in replans)),
        "oscillations": int(
            sum(oscillations(v, episode.oscillation_window) for v in switch_ticks.values())
        ),
        "executed_length_m": executed_m if reached else math.nan,
        "optimum_length_m": optimum_m,
        "length_ratio": executed_m / optimum_m if reached and optimum_m > 0 else math.nan,
        "executed_time_s": executed_s if reached else math.nan,
        "optimum_time_s": optimum_s,
        "time_ratio": executed_s / optimum_s if reached and optimum_s > 0 else math.nan,
    }
