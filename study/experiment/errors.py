"""The one error of experiment files: every problem at once, in one line."""

from __future__ import annotations

import os
from collections.abc import Iterable


class ExperimentError(ValueError):
    """A malformed experiment file, or a request the experiment cannot satisfy.

    The message is one line: every problem, each prefixed by the file, joined by ``"; "``.

    Parameters
    ----------
    path : str or os.PathLike or None
        The experiment file.
    problems : iterable of str
        What is wrong, each naming the key and what is valid there.
    line : int, optional
        The 1-based line of the file, where there is one (YAML syntax errors).
    """

    def __init__(
        self,
        path: str | os.PathLike | None,
        problems: Iterable[str],
        line: int | None = None,
    ):
        self.path = None if path is None else os.fspath(path)
        self.line = line
        # Each problem on one line, so that the whole message is one line.
        self.problems = tuple(" ".join(str(p).split()) for p in problems)
        where = self.path if self.path is not None else "<experiment>"
        if line is not None:
            where = f"{where}:{line}"
        super().__init__("; ".join(f"{where}: {p}" for p in self.problems))
