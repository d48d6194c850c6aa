"""The control laws of the built-in controller: RPC (Sec. 4.1) and RAC (Sec. 4.2).

The mission that flies them (approach, descent, wave-off, the monitor and the gates) is
``control.mission``; the engine calls its ``builtin_control`` (the controller contract,
docs/controllers.md). Each law here is one step of the cascade at the sample period
``p.T_s``:

* :func:`rpc_step` (Eqs. 8-24): the position loop on a deck-relative reference, with the
  observers (11), (12) and the command filter (10): the **position law** of the mission's
  dispatch (``mission.position_law``, with the signature every position law shares);
* :func:`rac_step` (Eqs. 29-38): the paper's descent (altitude and relative attitude);
* :func:`open_loop_step`: constant rotor inputs.

The sliding law inside them (fixed-time NTSM, finite-time, adaptive SMC) is chosen by
``p.law``; the cascade (observers, command filter, thrust/attitude extraction,
allocation) is shared, so every law sees the same plant and disturbances.
"""

import numba

from shipland.control.command_filter import command_filter_step
from shipland.control.ntsm import (
    LawTerms,
    NTSMGains,
    Surface,
    adaptive_smc,
    adaptive_smc_k_dot,
    finite_time,
    ntsm_input3,
    ntsm_terms3,
    ntsm_terms3x2,
)
from shipland.control.observers import ftdo_scalar_step, ftdo_vector_step
from shipland.control.thrust import apply_limits, clamp, thrust_attitude, thrust_guard  # noqa: F401 (API)
from shipland.core.jit import FAST, INLINE
from shipland.core.layout import LAW_FINITE_TIME, LAW_FIXED_TIME, Y_ACC, Y_REL
from shipland.core.switches import COMPARATORS
from shipland.core.vmath import cos3
from shipland.models.helicopter import allocate, tau_gamma_of
from shipland.models.relative import ship_inertial_acceleration
from shipland.models.rotations import R_r, R_r_dot, R_r_inv, R_t, cross, matvec

# --- the laws' slots of the private state c (0-35 and 45; the mission's: control.mission) --
C_INIT = 0  # 1 once the observers/filter have been initialised (set by the mission)
C_Z1 = 1  # observer (11): z1 (3), z2 = d_hat_1 (3)
C_Z2 = 4
C_Z3 = 7  # observer (12): z3 (3), z4 = d_hat_2 (3)
C_Z4 = 10
C_X1 = 13  # command filter (10): X1 (3), X2 (3), X2_dot = hat(eta_ddot_1d) (3)
C_X2 = 16
C_X2_DOT = 19
C_Z5 = 22  # RAC observer (31): varsigma_5, varsigma_6 = d_hat_3
C_Z6 = 23
C_Z7 = 24  # RAC observer (32): varsigma_7 (3), varsigma_8 = d_hat_4 (3)
C_Z8 = 27
C_KHAT = 30  # adaptive SMC gains (6: x, y, z, phi, theta, psi)
C_RPC_RESTART = 45  # 1: RPC's filter and observer rates restart from the measurement (the
# mission sets it when RPC takes over from RAC)

GROUP_POSITION, GROUP_ATTITUDE, GROUP_ALTITUDE, GROUP_REL_ATTITUDE, GROUP_TRACK = 0, 1, 2, 3, 4


@numba.njit(**INLINE)
def group_gains(group, p):
    """The fixed-time gains (NTSMGains) and the comparators' (k_alpha, k_beta, c_lin) of a
    channel group: RPC position 1/2, RPC attitude 3/4, RAC altitude 5/6, RAC attitude 7/8."""
    if group == GROUP_POSITION:
        return (
            NTSMGains(p.alpha_1, p.beta_1, p.alpha_2, p.beta_2, p.ea_1, p.eb_1, p.ec_1, p.ea_2, p.eb_2, p.varpi_1),
            (p.k_alpha_1, p.k_beta_1, p.asmc_c_1),
        )
    if group == GROUP_ATTITUDE:
        return (
            NTSMGains(p.alpha_3, p.beta_3, p.alpha_4, p.beta_4, p.ea_3, p.eb_3, p.ec_3, p.ea_4, p.eb_4, p.varpi_2),
            (p.k_alpha_2, p.k_beta_2, p.asmc_c_2),
        )
    if group == GROUP_TRACK:  # the tracking descent's position loop (exponents of 1/2)
        return (
            NTSMGains(
                p.trk_alpha_s,
                p.trk_beta_s,
                p.trk_alpha_r,
                p.trk_beta_r,
                p.ea_1,
                p.eb_1,
                p.ec_1,
                p.ea_2,
                p.eb_2,
                p.varpi_1,
            ),
            (p.k_alpha_1, p.k_beta_1, p.asmc_c_1),
        )
    if group == GROUP_ALTITUDE:
        return (
            NTSMGains(p.alpha_5, p.beta_5, p.alpha_6, p.beta_6, p.ea_5, p.eb_5, p.ec_5, p.ea_6, p.eb_6, p.varpi_3),
            (p.k_alpha_3, p.k_beta_3, p.asmc_c_3),
        )
    return (
        NTSMGains(p.alpha_7, p.beta_7, p.alpha_8, p.beta_8, p.ea_7, p.eb_7, p.ec_7, p.ea_8, p.eb_8, p.varpi_4),
        (p.k_alpha_4, p.k_beta_4, p.asmc_c_4),
    )


@numba.njit(**FAST)
def comparator_law(group, e, v, F, d_hat, k_hat, p):
    """One channel of a comparator law (finite-time or adaptive SMC, ``p.law``); returns
    (Pi, s, k_hat_new). ``k_hat`` is the channel's adaptive gain (adaptive SMC only)."""
    k_al, k_be, c_lin = group_gains(group, p)[1]
    if p.law == LAW_FINITE_TIME:
        Pi, s = finite_time(e, v, F, d_hat, k_al, k_be, p.ft_gamma, p.ft_rho)
        return Pi, s, k_hat
    d_ff = d_hat if p.asmc_use_d_hat else 0.0
    Pi, s = adaptive_smc(e, v, F, d_ff, c_lin, k_hat, p.asmc_phi)
    return Pi, s, k_hat + p.T_s * adaptive_smc_k_dot(s, p.asmc_gamma_k)


@numba.njit(**INLINE)
def vec3(a, i):
    """(a[i], a[i+1], a[i+2]): a 3-vector of an array as a value (no view, no refcount)."""
    return a[i], a[i + 1], a[i + 2]


@numba.njit(**INLINE)
def put3(a, i, v):
    """a[i:i+3] = v."""
    a[i] = v[0]
    a[i + 1] = v[1]
    a[i + 2] = v[2]


@numba.njit(**INLINE)
def set3(a, v):
    """a[0:3] = v (a 3-element field of the output record)."""
    a[0] = v[0]
    a[1] = v[1]
    a[2] = v[2]


@numba.njit(**INLINE)
def _no_terms():
    """The law terms of a comparator law: none (zeros typed like the fixed-time terms)."""
    z = Surface(0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    return LawTerms((z, z, z), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0))


@numba.njit(**INLINE)
def law_terms3x2(group, e, v, group2, e2, v2, p):
    """The state-dependent terms of two loops' fixed-time laws, computed together so that
    their SIMD calls overlap (``ntsm_terms3x2``); placeholders for a comparator law."""
    if not COMPARATORS or p.law == LAW_FIXED_TIME:
        return ntsm_terms3x2(e, v, group_gains(group, p)[0], e2, v2, group_gains(group2, p)[0])
    return _no_terms(), _no_terms()


@numba.njit(**INLINE)
def law_terms3(group, e, v, p):
    """The state-dependent terms of one loop's fixed-time law (see :func:`law_terms3x2`)."""
    if not COMPARATORS or p.law == LAW_FIXED_TIME:
        return ntsm_terms3(e, v, group_gains(group, p)[0])
    return _no_terms()


@numba.njit(**INLINE)
def law3(group, e, v, F, d_hat, k_hat, terms, p):
    """The loop's law on its three channels (3-tuples); returns (Pi, s, k_hat_new).

    The fixed-time law takes its terms from :func:`law_terms3x2`; the comparators work per
    channel. Pure: the caller stores s and k_hat (numba 0.68 can drop array stores made
    inside a function inlined into an inlined function).
    """
    if not COMPARATORS or p.law == LAW_FIXED_TIME:
        Pi, s = ntsm_input3(v, F, d_hat, terms, group_gains(group, p)[0])
        return Pi, s, k_hat
    r0 = comparator_law(group, e[0], v[0], F[0], d_hat[0], k_hat[0], p)
    r1 = comparator_law(group, e[1], v[1], F[1], d_hat[1], k_hat[1], p)
    r2 = comparator_law(group, e[2], v[2], F[2], d_hat[2], k_hat[2], p)
    return (r0[0], r1[0], r2[0]), (r0[1], r1[1], r2[1]), (r0[2], r1[2], r2[2])


@numba.njit(**INLINE)
def attitude_terms(eta, Omega, p):
    """(R_r(eta), eta_dot, R_r_dot Omega - R_r I^-1 (Omega x I Omega)): common part of F2, F4."""
    W = R_r(eta)
    eta_dot = matvec(W, Omega)
    a = matvec(R_r_dot(eta, eta_dot), Omega)
    # DEVIATION: (7), (9), (30) print -Omega_1 x Omega_1 and -R_r1 S(Omega_1) Omega_1, both
    # identically zero; the gyroscopic term of (3) is -R_r1 I^-1 (Omega_1 x I Omega_1).
    # Test: tests/paper/test_claims_section5.py::test_observer_convergence_within_corrected_T0
    # (d_hat_2 matches the true d_2 only if F2 carries this term).
    g = cross(Omega, (p.I_x * Omega[0], p.I_y * Omega[1], p.I_z * Omega[2]))
    b = matvec(W, (g[0] / p.I_x, g[1] / p.I_y, g[2] / p.I_z))
    return W, eta_dot, (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@numba.njit(**INLINE)
def torque_from_Pi(Pi, eta, p):
    """tau_gamma = I R_r^-1 Pi  (Sec. 4.1 after Eq. 23, Sec. 4.2)."""
    o = matvec(R_r_inv(eta), Pi)
    return p.I_x * o[0], p.I_y * o[1], p.I_z * o[2]


@numba.njit(**INLINE)
def Pi_from_torque(tau, W, p):
    """Pi = R_r I^-1 tau_gamma (the realised attitude input, used by the observers)."""
    return matvec(W, (tau[0] / p.I_x, tau[1] / p.I_y, tau[2] / p.I_z))


@numba.njit(**FAST)
def rpc_step(t, c, y, p, out, r, r_dot, r_ddot, pos_group, psi_d, att_w):
    """Relative position control (Eqs. 8-24) with observers (11), (12) and filter (10),
    on the deck-relative reference r(t) (3-tuples r, r_dot, r_ddot; the paper's approach:
    r = xi_d constant) with the position gains of ``pos_group``, the yaw command ``psi_d``
    (the paper: psi_1d) and the weight ``att_w`` in [0, 1] with which the roll and pitch
    commands of Eq. (20) are brought within a margin of the measured deck roll and pitch
    (the paper: 0, Eq. (20) unchanged).

    The error is e = xi - r, its rate v = V - r_dot, so Eq. (8) reads
    e_ddot = F1 - r_ddot + Pi1 + d1: the reference acceleration is a known term of F1.
    """
    # 3-vectors are read from y and c as values (vec3) and stored back (put3): an array
    # slice would cost two atomic reference-count updates per use in the step loop.
    h = p.T_s
    a2 = ship_inertial_acceleration(y, y, 12, Y_ACC, (p.r_spot_x, p.r_spot_y, p.r_spot_z))
    eta1 = vec3(y, 6)
    Om1 = vec3(y, 9)
    # outer loop, Eq. (8): dxi_ddot = F1 + Pi1 + d1
    e = (y[Y_REL] - r[0], y[Y_REL + 1] - r[1], y[Y_REL + 2] - r[2])
    v = (y[Y_REL + 3] - r_dot[0], y[Y_REL + 4] - r_dot[1], y[Y_REL + 5] - r_dot[2])
    F1 = (-a2[0] - r_ddot[0], -a2[1] - r_ddot[1], -p.g - a2[2] - r_ddot[2])  # Eq. (8)
    init = c[C_INIT] == 0.0 or c[C_RPC_RESTART] != 0.0
    c[C_RPC_RESTART] = 0.0
    X1_k = vec3(c, C_X1)
    X2_k = (0.0, 0.0, 0.0) if init else vec3(c, C_X2)  # X2(0) = 0
    W, eta1_dot, Fa = attitude_terms(eta1, Om1, p)
    meas2 = (eta1_dot[0] - X2_k[0], eta1_dot[1] - X2_k[1], eta1_dot[2] - X2_k[2])
    # With the "filtered" reference the inner-loop errors are known now (the filter output
    # of the last sample), so both loops' law terms are computed together; the "literal"
    # reference eta_d, and X1(0) = eta_d(0), need the outer law first.
    paired = not p.filter_literal and not init
    e2 = (eta1[0] - X1_k[0], eta1[1] - X1_k[1], eta1[2] - X1_k[2])
    if paired:
        T1, T2 = law_terms3x2(pos_group, e, v, GROUP_ATTITUDE, e2, meas2, p)
    else:
        T1 = law_terms3(pos_group, e, v, p)
        T2 = T1  # computed below, after eta_d
    Pi1, s1, k1 = law3(pos_group, e, v, F1, vec3(c, C_Z2), vec3(c, C_KHAT), T1, p)
    put3(c, C_KHAT, k1)
    if p.guard:
        Pi1 = thrust_guard(Pi1, p)
    T_m, eta_d = thrust_attitude(Pi1, psi_d, att_w, y, p)
    # command filter, Eq. (10); its pre-step output is the reference of this sample
    if init:
        X1_k = eta_d  # X1(0) = eta_1d(0)
    X1_n, X2_n, X2_dot = command_filter_step(X1_k, X2_k, eta_d, p.omega_n, p.Lambda_f, h)
    put3(c, C_X1, X1_n)
    put3(c, C_X2, X2_n)
    put3(c, C_X2_DOT, X2_dot)
    ref = eta_d if p.filter_literal else X1_k
    if not paired:
        e2 = (eta1[0] - ref[0], eta1[1] - ref[1], eta1[2] - ref[2])
        T2 = law_terms3(GROUP_ATTITUDE, e2, meas2, p)
    # inner loop, Eq. (9): deta_ddot = F2 + Pi2 + d2
    # DEVIATION: (9) prints -eta_ddot_1d (unknown) in F2; the command-filter estimate
    # hat(eta_ddot_1d) = X2_dot is meant (d2 = ... - eta_ddot_1d + hat(eta_ddot_1d)). Same test.
    F2 = (Fa[0] - X2_dot[0], Fa[1] - X2_dot[1], Fa[2] - X2_dot[2])  # Eq. (9): F2 has -hat(eta_ddot_1d)
    Pi2, s2, k2 = law3(GROUP_ATTITUDE, e2, meas2, F2, vec3(c, C_Z4), vec3(c, C_KHAT + 3), T2, p)
    put3(c, C_KHAT + 3, k2)
    u = out.u
    allocate(T_m, torque_from_Pi(Pi2, eta1, p), p, u)
    out.saturated = apply_limits(u, p)
    # observers (11), (12) with the realised inputs
    if p.ideal_outer_loop:
        thrust = Pi1
    else:
        R1 = R_t(eta1)
        thrust = (u[0] / p.m * R1[0][2], u[0] / p.m * R1[1][2], u[0] / p.m * R1[2][2])
    known1 = (F1[0] + thrust[0], F1[1] + thrust[1], F1[2] + thrust[2])
    if init:
        put3(c, C_Z1, v)
        put3(c, C_Z3, meas2)
    Pi2_real = Pi_from_torque(tau_gamma_of(u, p), W, p)
    known2 = (F2[0] + Pi2_real[0], F2[1] + Pi2_real[1], F2[2] + Pi2_real[2])
    z1, z2 = ftdo_vector_step(
        vec3(c, C_Z1), vec3(c, C_Z2), v, known1, p.lambda_1, p.lambda_2, p.lambda_3, p.p_d, h
    )  # Eq. (11)
    z3, z4 = ftdo_vector_step(
        vec3(c, C_Z3), vec3(c, C_Z4), meas2, known2, p.lambda_4, p.lambda_5, p.lambda_6, p.p_d, h
    )  # Eq. (12)
    put3(c, C_Z1, z1)
    put3(c, C_Z2, z2)
    put3(c, C_Z3, z3)
    put3(c, C_Z4, z4)
    set3(out.eta_1d, ref)  # the reference tracked (X1 if "filtered"), not eta_d
    set3(out.Pi_1, Pi1)
    for i in range(3):
        out.s[i] = s1[i]
        out.s[3 + i] = s2[i]
    set3(out.d_hat_f, z2)
    set3(out.d_hat_t, z4)


@numba.njit(**FAST)
def rac_step(t, c, y, p, out):
    """Relative attitude-altitude control (Eqs. 29-38) with observers (31), (32)."""
    h = p.T_s
    a2 = ship_inertial_acceleration(y, y, 12, Y_ACC, (p.r_spot_x, p.r_spot_y, p.r_spot_z))
    eta1, Om1 = vec3(y, 6), vec3(y, 9)
    eta2, Om2 = vec3(y, 15), vec3(y, 21)
    init = c[C_INIT] == 0.0
    # altitude, Eq. (29): dz_ddot = F3 + Pi3 + d3
    F3 = -p.g - a2[2]  # Eq. (29)
    if init:
        c[C_Z5] = y[Y_REL + 5]
    # the altitude channel (lane 0) and the relative attitude: law terms computed together
    z3, vz3 = (y[Y_REL + 2], 0.0, 0.0), (y[Y_REL + 5], 0.0, 0.0)
    rel_eta, rel_eta_dot = vec3(y, Y_REL + 6), vec3(y, Y_REL + 9)
    T3, T4 = law_terms3x2(GROUP_ALTITUDE, z3, vz3, GROUP_REL_ATTITUDE, rel_eta, rel_eta_dot, p)
    P3, s3, k3 = law3(GROUP_ALTITUDE, z3, vz3, (F3, 0.0, 0.0), (c[C_Z6], 0.0, 0.0), (c[C_KHAT + 2], 0.0, 0.0), T3, p)
    Pi3 = P3[0]
    c[C_KHAT + 2] = k3[0]
    c1 = cos3(eta1[0], eta1[1], eta1[2])  # the same SIMD call as R_r(eta1)'s
    ctc = c1[0] * c1[1]
    T_m = p.m * Pi3 / ctc  # Sec. 4.2: T_m = m Pi3 / (c_theta1 c_phi1)
    # relative attitude, Eq. (30): deta_ddot = F4 + Pi4 + d4
    W1, eta1_dot, Fa = attitude_terms(eta1, Om1, p)
    W2 = R_r(eta2)
    eta2_dot = matvec(W2, Om2)
    r1 = matvec(R_r_dot(eta2, eta2_dot), Om2)
    r2 = matvec(W2, vec3(y, Y_ACC + 3))
    F4 = (Fa[0] - r1[0] - r2[0], Fa[1] - r1[1] - r2[1], Fa[2] - r1[2] - r2[2])  # Eq. (30)
    if init:
        put3(c, C_Z7, rel_eta_dot)
    Pi4, s4, k4 = law3(GROUP_REL_ATTITUDE, rel_eta, rel_eta_dot, F4, vec3(c, C_Z8), vec3(c, C_KHAT + 3), T4, p)
    put3(c, C_KHAT + 3, k4)
    u = out.u
    allocate(T_m, torque_from_Pi(Pi4, eta1, p), p, u)
    out.saturated = apply_limits(u, p)
    # observers (31), (32) with the realised inputs
    c[C_Z5], c[C_Z6] = ftdo_scalar_step(
        c[C_Z5], c[C_Z6], y[Y_REL + 5], F3 + u[0] / p.m * ctc, p.lambda_7, p.lambda_8, p.lambda_9, p.p_d, h
    )  # Eq. (31)
    Pi4_real = Pi_from_torque(tau_gamma_of(u, p), W1, p)
    known = (F4[0] + Pi4_real[0], F4[1] + Pi4_real[1], F4[2] + Pi4_real[2])
    z7, z8 = ftdo_vector_step(
        vec3(c, C_Z7), vec3(c, C_Z8), rel_eta_dot, known, p.lambda_10, p.lambda_11, p.lambda_12, p.p_d, h
    )  # Eq. (32)
    put3(c, C_Z7, z7)
    put3(c, C_Z8, z8)
    set3(out.eta_1d, eta2)
    set3(out.Pi_1, (0.0, 0.0, Pi3))
    out.s[2] = s3[0]
    for i in range(3):
        out.s[3 + i] = s4[i]
    set3(out.d_hat_f, (0.0, 0.0, c[C_Z6]))
    set3(out.d_hat_t, z8)


@numba.njit(**FAST)
def open_loop_step(t, c, y, p, out):
    """Constant rotor inputs u_open (the hover trim by default; scenario hover-open-loop)."""
    out.u[0] = p.u_open_0
    out.u[1] = p.u_open_1
    out.u[2] = p.u_open_2
    out.u[3] = p.u_open_3
