"""Memory layouts shared by the compiled kernels and the Python side.

* Plant state ``x`` (24), measurement ``y`` (42), rotor input ``u`` (4), disturbance
  ``w`` (6), the logged channels and the run summary (arrays of float64).
* ``CONTROL_OUT_DTYPE``: the one record a controller writes and the engine reads (rotor
  inputs, the designed translational input, phase, touchdown arming, saturation, named
  diagnostics). A controller's own state is private to it (docs/controllers.md).
* The parameter records (truth and nominal) are derived from the scenario dataclasses in
  ``shipland.sim.records``.
"""

import numpy as np

# --- enumerations (integers stored in the parameter records) ----------------------------
LAW_OPEN_LOOP, LAW_FIXED_TIME, LAW_FINITE_TIME, LAW_ASMC, LAW_PID, LAW_LQR = 0, 1, 2, 3, 4, 5
LAWS = {
    "open-loop": LAW_OPEN_LOOP,
    "fixed-time": LAW_FIXED_TIME,
    "finite-time": LAW_FINITE_TIME,
    "adaptive-smc": LAW_ASMC,
    "pid": LAW_PID,
    "lqr": LAW_LQR,
}  # pid, lqr: the baselines (control.pid, control.lqr)
MISSION_APPROACH, MISSION_DESCENT, MISSION_LANDING = 0, 1, 2
MISSIONS = {"approach": MISSION_APPROACH, "descent": MISSION_DESCENT, "landing": MISSION_LANDING}
SWITCH_TIME, SWITCH_HOVER = 0, 1
DESCENT_PAPER, DESCENT_TRACKING = 0, 1
DESCENTS = {"paper": DESCENT_PAPER, "tracking": DESCENT_TRACKING}
FALLBACK_RELAX, FALLBACK_WAVE_OFF = 0, 1
FALLBACKS = {"relax": FALLBACK_RELAX, "wave-off": FALLBACK_WAVE_OFF}
# controller output ``phase`` of the built-in mission
PHASE_APPROACH, PHASE_DESCENT, PHASE_WAVE_OFF = 0, 1, 2
PHASE_NAMES = {PHASE_APPROACH: "approach", PHASE_DESCENT: "descent", PHASE_WAVE_OFF: "wave-off"}
TIMING_READY, TIMING_QUIESCENT = 0, 1  # mission.timing: descend when ready / in a deck window
TIMINGS = {"ready": TIMING_READY, "quiescent": TIMING_QUIESCENT}
TIMEOUT_LAND, TIMEOUT_WAVE_OFF = 0, 1  # mission.quiescent_timeout_action
TIMEOUT_ACTIONS = {"land": TIMEOUT_LAND, "wave-off": TIMEOUT_WAVE_OFF}
# why the built-in mission aborted a descent (bits of out.abort_mask and S_ABORTS)
ABORT_RADIUS, ABORT_SINK, ABORT_TILT, ABORT_ATTITUDE, ABORT_DECK = 1, 2, 4, 8, 16
ABORT_NAMES = {
    ABORT_RADIUS: "radius",
    ABORT_SINK: "sink_rate",
    ABORT_TILT: "tilt",
    ABORT_ATTITUDE: "attitude",
    ABORT_DECK: "deck_inclination",
}

# --- plant state x (28) = helicopter (12) + ship (12) + actuator outputs (4) -----------------
N_BODY = 24  # helicopter and ship: the part of x that is measured
X_ACT = 24  # actuator outputs [T_m, T_t, a_s, b_s] (the rotor inputs the rotors see)
N_X = 28
X_NAMES = (
    [f"xi_1_{a}" for a in "xyz"]
    + [f"V_1_{a}" for a in "xyz"]
    + [f"eta_1_{a}" for a in ("phi", "theta", "psi")]
    + [f"Omega_1_{a}" for a in "xyz"]
    + [f"xi_2_{a}" for a in "xyz"]
    + [f"eta_2_{a}" for a in ("phi", "theta", "psi")]
    + [f"V_2_{a}" for a in "xyz"]
    + [f"Omega_2_{a}" for a in "xyz"]
    + ["act_T_m", "act_T_t", "act_a_s", "act_b_s"]
)

# --- measurement y (42) = x[:24] + ship body accelerations [V_2_dot, Omega_2_dot] (6)
#     + relative state [xi, V, eta, eta_dot] (12) computed from the (noisy) x -------------
Y_ACC = 24
Y_REL = 30
N_Y = 42
N_U = 4  # rotor inputs [T_m, T_t, a_s, b_s]
N_W = 6  # disturbances [d_f (3, inertial N), d_tau (3, body N m)] (logged)
# exogenous input w of the plant at an RK4 stage time (``sim.kernel.plant.exogenous3``):
# the disturbance force and torque, then the ship's wave accelerations (heave, roll, pitch:
# the paper's sinusoids of Eq. 6 or the spectral ship's zeta_ddot, phi_ddot, theta_ddot),
# then the air velocity at the helicopter (inertial, m/s; wind.model = "aero", zeros otherwise)
W_DF, W_DTAU, W_WAVE, W_AIR = 0, 3, 6, 9
N_EXO = 12
N_C = 96  # float64 slots of a controller's private state (zero at the start of a run); the
# built-in mission with mission.timing = "quiescent" gets more (its deck-motion predictor,
# control.quiescent.builtin_state_size)

# --- the controller's declared output --------------------------------------------------
CONTROL_OUT_DTYPE = np.dtype(
    [
        ("u", np.float64, (4,)),  # rotor inputs [T_m (N), T_t (N), a_s (rad), b_s (rad)]
        ("Pi_1", np.float64, (3,)),  # designed translational acceleration [m/s^2, inertial]
        ("phase", np.int64),  # mission phase (built-in: 0 approach, 1 descent)
        ("touchdown_armed", np.bool_),  # touchdown is detected only while armed
        ("saturated", np.bool_),  # this sample's inputs were clipped to a limit
        ("attempts", np.int64),  # descents started so far
        ("wave_offs", np.int64),  # descents aborted (go-around)
        ("t_hover", np.float64),  # time spent holding the hover point [s]
        ("holding", np.bool_),  # waiting for a landing window (adds to the wait time)
        ("abort_mask", np.int64),  # why descents were aborted so far (OR of ABORT_* bits)
        ("eta_1d", np.float64, (3,)),  # attitude reference tracked [rad] (diagnostic)
        ("s", np.float64, (6,)),  # sliding variables, outer (3) and inner (3) (diagnostic)
        ("d_hat_f", np.float64, (3,)),  # translational disturbance estimate [m/s^2] (diagnostic)
        ("d_hat_t", np.float64, (3,)),  # rotational disturbance estimate [rad/s^2] (diagnostic)
    ]
)
#: logged diagnostics: the output's diagnostic fields, then tau_gamma of the applied inputs
OUT_DIAG_FIELDS = ("eta_1d", "Pi_1", "s", "d_hat_f", "d_hat_t")
DIAG_NAMES = (
    ["eta_1d_phi", "eta_1d_theta", "eta_1d_psi", "Pi_x", "Pi_y", "Pi_z", "tau_gamma_x", "tau_gamma_y", "tau_gamma_z"]
    + [f"s_{i}" for i in range(6)]
    + ["d_hat_f_x", "d_hat_f_y", "d_hat_f_z", "d_hat_t_x", "d_hat_t_y", "d_hat_t_z"]
)

#: the user-gains record a controller without ``[control.user]`` keys receives
USER_NONE_DTYPE = np.dtype([("none", np.float64)])


def new_control_out():
    """A 1-element record array of the controller output at its start-of-run values
    (touchdown armed); ``new_control_out()[0]`` is the record (``out.u`` in Python too)."""
    out = np.zeros(1, dtype=CONTROL_OUT_DTYPE).view(np.recarray)
    out[0].touchdown_armed = True
    return out


# --- run summary ------------------------------------------------------------------------
S_STATUS, S_T_END, S_INFO, S_TD_T, S_TD_X, S_TD_Y, S_TD_VZ = 0, 1, 2, 3, 4, 5, 6
S_TD_PHI, S_TD_THETA, S_TD_PSI, S_T_SWITCH = 7, 8, 9, 10
S_PEAK_TM, S_PEAK_TAU_X, S_PEAK_TAU_Y, S_PEAK_TAU_Z, S_SAT_TIME = 11, 12, 13, 14, 15
S_ATTEMPTS, S_WAVE_OFFS, S_T_HOVER, S_PEAK_TILT = 16, 17, 18, 19
# deck roll, pitch [rad] and the landing spot's vertical velocity [m/s] at touchdown; the
# time the controller held for a landing window (out.holding) [s]
S_TD_DECK_PHI, S_TD_DECK_THETA, S_TD_DECK_VZ, S_WAIT = 20, 21, 22, 23
# forensics (docs/montecarlo.md "Crash causes"): the controller's phase at touchdown (out.phase;
# NaN without one), the lowest true relative height during a wave-off [m] (NaN without one),
# and the wave-off triggers of the run (the OR of out.abort_mask: ABORT_* bits; 0 without)
S_TD_PHASE, S_WO_MIN_Z, S_ABORTS = 24, 25, 26
# control margins (docs/envelope.md): the peak commanded flapping max(|a_s|, |b_s|) [rad] and
# the peak commanded |tail-rotor thrust| [N] (the yaw authority against the weathercock)
S_PEAK_FLAP, S_PEAK_TT = 27, 28
N_S = 29
SUMMARY_NAMES = (
    "status_code",
    "t_end",
    "info",
    "td_time",
    "td_x",
    "td_y",
    "td_vz",
    "td_phi",
    "td_theta",
    "td_psi",
    "t_switch",
    "peak_T_m",
    "peak_tau_x",
    "peak_tau_y",
    "peak_tau_z",
    "saturated_time",
    "attempts",
    "wave_offs",
    "t_hover",
    "peak_tilt",
    "td_deck_phi",
    "td_deck_theta",
    "td_deck_vz",
    "wait_time",
    "td_phase",
    "wave_off_min_z",
    "abort_causes",
    "peak_flap",
    "peak_T_t",
)
assert len(SUMMARY_NAMES) == N_S

# --- events of a plant step (``sim.kernel.loop.advance``); the run loop decides the status
EVENT_NONE, EVENT_END, EVENT_TOUCHDOWN, EVENT_DIVERGED, EVENT_LEFT_ENVELOPE = 0, 1, 2, 3, 4
EVENT_NAMES = {
    EVENT_NONE: "none",
    EVENT_END: "end",
    EVENT_TOUCHDOWN: "touchdown",
    EVENT_DIVERGED: "diverged",
    EVENT_LEFT_ENVELOPE: "left_envelope",
}

# --- run status -------------------------------------------------------------------------
STATUS_RUNNING, STATUS_TOUCHDOWN, STATUS_COMPLETED, STATUS_DIVERGED = 0, 1, 2, 3
STATUS_LEFT_ENVELOPE, STATUS_TIMEOUT, STATUS_WAVED_OFF = 4, 5, 6
INFO_DISTANCE = N_X  # S_INFO of left_envelope by distance (else the index of the bad state)
STATUS_NAMES = {
    STATUS_RUNNING: "running",
    STATUS_TOUCHDOWN: "touchdown",
    STATUS_COMPLETED: "completed",
    STATUS_DIVERGED: "diverged",
    STATUS_LEFT_ENVELOPE: "left_envelope",
    STATUS_TIMEOUT: "timeout",
    STATUS_WAVED_OFF: "waved_off",
}

# --- logged channels --------------------------------------------------------------------
REL_NAMES = (
    [f"xi_{a}" for a in "xyz"]
    + [f"V_{a}" for a in "xyz"]
    + [f"eta_{a}" for a in ("phi", "theta", "psi")]
    + [f"eta_dot_{a}" for a in ("phi", "theta", "psi")]
)
U_NAMES = ["T_m", "T_t", "a_s", "b_s"]
W_NAMES = ["d_f_x", "d_f_y", "d_f_z", "d_tau_x", "d_tau_y", "d_tau_z"]
TRUE_D_NAMES = ["d_1_x", "d_1_y", "d_1_z", "d_2_x", "d_2_y", "d_2_z"]
LOG_NAMES = ["t", "phase"] + X_NAMES + REL_NAMES + U_NAMES + W_NAMES + TRUE_D_NAMES + DIAG_NAMES
N_LOG = len(LOG_NAMES)
L_T, L_PHASE, L_X = 0, 1, 2
L_REL = L_X + N_X
L_U = L_REL + 12
L_W = L_U + N_U
L_TRUE_D = L_W + N_W
L_DIAG = L_TRUE_D + 6
assert L_DIAG + len(DIAG_NAMES) == N_LOG
