"""``study bench``: the speed benchmark of our planners against peer libraries.

The benchmark lives in the repository's ``benchmarks/`` folder (it is not installed with the
package), so this command needs a source checkout; the peers are the optional ``bench`` extra.
"""

from __future__ import annotations

import argparse
import importlib
import sys
from pathlib import Path
from types import ModuleType

from study.errors import UsageError

_ROOT = Path(__file__).resolve().parents[2]


def _benchmark() -> ModuleType | None:
    """``benchmarks.peer_speed`` from the source checkout, or ``None`` if there is none."""
    if not (_ROOT / "benchmarks" / "peer_speed.py").is_file():
        return None
    if str(_ROOT) not in sys.path:
        sys.path.append(str(_ROOT))
    return importlib.import_module("benchmarks.peer_speed")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add ``study bench``."""
    parser = subparsers.add_parser(
        "bench",
        help="time astar and jps against pyastar2d, tcod and pathfinding",
        description=(
            "Time our astar and jps side by side with the peer libraries (pyastar2d, tcod, "
            "pathfinding; install the 'bench' extra) on Moving AI scenarios, and check the speed "
            "targets. Setup and compilation are never timed."
        ),
    )
    benchmark = _benchmark()
    if benchmark is not None:
        benchmark.build_parser(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the benchmark (prints a markdown report)."""
    benchmark = _benchmark()
    if benchmark is None:
        raise UsageError(f"the benchmark needs a source checkout: no benchmarks/ in {_ROOT}")
    try:
        return benchmark.run(args)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    except ImportError as exc:
        raise UsageError(
            f"a peer library is missing ({exc.name}); install the 'bench' extra"
        ) from None


USER_ERRORS = (UsageError,)
