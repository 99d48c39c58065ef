"""The planners package's rooms and the direction of their dependencies.

Each sub-package imports, and the imports between them run one way: geometry and the cost
fields are the ground floor (they never import a search, a method, a smoother, a query or
OMPL), the kernels import neither searches nor methods, and the paper's method is reached
only through the registry.
"""

from __future__ import annotations

import ast
import importlib
from pathlib import Path

import pytest

import planners

ROOT = Path(planners.__file__).parent
SUB_PACKAGES = sorted(
    ".".join(("planners", *path.parent.relative_to(ROOT).parts))
    for path in ROOT.rglob("__init__.py")
    if path.parent != ROOT
)
# Which rooms a room may not import from.
_ABOVE_THE_GROUND_FLOOR = (
    "planners.search",
    "planners.methods",
    "planners.smoothing",
    "planners.query",
    "planners.ompl",
    "planners.registry",
)
FORBIDDEN = {
    "planners.geometry": _ABOVE_THE_GROUND_FLOOR,
    "planners.costs": _ABOVE_THE_GROUND_FLOOR,
    "planners.grid": ("planners.search", "planners.methods", "planners.query", "planners.ompl"),
    "planners.kernels": ("planners.search", "planners.methods", "planners.query", "planners.ompl"),
    "planners.search": ("planners.methods", "planners.query", "planners.ompl"),
    "planners.smoothing": ("planners.search", "planners.methods", "planners.query"),
}


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imported_modules(path: Path) -> set[str]:
    """Every module the file names in an import statement (absolute names)."""
    found = set()
    for node in ast.walk(ast.parse(path.read_text())):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and not node.level:
            found.add(node.module)
            found.update(f"{node.module}.{alias.name}" for alias in node.names)
    return found


def within(name: str, room: str) -> bool:
    return name == room or name.startswith(room + ".")


MODULES = {module_name(path): imported_modules(path) for path in sorted(ROOT.rglob("*.py"))}


def test_the_rooms_are_the_sub_packages():
    assert SUB_PACKAGES == [
        "planners.costs",
        "planners.geometry",
        "planners.grid",
        "planners.kernels",
        "planners.methods",
        "planners.ompl",
        "planners.query",
        "planners.search",
        "planners.search.incremental",
        "planners.search.jps",
        "planners.smoothing",
    ]


@pytest.mark.parametrize("package", SUB_PACKAGES)
def test_each_sub_package_imports(package):
    assert importlib.import_module(package).__doc__


@pytest.mark.parametrize("room", sorted(FORBIDDEN))
def test_dependencies_run_one_way(room):
    wrong = sorted(
        f"{module} imports {name}"
        for module, names in MODULES.items()
        if within(module, room)
        for name in names
        if any(within(name, other) for other in FORBIDDEN[room])
    )
    assert not wrong


def test_only_the_registry_imports_the_methods():
    importers = sorted(
        module
        for module, names in MODULES.items()
        if not within(module, "planners.methods")
        and any(within(name, "planners.methods") for name in names)
    )
    assert importers == ["planners.registry"]
