"""The notebooks as tutorial pages, executed when the docs are built.

Before any page is read, every ``notebooks/*.ipynb`` is run top to bottom (nbclient, the
``python3`` kernel of the Python that builds the docs) against the results tree that
``STUDY_RESULTS`` names, and the executed copy is written to ``tutorials/notebooks/``, where
myst-nb renders it. The first image of each notebook's cell tagged ``readme-figure`` is written
to ``_generated/figures/<notebook>.png`` for the pages that show it. Both folders are build
outputs (ignored by git), so a build never changes a tracked file; the notebooks themselves stay
saved without outputs.

An executed copy is reused while its notebook and the results it read are unchanged (the key is
kept in the copy's metadata), so a rebuild by ``make docs`` does not run them again. The
executed copy also records which Python its kernel ran (``kernel_prefix``) and the results it
read (``study_results``), for the tests.
"""

from __future__ import annotations

import base64
import hashlib
import os
from pathlib import Path
from typing import Any

from sphinx.application import Sphinx
from sphinx.errors import ExtensionError
from sphinx.util import logging

logger = logging.getLogger(__name__)

DOCS = Path(__file__).resolve().parents[1]
NOTEBOOKS = DOCS.parent / "notebooks"
EXECUTED = DOCS / "tutorials" / "notebooks"
FIGURES = DOCS / "_generated" / "figures"
FIGURE_TAG = "readme-figure"
RESULTS_VARIABLE = "STUDY_RESULTS"
KEY = "docs_execution_key"
PREFIX_PROBE = "import sys\nprint(sys.prefix, end='')"
TIMEOUT_S = 600


def results_key(notebook: Path, results: Path) -> str:
    """What an executed copy depends on: the notebook's bytes and each results folder's
    manifest (a new run rewrites it)."""
    digest = hashlib.sha256(notebook.read_bytes())
    digest.update(str(results.resolve()).encode())
    for manifest in sorted(results.glob("*/manifest.json")):
        digest.update(manifest.read_bytes())
    return digest.hexdigest()


def execute(notebook: Path, results: Path, key: str) -> Any:
    """``notebook`` executed against ``results``; raises nbclient's CellExecutionError on the
    first cell that fails."""
    import nbformat
    from nbclient import NotebookClient

    nb = nbformat.read(notebook, as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell(PREFIX_PROBE))
    previous = os.environ.get(RESULTS_VARIABLE)
    # The kernel inherits the environment when it starts.
    os.environ[RESULTS_VARIABLE] = str(results.resolve())
    try:
        NotebookClient(
            nb,
            timeout=TIMEOUT_S,
            kernel_name="python3",
            resources={"metadata": {"path": str(notebook.parent)}},
        ).execute()
    finally:
        if previous is None:
            os.environ.pop(RESULTS_VARIABLE)
        else:
            os.environ[RESULTS_VARIABLE] = previous
    probe = nb.cells.pop()
    nb.metadata["kernel_prefix"] = "".join(out.get("text", "") for out in probe.outputs)
    nb.metadata["study_results"] = str(results.resolve())
    nb.metadata[KEY] = key
    return nb


def tagged_figure(nb: Any) -> bytes | None:
    """The first PNG of the notebook's cell tagged ``readme-figure``."""
    for cell in nb.cells:
        if FIGURE_TAG in cell.get("metadata", {}).get("tags", []):
            for out in cell.get("outputs", []):
                if "image/png" in out.get("data", {}):
                    return base64.b64decode(out["data"]["image/png"])
    return None


def execute_notebooks(app: Sphinx) -> None:
    import nbformat

    given = os.environ.get(RESULTS_VARIABLE)
    if not given:
        raise ExtensionError(
            f"{RESULTS_VARIABLE} is not set: the tutorials are the notebooks executed against a "
            "results tree (`make docs` makes a quick one)"
        )
    results = Path(given)
    if not results.is_dir():
        raise ExtensionError(f"{RESULTS_VARIABLE}={given}: not a folder")
    EXECUTED.mkdir(parents=True, exist_ok=True)
    FIGURES.mkdir(parents=True, exist_ok=True)
    sources = sorted(NOTEBOOKS.glob("*.ipynb"))
    for stale in EXECUTED.glob("*.ipynb"):
        if stale.name not in {s.name for s in sources}:
            stale.unlink()
    for source in sources:
        target = EXECUTED / source.name
        key = results_key(source, results)
        if target.exists() and nbformat.read(target, as_version=4).metadata.get(KEY) == key:
            logger.info("notebooks: %s unchanged, not executed again", source.name)
            nb = nbformat.read(target, as_version=4)
        else:
            logger.info("notebooks: executing %s against %s", source.name, results)
            nb = execute(source, results, key)
            nbformat.write(nb, target)
        figure = tagged_figure(nb)
        if figure is None:
            raise ExtensionError(f"{source}: no image in its cell tagged {FIGURE_TAG!r}")
        (FIGURES / source.with_suffix(".png").name).write_bytes(figure)


def setup(app: Sphinx) -> dict[str, Any]:
    app.connect("builder-inited", execute_notebooks)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
