"""Command-line values shared by the sub-commands."""

from __future__ import annotations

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
