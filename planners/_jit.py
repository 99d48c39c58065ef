"""The one numba decorator every compiled kernel and helper uses, and its cache's safety net.

``cache=True`` keeps compiled code between processes. ``_nrt=False`` turns off numba's runtime
(reference counting): the kernels allocate nothing — every array comes from the caller — and
without it numba emits no atomic reference-count updates for each array passed to a helper,
which made every heap operation three to four times slower.

Numba checks a cached function only against its own source file, yet a kernel has its helpers
and the constants it reads (``movement.py``'s model codes, say) from other modules compiled into
it: after an edit of ``_heap.py`` the cached A* kernel would still run the old heap. So the
package's whole compiled cache is dropped whenever any of its modules changes (a digest of them
is kept beside the cache). With ``NUMBA_CACHE_DIR`` set, numba caches elsewhere and this safety
net does not reach it.
"""

from __future__ import annotations

import hashlib
import logging
from pathlib import Path

import numba as nb

logger = logging.getLogger(__name__)


def _drop_stale_caches() -> None:
    here = Path(__file__).parent
    digest = hashlib.sha256()
    # Every module of the package: any of them may define what a kernel compiles in.
    for source in sorted(here.glob("*.py")):
        digest.update(source.name.encode())
        digest.update(source.read_bytes())
    cache = here / "__pycache__"
    stamp = cache / "kernels.sha256"
    try:
        if stamp.read_text() == digest.hexdigest():
            return
    except OSError:
        pass
    try:
        for pattern in ("*.nbi", "*.nbc"):
            for path in cache.glob(pattern):
                path.unlink(missing_ok=True)
        cache.mkdir(exist_ok=True)
        stamp.write_text(digest.hexdigest())
        logger.info("kernel sources changed: dropped their compiled cache")
    except OSError:
        # A read-only install: numba then caches elsewhere, and the sources do not change.
        pass


_drop_stale_caches()

jit = nb.njit(cache=True, _nrt=False)
