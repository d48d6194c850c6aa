"""Whether the kernels use glibc's libmvec (decided once per process, before any kernel loads).

True when ``SHIPLAND_SIMD`` is not ``0``, numba compiles for this machine's CPU with AVX2
and FMA (so a <4 x double> argument travels in a ymm register, as libmvec's AVX2
functions expect), and libmvec loads. ``shipland._configure_numba_cache`` keys the kernel
cache by this value: a kernel compiled to call libmvec is never loaded where it is absent.
"""

import ctypes.util
import os


def _available():
    if os.environ.get("SHIPLAND_SIMD", "1") == "0":
        return False
    try:
        import llvmlite.binding as llvm
        import numba

        if numba.config.CPU_NAME not in (None, "host") or not numba.config.ENABLE_AVX:
            return False  # kernels built for another or a generic CPU
        feats = numba.config.CPU_FEATURES
        if feats:  # an explicit feature list must enable both, and not disable AVX
            if not ("+avx2" in feats and "+fma" in feats) or "-avx" in feats:
                return False
        host = llvm.get_host_cpu_features()
        if not (host.get("avx2") and host.get("fma")):
            return False
        lib = ctypes.util.find_library("mvec")
        if lib is None:
            return False
        llvm.load_library_permanently(lib)  # before any cached kernel that calls it loads
        return True
    except (OSError, RuntimeError, ImportError):
        return False


SIMD = _available()
