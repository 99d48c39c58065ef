"""Drops numba's cached code of exactly the modules an edit can have made stale.

Numba checks a cached function only against its own source file, yet a kernel has its helpers
and the constants it reads (``movement.py``'s model codes, say) compiled in from the modules it
imports: after an edit of ``_heap.py`` the cached A* kernel would still run the old heap. So each
module's cache is stamped with a digest of its own code and of every module of the package it
imports, directly or not; where the digest changed, that module's cached code is dropped and the
rest kept. The digest is of each module's syntax tree without docstrings, so an edit of a
docstring, a comment or the layout of a helper keeps its callers' compiled code (numba itself
still recompiles the functions of the file that was edited).

Sub-packages are covered: every ``*.py`` below the package counts, and each module's cache is
looked for where numba puts it — ``NUMBA_CACHE_DIR``'s folder for the module's directory when that
is set, the directory's ``__pycache__`` otherwise, and numba's user-wide fall-back.
"""

from __future__ import annotations

import ast
import hashlib
import json
import logging
import os
from pathlib import Path

logger = logging.getLogger(__name__)

# Per-file parse results, kept beside the package's compiled cache: a process that finds a
# file unchanged (same size and modification time) does not parse it again.
_MEMO_NAME = "kernel-sources.json"
_STAMP_SUFFIX = ".deps.sha256"


def _strip_docstrings(tree: ast.AST) -> ast.AST:
    for node in ast.walk(tree):
        if isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef):
            body = node.body
            if body and isinstance(body[0], ast.Expr) and isinstance(body[0].value, ast.Constant):
                if isinstance(body[0].value.value, str):
                    node.body = body[1:] or [ast.Pass()]
    return tree


def _module_name(package: str, root: Path, path: Path) -> str:
    parts = list(path.relative_to(root).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts.pop()
    return ".".join([package, *parts])


def _imports(tree: ast.AST, module: str, is_package: bool) -> set[str]:
    """Every absolute module name the tree imports, and ``module.name`` for each name imported
    from a module (the name may be a sub-module; only names that are modules are kept later)."""
    found: set[str] = set()
    own_package = module if is_package else module.rpartition(".")[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = own_package.split(".")
                base = base[: len(base) - node.level + 1]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            found.add(source)
            found.update(f"{source}.{alias.name}" for alias in node.names)
    return found


def _parse(path: Path, module: str, memo: dict) -> tuple[str, list[str]]:
    """The file's docstring-free syntax digest and the modules it imports (memoised)."""
    stat = path.stat()
    key = f"{stat.st_size}:{stat.st_mtime_ns}"
    entry = memo.get(module)
    if entry and entry.get("key") == key:
        return entry["digest"], entry["imports"]
    tree = ast.parse(path.read_bytes(), filename=str(path))
    imports = sorted(_imports(tree, module, path.name == "__init__.py"))
    digest = hashlib.sha256(ast.dump(_strip_docstrings(tree)).encode()).hexdigest()
    memo[module] = {"key": key, "digest": digest, "imports": imports}
    return digest, imports


def closure_digests(root: Path, package: str, memo: dict | None = None) -> dict[Path, str]:
    """For every module file below ``root`` (the package ``package``), a digest of its own code
    and of every module of the package it imports, directly or through others.

    Parameters
    ----------
    root : Path
        The package's folder.
    package : str
        Its import name.
    memo : dict, optional
        Per-file parse results from an earlier call, updated in place.

    Returns
    -------
    dict of Path to str
    """
    memo = {} if memo is None else memo
    files = {_module_name(package, root, path): path for path in sorted(root.rglob("*.py"))}
    guard = __name__
    parsed = {name: _parse(path, name, memo) for name, path in files.items()}
    for stale in set(memo) - set(files):
        del memo[stale]
    edges = {
        name: {dep for dep in imports if dep in files and dep not in (name, guard)}
        for name, (_, imports) in parsed.items()
    }
    digests: dict[Path, str] = {}
    for name, path in files.items():
        seen, todo = {name}, [name]
        while todo:
            for dep in edges[todo.pop()]:
                if dep not in seen:
                    seen.add(dep)
                    todo.append(dep)
        combined = hashlib.sha256()
        for dep in sorted(seen):
            combined.update(f"{dep}:{parsed[dep][0]};".encode())
        digests[path] = combined.hexdigest()
    return digests


def cache_folders(source: Path) -> list[Path]:
    """Every folder where numba may keep the compiled code of functions defined in ``source``,
    the one it uses first."""
    from numba.core import caching, config

    folders = [source.parent / "__pycache__"]
    subpath = caching._CacheLocator.get_suitable_cache_subpath(str(source))
    if config.CACHE_DIR:
        folders.insert(0, Path(config.CACHE_DIR) / subpath)
    try:
        from numba.misc.appdirs import AppDirs

        user_wide = AppDirs(appname="numba", appauthor=False).user_cache_dir
        folders.append(Path(user_wide) / subpath)
    except ImportError:
        pass
    return folders


def drop_stale_caches(root: Path, package: str) -> list[Path]:
    """Remove the cached compiled code of each module below ``root`` whose own code or imported
    modules changed since its code was cached; return the modules whose cache was dropped.

    Parameters
    ----------
    root : Path
        The package's folder.
    package : str
        Its import name.

    Returns
    -------
    list of Path
        The module files whose compiled code was dropped.
    """
    memo_path = root / "__pycache__" / _MEMO_NAME
    try:
        memo = json.loads(memo_path.read_text())
    except (OSError, ValueError):
        memo = {}
    memo = memo if isinstance(memo, dict) else {}
    dropped = []
    for source, digest in closure_digests(root, package, memo).items():
        for rank, folder in enumerate(cache_folders(source)):
            # The stamp must be where numba will write, before it writes there.
            if _drop_if_stale(folder, source.stem, digest, create=rank == 0):
                dropped.append(source)
    try:
        memo_path.parent.mkdir(exist_ok=True)
        tmp = memo_path.with_suffix(f".{os.getpid()}.tmp")
        tmp.write_text(json.dumps(memo))
        tmp.replace(memo_path)
    except OSError:
        pass  # a read-only install: its sources do not change
    if dropped:
        logger.info("sources changed: dropped the compiled code of %d module(s)", len(dropped))
    return dropped


def _drop_if_stale(folder: Path, stem: str, digest: str, create: bool) -> bool:
    """Numba names a function's files ``<file stem>.<qualified name>-<line>.py<ver>.nb[ic]``."""
    if create:
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError:
            return False
    if not folder.is_dir():
        return False
    stamp = folder / f"{stem}{_STAMP_SUFFIX}"
    try:
        if stamp.read_text() == digest:
            return False
    except OSError:
        pass
    cached = [path for pattern in ("nbi", "nbc") for path in folder.glob(f"{stem}.*.{pattern}")]
    try:
        for path in cached:
            path.unlink(missing_ok=True)
        stamp.write_text(digest)
    except OSError:
        return False
    return bool(cached)
