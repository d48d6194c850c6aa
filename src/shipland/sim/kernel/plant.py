"""The truth plant of a run and what it exchanges with the loop: exogenous inputs at the
RK4 stage times, the right-hand side, the measurement and the plant events.

Seams (contract 3 of the team guide, docs/architecture.md "The kernel"):

* :func:`exogenous3` is the **disturbance stage**: every exogenous input of the plant at
  the stage times t, t + h/2, t + h of one step, as tuples of ``layout.N_EXO`` floats
  (``layout.W_*``: force and torque disturbance, the spectral ship's wave accelerations).
  A new input (the air velocity at the helicopter) is one more term here and its slots in
  ``layout``; the run's own data for it travels in :class:`~shipland.sim.kernel.loop.Inputs`.
* :func:`plant_rhs` is the **plant right-hand side** ``f(t, x, u, w, p, out)``: a new
  force or moment term reads its ``w`` slots there. The loop and the integrator pass ``w``
  through without looking into it.

A feature that is off costs no work in the step: the actuator states are integrated only
with the actuator model on (:func:`n_state`), the sea table, turbulence and faults are
skipped by one test each when absent.
"""

import numba
import numpy as np

from shipland.core.jit import INLINE, KERNEL, LINKED
from shipland.core.switches import ACTUATOR, AERO, FAULTS, SPECTRAL_SEA
from shipland.core.layout import (
    EVENT_DIVERGED,
    EVENT_LEFT_ENVELOPE,
    EVENT_NONE,
    INFO_DISTANCE,
    N_BODY,
    N_X,
    N_Y,
    W_AIR,
    X_ACT,
    Y_ACC,
    Y_REL,
)
from shipland.disturbances.airwake import air_velocity_at
from shipland.disturbances.sea import KNOT_BLOCK, hermite_inline, knot_block
from shipland.disturbances.wind import one_minus_cosine_gust, steady_wind3
from shipland.models.aero import air_velocity, airframe_wrench, rotor_air_inputs
from shipland.models.helicopter import f_Delta, helicopter_rhs_wrench, rotor_wrench, tau_Delta, tau_gamma_of
from shipland.models.relative import relative_position, relative_state
from shipland.models.rotations import R_r, R_t, matvec
from shipland.models.ship import SHIP_SPECTRAL, paper_wave, ship_accelerations, ship_rhs


@numba.njit(**INLINE)
def n_state(p):
    """How many states of x (``layout.N_X``) the integrator advances: the helicopter and ship
    (``N_BODY``), plus the four actuator outputs only with the actuator model on (off,
    they stay 0 and the rotors see the commands)."""
    return N_X if ACTUATOR and p.act_on else N_BODY


@numba.njit(**INLINE)
def held_rotors(p):
    """Whether the rotors see the held commands unchanged over an integration step: the
    actuator model off (else they see the actuator states, which move within the step) and
    the air not moving the rotor inputs (``wind.model`` not "aero": those depend on the
    state)."""
    return not (ACTUATOR and p.act_on) and not (AERO and p.aero_on)


@numba.njit(**INLINE)
def plant_input(x, u, p):
    """The plant's input over one integration step from the held commands u (7): u followed
    by the rotor wrench (f, tau; Eq. 3) of what the rotors see, computed here once for the
    four RK4 stages where :func:`held_rotors`, else zeros (:func:`plant_rhs` then computes it
    at each stage). 13 floats; bit for bit the same derivatives either way."""
    if held_rotors(p):
        f, tau = rotor_wrench(rotor_inputs(x, u, p), p)
        return (u[0], u[1], u[2], u[3], u[4], u[5], u[6], f[0], f[1], f[2], tau[0], tau[1], tau[2])
    return (u[0], u[1], u[2], u[3], u[4], u[5], u[6], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)


@numba.njit(**LINKED)
def plant_rhs(t, x, u, w, p, out):
    """Truth plant: helicopter (Eq. 3), ship (Eqs. 5, 6) and actuators; x (28), u (13:
    :func:`plant_input`), w (``layout.N_EXO``).

    u = [T_m, T_t, a_s, b_s, Pi_1 (3), f (3), tau (3)]: the held commands (Pi_1 is the designed
    translational acceleration, used only in the ideal-outer-loop mode) and, where
    :func:`held_rotors`, their rotor wrench (computed once per step). w = [d_f (3),
    d_tau (3), the ship's wave accelerations (heave, roll, pitch: :func:`wave_at`), the air
    velocity (3)] at time t (``layout.W_*``). The rotors see :func:`rotor_inputs` (the actuator outputs
    x[24:28] when the actuator model is on) scaled by the run's thrust efficiencies.
    out[24:28] is written only with the actuator model on (:func:`n_state`).

    Compiled once as its own function (inlined into the four RK4 stages at numba's level it
    was a third of the first compilation) and inlined there by LLVM (``core.jit.LINKED``:
    no call passes its arrays; bit for bit the same results).
    """
    ur = rotor_inputs(x, u, p)
    if held_rotors(p):  # the rotor wrench of the held inputs, computed once per step (plant_input)
        wrench = (u[7], u[8], u[9]), (u[10], u[11], u[12])
    else:
        if AERO and p.aero_on:  # wind.model = "aero": the rotors in moving air, the airframe's drag
            ur, w = aero_terms(x, ur, w, p)
        wrench = rotor_wrench(ur, p)
    helicopter_rhs_wrench(t, x, ur, wrench, w, p, out)  # reads x[0:12], writes out[0:12]
    ship_rhs(t, x, p, out, 12, (w[6], w[7], w[8]))
    if ACTUATOR and p.act_on:  # first-order lag of the (saturated) command, rate-limited
        for i in range(4):
            c = min(max(u[i], p.act_lo[i]), p.act_hi[i]) if p.act_sat else u[i]
            out[X_ACT + i] = min(max((c - x[X_ACT + i]) / p.act_tau[i], -p.act_rate[i]), p.act_rate[i])


@numba.njit(**INLINE)
def aero_terms(x, ur, w, p):
    """wind.model = "aero" (``models.aero``): the rotor inputs the air leaves (inflow thrust
    change, blowback, tail-rotor inflow) and w with the airframe's aerodynamic force (to
    inertial axes, into d_f) and moment (body, into d_tau), for the air velocity
    w[W_AIR:W_AIR+3] at the helicopter."""
    v_a = air_velocity(x, (w[W_AIR], w[W_AIR + 1], w[W_AIR + 2]))
    Om = (x[9], x[10], x[11])
    r = rotor_air_inputs(ur, v_a, Om, p)
    fa, ta = airframe_wrench(v_a, Om, p)
    fi = matvec(R_t((x[6], x[7], x[8])), fa)
    return (
        (r[0], r[1], r[2], r[3], ur[4], ur[5], ur[6]),
        (
            w[0] + fi[0],
            w[1] + fi[1],
            w[2] + fi[2],
            w[3] + ta[0],
            w[4] + ta[1],
            w[5] + ta[2],
            w[6],
            w[7],
            w[8],
            w[9],
            w[10],
            w[11],
        ),
    )


@numba.njit(**INLINE)
def air_sample(t, k, x, pt, inp):
    """The air velocity at the helicopter (inertial, m/s) over step k at time t (wind.model =
    "aero"): the true wind, the held turbulence samples of ``inp.air`` (row k // turb_every)
    and the airwake ``inp.wake`` at the helicopter's position at the step's start, the whole
    rising as (1 - cos(pi t / T)) / 2 over the first T = ``wind.ramp_s`` seconds; zeros
    otherwise."""
    if not (AERO and pt.aero_on):
        return 0.0, 0.0, 0.0
    air = inp.air
    if air.shape[0] == 0:
        w = air_velocity_at(x, pt, (0.0, 0.0, 0.0, 0.0, 0.0, 0.0), inp.wake)
    else:
        j = min(k // pt.turb_every, air.shape[0] - 1)
        w = air_velocity_at(x, pt, (air[j, 0], air[j, 1], air[j, 2], air[j, 3], air[j, 4], air[j, 5]), inp.wake)
    if t >= pt.wind_ramp:
        return w
    s = 0.5 * (1.0 - np.cos(np.pi * t / pt.wind_ramp))
    return s * w[0], s * w[1], s * w[2]


@numba.njit(**INLINE)
def rotor_inputs(x, u, p):
    """What the rotors see: [T_m, T_t, a_s, b_s, Pi_1 (3)] with the actuator outputs in
    place of the commands (actuator model on) and the thrusts times the efficiencies."""
    if ACTUATOR and p.act_on:
        return (p.eff_m * x[X_ACT], p.eff_t * x[X_ACT + 1], x[X_ACT + 2], x[X_ACT + 3], u[4], u[5], u[6])
    return p.eff_m * u[0], p.eff_t * u[1], u[2], u[3], u[4], u[5], u[6]


@numba.njit(**INLINE)
def _wind(W, gust, tb, dtau, pt):
    """w = [d_f (N, inertial), d_tau (N m, body)] from the steady profile W (3), the gust,
    the held turbulence sample tb (6) and the held actuator-fault torque dtau (3)."""
    return (
        W[0] * pt.wind_force_scale + gust * pt.gust_dir_0 + tb[0],
        W[1] * pt.wind_force_scale + gust * pt.gust_dir_1 + tb[1],
        W[2] * pt.wind_force_scale + gust * pt.gust_dir_2 + tb[2],
        W[0] * pt.wind_torque_scale + gust * pt.gust_dir_3 + tb[3] + dtau[0],
        W[1] * pt.wind_torque_scale + gust * pt.gust_dir_4 + tb[4] + dtau[1],
        W[2] * pt.wind_torque_scale + gust * pt.gust_dir_5 + tb[5] + dtau[2],
    )


@numba.njit(**INLINE)
def turbulence_sample(k, pt, turb):
    """The turbulence sample of integration step k: sample k // turb_every, held over its
    interval [j/rate, (j+1)/rate) (the integer step count, not t * rate, picks it: no
    sample is skipped by the rounding of t)."""
    if turb.shape[0] == 0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    j = min(k // pt.turb_every, turb.shape[0] - 1)
    return turb[j, 0], turb[j, 1], turb[j, 2], turb[j, 3], turb[j, 4], turb[j, 5]


@numba.njit(**INLINE)
def sea_ahead(t, pt, inp):
    """A knot table filled as the run advances (``inp.sea_coef`` given): compute its blocks
    (``disturbances.sea.knot_block``) until it covers time t. A run that ends early never
    computes the rest of its duration's table; the numbers are those of the whole table."""
    coef, filled, sea = inp.sea_coef, inp.sea_n, inp.sea
    if not SPECTRAL_SEA or coef.shape[1] == 0:
        return
    need = min(int(t / pt.knot_dt) + 3, sea.shape[0])  # hermite reads rows k and k + 1
    while filled[0] < need:
        knot_block(coef[0], coef[1:4], coef[4:7], pt.knot_dt, sea, filled[0])
        filled[0] = min(filled[0] + KNOT_BLOCK, sea.shape[0])


@numba.njit(**INLINE)
def wave_at(t, pt, sea):
    """The ship's wave accelerations (heave [m/s^2], roll, pitch [rad/s^2]) at time t: the
    spectral ship's (zeta_ddot, phi_ddot, theta_ddot) from the run's knot table ``sea``
    (``disturbances.sea.hermite``; zeros from an empty table), the paper's ship's sinusoids
    (``models.ship.paper_wave``)."""
    if SPECTRAL_SEA and pt.ship_model == SHIP_SPECTRAL:
        if sea.shape[0] == 0:
            return 0.0, 0.0, 0.0
        return hermite_inline(sea, pt.knot_dt, t)
    return paper_wave(t, pt)


@numba.njit(**INLINE)
def spot(p):
    """The lever arm (m, ship body frame) from the ship's CG to the landing spot."""
    return p.r_spot_x, p.r_spot_y, p.r_spot_z


@numba.njit(**INLINE)
def exogenous3(t, h, k, x, pt, inp, dtau):
    """The disturbance stage: the exogenous input w (``layout.N_EXO``) at the RK4 stage
    times t, t + h/2, t + h of step k, for the run's truth record ``pt`` and inputs ``inp``.

    The Sec. 5 steady-plus-cosine profile and the optional 1-cosine gust are smooth
    functions of time and are evaluated at each stage (RK4 keeps its fourth order); the
    turbulence sample (:func:`turbulence_sample`) and the actuator-fault torque ``dtau``
    are held over the step. w[6:9]: the ship's wave accelerations at each stage time
    (:func:`wave_at`: the paper's sinusoids or the spectral ship's smooth Hermite
    interpolant; the two mid stages share theirs). w[9:12]: the air velocity at the
    helicopter (:func:`air_sample`, held over the step like the turbulence; x is the state at
    the step's start).
    """
    tm, t1 = t + 0.5 * h, t + h
    W = steady_wind3(t, tm, t1, pt.wind_base, pt.wind_c1, pt.wind_c2, pt.wind_c3, pt.wind_omega)
    A, D, T0 = pt.gust_amplitude, pt.gust_duration, pt.gust_start
    tb = turbulence_sample(k, pt, inp.turb)
    sea = inp.sea
    a = air_sample(t, k, x, pt, inp)
    return (
        _wind(W[0], one_minus_cosine_gust(t, A, D, T0), tb, dtau, pt) + wave_at(t, pt, sea) + a,
        _wind(W[1], one_minus_cosine_gust(tm, A, D, T0), tb, dtau, pt) + wave_at(tm, pt, sea) + a,
        _wind(W[2], one_minus_cosine_gust(t1, A, D, T0), tb, dtau, pt) + wave_at(t1, pt, sea) + a,
    )


@numba.njit(**INLINE)
def apply_faults(t, u, p):
    """Actuator faults (Remark 10) after fault_t0, held over the step like the inputs:
    multiplicative/additive on the thrust u[0] (in place) and on the torques (returned as
    the body torque added to d_tau, N m)."""
    if not FAULTS or t < p.fault_t0:
        return 0.0, 0.0, 0.0
    shape = np.cos(p.fault_omega * (t - p.fault_t0)) if p.fault_omega > 0.0 else 1.0
    tau = tau_gamma_of(u, p)
    u[0] = p.fault_thrust_mult * u[0] + p.fault_thrust_add * shape
    return (
        (p.fault_torque_mult - 1.0) * tau[0] + p.fault_torque_add_1 * shape,
        (p.fault_torque_mult - 1.0) * tau[1] + p.fault_torque_add_2 * shape,
        (p.fault_torque_mult - 1.0) * tau[2] + p.fault_torque_add_3 * shape,
    )


@numba.njit(**KERNEL)
def true_lumped_disturbances(x, u, w, p, out):
    """The disturbances the observers estimate: d_1 = (R_t1 f_Delta + d_f)/m and
    d_2 = R_r1 I^-1 (tau_Delta + d_tau) (Eqs. 4, 8, 9), of the rotor inputs the rotors see
    (without the model errors of the CG offset, efficiencies and actuator lag)."""
    eta = (x[6], x[7], x[8])
    u = rotor_inputs(x, u, p)  # what the rotors see
    if AERO and p.aero_on:  # and what the air adds
        u, w = aero_terms(x, u, w, p)
    a = matvec(R_t(eta), f_Delta(u))
    tD = tau_Delta(u, p)
    d2 = matvec(R_r(eta), ((tD[0] + w[3]) / p.I_x, (tD[1] + w[4]) / p.I_y, (tD[2] + w[5]) / p.I_z))
    for i in range(3):
        # DEVIATION: (4) prints Delta f = R_t1 f_Delta + d_f, a force; the acceleration is /m.
        # Test: tests/physics/test_model_errors.py::test_lumped_disturbances_are_truth_minus_control_model
        out[i] = (a[i] + w[i]) / p.m
        out[3 + i] = d2[i]


@numba.njit(**INLINE)
def measure(t, x, p, noise, k_ctrl, y, sea):
    """Measurement y = [x[:24], ship body accelerations (6), relative state (12) to the
    landing spot], with the run's sensor bias on the helicopter position, velocity and
    attitude, and optional sensor noise on those and the body rates (one noise row per
    control sample), so the relative measurement carries them too. ``sea``: the spectral
    ship's knot table (empty for the paper's ship)."""
    for i in range(N_BODY):
        y[i] = x[i]
    for i in range(9):
        y[i] += p.bias[i]
    if noise.shape[0] > 0:
        k = min(k_ctrl, noise.shape[0] - 1)
        for i in range(12):
            y[i] += noise[k, i]
    acc = ship_accelerations(t, x, p, 12, wave_at(t, p, sea))
    for i in range(6):
        y[Y_ACC + i] = acc[i]
    relative_state(y, y, Y_REL, spot(p))  # reads y[:N_BODY], writes y[Y_REL:Y_REL + 12]


@numba.njit(**LINKED)
def sample(t, x, pt, inp, k_ctrl, ybuf, y):
    """The controller's sample at t: the measurement (:func:`measure`, with the run's noise
    and sea of ``inp``) delayed by ``pt.delay_steps`` control samples (ring buffer ``ybuf``
    of delay + 1 rows; before the first delayed sample exists the first one is repeated)."""
    sea_ahead(t, pt, inp)
    measure(t, x, pt, inp.noise, k_ctrl, y, inp.sea)
    delay = pt.delay_steps
    if delay > 0:  # row indices, no views
        r = k_ctrl % (delay + 1)
        for i in range(N_Y):
            ybuf[r, i] = y[i]
        r = (k_ctrl - delay) % (delay + 1) if k_ctrl >= delay else 0
        for i in range(N_Y):
            y[i] = ybuf[r, i]


@numba.njit(**INLINE)
def state_event(x, p):
    """(event, info) of a plant state: ``EVENT_DIVERGED`` (info: first non-finite index),
    ``EVENT_LEFT_ENVELOPE`` (info: 6/7 tilt, INFO_DISTANCE distance) or ``EVENT_NONE``
    (info -1). Only the integrated states (:func:`n_state`) are checked."""
    for i in range(n_state(p)):
        if not np.isfinite(x[i]):
            return EVENT_DIVERGED, i
    if abs(x[6]) > p.max_tilt or abs(x[7]) > p.max_tilt:
        return EVENT_LEFT_ENVELOPE, 6 if abs(x[6]) > p.max_tilt else 7
    dist = np.sqrt((x[0] - x[12]) ** 2 + (x[1] - x[13]) ** 2 + (x[2] - x[14]) ** 2)
    if dist > p.max_distance:
        return EVENT_LEFT_ENVELOPE, INFO_DISTANCE
    return EVENT_NONE, -1


@numba.njit(**INLINE)
def touched_down(x, pt, rel):
    """Touchdown geometry: the true relative height of the landing spot is at most
    ``mission.z_touchdown``; then ``rel`` receives the relative state of x (the caller
    records it), else it is left as it was (the step's check computes the height only)."""
    if not relative_position(x, spot(pt))[2] <= pt.z_td:
        return False
    relative_state(x, rel, 0, spot(pt))
    return True
