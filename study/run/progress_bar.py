"""Progress of a study run: a bar on a terminal, plain periodic lines otherwise.

The total is known before the first unit starts (units and runs), so both forms show how far
the run is, its rate in runs per second, the time left and the failures so far.
"""

from __future__ import annotations

import sys
import time
from typing import TextIO

from tqdm import tqdm


def format_duration(seconds: float) -> str:
    """``3725`` → ``"1h02m05s"``; ``65`` → ``"1m05s"``; ``4.2`` → ``"4s"``.

    >>> format_duration(3725), format_duration(65), format_duration(4.2)
    ('1h02m05s', '1m05s', '4s')
    """
    seconds = round(seconds)
    hours, rest = divmod(seconds, 3600)
    minutes, secs = divmod(rest, 60)
    if hours:
        return f"{hours}h{minutes:02d}m{secs:02d}s"
    if minutes:
        return f"{minutes}m{secs:02d}s"
    return f"{secs}s"


class Progress:
    """Report units as they finish.

    Parameters
    ----------
    units, runs : int
        The totals of this run (units still to do, and their runs).
    stream : text stream
        Where to write (standard error by default; standard output stays for results).
    interval_s : float
        Seconds between two plain lines when ``stream`` is not a terminal.
    """

    def __init__(
        self, units: int, runs: int, *, stream: TextIO | None = None, interval_s: float = 10.0
    ) -> None:
        self._stream = stream or sys.stderr
        self.units, self.runs = units, runs
        self.units_done = self.runs_done = self.failures = 0
        self._t0 = self._last_line = time.monotonic()
        self._interval = interval_s
        self._bar = (
            tqdm(total=units, unit="unit", file=self._stream, dynamic_ncols=True)
            if self._stream.isatty()
            else None
        )

    def update(self, runs: int, *, failed: bool = False) -> None:
        """One unit finished with ``runs`` runs (or failed)."""
        self.units_done += 1
        self.runs_done += runs
        self.failures += failed
        if self._bar is not None:
            self._bar.set_postfix_str(f"{self._rate():.1f} runs/s, {self.failures} failed")
            self._bar.update(1)
        elif time.monotonic() - self._last_line >= self._interval or self.units_done == self.units:
            self._last_line = time.monotonic()
            print(self.line(), file=self._stream, flush=True)

    def line(self) -> str:
        """The plain progress line."""
        elapsed = time.monotonic() - self._t0
        left = (
            format_duration(elapsed / self.units_done * (self.units - self.units_done))
            if self.units_done
            else "unknown"
        )
        return (
            f"{self.units_done}/{self.units} units, {self.runs_done}/{self.runs} runs, "
            f"{self._rate():.1f} runs/s, {self.failures} failed, "
            f"elapsed {format_duration(elapsed)}, about {left} left"
        )

    def _rate(self) -> float:
        elapsed = time.monotonic() - self._t0
        return self.runs_done / elapsed if elapsed > 0 else 0.0

    def close(self) -> None:
        """End the bar (plain lines need nothing)."""
        if self._bar is not None:
            self._bar.close()
