"""Figures sized in inches around their content (panels, legends and text measured before
drawing), and saved as PNG and PDF."""

from __future__ import annotations

import math
from pathlib import Path

from matplotlib.axes import Axes
from matplotlib.figure import Figure
from matplotlib.font_manager import FontProperties
from matplotlib.textpath import text_to_path

from maps.grid import GridMap
from study.figures.style import COLUMN_IN, PAGE_IN, PNG_DPI, TINY_PT

# Margins of the panel figures in inches: title above, tick labels and axis label below, the
# gap between panels with their own y tick labels; a legend row.
PANEL_TOP_IN = 0.25


PANEL_BOTTOM_IN = 0.42


PANEL_RIGHT_IN = 0.12


PANEL_WSPACE_IN = 0.3


LEGEND_ROW_IN = 0.14


LEGEND_HANDLE_IN = 0.5  # a legend entry's line and the spaces around it


# Margins of the map figures in inches: tick labels and axis label on the left and below (the
# legend below adds its rows), and the tallest a map panel may be.
MAP_LEFT_IN = 0.45


MAP_RIGHT_IN = 0.1


MAP_BOTTOM_IN = 0.4


MAP_MAX_HEIGHT_IN = 4.5


MAP_LEGEND_ROW_IN = 0.16


def save_figure(fig: Figure, folder: str | Path, name: str) -> list[Path]:
    """Write ``fig`` as ``<folder>/<name>.png`` (`PNG_DPI` dpi) and ``<name>.pdf``.

    The PDF carries no creation date, so the same figure gives the same file.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        The figure.
    folder : str or pathlib.Path
        Created if missing.
    name : str
        The file name without a suffix.

    Returns
    -------
    list of pathlib.Path
        The PNG and the PDF, in that order.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    png, pdf = folder / f"{name}.png", folder / f"{name}.pdf"
    fig.savefig(png, dpi=PNG_DPI, format="png")
    fig.savefig(pdf, format="pdf", metadata={"CreationDate": None})
    return [png, pdf]


def _lines(text: str) -> int:
    return text.count("\n") + 1


def _map_figure(
    grid: GridMap,
    panels: int,
    *,
    title_lines: int,
    legend_rows: int,
    right_in: float = 0.0,
) -> tuple[Figure, list[Axes]]:
    """A figure of map panels laid out by hand: fixed margins and the map's own aspect.

    The page fixes the width (one column for one panel, the page for more or for a legend of
    ``right_in`` inches on the right), the map's aspect the height, so the panels fill the
    figure exactly; an automatic layout would leave bands around axes of fixed aspect and
    costs a full text layout per draw. ``legend_rows`` reserves room for a legend below.
    """
    width = _map_width_in(panels, right_in)
    panel_w, panel_h = _map_panel_in(grid, panels, right_in)
    top = 0.08 + 0.14 * title_lines
    bottom = MAP_BOTTOM_IN + MAP_LEGEND_ROW_IN * legend_rows
    height = top + panel_h + bottom
    fig = Figure(figsize=(width, height))
    used = panels * (MAP_LEFT_IN + panel_w) + MAP_RIGHT_IN + right_in
    x = (width - used) / 2 + MAP_LEFT_IN
    axes = []
    for _ in range(panels):
        rect = (x / width, bottom / height, panel_w / width, panel_h / height)
        axes.append(fig.add_axes(rect))
        x += panel_w + MAP_LEFT_IN
    return fig, axes


def _map_width_in(panels: int, right_in: float) -> float:
    return COLUMN_IN if panels == 1 and not right_in else PAGE_IN


def _map_panel_in(grid: GridMap, panels: int, right_in: float) -> tuple[float, float]:
    """Width and height in inches of each of ``panels`` map panels of `_map_figure`."""
    width = _map_width_in(panels, right_in)
    h, w = grid.shape
    panel_w = (width - MAP_LEFT_IN * panels - MAP_RIGHT_IN - right_in) / panels
    panel_h = panel_w * h / w
    if panel_h > MAP_MAX_HEIGHT_IN:  # a tall map: keep the height, narrow the panels
        panel_h, panel_w = MAP_MAX_HEIGHT_IN, MAP_MAX_HEIGHT_IN * w / h
    return panel_w, panel_h


def _panel_figure(
    n: int,
    *,
    panel_h_in: float,
    left_in: float,
    legend_in: float = 0.0,
    right_in: float = 0.0,
    row_labels: bool = False,
) -> tuple[Figure, list[Axes]]:
    """``n`` panels, three to a row, laid out by hand with fixed margins.

    Constrained layout would measure every tick label before each of the two saves, which is
    most of the time such a figure takes; the margins here are what the labels need at the
    module's font sizes. ``legend_in`` inches are kept free below the panels, ``right_in`` to
    their right (which makes a single panel a page wide). With ``row_labels`` only the first
    panel of a row has y tick labels, so the panels stand closer together.
    """
    cols = min(n, 3)
    rows = math.ceil(n / cols)
    width = COLUMN_IN if n == 1 and not right_in else PAGE_IN
    wspace = 0.12 if row_labels else PANEL_WSPACE_IN
    panel_w = (width - left_in - PANEL_RIGHT_IN - right_in - (cols - 1) * wspace) / cols
    row_in = PANEL_TOP_IN + panel_h_in + PANEL_BOTTOM_IN
    height = rows * row_in + legend_in
    fig = Figure(figsize=(width, height))
    axes: list[Axes] = []
    for i in range(n):
        row, col = divmod(i, cols)
        x = left_in + col * (panel_w + wspace)
        y = height - (row + 1) * row_in + PANEL_BOTTOM_IN
        rect = (x / width, y / height, panel_w / width, panel_h_in / height)
        axes.append(fig.add_axes(rect))
    return fig, axes


def _text_width_in(text: str, size_pt: float) -> float:
    width, _, _ = text_to_path.get_text_width_height_descent(
        text, FontProperties(size=size_pt), ismath=False
    )
    # Rendered text is up to about 5 % wider than its outline (hinting); a margin covers it.
    return 1.1 * width / 72.0


def _frozen(fig: Figure) -> Figure:
    """Run the figure's constrained layout once and keep the result.

    Saving a PNG and a PDF would lay the figure out twice more; the layout is in fractions of
    the figure, so it holds at any dpi.
    """
    engine = fig.get_layout_engine()
    if engine is not None:
        engine.execute(fig)
        fig.set_layout_engine("none")
    return fig


def _legend_below(fig: Figure, handles: list, *, ncol: int = 4) -> None:
    """A legend of many planners under a constrained-layout figure, four to a row."""
    fig.legend(
        handles=handles,
        loc="outside lower center",
        ncol=ncol,
        fontsize=TINY_PT,
        frameon=False,
        handletextpad=0.3,
        columnspacing=0.8,
    )
