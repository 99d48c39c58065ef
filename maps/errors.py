"""The one exception type of the map layer."""

from __future__ import annotations

import os


class MapFormatError(ValueError):
    """A map, scenario or map-description file that does not follow its format.

    The message always names the file, the line where there is one, and what was expected,
    so that the command line can print it as a single line.

    Parameters
    ----------
    path : str or os.PathLike or None
        The file at fault (``None`` for in-memory input such as an array).
    message : str
        What is wrong and what was expected.
    line : int, optional
        1-based line number in ``path``.
    """

    def __init__(self, path: str | os.PathLike | None, message: str, line: int | None = None):
        self.path = None if path is None else os.fspath(path)
        self.line = line
        self.reason = message
        where = self.path if self.path is not None else "<input>"
        if line is not None:
            where = f"{where}:{line}"
        super().__init__(f"{where}: {message}")
