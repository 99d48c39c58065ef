"""Command-line values shared by the sub-commands."""

from __future__ import annotations

import argparse
import os
from collections.abc import Callable
from pathlib import Path

from study.errors import UsageError


def key_values(pairs: list[str], flag: str) -> dict[str, str]:
    """``["a=1", "b=x"]`` → ``{"a": "1", "b": "x"}``; ``UsageError`` naming ``flag`` otherwise."""
    out: dict[str, str] = {}
    for pair in pairs:
        key, sep, value = pair.partition("=")
        if not sep or not key.strip():
            raise UsageError(f"{flag} {pair!r} must be KEY=VALUE")
        if key.strip() in out:
            raise UsageError(f"{flag} {key.strip()!r} is given twice")
        out[key.strip()] = value.strip()
    return out


def number_type(
    convert: Callable[[str], float], accept: Callable[[float], bool], expected: str
) -> Callable[[str], float]:
    """An argparse ``type``: ``convert`` the text, refuse it unless ``accept``; the message says
    what was ``expected`` and what was given."""

    def parse(text: str) -> float:
        try:
            value = convert(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}") from None
        if not accept(value):
            raise argparse.ArgumentTypeError(f"expected {expected}, got {text!r}")
        return value

    return parse


positive_int = number_type(int, lambda v: v >= 1, "a positive whole number")


def utf8_path(path: Path, what: str, advice: str) -> None:
    """Refuse ``path`` with a ``UsageError`` if its name is not UTF-8: the command could
    neither print it nor pass it on as text. The message shows such bytes as ``\\xNN``.

    Parameters
    ----------
    path : Path
        The path from the command line.
    what : str
        The argument it came from, such as ``--out``.
    advice : str
        What to do instead.
    """
    try:
        str(path).encode("utf-8")
    except UnicodeEncodeError:
        shown = os.fsencode(path).decode("utf-8", "backslashreplace")
        raise UsageError(f"{what} {shown} is not a UTF-8 path: {advice}") from None
