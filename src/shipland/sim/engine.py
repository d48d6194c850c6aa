"""The compiled simulation engine: fixed-step RK4 plant, sampled (ZOH) digital controller.

One loop serves a single run and a batch: ``run_batch`` integrates runs one after
another in the calling thread (numba, no GIL); ``shipland.sim.simulate`` splits a
batch over threads. A single run is a batch of one.

Per step k (t = k h):
1. every ``ctrl_every`` steps the controller samples y = [x, ship accelerations]
   (optionally delayed and noisy) and updates u; u is held until the next sample (ZOH);
2. the disturbance w (steady wind, gust, turbulence sample) is evaluated at t and
   held over the step;
3. RK4 advances helicopter and ship together;
4. the run ends with a status on touchdown, non-finite state, leaving the
   envelope, or at the end of the duration.
"""

import types

import numba
import numpy as np
from numba.core.registry import CPUDispatcher as Dispatcher

from shipland.control.cascade import FAST_JIT, STEP_JIT, builtin_control
from shipland.disturbances.wind import one_minus_cosine_gust, steady_wind
from shipland.models.helicopter import f_Delta, helicopter_rhs, tau_Delta, tau_gamma_of
from shipland.models.relative import relative_state
from shipland.models.rotations import R_r, R_t, matvec
from shipland.models.ship import ship_accelerations, ship_rhs
from shipland.sim.layout import (
    C_DIAG_END, C_ETA_D, C_PHASE, C_PI, C_SAT, C_T_SWITCH, C_TAU_G, INFO_DISTANCE, L_DIAG,
    L_PHASE, L_REL, L_T, L_TRUE_D, L_U, L_W, L_X, MISSION_APPROACH, N_X, N_Y, S_INFO,
    S_PEAK_TAU_X, S_PEAK_TM, S_SAT_TIME, S_STATUS, S_T_END, S_T_SWITCH, S_TD_PHI, S_TD_T,
    S_TD_VZ, S_TD_X, S_TD_Y, STATUS_COMPLETED, STATUS_DIVERGED, STATUS_LEFT_ENVELOPE,
    STATUS_RUNNING, STATUS_TIMEOUT, STATUS_TOUCHDOWN, Y_ACC, Y_REL,
)


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def plant_rhs(t, x, u, w, p, out):
    """Truth plant: helicopter (Eq. 3) and ship (Eqs. 5, 6); x (24), u (7), w (6).

    u = [T_m, T_t, a_s, b_s, Pi_1 (3)]: the last three are the designed translational
    acceleration, used only in the ideal-outer-loop mode.
    """
    helicopter_rhs(t, x, u, w, p, out)  # reads x[0:12], writes out[0:12]
    ship_rhs(t, x, p, out, 12)


def specialise(pyfunc, **bind):
    """A copy of ``pyfunc`` whose global names ``bind`` refer to the given compiled functions.

    Numba cannot cache a kernel that receives compiled functions as arguments, so the
    one source of RK4 and of the run loop is bound to its right-hand side / controller
    here, at import time (cached) or for a user's controller (compiled on first use).
    """
    g = dict(pyfunc.__globals__)
    g.update(bind)
    return types.FunctionType(pyfunc.__code__, g, pyfunc.__name__, pyfunc.__defaults__)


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
    new.__kwdefaults__ = ({k: twin(v) for k, v in py.__kwdefaults__.items()}
                          if py.__kwdefaults__ else None)
    codes = [py.__code__]
    while codes:
        code = codes.pop()
        codes += [k for k in code.co_consts if isinstance(k, types.CodeType)]
        for name in code.co_names:
            if isinstance(g.get(name), Dispatcher):
                g[name] = twin(g[name])
    return new


def _rk4_step(t, x, u, w, p, h, out, k1, k2, k3, k4, xs):
    """Classical RK4 step of x_dot = f(t, x, u, w, p) with u and w held (ZOH).

    ``k1``..``k4`` and ``xs`` are scratch arrays of x's length (stage derivatives and the
    stage state); separate arrays, since a row view of one (5, n) array would cost
    atomic reference-count updates in every step.
    """
    n = x.shape[0]
    f(t, x, u, w, p, k1)  # noqa: F821 (bound by specialise)
    for i in range(n):
        xs[i] = x[i] + 0.5 * h * k1[i]
    f(t + 0.5 * h, xs, u, w, p, k2)  # noqa: F821 (bound by specialise)
    for i in range(n):
        xs[i] = x[i] + 0.5 * h * k2[i]
    f(t + 0.5 * h, xs, u, w, p, k3)  # noqa: F821 (bound by specialise)
    for i in range(n):
        xs[i] = x[i] + h * k3[i]
    f(t + h, xs, u, w, p, k4)  # noqa: F821 (bound by specialise)
    for i in range(n):
        out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def disturbance(t, p, turb, out):
    """External wind disturbance w = [d_f (N, inertial), d_tau (N m, body)] at time t.

    Sec. 5 steady-plus-cosine profile, optional 1-cosine gust, and the turbulence
    sample held over [k/rate, (k+1)/rate).
    """
    W1, W2, W3 = steady_wind(t, p.wind_base, p.wind_c1, p.wind_c2, p.wind_c3, p.wind_omega)
    gust = one_minus_cosine_gust(t, p.gust_amplitude, p.gust_duration, p.gust_start)
    out[0] = W1 * p.wind_force_scale
    out[1] = W2 * p.wind_force_scale
    out[2] = W3 * p.wind_force_scale
    out[3] = W1 * p.wind_torque_scale
    out[4] = W2 * p.wind_torque_scale
    out[5] = W3 * p.wind_torque_scale
    out[0] += gust * p.gust_dir_0
    out[1] += gust * p.gust_dir_1
    out[2] += gust * p.gust_dir_2
    out[3] += gust * p.gust_dir_3
    out[4] += gust * p.gust_dir_4
    out[5] += gust * p.gust_dir_5
    if turb.shape[0] > 0:
        k = min(int(t * p.turb_rate), turb.shape[0] - 1)
        for i in range(6):
            out[i] += turb[k, i]


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def apply_faults(t, u, w, p):
    """Actuator faults (Remark 10): multiplicative/additive on thrust and torques after fault_t0."""
    if t < p.fault_t0:
        return
    shape = np.cos(p.fault_omega * (t - p.fault_t0)) if p.fault_omega > 0.0 else 1.0
    tau = tau_gamma_of(u, p)
    u[0] = p.fault_thrust_mult * u[0] + p.fault_thrust_add * shape
    w[3] += (p.fault_torque_mult - 1.0) * tau[0] + p.fault_torque_add_1 * shape
    w[4] += (p.fault_torque_mult - 1.0) * tau[1] + p.fault_torque_add_2 * shape
    w[5] += (p.fault_torque_mult - 1.0) * tau[2] + p.fault_torque_add_3 * shape


@numba.njit(cache=True, nogil=True, error_model="numpy")
def true_lumped_disturbances(x, u, w, p, out):
    """The disturbances the observers estimate: d_1 = (R_t1 f_Delta + d_f)/m and
    d_2 = R_r1 I^-1 (tau_Delta + d_tau) (Eqs. 4, 8, 9)."""
    eta = (x[6], x[7], x[8])
    a = matvec(R_t(eta), f_Delta(u))
    tD = tau_Delta(u, p)
    d2 = matvec(R_r(eta), ((tD[0] + w[3]) / p.I_x, (tD[1] + w[4]) / p.I_y, (tD[2] + w[5]) / p.I_z))
    for i in range(3):
        # DEVIATION: (4) prints Delta f = R_t1 f_Delta + d_f, a force; the acceleration is /m.
        # Test: tests/physics/test_model_errors.py::test_lumped_disturbances_are_truth_minus_control_model
        out[i] = (a[i] + w[i]) / p.m
        out[3 + i] = d2[i]


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def measure(t, x, p, noise, k_ctrl, y):
    """Measurement y = [x (24), ship body accelerations (6), relative state (12)], with
    optional sensor noise on the helicopter position, velocity and attitude (one noise
    row per control sample), so the relative measurement carries the noise too."""
    for i in range(N_X):
        y[i] = x[i]
    if noise.shape[0] > 0:
        k = min(k_ctrl, noise.shape[0] - 1)
        for i in range(9):
            y[i] += noise[k, i]
    acc = ship_accelerations(t, x, p, 12)
    for i in range(6):
        y[Y_ACC + i] = acc[i]
    relative_state(y, y, Y_REL)  # reads y[:N_X], writes y[Y_REL:Y_REL + 12]


@numba.njit(cache=True, nogil=True, error_model="numpy", inline="always")
def state_event(x, p):
    """(status, info) of a plant state: ``diverged`` (info: first non-finite index),
    ``left_envelope`` (info: 6/7 tilt, INFO_DISTANCE distance) or ``running`` (info -1)."""
    for i in range(N_X):
        if not np.isfinite(x[i]):
            return STATUS_DIVERGED, i
    if abs(x[6]) > p.max_tilt or abs(x[7]) > p.max_tilt:
        return STATUS_LEFT_ENVELOPE, 6 if abs(x[6]) > p.max_tilt else 7
    dist = np.sqrt((x[0] - x[12]) ** 2 + (x[1] - x[13]) ** 2 + (x[2] - x[14]) ** 2)
    if dist > p.max_distance:
        return STATUS_LEFT_ENVELOPE, INFO_DISTANCE
    return STATUS_RUNNING, -1


def _run_one(t0, x0, c, p, turb, noise, n_steps, h, ctrl_every, log_every,
             log, summary, work, ybuf):
    """Integrate one run; fills ``log`` (rows at log_every) and ``summary`` (N_S).

    ``work`` (N_WORK, N_Y) and ``ybuf`` (delay + 1, N_Y) are scratch arrays from the batch
    loop. Compiled without numba's runtime (``STEP_JIT``): the step loop allocates nothing
    and its array views cost no reference counting.
    """
    x, xn, k1, k2, k3, k4, xs = (work[0, :N_X], work[1, :N_X], work[2, :N_X], work[3, :N_X],
                                 work[4, :N_X], work[5, :N_X], work[6, :N_X])
    y = work[7]
    u, ua = work[8, :7], work[9, :7]  # held and applied inputs
    w, rel, dtrue = work[10, :6], work[11, :12], work[12, :6]
    for i in range(N_X):
        x[i] = x0[i]
    u[:] = 0.0
    w[:] = 0.0
    delay = int(p.delay_steps)
    summary[:] = np.nan
    summary[S_STATUS] = STATUS_RUNNING
    summary[S_PEAK_TM] = 0.0
    for j in range(3):
        summary[S_PEAK_TAU_X + j] = 0.0
    n_log = 0
    status = STATUS_RUNNING
    k = 0
    t = t0
    descent_phase = False
    for k in range(n_steps + 1):
        t = t0 + k * h
        # -- digital controller (ZOH) --------------------------------------------
        if k % ctrl_every == 0:
            k_ctrl = k // ctrl_every
            measure(t, x, p, noise, k_ctrl, y)
            if delay > 0:  # ring buffer of the last delay + 1 samples (row indices, no views)
                r = k_ctrl % (delay + 1)
                for i in range(N_Y):
                    ybuf[r, i] = y[i]
                r = (k_ctrl - delay) % (delay + 1) if k_ctrl >= delay else 0
                for i in range(N_Y):
                    y[i] = ybuf[r, i]
            control(t, c, y, p, u[:4], h * ctrl_every)  # noqa: F821 (bound by specialise)
            for i in range(3):
                u[4 + i] = c[C_PI + i] if c[C_PHASE] == 0.0 else 0.0
            summary[S_PEAK_TM] = max(summary[S_PEAK_TM], abs(u[0]))
            for j in range(3):
                summary[S_PEAK_TAU_X + j] = max(summary[S_PEAK_TAU_X + j], abs(c[C_TAU_G + j]))
        disturbance(t, p, turb, w)
        for i in range(7):
            ua[i] = u[i]
        apply_faults(t, ua, w, p)
        # -- logging -------------------------------------------------------------
        logging = log_every > 0 and k % log_every == 0 and n_log < log.shape[0]
        descent_phase = c[C_PHASE] >= 1.0
        if logging or descent_phase:
            relative_state(x, rel)
        if logging:
            row = log[n_log]
            row[L_T] = t
            row[L_PHASE] = c[C_PHASE]
            for i in range(N_X):
                row[L_X + i] = x[i]
            for i in range(12):
                row[L_REL + i] = rel[i]
            for i in range(4):
                row[L_U + i] = ua[i]
            for i in range(6):
                row[L_W + i] = w[i]
            true_lumped_disturbances(x, ua, w, p, dtrue)
            for i in range(6):
                row[L_TRUE_D + i] = dtrue[i]
            d = c[C_ETA_D:C_DIAG_END]
            for i in range(d.shape[0]):
                row[L_DIAG + i] = d[i]
            n_log += 1
        # -- events ----------------------------------------------------------------
        if k == 0:  # the initial state itself (dispersion can put it outside the envelope)
            ev, info = state_event(x, p)
            if ev != STATUS_RUNNING:
                status = ev
                summary[S_INFO] = info
                break
        if descent_phase and rel[2] <= p.z_td:
            status = STATUS_TOUCHDOWN
            summary[S_TD_T] = t
            summary[S_TD_X] = rel[0]
            summary[S_TD_Y] = rel[1]
            summary[S_TD_VZ] = rel[5]
            for i in range(3):
                summary[S_TD_PHI + i] = rel[6 + i]
            break
        if k == n_steps:
            break
        # -- plant -----------------------------------------------------------------
        rk4_plant(t, x, (ua[0], ua[1], ua[2], ua[3], ua[4], ua[5], ua[6]),
                  (w[0], w[1], w[2], w[3], w[4], w[5]), p, h, xn, k1, k2, k3, k4, xs)
        ev, info = state_event(xn, p)
        if ev == STATUS_RUNNING or ev == STATUS_LEFT_ENVELOPE:
            for i in range(N_X):
                x[i] = xn[i]                   # a diverged run keeps its last finite state
        if ev != STATUS_RUNNING:
            status = ev
            summary[S_INFO] = info
            t = t + h
            break
    if status == STATUS_RUNNING:
        status = STATUS_COMPLETED if p.mission == MISSION_APPROACH else STATUS_TIMEOUT
    summary[S_STATUS] = status
    summary[S_T_END] = t
    summary[S_T_SWITCH] = c[C_T_SWITCH]
    summary[S_SAT_TIME] = c[C_SAT]
    return n_log


N_WORK = 13  # rows of the per-run scratch array of _run_one


def _run_batch(t0, X0, C, P, turb, noise, n_steps, h, ctrl_every, log_every,
               logs, summaries, n_logged):
    """Runs i = 0..n-1 of a batch, one after another; logs may have 0 rows (no logging)."""
    work = np.empty((N_WORK, N_Y))
    for i in range(X0.shape[0]):
        ybuf = np.empty((int(P[i].delay_steps) + 1, N_Y))
        n_logged[i] = run_one(t0, X0[i], C[i], P[i], turb[i], noise[i], n_steps, h,  # noqa: F821 (bound by specialise)
                               ctrl_every, log_every, logs[i], summaries[i], work, ybuf)


def make_rk4(f):
    """Compiled RK4 step ``step(t, x, u, w, p, h, out)`` for the right-hand side ``f``."""
    core = numba.njit(nogil=True, error_model="numpy")(specialise(_rk4_step, f=f))

    @numba.njit(nogil=True, error_model="numpy")
    def step(t, x, u, w, p, h, out):
        n = x.shape[0]
        core(t, x, u, w, p, h, out, np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n))

    return step


rk4_plant = numba.njit(**FAST_JIT)(specialise(_rk4_step, f=plant_rhs))  # cascade.FAST_JIT
_JIT = dict(cache=True, nogil=True, error_model="numpy")
run_batch = numba.njit(**_JIT)(specialise(
    _run_batch, run_one=numba.njit(**STEP_JIT)(specialise(_run_one, control=builtin_control))))
_USER_KERNELS = {}


def batch_kernel(control=None):
    """The compiled batch loop for ``control`` (None: the built-in controllers, cached on disk)."""
    if control is None:
        return run_batch
    if control not in _USER_KERNELS:
        # with numba's runtime: a user's controller may allocate (callees inherit the flag)
        one = numba.njit(nogil=True, error_model="numpy")(specialise(_run_one, control=control))
        _USER_KERNELS[control] = numba.njit(nogil=True, error_model="numpy")(specialise(_run_batch, run_one=one))
    return _USER_KERNELS[control]
