"""The analysis notebooks: saved clean, and run top to bottom on a small results tree.

The docs build executes them (``docs/_ext/notebooks.py``, against the `study_results` tree) and
renders the executed copies as its tutorial pages; these tests check those copies, so that each
notebook runs once per session.
"""

from __future__ import annotations

import base64
import sys
from pathlib import Path

import nbformat
import pytest

from tests.conftest import EXECUTED_NOTEBOOKS

NOTEBOOKS_DIR = Path(__file__).resolve().parents[1] / "notebooks"
# The docs show one figure of each notebook: the first image of its cell tagged
# "readme-figure", drawn by the docs build from the executed notebook.
README_TAG = "readme-figure"
NOTEBOOKS = ["01-paper-reproduction.ipynb", "02-planner-comparison.ipynb"]


def read(path: Path) -> nbformat.NotebookNode:
    nb = nbformat.read(path, as_version=4)
    nbformat.validate(nb)
    return nb


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_is_saved_without_outputs(name):
    nb = read(NOTEBOOKS_DIR / name)
    assert nb.nbformat == 4
    code = [cell for cell in nb.cells if cell.cell_type == "code"]
    assert code, "a notebook without code"
    for i, cell in enumerate(code):
        assert cell.outputs == [], f"code cell {i} has saved outputs"
        assert cell.execution_count is None, f"code cell {i} has an execution count"
    assert sum(README_TAG in cell.metadata.get("tags", []) for cell in code) == 1
    # The results folder is chosen in the first code cell, from STUDY_RESULTS.
    assert 'RESULTS = Path(os.environ.get("STUDY_RESULTS", "../results"))' in code[0].source


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_runs_on_the_small_results(name, docs_site, study_results):
    docs_site.require()
    nb = read(EXECUTED_NOTEBOOKS / name)
    # This session's execution, not an earlier build's copy.
    assert nb.metadata["study_results"] == str(study_results.resolve())
    source = read(NOTEBOOKS_DIR / name)
    assert [c.source for c in nb.cells] == [c.source for c in source.cells]
    outputs = [out for cell in nb.cells if cell.cell_type == "code" for out in cell.outputs]
    assert not [out for out in outputs if out.output_type == "error"]
    images = [out for out in outputs if "image/png" in out.get("data", {})]
    assert len(images) >= 5, "the figures were not drawn inline"
    (tagged,) = [c for c in nb.cells if README_TAG in c.metadata.get("tags", [])]
    shown = [
        out["data"]["image/png"] for out in tagged.outputs if "image/png" in out.get("data", {})
    ]
    assert shown, "the docs' figure was not drawn"
    assert base64.b64decode(shown[0]).startswith(b"\x89PNG")
    # The kernel ran the Python running the tests (the venv's, with the project installed).
    assert nb.metadata["kernel_prefix"] == sys.prefix
