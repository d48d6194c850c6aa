"""The compiled step of the gymnasium environments (``shipland.envs``): N episodes of one
scenario, one env step each, in one call; sets of ``LANES`` consecutive environments
advance together, their RK4 in SIMD lanes (``sim.kernel.lanes``)."""

from collections import namedtuple

import numba
import numpy as np

from shipland.control.cascade import apply_limits
from shipland.core import layout as L
from shipland.core.jit import INLINE, KERNEL, STEP
from shipland.core.lanes import LANES
from shipland.models.helicopter import allocate
from shipland.models.relative import relative_state
from shipland.sim.kernel.lanes import make_advance_lanes
from shipland.sim.kernel.loop import Inputs, Run, Work, advance, record_touchdown
from shipland.sim.kernel.plant import sample, spot, touched_down

#: the state of N environments, one row each: truth records, turbulence, sea tables, noise,
#: plant states, held inputs, controller-output records (touchdown arming), summaries (the
#: touchdown record), measurements, delay buffers, integration steps done, env steps done; the
#: aero wind's samples (one row each), the airwake grid (one for all: one scenario), the sea
#: tables' coefficients and rows filled (the engine fills each table as its episode advances);
#: per set of LANES environments (i // LANES) the float fields of their truth records, one
#: column each (``core.lanes.pack_lane``)
Envs = namedtuple("Envs", "PT TURB SEA NOISE X U OUTS SUMM Y YBUF K J AIR WAKE SEA_COEF SEA_N LANE")
#: per-step results of N environments: relative state after the step (12), time, status,
#: info code of a crash, reward before the bonus/penalty, whether the inputs were clipped
Steps = namedtuple("Steps", "REL T STATUS INFO REWARD SAT")
MODE = {"wrench": 0, "normalized": 1, "rotor": 2}
#: fewest active environments of a set that step in lanes (fewer step one by one: the bits
#: are the same either way)
MIN_LANES = 2


@numba.njit(**KERNEL)
def _norm3(a, b, c):
    return np.sqrt(a * a + b * b + c * c)


@numba.njit(**INLINE)
def _act(i, pn, mode, A, lo, hi, e, out):
    """Environment i's action A[i] (4) as its held rotor inputs e.U[i] (``mode``: 0 wrench
    through the nominal allocation and limits, 1 the same normalised to [-1, 1] between
    ``lo`` and ``hi``, 2 rotor inputs as given); out.SAT[i]: whether they were clipped."""
    u = e.U[i]
    if mode == 2:
        for j in range(4):
            u[j] = A[i, j]
        out.SAT[i] = False
        return
    a = (A[i, 0], A[i, 1], A[i, 2], A[i, 3])
    if mode == 1:
        a = (
            lo[0] + (min(max(a[0], -1.0), 1.0) + 1.0) * 0.5 * (hi[0] - lo[0]),
            lo[1] + (min(max(a[1], -1.0), 1.0) + 1.0) * 0.5 * (hi[1] - lo[1]),
            lo[2] + (min(max(a[2], -1.0), 1.0) + 1.0) * 0.5 * (hi[2] - lo[2]),
            lo[3] + (min(max(a[3], -1.0), 1.0) + 1.0) * 0.5 * (hi[3] - lo[3]),
        )
    allocate(a[0], (a[1], a[2], a[3]), pn, u)
    out.SAT[i] = apply_limits(u, pn)


@numba.njit(**INLINE)
def _inputs_run(i, e, no_log, n_log):
    """Environment i's inputs and run state (engine bundles; no log)."""
    inp = Inputs(e.PT[i], e.TURB[i], e.SEA[i], e.NOISE[i], e.AIR[i], e.WAKE, e.SEA_COEF[i], e.SEA_N[i : i + 1])
    return inp, Run(e.X[i], e.U[i], e.OUTS[i], e.SUMM[i], no_log, n_log)


@numba.njit(**INLINE)
def _bundles(i, e, work, no_log, n_log):
    """Environment i's engine bundles: inputs, run state and scratch (``work`` with its
    measurement and delay buffer)."""
    inp, run = _inputs_run(i, e, no_log, n_log)
    w = Work(work.x_n, work.k1, work.k2, work.k3, work.k4, work.xs, work.ua, work.rel, work.dtrue, e.Y[i], e.YBUF[i])
    return inp, run, w


@numba.njit(**INLINE)
def _finish(i, clk, e, out, k0, ev, info, k, t_ev, w, inp, target, weights):
    """Environment i after ``advance`` from step k0 returned (ev, info, k, t_ev): the event as a
    status (touchdown recorded in e.SUMM[i]), the shaped reward of the elapsed time on the
    true relative state, then the next observation (``sample``: noise, delay) into e.Y[i]."""
    h = clk.h
    pt, x, summ, rel = e.PT[i], e.X[i], e.SUMM[i], out.REL[i]
    e.K[i] = k
    e.J[i] += 1
    status = L.STATUS_RUNNING
    if ev == L.EVENT_TOUCHDOWN:
        status = L.STATUS_TOUCHDOWN
    elif ev == L.EVENT_DIVERGED:
        status = L.STATUS_DIVERGED
    elif ev == L.EVENT_LEFT_ENVELOPE:
        status = L.STATUS_LEFT_ENVELOPE
    t = k * h if status == L.STATUS_RUNNING else t_ev
    if status == L.STATUS_RUNNING and touched_down(x, pt, rel):  # the engine's next check
        status = L.STATUS_TOUCHDOWN
        record_touchdown(summ, t, x, rel, e.OUTS[i].phase)
    elif status != L.STATUS_TOUCHDOWN:
        relative_state(x, rel, 0, spot(pt))  # rel of the current state
    else:
        for j in range(12):
            rel[j] = w.rel[j]
        record_touchdown(summ, t, x, rel, e.OUTS[i].phase)
    out.REWARD[i] = -(
        (t - k0 * h)
        * (
            weights[0] * _norm3(rel[0] - target[0], rel[1] - target[1], rel[2] - target[2])
            + weights[1] * _norm3(rel[3], rel[4], rel[5])
            + weights[2] * _norm3(rel[6], rel[7], rel[8])
        )
    )
    out.T[i] = t
    out.STATUS[i] = status
    out.INFO[i] = info
    sample(t, x, pt, inp, e.J[i], e.YBUF[i], e.Y[i])


@numba.njit(**INLINE)
def _lane_bundles(src, lw, l):
    """The bundles of the environment in lane l (row lw.IDS[l] of ``src`` = (Envs, log, rows
    logged)), with the lane's one-run scratch (its RK4 stages are the lanes')."""
    e, no_log, n_log = src
    r = lw.IDS[l]
    inp, run = _inputs_run(r, e, no_log, n_log)
    x_n = lw.RX[l]
    w = Work(x_n, x_n, x_n, x_n, x_n, x_n, lw.RUA[l], lw.RREL[l], lw.RDT[l], e.Y[r], e.YBUF[r])
    return inp, run, w


advance_env_lanes = make_advance_lanes(_lane_bundles)


@numba.njit(**STEP)
def env_steps(clk, pn, mode, A, lo, hi, e, active, target, weights, work, lw, out, no_log, n_log, i0, i1):
    """One env step of every active environment i in [i0, i1) (``active[i]``), in one compiled
    call: the action (:func:`_act`), held for ``clk.ctrl_every`` integration steps
    (``advance``), then the status, reward and next observation (:func:`_finish`; results in
    ``out``, :class:`Steps`). A set of ``LANES`` environments (i // LANES) with at least
    ``MIN_LANES`` of them active advances in lanes (``sim.kernel.lanes``, scratch ``lw``);
    the others one by one (scratch ``work``). Environments share nothing but read-only
    inputs, so blocks of them step in parallel, each with its own scratch."""
    s0 = i0
    while s0 < i1:
        base = s0 - s0 % LANES
        s1 = min(base + LANES, i1)
        fill, count = -1, 0
        for i in range(s0, s1):
            if active[i]:
                fill = i if fill < 0 else fill
                count += 1
        if 0 < count < MIN_LANES:
            for i in range(s0, s1):
                if active[i]:
                    _act(i, pn, mode, A, lo, hi, e, out)
                    inp, run, w = _bundles(i, e, work, no_log, n_log)
                    k0 = e.K[i]
                    ev, info, k, t_ev = advance(clk, k0, min(clk.ctrl_every, clk.n_steps + 1 - k0), inp, run, w)
                    _finish(i, clk, e, out, k0, ev, info, k, t_ev, w, inp, target, weights)
        elif count >= MIN_LANES:
            for l in range(LANES):
                i = base + l
                lw.LIVE[l] = s0 <= i < s1 and active[i]
                lw.IDS[l] = i if lw.LIVE[l] else fill  # a lane not live repeats another's bundles
                if lw.LIVE[l]:
                    _act(i, pn, mode, A, lo, hi, e, out)
                    lw.K0[l] = e.K[i]
                    lw.N[l] = min(clk.ctrl_every, clk.n_steps + 1 - e.K[i])
            src = (e, no_log, n_log)
            advance_env_lanes(clk, src, lw, e.LANE[base // LANES])
            for l in range(LANES):
                i = base + l
                if s0 <= i < s1 and active[i]:
                    inp, _, w = _lane_bundles(src, lw, l)
                    _finish(i, clk, e, out, lw.K0[l], lw.EV[l], lw.INFO[l], lw.K[l], lw.TE[l], w, inp, target, weights)
        s0 = s1
