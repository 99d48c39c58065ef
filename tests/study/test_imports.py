"""Reading results never loads OMPL or the compiled planners: the layers import downwards."""

from __future__ import annotations

import subprocess
import sys

import pytest

PROBE = """
import sys
import {module}
heavy = sorted(m for m in sys.modules if m.split(".")[0] in ("ompl", "numba"))
compiled = sorted(m for m in sys.modules if m in ("planners.query.search", "planners.registry"))
print(heavy[:3], compiled)
"""


@pytest.mark.parametrize(
    "module",
    ["study.report", "study.results", "study.stats", "study.figures", "study.paper.claims"],
)
def test_readers_of_results_import_neither_ompl_nor_numba(module):
    done = subprocess.run(
        [sys.executable, "-c", PROBE.format(module=module)],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    assert done.stdout.strip() == "[] []", done.stdout


def test_parsing_an_experiment_does_not_import_ompl():
    probe = (
        "import sys\nfrom study.experiment import load_experiment\n"
        "load_experiment('paper').units(planners=['astar', 'ompl-rrtstar'], max_queries=1)\n"
        "print(sorted(m for m in sys.modules if m.split('.')[0] == 'ompl')[:3])"
    )
    done = subprocess.run(
        [sys.executable, "-c", probe], capture_output=True, text=True, timeout=120, check=True
    )
    assert done.stdout.strip() == "[]", done.stdout
