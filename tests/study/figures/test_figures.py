"""The figures on hand-made grids and result tables: structure, orientation and pixel colours.

No planner runs here: the runs and paths tables are built by hand with the columns the runner
writes, including an OMPL planner (no searched nodes, no search time) and an unsolved run.
"""

from __future__ import annotations

import ast
import inspect
import re
import warnings

import numpy as np
import pandas as pd
import pytest
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.colors import to_rgb
from matplotlib.figure import Figure

import maps
from planners.costs.security import obstacle_influence
from study import figures
from study.columns import label
from study.figures import style
from study.path_cells import unsafe_path_cells

# Row 0 is the top row: the blocked cell (0, 0) is the picture's top-left corner.
ROWS = (
    "#.........",
    "..........",
    "..........",
    "..####....",
    "..........",
    "......#...",
    "......#...",
    "..........",
    "..........",
    "..........",
)
GRID = maps.GridMap(np.array([[c == "#" for c in row] for row in ROWS]), name="test-10x10")

# A cell path from (1, 8) to (8, 1), hugging the wall of row 3 and the post at column 6.
PATH_CELLS = [(1, 8), (2, 7), (3, 6), (4, 5), (5, 4), (6, 4), (7, 3), (8, 2), (8, 1)]
# Searched cells: the path and a band beside it; (1, 1) is searched, (8, 8) is not.
EXPANDED = [*PATH_CELLS, (1, 1), (2, 8), (3, 7), (4, 6), (5, 6), (7, 4)]

# Lines a few pixels wide, so that the middle of the path is drawn in its pure colour.
RENDER_DPI = 200

CONFIGS = ("astar", "improved-hybrid-astar", "hybrid-no-safety", "ompl-rrtstar")
# Each configuration's registry planner: the ablation is the paper's method with a switch off.
PLANNER = {"hybrid-no-safety": "improved-hybrid-astar"}
# The configurations as every figure and table orders them: the paper's method and its
# ablation, the grid baseline, the sampling planner.
LINEUP = ("improved-hybrid-astar", "hybrid-no-safety", "astar", "ompl-rrtstar")


def centres(cells):
    return np.asarray(cells, dtype=float) + 0.5


def record(config, cells=PATH_CELLS, expanded=EXPANDED, *, status="exact solution"):
    """A paths-table row as the runner writes it."""
    points = centres(cells) if cells else np.zeros((0, 2))
    return pd.Series(
        {
            "unit_key": "k",
            "map": GRID.name,
            "query_id": "q0",
            "planner_config": config,
            "planner": config,
            "status": status,
            "points_x": points[:, 0],
            "points_y": points[:, 1],
            "expanded_x": None if expanded is None else np.array([c[0] for c in expanded]),
            "expanded_y": None if expanded is None else np.array([c[1] for c in expanded]),
        }
    )


def runs_table(n_queries: int = 6, repeats: int = 3) -> pd.DataFrame:
    """Runs on two maps of two families; the full hybrid expands half the others' nodes."""
    rng = np.random.default_rng(7)
    rows = []
    for map_name, family in (("test-10x10", "paper"), ("room-64", "movingai")):
        for q in range(n_queries):
            nodes = 2 * int(rng.integers(20, 200))  # even: the full method's half is whole
            length = float(rng.uniform(10, 30))
            for config in CONFIGS:
                grid_planner = not config.startswith("ompl")
                factor = {"improved-hybrid-astar": 0.5, "hybrid-no-safety": 1.0}.get(config, 1)
                for run in range(repeats):
                    # The last query of the sampling planner fails on every run.
                    solved = grid_planner or q < n_queries - 1
                    rows.append(
                        {
                            "map": map_name,
                            "map_family": family,
                            "query_id": f"q{q}",
                            "planner_config": config,
                            "planner": PLANNER.get(config, config),
                            "run": run,
                            "solved": solved,
                            "status": "exact solution" if solved else "timeout",
                            "search_time_s": rng.uniform(1e-4, 1e-3) if grid_planner else np.nan,
                            "ompl_time_s": rng.uniform(1e-3, 1e-2) if solved else np.nan,
                            "expanded_nodes": int(nodes * factor) if grid_planner else pd.NA,
                            "length_cells": length * rng.uniform(1, 1.2) if solved else np.nan,
                            "min_clearance_cells": rng.uniform(0.5, 2) if solved else np.nan,
                            # The full method keeps every sample safe: zeros, no logarithm.
                            "unsafe_samples": (0 if factor == 0.5 else int(rng.integers(1, 20))),
                            "safety_cost": rng.uniform(0, 50) if solved else np.nan,
                            "total_turning_rad": rng.uniform(0, 3) if solved else np.nan,
                            "max_curvature": rng.uniform(0, 1.4) if solved else np.nan,
                            "safety_distance_cells": 1,
                            "start_x": 1,
                            "start_y": 8,
                            "goal_x": 8,
                            "goal_y": 1,
                        }
                    )
    runs = pd.DataFrame(rows)
    runs["expanded_nodes"] = pd.array(runs["expanded_nodes"].tolist(), dtype="Int64")
    return runs


@pytest.fixture(scope="module")
def runs() -> pd.DataFrame:
    return runs_table()


def render(fig: Figure) -> np.ndarray:
    """The figure as an RGB array, row 0 at the top, as its PNG would be."""
    fig.set_dpi(RENDER_DPI)
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    return np.asarray(canvas.buffer_rgba())[..., :3].astype(int)


def pixel(image: np.ndarray, ax, x: float, y: float) -> np.ndarray:
    """The colour at data point ``(x, y)`` of ``ax`` in ``image`` (rendered by `render`)."""
    px, py = ax.transData.transform((x, y))
    return image[round(image.shape[0] - py), round(px)]


def is_colour(rgb: np.ndarray, colour: str, tolerance: int = 12) -> bool:
    return bool(np.all(np.abs(rgb - np.array(to_rgb(colour)) * 255) <= tolerance))


def labels(fig: Figure) -> list[str]:
    return [t.get_text() for legend in fig.legends for t in legend.get_texts()]


# -- maps ------------------------------------------------------------------------------------


def test_draw_map_shows_the_occupancy_with_row_0_on_top():
    ax = Figure().add_subplot()
    handles = figures.draw_map(ax, GRID, start=(1, 8), goal=(8, 1))
    image = ax.images[0].get_array()
    expected = np.where(GRID.occupancy[..., None], 0, 255)
    np.testing.assert_array_equal(image, np.broadcast_to(expected, image.shape))
    assert ax.get_ylim() == (10, 0)  # y grows downwards: row 0 at the top
    assert ax.get_xlim() == (0, 10)
    assert ax.get_aspect() == 1.0
    assert [h.get_label() for h in handles] == ["obstacle", "start", "goal"]
    assert ax.get_legend() is not None
    assert len(ax.collections) == 1  # grid lines on a small map


def test_blocked_top_left_cell_is_black_at_the_top_left_of_the_picture():
    fig = figures.search_figure(GRID, record("astar"), title="A*")
    image = render(fig)
    ax = fig.axes[0]
    box = ax.get_window_extent()
    top_left = image[int(image.shape[0] - box.y1) + 3, int(box.x0) + 3]
    bottom_left = image[int(image.shape[0] - box.y0) - 3, int(box.x0) + 3]
    assert is_colour(top_left, style.OBSTACLE)
    assert is_colour(bottom_left, style.FREE)


def test_searched_cells_are_pink_and_the_path_green():
    fig = figures.search_figure(GRID, record("astar"), title="A*")
    image, ax = render(fig), fig.axes[0]
    assert is_colour(pixel(image, ax, 1.5, 1.5), style.SEARCHED)  # searched, off the path
    assert is_colour(pixel(image, ax, 8.5, 8.5), style.FREE)  # never searched
    assert is_colour(pixel(image, ax, 3.5, 3.5), style.OBSTACLE)  # the wall
    for x, y in [(4.5, 5.5), (5.5, 4.5), (6.0, 4.5)]:  # on the path, away from its ends
        assert is_colour(pixel(image, ax, x, y), style.PATH)
    assert is_colour(pixel(image, ax, 1.5, 8.5), style.START)
    assert is_colour(pixel(image, ax, 8.5, 1.5), style.GOAL)


def test_search_figure_states_the_searched_nodes_and_the_path_length():
    fig = figures.search_figure(GRID, record("astar"), title="traditional A*")
    assert len(fig.axes) == 1
    title, caption = fig.axes[0].get_title().splitlines()
    length = 6 * np.sqrt(2) + 2  # six diagonal steps and two straight ones
    assert title == "traditional A*"
    assert caption == f"{len(EXPANDED)} searched nodes · path length {length:.2f} cells"
    assert labels(fig) == ["obstacle", "searched node", "path", "start", "goal"]


def test_search_figure_of_a_sampling_planner_and_of_an_unsolved_run():
    sampled = figures.search_figure(GRID, record("ompl-rrtstar", expanded=None), title="RRT*")
    caption = sampled.axes[0].get_title().splitlines()[1]
    assert "searched" not in caption and "path length" in caption
    assert "searched node" not in labels(sampled)
    failed = record("ompl-rrtstar", cells=[], expanded=None, status="timeout")
    fig = figures.search_figure(GRID, failed, title="RRT*", start=(1, 8), goal=(8, 1))
    assert fig.axes[0].get_title().splitlines()[1] == "no path (timeout)"
    assert "path" not in labels(fig) and "start" in labels(fig)


def test_a_record_that_does_not_fit_the_map_is_refused():
    with pytest.raises(ValueError, match="off the 10 x 10 map"):
        figures.search_figure(GRID, record("astar", expanded=[(12, 3)]), title="A*")
    with pytest.raises(ValueError, match="leaves the 10 x 10 map"):
        figures.search_figure(GRID, record("astar", cells=[(1, 8), (14, 8)]), title="A*")


# -- safety ----------------------------------------------------------------------------------


@pytest.mark.parametrize("s", [1, 2])
def test_safety_figure_marks_the_cells_the_influence_matrix_calls_unsafe(s):
    m = obstacle_influence(GRID, 2 * s + 1)
    inner = PATH_CELLS[1:-1]  # the query fixes the start and goal cells
    expected = [(x, y) for x, y in inner if m[y, x] > 0]
    assert 0 < len(expected) < len(inner)  # the fixture has safe and unsafe cells
    fig = figures.safety_figure(GRID, record("astar"), safety_distance_cells=s, title="A*")
    assert len(fig.axes) == 1
    (marks,) = [line for line in fig.axes[0].lines if line.get_label() == "unsafe node"]
    drawn = sorted(zip(marks.get_xdata() - 0.5, marks.get_ydata() - 0.5, strict=True))
    assert drawn == sorted(expected)
    count = int(re.match(r"(\d+) unsafe", fig.axes[0].get_title().splitlines()[1]).group(1))
    assert count == len(expected)


def test_a_diagonal_through_a_grid_vertex_does_not_count_the_cells_it_only_touches():
    grid = maps.GridMap(np.zeros((10, 10), bool) | (np.arange(100).reshape(10, 10) == 35))
    # (5, 3) is blocked: of the diagonal's cells only (4, 4) is beside it, but the side cells
    # (4, 3) and (5, 4) it touches at a corner are too.
    coarse = centres([(2, 2), (6, 6)])
    fine = np.linspace(coarse[0], coarse[1], 97)  # a densely sampled curve along it
    for points in (coarse, fine):
        cells = unsafe_path_cells(grid, points)
        assert cells.tolist() == [[4, 4]]


def test_a_safe_path_has_no_unsafe_cells():
    fig = figures.safety_figure(GRID, record("x", cells=[(1, 8), (2, 8), (3, 8)]), title="t")
    assert fig.axes[0].get_title().splitlines()[1].startswith("0 unsafe path cells")
    assert not [line for line in fig.axes[0].lines if line.get_label() == "unsafe node"]


# -- comparison and all paths ------------------------------------------------------------------


def test_comparison_figure_has_two_panels_and_one_legend():
    left, right = record("astar"), record("improved-hybrid-astar", expanded=PATH_CELLS[::3])
    fig = figures.comparison_figure(GRID, left, right, titles=("(a) A*", "(b) hybrid"))
    assert len(fig.axes) == 2
    captions = [ax.get_title().splitlines() for ax in fig.axes]
    assert captions[0][0] == "(a) A*" and captions[0][1].startswith(f"{len(EXPANDED)} searched")
    assert captions[1][0] == "(b) hybrid" and captions[1][1].startswith("3 searched")
    assert len(fig.legends) == 1
    assert labels(fig) == ["obstacle", "searched node", "path", "start", "goal"]
    image = render(fig)
    right_ax = fig.axes[1]
    assert is_colour(pixel(image, right_ax, 1.5, 1.5), style.FREE)  # not searched there
    assert is_colour(pixel(image, fig.axes[0], 1.5, 1.5), style.SEARCHED)


def test_paths_figure_draws_every_path_and_names_the_unsolved():
    records = pd.DataFrame(
        [
            record("astar"),
            record("improved-hybrid-astar", cells=[(1, 8), (1, 7), (2, 6), (8, 1)]),
            record("ompl-rrtstar", cells=[(1, 8), (8, 8), (8, 1)], expanded=None),
            record("ompl-prm", cells=[], expanded=None, status="timeout"),
        ]
    )
    fig = figures.paths_figure(GRID, records, title="q0")
    assert len(fig.axes) == 1
    ax = fig.axes[0]
    drawn = [line for line in ax.lines if line.get_label() in set(records["planner_config"])]
    expected = ["astar", "improved-hybrid-astar", "ompl-rrtstar"]
    assert [line.get_label() for line in drawn] == expected
    assert len({line.get_color() for line in drawn}) == 3
    assert ax.get_title() == "q0\nno path: ompl-prm"
    assert {"astar", "ompl-rrtstar", "start", "goal"} <= set(labels(fig))


def test_a_large_map_is_one_image_without_grid_lines():
    rng = np.random.default_rng(3)
    big = maps.GridMap(rng.random((400, 500)) < 0.2, name="big")
    path = record("astar", cells=[(0, 399), (250, 200), (499, 0)], expanded=None)
    path["map"] = "big"
    fig = figures.paths_figure(big, [path], title="big")
    ax = fig.axes[0]
    assert len(ax.images) == 1 and not ax.collections and not ax.patches
    image = ax.images[0].get_array()
    assert image.shape[:2] == (400, 500)


# -- statistics figures ------------------------------------------------------------------------


def test_ablation_figure_plots_the_per_query_ratio_with_a_reference_line(runs):
    ablations = {"astar": "without everything", "hybrid-no-safety": "without the matrix"}
    metrics = ("expanded_nodes", "search_time_s", "length_cells")
    fig = figures.ablation_figure(runs, ablations=ablations, metrics=metrics)
    assert len(fig.axes) == len(metrics)
    nodes = fig.axes[0]
    points = [line for line in nodes.lines if line.get_marker() == "o"]
    assert len(points) == len(ablations) * 2  # two maps
    # The hybrid expands half the nodes of both: every ratio ablation / full is 2.
    np.testing.assert_allclose([line.get_xdata()[0] for line in points], 2.0)
    assert any(np.all(np.asarray(line.get_xdata()) == 1.0) for line in nodes.lines)
    assert [t.get_text() for t in nodes.get_yticklabels()] == list(ablations.values())
    assert labels(fig) == ["room-64", "test-10x10"]
    with pytest.raises(ValueError, match="hybrid-no-jps"):
        figures.ablation_figure(runs, ablations={"hybrid-no-jps": "without JPS"})


@pytest.mark.parametrize("metric", ["search_time_s", "expanded_nodes", "length_cells"])
def test_ecdf_figure_skips_planners_without_values_and_does_not_warn(runs, metric):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fig = figures.ecdf_figure(runs, metric)
        render(fig)
    assert len(fig.axes) == 2
    grid_only = metric != "length_cells"
    expected = [c for c in LINEUP if not (grid_only and c.startswith("ompl"))]
    assert labels(fig) == expected
    assert fig.axes[0].get_xscale() == "log"
    assert fig.axes[0].get_xlabel() == label(metric)
    # One step per query: repeats of a query are one value; the failed query has none.
    for ax in fig.axes:
        for line in ax.lines:
            queries = 5 if line.get_label() == "ompl-rrtstar" else 6
            assert len(line.get_ydata()) - 1 == queries


def test_ecdf_figure_by_family_and_for_chosen_planners(runs):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fig = figures.ecdf_figure(
            runs, "ompl_time_s", planners=["ompl-rrtstar", "astar"], by="map_family", log=False
        )
    assert [ax.get_title() for ax in fig.axes] == ["movingai", "paper"]
    assert labels(fig) == ["ompl-rrtstar", "astar"]
    assert fig.axes[0].get_xscale() == "linear"
    with pytest.raises(ValueError, match="no runs"):
        figures.ecdf_figure(runs, "ompl_time_s", planners=["rrt-sharp"])
    with pytest.raises(ValueError, match="no configuration has a value"):
        figures.ecdf_figure(runs, "search_time_s", planners=["ompl-rrtstar"])


@pytest.mark.parametrize("metric", ["search_time_s", "unsafe_samples"])
def test_box_figure_skips_planners_without_values_and_does_not_warn(runs, metric):
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        fig = figures.box_figure(runs, metric)
        render(fig)
    assert len(fig.axes) == 2
    names = [t.get_text() for t in fig.axes[0].get_yticklabels()]
    grid_only = metric == "search_time_s"
    assert names == [c for c in LINEUP if not (grid_only and c.startswith("ompl"))]
    # unsafe_samples has zeros, which a log axis cannot show: symmetric-log instead.
    assert fig.axes[0].get_xscale() == ("log" if grid_only else "symlog")
    bars = fig.axes[0].patches
    assert len(bars) == len(names)


# -- output ----------------------------------------------------------------------------------


def test_save_figure_writes_a_png_and_a_pdf(tmp_path):
    fig = figures.search_figure(GRID, record("astar"), title="A*")
    written = figures.save_figure(fig, tmp_path / "figures", "fig1")
    assert written == [tmp_path / "figures" / "fig1.png", tmp_path / "figures" / "fig1.pdf"]
    png, pdf = (p.read_bytes() for p in written)
    assert png.startswith(b"\x89PNG") and len(png) > 1000
    assert pdf.startswith(b"%PDF") and len(pdf) > 1000


def test_figures_never_import_pyplot():
    # pyplot keeps global figure state; the module must build Figures directly.
    tree = ast.parse(inspect.getsource(figures))
    imported = {
        alias.name
        for node in ast.walk(tree)
        if isinstance(node, ast.Import)
        for alias in node.names
    }
    imported |= {
        f"{node.module}.{alias.name}"
        for node in ast.walk(tree)
        if isinstance(node, ast.ImportFrom)
        for alias in node.names
    }
    assert not [name for name in imported if "pyplot" in name]
