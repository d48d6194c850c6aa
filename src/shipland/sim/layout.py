"""Memory layouts shared by the compiled kernels and the Python side.

* ``PARAM_DTYPE``: the frozen parameter record handed to every kernel as ``p``
  (a numpy structured scalar; fields are read as ``p.m``, ``p.alpha_1``...).
  One record per run, so a batch with parameter dispersion is an array of records.
* Plant state ``x`` (24), measurement ``y`` (30), rotor input ``u`` (4),
  disturbance ``w`` (6), controller state ``c`` and the run summary.
"""

import numpy as np

# --- parameter record -------------------------------------------------------------
_HELI = ["m", "I_x", "I_y", "I_z", "M_a", "L_b", "l_m", "h_m", "l_t", "h_t",
         "C_m", "D_m", "C_t", "D_t", "g"]
_SHIP = ["m_11", "m_22", "m_33", "d_11", "d_22", "d_33", "T_x", "T_y", "T_z",
         "zeta_1", "zeta_2", "zeta_3", "vartheta_1", "vartheta_2", "vartheta_3",
         "varrho_1", "varrho_2", "varrho_3",
         "d_t1", "d_t2", "d_t3", "d_s1", "d_s2", "d_s3", "dship_omega"] + [
    f"dship_phase_{i}" for i in range(1, 7)]
_WIND = ["wind_base", "wind_c1", "wind_c2", "wind_c3", "wind_omega", "wind_force_scale",
         "wind_torque_scale", "gust_amplitude", "gust_duration", "gust_start"] + [
    f"gust_dir_{i}" for i in range(6)] + ["turb_rate"]
_CTRL = (["law", "ideal_outer_loop", "guard", "guard_Pi13_min", "guard_tilt_max",
          "limits", "T_m_min", "T_m_max", "T_t_min", "T_t_max", "flap_max",
          "x_d", "y_d", "z_d", "psi_1d", "filter_literal", "omega_n", "Lambda_f", "p_d",
          "tan_guard_tilt", "sin_psi_1d", "cos_psi_1d"]  # the last three: derived, per run
         + [f"alpha_{i}" for i in range(1, 9)] + [f"beta_{i}" for i in range(1, 9)]
         + [f"ea_{i}" for i in range(1, 9)] + [f"eb_{i}" for i in range(1, 9)]
         + [f"ec_{i}" for i in (1, 3, 5, 7)] + [f"varpi_{i}" for i in range(1, 5)]
         + [f"lambda_{i}" for i in range(1, 13)]
         + [f"k_alpha_{i}" for i in range(1, 5)] + [f"k_beta_{i}" for i in range(1, 5)]
         + ["ft_gamma", "ft_rho", "asmc_c_1", "asmc_c_2", "asmc_c_3", "asmc_c_4",
            "asmc_phi", "asmc_gamma_k", "asmc_k0", "asmc_use_d_hat"])
_MISSION = ["mission", "switch_mode", "t_switch", "hover_pos_tol", "hover_vel_tol",
            "hover_att_tol", "z_td", "max_tilt", "max_distance",
            "fault_t0", "fault_thrust_mult", "fault_thrust_add", "fault_torque_mult",
            "fault_torque_add_1", "fault_torque_add_2", "fault_torque_add_3",
            "fault_omega", "delay_steps", "u_open_0", "u_open_1", "u_open_2", "u_open_3"]

PARAM_FIELDS = _HELI + _SHIP + _WIND + _CTRL + _MISSION
PARAM_DTYPE = np.dtype([(name, np.float64) for name in PARAM_FIELDS])

# --- enumerations stored as floats in the record ------------------------------------
LAW_OPEN_LOOP, LAW_FIXED_TIME, LAW_FINITE_TIME, LAW_ASMC = 0, 1, 2, 3
LAWS = {"open-loop": LAW_OPEN_LOOP, "fixed-time": LAW_FIXED_TIME,
        "finite-time": LAW_FINITE_TIME, "adaptive-smc": LAW_ASMC}
MISSION_APPROACH, MISSION_DESCENT, MISSION_LANDING = 0, 1, 2
MISSIONS = {"approach": MISSION_APPROACH, "descent": MISSION_DESCENT, "landing": MISSION_LANDING}
SWITCH_TIME, SWITCH_HOVER = 0, 1

# --- plant state x (24) ----------------------------------------------------------------
N_X = 24
X_NAMES = ([f"xi_1_{a}" for a in "xyz"] + [f"V_1_{a}" for a in "xyz"]
           + [f"eta_1_{a}" for a in ("phi", "theta", "psi")]
           + [f"Omega_1_{a}" for a in "xyz"]
           + [f"xi_2_{a}" for a in "xyz"] + [f"eta_2_{a}" for a in ("phi", "theta", "psi")]
           + [f"V_2_{a}" for a in "xyz"] + [f"Omega_2_{a}" for a in "xyz"])

# --- measurement y (42) = x (24) + ship body accelerations [V_2_dot, Omega_2_dot] (6)
#     + relative state [xi, V, eta, eta_dot] (12) computed from the (noisy) x -------------
Y_ACC = 24
Y_REL = 30
N_Y = 42
N_U = 4  # rotor inputs [T_m, T_t, a_s, b_s]
N_W = 6  # disturbances [d_f (3, inertial N), d_tau (3, body N m)]

# --- controller state c ---------------------------------------------------------------
C_PHASE = 0          # 0 approach (RPC), 1 descent (RAC), 2 touched down
C_T_SWITCH = 1       # time of the RPC -> RAC switch (nan before)
C_INIT = 2           # 1 once the observers/filter have been initialised
C_Z1 = 3             # observer (11): z1 (3), z2 = d_hat_1 (3)
C_Z2 = 6
C_Z3 = 9             # observer (12): z3 (3), z4 = d_hat_2 (3)
C_Z4 = 12
C_X1 = 15            # command filter (10): X1 (3), X2 (3)
C_X2 = 18
C_Z5 = 21            # RAC observer (31): varsigma_5, varsigma_6 = d_hat_3
C_Z6 = 22
C_Z7 = 23            # RAC observer (32): varsigma_7 (3), varsigma_8 = d_hat_4 (3)
C_Z8 = 26
C_KHAT = 29          # adaptive SMC gains (6: x, y, z, phi, theta, psi) or RAC (4)
C_SAT = 35           # time spent at an actuator limit [s]
# diagnostics written by the controller every control step (logged)
C_ETA_D = 36         # desired attitude eta_1d (3)
C_PI = 39            # Pi_1 (RPC) or [0, 0, Pi_3] (RAC) (3)
C_TAU_G = 42         # tau_gamma (3)
C_S = 45             # sliding variables: outer (3), inner (3)
C_D_HAT_F = 51       # translational disturbance estimate (3): d_hat_1 or [0, 0, d_hat_3]
C_D_HAT_T = 54       # rotational disturbance estimate (3): d_hat_2 or d_hat_4
C_DIAG_END = 57      # end of the logged diagnostic slots
C_X2_DOT = 57        # command-filter derivative hat(eta_ddot_1d) (3), scratch
C_USER = 60          # free space for user controllers
N_C = 96
DIAG_NAMES = (["eta_1d_phi", "eta_1d_theta", "eta_1d_psi", "Pi_x", "Pi_y", "Pi_z",
               "tau_gamma_x", "tau_gamma_y", "tau_gamma_z"]
              + [f"s_{i}" for i in range(6)]
              + ["d_hat_f_x", "d_hat_f_y", "d_hat_f_z", "d_hat_t_x", "d_hat_t_y", "d_hat_t_z"])

# --- run summary ------------------------------------------------------------------------
S_STATUS, S_T_END, S_INFO, S_TD_T, S_TD_X, S_TD_Y, S_TD_VZ = 0, 1, 2, 3, 4, 5, 6
S_TD_PHI, S_TD_THETA, S_TD_PSI, S_T_SWITCH = 7, 8, 9, 10
S_PEAK_TM, S_PEAK_TAU_X, S_PEAK_TAU_Y, S_PEAK_TAU_Z, S_SAT_TIME = 11, 12, 13, 14, 15
N_S = 16

# --- run status -------------------------------------------------------------------------
STATUS_RUNNING, STATUS_TOUCHDOWN, STATUS_COMPLETED, STATUS_DIVERGED = 0, 1, 2, 3
STATUS_LEFT_ENVELOPE, STATUS_TIMEOUT = 4, 5
INFO_DISTANCE = N_X  # S_INFO of left_envelope by distance (else the index of the bad state)
STATUS_NAMES = {STATUS_RUNNING: "running", STATUS_TOUCHDOWN: "touchdown",
                STATUS_COMPLETED: "completed", STATUS_DIVERGED: "diverged",
                STATUS_LEFT_ENVELOPE: "left_envelope", STATUS_TIMEOUT: "timeout"}

# --- logged channels --------------------------------------------------------------------
REL_NAMES = ([f"xi_{a}" for a in "xyz"] + [f"V_{a}" for a in "xyz"]
             + [f"eta_{a}" for a in ("phi", "theta", "psi")]
             + [f"eta_dot_{a}" for a in ("phi", "theta", "psi")])
U_NAMES = ["T_m", "T_t", "a_s", "b_s"]
W_NAMES = ["d_f_x", "d_f_y", "d_f_z", "d_tau_x", "d_tau_y", "d_tau_z"]
TRUE_D_NAMES = ["d_1_x", "d_1_y", "d_1_z", "d_2_x", "d_2_y", "d_2_z"]
LOG_NAMES = (["t", "phase"] + X_NAMES + REL_NAMES + U_NAMES + W_NAMES + TRUE_D_NAMES
             + DIAG_NAMES)
N_LOG = len(LOG_NAMES)
L_T, L_PHASE, L_X = 0, 1, 2
L_REL = L_X + N_X
L_U = L_REL + 12
L_W = L_U + N_U
L_TRUE_D = L_W + N_W
L_DIAG = L_TRUE_D + 6
assert L_DIAG + len(DIAG_NAMES) == N_LOG and C_DIAG_END - C_ETA_D == len(DIAG_NAMES)
