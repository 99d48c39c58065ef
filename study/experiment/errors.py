"""The one error of experiment files: every problem at once, in one line."""

from __future__ import annotations

import os
from collections.abc import Iterable

# A file can hold a list of a million bad entries; the message names the first ones.
MAX_PROBLEMS_SHOWN = 20


class ExperimentError(ValueError):
    """A malformed experiment file, or a request the experiment cannot satisfy.

    The message is one line: every problem (the first :data:`MAX_PROBLEMS_SHOWN` of them,
    then how many more there are), each prefixed by the file, joined by ``"; "``.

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
        shown = [f"{where}: {p}" for p in self.problems[:MAX_PROBLEMS_SHOWN]]
        if len(self.problems) > MAX_PROBLEMS_SHOWN:
            shown.append(f"and {len(self.problems) - MAX_PROBLEMS_SHOWN:,} more problems")
        super().__init__("; ".join(shown))
