"""The run loop: a sampled (ZOH) digital controller over the RK4 truth plant.

Per step k (t = t0 + k h), :func:`advance` (the one plant step of the loop and of the
gymnasium environments):

1. the held inputs after the actuator faults, and the exogenous inputs at the RK4 stage
   times (``plant.exogenous3``: the disturbance stage);
2. a log row every ``log_every`` steps;
3. the events: the initial state, touchdown while the controller arms it, the end of the
   duration; RK4 (``integrator.rk4_plant``); divergence and the envelope.

``advance`` returns the event (``layout.EVENT_*``) and the caller decides: :func:`run_one`
turns it into the run's status and records the touchdown; the gym env into its
termination. Every ``ctrl_every`` steps :func:`run_one` samples the measurement
(``plant.sample``: delay, noise), calls the controller and holds its ``out.u``.

Typed bundles instead of loose arguments (numba named tuples, built once per run):
:class:`Clock` (the study's time grid), :class:`Inputs` (one run's truth record and data
tables), :class:`Run` (its state and outputs), :class:`Work` (scratch), :class:`Batch` (a
block of runs: inputs and outputs, one row per run).
"""

from collections import namedtuple

import numba
import numpy as np

from shipland.control.mission import builtin_control
from shipland.core.jit import INLINE, KERNEL, LINKED, STEP, specialise, specialise_tree
from shipland.core.switches import ACTUATOR, GENERIC, NAMES, WAVE_OFF, key
from shipland.core.layout import (
    CONTROL_OUT_DTYPE,
    DESCENT_TRACKING,
    EVENT_DIVERGED,
    EVENT_END,
    EVENT_LEFT_ENVELOPE,
    EVENT_NONE,
    EVENT_TOUCHDOWN,
    L_DIAG,
    L_PHASE,
    L_REL,
    L_T,
    L_TRUE_D,
    L_U,
    L_W,
    L_X,
    LAW_ASMC,
    LAW_FINITE_TIME,
    LAW_FIXED_TIME,
    LAW_LQR,
    LAW_OPEN_LOOP,
    LAW_PID,
    MISSION_APPROACH,
    N_X,
    N_Y,
    PHASE_APPROACH,
    PHASE_WAVE_OFF,
    S_ABORTS,
    S_ATTEMPTS,
    S_INFO,
    S_PEAK_FLAP,
    S_PEAK_TAU_X,
    S_PEAK_TILT,
    S_PEAK_TM,
    S_PEAK_TT,
    S_SAT_TIME,
    S_STATUS,
    S_T_END,
    S_T_HOVER,
    S_T_SWITCH,
    S_TD_DECK_PHI,
    S_TD_DECK_THETA,
    S_TD_DECK_VZ,
    S_TD_PHASE,
    S_TD_PHI,
    S_TD_T,
    S_TD_VZ,
    S_TD_X,
    S_TD_Y,
    S_WAIT,
    S_WAVE_OFFS,
    S_WO_MIN_Z,
    STATUS_COMPLETED,
    STATUS_DIVERGED,
    STATUS_LEFT_ENVELOPE,
    STATUS_RUNNING,
    STATUS_TIMEOUT,
    STATUS_TOUCHDOWN,
    STATUS_WAVED_OFF,
    TIMING_QUIESCENT,
    X_ACT,
)
from shipland.models.helicopter import tau_gamma_of
from shipland.models.ship import SHIP_MODELS
from shipland.models.relative import relative_position, relative_state
from shipland.sim.kernel.integrator import rk4_plant
from shipland.sim.kernel.plant import (
    apply_faults,
    exogenous3,
    n_state,
    plant_input,
    sample,
    sea_ahead,
    spot,
    state_event,
    touched_down,
    true_lumped_disturbances,
)

#: the time grid of a study: start time, step h, the last step index, integration steps per
#: control sample and per log row (0: no log)
Clock = namedtuple("Clock", "t0 h n_steps ctrl_every log_every")
#: one run's inputs: truth record, turbulence samples (n, 6), the spectral ship's knot table
#: (n, 6; empty for the paper's ship), sensor noise rows (n, 12), the aero wind's turbulence
#: samples (n, 6; empty with the paper's wind), the airwake grid (empty without one); and for
#: a knot table the engine fills as the run advances (``plant.sea_ahead``), its coefficients
#: (``ShipMotion.knot_coefficients``, (7, n); by default (0, 0): the table is given whole) and
#: the rows filled so far (int64[1])
Inputs = namedtuple(
    "Inputs", "pt turb sea noise air wake sea_coef sea_n", defaults=(np.zeros((0, 0)), np.zeros(1, dtype=np.int64))
)
#: one run's state and outputs: plant state x (N_X), held inputs u (7), the controller output
#: record, summary (N_S), log (rows, N_LOG) and the number of rows logged (int64[1])
Run = namedtuple("Run", "x u out summary log n_log")
#: scratch of a run: RK4 stages, the applied inputs, relative state, true lumped
#: disturbances, the measurement y and its delay buffer (delay + 1, N_Y)
Work = namedtuple("Work", "x_n k1 k2 k3 k4 xs ua rel dtrue y ybuf")
#: a block of runs, one row each: initial states, truth records, turbulence, sea tables,
#: noise (inputs); controller states, logs, summaries, rows logged, controller outputs; the
#: aero wind's samples (one row per run), the airwake grid (one for the block); the sea
#: tables' coefficients and rows filled (:class:`Inputs`)
Batch = namedtuple("Batch", "X0 PT TURB SEA NOISE C LOGS SUMMARIES N_LOGGED OUTS AIR WAKE SEA_COEF SEA_N")


@numba.njit(**KERNEL)
def new_work(delay):
    """The scratch bundle of one run with a sensor delay of ``delay`` control samples."""
    return Work(
        np.zeros(N_X),
        np.zeros(N_X),
        np.zeros(N_X),
        np.zeros(N_X),
        np.zeros(N_X),
        np.zeros(N_X),
        np.zeros(7),
        np.zeros(12),
        np.zeros(6),
        np.zeros(N_Y),
        np.zeros((delay + 1, N_Y)),
    )


@numba.njit(**INLINE)
def record_touchdown(summary, t, x, rel, phase):
    """The touchdown slots of the run summary at time t: the relative state ``rel`` of x to
    the landing spot, the deck's roll and pitch, the spot's vertical velocity (inertial) and
    the controller's phase (``out.phase``: a contact during a wave-off is recorded as one).
    Read back by ``sim.result.touchdown_record``."""
    summary[S_TD_T] = t
    summary[S_TD_PHASE] = phase
    summary[S_TD_X] = rel[0]
    summary[S_TD_Y] = rel[1]
    summary[S_TD_VZ] = rel[5]
    for i in range(3):
        summary[S_TD_PHI + i] = rel[6 + i]
    summary[S_TD_DECK_PHI] = x[15]  # deck roll and pitch
    summary[S_TD_DECK_THETA] = x[16]
    summary[S_TD_DECK_VZ] = x[5] - rel[5]  # the spot's vertical velocity (inertial)


@numba.njit(**INLINE)
def log_diagnostics(row, out, u, pt):
    """The diagnostic columns of a log row: the controller's declared diagnostics and the
    control-model torque tau_gamma (Eq. 4) of the held rotor inputs."""
    tau = tau_gamma_of(u, pt)
    for i in range(3):
        row[L_DIAG + i] = out.eta_1d[i]
        row[L_DIAG + 3 + i] = out.Pi_1[i]
        row[L_DIAG + 6 + i] = tau[i]
        row[L_DIAG + 15 + i] = out.d_hat_f[i]
        row[L_DIAG + 18 + i] = out.d_hat_t[i]
    for i in range(6):
        row[L_DIAG + 9 + i] = out.s[i]


@numba.njit(**STEP)
def log_row(row, t, x, w, pt, out, run, work):
    """One log row at time t: phase, state, relative state, applied inputs, the disturbance,
    the true lumped disturbances and the diagnostics. Called, not inlined into the step loop
    (compile time; a log row is rare)."""
    rel, ua, dtrue = work.rel, work.ua, work.dtrue
    relative_state(x, rel, 0, spot(pt))
    row[L_T] = t
    row[L_PHASE] = out.phase
    for i in range(N_X):
        row[L_X + i] = x[i]
    for i in range(12):
        row[L_REL + i] = rel[i]
    for i in range(4):
        row[L_U + i] = ua[i]
    for i in range(6):
        row[L_W + i] = w[i]
    true_lumped_disturbances(x, ua, w, pt, dtrue)
    for i in range(6):
        row[L_TRUE_D + i] = dtrue[i]
    log_diagnostics(row, out, run.u, pt)


@numba.njit(**INLINE)
def start_steps(clk, k0, n, inp, run):
    """Before steps k0 .. k0+n-1 of a run: the knot table over their stage times, and at the
    first step the actuators at rest at the first command (with the actuator model off,
    x[24:28] stay 0: the rotors see u)."""
    x, u, pt = run.x, run.u, inp.pt
    sea_ahead(clk.t0 + (k0 + n) * clk.h, pt, inp)
    if ACTUATOR and pt.act_on and k0 == 0:
        for i in range(4):
            x[X_ACT + i] = min(max(u[i], pt.act_lo[i]), pt.act_hi[i]) if pt.act_sat else u[i]


@numba.njit(**INLINE)
def before_step(clk, k, inp, run, work):
    """Step k of a run up to its RK4 (t = t0 + k h): the applied inputs ``work.ua`` (actuator
    faults), the exogenous inputs at the stage times (``plant.exogenous3``), a log row every
    ``log_every`` steps, then the events before the step: the initial state at k = 0,
    touchdown while ``run.out`` arms it, the end of the duration at k = n_steps. Returns
    (event, info, next k, t, w, w_m, w_1), as :func:`advance` returns the event."""
    x, out, pt, ua = run.x, run.out, inp.pt, work.ua
    t = clk.t0 + k * clk.h
    for i in range(7):
        ua[i] = run.u[i]
    dtau = apply_faults(t, ua, pt)
    w, w_m, w_1 = exogenous3(t, clk.h, k, x, pt, inp, dtau)
    if clk.log_every > 0 and k % clk.log_every == 0 and run.n_log[0] < run.log.shape[0]:
        log_row(run.log[run.n_log[0]], t, x, w, pt, out, run, work)
        run.n_log[0] += 1
    ev, info = EVENT_NONE, -1
    if k == 0:  # the initial state itself (dispersion can put it outside the envelope)
        ev, info = state_event(x, pt)
    if ev != EVENT_NONE:
        return ev, info, k, t, w, w_m, w_1
    if out.touchdown_armed and touched_down(x, pt, work.rel):
        return EVENT_TOUCHDOWN, -1, k, t, w, w_m, w_1
    if WAVE_OFF and out.phase == PHASE_WAVE_OFF:  # forensics: the closest approach during a climb-out
        z = relative_position(x, spot(pt))[2]
        if not z >= run.summary[S_WO_MIN_Z]:  # NaN until the first wave-off
            run.summary[S_WO_MIN_Z] = z
    if k == clk.n_steps:
        return EVENT_END, -1, k + 1, t, w, w_m, w_1
    return EVENT_NONE, -1, k, t, w, w_m, w_1


@numba.njit(**INLINE)
def after_step(x, x_n, pt, ns):
    """After the RK4 of a step: the event of the new state x_n (divergence, the envelope),
    and x_n into x unless it diverged (a diverged run keeps its last finite state)."""
    ev, info = state_event(x_n, pt)
    if ev == EVENT_NONE or ev == EVENT_LEFT_ENVELOPE:
        for i in range(ns):
            x[i] = x_n[i]
    return ev, info


@numba.njit(**LINKED)
def advance(clk, k0, n, inp, run, work):
    """Steps k0 .. k0+n-1 of a run with the inputs ``run.u`` held (ZOH).

    Per step k (t = t0 + k h): the applied inputs (actuator faults) and the exogenous
    inputs at the RK4 stage times (``plant.exogenous3``); a log row every ``log_every``
    steps; the events (the initial state at k = 0, touchdown while ``run.out`` arms it,
    the end of the duration at k = n_steps); RK4; divergence and the envelope.
    ``run.u`` (7) is [T_m, T_t, a_s, b_s, Pi_1 (3)]. Returns (event, info, next k, t):
    ``EVENT_NONE`` after n steps; ``EVENT_TOUCHDOWN`` at step k (``work.rel`` holds the
    relative state; the caller records it); ``EVENT_END`` at k = n_steps;
    ``EVENT_DIVERGED`` / ``EVENT_LEFT_ENVELOPE`` after the step that broke it (info: the
    state index, ``layout.INFO_DISTANCE``). A diverged run keeps its last finite state.
    ``sim.kernel.lanes.advance_lanes`` advances several runs alike, their RK4 in SIMD lanes.
    """
    x, pt, h, x_n = run.x, inp.pt, clk.h, work.x_n
    ns = n_state(pt)
    start_steps(clk, k0, n, inp, run)
    for k in range(k0, k0 + n):
        ev, info, k_ev, t, w, w_m, w_1 = before_step(clk, k, inp, run, work)
        if ev != EVENT_NONE:
            return ev, info, k_ev, t
        u = plant_input(x, work.ua, pt)
        rk4_plant(t, x, u, w, w_m, w_1, pt, h, ns, x_n, work.k1, work.k2, work.k3, work.k4, work.xs)
        ev, info = after_step(x, x_n, pt, ns)
        if ev != EVENT_NONE:
            return ev, info, k + 1, t + h
    return EVENT_NONE, -1, k0 + n, clk.t0 + (k0 + n) * h


@numba.njit(**INLINE)
def reset_control_out(out):
    """The controller output at the start of a run: zeros, phase 0, touchdown armed."""
    for i in range(4):
        out.u[i] = 0.0
    for i in range(3):
        out.Pi_1[i] = 0.0
        out.eta_1d[i] = 0.0
        out.d_hat_f[i] = 0.0
        out.d_hat_t[i] = 0.0
    for i in range(6):
        out.s[i] = 0.0
    out.phase = PHASE_APPROACH
    out.touchdown_armed = True
    out.saturated = False
    out.attempts = 0
    out.wave_offs = 0
    out.abort_mask = 0
    out.t_hover = 0.0
    out.holding = False


def _run_one(clk, x0, c, inp, pn, user, run, work):
    """Integrate one run from x0; fills ``run.log`` (rows at log_every) and ``run.summary``
    (N_S); returns the rows logged.

    The controller sees the nominal record ``pn``, the user-gains record ``user`` and its
    measurement; it writes its output record ``run.out`` and keeps its own state in ``c``.
    The plant runs on the truth record ``inp.pt``. Compiled without numba's runtime
    (``core.jit.STEP``): the step loop allocates nothing and its array views cost no
    reference counting.
    """
    x, u, out, summary, pt, y = run.x, run.u, run.out, run.summary, inp.pt, work.y
    for i in range(N_X):
        x[i] = x0[i]
    u[:] = 0.0
    run.n_log[0] = 0
    reset_control_out(out)
    summary[:] = np.nan
    summary[S_STATUS] = STATUS_RUNNING
    summary[S_PEAK_TM] = 0.0
    summary[S_SAT_TIME] = 0.0
    summary[S_PEAK_TILT] = 0.0
    summary[S_PEAK_FLAP] = 0.0
    summary[S_PEAK_TT] = 0.0
    summary[S_WAIT] = 0.0
    for j in range(3):
        summary[S_PEAK_TAU_X + j] = 0.0
    t0, h, n_steps, ctrl_every = clk.t0, clk.h, clk.n_steps, clk.ctrl_every
    T_s = h * ctrl_every
    k = np.int64(0)  # not a literal: advance is compiled once, for int64 (compile time)
    status = STATUS_RUNNING
    t_end = t0
    while k <= n_steps:
        # -- digital controller (ZOH): sample, control, hold -------------------------------
        t = t0 + k * h
        sample(t, x, pt, inp, k // ctrl_every, work.ybuf, y)
        control(t, c, y, pn, user, out)  # noqa: F821 (bound by specialise)
        for i in range(4):
            u[i] = out.u[i]
        for i in range(3):
            u[4 + i] = out.Pi_1[i] if out.phase == PHASE_APPROACH else 0.0
        summary[S_PEAK_TILT] = max(summary[S_PEAK_TILT], abs(x[6]), abs(x[7]))
        if out.phase != PHASE_APPROACH and np.isnan(summary[S_T_SWITCH]):
            summary[S_T_SWITCH] = t
        if out.saturated:
            summary[S_SAT_TIME] += T_s
        if out.holding:  # waiting for a landing window (mission.timing = "quiescent")
            summary[S_WAIT] += T_s
        summary[S_PEAK_TM] = max(summary[S_PEAK_TM], abs(u[0]))
        summary[S_PEAK_TT] = max(summary[S_PEAK_TT], abs(u[1]))
        summary[S_PEAK_FLAP] = max(summary[S_PEAK_FLAP], abs(u[2]), abs(u[3]))
        tau = tau_gamma_of(u, pt)
        for j in range(3):
            summary[S_PEAK_TAU_X + j] = max(summary[S_PEAK_TAU_X + j], abs(tau[j]))
        ev, info, k, t_ev = advance(clk, k, min(ctrl_every, n_steps + 1 - k), inp, run, work)
        if ev == EVENT_END:
            break
        if ev != EVENT_NONE:
            if ev == EVENT_TOUCHDOWN:
                record_touchdown(summary, t_ev, x, work.rel, out.phase)
                status = STATUS_TOUCHDOWN
            elif ev == EVENT_DIVERGED:
                status = STATUS_DIVERGED
            elif ev == EVENT_LEFT_ENVELOPE:
                status = STATUS_LEFT_ENVELOPE
            summary[S_INFO] = info
            t_end = t_ev
            break
    if status == STATUS_RUNNING:
        if pt.mission == MISSION_APPROACH:
            status = STATUS_COMPLETED
        else:  # safe in the air: waved off if the mission aborted a descent, else timed out
            status = STATUS_WAVED_OFF if out.wave_offs > 0 else STATUS_TIMEOUT
        t_end = t0 + n_steps * h
    summary[S_ATTEMPTS] = out.attempts
    summary[S_WAVE_OFFS] = out.wave_offs
    summary[S_ABORTS] = out.abort_mask
    summary[S_T_HOVER] = out.t_hover
    summary[S_STATUS] = status
    summary[S_T_END] = t_end
    return run.n_log[0]


def _run_batch(clk, pn, user, b):
    """Runs i = 0..n-1 of the block ``b`` (:class:`Batch`), one after another; logs may have
    0 rows (no logging). ``b.OUTS``: one controller output record (``CONTROL_OUT_DTYPE``) per
    run, left as each run's controller last wrote it."""
    x, u, n_log = np.empty(N_X), np.empty(7), np.zeros(1, dtype=np.int64)
    for i in range(b.X0.shape[0]):
        pt = b.PT[i]
        run = Run(x, u, b.OUTS[i], b.SUMMARIES[i], b.LOGS[i], n_log)
        inp = Inputs(pt, b.TURB[i], b.SEA[i], b.NOISE[i], b.AIR[i], b.WAKE, b.SEA_COEF[i], b.SEA_N[i : i + 1])
        b.N_LOGGED[i] = run_one(clk, b.X0[i], b.C[i], inp, pn, user, run, new_work(pt.delay_steps))  # noqa: F821 (bound by specialise)


run_batch = numba.njit(**KERNEL)(
    specialise(_run_batch, run_one=numba.njit(**STEP)(specialise(_run_one, control=builtin_control)))
)
_USER_KERNELS = {}


def _uncached(flags):
    return {k: v for k, v in flags.items() if k != "cache"}


@numba.njit(**_uncached(STEP))
def no_control(t, c, y, p, user, out):
    """No controller (the outputs stay as :func:`reset_control_out` left them): with it
    :func:`batch_kernel` gives the built-in kernel's run loop without its controller,
    compiled without a cache of its own. Compiling that compiles (and caches) the plant side
    alone, ``advance`` and ``sample`` with the very types of the built-in kernel, while
    another process compiles the controller (:func:`control_kernel`; ``sim.compile_child``:
    the first compilation on two cores)."""


_plant_batch = numba.njit(**_uncached(KERNEL))(
    specialise(_run_batch, run_one=numba.njit(**_uncached(STEP))(specialise(_run_one, control=no_control)))
)


def _specialised(root, switches):
    """``root`` compiled with ``switches`` (``core.jit.specialise_tree``; the suffix names
    the copies, so the copies of a function in two trees share their cache entries)."""
    switches = tuple(bool(v) for v in switches)
    if switches == GENERIC:
        return root
    return specialise_tree(root, dict(zip(NAMES, switches)), "s" + key(switches))


def control_kernel(switches=GENERIC):
    """The built-in controller of :func:`batch_kernel`'s kernel with ``switches`` (the same
    compiled copy: its own cache entries)."""
    return _specialised(builtin_control, switches)


def control_signature(pn, user):
    """The argument types the run loop calls the controller with (``_run_one``: ``t``, the
    run's row of the controller states, the measurement, the nominal and user records, the
    run's output record), so that :func:`control_kernel` can be compiled on its own."""
    vec = numba.types.float64[::1]
    out = numba.typeof(np.zeros(1, dtype=CONTROL_OUT_DTYPE)).dtype
    return (numba.types.float64, vec, vec, numba.typeof(pn), numba.typeof(user), out)


def batch_kernel(control=None, switches=GENERIC):
    """The compiled batch loop ``kernel(clk, pn, user, batch)`` for ``control`` (None: the
    built-in controllers, cached on disk; see ``sim.warm`` for the first compilation).

    ``switches`` (``core.switches.NAMES`` order): the built-in kernel specialised with those
    features compiled in only (``core.jit.specialise_tree``; :func:`switches_of` gives a
    study's); a user's controller always gets the generic plant. ``control=no_control``:
    the built-in kernel's run loop without its controller (:func:`no_control`).
    """
    if control is None or control is no_control:
        return _specialised(run_batch if control is None else _plant_batch, switches)
    if control not in _USER_KERNELS:
        # with numba's runtime: a user's controller may allocate (callees inherit the flag)
        jit = dict(nogil=True, error_model="numpy")
        one = numba.njit(**jit)(specialise(_run_one, control=control))
        _USER_KERNELS[control] = numba.njit(**jit)(specialise(_run_batch, run_one=one))
    return _USER_KERNELS[control]


def switches_of(pt, pn, t_end):
    """The switches (``core.switches.NAMES`` order) of a study whose runs share the truth
    record's flags ``pt`` (the scenario's, before a run's draws: they draw no flag), the
    nominal record ``pn`` and the end time ``t_end``: a feature is compiled in only where
    some run of the study can use it."""
    law, rac = int(pn["law"]), int(pn["mission"]) != MISSION_APPROACH and int(pn["descent"]) != DESCENT_TRACKING
    cascade = law in (LAW_FIXED_TIME, LAW_FINITE_TIME, LAW_ASMC)
    return (
        bool(pt["act_on"]),
        bool(pt["aero_on"]),
        int(pt["ship_model"]) == SHIP_MODELS["spectral"],
        bool(pt["fault_t0"] <= t_end),
        int(pn["timing"]) == TIMING_QUIESCENT,
        rac,
        bool(pn["wave_off"] or pn["gust_gate"]) and int(pn["mission"]) != MISSION_APPROACH,
        cascade,
        law != LAW_FIXED_TIME and (cascade or rac),  # the RAC runs the comparators for other laws
        law == LAW_OPEN_LOOP,
        law == LAW_PID,
        law == LAW_LQR,
    )
