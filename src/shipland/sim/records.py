"""The parameter records the kernels read: a **truth** record for the plant and a
**nominal** record for the controller, both packed from a validated Scenario.

* ``TRUTH_DTYPE`` (``pt``): what the world is in this run: the helicopter's true
  parameters (the ``helicopter`` section times the run's uncertainty draws,
  ``shipland.sim.realize``), ship, sea, wind and turbulence, actuator faults, sensor
  delay, the touchdown and envelope events, and the plant mode (ideal outer loop).
* ``NOMINAL_DTYPE`` (``pn``): what the controller is designed with: the nominal
  helicopter model (the ``helicopter`` section as written), its sample period ``T_s``,
  gains, limits, guard and mission logic. The engine hands only this record (and the
  user-gains record of ``[control.user]``) to a controller, never the truth record.

Fields are read in the kernels as ``p.m``, ``p.alpha_1``...; the helicopter fields of
both records are the fields of ``config.scenario.HelicopterSpec`` (listed once, there).
Enumerations and flags are integer and boolean fields.
"""

import math
from dataclasses import fields

import numpy as np

from shipland.config.scenario import HelicopterSpec, ShipSpec, lever_arm
from shipland.control.quiescent import predictor_layout
from shipland.core import layout as L
from shipland.disturbances.sea import KNOT_DT
from shipland.models.aero import AERO_FIELDS
from shipland.models.ship import SHIP_MODELS

F8, I8, B1 = np.float64, np.int64, np.bool_

HELI_FIELDS = tuple(f.name for f in fields(HelicopterSpec))
SHIP_FIELDS = tuple(
    f.name
    for f in fields(ShipSpec)  # Table 1: m_11 .. T_z
    if f.type is float and f.name != "disturbance_omega"
)

#: the constant quotients of Table 1's fields in Eq. (6) (``models.ship.surge_sway_yaw``), as
#: (field, numerator, denominator): derived once per record (:func:`ship_ratios`), not at
#: each of the four RK4 stages (the same quotients, bit for bit)
SHIP_RATIOS = {
    "m22_m11": ("m_22", "m_11"),
    "d11_m11": ("d_11", "m_11"),
    "m11_m22": ("m_11", "m_22"),
    "d22_m22": ("d_22", "m_22"),
    "m11_m22_m33": (("m_11", "m_22"), "m_33"),  # (m_11 - m_22) / m_33
    "d33_m33": ("d_33", "m_33"),
}


def ship_ratios(r):
    """Set the :data:`SHIP_RATIOS` fields of the truth record ``r`` from its Table 1 fields;
    call it after any change to them (``pack_truth`` does; the uncertainty draws of
    ``sim.realize`` change none of them)."""
    for name, (num, den) in SHIP_RATIOS.items():
        top = r[num[0]] - r[num[1]] if isinstance(num, tuple) else r[num]
        r[name] = top / r[den]


_TRUTH = (
    [(n, F8) for n in HELI_FIELDS]
    + [(n, F8) for n in SHIP_FIELDS]
    + [(n, F8) for n in SHIP_RATIOS]  # constant quotients of Eq. (6) (ship_ratios)
    + [(f"{q}_{i}", F8) for q in ("zeta", "vartheta", "varrho") for i in (1, 2, 3)]
    + [("ship_model", I8), ("knot_dt", F8)]  # paper / spectral; knot spacing of the sea table
    + [(f"r_spot_{a}", F8) for a in "xyz"]  # landing spot from the ship's CG (ship frame)
    + [(n, F8) for n in ("d_t1", "d_t2", "d_t3", "d_s1", "d_s2", "d_s3", "dship_omega")]
    + [(f"dship_phase_{i}", F8) for i in range(1, 7)]
    + [
        (n, F8)
        for n in (
            "wind_base",
            "wind_c1",
            "wind_c2",
            "wind_c3",
            "wind_omega",
            "wind_force_scale",
            "wind_torque_scale",
            "gust_amplitude",
            "gust_duration",
            "gust_start",
        )
    ]
    + [(f"gust_dir_{i}", F8) for i in range(6)]
    + [("turb_every", I8)]  # integration steps per turbulence sample
    + [
        (n, F8)
        for n in (
            "fault_t0",
            "fault_thrust_mult",
            "fault_thrust_add",
            "fault_torque_mult",
            "fault_torque_add_1",
            "fault_torque_add_2",
            "fault_torque_add_3",
            "fault_omega",
        )
    ]
    + [("delay_steps", I8), ("mission", I8), ("ideal_outer_loop", B1)]
    + [(n, F8) for n in ("z_td", "max_tilt", "max_distance")]
    # model error the controller does not know: CG offset (body, m), thrust efficiencies
    + [(n, F8) for n in ("cg_x", "cg_y", "cg_z", "eff_m", "eff_t")]
    # actuator dynamics: first-order lag, rate limit, saturation per rotor input
    + [("act_on", B1), ("act_sat", B1)]
    + [(f"act_{q}", F8, (4,)) for q in ("tau", "rate", "lo", "hi")]
    # per-run sensor bias of [xi_1, V_1, eta_1] (9)
    + [("bias", F8, (9,))]
    # wind.model = "aero": the true wind (inertial, m/s) and the aerodynamic coefficients
    + [("aero_on", B1), ("wind_vx", F8), ("wind_vy", F8), ("wind_ramp", F8)]
    + [(n, F8) for n in AERO_FIELDS]
)
_NOMINAL = (
    [(n, F8) for n in HELI_FIELDS]
    + [
        ("T_s", F8),
        ("law", I8),
        ("ideal_outer_loop", B1),
        ("guard", B1),
        ("limits", B1),
        ("filter_literal", B1),
        ("asmc_use_d_hat", B1),
        ("mission", I8),
        ("switch_mode", I8),
    ]
    + [
        (n, F8)
        for n in (
            "guard_Pi13_min",
            "guard_tilt_max",
            "tan_guard_tilt",
            "T_m_min",
            "T_m_max",
            "T_t_min",
            "T_t_max",
            "flap_max",
            "x_d",
            "y_d",
            "z_d",
            "psi_1d",
            "sin_psi_1d",
            "cos_psi_1d",
            "omega_n",
            "Lambda_f",
            "p_d",
        )
    ]
    + [(f"{g}_{i}", F8) for g in ("alpha", "beta", "ea", "eb") for i in range(1, 9)]
    + [(f"ec_{i}", F8) for i in (1, 3, 5, 7)]
    + [(f"varpi_{i}", F8) for i in range(1, 5)]
    + [(f"lambda_{i}", F8) for i in range(1, 13)]
    + [(f"{g}_{i}", F8) for g in ("k_alpha", "k_beta", "asmc_c") for i in range(1, 5)]
    + [
        (n, F8)
        for n in (
            "ft_gamma",
            "ft_rho",
            "asmc_phi",
            "asmc_gamma_k",
            "asmc_k0",
            "t_switch",
            "hover_pos_tol",
            "hover_vel_tol",
            "hover_att_tol",
        )
    ]
    + [(f"u_open_{i}", F8) for i in range(4)]
    # descent law and mission logic (wave-off, hover fallback)
    + [("descent", I8), ("hover_fallback", I8), ("wave_off", B1), ("max_attempts", I8), ("trk_align_yaw", B1)]
    + [
        (n, F8)
        for n in (
            "trk_sink_rate",
            "trk_td_sink_rate",
            "trk_slow_height",
            "trk_sink_accel",
            "trk_below_deck",
            "trk_climb_rate",
            "trk_alpha_s",
            "trk_alpha_r",
            "trk_beta_s",
            "trk_beta_r",
            "hover_timeout",
            "hover_relax",
            "decision_height",
            "abort_radius",
            "abort_sink_rate",
            "abort_tilt",
            "abort_attitude",
            "trk_align_height",
            "max_deck_inclination",
            "abort_horizon",
            "hover_dwell",
            "trk_align_margin",
            "trk_climb_accel",
            "wo_clearance",
            "trk_align_rate",
            "abort_att_lead",
            "tan_align_margin",
            "td_z",
            "td_max_sink",
            "td_max_att",
            "gust_hold_timeout",
            "trk_align_settle",
            "app_speed",
            "app_accel",
            "wo_response",
            "app_replan",
        )
    ]
    + [("gust_gate", B1)]
    + [(f"r_spot_{a}", F8) for a in "xyz"]  # the landing spot the controller aims at
    # quiescent-period timing (mission.timing) and its deck-motion predictor
    + [
        ("timing", I8),
        ("q_timeout_action", I8),
        ("pred_order", I8),
        ("pred_every", I8),
        ("pred_warmup", I8),
        ("q_n_window", I8),
        ("pred_offset", I8),
        ("pred_stride", I8),
        ("pred_buf", I8),
    ]
    + [
        (n, F8)
        for n in (
            "pred_dt",
            "pred_lambda",
            "pred_p0",
            "pred_trace_max",
            "q_max_roll",
            "q_max_pitch",
            "q_max_heave_rate",
            "q_timeout",
        )
    ]
    # the baselines (control.pid, control.lqr): per-axis gains [x, y, z] / [roll, pitch, yaw]
    + [
        (f"pid_{n}", F8, (3,))
        for n in ("pos_p", "vel_max", "vel_p", "vel_i", "vel_d", "att_p", "rate_max", "rate_p", "rate_i", "rate_d")
    ]
    + [(f"pid_{n}", F8) for n in ("vel_d_tau", "vel_i_max", "rate_d_tau", "rate_i_max")]
    + [
        ("lqr_L", F8, (27,)),
        ("lqr_Ka", F8, (9,)),
        ("lqr_Kr", F8, (9,)),  # control.lqr.cascade_gains
        ("lqr_Kpsi", F8, (3,)),
    ]
    + [(n, F8) for n in ("lqr_e_max_xy", "lqr_e_max_z", "lqr_i_max")]
)
TRUTH_DTYPE = np.dtype(_TRUTH)
NOMINAL_DTYPE = np.dtype(_NOMINAL)


def new_record(dtype, n=None):
    """A zeroed record (n=None) or record array of ``dtype``, readable as ``p.m`` in Python."""
    a = np.zeros(1 if n is None else n, dtype=dtype).view(np.recarray)
    return a[0] if n is None else a


def copy_record(r):
    """A writable copy of the record ``r`` (:func:`new_record`'s kind), byte for byte
    (``np.record.copy`` casts field by field: ~40 us for the truth record, per run)."""
    return np.frombuffer(bytearray(r.tobytes()), dtype=r.dtype).view(np.recarray)[0]


def set_phases(r, varrho, ship_phases):
    """The per-run phases of a truth record: waves varrho_1..3 and ship disturbances."""
    for i, ph in enumerate(varrho, start=1):
        r[f"varrho_{i}"] = ph
    for i, ph in enumerate(ship_phases, start=1):
        r[f"dship_phase_{i}"] = ph


def pack_truth(sc, varrho=(0.0, 0.0, 0.0), ship_phases=(0.0,) * 6):
    """The truth record of a scenario with no uncertainty drawn, for given wave phases."""
    r = new_record(TRUTH_DTYPE)
    h, s, w = sc.helicopter, sc.ship, sc.wind
    for name in HELI_FIELDS:
        r[name] = getattr(h, name)
    for name in SHIP_FIELDS:
        r[name] = getattr(s, name)
    sea = sc.sea_state()
    for i, (z, th) in enumerate(zip(sea.zeta(), sea.vartheta()), start=1):
        r[f"zeta_{i}"], r[f"vartheta_{i}"] = z, th
    for name, v in zip(("d_t1", "d_t2", "d_t3", "d_s1", "d_s2", "d_s3"), s.disturbance_amplitude):
        r[name] = v
    r["dship_omega"] = s.disturbance_omega
    set_phases(r, varrho, ship_phases)
    r["ship_model"] = SHIP_MODELS[s.model]
    r["knot_dt"] = KNOT_DT
    r["r_spot_x"], r["r_spot_y"], r["r_spot_z"] = lever_arm(sc)
    if s.model == "spectral" and s.spectral.speed is not None:
        r["T_x"] = s.d_11 * s.spectral.speed  # steady surge = the encounter speed
    ship_ratios(r)
    r["wind_base"] = w.steady
    r["wind_c1"], r["wind_c2"], r["wind_c3"] = w.cosine
    r["wind_omega"] = w.omega
    r["wind_force_scale"], r["wind_torque_scale"] = w.force_scale, w.torque_scale
    r["gust_amplitude"], r["gust_duration"], r["gust_start"] = w.gust_amplitude, w.gust_duration, w.gust_start
    for i, v in enumerate(w.gust_direction):
        r[f"gust_dir_{i}"] = v
    r["turb_every"] = sc.turb_every
    f = sc.faults
    r["fault_t0"], r["fault_thrust_mult"], r["fault_thrust_add"] = f.start, f.thrust_mult, f.thrust_add
    r["fault_torque_mult"] = f.torque_mult
    r["fault_torque_add_1"], r["fault_torque_add_2"], r["fault_torque_add_3"] = f.torque_add
    r["fault_omega"] = f.omega
    r["delay_steps"] = int(round(sc.noise.delay * sc.sim.control_rate_hz))
    r["mission"] = L.MISSIONS[sc.mission.mode]
    r["ideal_outer_loop"] = sc.control.fidelity == "ideal-outer-loop"
    r["z_td"] = sc.mission.z_touchdown
    r["max_tilt"] = math.radians(sc.envelope.max_tilt_deg)
    r["max_distance"] = sc.envelope.max_distance
    r["eff_m"] = r["eff_t"] = 1.0  # the draws of sim.realize multiply them
    a = sc.actuator
    r["act_on"], r["act_sat"] = a.enabled, a.saturate
    lim = sc.control.limits
    lo = (lim.T_m_min, -lim.T_t_max, -math.radians(lim.flap_max_deg), -math.radians(lim.flap_max_deg))
    r["act_tau"], r["act_rate"] = a.time_constant, a.rate_limit
    r["act_lo"], r["act_hi"] = lo, (lim.T_m_max,) + tuple(-v for v in lo[1:])
    if w.model == "aero":
        pack_aero(r, sc)
    return r


def pack_aero(r, sc):
    """The aero wind's fields of a truth record (docs/envelope.md): the true wind as an inertial
    air velocity, the airframe's drag areas and the rotors' hover derivatives at the trim
    thrusts (main rotor m g, tail rotor tau_m(m g) / l_t). The Sec. 5 force wind is off."""
    from shipland.disturbances.wind import KT, air_velocity_of
    from shipland.models import aero
    from shipland.models.helicopter import rotor_torque

    h, a = sc.helicopter, sc.aero
    r["aero_on"] = True
    r["wind_base"] = 0.0
    r["wind_c1"] = r["wind_c2"] = r["wind_c3"] = 0.0
    r["wind_vx"], r["wind_vy"] = air_velocity_of(sc.wind.speed_kt * KT, sc.wind.from_deg)
    r["wind_ramp"] = sc.wind.ramp_s
    r["rho"] = a.rho
    r["cda_x"], r["cda_y"], r["cda_z"] = a.cda
    r["cda_fin"] = a.cda_fin
    r["fin_x"], r["fin_z"] = a.fin_position
    T = h.m * h.g
    Tt = rotor_torque(T, h.C_m, h.D_m) / h.l_t
    r["dT_dw"] = aero.heave_derivative(T, a.rho, a.rotor_radius, a.rotor_speed, a.lift_slope, a.solidity)
    r["k_mu"] = aero.flapback_derivative(T, a.rho, a.rotor_radius, a.rotor_speed, a.lift_slope, a.solidity)
    r["dTt_dv"] = aero.heave_derivative(Tt, a.rho, a.tail_radius, a.tail_speed, a.tail_lift_slope, a.tail_solidity)


def pack_nominal(sc):
    """The nominal record of a scenario: what its controller is designed with."""
    from shipland.models.helicopter import hover_trim

    r = new_record(NOMINAL_DTYPE)
    h, c, mi = sc.helicopter, sc.control, sc.mission
    for name in HELI_FIELDS:
        r[name] = getattr(h, name)
    r["T_s"] = sc.sim.dt * sc.ctrl_every
    r["law"] = L.LAWS[c.law]
    r["ideal_outer_loop"] = c.fidelity == "ideal-outer-loop"
    robust = c.fidelity == "robust"
    r["guard"] = robust
    r["guard_Pi13_min"] = c.guard.Pi13_min_g * h.g
    r["guard_tilt_max"] = math.radians(c.guard.tilt_max_deg)
    r["limits"] = robust
    r["T_m_min"], r["T_m_max"] = c.limits.T_m_min, c.limits.T_m_max
    r["T_t_min"], r["T_t_max"] = -c.limits.T_t_max, c.limits.T_t_max
    r["flap_max"] = math.radians(c.limits.flap_max_deg)
    r["x_d"], r["y_d"], r["z_d"] = c.xi_d
    r["psi_1d"] = c.psi_1d
    # constants of every control step, evaluated once (three C-library calls per step fewer)
    r["tan_guard_tilt"] = math.tan(r["guard_tilt_max"])
    r["sin_psi_1d"], r["cos_psi_1d"] = math.sin(c.psi_1d), math.cos(c.psi_1d)
    r["filter_literal"] = c.filter_reference == "literal"
    r["omega_n"], r["Lambda_f"], r["p_d"] = c.omega_n, c.Lambda, c.observer.p_d
    for i in range(8):
        j = i + 1
        r[f"alpha_{j}"], r[f"beta_{j}"] = c.alpha[i], c.beta[i]
        r[f"ea_{j}"] = c.m[i] / c.n[i]
        r[f"eb_{j}"] = c.p[i] / c.q[i]
        if j % 2 == 1:
            r[f"ec_{j}"] = c.q[i] / c.p[i]
    for i in range(4):
        r[f"varpi_{i + 1}"] = c.varpi[i]
        r[f"k_alpha_{i + 1}"] = c.finite_time.k_alpha[i]
        r[f"k_beta_{i + 1}"] = c.finite_time.k_beta[i]
        r[f"asmc_c_{i + 1}"] = c.adaptive_smc.c[i]
    for j in range(1, 13):
        r[f"lambda_{j}"] = getattr(c.observer, f"lambda_{j}")
    r["ft_gamma"], r["ft_rho"] = c.finite_time.gamma, c.finite_time.rho
    a = c.adaptive_smc
    r["asmc_phi"], r["asmc_gamma_k"], r["asmc_k0"], r["asmc_use_d_hat"] = a.phi, a.gamma_k, a.k0, a.use_d_hat
    r["mission"] = L.MISSIONS[mi.mode]
    r["switch_mode"] = L.SWITCH_HOVER if mi.switch == "hover" else L.SWITCH_TIME
    r["t_switch"] = mi.t_switch
    r["hover_pos_tol"], r["hover_vel_tol"] = mi.hover_position_tol, mi.hover_velocity_tol
    r["hover_att_tol"] = mi.hover_attitude_tol
    r["descent"] = L.DESCENTS[c.descent]
    tr = c.tracking
    r["trk_sink_rate"], r["trk_td_sink_rate"] = tr.sink_rate, tr.touchdown_sink_rate
    r["trk_slow_height"], r["trk_sink_accel"] = tr.slow_height, tr.sink_accel
    r["trk_below_deck"], r["trk_climb_rate"] = tr.below_deck, tr.climb_rate
    r["trk_climb_accel"], r["wo_clearance"] = tr.climb_accel, mi.wave_off_clearance
    r["trk_align_rate"] = math.radians(tr.align_rate_deg_s)
    r["abort_att_lead"] = mi.abort_attitude_lead_s
    r["tan_align_margin"] = math.tan(math.radians(tr.align_margin_deg))
    # the touchdown the mission aims at: its height and limits (the monitor predicts against them)
    r["td_z"], r["td_max_sink"] = mi.z_touchdown, mi.max_sink_rate
    r["td_max_att"] = math.radians(mi.max_attitude_deg)
    r["gust_gate"], r["gust_hold_timeout"] = mi.gust_gate, mi.gust_hold_timeout_s
    r["trk_align_settle"] = tr.align_settle_s
    r["app_speed"], r["app_accel"] = mi.approach_speed, mi.approach_accel
    r["app_replan"] = mi.approach_replan
    r["wo_response"] = mi.wave_off_response_s
    r["trk_alpha_s"], r["trk_alpha_r"] = tr.alpha
    r["trk_beta_s"], r["trk_beta_r"] = tr.beta
    r["trk_align_height"], r["trk_align_yaw"] = tr.align_height, tr.align_yaw
    r["trk_align_margin"] = math.radians(tr.align_margin_deg)
    r["max_deck_inclination"] = math.radians(mi.max_deck_inclination_deg)
    r["abort_horizon"] = mi.abort_horizon_s
    r["hover_dwell"] = mi.hover_dwell_s
    r["hover_timeout"], r["hover_relax"] = mi.hover_timeout_s, mi.hover_relax_factor
    r["hover_fallback"] = L.FALLBACKS[mi.hover_fallback]
    r["wave_off"], r["max_attempts"] = mi.wave_off, mi.max_attempts
    r["decision_height"], r["abort_radius"] = mi.decision_height, mi.abort_radius
    r["abort_sink_rate"] = mi.abort_sink_rate
    r["abort_tilt"], r["abort_attitude"] = math.radians(mi.abort_tilt_deg), math.radians(mi.abort_attitude_deg)
    u_open = np.array(c.open_loop_u, dtype=float)
    if c.law == "open-loop" and not np.any(u_open):
        u_open = hover_trim(r)[0]  # the trim of the nominal model: what the controller knows
    for i in range(4):
        r[f"u_open_{i}"] = u_open[i]
    r["r_spot_x"], r["r_spot_y"], r["r_spot_z"] = lever_arm(sc)
    pack_quiescent(r, sc)
    pack_baselines(r, sc)
    return r


def pack_baselines(r, sc):
    """The baselines' fields of a nominal record: the PID gains per axis (horizontal gains
    on x and y), and with control.law = "lqr" the LQR designed at this moment
    (``control.lqr.pack``: python-control on the nominal hover model)."""
    c = sc.control
    g = c.pid
    for name, (h, v) in (
        ("pos_p", g.position_p),
        ("vel_max", g.velocity_max),
        ("vel_p", g.velocity_p),
        ("vel_i", g.velocity_i),
        ("vel_d", g.velocity_d),
    ):
        r[f"pid_{name}"] = (h, h, v)
    r["pid_att_p"] = g.attitude_p
    r["pid_rate_max"] = tuple(math.radians(v) for v in g.rate_max_deg)
    r["pid_rate_p"], r["pid_rate_i"], r["pid_rate_d"] = g.rate_p, g.rate_i, g.rate_d
    r["pid_vel_d_tau"], r["pid_vel_i_max"] = g.velocity_d_tau, g.velocity_i_max
    r["pid_rate_d_tau"], r["pid_rate_i_max"] = g.rate_d_tau, g.rate_i_max
    if c.law == "lqr":
        from shipland.control.lqr import pack

        pack(r, c.lqr, sc.helicopter)


def pack_quiescent(r, sc):
    """The quiescent-period timing fields of a nominal record (``control.cascade``)."""
    from shipland.control import deck_predictor as dp

    mi, dpr = sc.mission, sc.control.deck_predictor
    r["timing"] = L.TIMINGS[mi.timing]
    r["q_timeout_action"] = L.TIMEOUT_ACTIONS[mi.quiescent_timeout_action]
    r["q_timeout"] = mi.quiescent_timeout_s
    r["q_max_roll"] = math.radians(mi.quiescent_max_roll_deg)
    r["q_max_pitch"] = math.radians(mi.quiescent_max_pitch_deg)
    r["q_max_heave_rate"] = mi.quiescent_max_heave_rate
    r["pred_dt"] = 1.0 / dpr.rate_hz
    r["pred_every"] = max(1, int(round(sc.sim.control_rate_hz / dpr.rate_hz)))
    r["pred_order"] = dpr.order
    r["pred_lambda"] = dpr.forgetting
    r["pred_p0"] = dp.DEFAULT_P0
    r["pred_trace_max"] = dp.default_trace_max(dpr.order, dp.DEFAULT_P0)
    r["pred_warmup"] = max(dpr.order, int(math.ceil(dpr.warmup_s * dpr.rate_hz - 1e-9)))
    r["q_n_window"] = max(1, int(math.ceil(mi.quiescent_window_s * dpr.rate_hz - 1e-9)))
    off, stride, buf, _ = predictor_layout(dpr.order, int(r["q_n_window"]))
    r["pred_offset"], r["pred_stride"], r["pred_buf"] = off, stride, buf


def user_dtype(table):
    """The record dtype of a ``[control.user]`` table (``USER_NONE_DTYPE`` when empty):
    one float64 field per number, an (n,) float64 field per list of numbers."""
    if not table:
        return L.USER_NONE_DTYPE
    return np.dtype([(k, F8, (len(v),)) if isinstance(v, (list, tuple)) else (k, F8) for k, v in table.items()])


def pack_user(table):
    """The user-gains record of a ``[control.user]`` table (a dict of numbers / lists)."""
    r = new_record(user_dtype(table))
    for k, v in (table or {}).items():
        r[k] = v
    return r
