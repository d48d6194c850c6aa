"""shipland: fixed-time autonomous shipboard landing of a helicopter (simulation and control).

Public API::

    from shipland import load_scenario, simulate, run_summary
    result = simulate(load_scenario("landing"))
    run_summary(result)["touchdown"]
"""

import hashlib
import os
import shutil
from pathlib import Path

__version__ = "0.1.0"
KERNEL_PACKAGES = ("models", "disturbances", "control", "sim")
KEEP_CACHES = 8  # kernel caches (one per source version) kept on disk, most recently used first


def _configure_numba_cache():
    """Point numba's on-disk cache at a folder keyed by a hash of this package's source.

    Numba invalidates a cached kernel only when *its own* file changes, not when a
    function it calls (in another file) changes; keying the folder by the source of
    every package that holds compiled code (models, disturbances, control, sim) makes a
    stale kernel impossible, while edits to the CLI, experiments or plotting keep the
    cache. Kernels that call glibc's libmvec (``shipland.simd``) and scalar ones never share
    a folder. ``NUMBA_CACHE_DIR`` overrides the location (with a ``simd``/``scalar``
    subfolder). Only the ``KEEP_CACHES`` most recently used folders are kept; older ones
    (earlier source versions) are deleted.
    """
    import numba

    from shipland.simd import SIMD  # kernels that call libmvec go to their own folder

    flavour = "simd" if SIMD else "scalar"
    if os.environ.get("NUMBA_CACHE_DIR"):
        numba.config.CACHE_DIR = str(Path(os.environ["NUMBA_CACHE_DIR"]) / flavour)
        return
    h = hashlib.sha1()
    root = Path(__file__).parent
    for f in sorted(f for d in KERNEL_PACKAGES for f in (root / d).rglob("*.py")):
        h.update(f.relative_to(root).as_posix().encode())
        h.update(f.read_bytes())
    h.update(flavour.encode())
    base = Path(os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache")
    folder = base / "shipland" / "numba" / h.hexdigest()[:16]
    numba.config.CACHE_DIR = str(folder)
    _prune_caches(folder)


def _prune_caches(current, keep=KEEP_CACHES):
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


_configure_numba_cache()


def __getattr__(name):
    # lazy public API (keeps `import shipland` light)
    if name in ("load_scenario", "list_scenarios"):
        from shipland.experiments import scenario
        return getattr(scenario, name)
    if name == "simulate":
        from shipland.sim.simulate import simulate
        return simulate
    if name == "run_summary":
        from shipland.experiments.metrics import run_summary
        return run_summary
    raise AttributeError(name)


__all__ = ["load_scenario", "list_scenarios", "simulate", "run_summary", "__version__"]
