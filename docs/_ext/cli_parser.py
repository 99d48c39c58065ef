"""The ``study`` command's parser for sphinx-argparse, with every sub-command built.

:func:`study.cli.build_parser` also returns the exception types its commands treat as user
errors; sphinx-argparse wants the parser alone. A sub-command whose help is preformatted
(``RawDescriptionHelpFormatter``, as ``study solve``'s list of planners and parameters) has its
epilog shown as it prints, in a literal block: sphinx-argparse would read it as reStructuredText.
"""

from __future__ import annotations

import argparse
import textwrap


def parser() -> argparse.ArgumentParser:
    """The ``study`` parser with all its sub-commands."""
    from study.cli import build_parser

    top = build_parser()[0]
    for action in top._actions:
        if isinstance(action, argparse._SubParsersAction):
            for sub in action.choices.values():
                raw = issubclass(sub.formatter_class, argparse.RawDescriptionHelpFormatter)
                if raw and sub.epilog:
                    sub.epilog = "::\n\n" + textwrap.indent(sub.epilog, "    ")
    return top
