"""The one numba decorator every compiled kernel and helper uses, and its cache's safety net.

``cache=True`` keeps compiled code between processes. ``_nrt=False`` turns off numba's runtime
(reference counting): the kernels allocate nothing — every array comes from the caller — and
without it numba emits no atomic reference-count updates for each array passed to a helper,
which made every heap operation three to four times slower.

Numba checks a cached function only against its own source file; a kernel's helpers and the
constants it reads are compiled in from other modules, so :mod:`planners._cache_guard` drops the
cached code of every module whose own code or imported modules changed, before any kernel of the
package is defined.
"""

from __future__ import annotations

from pathlib import Path

import numba as nb

from planners._cache_guard import drop_stale_caches

drop_stale_caches(Path(__file__).parent, __package__)

jit = nb.njit(cache=True, _nrt=False)
