"""A report as a list of blocks, written as Markdown and as one self-contained HTML file.

The same blocks give both files, so they never disagree; the HTML embeds its figures (PNG,
base64), so it can be mailed or archived as one file. A figure is a block with a name and a
function that draws it: building a document draws nothing, so its text can be made and read
alone; :meth:`Document.figures` lists what a writer must draw into ``figures/<name>.png``.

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
| 1.5 | x |
<BLANKLINE>
"""

from __future__ import annotations

import base64
import html
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd
from matplotlib.figure import Figure

FIGURE_DIR = "figures"


@dataclass(frozen=True)
class FigureBlock:
    """A figure of the document: drawn by ``draw``, stored as ``figures/<name>.png``."""

    name: str
    caption: str
    draw: Callable[[], Figure] = field(repr=False)

    @property
    def png(self) -> str:
        """Its PNG's path, relative to the report."""
        return f"{FIGURE_DIR}/{self.name}.png"


def _cell(value: object) -> str:
    if value is None or (isinstance(value, float) and math.isnan(value)) or value is pd.NA:
        return "—"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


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

    def heading(self, text: str, level: int = 2) -> None:
        """A section heading (level 2 and below; the title is level 1)."""
        self._blocks.append(("heading", (level, text)))

    def paragraph(self, text: str) -> None:
        """A paragraph of plain text (Markdown emphasis and code spans are kept as written)."""
        self._blocks.append(("paragraph", text))

    def bullets(self, items: list[str]) -> None:
        """A bulleted list."""
        self._blocks.append(("bullets", list(items)))

    def table(self, frame: pd.DataFrame) -> None:
        """A table; numbers are shown with four significant digits, missing values as —."""
        self._blocks.append(("table", frame.reset_index(drop=True)))

    def figure(self, name: str, caption: str, draw: Callable[[], Figure]) -> None:
        """A figure, drawn only by a writer: linked from the Markdown, embedded in the HTML."""
        self._blocks.append(("figure", FigureBlock(name, caption, draw)))

    def figures(self) -> list[FigureBlock]:
        """The figures, in order."""
        return [value for kind, value in self._blocks if kind == "figure"]

    def markdown(self) -> str:
        """The report as Markdown."""
        out = [f"# {self.title}", ""]
        for kind, value in self._blocks:
            if kind == "heading":
                level, text = value
                out += ["#" * level + " " + text, ""]
            elif kind == "paragraph":
                out += [value, ""]
            elif kind == "bullets":
                out += [f"- {item}" for item in value] + [""]
            elif kind == "table":
                out += [*_markdown_table(value), ""]
            else:
                out += [f"![{value.caption}]({value.png})", "", f"*{value.caption}*", ""]
        return "\n".join(out)

    def html(self, folder: Path) -> str:
        """The report as one HTML page, with its figures embedded from ``folder``'s
        ``figures/`` (where a writer has drawn them)."""
        body = [f"<h1>{html.escape(self.title)}</h1>"]
        for kind, value in self._blocks:
            if kind == "heading":
                level, text = value
                body.append(f"<h{level}>{html.escape(text)}</h{level}>")
            elif kind == "paragraph":
                body.append(f"<p>{_inline(value)}</p>")
            elif kind == "bullets":
                items = "".join(f"<li>{_inline(item)}</li>" for item in value)
                body.append(f"<ul>{items}</ul>")
            elif kind == "table":
                body.append(_html_table(value))
            else:
                data = base64.b64encode((Path(folder) / value.png).read_bytes()).decode()
                caption = html.escape(value.caption)
                body.append(
                    f'<figure><img src="data:image/png;base64,{data}" alt="{caption}">'
                    f"<figcaption>{caption}</figcaption></figure>"
                )
        return (
            "<!DOCTYPE html>\n<html lang='en'><head><meta charset='utf-8'>"
            f"<title>{html.escape(self.title)}</title><style>{_CSS}</style></head><body>"
            + "\n".join(body)
            + "</body></html>\n"
        )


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


def _html_table(frame: pd.DataFrame) -> str:
    head = "".join(f"<th>{html.escape(str(c))}</th>" for c in frame.columns)
    rows = "".join(
        "<tr>" + "".join(f"<td>{html.escape(_cell(v))}</td>" for v in row) + "</tr>"
        for row in frame.itertuples(index=False)
    )
    return f"<table><thead><tr>{head}</tr></thead><tbody>{rows}</tbody></table>"


def _inline(text: str) -> str:
    """Markdown code spans and bold as HTML; everything else escaped."""
    parts = html.escape(text).split("`")
    text = "".join(f"<code>{p}</code>" if i % 2 else p for i, p in enumerate(parts))
    parts = text.split("**")
    return "".join(f"<strong>{p}</strong>" if i % 2 else p for i, p in enumerate(parts))


_CSS = (
    "body{font-family:system-ui,sans-serif;max-width:72rem;margin:2rem auto;padding:0 1rem;"
    "line-height:1.45}table{border-collapse:collapse;margin:1rem 0;font-size:.9rem}"
    "th,td{border:1px solid #ccc;padding:.25rem .5rem;text-align:right}"
    "th{background:#f3f3f3}td:first-child,th:first-child{text-align:left}"
    "figure{margin:1.5rem 0}img{max-width:100%}figcaption{font-style:italic}"
    "code{background:#f3f3f3;padding:0 .2rem}"
)
