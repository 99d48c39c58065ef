"""The compiled cache's safety net: an edit of a compiled-in helper recompiles its callers, never
leaves them stale, and keeps what the edit cannot have changed."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from planners.kernels.cache_guard import closure_digests

REPO = Path(__file__).resolve().parents[2]

INIT = """
from pathlib import Path
from planners.kernels.cache_guard import drop_stale_caches
drop_stale_caches(Path(__file__).parent, __name__)
"""
HELPER = '''
"""A helper compiled into the kernels."""
import numba
VALUE = {value}

@numba.njit(cache=True)
def value():
    return VALUE
'''
KERNEL = """
import numba
from kpkg.helper import value

@numba.njit(cache=True)
def kernel():
    return value() * 10
"""
# A kernel in a sub-package, importing the helper relatively.
SUB_KERNEL = """
import numba
from ..helper import value

@numba.njit(cache=True)
def kernel():
    return value() * 100
"""
OTHER = '''
"""A module no kernel imports."""
ANSWER = {value}
'''


def _package(root: Path) -> Path:
    package = root / "kpkg"
    (package / "sub").mkdir(parents=True)
    (package / "__init__.py").write_text(INIT)
    (package / "sub" / "__init__.py").write_text("")
    (package / "helper.py").write_text(HELPER.format(value=1))
    (package / "kern.py").write_text(KERNEL)
    (package / "sub" / "kern2.py").write_text(SUB_KERNEL)
    (package / "other.py").write_text(OTHER.format(value=1))
    return package


def _run(root: Path, env: dict[str, str]) -> tuple[int, int]:
    code = "import kpkg.kern, kpkg.sub.kern2; print(kpkg.kern.kernel(), kpkg.sub.kern2.kernel())"
    out = subprocess.run(
        [sys.executable, "-c", code],
        cwd=root,
        env={**env, "PYTHONPATH": os.pathsep.join([str(root), str(REPO)])},
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    return int(out[0]), int(out[1])


def _cached(root: Path, stem: str) -> dict[str, int]:
    """The inode of each of a module's cached files, wherever numba put them."""
    return {path.name: path.stat().st_ino for path in root.rglob(f"{stem}.*.nb[ic]")}


@pytest.mark.parametrize("cache_dir", [False, True], ids=["in-tree", "NUMBA_CACHE_DIR"])
def test_an_edited_helper_recompiles_its_callers(tmp_path, cache_dir):
    package = _package(tmp_path / "src")
    env = dict(os.environ)
    env.pop("NUMBA_CACHE_DIR", None)
    if cache_dir:
        env["NUMBA_CACHE_DIR"] = str(tmp_path / "numba-cache")
    cache_root = tmp_path if cache_dir else package
    assert _run(package.parent, env) == (10, 100)
    kernel_files = _cached(cache_root, "kern")
    assert kernel_files, "numba cached nothing: the test would prove nothing"

    # Neither a module no kernel imports nor a helper's docstring can change the kernels.
    (package / "other.py").write_text(OTHER.format(value=2))
    helper = package / "helper.py"
    helper.write_text(helper.read_text().replace("compiled into", "compiled, into"))
    assert _run(package.parent, env) == (10, 100)
    assert _cached(cache_root, "kern") == kernel_files

    # The helper's code changes: both kernels, in the package and in its sub-package, recompile.
    helper.write_text(HELPER.format(value=2))
    assert _run(package.parent, env) == (20, 200)
    assert _run(package.parent, env) == (20, 200)


def test_the_planners_kernels_depend_on_what_they_compile_in(tmp_path):
    """On a copy of the planners' own sources: a change of the heap's code reaches A*, JPS and
    the hybrid's bidirectional JPS, not the smoothers; a docstring's change reaches nothing."""
    root = tmp_path / "planners"
    shutil.copytree(REPO / "planners", root, ignore=shutil.ignore_patterns("__pycache__"))

    def digests() -> dict[str, str]:
        found = closure_digests(root, "planners")
        return {path.relative_to(root).with_suffix("").as_posix(): d for path, d in found.items()}

    before = digests()
    heap = root / "kernels" / "heap.py"
    heap.write_text(heap.read_text().replace('"""', '"""Edited. ', 1))
    assert digests() == before
    heap.write_text(heap.read_text() + "\nEXTRA = 1\n")
    after = digests()
    changed = {module for module in before if after[module] != before[module]}
    assert {
        "kernels/heap",
        "search/astar",
        "search/jps/search",
        "search/jps/bidirectional",
        "search/theta_star",
    } <= changed
    assert not changed & {
        "smoothing/arcs",
        "smoothing/nav2_simple",
        "geometry/traversal",
        "geometry/clearance",
        "grid/movement",
    }
