"""Reading map-description YAML safely, with errors that name the file and line."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import yaml

from maps.errors import MapFormatError

# A description file is a few kilobytes; a huge one is a mistake (or an attack on the parser).
MAX_YAML_BYTES = 16 * 2**20


def read_yaml_mapping(path: str | os.PathLike) -> dict[str, Any]:
    """Parse ``path`` with PyYAML's safe loader and return its top-level mapping.

    Raises
    ------
    MapFormatError
        If the file cannot be read, is not valid YAML (the message gives the line), or its top
        level is not a mapping.
    """
    path = Path(path)
    try:
        size = path.stat().st_size
        if size > MAX_YAML_BYTES:
            raise MapFormatError(path, f"{size:,} bytes is too large for a map description")
        text = path.read_bytes().decode("utf-8")
    except MapFormatError:
        raise
    except FileNotFoundError:
        raise MapFormatError(path, "file not found") from None
    except UnicodeDecodeError as exc:
        raise MapFormatError(path, f"not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except OSError as exc:
        raise MapFormatError(path, f"cannot read the file ({exc.strerror})") from None
    try:
        # libyaml's safe loader when PyYAML has it (about 10x faster on the hotel's building file).
        data = yaml.load(text, Loader=getattr(yaml, "CSafeLoader", yaml.SafeLoader))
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
