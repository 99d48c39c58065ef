"""Errors that mean a user's mistake on the command line (printed as one line, exit status 2)."""


class UsageError(ValueError):
    """A malformed command-line value, such as ``-o key`` without ``=value``."""
