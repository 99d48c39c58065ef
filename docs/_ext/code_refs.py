"""Cross-references that Sphinx cannot resolve by name, resolved by importing what they name.

The docstrings refer to objects as the code does: by a public alias (``planners.SearchResult``,
defined in ``planners.result``), by a name the module imported (``GridMap``), to a module
constant (which autodoc documents only with a doc comment), to a private helper or to another
library. For such a reference, the name is looked up by import, from the docstring's module
and class outwards:

* found, and documented under its defining name: the reference links there;
* found, but not documented (a constant, a private module, another library's object): it is
  shown as code without a link;
* not found anywhere: nothing is done, so Sphinx's "reference target not found" warning
  stands and the ``-W`` build fails. A misspelt or stale name is therefore still caught.
"""

from __future__ import annotations

import contextlib
import importlib
from typing import Any

from docutils import nodes
from sphinx.application import Sphinx
from sphinx.util.nodes import make_refnode

_MISSING = object()


def _import_path(dotted: str) -> tuple[Any, str] | None:
    """The object a dotted name names and its canonical dotted name, or ``None``.

    The longest importable module prefix is imported and the rest read as attributes; a
    dataclass field or annotated attribute without a class value counts as found.
    """
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except Exception:  # any failure to import means "not this prefix"
            continue
        canonical = obj.__name__
        for index in range(cut, len(parts)):
            attr = parts[index]
            value = getattr(obj, attr, _MISSING)
            if value is _MISSING:
                if index == len(parts) - 1 and _declared_attribute(obj, attr):
                    return None, f"{canonical}.{attr}"
                return None
            obj = value
            canonical = _canonical(obj) or f"{canonical}.{attr}"
        return obj, canonical
    return None


def _declared_attribute(obj: Any, attr: str) -> bool:
    """Whether class ``obj`` declares ``attr`` without a class value: an annotated field, or an
    instance attribute named in its docstring's numpydoc "Attributes" section."""
    if not isinstance(obj, type):
        return False
    if any(attr in getattr(k, "__annotations__", {}) for k in obj.__mro__):
        return True
    from numpydoc.docscrape import ClassDoc

    return any(p.name == attr for k in obj.__mro__ for p in ClassDoc(k)["Attributes"])


def _canonical(obj: Any) -> str | None:
    """``module.qualname`` where the object is defined (modules: their name)."""
    if isinstance(obj, type(importlib)):
        return obj.__name__
    obj = getattr(obj, "py_func", obj)  # a numba dispatcher: its Python function
    module, qualname = getattr(obj, "__module__", None), getattr(obj, "__qualname__", None)
    if isinstance(module, str) and isinstance(qualname, str) and "<" not in qualname:
        return f"{module}.{qualname}"
    return None


def _contexts(node: nodes.Element) -> list[str]:
    """The prefixes to try a name under: the class, the module, then its parent packages."""
    module, cls = node.get("py:module"), node.get("py:class")
    prefixes = []
    if module and cls:
        prefixes.append(f"{module}.{cls}")
    parts = module.split(".") if module else []
    prefixes += [".".join(parts[:cut]) for cut in range(len(parts), 0, -1)]
    return [*prefixes, ""]


def _documented_prefixes(objects: Any, target: str) -> list[str]:
    """The prefix of the one documented object whose name ends with the target's first part
    (a summary line in an autosummary table has lost its module: ``GridMap``)."""
    first = target.split(".")[0]
    matches = [name for name in objects if name.endswith(f".{first}")]
    return [matches[0].removesuffix(first)] if len(matches) == 1 else []


def resolve(app: Sphinx, env: Any, node: nodes.Element, contnode: nodes.Element) -> Any:
    if node.get("refdomain") != "py":
        return None
    objects = env.get_domain("py").objects
    target = node["reftarget"].lstrip(".~")
    names = [f"{prefix}.{target}" if prefix else target for prefix in _contexts(node)]
    names += [prefix + target for prefix in _documented_prefixes(objects, target)]
    for name in names:
        found = None
        with contextlib.suppress(Exception):
            found = _import_path(name)
        if found is None:
            continue
        entry = objects.get(found[1])
        if entry is not None:
            return make_refnode(
                app.builder, node["refdoc"], entry.docname, entry.node_id, contnode, found[1]
            )
        return contnode
    return None


def setup(app: Sphinx) -> dict[str, Any]:
    app.connect("missing-reference", resolve)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
