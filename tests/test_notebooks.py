"""The analysis notebooks: saved clean, and run top to bottom on a small results tree."""

from __future__ import annotations

import base64
import sys
from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS_DIR = Path(__file__).resolve().parents[1] / "notebooks"
# The README shows one figure of each notebook: the first image of its cell tagged
# "readme-figure", regenerated here from the run on the small results (into docs/figures/ when
# the session ends, see the `readme_figures` fixture).
README_TAG = "readme-figure"
NOTEBOOKS = ["01-paper-reproduction.ipynb", "02-planner-comparison.ipynb"]
# Appended to the executed copy only: which Python the kernel runs.
PREFIX_PROBE = "import sys\nprint(sys.prefix)"


def read(name: str) -> nbformat.NotebookNode:
    nb = nbformat.read(NOTEBOOKS_DIR / name, as_version=4)
    nbformat.validate(nb)
    return nb


@pytest.mark.parametrize("name", NOTEBOOKS)
def test_notebook_is_saved_without_outputs(name):
    nb = read(name)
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
def test_notebook_runs_on_the_small_results(name, study_results, readme_figures, monkeypatch):
    nb = read(name)
    nb.cells.append(nbformat.v4.new_code_cell(PREFIX_PROBE))
    # The kernel inherits the environment when it starts; monkeypatch restores it afterwards.
    monkeypatch.setenv("STUDY_RESULTS", str(study_results))
    client = NotebookClient(
        nb,
        timeout=600,
        kernel_name="python3",
        resources={"metadata": {"path": str(NOTEBOOKS_DIR)}},
    )
    client.execute()  # raises CellExecutionError on the first cell that fails
    outputs = [out for cell in nb.cells if cell.cell_type == "code" for out in cell.outputs]
    assert not [out for out in outputs if out.output_type == "error"]
    images = [out for out in outputs if "image/png" in out.get("data", {})]
    assert len(images) >= 5, "the figures were not drawn inline"
    (tagged,) = [c for c in nb.cells if README_TAG in c.metadata.get("tags", [])]
    shown = [
        out["data"]["image/png"] for out in tagged.outputs if "image/png" in out.get("data", {})
    ]
    assert shown, "the README's figure was not drawn"
    png = base64.b64decode(shown[0])
    assert png.startswith(b"\x89PNG")
    (readme_figures / name.replace(".ipynb", ".png")).write_bytes(png)
    # The kernel ran the Python running the tests (the venv's, with the project installed).
    probe = nb.cells[-1].outputs
    assert probe and probe[0]["text"].strip() == sys.prefix
