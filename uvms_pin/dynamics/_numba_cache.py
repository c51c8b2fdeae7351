"""Keep numba's on-disk cache of the compiled dynamics consistent with its sources.

numba invalidates a cached function when ITS source file changes, not when a
function it calls from another file does: after an edit of ``kernel.py`` alone,
the cached ``compiled.terms`` would still run the old kernel. So the compiled
modules share one fingerprint, the SHA-256 of all their numba sources; when it
differs from the one recorded beside the cache (``__pycache__``), this module
deletes those modules' cache files there, and numba compiles them afresh.

Only the in-tree cache (``__pycache__`` next to the sources, numba's default when
it is writable) is handled; a read-only install is not edited in place.
"""

from __future__ import annotations

import hashlib
from pathlib import Path

import hydrodynamics

__all__ = ["NUMBA_SOURCES", "clear_stale_caches"]

_DYNAMICS = Path(__file__).resolve().parent
NUMBA_SOURCES = (
    _DYNAMICS / "kernel.py",
    _DYNAMICS / "compiled.py",
    Path(hydrodynamics.__file__).resolve().parent / "line_drag.py",
)
"""Every source file with numba-compiled code of the dynamics."""

_MARKER = "uvms-numba-sources.sha256"


def fingerprint() -> str:
    """SHA-256 of the numba sources, in order."""
    digest = hashlib.sha256()
    for path in NUMBA_SOURCES:
        digest.update(path.read_bytes())
    return digest.hexdigest()


def clear_stale_caches() -> None:
    """Delete the cache files of :data:`NUMBA_SOURCES` if they were built from other sources."""
    current = fingerprint()
    for cache in sorted({path.parent / "__pycache__" for path in NUMBA_SOURCES}):
        marker = cache / _MARKER
        try:
            if marker.read_text().strip() == current:
                continue
        except OSError:
            pass
        try:
            for source in NUMBA_SOURCES:
                if source.parent / "__pycache__" == cache:
                    for stale in cache.glob(f"{source.stem}.*.nb[ic]"):
                        stale.unlink(missing_ok=True)
            cache.mkdir(exist_ok=True)
            marker.write_text(current + "\n")
        except OSError:  # a read-only install: numba uses its user-wide cache then
            continue
