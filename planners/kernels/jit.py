"""The package's two numba decorators, and its compiled cache's safety net.

Every compiled function of the package takes its decorator from here, so that the safety net has
run before numba loads any of their cached code:

* :data:`jit` — the search kernels and their helpers. ``cache=True`` keeps compiled code between
  processes. ``_nrt=False`` turns off numba's runtime (reference counting): these kernels
  allocate nothing — every array comes from the caller — and without it numba emits no atomic
  reference-count updates for each array passed to a helper, which made every heap operation
  three to four times slower.
* :data:`jit_allocating` — the geometry and smoothing functions, which make arrays of their
  own and so need numba's runtime; cached alike.

Numba checks a cached function only against its own source file; a kernel's helpers and the
constants it reads are compiled in from other modules, so :mod:`planners.kernels.cache_guard`
drops the cached code of every module whose own code or imported modules changed, before any
compiled function of the package is defined.
"""

from __future__ import annotations

from pathlib import Path

import numba as nb

from planners.kernels.cache_guard import drop_stale_caches

# The whole package: a kernel compiles in helpers and constants from other sub-packages.
drop_stale_caches(Path(__file__).parents[1], "planners")

# forceinline stated, not left unset: numba gives a function it first compiles inside one that
# LLVM inlines (forceinline=True) that flag too, so which kernel compiled first would decide
# how a shared helper is compiled for every other kernel.
jit = nb.njit(cache=True, _nrt=False, forceinline=False)
jit_allocating = nb.njit(cache=True, forceinline=False)
