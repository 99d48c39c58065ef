"""The figures' look, chosen once: the paper's map colours, the planners' groups with one
colour, marker and line style per planner configuration, and the fonts and sizes of a
two-column paper.

Every figure of the report and of the notebooks takes a planner's look from
:func:`planner_styles`, so a configuration has the same colour and marker everywhere; the
report's tables list configurations in the same order (:func:`lineup`).

>>> looks = planner_styles({"ompl-rrtstar": "ompl-rrtstar", "astar": "astar",
...                         "improved-hybrid-astar": "improved-hybrid-astar"})
>>> [(name, s.group.key, s.marker) for name, s in looks.items()]
[('improved-hybrid-astar', 'paper', 'o'), ('astar', 'grid', 's'), ('ompl-rrtstar', 'sampling', '^')]
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from matplotlib.colors import to_rgb

from planners.baselines import BASELINES
from study.columns import label

# The paper's colours, chosen once. The paper marks its start cell green too (Fig. 3), but here
# the path is green, so the start is blue to stay distinct from it.
FREE = "#ffffff"


OBSTACLE = "#000000"


SEARCHED = "#ff99cc"


PATH = "#00a000"


START = "#1f4fd8"


GOAL = "#e31a1c"


UNSAFE = "#ff7f00"
# A smoothed path drawn over the cells of its grid path.
SMOOTHED = "#8e44ad"


GRID_LINE = "#b4b4b4"


REFERENCE_LINE = "#666666"


# Distinct colours for many planners on one map or one plot; line styles repeat them.
PALETTE = (
    "#1f77b4",
    "#d62728",
    "#2ca02c",
    "#9467bd",
    "#ff7f0e",
    "#8c564b",
    "#e377c2",
    "#17becf",
    "#bcbd22",
    "#7f7f7f",
    "#393b79",
    "#637939",
)


LINE_STYLES = ("-", "--", ":", "-.")


COLUMN_IN = 3.5


PAGE_IN = 7.16


FONT_PT = 8.0


SMALL_PT = 7.0


TINY_PT = 6.0


PNG_DPI = 150


def _rgb8(colour: str) -> np.ndarray:
    return np.round(np.array(to_rgb(colour)) * 255).astype(np.uint8)


def _natural_key(text: str) -> list[Any]:
    # paper-10x10 before paper-20x20 before paper-100x100.
    return [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", str(text))]


@dataclass(frozen=True)
class Group:
    """A group of planners: its key, its heading in the report, its marker and its colours."""

    key: str
    title: str
    marker: str
    colours: tuple[str, ...]


# The groups in the report's order. Each has its own family of hues, so that a figure shows the
# groups at a glance, and its own marker, so that they stay apart in grey print.
GROUPS = (
    Group(
        "paper",
        "the paper's method and its ablations",
        "o",
        ("#d62728", "#ff7f0e", "#8c564b", "#e377c2", "#bcbd22", "#a50f15", "#fd8d3c", "#c49c94"),
    ),
    Group(
        "grid",
        "grid baselines",
        "s",
        ("#1f77b4", "#17becf", "#393b79", "#6baed6", "#08519c", "#9edae5", "#5254a3"),
    ),
    Group(
        "field",
        "field baselines",
        "D",
        ("#2ca02c", "#637939", "#31a354", "#8ca252", "#006d2c", "#74c476"),
    ),
    Group(
        "sampling",
        "OMPL's sampling planners",
        "^",
        ("#9467bd", "#7f7f7f", "#6b6ecf", "#a55194", "#525252", "#ce6dbd", "#756bb1", "#bdbdbd"),
    ),
)
GROUP = {g.key: g for g in GROUPS}

# The paper's method: its configurations (ablations and other readings included) form a group.
PAPER_METHOD = "improved-hybrid-astar"

# The searches the paper builds its method from, and their exact textbook relatives: the grid
# baselines. OMPL's planners (`planners.baselines.BASELINES`, which needs neither OMPL nor
# numba to read) are the sampling planners; any other planner (any-angle, Nav2-style, one
# registered later) is a field baseline. The grid registry itself is not imported: it compiles
# the search kernels, which a reader of results never needs.
GRID_BASELINES = frozenset(
    (
        "dijkstra",
        "astar",
        "bidirectional-astar",
        "jps",
        "jps-plus",
        "bidirectional-jps",
        "safe-astar",
    )
)


def planner_group(planner: str) -> Group:
    """The group of a planner's registry name (a name outside the grid baselines and OMPL's
    planners is a field baseline).

    >>> planner_group("jps").key, planner_group("ompl-prm").key, planner_group("theta-star").key
    ('grid', 'sampling', 'field')
    """
    if planner == PAPER_METHOD:
        return GROUP["paper"]
    if planner in BASELINES:
        return GROUP["sampling"]
    return GROUP["grid"] if planner in GRID_BASELINES else GROUP["field"]


@dataclass(frozen=True)
class PlannerStyle:
    """How one planner configuration looks in every figure."""

    group: Group
    colour: str
    marker: str
    line: str


def planner_styles(planners: Mapping[str, str]) -> dict[str, PlannerStyle]:
    """Each configuration's look, in the report's order: by group, then as given.

    Parameters
    ----------
    planners : mapping of str to str
        Configuration name → registry planner name, in the experiment's order (see
        :func:`configurations`).

    Returns
    -------
    dict of str to PlannerStyle
        Ordered by group (`GROUPS`), then by the order of ``planners``. A group's n-th
        configuration takes its n-th colour; line styles change when the colours repeat.
    """
    by_group: dict[str, list[str]] = {g.key: [] for g in GROUPS}
    for name, planner in planners.items():
        by_group[planner_group(planner).key].append(name)
    looks = {}
    for group in GROUPS:
        n = len(group.colours)
        for i, name in enumerate(by_group[group.key]):
            line = LINE_STYLES[(i // n) % len(LINE_STYLES)]
            looks[name] = PlannerStyle(group, group.colours[i % n], group.marker, line)
    return looks


def configurations(table: pd.DataFrame) -> dict[str, str]:
    """Configuration → planner of a runs or paths table, in order of first appearance (a table
    without a ``planner`` column names each configuration's planner by the configuration)."""
    if "planner" not in table.columns:
        names = table["planner_config"].astype(str).drop_duplicates()
        return dict(zip(names, names, strict=True))
    pairs = table[["planner_config", "planner"]].drop_duplicates("planner_config")
    return dict(zip(pairs["planner_config"].astype(str), pairs["planner"].astype(str), strict=True))


def lineup(table: pd.DataFrame) -> list[str]:
    """The configurations of a runs or paths table in the report's order
    (:func:`planner_styles`)."""
    return list(planner_styles(configurations(table)))


def _styles(
    names: Sequence[str], planners: Mapping[str, str] | None = None
) -> dict[str, tuple[str, str]]:
    """(colour, line style) of each of ``names``; ``planners`` (configuration → planner, every
    configuration of the results) fixes the colours, so that a figure showing a few of them
    colours them as every other figure does."""
    looks = planner_styles(planners if planners is not None else {n: n for n in names})
    return {name: (looks[name].colour, looks[name].line) for name in names}


def _metric_name(metric: str) -> str:
    # The label without its unit, for ratios, which have none.
    return re.sub(r"\s*\([^)]*\)$", "", label(metric))


def budget_bound(runs: pd.DataFrame) -> frozenset[str]:
    """The configurations whose time is the time limit, not a time to solution: the anytime
    planners (their spec's ``anytime``; every one is an OMPL planner), which go on improving
    their path until the limit.

    A planner that is merely slow (it returns after its limit, having ignored it) keeps its
    own time: that is its time to solution.

    >>> runs = pd.DataFrame({"planner_config": ["a", "rrt*"], "planner": ["astar", "ompl-rrtstar"]})
    >>> sorted(budget_bound(runs))
    ['rrt*']
    """
    return frozenset(
        config
        for config, planner in configurations(runs).items()
        if planner in BASELINES and BASELINES[planner].anytime
    )
