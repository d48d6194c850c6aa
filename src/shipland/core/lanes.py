"""Runs batched across SIMD lanes: one quantity of ``LANES`` runs in one AVX2 register.

The plant's equations are written once, over scalars (``x[3] - w[0]``, ``p.m``,
``sin3(a, b, c)``). Compiled for the lane types of this module, the same source advances
``LANES`` runs at once, each arithmetic operation and each libmvec call one 4-wide
instruction across the runs (instead of 3-wide across one run's channels):

* ``Lane`` (a float64 in each lane; LLVM ``<4 x double>``): ``+ - * /``, unary ``-``,
  ``abs``, ``np.sqrt`` (exact: the same bits as the scalar operation, lane by lane), the
  ``core.vmath`` functions (one libmvec call per argument), and a float or integer operand
  taken into every lane. Comparisons give a ``LaneMask``; a branch on one takes the
  all-lanes outcome (``bool``: every lane true), so only values that agree across the lanes
  (the scenario's constants) may steer a laned computation.
* ``LaneArray`` (:func:`lane_array` of a C-contiguous ``(n, LANES)`` float64 array):
  ``a[i]`` loads row i as a ``Lane``, ``a[i] = v`` stores it; the state and the RK4 stages.
* ``LaneParams`` (:func:`lane_params_for` of a ``(n_floats, LANES)`` table and one record):
  ``p.m`` is the ``Lane`` of the float field ``m`` (row :func:`float_fields` ``.index("m")``
  of the table, one run per column); a non-float field (an enumeration, a flag, a
  sub-array) is the record's own, which the lanes must share (:func:`pack_lane` checks),
  unless it is declared ``varying``: then reading it in laned code does not compile.

libmvec computes each lane by itself, so a run gives the bits it gives alone, whatever lane
it lands in (tests/numerics/test_lanes.py).
"""

import operator

import llvmlite.ir as ir
import numpy as np
from numba import types
from numba.core import cgutils, config
from numba.core.typeconv import Conversion
from numba.core.typing.templates import AttributeTemplate
from numba.extending import (
    infer_getattr,
    intrinsic,
    lower_cast,
    lower_getattr_generic,
    models,
    overload,
    register_model,
)

LANES = 4  #: runs per register: AVX2, 4 float64 (libmvec's ``_ZGVdN4v_*``)
_VEC = ir.VectorType(ir.DoubleType(), LANES)
_I64 = ir.IntType(64)


class LaneType(types.Type):
    """A float64 in each of ``LANES`` lanes."""

    def __init__(self):
        super().__init__(name="Lane")

    def unify(self, typingctx, other):
        if isinstance(other, (types.Float, types.Integer, LaneType)):
            return self
        return None

    def can_convert_from(self, typingctx, other):
        if isinstance(other, (types.Float, types.Integer)):
            return Conversion.safe
        return None


class LaneMaskType(types.Type):
    """A comparison's outcome in each lane (4 bits)."""

    def __init__(self):
        super().__init__(name="LaneMask")


class LaneArrayType(types.Type):
    """Rows of ``LANES`` float64 (a pointer to a C-contiguous (n, LANES) array)."""

    def __init__(self):
        super().__init__(name="LaneArray")


class LaneParamsType(types.Type):
    """A record's float fields per lane (a table) and its other fields shared, but for those
    in ``varying`` (they differ between the lanes: no laned code may read them)."""

    def __init__(self, record, varying):
        self.record, self.varying = record, tuple(varying)
        self.floats = tuple(n for n, t in record.members if t == types.float64)
        super().__init__(name=f"LaneParams({record}, {self.varying})")


Lane, LaneMask, LaneArray = LaneType(), LaneMaskType(), LaneArrayType()


@register_model(LaneType)
class _LaneModel(models.PrimitiveModel):
    def __init__(self, dmm, fe_type):
        super().__init__(dmm, fe_type, _VEC)


@register_model(LaneMaskType)
class _MaskModel(models.PrimitiveModel):
    def __init__(self, dmm, fe_type):
        super().__init__(dmm, fe_type, ir.IntType(8))


@register_model(LaneArrayType)
class _ArrayModel(models.StructModel):
    def __init__(self, dmm, fe_type):
        super().__init__(dmm, fe_type, [("data", types.CPointer(types.float64)), ("rows", types.intp)])


@register_model(LaneParamsType)
class _ParamsModel(models.StructModel):
    def __init__(self, dmm, fe_type):
        super().__init__(dmm, fe_type, [("table", types.CPointer(types.float64)), ("rec", fe_type.record)])


def _splat(builder, v):
    out = ir.Constant(_VEC, ir.Undefined)
    for i in range(LANES):
        out = builder.insert_element(out, v, ir.Constant(ir.IntType(32), i))
    return out


def _vec(context, builder, ty, v):
    """The value v of type ty as a <LANES x double>."""
    if isinstance(ty, LaneType):
        return v
    return _splat(builder, context.cast(builder, v, ty, types.float64))


@lower_cast(types.Float, Lane)
@lower_cast(types.Integer, Lane)
def _cast(context, builder, fromty, toty, val):
    return _vec(context, builder, fromty, val)


def _is_value(t):
    """A Lane, or a number taken into every lane."""
    return isinstance(t, (LaneType, types.Float, types.Integer))


def _is_lane(*tys):
    return any(isinstance(t, LaneType) for t in tys) and all(_is_value(t) for t in tys)


def _binary(name, emit, result=Lane):
    """An intrinsic (a, b) -> ``result`` of two Lanes (a number taken into every lane):
    ``emit(builder, va, vb)`` on their vectors."""

    @intrinsic
    def op(typingctx, a, b):
        if not _is_lane(a, b):
            return None

        def codegen(context, builder, sig, args):
            va, vb = (_vec(context, builder, t, v) for t, v in zip(sig.args, args))
            return emit(builder, va, vb)

        return result(a, b), codegen

    op.__name__ = name
    return op


def _compare(name, code):
    """A comparison, lane by lane: a LaneMask (bit l: lane l holds)."""

    def emit(b, x, y):
        return b.zext(b.bitcast(b.fcmp_ordered(code, x, y), ir.IntType(LANES)), ir.IntType(8))

    return _binary(name, emit, LaneMask)


def _select(name, code):
    """Python's max (code ">") or min ("<") of two values, lane by lane: the second where it
    compares so against the first, else the first (numba's scalar rule, NaN included)."""
    return _binary(name, lambda b, x, y: b.select(b.fcmp_ordered(code, y, x), y, x))


_ARITH = {
    operator.add: _binary("lane_add", lambda b, x, y: b.fadd(x, y)),
    operator.sub: _binary("lane_sub", lambda b, x, y: b.fsub(x, y)),
    operator.mul: _binary("lane_mul", lambda b, x, y: b.fmul(x, y)),
    operator.truediv: _binary("lane_div", lambda b, x, y: b.fdiv(x, y)),
}
_INPLACE = {operator.iadd: operator.add, operator.isub: operator.sub, operator.imul: operator.mul}
_INPLACE[operator.itruediv] = operator.truediv
_CMP = {
    operator.lt: _compare("lane_lt", "<"),
    operator.le: _compare("lane_le", "<="),
    operator.gt: _compare("lane_gt", ">"),
    operator.ge: _compare("lane_ge", ">="),
    operator.eq: _compare("lane_eq", "=="),
}


def _register(opr, impl):
    @overload(opr)
    def _ov(a, b):
        if _is_lane(a, b):
            return lambda a, b: impl(a, b)
        return None


for _op, _impl in list(_ARITH.items()) + list(_CMP.items()):
    _register(_op, _impl)
for _op, _base in _INPLACE.items():
    _register(_op, _ARITH[_base])


def _unary(name, emit):
    @intrinsic
    def op(typingctx, a):
        if not isinstance(a, LaneType):
            return None

        def codegen(context, builder, sig, args):
            return emit(builder, args[0])

        return Lane(a), codegen

    op.__name__ = name
    return op


def _intrinsic_call(llvm_name):
    def emit(builder, v):
        fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(_VEC, [_VEC]), llvm_name)
        return builder.call(fn, [v])

    return emit


_neg = _unary("lane_neg", lambda b, v: b.fneg(v))
_abs = _unary("lane_abs", _intrinsic_call("llvm.fabs.v4f64"))
_sqrt = _unary("lane_sqrt", _intrinsic_call("llvm.sqrt.v4f64"))

for _op, _impl in ((operator.neg, _neg), (abs, _abs), (np.sqrt, _sqrt)):

    def _reg(opr=_op, impl=_impl):
        @overload(opr)
        def _ov(a):
            if isinstance(a, LaneType):
                return lambda a: impl(a)
            return None

    _reg()


for _op, _impl in ((max, _select("lane_max", ">")), (min, _select("lane_min", "<"))):
    _register(_op, _impl)


@intrinsic
def _all(typingctx, m):
    if not isinstance(m, LaneMaskType):
        return None

    def codegen(context, builder, sig, args):
        return builder.icmp_unsigned("==", args[0], ir.Constant(ir.IntType(8), (1 << LANES) - 1))

    return types.boolean(m), codegen


@overload(bool)
def _bool(m):
    if isinstance(m, LaneMaskType):
        return lambda m: _all(m)
    return None


def lane_function(symbol, vector):
    """An intrinsic Lane -> Lane: ``symbol`` of every lane, one call of the libmvec function
    (``vector``: ``_ZGVdN4v_sin``, ...) or one call of the C library's scalar function per
    lane."""

    @intrinsic
    def call(typingctx, a):
        if not _is_value(a):
            return None

        def codegen(context, builder, sig, args):
            v = _vec(context, builder, sig.args[0], args[0])
            if vector:
                fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(_VEC, [_VEC]), symbol)
                fn.attributes.add("nounwind")
                fn.attributes.add("readnone")  # pure: an unused result costs nothing
                return builder.call(fn, [v])
            dty = ir.DoubleType()
            fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(dty, [dty]), symbol)
            out = ir.Constant(_VEC, ir.Undefined)
            for i in range(LANES):
                lane = ir.Constant(ir.IntType(32), i)
                out = builder.insert_element(out, builder.call(fn, [builder.extract_element(v, lane)]), lane)
            return out

        return Lane(a), codegen

    return call


def _check(context, builder, bad, message):
    """Raise IndexError where ``bad`` (an i1) holds: only with ``NUMBA_BOUNDSCHECK=1``, as
    numba checks its own arrays."""
    if config.BOUNDSCHECK:
        with cgutils.if_unlikely(builder, bad):
            context.call_conv.return_user_exc(builder, IndexError, (message,))


@intrinsic
def lane_array(typingctx, a):
    """The rows of a C-contiguous (n, LANES) float64 array as a ``LaneArray``."""
    if not (isinstance(a, types.Array) and a.ndim == 2 and a.dtype == types.float64 and a.layout == "C"):
        return None

    def codegen(context, builder, sig, args):
        arr = context.make_array(sig.args[0])(context, builder, value=args[0])
        rows, cols = cgutils.unpack_tuple(builder, arr.shape, 2)
        _check(context, builder, builder.icmp_signed("!=", cols, ir.Constant(cols.type, LANES)), "not LANES columns")
        s = cgutils.create_struct_proxy(LaneArray)(context, builder)
        s.data, s.rows = arr.data, rows
        return s._getvalue()

    return LaneArray(a), codegen


def _row(context, builder, a, i):
    """Pointer to row i of the LaneArray value a (bounds-checked with NUMBA_BOUNDSCHECK=1)."""
    s = cgutils.create_struct_proxy(LaneArray)(context, builder, value=a)
    i = builder.sext(i, _I64) if i.type.width < 64 else i
    _check(context, builder, builder.icmp_unsigned(">=", i, s.rows), "lane row out of range")
    return builder.bitcast(builder.gep(s.data, [builder.mul(i, ir.Constant(_I64, LANES))]), _VEC.as_pointer())


@intrinsic
def _load(typingctx, a, i):
    if not (isinstance(a, LaneArrayType) and isinstance(i, types.Integer)):
        return None

    def codegen(context, builder, sig, args):
        return builder.load(_row(context, builder, args[0], args[1]), align=8)

    return Lane(a, i), codegen


@intrinsic
def _store(typingctx, a, i, v):
    if not (isinstance(a, LaneArrayType) and isinstance(i, types.Integer) and _is_value(v)):
        return None

    def codegen(context, builder, sig, args):
        builder.store(_vec(context, builder, sig.args[2], args[2]), _row(context, builder, args[0], args[1]), align=8)
        return context.get_dummy_value()

    return types.none(a, i, v), codegen


@overload(operator.getitem)
def _getitem(a, i):
    if isinstance(a, LaneArrayType) and isinstance(i, types.Integer):
        return lambda a, i: _load(a, i)
    return None


@overload(operator.setitem)
def _setitem(a, i, v):
    if isinstance(a, LaneArrayType) and isinstance(i, types.Integer) and _is_value(v):
        return lambda a, i, v: _store(a, i, v)
    return None


def lane_params_for(varying=()):
    """The intrinsic ``lane_params(table, rec)``: ``LaneParams`` of a (len(float_fields),
    LANES) float64 table and a record whose non-float fields ``varying`` differ between the
    lanes (reading one is a typing error)."""

    @intrinsic
    def lane_params(typingctx, table, rec):
        if not (isinstance(table, types.Array) and table.ndim == 2 and table.layout == "C"):
            return None
        if not isinstance(rec, types.Record):
            return None
        ty = LaneParamsType(rec, varying)

        def codegen(context, builder, sig, args):
            s = cgutils.create_struct_proxy(ty)(context, builder)
            arr = context.make_array(sig.args[0])(context, builder, value=args[0])
            rows, cols = cgutils.unpack_tuple(builder, arr.shape, 2)
            bad = builder.or_(
                builder.icmp_signed("!=", rows, ir.Constant(rows.type, len(ty.floats))),
                builder.icmp_signed("!=", cols, ir.Constant(cols.type, LANES)),
            )
            _check(context, builder, bad, "a lane table is (float fields, LANES)")
            s.table = arr.data
            s.rec = args[1]
            return s._getvalue()

        return ty(table, rec), codegen

    return lane_params


@infer_getattr
class _ParamsAttributes(AttributeTemplate):
    key = LaneParamsType

    def generic_resolve(self, typ, attr):
        if attr in typ.varying:
            return None
        return Lane if attr in typ.floats else typ.record.typeof(attr)


@lower_getattr_generic(LaneParamsType)
def _params_getattr(context, builder, typ, val, attr):
    s = cgutils.create_struct_proxy(typ)(context, builder, value=val)
    if attr in typ.floats:
        p = builder.gep(s.table, [ir.Constant(_I64, LANES * typ.floats.index(attr))])
        return builder.load(builder.bitcast(p, _VEC.as_pointer()), align=8)
    impl = context.get_getattr(typ.record, attr)
    return impl(context, builder, typ.record, s.rec, attr)


def float_fields(dtype):
    """The float64 fields of a record dtype, in order: the rows of a ``LaneParams`` table."""
    return tuple(n for n in dtype.names if dtype.fields[n][0] == np.float64)


_BYTES = {}  # (id of a record dtype, varying): the dtype, the byte indices of its float fields
# (in order) and of its other fields but ``varying`` (by id: comparing structured dtypes is slow)


def _field_bytes(dtype, names):
    return np.concatenate([dtype.fields[n][1] + np.arange(dtype.fields[n][0].itemsize) for n in names] or [[]])


def _bytes(dtype, varying):
    hit = _BYTES.get((id(dtype), varying))
    if hit is None or hit[0] is not dtype:
        floats = _field_bytes(dtype, float_fields(dtype)).astype(np.int64)
        skip = np.concatenate([floats, _field_bytes(dtype, varying)])
        hit = _BYTES[id(dtype), varying] = dtype, floats, np.setdiff1d(np.arange(dtype.itemsize), skip)
    return hit[1:]


def pack_lane(table, lane, record, shared, varying=()):
    """Put the float fields of ``record`` (a structured array of one element: a plain
    ndarray is ~20x faster than a recarray here) into column ``lane`` of ``table``; its other
    fields but those in ``varying`` must be those of ``shared`` (the record the lanes share
    them from, likewise), else ValueError."""
    floats, other = _bytes(record.dtype, tuple(varying))
    b = np.asarray(record).view(np.uint8)
    if b[other].tobytes() != np.asarray(shared).view(np.uint8)[other].tobytes():
        raise ValueError("runs in one set of lanes must share every non-float field of their records")
    table[:, lane] = b[floats].view(np.float64)
