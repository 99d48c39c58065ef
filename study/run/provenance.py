"""Where a result came from: the code's commit, the packages, the machine.

Every result row carries these fields (asv and pytest-benchmark keep the same), so a number in
a report can always be traced to the code and the machine that produced it. They are computed
in the process that runs the planners — on a Dask cluster that is the worker, not the driver.
"""

from __future__ import annotations

import functools
import hashlib
import os
import platform
import socket
import subprocess
from importlib import metadata
from pathlib import Path

PROJECT_ROOT = Path(__file__).resolve().parent.parent
# Distributions whose versions decide the results (planners, checkers, storage).
PACKAGES = ("indoor-path-study", "ompl", "numpy", "numba", "scipy", "pandas", "pyarrow")


def _git(*args: str) -> str | None:
    try:
        done = subprocess.run(
            ["git", "-C", str(PROJECT_ROOT), *args],
            capture_output=True,
            text=True,
            timeout=10,
            check=True,
        )
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout.strip()


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


@functools.cache
def provenance() -> dict[str, str | bool | int]:
    """The code, package and machine facts of this process (computed once per process).

    Returns
    -------
    dict
        ``commit`` (``"unknown"`` outside a git checkout), ``dirty`` (uncommitted changes to
        tracked files), ``diff_sha256`` (the hash of those changes, empty when clean),
        ``<package>_version`` for each of :data:`PACKAGES`, ``python_version``,
        ``host``, ``cpu``, ``cpu_count`` and ``platform``.
    """
    commit = _git("rev-parse", "HEAD")
    status = _git("status", "--porcelain", "--untracked-files=no") if commit else None
    diff = _git("diff", "HEAD") if status else None
    facts: dict[str, str | bool | int] = {
        "commit": commit or "unknown",
        "dirty": bool(status),
        # Tells two different sets of uncommitted changes on one commit apart.
        "diff_sha256": hashlib.sha256(diff.encode()).hexdigest() if diff else "",
    }
    for package in PACKAGES:
        try:
            version = metadata.version(package)
        except metadata.PackageNotFoundError:
            version = "not installed"
        facts[f"{package.replace('-', '_')}_version"] = version
    facts.update(
        python_version=platform.python_version(),
        host=socket.gethostname(),
        cpu=_cpu_model(),
        cpu_count=os.cpu_count() or 0,
        platform=platform.platform(),
    )
    return facts
