"""The ``episodes`` section of an experiment file: checked like every key, each mistake one
line naming the file and the key."""

from __future__ import annotations

import textwrap

import pytest

from study.experiment import ExperimentError, load_experiment
from study.replan.episodes import build_episodes

HEAD = """\
name: eps
seed: 1
maps: [paper-20x20, rmf-hotel-L1]
queries: {random: {count: 1, seed: 2, min_distance_cells: 5}}
planners:
  astar: {planner: astar}
  dstar: {planner: dstar-lite}
"""

GOOD_EPISODE = """\
episodes:
  step_m: 0.5
  hysteresis: [{config: astar, factor: 1.2}]
  list:
    - id: e1
      map: paper-20x20
      start: [0, 0]
      goal: [19, 19]
      events:
        - {id: box, rect_cells: [5, 5, 7, 7], at_tick: 2, for_ticks: 3}
        - {id: cart, cart_m: [1.0, 0.5], ahead_m: 2.0, at_tick: 1}
        - {id: near, rect_m: [4.0, 4.0, 5.0, 5.0], within_m: 1.5}
  random: {maps: [paper-20x20], seed: 3, blocks: 2, size_m: [0.5, 1.0], ahead_m: [1, 3],
           every_ticks: 2, for_ticks: 4}
"""


def write(tmp_path, episodes: str, head: str = HEAD):
    path = tmp_path / "exp.yaml"
    path.write_text(head + textwrap.dedent(episodes))
    return path


def one_line_error(path, *, build=False) -> str:
    with pytest.raises(ExperimentError) as info:
        experiment = load_experiment(path)
        if build:
            build_episodes(experiment)
    message = str(info.value)
    assert "\n" not in message and message.startswith(str(path))
    return message


def test_a_good_section_parses_into_episodes(tmp_path):
    experiment = load_experiment(write(tmp_path, GOOD_EPISODE))
    settings = experiment.episodes
    assert settings.step_m == 0.5 and settings.max_ticks == 400
    assert [h.name for h in settings.hysteresis] == ["astar+hysteresis-1.2"]
    (spec,) = settings.episodes
    assert [e.kind for e in spec.events] == ["rect_cells", "cart_m", "rect_m"]
    assert spec.events[0].for_ticks == 3 and spec.events[2].within_m == 1.5
    episodes = build_episodes(experiment)
    assert [e.id for e in episodes] == ["e1", "random-random-0"]
    names = [c.name for c in episodes[0].configurations]
    assert names == ["astar", "dstar", "astar+hysteresis-1.2"]
    assert len(episodes[0].events[0].cells) == 9 and episodes[0].events[1].cells is None
    assert [e.spec.at_tick for e in episodes[1].events] == [2, 4]


def test_an_experiment_without_episodes_has_none(tmp_path):
    path = tmp_path / "exp.yaml"
    path.write_text(HEAD)
    assert load_experiment(path).episodes is None


EVENT = "    - {{id: e1, map: paper-20x20, start: [0, 0], goal: [19, 19], events: [{event}]}}\n"


@pytest.mark.parametrize(
    ("event", "expected"),
    [
        ("{id: a, rect_cells: [1, 1, 2, 2], door: d1, at_tick: 1}",
         "episodes.list[0].events[0]: give exactly one of rect_cells, rect_m, door, cart_m"),
        ("{id: a, rect_cells: [0, 0, 2, 2], at_tick: 0}",
         "episodes.list[0].events[0].rect_cells: covers the start (0, 0) at tick 0"),
        ("{id: a, rect_cells: [18, 18, 19, 19], at_tick: 4}",
         "episodes.list[0].events[0].rect_cells: covers the goal (19, 19)"),
        ("{id: a, rect_cells: [3, 3, 1, 1], at_tick: 1}",
         "episodes.list[0].events[0].rect_cells: expected [x0, y0, x1, y1]"),
        ("{id: a, cart_m: [1, 1], at_tick: 1}",
         "episodes.list[0].events[0].ahead_m: missing"),
        ("{id: a, cart_m: [1, 1], ahead_m: 1, at_tick: 0}",
         "episodes.list[0].events[0].at_tick: expected a whole number >= 1"),
        ("{id: a, cart_m: [1, 1], ahead_m: 1, within_m: 2}",
         "episodes.list[0].events[0].within_m: a cart is placed on the path at a tick"),
        ("{id: a, rect_m: [0, 0, 1, 1]}",
         "episodes.list[0].events[0]: give exactly one of at_tick and within_m"),
        ("{id: a, rect_m: [0, 0, 1, 1], at_tick: 1, for_ticks: 0}",
         "episodes.list[0].events[0].for_ticks: expected a whole number >= 1"),
        ("{id: a, rect_cells: [1, 1, 2, 2], at_tick: 1, colour: red}",
         "episodes.list[0].events[0].colour: unknown key"),
    ],
)  # fmt: skip
def test_a_bad_event_is_one_line_naming_its_key(tmp_path, event, expected):
    text = "episodes:\n  list:\n" + EVENT.format(event=event)
    assert expected in one_line_error(write(tmp_path, text))


@pytest.mark.parametrize(
    ("episodes", "expected"),
    [
        ("episodes: {list: [], steps: 3}", "episodes.steps: unknown key (did you mean 'step_m'?)"),
        ("episodes: {step_m: 0}", "episodes.step_m: expected a number > 0, got 0"),
        ("episodes: {step_m: 1}", "episodes: has no episodes; give list, random or both"),
        ("episodes: {list: [{id: e, map: arena, start: [0, 0], goal: [1, 1]}]}",
         "episodes.list[0].map: expected one of the experiment's maps"),
        ("episodes: {list: [{id: e, map: paper-20x20, start: [0, 0]}]}",
         "episodes.list[0]: missing goal"),
        ("episodes: {hysteresis: [{config: jps, factor: 1.1}], random: {maps: [paper-20x20], "
         "blocks: 1, size_m: [1, 1], ahead_m: [1, 2], every_ticks: 1}}",
         "episodes.hysteresis[0].config: expected one of the experiment's configurations"),
        ("episodes: {hysteresis: [{config: astar, factor: 0.9}], random: {maps: [paper-20x20], "
         "blocks: 1, size_m: [1, 1], ahead_m: [1, 2], every_ticks: 1}}",
         "episodes.hysteresis[0].factor: expected a number >= 1"),
        ("episodes: {random: {maps: [paper-20x20], blocks: 1, size_m: [2, 1], ahead_m: [1, 2], "
         "every_ticks: 1}}",
         "episodes.random.size_m: expected [low, high] with > 0 and low <= high"),
        ("episodes: {random: {maps: [paper-20x20], size_m: [1, 2], ahead_m: [1, 2]}}",
         "episodes.random.blocks: missing"),
    ],
)  # fmt: skip
def test_a_bad_section_is_one_line_naming_its_key(tmp_path, episodes, expected):
    assert expected in one_line_error(write(tmp_path, episodes + "\n"))


def test_episodes_refuse_a_planner_whose_path_is_not_a_cell_path(tmp_path):
    head = HEAD + "  rrt: {planner: ompl-rrtconnect}\n  theta: {planner: theta-star}\n"
    text = "episodes: {list: [{id: e, map: paper-20x20, start: [0, 0], goal: [19, 19]}]}\n"
    message = one_line_error(write(tmp_path, text, head))
    assert "planners.rrt: ompl-rrtconnect is not a grid planner" in message
    assert "planners.theta: theta-star is an any-angle planner" in message


@pytest.mark.parametrize(
    ("event", "expected"),
    [
        ("{id: d, door: L1_door9, at_tick: 1}",
         "episodes.list[0].events[0].door: 'L1_door9' is not a door of level L1; doors: "
         "L1_door1, L1_door2"),
        ("{id: r, rect_cells: [0, 0, 5000, 1], at_tick: 1}",
         "episodes.list[0].events[0].rect_cells: [0, 0, 5000, 1] reaches off the"),
        ("{id: r, rect_m: [-900, -900, -899, -899], at_tick: 1}",
         "episodes.list[0].events[0].rect_m: covers no cell of rmf-hotel-L1"),
    ],
)  # fmt: skip
def test_map_dependent_mistakes_are_found_when_the_episodes_are_built(tmp_path, event, expected):
    text = (
        "episodes:\n  list:\n    - {id: e1, map: rmf-hotel-L1, start: [200, 300], "
        f"goal: [450, 400], events: [{event}]}}\n"
    )
    assert expected in one_line_error(write(tmp_path, text), build=True)


def test_a_door_on_a_map_without_doors_is_refused(tmp_path):
    text = "episodes:\n  list:\n" + EVENT.format(event="{id: d, door: L1_door1, at_tick: 1}")
    message = one_line_error(write(tmp_path, text), build=True)
    assert "episodes.list[0].events[0].door: paper-20x20 is not an Open-RMF level" in message


@pytest.mark.parametrize(
    ("line", "expected"),
    [
        ("", "every-tick"),
        ("  replan: on-change\n", "on-change"),
        ("  replan: every-tick\n", "every-tick"),
    ],
)
def test_when_to_replan_defaults_to_every_tick(tmp_path, line, expected):
    text = GOOD_EPISODE.replace("  step_m: 0.5\n", "  step_m: 0.5\n" + line)
    assert load_experiment(write(tmp_path, text)).episodes.replan == expected


def test_an_unknown_time_to_replan_is_one_line_naming_the_key(tmp_path):
    text = GOOD_EPISODE.replace("  step_m: 0.5\n", "  step_m: 0.5\n  replan: sometimes\n")
    message = one_line_error(write(tmp_path, text))
    assert "episodes.replan: expected one of every-tick, on-change, got 'sometimes'" in message
