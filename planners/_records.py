"""Building frozen dataclasses made on every query without their generated ``__init__``.

A frozen dataclass's ``__init__`` sets each field through ``object.__setattr__``, one call per
field: for :class:`~planners.result.SearchResult` (19 fields) and
:class:`~planners.problem.GridProblem` (9) that cost more than a short query's search.
"""

from __future__ import annotations

from dataclasses import fields
from typing import Any, TypeVar

T = TypeVar("T")

_NAMES: dict[type, frozenset[str]] = {}


def frozen_record(cls: type[T], values: dict[str, Any]) -> T:
    """``cls(**values)`` for a frozen dataclass without ``__post_init__`` or slots, ``values``
    holding every field (checked), for a fraction of the cost."""
    names = _NAMES.get(cls)
    if names is None:
        names = _NAMES[cls] = frozenset(f.name for f in fields(cls))  # type: ignore[arg-type]
    if values.keys() != names:
        raise TypeError(f"{cls.__name__} takes the fields {sorted(names)}, got {sorted(values)}")
    record = object.__new__(cls)
    record.__dict__.update(values)
    return record
