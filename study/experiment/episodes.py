"""Reading the ``episodes`` section of an experiment file: replanning episodes and their events.

The section (every key optional but one of ``list`` and ``random``)::

    episodes:
      step_m: 0.5               # metres the robot advances along its path per tick (default 0.5)
      max_ticks: 400            # an episode ends after this many ticks (default 400)
      oscillation_window: 10    # ticks of an A -> B -> A oscillation (default 10)
      replan: every-tick        # or on-change: only on ticks whose events changed the map
      hysteresis:               # extra configurations: keep the old path unless ...
        - {config: astar, factor: 1.1}       # ... the new one is shorter by this factor
      list:                     # hand-written episodes
        - id: door-closes
          map: rmf-hotel-L1     # one of the experiment's maps, as `maps` lists it
          start: [120, 300]     # cells [x, y]
          goal: [480, 310]
          events:
            - {id: door, door: L1_door2, at_tick: 3, for_ticks: 20}
            - {id: cart, cart_m: [1.0, 0.6], ahead_m: 3.0, at_tick: 5, for_ticks: 10}
            - {id: group, rect_m: [10.0, -20.0, 11.5, -19.0], within_m: 4.0}
            - {id: box, rect_cells: [40, 40, 44, 42], at_tick: 0}
      random:                   # one episode per query of each map, carts on the path ahead
        {maps: [arena], seed: 7, blocks: 3, size_m: [1, 3], ahead_m: [2, 8], every_ticks: 3,
         for_ticks: 6}

Checks that need only the file are made here (with every other key's problems); those that
need the map (a door's name, a rectangle in metres, cells on the map) when the episodes are
built (:mod:`study.replan.episodes`). A ``rect_cells`` event that fires at tick 0 on the start
cell, or that covers the goal, is refused here: the robot is never inside a blocked cell.
"""

from __future__ import annotations

from typing import Any

from maps.yamlfile import short_repr
from planners.lookup import planner_spec
from study.experiment.spec import (
    _NAME_CHARS,
    EPISODE_KEYS,
    EPISODES_KEYS,
    EVENT_KEYS,
    EVENT_KINDS,
    NAME_PATTERN,
    RANDOM_EPISODE_KEYS,
    REPLAN_WHEN,
    EpisodeSettings,
    EpisodeSpec,
    EventSpec,
    Hysteresis,
    MapRef,
    RandomEpisodes,
)
from study.units import PlannerConfig

# An episode is simulated tick by tick in Python; more ticks than this is a wrong value.
MAX_TICKS = 100_000
# Events per episode and random blocks per episode: each is resolved every tick.
MAX_EVENTS = 1_000


def parse_episodes(
    parser: Any,
    raw: Any,
    map_refs: tuple[MapRef, ...],
    configs: tuple[PlannerConfig, ...],
    seed: int,
) -> EpisodeSettings | None:
    """The ``episodes`` section, its problems added to ``parser`` (the experiment parser of
    :mod:`study.experiment.parse`, whose ``add``, ``integer``, ``number``, ``mapping`` and
    ``cell`` check and report each key)."""
    data = parser.mapping(
        raw, "episodes", EPISODES_KEYS, "a mapping of " + ", ".join(EPISODES_KEYS)
    )
    if data is None:
        return None
    step_m = parser.number(data, "step_m", above=0.0, default=0.5, where="episodes.step_m")
    max_ticks = parser.integer(
        data, "max_ticks", low=1, high=MAX_TICKS, default=400, where="episodes.max_ticks"
    )
    window = parser.integer(
        data,
        "oscillation_window",
        low=2,
        high=MAX_TICKS,
        default=10,
        where="episodes.oscillation_window",
    )
    replan = data.get("replan", "every-tick")
    if replan not in REPLAN_WHEN:
        parser.add(
            "episodes.replan",
            f"expected one of {', '.join(REPLAN_WHEN)}, got {short_repr(replan)}",
        )
        replan = "every-tick"
    for config in configs:
        spec = planner_spec(config.planner)
        # The robot drives the planner's cell path; an any-angle path has no cells to drive.
        if not spec.grid or spec.any_angle:
            what = "an any-angle planner" if spec.grid else "not a grid planner"
            parser.add(
                f"planners.{config.name}",
                f"{config.planner} is {what}: replanning episodes run grid planners whose "
                "paths are cell paths (remove it or the episodes section)",
            )
    hysteresis = _hysteresis(parser, data.get("hysteresis", []), configs)
    labels = {ref.label for ref in map_refs}
    episodes: tuple[EpisodeSpec, ...] = ()
    if "list" in data:
        episodes = _episode_list(parser, data["list"], labels, step_m, max_ticks)
    random = None
    if "random" in data:
        random = _random(parser, data["random"], labels, seed, step_m, max_ticks)
    if "list" not in data and "random" not in data:
        parser.add("episodes", "has no episodes; give list, random or both")
    return EpisodeSettings(step_m, max_ticks, window, hysteresis, episodes, random, replan)


def _hysteresis(
    parser: Any, raw: Any, configs: tuple[PlannerConfig, ...]
) -> tuple[Hysteresis, ...]:
    names = [c.name for c in configs]
    if not isinstance(raw, list):
        parser.add(
            "episodes.hysteresis", f"expected a list of {{config, factor}}, got {short_repr(raw)}"
        )
        return ()
    found: list[Hysteresis] = []
    for index, item in enumerate(raw):
        key = f"episodes.hysteresis[{index}]"
        data = parser.mapping(item, key, ("config", "factor"), "a mapping {config, factor}")
        if data is None:
            continue
        config = data.get("config")
        if config not in names:
            parser.add(
                f"{key}.config",
                f"expected one of the experiment's configurations ({', '.join(names)}), "
                f"got {short_repr(config)}",
            )
            continue
        if "factor" not in data:
            parser.add(
                f"{key}.factor",
                "missing; keep the old path unless the new one is shorter by this factor (>= 1)",
            )
            continue
        factor = parser.number(data, "factor", at_least=1.0, default=None, where=f"{key}.factor")
        if factor is None:
            continue
        made = Hysteresis(config, factor)
        if made.name in names or made in found:
            parser.add(key, f"the configuration {made.name} already exists")
            continue
        found.append(made)
    return tuple(found)


def _name(parser: Any, value: Any, key: str) -> bool:
    if isinstance(value, str) and value and set(value) <= _NAME_CHARS:
        return True
    parser.add(key, f"expected a name of the characters {NAME_PATTERN}, got {short_repr(value)}")
    return False


def _map_label(parser: Any, value: Any, key: str, labels: set[str]) -> bool:
    if isinstance(value, str) and value in labels:
        return True
    parser.add(
        key,
        "expected one of the experiment's maps as `maps` lists them "
        f"({', '.join(sorted(labels))}), got {short_repr(value)}",
    )
    return False


def _episode_list(
    parser: Any, raw: Any, labels: set[str], step_m: float, max_ticks: int
) -> tuple[EpisodeSpec, ...]:
    if not isinstance(raw, list) or not raw:
        parser.add("episodes.list", f"expected a non-empty list of episodes, got {short_repr(raw)}")
        return ()
    found: list[EpisodeSpec] = []
    ids: set[str] = set()
    for index, item in enumerate(raw):
        key = f"episodes.list[{index}]"
        data = parser.mapping(item, key, EPISODE_KEYS, "a mapping of " + ", ".join(EPISODE_KEYS))
        if data is None:
            continue
        missing = [k for k in ("id", "map", "start", "goal") if k not in data]
        if missing:
            parser.add(key, f"missing {', '.join(missing)}")
            continue
        ok = _name(parser, data["id"], f"{key}.id")
        if ok and data["id"] in ids:
            parser.add(f"{key}.id", f"{short_repr(data['id'])} is used by an earlier episode")
            ok = False
        ids.add(data["id"])
        ok = _map_label(parser, data["map"], f"{key}.map", labels) and ok
        start = parser.cell(data["start"], f"{key}.start")
        goal = parser.cell(data["goal"], f"{key}.goal")
        if start is not None and start == goal:
            parser.add(f"{key}.goal", f"is the start {start}: an episode needs somewhere to go")
            ok = False
        own_step = parser.number(data, "step_m", above=0.0, default=step_m, where=f"{key}.step_m")
        own_ticks = parser.integer(
            data, "max_ticks", low=1, high=MAX_TICKS, default=max_ticks, where=f"{key}.max_ticks"
        )
        events = _events(parser, data.get("events", []), f"{key}.events", start, goal)
        if ok and None not in (start, goal) and events is not None:
            found.append(
                EpisodeSpec(data["id"], data["map"], start, goal, own_step, own_ticks, events, key)
            )
    return tuple(found)


def _pair(
    parser: Any, raw: Any, key: str, *, low: float, strict: bool, ordered: bool = True
) -> tuple[float, float] | None:
    """Two finite numbers ``[a, b]`` above ``low`` (or at it unless ``strict``), with
    ``a <= b`` if ``ordered``."""
    good = (
        isinstance(raw, list)
        and len(raw) == 2
        and all(isinstance(v, (int, float)) and not isinstance(v, bool) for v in raw)
        and all(abs(v) < float("inf") and (v > low if strict else v >= low) for v in raw)
        and (not ordered or raw[0] <= raw[1])
    )
    if not good:
        op = ">" if strict else ">="
        what = "[low, high]" if ordered else "[width, height] in metres"
        order = " and low <= high" if ordered else ""
        parser.add(key, f"expected {what} with {op} {low:g}{order}, got {short_repr(raw)}")
        return None
    return (float(raw[0]), float(raw[1]))


def _rectangle(parser: Any, raw: Any, key: str, *, cells: bool) -> tuple | None:
    """``[x0, y0, x1, y1]`` with ``x0 <= x1`` and ``y0 <= y1`` (whole cells >= 0 for cells)."""
    if cells:
        ok = (
            isinstance(raw, list)
            and len(raw) == 4
            and all(isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in raw)
        )
        what = "whole numbers >= 0"
    else:
        ok = (
            isinstance(raw, list)
            and len(raw) == 4
            and all(
                isinstance(v, (int, float)) and not isinstance(v, bool) and abs(v) < float("inf")
                for v in raw
            )
        )
        what = "finite numbers (metres)"
    if ok and raw[0] <= raw[2] and raw[1] <= raw[3]:
        return tuple(int(v) if cells else float(v) for v in raw)
    parser.add(
        key,
        f"expected [x0, y0, x1, y1] of {what} with x0 <= x1 and y0 <= y1, got {short_repr(raw)}",
    )
    return None


def _events(
    parser: Any,
    raw: Any,
    key: str,
    start: tuple[int, int] | None,
    goal: tuple[int, int] | None,
) -> tuple[EventSpec, ...] | None:
    if not isinstance(raw, list) or len(raw) > MAX_EVENTS:
        parser.add(key, f"expected a list of at most {MAX_EVENTS} events, got {short_repr(raw)}")
        return None
    found: list[EventSpec] = []
    ids: set[str] = set()
    good = True
    for index, item in enumerate(raw):
        event = _event(parser, item, f"{key}[{index}]", start, goal, ids)
        if event is None:
            good = False
        else:
            found.append(event)
    return tuple(found) if good else None


def _event(
    parser: Any,
    raw: Any,
    key: str,
    start: tuple[int, int] | None,
    goal: tuple[int, int] | None,
    ids: set[str],
) -> EventSpec | None:
    data = parser.mapping(raw, key, EVENT_KEYS, "a mapping of " + ", ".join(EVENT_KEYS))
    if data is None:
        return None
    before = len(parser.problems)
    if "id" not in data:
        parser.add(f"{key}.id", "missing (the event's name)")
    elif _name(parser, data["id"], f"{key}.id"):
        if data["id"] in ids:
            parser.add(f"{key}.id", f"{short_repr(data['id'])} is used by an earlier event")
        ids.add(data["id"])
    kinds = [k for k in EVENT_KINDS if k in data]
    if len(kinds) != 1:
        parser.add(
            key,
            f"give exactly one of {', '.join(EVENT_KINDS)} (what it blocks), got "
            f"{', '.join(kinds) or 'none'}",
        )
        return None
    kind = kinds[0]
    fields: dict[str, Any] = {}
    if kind == "rect_cells":
        fields["rect_cells"] = _rectangle(parser, data[kind], f"{key}.rect_cells", cells=True)
    elif kind == "rect_m":
        fields["rect_m"] = _rectangle(parser, data[kind], f"{key}.rect_m", cells=False)
    elif kind == "door":
        if isinstance(data["door"], str) and data["door"]:
            fields["door"] = data["door"]
        else:
            parser.add(
                f"{key}.door", f"expected an Open-RMF door's name, got {short_repr(data['door'])}"
            )
    else:
        fields["cart_m"] = _pair(
            parser, data["cart_m"], f"{key}.cart_m", low=0.0, strict=True, ordered=False
        )
        if "ahead_m" not in data:
            parser.add(f"{key}.ahead_m", "missing: how far ahead on the path the cart is placed")
    if "ahead_m" in data and kind != "cart_m":
        parser.add(f"{key}.ahead_m", "only a cart (cart_m) is placed ahead on the path")
    ahead = parser.number(data, "ahead_m", at_least=0.0, default=None, where=f"{key}.ahead_m")
    triggers = [k for k in ("at_tick", "within_m") if k in data]
    if len(triggers) != 1:
        parser.add(
            key,
            "give exactly one of at_tick and within_m (when it fires), got "
            f"{', '.join(triggers) or 'none'}",
        )
    if kind == "cart_m" and "within_m" in data:
        parser.add(f"{key}.within_m", "a cart is placed on the path at a tick: give at_tick")
    # A cart is placed on the path the robot has: it has one from tick 1 on.
    low_tick = 1 if kind == "cart_m" else 0
    at_tick = parser.integer(
        data, "at_tick", low=low_tick, high=MAX_TICKS, default=None, where=f"{key}.at_tick"
    )
    within = parser.number(data, "within_m", at_least=0.0, default=None, where=f"{key}.within_m")
    for_ticks = parser.integer(
        data, "for_ticks", low=1, high=MAX_TICKS, default=None, where=f"{key}.for_ticks"
    )
    rect = fields.get("rect_cells")
    if rect is not None:
        x0, y0, x1, y1 = rect

        def covers(cell):
            return cell is not None and x0 <= cell[0] <= x1 and y0 <= cell[1] <= y1

        if covers(goal):
            parser.add(f"{key}.rect_cells", f"covers the goal {goal}: the goal is never blocked")
        if at_tick == 0 and covers(start):
            parser.add(
                f"{key}.rect_cells",
                f"covers the start {start} at tick 0, where the robot stands: the robot is "
                "never inside a blocked cell",
            )
    if len(parser.problems) > before:
        return None
    return EventSpec(
        id=data["id"],
        kind=kind,
        ahead_m=ahead,
        at_tick=at_tick,
        within_m=within,
        for_ticks=for_ticks,
        **fields,
    )


def _random(
    parser: Any, raw: Any, labels: set[str], seed: int, step_m: float, max_ticks: int
) -> RandomEpisodes | None:
    key = "episodes.random"
    data = parser.mapping(
        raw, key, RANDOM_EPISODE_KEYS, "a mapping of " + ", ".join(RANDOM_EPISODE_KEYS)
    )
    if data is None:
        return None
    before = len(parser.problems)
    for needed in ("maps", "blocks", "size_m", "ahead_m", "every_ticks"):
        if needed not in data:
            parser.add(f"{key}.{needed}", "missing (a required key of random episodes)")
    names = data.get("maps", [])
    if not isinstance(names, list) or not names:
        parser.add(
            f"{key}.maps",
            f"expected a non-empty list of the experiment's maps, got {short_repr(names)}",
        )
        names = []
    for index, name in enumerate(names):
        _map_label(parser, name, f"{key}.maps[{index}]", labels)
    blocks = parser.integer(
        data, "blocks", low=1, high=MAX_EVENTS, default=1, where=f"{key}.blocks"
    )
    size = (
        _pair(parser, data.get("size_m"), f"{key}.size_m", low=0.0, strict=True)
        if "size_m" in data
        else None
    )
    ahead = (
        _pair(parser, data.get("ahead_m"), f"{key}.ahead_m", low=0.0, strict=False)
        if "ahead_m" in data
        else None
    )
    every = parser.integer(
        data, "every_ticks", low=1, high=MAX_TICKS, default=1, where=f"{key}.every_ticks"
    )
    for_ticks = parser.integer(
        data, "for_ticks", low=1, high=MAX_TICKS, default=None, where=f"{key}.for_ticks"
    )
    own_seed = parser.integer(data, "seed", low=0, default=seed, where=f"{key}.seed")
    own_step = parser.number(data, "step_m", above=0.0, default=step_m, where=f"{key}.step_m")
    own_ticks = parser.integer(
        data, "max_ticks", low=1, high=MAX_TICKS, default=max_ticks, where=f"{key}.max_ticks"
    )
    if len(parser.problems) > before:
        return None
    return RandomEpisodes(
        tuple(names), own_seed, blocks, size, ahead, every, own_step, own_ticks, for_ticks
    )
