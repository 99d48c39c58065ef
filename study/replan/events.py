"""The map of one robot's episode as its events change it, tick by tick.

Each configuration drives its own robot, so each has its own :class:`EpisodeMap`: a cart is
placed on *its* robot's path, a ``within_m`` event fires when *its* robot comes near.

Rules:

* At each tick the events due to be freed are freed first, then the events that fire are
  placed, in file order. A cell blocked by two events is free again only when both are
  freed; a cell the map itself blocks stays blocked.
* An event never blocks the robot's cell or the goal. Those known before the run (a
  rectangle or a door on the start at tick 0, or on the goal) are refused when the episode is
  built (:mod:`study.replan.episodes`). At run time a **cart** that would cover the robot is
  pushed further ahead along the path, a cell at a time, until it does not (``shift_m``
  records how far); an event that still covers the robot's cell or the goal leaves those
  cells free (``spared`` counts them).
* A cart ``ahead_m`` ahead is centred on the first cell of the path at least that far along
  it from the robot (the path's last cell where it is shorter): an axis-aligned rectangle of
  ``cart_m`` metres, every cell whose centre lies in it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from study.replan.episodes import Episode, Event


@dataclass(frozen=True)
class Change:
    """What one event did at one tick: ``action`` ``"block"`` or ``"free"``, the cells it
    blocked or freed (``(k, 2)``, ``(x, y)``), ``shift_m`` a cart was pushed ahead and the
    cells ``spared`` because the robot or the goal was on them."""

    event: str
    kind: str
    action: str
    cells: np.ndarray
    flipped: int
    shift_m: float = 0.0
    spared: int = 0


def path_lengths_m(path: np.ndarray, resolution_m: float) -> np.ndarray:
    """The distance along ``path`` (cells, shape (n, 2)) from its first cell to each, in metres."""
    steps = np.hypot(*np.diff(path, axis=0).T) if len(path) > 1 else np.zeros(0)
    return np.concatenate([[0.0], np.cumsum(steps)]) * resolution_m


class EpisodeMap:
    """The occupancy of one robot's run of an episode, with its events' state."""

    def __init__(self, episode: Episode) -> None:
        self.episode = episode
        self.base = np.asarray(episode.grid.occupancy, dtype=bool)
        self.count = np.zeros(self.base.shape, dtype=np.int32)
        self.fired: dict[str, int] = {}
        self.placed: dict[str, np.ndarray] = {}

    @property
    def occupancy(self) -> np.ndarray:
        """The current map: ``True`` = blocked (a new array)."""
        return self.base | (self.count > 0)

    def standing(self) -> dict[str, np.ndarray]:
        """The cells of every event that blocks them now, by event id."""
        return dict(self.placed)

    def tick(
        self, tick: int, robot: tuple[int, int], path: np.ndarray | None
    ) -> tuple[list[Change], np.ndarray, np.ndarray]:
        """Apply the events of ``tick``; returns the changes and the cells that became
        blocked and free (``(k, 2)`` each)."""
        before = self.occupancy
        changes = []
        for event in self.episode.events:
            spec = event.spec
            fired = self.fired.get(spec.id)
            if fired is not None and spec.for_ticks is not None and tick == fired + spec.for_ticks:
                cells = self.placed.pop(spec.id)
                self.count[cells[:, 1], cells[:, 0]] -= 1
                changes.append(Change(spec.id, spec.kind, "free", cells, 0))
        for event in self.episode.events:
            if event.spec.id in self.fired or not self._due(event, tick, robot):
                continue
            change = self._place(event, robot, path)
            if change is not None:
                self.fired[event.spec.id] = tick
                changes.append(change)
        after = self.occupancy
        blocked = np.argwhere(after & ~before)[:, ::-1]
        freed = np.argwhere(before & ~after)[:, ::-1]
        # Each change's count of the cells it flipped, for the table.
        changes = [
            _with_flipped(c, after if c.action == "block" else ~after, before) for c in changes
        ]
        return changes, blocked, freed

    def _due(self, event: Event, tick: int, robot: tuple[int, int]) -> bool:
        spec = event.spec
        if spec.at_tick is not None:
            return tick == spec.at_tick
        offsets = event.cells - np.asarray(robot)
        nearest = np.hypot(offsets[:, 0], offsets[:, 1]).min() * self.episode.grid.resolution_m
        return nearest <= spec.within_m + 1e-9

    def _place(self, event: Event, robot, path) -> Change | None:
        spec, shift = event.spec, 0.0
        if event.cells is not None:
            cells = event.cells
        else:
            if path is None or len(path) < 2:
                return None  # no path to put the cart on: it waits for the next tick's
            cells, shift = self._cart(spec, robot, path)
        keep = ~(_is(cells, robot) | _is(cells, self.episode.goal))
        spared = int(np.count_nonzero(~keep))
        cells = cells[keep]
        self.count[cells[:, 1], cells[:, 0]] += 1
        self.placed[spec.id] = cells
        return Change(spec.id, spec.kind, "block", cells, 0, shift, spared)

    def _cart(self, spec, robot, path) -> tuple[np.ndarray, float]:
        grid = self.episode.grid
        along = path_lengths_m(path, grid.resolution_m)
        first = min(int(np.searchsorted(along, spec.ahead_m - 1e-9)), len(path) - 1)
        half = np.asarray(spec.cart_m) / grid.resolution_m / 2
        for i in range(first, len(path)):
            cells = _rectangle(path[i], half, grid.width, grid.height)
            if not _is(cells, robot).any():
                return cells, float(along[i] - along[first])
        return _rectangle(path[first], half, grid.width, grid.height), 0.0


def _rectangle(centre, half, width: int, height: int) -> np.ndarray:
    """The cells whose centre lies within ``half`` (cells, x and y) of cell ``centre``'s."""
    x0, x1 = max(0, int(np.ceil(centre[0] - half[0]))), min(width - 1, int(centre[0] + half[0]))
    y0, y1 = max(0, int(np.ceil(centre[1] - half[1]))), min(height - 1, int(centre[1] + half[1]))
    ys, xs = np.mgrid[y0 : y1 + 1, x0 : x1 + 1]
    return np.column_stack([xs.ravel(), ys.ravel()]).astype(np.int64)


def _is(cells: np.ndarray, cell) -> np.ndarray:
    return (cells[:, 0] == cell[0]) & (cells[:, 1] == cell[1])


def _with_flipped(change: Change, now: np.ndarray, before: np.ndarray) -> Change:
    cells = change.cells
    was = before[cells[:, 1], cells[:, 0]]
    flipped = now[cells[:, 1], cells[:, 0]] & (was if change.action == "free" else ~was)
    return Change(
        change.event,
        change.kind,
        change.action,
        cells,
        int(np.count_nonzero(flipped)),
        change.shift_m,
        change.spared,
    )
