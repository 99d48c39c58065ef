"""The ``study`` command line: one sub-command per module in :mod:`study.commands`.

Each command module defines ``register(subparsers)``, which adds its parser and sets
``func`` (called with the parsed arguments, returning an exit status), and may list in
``USER_ERRORS`` the exception types that mean a user's mistake. Those are printed as one line
on stderr with exit status 2 — never a traceback.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import signal
import sys
from collections.abc import Collection

from study.commands import COMMANDS


def build_parser(
    commands: Collection[str] | None = None,
) -> tuple[argparse.ArgumentParser, tuple[type[BaseException], ...]]:
    """The top-level parser and the exception types its commands treat as user errors.

    Only the modules of ``commands`` (default: all) are imported and their parsers built; the
    others appear in ``--help`` by their summary (:data:`study.commands.COMMANDS`).
    """
    parser = argparse.ArgumentParser(
        prog="study",
        description=(
            "Grid path planning for indoor service robots: maps, planners (A*, JPS, the "
            "hotel-robot paper's improved hybrid A* — a grid planner, not Dolgov's kinematic "
            "Hybrid A*), OMPL benchmarks and the paper's study."
        ),
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log progress to stderr")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    user_errors: list[type[BaseException]] = []
    for name, summary in COMMANDS.items():
        if commands is not None and name not in commands:
            subparsers.add_parser(name, help=summary)
            continue
        module = importlib.import_module(f"study.commands.{name}")
        module.register(subparsers)
        user_errors.extend(getattr(module, "USER_ERRORS", ()))
    if commands is None or commands:
        from maps.errors import MapFormatError  # every command may read a map

        user_errors.append(MapFormatError)
    return parser, tuple(user_errors)


def _command_of(argv: list[str]) -> str | None:
    """The sub-command ``argv`` names (its first word that is not an option), if it is one."""
    for word in argv:
        if not word.startswith("-"):
            return word if word in COMMANDS else None
    return None


def main(argv: list[str] | None = None) -> int:
    """Run the ``study`` command; returns the exit status."""
    argv = sys.argv[1:] if argv is None else argv
    command = _command_of(argv)
    parser, user_errors = build_parser([command] if command else [])
    args = parser.parse_args(argv)
    logging.basicConfig(
        level=logging.INFO if args.verbose else logging.WARNING,
        format="%(levelname)s %(name)s: %(message)s",
    )
    _show_compile_notices()
    signal.signal(signal.SIGTERM, _on_sigterm)
    try:
        return int(args.func(args) or 0)
    except user_errors as exc:
        print(f"study {args.command}: error: {_one_line(str(exc))}", file=sys.stderr)
        return 2
    except BrokenPipeError:
        # `study maps list | head` closes the pipe early; that is not an error.
        return 0
    except KeyboardInterrupt:
        print(
            f"study {args.command}: interrupted (finished units are kept; "
            "`study run --resume` continues a run)",
            file=sys.stderr,
        )
        return 130


def _one_line(message: str) -> str:
    """``message`` on one line: a line break in a value it quotes (a file name may have one)
    is written as its escape."""
    return message.replace("\r", "\\r").replace("\n", "\\n")


def _show_compile_notices() -> None:
    """Print the planners' one-line notice that kernels are compiling (``planners.query.search``'s
    ``compile_notices`` logger), with or without ``--verbose``, so that nobody thinks it hung."""
    notices = logging.getLogger("planners.compile")
    handler = logging.StreamHandler(sys.stderr)  # this call's stderr (tests replace it)
    handler.setFormatter(logging.Formatter("study: %(message)s"))
    notices.handlers = [handler]
    notices.setLevel(logging.INFO)
    notices.propagate = False


def _on_sigterm(signum, frame) -> None:
    # Unwind as for Ctrl-C, so that the backends' clean-up stops their worker processes.
    raise KeyboardInterrupt


if __name__ == "__main__":
    sys.exit(main())
