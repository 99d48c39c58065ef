"""Unit processes import nothing from the working directory, on either backend.

``study run`` (or ``dask worker``) is started in a folder that holds a decoy: a ``uuid.py``
(which every unit process imports early) that records who imported it and then behaves as the
standard library's, or a copy of the ``study`` package that records who imported it and
falsifies every path length. No unit process may import either, and the results must be the
real code's.
"""

from __future__ import annotations

import shutil
from pathlib import Path

import pandas as pd
import pytest

import study
from study.cli import main
from study.experiment import load_experiment
from study.run.backends import execute
from study.run.runner import plan
from tests.study.run.test_dask_faults import cluster, write_experiment

TINY = """\
name: tiny
seed: 5
runs: 1
time_limit_s: 0.5
maps: [paper-10x10]
queries:
  map: true
planners:
  astar: {planner: astar}
"""
# Written by a decoy when it is imported: one line per importing process.
MARKER = "imported-from-the-working-directory.txt"
# Columns of the planner's result (the provenance columns describe a tree that other work
# may edit while the tests run).
RESULTS = ["planner_config", "run", "status", "length_cells", "expanded_nodes", "path_valid"]
SHADOWED = "    return run_unit(unit)\n"
FALSIFIED = """\
    outcome = run_unit(unit)
    for row in outcome.rows:
        row["length_cells"] = -1.0
    return outcome
"""


def record_import(folder: Path) -> str:
    """Python that appends the importing process's id and arguments to ``folder``'s marker."""
    return (
        "import os as _os, sys as _sys\n"
        f"with open({str(folder / MARKER)!r}, 'a') as _marker:\n"
        "    _marker.write(f'{_os.getpid()} {_sys.argv}\\n')\n"
    )


def plant_uuid(folder: Path) -> None:
    """A ``uuid.py`` that records its import, then runs the standard library's."""
    stdlib_uuid = "_os.path.join(_os.path.dirname(_os.__file__), 'uuid.py')"
    (folder / "uuid.py").write_text(
        record_import(folder)
        + f"with open({stdlib_uuid}) as _source:\n"
        + f"    exec(compile(_source.read(), {stdlib_uuid}, 'exec'))\n"
    )


def plant_study(folder: Path) -> None:
    """A copy of the ``study`` package that records its import and falsifies path lengths."""
    decoy = folder / "study"
    shutil.copytree(
        Path(study.__file__).parent, decoy, ignore=shutil.ignore_patterns("__pycache__")
    )
    with open(decoy / "__init__.py", "a") as init:
        init.write(record_import(folder))
    backends = decoy / "run" / "backends.py"
    source = backends.read_text()
    assert source.count(SHADOWED) == 1, "the decoy's execute() must falsify the rows"
    backends.write_text(source.replace(SHADOWED, FALSIFIED))


DECOYS = {"uuid.py": plant_uuid, "study/": plant_study}


@pytest.fixture(scope="module")
def tiny_file(tmp_path_factory) -> Path:
    return write_experiment(tmp_path_factory.mktemp("tiny"), TINY)


@pytest.fixture(scope="module")
def real_rows(tiny_file) -> pd.DataFrame:
    """The tiny unit's results by the real code, run in this process."""
    (unit,) = plan(load_experiment(tiny_file))
    return pd.DataFrame(execute(unit).rows)[RESULTS]


def assert_real_results(out: Path, real_rows: pd.DataFrame, decoys: Path) -> None:
    """Nothing imported a decoy in ``decoys``, and ``out`` holds the real code's results."""
    runs = pd.read_parquet(out / "runs.parquet")
    pd.testing.assert_frame_equal(runs[RESULTS], real_rows, check_dtype=False)
    marker = decoys / MARKER
    imported = marker.read_text() if marker.exists() else ""
    assert not imported, f"decoys imported by (pid, argv):\n{imported}"


@pytest.mark.parametrize("decoy", sorted(DECOYS))
def test_a_local_unit_process_imports_nothing_from_the_working_directory(
    decoy, tiny_file, real_rows, tmp_path, monkeypatch
):
    folder = tmp_path / "started-here"
    folder.mkdir()
    DECOYS[decoy](folder)
    out = tmp_path / "out"
    monkeypatch.chdir(folder)
    assert main(["run", str(tiny_file), "--out", str(out), "--workers", "1"]) == 0
    assert_real_results(out, real_rows, folder)


def test_a_dask_unit_process_imports_nothing_from_the_working_directory(
    tiny_file, real_rows, tmp_path
):
    folder = tmp_path / "started-here"
    folder.mkdir()
    for plant in DECOYS.values():
        plant(folder)
    out = tmp_path / "out"
    with cluster(tmp_path / "cluster", cwd=folder) as started:
        assert main(["run", str(tiny_file), "--out", str(out), "--scheduler", started.address]) == 0
    assert_real_results(out, real_rows, folder)
