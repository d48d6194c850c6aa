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
* ``FAST``: the step kernels of the plant and the control laws: ``STEP``, without fastmath.
  FMA contraction and shared reciprocals (``contract``, ``arcp``) made a run ~7 % faster,
  but which multiply-adds fuse depends on what LLVM inlines, so a kernel specialised on a
  scenario's switches (``core.switches``) computed other last bits than the generic one;
  without them every specialisation is bit for bit the generic kernel
  (docs/performance.md, "Issue 21, fourth round").
* ``LINKED``: a step kernel compiled once (and cached) as its own function, which LLVM
  inlines into each caller when the caller's module links it (numba's ``forceinline``: the
  LLVM ``alwaysinline`` attribute; no second numba compilation, unlike ``INLINE``). For the
  loop's per-step calls (``advance``, ``sample``, the RK4 step and ``plant_rhs``): a call
  passes every array of its bundles by value (7-13 words each, ~560 words a step), ~12 % of
  a run (docs/performance.md, "Issue 21, eighth round"). ``KERNEL`` sets
  ``forceinline=False`` explicitly, since numba's callees inherit the flag when it is unset.

``specialise`` binds one source to its compiled callees (RK4 to a right-hand side, the run
loop to a controller); ``specialise_tree`` compiles a kernel with its compile-time switches
(``core.switches``) bound; ``python_reference`` gives a kernel's pure-Python twin.
"""

import hashlib
import os
import shutil
import types
from pathlib import Path

import numba
from numba.core.registry import CPUDispatcher as Dispatcher

from shipland.core.simd import SIMD

KERNEL = dict(cache=True, nogil=True, error_model="numpy", forceinline=False)
INLINE = dict(KERNEL, inline="always")
STEP = dict(KERNEL, _nrt=False)
FAST = dict(STEP)
LINKED = dict(STEP, forceinline=True)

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
        folders = sorted(
            (d for d in current.parent.iterdir() if d.is_dir()), key=lambda d: d.stat().st_mtime, reverse=True
        )
    except OSError:  # a read-only or vanished cache location: nothing to prune
        return
    for d in folders[keep:]:
        shutil.rmtree(d, ignore_errors=True)


def _configure_cache():
    folder, owned = cache_folder()
    numba.config.CACHE_DIR = str(folder)
    if owned:
        prune_caches(folder)


def specialise(pyfunc, **bind):
    """A copy of ``pyfunc`` whose global names ``bind`` refer to the given compiled functions.

    Numba cannot cache a kernel that receives compiled functions as arguments, so the
    one source of RK4 and of the run loop is bound to its right-hand side / controller
    here, at import time (cached) or for a user's controller (compiled on first use).
    """
    g = dict(pyfunc.__globals__)
    g.update(bind)
    return types.FunctionType(pyfunc.__code__, g, pyfunc.__name__, pyfunc.__defaults__)


def _names(code):
    """Every global name the code (and the code nested in it) refers to."""
    names, codes = set(), [code]
    while codes:
        c = codes.pop()
        names.update(c.co_names)
        codes += [k for k in c.co_consts if isinstance(k, types.CodeType)]
    return names


_COPIES = {}  # (Python function, suffix): its specialised copy (specialise_tree)


def specialise_tree(root, bind, suffix):
    """A compiled copy of ``root`` with the global names of ``bind`` bound to its values
    (the switches of ``core.switches``), and so, recursively, of every compiled function it
    calls that reaches one of those names; functions that reach none are shared with the
    generic kernel.

    numba takes a global as a compile-time constant, so ``if SWITCH and p.flag:`` with the
    switch bound to False is pruned before typing: what is switched off is not compiled.
    Each copy is named ``<qualified name>__<suffix>``: its own entries in the on-disk cache.
    Callees are found as global names, like :func:`python_reference`. A function's copy for
    a suffix is made once per process (one ``bind`` per ``suffix``): two trees specialised
    alike share it.
    """
    if (root.py_func, suffix) in _COPIES:
        return _COPIES[root.py_func, suffix]
    reach = {}

    def reaches(d):
        py = d.py_func
        if py not in reach:
            reach[py] = False  # a cycle reaches nothing through itself
            g = py.__globals__
            names = _names(py.__code__)
            reach[py] = any(n in bind for n in names) or any(
                reaches(g[n]) for n in names if isinstance(g.get(n), Dispatcher)
            )
        return reach[py]

    def copy(d):
        py = d.py_func
        if (py, suffix) in _COPIES:
            return _COPIES[py, suffix]
        g = dict(py.__globals__)
        names = _names(py.__code__)
        g.update({n: v for n, v in bind.items() if n in names})
        for n in names:
            if isinstance(g.get(n), Dispatcher) and reaches(g[n]):
                g[n] = copy(g[n])
        new = types.FunctionType(py.__code__, g, py.__name__, py.__defaults__, py.__closure__)
        new.__qualname__ = f"{py.__qualname__}__{suffix}"
        opts = {k: v for k, v in d.targetoptions.items() if k != "nopython"}
        if d._cache.__class__.__name__ != "NullCache":
            opts["cache"] = True
        _COPIES[py, suffix] = numba.njit(**opts)(new)
        return _COPIES[py, suffix]

    return copy(root) if reaches(root) else root


def python_reference(func, memo=None):
    """The pure-Python twin of a compiled function: the same source with every compiled
    callee replaced, recursively, by its own Python function.

    Callees are found as global names, closure cells and default arguments (a dispatcher
    reached as a module attribute, ``module.f(...)``, or inside a container stays
    compiled). For stepping through a kernel with a debugger and for the benchmark's numpy
    reference (``simulate(..., backend="python")``); in-process, unlike
    ``NUMBA_DISABLE_JIT``. ``memo`` (optional dict) receives {Python function: twin} for
    every function reached, each twin with its own copy of the globals.
    """
    memo = {} if memo is None else memo
    py = getattr(func, "py_func", func)
    if py in memo:
        return memo[py]

    def twin(v):
        return python_reference(v, memo) if isinstance(v, Dispatcher) else v

    g = dict(py.__globals__)
    cells = tuple(types.CellType() for _ in py.__closure__ or ())
    new = types.FunctionType(py.__code__, g, py.__name__, None, cells or None)
    memo[py] = new  # before recursing: callees may refer back to it
    for cell, old in zip(cells, py.__closure__ or ()):
        try:
            cell.cell_contents = twin(old.cell_contents)
        except ValueError:  # an empty cell stays empty
            pass
    new.__defaults__ = tuple(twin(v) for v in py.__defaults__) if py.__defaults__ else None
    new.__kwdefaults__ = {k: twin(v) for k, v in py.__kwdefaults__.items()} if py.__kwdefaults__ else None
    codes = [py.__code__]
    while codes:
        code = codes.pop()
        codes += [k for k in code.co_consts if isinstance(k, types.CodeType)]
        for name in code.co_names:
            if isinstance(g.get(name), Dispatcher):
                g[name] = twin(g[name])
    return new


_configure_cache()
