"""Building (or copying) frozen dataclasses made on every query without their ``__init__``.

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


def frozen_like(record: T, **changes: Any) -> T:
    """A copy of the frozen dataclass ``record`` with the fields in ``changes`` replaced (as
    :func:`dataclasses.replace`, without the generated ``__init__``)."""
    values = record.__dict__
    if not changes.keys() <= values.keys():
        raise TypeError(f"{type(record).__name__} has no field {sorted(changes - values.keys())}")
    copy = object.__new__(type(record))
    fields_of_copy = copy.__dict__
    fields_of_copy.update(values)
    fields_of_copy.update(changes)
    return copy
