"""Runs advanced in lockstep, their RK4 in SIMD lanes (``core.lanes``).

:func:`advance_lanes` is :func:`~shipland.sim.kernel.loop.advance` for ``LANES`` runs at once:
each run's step up to its RK4 (``loop.before_step``: faults, the disturbance stage, the log,
the events) and after it (``loop.after_step``) is the one-run code, lane by lane; the RK4 of
the truth plant (``integrator.rk4_plant``, ``plant.plant_input``) is the same source compiled
for the lane types, one SIMD instruction for the ``LANES`` runs. Each run gives the bits it
gives alone, whatever lane it lands in; a run that ends is frozen (its lane computes on,
unread) while the others go on.

The runs in one set of lanes share their truth records' non-float fields (enumerations,
flags, the actuator limits: a study's constants; ``core.lanes.pack_lane`` checks) and each
brings its own float fields as a column of the lane table.
"""

from collections import namedtuple

import numba
import numpy as np

from shipland.core.jit import INLINE, KERNEL, LINKED, specialise
from shipland.core.lanes import LANES, lane_array, lane_params_for
from shipland.core.layout import EVENT_NONE, N_EXO, N_X
from shipland.sim.kernel.integrator import rk4_plant
from shipland.sim.kernel.loop import after_step, before_step, start_steps
from shipland.sim.kernel.plant import n_state, plant_input

#: the truth record's non-float fields that differ between runs: the sensor bias (read by the
#: measurement, one run at a time, never by the laned plant)
PER_RUN = ("bias",)
lane_params = lane_params_for(PER_RUN)

#: the lanes' scratch: stage times (1, LANES), states, applied inputs, exogenous inputs at the
#: three stage times, the RK4 result, stages and stage state ((rows, LANES) each); per lane the
#: run (a row of the caller's arrays), its first step and step count, whether it is live, what
#: ``advance`` returns (event, info, next step, time), and its one-run scratch (one row per
#: lane: the new state, applied inputs, relative state, true lumped disturbances)
LaneWork = namedtuple("LaneWork", "T X UA W0 WM W1 XN K1 K2 K3 K4 XS IDS K0 N LIVE EV INFO K TE RX RUA RREL RDT")


@numba.njit(**KERNEL)
def new_lane_work():
    """A zeroed :class:`LaneWork`."""
    z = np.zeros
    return LaneWork(
        z((1, LANES)),
        z((N_X, LANES)),
        z((7, LANES)),
        z((N_EXO, LANES)),
        z((N_EXO, LANES)),
        z((N_EXO, LANES)),
        z((N_X, LANES)),
        z((N_X, LANES)),
        z((N_X, LANES)),
        z((N_X, LANES)),
        z((N_X, LANES)),
        z((N_X, LANES)),
        z(LANES, dtype=np.int64),
        z(LANES, dtype=np.int64),
        z(LANES, dtype=np.int64),
        z(LANES, dtype=np.bool_),
        z(LANES, dtype=np.int64),
        z(LANES, dtype=np.int64),
        z(LANES, dtype=np.int64),
        z(LANES),
        z((LANES, N_X)),
        z((LANES, 7)),
        z((LANES, 12)),
        z((LANES, 6)),
    )


@numba.njit(**INLINE)
def _rows12(a):
    return a[0], a[1], a[2], a[3], a[4], a[5], a[6], a[7], a[8], a[9], a[10], a[11]


@numba.njit(**LINKED)
def rk4_lanes(lw, table, rec, h, ns):
    """One RK4 step of the truth plant for every lane of ``lw`` (:class:`LaneWork`) with the
    lanes' float fields ``table`` and the shared fields of ``rec``: lw.XN from lw.X."""
    p = lane_params(table, rec)
    x = lane_array(lw.X)
    rk4_plant(
        lane_array(lw.T)[0],
        x,
        plant_input(x, lane_array(lw.UA), p),
        _rows12(lane_array(lw.W0)),
        _rows12(lane_array(lw.WM)),
        _rows12(lane_array(lw.W1)),
        p,
        h,
        ns,
        lane_array(lw.XN),
        lane_array(lw.K1),
        lane_array(lw.K2),
        lane_array(lw.K3),
        lane_array(lw.K4),
        lane_array(lw.XS),
    )


def _advance_lanes(clk, src, lw, table):
    """:func:`~shipland.sim.kernel.loop.advance` of the runs in the lanes l with ``lw.LIVE[l]``:
    steps lw.K0[l] .. lw.K0[l]+lw.N[l]-1 of run l, whose bundles (inputs, run state, scratch)
    ``lane_bundles(src, lw, l)`` gives (bound by :func:`make_advance_lanes`), its RK4 in lane l
    of ``lw`` (:class:`LaneWork`) with its float fields in column l of ``table``. Writes what
    ``advance`` returns for run l into lw.EV[l], lw.INFO[l], lw.K[l], lw.TE[l]; lw.LIVE ends
    all False. The bundles are built again where they are used (a few words each): a tuple
    of bundles indexed by lane cost more than the laned RK4 saved."""
    h, t0 = clk.h, clk.t0
    k0, n, live, out_ev, out_info, out_k, out_t = lw.K0, lw.N, lw.LIVE, lw.EV, lw.INFO, lw.K, lw.TE
    ns, m, rec = N_X, 0, lane_bundles(src, lw, 0)[0].pt  # noqa: F821 (bound by make_advance_lanes)
    for l in range(LANES):
        if live[l]:
            inp, run, _ = lane_bundles(src, lw, l)  # noqa: F821
            start_steps(clk, k0[l], n[l], inp, run)
            ns, m, rec = n_state(inp.pt), max(m, n[l]), inp.pt
    T, X, UA, W0, WM, W1, XN = lw.T, lw.X, lw.UA, lw.W0, lw.WM, lw.W1, lw.XN
    for j in range(m):
        stepped = 0  # bit l: lane l takes this RK4 step
        for l in range(LANES):
            if not live[l] or j >= n[l]:
                continue
            inp, run, work = lane_bundles(src, lw, l)  # noqa: F821
            ev, info, k_ev, t, w, w_m, w_1 = before_step(clk, k0[l] + j, inp, run, work)
            if ev != EVENT_NONE:
                live[l] = False
                out_ev[l], out_info[l], out_k[l], out_t[l] = ev, info, k_ev, t
                continue
            stepped |= 1 << l
            T[0, l] = t
            for i in range(ns):
                X[i, l] = run.x[i]
            for i in range(7):
                UA[i, l] = work.ua[i]
            for i in range(N_EXO):
                W0[i, l] = w[i]
                WM[i, l] = w_m[i]
                W1[i, l] = w_1[i]
        if stepped == 0:
            break
        rk4_lanes(lw, table, rec, h, ns)
        for l in range(LANES):
            if stepped & (1 << l):
                inp, run, work = lane_bundles(src, lw, l)  # noqa: F821
                x_n = work.x_n  # a name: numba dropped the stores of work.x_n[i] = ... here
                for i in range(ns):
                    x_n[i] = XN[i, l]
                ev, info = after_step(run.x, x_n, inp.pt, ns)
                if ev != EVENT_NONE:
                    live[l] = False
                    out_ev[l], out_info[l], out_k[l], out_t[l] = ev, info, k0[l] + j + 1, T[0, l] + h
    for l in range(LANES):
        if live[l]:  # its n steps done
            live[l] = False
            out_ev[l], out_info[l], out_k[l], out_t[l] = EVENT_NONE, -1, k0[l] + n[l], t0 + (k0[l] + n[l]) * h


def make_advance_lanes(bundles):
    """:func:`_advance_lanes` compiled with ``lane_bundles`` = ``bundles`` (a compiled
    function (src, lw, l) -> (Inputs, Run, Work) of the run in lane l)."""
    return numba.njit(**LINKED)(specialise(_advance_lanes, lane_bundles=bundles))
