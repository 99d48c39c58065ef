"""The figures' look, chosen once: the paper's map colours, one palette and line style per
planner, and the fonts and sizes of a two-column paper."""

from __future__ import annotations

import re
from collections.abc import Sequence
from typing import Any

import numpy as np
from matplotlib.colors import to_rgb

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


def _styles(names: Sequence[str]) -> dict[str, tuple[str, str]]:
    n = len(PALETTE)
    return {
        name: (PALETTE[i % n], LINE_STYLES[(i // n) % len(LINE_STYLES)])
        for i, name in enumerate(names)
    }


def _metric_name(metric: str) -> str:
    # The label without its unit, for ratios, which have none.
    return re.sub(r"\s*\([^)]*\)$", "", label(metric))
