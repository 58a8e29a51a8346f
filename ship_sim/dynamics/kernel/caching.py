"""numba's on-disk cache of the kernel, made stale by an edit of ANY file the kernel is built of.

numba keys a cached function to its own source file only (its caching notes: "cache
invalidation fails to recognize changes in functions defined in a different file").  The
kernel's functions inline code from several files (the other kernel modules,
``dynamics/layout.py``, ``ocean/sampler.py``, ``geometry/rotation.py``,
``dynamics/control.py``), so an edit of one of them would leave, e.g., ``advance_frame``
running its old cached code.  :func:`bind_to_sources` adds a digest of all those files to the
stamp numba stores with (and checks against) each cached function: any edit recompiles the
kernel, an unchanged tree still loads it from the cache.
"""
from __future__ import annotations

import hashlib
import pathlib
from types import ModuleType
from typing import Iterable

from numba.core.dispatcher import Dispatcher


def sources_digest(paths: Iterable[str]) -> str:
    """SHA-256 over the named files' bytes (sorted by path)."""
    digest = hashlib.sha256()
    for path in sorted(str(p) for p in paths):
        digest.update(path.encode())
        digest.update(pathlib.Path(path).read_bytes())
    return digest.hexdigest()


def bind_to_sources(modules: Iterable[ModuleType], sources: Iterable[ModuleType]) -> int:
    """Key the cache of every compiled function defined in ``modules`` to ``sources``' files.

    Must run before those functions are first called.  Returns how many were bound.
    """
    digest = sources_digest(module.__file__ for module in sources)
    bound = 0
    for module in modules:
        for value in vars(module).values():
            if not isinstance(value, Dispatcher) or value.py_func.__module__ != module.__name__:
                continue
            cache = getattr(value, '_cache', None)
            cache_file = getattr(cache, '_cache_file', None)
            if cache_file is None or not hasattr(cache_file, '_source_stamp'):
                continue                          # caching off for this function
            cache_file._source_stamp = (cache._impl.locator.get_source_stamp(), digest)
            bound += 1
    return bound
