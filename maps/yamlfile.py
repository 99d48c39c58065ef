"""Reading map-description YAML safely, with errors that name the file and line."""

from __future__ import annotations

import os
import reprlib
from pathlib import Path
from typing import Any

import yaml

from maps.errors import MapFormatError
from maps.limits import read_capped

# A description file is a few kilobytes; a huge one is a mistake (or an attack on the parser).
MAX_YAML_BYTES = 16 * 2**20
# Aliases let a kilobyte of YAML stand for billions of nodes ("billion laughs"): a document is
# refused when its nodes, each alias counted as a copy of what it names, pass this many. The
# hotel's building file, the largest shipped, has about 16,000.
MAX_YAML_NODES = 2_000_000


class _ShortRepr(reprlib.Repr):
    def repr_int(self, x: int, level: int) -> str:
        # repr() of an int of over 4,300 digits raises ValueError: say its size instead.
        return repr(x) if x.bit_length() <= 64 else f"<int of {x.bit_length():,} bits>"


_REPR = _ShortRepr()  # keyword arguments need Python 3.12
_REPR.maxlevel, _REPR.maxstring, _REPR.maxother = 3, 60, 60
_REPR.maxdict = _REPR.maxlist = _REPR.maxtuple = _REPR.maxset = 6


def short_repr(value: Any, limit: int = 80) -> str:
    """A bounded ``repr`` for error messages: its work and length do not grow with the value.

    >>> short_repr("x" * 1000)[:20], len(short_repr(list(range(10**6)))), short_repr(7**9000)
    ("'xxxxxxxxxxxxxxxxxxx", 23, '<int of 25,267 bits>')
    """
    text = _REPR.repr(value).replace("\n", "\\n")
    return text if len(text) <= limit else text[: limit - 3] + "..."


def short_list(values: Any, count: int = 10) -> str:
    """At most ``count`` of ``values``, each a :func:`short_repr`, and how many are left out.

    >>> short_list(["L1", "L2"]), short_list(range(100), count=2)
    ("'L1', 'L2'", '0, 1 and 98 more')
    """
    values = list(values)
    shown = ", ".join(short_repr(value) for value in values[:count])
    return shown if len(values) <= count else f"{shown} and {len(values) - count:,} more"


def expanded_node_count(node: yaml.Node, budget: int) -> int:
    """How many nodes the document rooted at ``node`` has with every alias expanded, counted
    up to ``budget`` (anything over it is returned as ``budget + 1``).

    Aliases are shared node objects, so the count is memoised per node: linear in the document
    as written, whatever it expands to. A node that contains itself counts as over the budget.
    """
    sizes: dict[int, int] = {}
    open_nodes: set[int] = set()
    stack: list[tuple[yaml.Node, bool]] = [(node, False)]
    while stack:
        current, children_done = stack.pop()
        key = id(current)
        if key in sizes:
            continue
        children = _children(current)
        if children_done:
            open_nodes.discard(key)
            sizes[key] = min(budget + 1, 1 + sum(sizes[id(child)] for child in children))
            continue
        if key in open_nodes:
            return budget + 1  # a recursive alias
        open_nodes.add(key)
        stack.append((current, True))
        for child in children:
            if id(child) in open_nodes:
                return budget + 1
            if id(child) not in sizes:
                stack.append((child, False))
    return sizes[id(node)]


def _children(node: yaml.Node) -> list[yaml.Node]:
    if isinstance(node, yaml.SequenceNode):
        return list(node.value)
    if isinstance(node, yaml.MappingNode):
        return [part for pair in node.value for part in pair]
    return []


class BoundedSafeLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
    """PyYAML's safe loader (libyaml's when PyYAML has it: about 10x faster on the hotel's
    building file) that refuses a document whose aliases expand past :data:`MAX_YAML_NODES`
    nodes, before anything is built from it."""

    def get_single_data(self):
        node = self.get_single_node()
        if node is None:
            return None
        if expanded_node_count(node, MAX_YAML_NODES) > MAX_YAML_NODES:
            raise yaml.constructor.ConstructorError(
                None,
                None,
                f"its aliases expand to more than {MAX_YAML_NODES:,} values "
                "(a recursive alias, or an alias bomb)",
                node.start_mark,
            )
        return self.construct_document(node)


def read_yaml_mapping(path: str | os.PathLike) -> dict[str, Any]:
    """Parse ``path`` with PyYAML's safe loader and return its top-level mapping.

    Raises
    ------
    MapFormatError
        If the file cannot be read, is not a regular file, is larger than
        :data:`MAX_YAML_BYTES`, is not valid YAML (the message gives the line), or its top
        level is not a mapping.
    """
    path = Path(path)
    try:
        text = read_capped(path, MAX_YAML_BYTES, "map description").decode("utf-8")
    except UnicodeDecodeError as exc:
        raise MapFormatError(path, f"not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    try:
        data = yaml.load(text, Loader=BoundedSafeLoader)
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        line = mark.line + 1 if mark is not None else None
        problem = exc.problem or exc.context or "invalid YAML"
        raise MapFormatError(path, f"invalid YAML: {problem}", line=line) from None
    except yaml.YAMLError as exc:
        raise MapFormatError(path, f"invalid YAML: {exc}") from None
    if not isinstance(data, dict):
        kind = "empty" if data is None else type(data).__name__
        raise MapFormatError(path, f"expected a YAML mapping at the top level, found {kind}")
    return data
