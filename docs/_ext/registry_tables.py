"""Tables of what the code declares as data, built from the code when the docs are built.

``.. planner-table::``
    Every planner name (grid planners, then OMPL's): kind, summary, guarantee, cost model.
``.. planner-parameters::``
    For every planner, each parameter with its type, default, allowed values or range and help.
``.. runs-columns::``
    Every column of ``runs.parquet`` (:data:`study.columns.COLUMNS`).

Nothing here is typed in by hand: a parameter added to the registry, or a column to
:mod:`study.columns`, appears on the next build.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

from docutils import nodes
from sphinx.application import Sphinx
from sphinx.util.docutils import SphinxDirective

Cell = str | nodes.Node


def _cell(value: Cell) -> nodes.entry:
    entry = nodes.entry()
    if isinstance(value, nodes.Node):
        entry += value if isinstance(value, nodes.paragraph) else nodes.paragraph("", "", value)
    else:
        entry += nodes.paragraph(text=value)
    return entry


def table(
    headers: Sequence[str], rows: Iterable[Sequence[Cell]], widths: Sequence[int]
) -> nodes.table:
    """A docutils table with a header row; each cell text, or a node to put in a paragraph."""
    group = nodes.tgroup(cols=len(headers))
    for width in widths:
        group += nodes.colspec(colwidth=width)
    head = nodes.thead()
    head += nodes.row("", *(_cell(h) for h in headers))
    group += head
    body = nodes.tbody()
    for row in rows:
        body += nodes.row("", *(_cell(value) for value in row))
    group += body
    result = nodes.table(classes=["generated-table"])
    result += group
    return result


def literal(text: Any) -> nodes.literal:
    return nodes.literal(text=str(text))


def _value(value: Any) -> str:
    """A parameter value as a user writes it in an experiment file or on the command line."""
    if isinstance(value, bool):
        return "true" if value else "false"
    return str(value)


def _allowed(param: Any) -> str:
    """A parameter's allowed values or range, in words."""
    if param.choices is not None:
        return ", ".join(_value(c) for c in param.choices)
    words = "true, false" if param.type is bool else "any"
    if param.bounds is not None:
        low, high = param.bounds
        words = f"[{'-∞' if low is None else low}, {'∞' if high is None else high}]"
    if param.map_length is not None:
        words += f"; at most the map's diagonal ({param.map_length})"
    return words


def _guarantee(spec: Any) -> str:
    """Whether a planner is optimal with its defaults, and what voids it."""
    if not spec.grid:
        return "no (asymptotically optimal)" if spec.optimising else "no"
    defaults = spec.resolve({})
    words = "yes" if spec.is_optimal(defaults) else "no"
    if callable(spec.optimal):
        words += f" with the defaults; depends on the parameters ({spec.optimal.__name__})"
    voids = [
        f"{name}={_value(v)}"
        for name, values in spec.not_optimal_when.items()
        for v in values
        if name != "ompl_simplifier"
    ]
    if voids:
        words += "; not with " + ", ".join(voids)
    if "ompl_simplifier" in spec.not_optimal_when:
        words += "; not with an OMPL simplifier"
    return words


def _specs() -> list[Any]:
    from planners.lookup import planner_names, planner_spec

    return [planner_spec(name) for name in planner_names()]


class PlannerTable(SphinxDirective):
    """Every planner of the registry in one table."""

    def run(self) -> list[nodes.Node]:
        rows = []
        for spec in _specs():
            kind = "grid" if spec.grid else f"OMPL {spec.ompl_class}"
            if spec.anytime:
                kind += ", anytime"
            cost = getattr(spec, "cost_model", "path length (OMPL's objective)")
            rows.append((literal(spec.name), kind, spec.summary, _guarantee(spec), cost))
        headers = ("name", "kind", "what it is", "optimal", "cost model")
        return [table(headers, rows, (14, 8, 40, 22, 16))]


class PlannerParameters(SphinxDirective):
    """Every planner's parameters, one table per planner under a rubric with its name."""

    def run(self) -> list[nodes.Node]:
        result: list[nodes.Node] = []
        for spec in _specs():
            target = nodes.target("", "", ids=[f"parameters-{spec.name}"])
            rubric = nodes.rubric("", "", literal(spec.name))
            result += [target, rubric]
            if not spec.params:
                result.append(nodes.paragraph(text="No parameters."))
                continue
            rows = [
                (
                    literal(p.name),
                    p.type.__name__,
                    literal(_value(p.default)),
                    _allowed(p),
                    p.doc,
                )
                for p in spec.params
            ]
            headers = ("parameter", "type", "default", "allowed", "what it does")
            result.append(table(headers, rows, (16, 6, 12, 18, 48)))
        return result


class RunsColumns(SphinxDirective):
    """Every column of the runs table."""

    def run(self) -> list[nodes.Node]:
        from study.columns import COLUMNS

        rows = [
            (
                literal(c.name),
                c.dtype,
                c.unit,
                c.group,
                c.better or "",
                "yes" if c.timing else "",
                c.words,
            )
            for c in COLUMNS.values()
        ]
        headers = ("column", "type", "unit", "written by", "better", "a timing", "what it is")
        return [table(headers, rows, (20, 6, 6, 8, 6, 6, 48))]


def setup(app: Sphinx) -> dict[str, Any]:
    app.add_directive("planner-table", PlannerTable)
    app.add_directive("planner-parameters", PlannerParameters)
    app.add_directive("runs-columns", RunsColumns)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
