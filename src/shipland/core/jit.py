"""JIT flags shared by every compiled kernel, and the on-disk kernel cache.

Every module that defines a numba kernel imports its flags from here, so the cache is
configured (once, at the first import of this module) before any ``cache=True`` kernel
is defined; ``import shipland`` alone does nothing of the kind.

* ``KERNEL``: a compiled function (``error_model="numpy"``: a division by zero gives
  inf/NaN, which the engine reports as a ``diverged`` run, instead of raising in a worker).
* ``INLINE``: the same, inlined into its callers (hot helpers: the compiler then shares
  repeated elementary functions between them).
* ``STEP``: a step kernel compiled without numba's runtime (NRT): it allocates nothing, so
  no call reference-counts its array arguments (docs/performance.md).
* ``FAST``: ``STEP`` plus FMA contraction and shared reciprocals (``contract``, ``arcp``;
  results change in the last bit, never by reassociation); ~7 % faster.
"""

import hashlib
import os
import shutil
from pathlib import Path

import numba

from shipland.core.simd import SIMD

KERNEL = dict(cache=True, nogil=True, error_model="numpy")
INLINE = dict(KERNEL, inline="always")
STEP = dict(KERNEL, _nrt=False)
FAST = dict(STEP, fastmath={"arcp", "contract"})

#: packages whose source the compiled kernels are built from (the cache key)
KERNEL_PACKAGES = ("core", "models", "disturbances", "control", "sim")
KEEP_CACHES = 8  # kernel caches (one per source version) kept on disk, most recently used first


def cache_folder():
    """The numba cache folder of this source version and SIMD choice.

    Numba invalidates a cached kernel only when *its own* file changes, not when a
    function it calls (in another file) changes; keying the folder by the source of every
    package that holds compiled code makes a stale kernel impossible, while edits to the
    configuration, studies, plotting or the CLI keep the cache. Kernels that call glibc's
    libmvec (``shipland.core.simd``) and scalar ones never share a folder.
    ``NUMBA_CACHE_DIR`` overrides the location (with a ``simd``/``scalar`` subfolder).
    """
    flavour = "simd" if SIMD else "scalar"
    if os.environ.get("NUMBA_CACHE_DIR"):
        return Path(os.environ["NUMBA_CACHE_DIR"]) / flavour, False
    h = hashlib.sha1()
    root = Path(__file__).resolve().parent.parent
    for f in sorted(f for d in KERNEL_PACKAGES for f in (root / d).rglob("*.py")):
        h.update(f.relative_to(root).as_posix().encode())
        h.update(f.read_bytes())
    h.update(flavour.encode())
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    return base / "shipland" / "numba" / h.hexdigest()[:16], True


def prune_caches(current, keep=KEEP_CACHES):
    """Mark ``current`` as just used and delete all but the ``keep`` newest sibling caches.

    A process of an older version whose folder goes meanwhile just compiles again.
    """
    try:
        current.mkdir(parents=True, exist_ok=True)
        os.utime(current)
        folders = sorted((d for d in current.parent.iterdir() if d.is_dir()),
                         key=lambda d: d.stat().st_mtime, reverse=True)
    except OSError:  # a read-only or vanished cache location: nothing to prune
        return
    for d in folders[keep:]:
        shutil.rmtree(d, ignore_errors=True)


def _configure_cache():
    folder, owned = cache_folder()
    numba.config.CACHE_DIR = str(folder)
    if owned:
        prune_caches(folder)


_configure_cache()
