"""Sphinx configuration of the project's documentation site (``make docs``; built by the tests).

The reference is generated from the code at build time: the API from the docstrings
(autosummary, recursive over the packages), the planner table from the registry, the command
line from its argparse parser and the runs table's columns from :mod:`study.columns`
(``_ext/``). The tutorials are the notebooks, executed at build time against ``STUDY_RESULTS``
(``_ext/notebooks.py``).
"""

from __future__ import annotations

import logging
import sys
from pathlib import Path

DOCS = Path(__file__).resolve().parent
sys.path.insert(0, str(DOCS / "_ext"))

project = "indoor-path-study"
author = "the indoor-path-study authors"
copyright = "the indoor-path-study authors, BSD-3-Clause"

extensions = [
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
    "myst_nb",
    "sphinxarg.ext",
    "registry_tables",
    "notebooks",
    "code_refs",
]

# Markdown pages (MyST) and notebooks (myst-nb, which brings MyST with it).
source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
myst_enable_extensions = ["colon_fence", "deflist"]
# Headings as link targets (`page.md#a-heading`), as on GitHub.
myst_heading_anchors = 3
# The notebooks are executed by `_ext/notebooks.py` before the pages are read (one execution
# that the tests check too); myst-nb renders the stored outputs.
nb_execution_mode = "off"
nb_merge_streams = True

exclude_patterns = ["_build", "_ext", "_static", "_templates", "**/.ipynb_checkpoints"]
templates_path = ["_templates"]

# The API reference: one page per module of the packages, found by walking them, so that a
# module moved or renamed needs no page edit.
autosummary_generate = True
autosummary_imported_members = False
# A package documents what it defines: its `__all__` re-exports are documented where they are
# defined (`planners.solve` in `planners.query.search`; `_ext/code_refs.py` resolves references to
# the public names), and `maps.catalog` the function would clash with `maps.catalog` the module.
autodoc_default_options = {"members": True, "show-inheritance": True, "ignore-module-all": True}
autodoc_member_order = "bysource"
# Signatures without annotations: the parameters' types are in the numpydoc sections, and the
# annotations name library types (numpy, pandas, OMPL) whose inventories are not available
# offline.
autodoc_typehints = "none"
# numpydoc: the members are listed by autosummary's module pages, not again in each class.
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False
# A documented object without a docstring fails the build, except the methods OMPL calls on
# our subclasses (OMPL documents them), and `study.stats.IntervalKind`, a typing alias, which
# cannot carry a docstring of its own (its comment documents it).
numpydoc_validation_checks = {"GL08"}
numpydoc_validation_exclude = {
    r"\.GridPlanner\.(clear|setup|solve)$",
    r"\.(Grid|Pose)ValidityChecker\.(clearance|isValid)$",
    r"\.(Grid|Pose)MotionValidator\.checkMotion$",
    r"\.LengthAndTurnObjective\.(motionCost|motionCostHeuristic|stateCost)$",
    r"\.IntervalKind$",
}
# Types in "Parameters" are prose ("tuple of ParamSpec", "callable"), not cross-references.
numpydoc_xref_param_type = False

# Every cross-reference must name something that exists (a broken one fails the -W build):
# `_ext/code_refs.py` resolves those Sphinx cannot by importing what they name, and leaves the
# warning of a name that nothing defines.
nitpicky = True
# A numpydoc "Attributes" entry that is also the name of a module or another attribute
# (`GridPlanner.params`, `planners.params`) is looked up loosely and found more than once; the
# link goes to the first, and a name found nowhere still fails.
suppress_warnings = ["ref.python"]

html_theme = "pydata_sphinx_theme"
html_title = "indoor-path-study"
html_theme_options = {
    "navigation_with_keys": False,
    # The left sidebar shows the current section only: each of the API's hundred pages would
    # otherwise render the whole tree (the slowest part of writing the site).
    "collapse_navigation": True,
    "navigation_depth": 2,
    "show_toc_level": 2,
    "secondary_sidebar_items": ["page-toc"],
    "footer_start": ["copyright"],
    "footer_end": [],
}
html_sidebars = {"index": [], "getting-started/*": []}
html_show_sourcelink = False
html_static_path = ["_static"]
html_css_files = ["site.css"]


class _ResultsMayBeEmpty(logging.Filter):
    """The Results toctree globs the pages that commands write: before any has run it matches
    nothing, which is not a fault (Sphinx's warning has no type that ``suppress_warnings`` can
    name)."""

    def filter(self, record: logging.LogRecord) -> bool:
        location = str(getattr(record, "location", ""))
        empty_glob = getattr(record, "subtype", None) == "empty_glob"
        return not (empty_glob and "results/index" in location)


def setup(app):
    logging.getLogger("sphinx.sphinx.directives.other").addFilter(_ResultsMayBeEmpty())
