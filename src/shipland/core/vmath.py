"""Elementary functions of three arguments in one SIMD call (glibc's libmvec), for the kernels.

``sin3(a, b, c)`` returns ``(sin a, sin b, sin c)``; likewise ``cos3``, ``exp3`` and
``log3``. Compiled, each is one call of libmvec's 4-wide AVX2 function (``_ZGVdN4v_sin``,
...; the fourth lane is unused) where ``shipland.core.simd.SIMD`` says the machine allows it,
else three scalar C-library calls. A special argument (log of 0, a NaN) sends its lane to
glibc's scalar function inside the call, so callers keep zeros away from ``log3``. In
Python (``backend="python"``) they are numpy's functions (NaN, not an exception, for
sin(inf), as the compiled kernels give).

Why: a simulated step needs ~120 elementary-function values, and as scalar C-library
calls they were half the step time. One 4-wide call costs little more than one scalar
call (docs/performance.md), and the values come in threes: the Euler angles of each
rotation, the three wave components, the three channels of a control loop.

libmvec's results are within 4 ulp of the correctly rounded value (glibc's scalar ones
within 1 ulp), so the compiled and the Python kernels agree to rounding, not bit for bit.
Every run on a machine takes the same path, so results do not depend on batch size,
threads or chunking. ``SHIPLAND_SIMD=0`` in the environment selects the scalar path; the
numba cache is kept apart per choice (``shipland._configure_numba_cache``).
"""

import math

import numpy as np
from numba import types
from numba.extending import intrinsic, overload

from shipland.core.lanes import LaneType, lane_function
from shipland.core.simd import SIMD

__all__ = ["SIMD", "cos3", "exp3", "log3", "sin3"]


def _vector_intrinsic(symbol):
    """Intrinsic (a, b, c) -> 3-tuple: one call of the 4-wide libmvec function ``symbol``."""
    import llvmlite.ir as ir
    from numba.core import cgutils

    @intrinsic
    def call(typingctx, a, b, c):
        sig = types.UniTuple(types.float64, 3)(types.float64, types.float64, types.float64)

        def codegen(context, builder, signature, args):
            vty = ir.VectorType(ir.DoubleType(), 4)
            lane = [ir.Constant(ir.IntType(32), i) for i in range(4)]
            v = ir.Constant(vty, [1.0] * 4)  # lane 3 unused: 1.0 is no special case (log 0 is)
            for i, x in enumerate(args):
                v = builder.insert_element(v, x, lane[i])
            fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(vty, [vty]), symbol)
            fn.attributes.add("nounwind")
            fn.attributes.add("readnone")  # pure: LLVM may share repeated calls
            r = builder.call(fn, [v])
            return context.make_tuple(
                builder, signature.return_type, [builder.extract_element(r, lane[i]) for i in range(3)]
            )

        return sig, codegen

    return call


def _define(name, scalar, python):
    """The Python function ``name`` (numpy's ``python``) and its compiled overload (SIMD or
    the C library's ``scalar``)."""

    def f(a, b, c):
        return python(a), python(b), python(c)

    f.__name__ = f.__qualname__ = name
    f.__doc__ = f"({scalar.__name__}(a), {scalar.__name__}(b), {scalar.__name__}(c)); one SIMD call when compiled."
    vec = _vector_intrinsic(f"_ZGVdN4v_{scalar.__name__}") if SIMD else None
    lanes = lane_function(f"_ZGVdN4v_{scalar.__name__}" if SIMD else scalar.__name__, SIMD)

    @overload(f, inline="always")
    def _compiled(a, b, c):
        if any(isinstance(t, LaneType) for t in (a, b, c)):  # runs across lanes: a call per argument
            return lambda a, b, c: (lanes(a), lanes(b), lanes(c))
        if vec is not None:
            return lambda a, b, c: vec(float(a), float(b), float(c))
        return lambda a, b, c: (scalar(a), scalar(b), scalar(c))

    return f


sin3 = _define("sin3", math.sin, np.sin)
cos3 = _define("cos3", math.cos, np.cos)
exp3 = _define("exp3", math.exp, np.exp)
log3 = _define("log3", math.log, np.log)
