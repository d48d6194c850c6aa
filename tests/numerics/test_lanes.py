"""Runs across SIMD lanes (core.lanes, sim.kernel.lanes): each operation, each elementary
function and the truth plant's RK4 give every lane the bits its run gives alone."""

import numba
import numpy as np
import pytest

from shipland.config.scenario import load_scenario
from shipland.core.jit import INLINE, STEP
from shipland.core.lanes import LANES, float_fields, lane_array, pack_lane
from shipland.core.layout import N_BODY, N_X
from shipland.core.vmath import cos3, exp3, log3, sin3
from shipland.sim.kernel.integrator import rk4_plant
from shipland.sim.kernel.lanes import PER_RUN, lane_params, new_lane_work, rk4_lanes
from shipland.sim.kernel.plant import plant_input
from shipland.sim.realize import realize_run
from shipland.sim.records import TRUTH_DTYPE

# two rows of operands a, b, one column per lane (negative, zero, tiny, huge, NaN, inf)
A = np.array([[1.5, -0.0, 3e5, np.nan], [-2.25, 7.0, 1e-300, -np.inf]])
B = np.array([[0.1, 2.0, -3e5, 1.0], [0.0, -7.0, 1e300, np.inf]])


@numba.njit(**INLINE)
def _ops(a, b):
    """Every operation the plant uses, on scalars or on lanes alike (one source)."""
    return (
        a + b,
        a - b,
        a * b,
        a / b,
        -a,
        abs(a),
        np.sqrt(abs(a)),
        max(a, b),
        min(a, b),
        2.0 * a - 1,
        1.0 / (b + 0.5),
    )


@numba.njit(**STEP)
def _lanes_ops(A, B, out):
    a, b, o = lane_array(A), lane_array(B), lane_array(out)
    for j in range(2):
        r = _ops(a[j], b[j])
        for k in range(11):
            o[11 * j + k] = r[k]


@numba.njit(**STEP)
def _scalar_ops(A, B, out):
    for j in range(2):
        for lane in range(4):
            r = _ops(A[j, lane], B[j, lane])
            for k in range(11):
                out[11 * j + k, lane] = r[k]


def bits(a):
    return np.ascontiguousarray(a).view(np.uint64)


def test_every_operation_is_the_scalar_operation_lane_by_lane():
    lanes, scalar = np.zeros((22, LANES)), np.zeros((22, LANES))
    _lanes_ops(A, B, lanes)
    _scalar_ops(A, B, scalar)
    np.testing.assert_array_equal(bits(lanes), bits(scalar))  # NaN, signed zeros and max/min of NaN included


@numba.njit(**STEP)
def _lanes_funcs(X, out):
    x, o = lane_array(X), lane_array(out)
    s, c, e, lg = sin3(x[0], x[1], 0.5), cos3(x[0], x[1], 0.5), exp3(x[0], x[1], 0.5), log3(x[2], x[3], 0.5)
    for k in range(3):
        o[k], o[3 + k], o[6 + k], o[9 + k] = s[k], c[k], e[k], lg[k]


@numba.njit(**STEP)
def _scalar_funcs(X, out):
    for lane in range(4):
        x = X[:, lane]
        s, c, e, lg = sin3(x[0], x[1], 0.5), cos3(x[0], x[1], 0.5), exp3(x[0], x[1], 0.5), log3(x[2], x[3], 0.5)
        for k in range(3):
            out[k, lane], out[3 + k, lane], out[6 + k, lane], out[9 + k, lane] = s[k], c[k], e[k], lg[k]


def test_elementary_functions_give_each_lane_its_scalar_bits():
    rng = np.random.default_rng(3)
    X = np.vstack([rng.normal(0, 3, (2, LANES)), rng.uniform(0.01, 50, (2, LANES))])
    X[0, 3] = 1e6  # a large argument: libmvec's scalar fallback in one lane
    lanes, scalar = np.zeros((12, LANES)), np.zeros((12, LANES))
    _lanes_funcs(X, lanes)
    _scalar_funcs(X, scalar)
    np.testing.assert_array_equal(bits(lanes), bits(scalar))


@numba.njit(**STEP)
def _branch(A, B):
    a, b = lane_array(A), lane_array(B)
    return 1 if a[0] < b[0] else 0


def test_a_branch_on_lanes_takes_the_all_lanes_outcome():
    a = np.zeros((1, LANES))
    b = np.ones((1, LANES))
    assert _branch(a, b) == 1
    b[0, 2] = -1.0  # one lane disagrees
    assert _branch(a, b) == 0


def _records(n, seed=7):
    sc = load_scenario("mc-landing-d2")  # uncertainty draws: the float fields differ per run
    runs = [realize_run(sc, i, seed) for i in range(n)]
    return sc, runs


def test_pack_lane_takes_the_floats_and_refuses_other_shared_fields():
    _, runs = _records(2)
    recs = [np.frombuffer(bytearray(r.pt.tobytes()), dtype=r.pt.dtype) for r in runs]
    table = np.zeros((len(float_fields(TRUTH_DTYPE)), LANES))
    pack_lane(table, 2, recs[1], recs[0], PER_RUN)
    np.testing.assert_array_equal(table[:, 2], [recs[1][n][0] for n in float_fields(TRUTH_DTYPE)])
    assert not np.array_equal(table[:, 2], [recs[0][n][0] for n in float_fields(TRUTH_DTYPE)])
    other = recs[1].copy()
    other["ship_model"] += 1
    with pytest.raises(ValueError, match="non-float field"):
        pack_lane(table, 0, other, recs[0], PER_RUN)


@numba.njit(**STEP)
def _reads_bias(table, rec):
    return lane_params(table, rec).bias[0]


def test_laned_code_cannot_read_a_field_that_differs_between_lanes():
    _, runs = _records(1)
    with pytest.raises(numba.core.errors.TypingError, match="bias"):
        _reads_bias(np.zeros((len(float_fields(TRUTH_DTYPE)), LANES)), runs[0].pt)


@numba.njit(**STEP)
def _rk4_lanes_steps(lw, table, rec, h, ns, n):
    for _ in range(n):
        rk4_lanes(lw, table, rec, h, ns)
        for i in range(ns):
            for lane in range(4):
                lw.X[i, lane] = lw.XN[i, lane]


@numba.njit(**STEP)
def _rk4_steps(t, x, ua, w, pt, h, ns, n, x_n, k1, k2, k3, k4, xs):
    for _ in range(n):
        rk4_plant(t, x, plant_input(x, ua, pt), w, w, w, pt, h, ns, x_n, k1, k2, k3, k4, xs)
        for i in range(ns):
            x[i] = x_n[i]


def test_the_laned_rk4_is_each_run_s_rk4_bit_for_bit():
    """Four runs with their own truth records (mc-landing-d2's uncertainty draws), states,
    inputs, disturbances and stage times, 300 RK4 steps: each lane equals its run alone."""
    sc, runs = _records(LANES)
    rng = np.random.default_rng(11)
    lw = new_lane_work()
    shared = np.frombuffer(bytearray(runs[0].pt.tobytes()), dtype=TRUTH_DTYPE)
    table = np.zeros((len(float_fields(TRUTH_DTYPE)), LANES))
    w = rng.normal(0.0, 2.0, (12, LANES))
    for lane, r in enumerate(runs):
        pack_lane(table, lane, np.frombuffer(bytearray(r.pt.tobytes()), dtype=TRUTH_DTYPE), shared, PER_RUN)
        lw.X[:, lane] = r.x0
        lw.UA[:, lane] = [r.pt.m * 9.81 * (1 + 0.01 * lane), 0.4, 0.01 * lane, -0.02, 0.0, 0.0, 0.0]
        lw.W0[:, lane] = lw.WM[:, lane] = lw.W1[:, lane] = w[:, lane]
        lw.T[0, lane] = 0.37 * lane
    x0 = lw.X.copy()
    h, n = sc.sim.dt, 300
    _rk4_lanes_steps(lw, table, runs[0].pt, h, N_BODY, n)
    assert np.all(np.isfinite(lw.X)) and not np.array_equal(lw.X, x0)
    for lane, r in enumerate(runs):
        x = x0[:, lane].copy()
        z = [np.zeros(N_X) for _ in range(6)]
        w_l = tuple(w[:, lane])
        _rk4_steps(lw.T[0, lane], x, lw.UA[:, lane].copy(), w_l, r.pt, h, N_BODY, n, *z)
        np.testing.assert_array_equal(bits(lw.X[:N_BODY, lane]), bits(x[:N_BODY]))


@numba.njit(**STEP)
def _row(a, i):
    lane_array(a)[i] = 1.0


@pytest.mark.skipif(not numba.config.BOUNDSCHECK, reason="lane rows are checked with NUMBA_BOUNDSCHECK=1 (.ci/run)")
def test_a_lane_row_out_of_range_raises_under_boundscheck():
    a = np.zeros((3, LANES))
    _row(a, 2)
    with pytest.raises(IndexError, match="lane row"):
        _row(a, 3)
    with pytest.raises(IndexError, match="LANES columns"):
        _row(np.zeros((3, LANES + 1)), 0)
