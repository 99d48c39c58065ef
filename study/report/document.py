"""A report as a list of blocks, written as Markdown and as one self-contained HTML file.

The same blocks give both files, so they never disagree; the HTML embeds its figures (PNG,
base64), so it can be mailed or archived as one file. A figure is a block with a name and a
function that draws it: building a document draws nothing, so its text can be made and read
alone; :meth:`Document.figures` lists what a writer must draw into ``figures/<name>.png``. A
figure may also have an interactive version (:mod:`study.figures.interactive`), which the HTML
shows in its place, the static figure kept below it; the Markdown links the static one.

>>> doc = Document("Demo")
>>> doc.paragraph("Two numbers.")
>>> doc.table(pd.DataFrame({"a": [1.5], "b": ["x"]}))
>>> print(doc.markdown())
# Demo
<BLANKLINE>
Two numbers.
<BLANKLINE>
| a | b |
|---:|:---|
| 1.50 | x |
<BLANKLINE>
"""

from __future__ import annotations

import base64
import hashlib
import html
import re
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd
from matplotlib.figure import Figure

from study.report import human

FIGURE_DIR = "figures"

# What a figure's file name keeps of its name: a map named by its path gives "/" and spaces.
_UNSAFE_IN_FILE_NAME = re.compile(r"[^A-Za-z0-9._-]+")
_STEM_CHARS = 96


def file_stem(name: str) -> str:
    """A figure's name as a file name on every system: unchanged if it is one already, else
    its safe characters (at most 96) and a short hash of the whole name, so that two names
    never share a file.

    >>> file_stem("pareto-paper-10x10")
    'pareto-paper-10x10'
    >>> file_stem("pareto-/maps/hotel.building.yaml [level=L1]")[:41]
    'pareto--maps-hotel.building.yaml-level-L1'
    >>> file_stem("robot-a b") != file_stem("robot-a/b")
    True
    """
    stem = _UNSAFE_IN_FILE_NAME.sub("-", name).strip("-.")[:_STEM_CHARS]
    if stem == name:
        return name
    digest = hashlib.sha256(name.encode("utf-8", "surrogateescape")).hexdigest()[:8]
    return f"{stem}-{digest}" if stem else digest


@dataclass(frozen=True)
class FigureBlock:
    """A figure of the document: drawn by ``draw``, stored as ``figures/<name>.png``."""

    name: str
    caption: str
    draw: Callable[[], Figure] = field(repr=False)
    # What makes the interactive version (a Bokeh model), for the HTML only.
    interactive: Callable[[], object] | None = field(default=None, repr=False)

    @property
    def png(self) -> str:
        """Its PNG's path, relative to the report."""
        return f"{FIGURE_DIR}/{self.name}.png"


def _cell(value: object) -> str:
    # A table's numbers are formatted by its builder (study.report.human); a raw float left
    # over is shown the same way, never in scientific notation.
    if human.missing(value) and not isinstance(value, str):
        return human.NO_VALUE
    if isinstance(value, float):
        return human.sig(value)
    return str(value)


def anchor(text: str) -> str:
    """The HTML id of a heading: lower case, words joined by hyphens.

    >>> anchor("Table II, beside the paper's")
    'table-ii-beside-the-paper-s'
    """
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-")


@dataclass
class Document:
    """A report under construction.

    Parameters
    ----------
    title : str
        The first heading.
    """

    title: str
    _blocks: list[tuple[str, object]] = field(default_factory=list)
    # Files written beside the report (name → CSV table, or what makes it), linked from it.
    attachments: dict[str, pd.DataFrame | Callable[[], pd.DataFrame]] = field(default_factory=dict)
    # Where the appendix begins (the number of blocks before it; None: it has none).
    _appendix_at: int | None = None

    def heading(self, text: str, level: int = 2) -> None:
        """A section heading (level 2 and below; the title is level 1); level 2 headings
        make the table of contents."""
        self._blocks.append(("heading", (level, text)))

    def appendix(self, text: str) -> None:
        """The appendix's heading (level 2): what follows it is the report's detail, which a
        results page (:meth:`body_markdown`) leaves to the report."""
        self._appendix_at = len(self._blocks)
        self.heading(text)

    def contents(self) -> None:
        """The table of contents here: a link to every level-2 heading."""
        self._blocks.append(("contents", None))

    def paragraph(self, text: str) -> None:
        """A paragraph of plain text (Markdown emphasis, code spans and links are kept)."""
        self._blocks.append(("paragraph", text))

    def bullets(self, items: list[str]) -> None:
        """A bulleted list."""
        self._blocks.append(("bullets", list(items)))

    def table(self, frame: pd.DataFrame) -> None:
        """A table; its builder formats the numbers (missing values are shown as —)."""
        self._blocks.append(("table", frame.reset_index(drop=True)))

    def figure(
        self,
        name: str,
        caption: str,
        draw: Callable[[], Figure],
        interactive: Callable[[], object] | None = None,
    ) -> None:
        """A figure, drawn only by a writer: linked from the Markdown, embedded in the HTML;
        ``interactive`` makes the model the HTML shows in its place (the PNG below it); its
        file is named by :func:`file_stem` of ``name``."""
        block = FigureBlock(file_stem(name), caption, draw, interactive)
        self._blocks.append(("figure", block))

    def details(self, summary: str) -> None:
        """Open a collapsible section (``<details>`` in the HTML) until :meth:`end_details`."""
        self._blocks.append(("details", summary))

    def end_details(self) -> None:
        """Close the collapsible section opened last."""
        self._blocks.append(("end_details", None))

    def attach(self, name: str, frame: pd.DataFrame | Callable[[], pd.DataFrame]) -> str:
        """Keep ``frame`` (or a function that makes it, called only by a writer, as a figure
        is drawn) to be written as ``name``, a CSV path relative to the report; returns a
        Markdown link to it."""
        self.attachments[name] = frame
        return f"[{name}]({name})"

    def figures(self, *, body: bool = False) -> list[FigureBlock]:
        """The figures, in order (``body``: only those before the appendix)."""
        blocks = self._body() if body else self._blocks
        return [value for kind, value in blocks if kind == "figure"]

    def _body(self) -> list[tuple[str, object]]:
        return self._blocks[: self._appendix_at]

    def _headings(self) -> list[str]:
        return [v[1] for k, v in self._blocks if k == "heading" and v[0] == 2]

    def markdown(self) -> str:
        """The report as Markdown."""
        return self._markdown([f"# {self.title}", ""], self._blocks, FIGURE_DIR)

    def body_markdown(self, figures: str) -> str:
        """What comes before the appendix, for a page of its own (a results page of the
        documentation): no title and no table of contents (the page has its own), the figures
        linked under the folder ``figures``, relative to the page."""
        body = [(kind, value) for kind, value in self._body() if kind != "contents"]
        return self._markdown([], body, figures)

    def _markdown(self, out: list[str], blocks: list[tuple[str, object]], figures: str) -> str:
        for kind, value in blocks:
            if kind == "heading":
                level, text = value
                out += ["#" * level + " " + text, ""]
            elif kind == "contents":
                out += [" · ".join(f"[{h}](#{anchor(h)})" for h in self._headings()), ""]
            elif kind == "paragraph":
                out += [value, ""]
            elif kind == "bullets":
                out += [f"- {item}" for item in value] + [""]
            elif kind == "table":
                out += [*_markdown_table(value), ""]
            elif kind == "details":
                out += [f"### {value}", ""]
            elif kind == "figure":
                link = f"{figures}/{value.name}.png"
                out += [f"![{value.caption}]({link})", "", f"*{value.caption}*", ""]
        return "\n".join(out)

    def html(self, folder: Path) -> str:
        """The report as one HTML page, with its figures embedded from ``folder``'s
        ``figures/`` (where a writer has drawn them)."""
        body = [f"<h1>{html.escape(self.title)}</h1>"]
        for kind, value in self._blocks:
            if kind == "heading":
                level, text = value
                body.append(f'<h{level} id="{anchor(text)}">{html.escape(text)}</h{level}>')
            elif kind == "contents":
                links = "".join(
                    f'<li><a href="#{anchor(h)}">{html.escape(h)}</a></li>'
                    for h in self._headings()
                )
                body.append(f'<nav aria-label="contents"><ol>{links}</ol></nav>')
            elif kind == "paragraph":
                body.append(f"<p>{_inline(value)}</p>")
            elif kind == "bullets":
                items = "".join(f"<li>{_inline(item)}</li>" for item in value)
                body.append(f"<ul>{items}</ul>")
            elif kind == "table":
                body.append(_html_table(value))
            elif kind == "details":
                body.append(f"<details><summary>{_inline(value)}</summary>")
            elif kind == "end_details":
                body.append("</details>")
            else:
                body.append(_html_figure(value, Path(folder)))
        interactive = any(block.interactive for block in self.figures())
        return (
            "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
            "<meta name='viewport' content='width=device-width, initial-scale=1'>"
            f"<title>{html.escape(self.title)}</title><style>{_CSS}</style>"
            f"<script>{_PRINT_OPENS_DETAILS}</script>"
            + (_interactive_library() if interactive else "")
            + "</head><body>"
            + "\n".join(body)
            + "</body></html>\n"
        )


def _html_figure(block: FigureBlock, folder: Path) -> str:
    """A figure's HTML: its PNG embedded; with an interactive version, that version and the
    PNG below it in a collapsed section (opened for print)."""
    data = base64.b64encode((folder / block.png).read_bytes()).decode()
    caption = html.escape(block.caption)
    image = f'<img src="data:image/png;base64,{data}" alt="{caption}">'
    if block.interactive is None:
        return f"<figure>{image}<figcaption>{caption}</figcaption></figure>"
    # Bokeh is imported only for a document that has interactive figures.
    from study.figures.interactive import embed

    return (
        f'<figure class="interactive" data-figure="{html.escape(block.name)}">'
        f"{embed(block.interactive())}"
        f"<figcaption>{caption} (hover a point for its configuration and numbers; drag to "
        "pan, scroll to zoom, click a legend entry to hide it)</figcaption>"
        f"<details><summary>The static figure (as in report.md)</summary>{image}</details>"
        "</figure>"
    )


def _interactive_library() -> str:
    from study.figures.interactive import library

    return library()


def _markdown_table(frame: pd.DataFrame) -> list[str]:
    header = "| " + " | ".join(str(c) for c in frame.columns) + " |"
    align = (
        "|"
        + "|".join(
            "---:" if pd.api.types.is_numeric_dtype(frame[c]) else ":---" for c in frame.columns
        )
        + "|"
    )
    rows = [
        "| " + " | ".join(_cell(v).replace("|", "\\|") for v in row) + " |"
        for row in frame.itertuples(index=False)
    ]
    return [header, align, *rows]


# A cell that starts with a number is right-aligned, so that its digits line up.
_NUMERIC = re.compile(r"^[−+-]?[\d∞]")


def _html_cell(value: object) -> str:
    text = _cell(value)
    numeric = ' class="n"' if _NUMERIC.match(text) else ""
    return f"<td{numeric}>{_inline(text)}</td>"


def _html_table(frame: pd.DataFrame) -> str:
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in frame.columns)
    rows = "".join(
        "<tr>" + "".join(_html_cell(v) for v in row) + "</tr>"
        for row in frame.itertuples(index=False)
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>"


def _inline(text: str) -> str:
    """Markdown code spans, bold and links as HTML; everything else escaped."""
    parts = html.escape(text).split("`")
    text = "".join(f"<code>{p}</code>" if i % 2 else p for i, p in enumerate(parts))
    parts = text.split("**")
    text = "".join(f"<strong>{p}</strong>" if i % 2 else p for i, p in enumerate(parts))
    return re.sub(r"\[([^\]]+)\]\(([^)\s]+)\)", r'<a href="\2">\1</a>', text)


# Readable at 1280 px: a column of at most 72 rem, tables that wrap their cells rather than
# widen the page (and scroll inside themselves as a last resort), figures scaled to the
# column. In print, every collapsed section is opened and figures are kept whole.
_CSS = (
    "body{font-family:system-ui,sans-serif;max-width:72rem;margin:1.5rem auto;padding:0 1rem;"
    "line-height:1.45;overflow-wrap:break-word}"
    "table{border-collapse:collapse;margin:.75rem 0;font-size:.85rem;display:block;"
    "max-width:100%;overflow-x:auto}"
    "th,td{border:1px solid #ccc;padding:.2rem .45rem;text-align:left;vertical-align:top}"
    "th{background:#f3f3f3}td.n{text-align:right}"
    "figure{margin:1rem 0}img{max-width:100%;height:auto}figcaption{font-style:italic}"
    "code{background:#f3f3f3;padding:0 .2rem}"
    "nav ol{display:flex;flex-wrap:wrap;gap:.1rem 1.4rem;font-size:.85rem;margin:.4rem 0;"
    "padding-left:1.2rem}"
    "details{margin:.5rem 0;border:1px solid #ddd;padding:.3rem .6rem}"
    "summary{cursor:pointer;font-weight:600}"
    "@media print{body{max-width:none;margin:0}nav{display:none}"
    "details{border:none;padding:0}details::details-content{display:block;"
    "content-visibility:visible}figure,table{break-inside:avoid}a{color:inherit}}"
)
# Chromium prints a closed <details> closed: open them all before printing.
_PRINT_OPENS_DETAILS = (
    "addEventListener('beforeprint',()=>document.querySelectorAll('details')"
    ".forEach(d=>d.open=true))"
)
