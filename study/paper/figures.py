"""The paper's figures from results, one function each: Figs. 1–4 and 7–9, and the ablation.

Each function takes the runs and paths tables of a results folder and returns what draws the
figure — a function of no arguments that makes a :class:`matplotlib.figure.Figure` — or
``None`` when the results lack what it shows (another experiment, a narrowed run). So a report
knows its figures without drawing them, and one figure can be drawn alone::

    runs, paths, _ = load_results("results/paper")
    fig8(runs, paths)().savefig("fig8.png")

:data:`PAPER_FIGURES` lists them with their captions, in the report's order.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import partial

import pandas as pd
from matplotlib.figure import Figure

from study import figures
from study.paper import ABLATIONS, IMPROVED, PAPER_QUERY, TABLE_II, TRADITIONAL
from study.results import first_path
from study.units import row_map

# Figs. 1–4 show the search on the paper's 20 × 20 map.
SEARCH_MAP = "paper-20x20"

Drawer = Callable[[], Figure]


def _one_path(
    draw: Callable[..., Figure], runs: pd.DataFrame, paths: pd.DataFrame, config: str, title: str
) -> Drawer | None:
    record = first_path(paths, SEARCH_MAP, PAPER_QUERY, config)
    if record is None:
        return None
    return lambda: draw(row_map(runs, SEARCH_MAP), record, title=title)


def _comparison(runs: pd.DataFrame, paths: pd.DataFrame, map_name: str) -> Drawer | None:
    left = first_path(paths, map_name, PAPER_QUERY, TRADITIONAL)
    right = first_path(paths, map_name, PAPER_QUERY, IMPROVED)
    if left is None or right is None:
        return None
    return partial(
        figures.comparison_figure,
        row_map(runs, map_name),
        left,
        right,
        titles=("(a) traditional A*", "(b) improved hybrid A*"),
    )


def fig1(runs: pd.DataFrame, paths: pd.DataFrame) -> Drawer | None:
    """Fig. 1: traditional A*'s searched nodes."""
    return _one_path(figures.search_figure, runs, paths, TRADITIONAL, "Traditional A*")


def fig2(runs: pd.DataFrame, paths: pd.DataFrame) -> Drawer | None:
    """Fig. 2: A* with JPS and bidirectional search (the paper's first-meeting stop)."""
    config, title = "bidirectional-jps-first-meeting", "A* with JPS and bidirectional search"
    return _one_path(figures.search_figure, runs, paths, config, title)


def fig3(runs: pd.DataFrame, paths: pd.DataFrame) -> Drawer | None:
    """Fig. 3: traditional A*'s path with its unsafe nodes marked X."""
    title = "Traditional A*: unsafe nodes X"
    return _one_path(figures.safety_figure, runs, paths, TRADITIONAL, title)


def fig4(runs: pd.DataFrame, paths: pd.DataFrame) -> Drawer | None:
    """Fig. 4: the path after the security weight square matrix."""
    title = "A* with the security weight square matrix"
    return _one_path(figures.safety_figure, runs, paths, "safe-astar-paper", title)


def fig7(runs: pd.DataFrame, paths: pd.DataFrame) -> Drawer | None:
    """Fig. 7: the 10 × 10 map, traditional A* against the improved hybrid A*."""
    return _comparison(runs, paths, TABLE_II[0].map_name)


def fig8(runs: pd.DataFrame, paths: pd.DataFrame) -> Drawer | None:
    """Fig. 8: the 20 × 20 map, traditional A* against the improved hybrid A*."""
    return _comparison(runs, paths, TABLE_II[1].map_name)


def fig9(runs: pd.DataFrame, paths: pd.DataFrame) -> Drawer | None:
    """Fig. 9: the 50 × 50 map, traditional A* against the improved hybrid A*."""
    return _comparison(runs, paths, TABLE_II[2].map_name)


def ablation(runs: pd.DataFrame, paths: pd.DataFrame) -> Drawer | None:
    """Each component's contribution: the method without it against the full method."""
    if not {IMPROVED, *ABLATIONS} <= set(runs["planner_config"]):
        return None
    return partial(figures.ablation_figure, runs, full=IMPROVED, ablations=ABLATIONS)


# name -> (function, caption), in the report's order.
PAPER_FIGURES: dict[str, tuple[Callable[[pd.DataFrame, pd.DataFrame], Drawer | None], str]] = {
    "fig1": (fig1, f"Fig. 1: Traditional A* on {SEARCH_MAP}, searched nodes in pink"),
    "fig2": (
        fig2,
        f"Fig. 2: A* with JPS and bidirectional search on {SEARCH_MAP}, searched nodes in pink",
    ),
    "fig3": (
        fig3,
        f"Fig. 3: Traditional A*: unsafe nodes X on {SEARCH_MAP} (safety distance 1 cell)",
    ),
    "fig4": (
        fig4,
        f"Fig. 4: A* with the security weight square matrix on {SEARCH_MAP} (safety distance "
        "1 cell)",
    ),
    **{
        name: (
            function,
            f"Fig. {name[3:]}: {row.map_name}, traditional A* against the improved hybrid A*",
        )
        for name, function, row in zip(
            ("fig7", "fig8", "fig9"), (fig7, fig8, fig9), TABLE_II, strict=True
        )
    },
    "ablation": (
        ablation,
        "Each component's contribution: ablation / full method, median per query with its 95 % CI",
    ),
}
