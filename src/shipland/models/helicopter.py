"""Helicopter truth plant (Eq. 3), control model (Eq. 4) and control allocation.

The truth plant feeds the rotor inputs u = [T_m, T_t, a_s, b_s] through the full
main/tail-rotor force and torque model with flapping (Eq. 3). Controllers only
know the control model (Eq. 4): thrust T_m along body z and the torque
tau_gamma = A_tau M + tau_B, M = [T_t, a_s, b_s]. The difference between the two
is f_Delta (Eq. 185) and tau_Delta (Eq. 190), which the observers must absorb.

Units: N, N m, rad, kg, m. Frames: f is in the body frame F_q, d_f is inertial,
tau and d_tau are body-frame (docs/frames.md).
"""

import numba

from shipland.core.jit import INLINE
import numpy as np

from shipland.models.rotations import R_r, R_t, cross, matvec
from shipland.core.vmath import cos3, sin3


@numba.njit(**INLINE)
def rotor_torque(T, C, D):
    """Rotor reaction torque tau_i = C_i |T_i|^1.5 + D_i  [Eq. 3]."""
    a = abs(T)
    return C * a * np.sqrt(a) + D  # Eq. (3): |T|^1.5 = |T| sqrt|T|


@numba.njit(**INLINE)
def flapping_trig(a_s, b_s):
    """(sin a_s, cos a_s, sin b_s, cos b_s) of the flapping angles (two SIMD calls)."""
    s = sin3(a_s, b_s, 0.0)
    c = cos3(a_s, b_s, 0.0)
    return s[0], c[0], s[1], c[1]


@numba.njit(**INLINE)
def rotor_wrench(u, p):
    """Full rotor force f (body) and torque tau (body) of Eq. (3): returns (f, tau) tuples."""
    T_m, T_t, a_s, b_s = u[0], u[1], u[2], u[3]
    sa, ca, sb, cb = flapping_trig(a_s, b_s)
    tau_m = rotor_torque(T_m, p.C_m, p.D_m)
    tau_t = rotor_torque(T_t, p.C_t, p.D_t)
    f = (
        T_m * sa,  # Eq. (3)
        -T_m * sb + T_t,
        T_m * ca * cb,
    )
    tau = (
        T_m * p.h_m * sb + p.L_b * b_s + T_t * p.h_t + tau_m * sa,  # Eq. (3)
        T_m * p.l_m + T_m * p.h_m * sa + p.M_a * a_s + tau_t - tau_m * sb,
        -T_m * p.l_m * sb - T_t * p.l_t + tau_m * ca * cb,
    )
    return f, tau


@numba.njit(**INLINE)
def A_tau_tau_B(T_m, p):
    """Allocation matrix A_tau(T_m) and offset tau_B(T_m) of the control model [Eq. 4]."""
    tau_m = rotor_torque(T_m, p.C_m, p.D_m)
    A = (
        (p.h_t, tau_m, T_m * p.h_m + p.L_b),  # Eq. (4)
        (0.0, T_m * p.h_m + p.M_a, -tau_m),
        (-p.l_t, 0.0, -T_m * p.l_m),
    )
    tau_B = (0.0, T_m * p.l_m, tau_m)  # Eq. (4)
    return A, tau_B


@numba.njit(**INLINE)
def solve3(A, b):
    """A^-1 b for a 3x3 system (tuple rows) by Cramer's rule."""
    c00 = A[1][1] * A[2][2] - A[1][2] * A[2][1]
    c01 = A[1][2] * A[2][0] - A[1][0] * A[2][2]
    c02 = A[1][0] * A[2][1] - A[1][1] * A[2][0]
    inv = 1.0 / (A[0][0] * c00 + A[0][1] * c01 + A[0][2] * c02)
    x0 = (b[0] * c00 + A[0][1] * (A[1][2] * b[2] - b[1] * A[2][2]) + A[0][2] * (b[1] * A[2][1] - A[1][1] * b[2])) * inv
    x1 = (A[0][0] * (b[1] * A[2][2] - A[1][2] * b[2]) + b[0] * c01 + A[0][2] * (A[1][0] * b[2] - b[1] * A[2][0])) * inv
    x2 = (A[0][0] * (A[1][1] * b[2] - b[1] * A[2][1]) + A[0][1] * (b[1] * A[2][0] - A[1][0] * b[2]) + b[0] * c02) * inv
    return x0, x1, x2


@numba.njit(**INLINE)
def allocate(T_m, tau_gamma, p, u):
    """Rotor inputs from (T_m, tau_gamma): M = A_tau^-1 (tau_gamma - tau_B), u = [T_m, M]."""
    A, tau_B = A_tau_tau_B(T_m, p)
    M = solve3(A, (tau_gamma[0] - tau_B[0], tau_gamma[1] - tau_B[1], tau_gamma[2] - tau_B[2]))  # Eq. (4)
    u[0] = T_m
    u[1] = M[0]
    u[2] = M[1]
    u[3] = M[2]


@numba.njit(**INLINE)
def tau_gamma_of(u, p):
    """Control-model torque tau_gamma = A_tau M + tau_B for rotor inputs u [Eq. 4]."""
    A, tau_B = A_tau_tau_B(u[0], p)
    M = (u[1], u[2], u[3])
    Am = matvec(A, M)
    return Am[0] + tau_B[0], Am[1] + tau_B[1], Am[2] + tau_B[2]  # Eq. (4)


@numba.njit(**INLINE)
def f_Delta(u):
    """Force model error f_Delta = f - T_m e3 (body frame) [Eq. 185]."""
    T_m, T_t, a_s, b_s = u[0], u[1], u[2], u[3]
    sa, ca, sb, cb = flapping_trig(a_s, b_s)
    return (
        T_m * sa,  # Eq. (185)
        -T_m * sb + T_t,
        T_m * (ca * cb - 1.0),
    )


@numba.njit(**INLINE)
def tau_Delta(u, p):
    """Torque model error tau_Delta = tau - tau_gamma [Eq. 190]."""
    T_m, T_t, a_s, b_s = u[0], u[1], u[2], u[3]
    sa, ca, sb, cb = flapping_trig(a_s, b_s)
    tau_m = rotor_torque(T_m, p.C_m, p.D_m)
    tau_t = rotor_torque(T_t, p.C_t, p.D_t)
    return (
        tau_m * (sa - a_s) + T_m * p.h_m * (sb - b_s),  # Eq. (190)
        tau_t - tau_m * (sb - b_s) + T_m * p.h_m * (sa - a_s),
        tau_m * (ca * cb - 1.0) - T_m * p.l_m * (sb - b_s),
    )


@numba.njit(**INLINE)
def helicopter_rhs(t, x, u, w, p, out):
    """Truth-plant derivative of the helicopter state [Eq. 3], written into ``out[0:12]``.

    x = [xi_1 (3, inertial, m), V_1 (3, inertial, m/s), eta_1 (3, rad), Omega_1 (3, body, rad/s)]
    u = [T_m, T_t, a_s, b_s, Pi_1 (3)]; w = [d_f (3, inertial, N), d_tau (3, body, N m)].
    With ``p.ideal_outer_loop`` the designed acceleration Pi_1 = u[4:7] replaces the
    thrust term (T_m/m) R_t1 e3, keeping the model error R_t1 f_Delta / m.
    The rotor torques of Eq. (3) are about the nominal centre of gravity; with the truth
    record's CG offset r = (cg_x, cg_y, cg_z) (body) the torque about the true CG is
    tau - r x f (zero offset: Eq. (3) exactly).
    """
    helicopter_rhs_wrench(t, x, u, rotor_wrench(u, p), w, p, out)


@numba.njit(**INLINE)
def helicopter_rhs_wrench(t, x, u, wrench, w, p, out):
    """:func:`helicopter_rhs` with the rotor wrench (f, tau) = ``rotor_wrench(u, p)`` given
    (the engine computes it once per step when the rotors see held inputs over the step)."""
    eta = (x[6], x[7], x[8])
    R1 = R_t(eta)
    f, tau0 = wrench
    rf = cross((p.cg_x, p.cg_y, p.cg_z), f)
    tau = (tau0[0] - rf[0], tau0[1] - rf[1], tau0[2] - rf[2])
    if p.ideal_outer_loop:
        fD = f_Delta(u)
        Rf = matvec(R1, fD)
        a = (Rf[0] / p.m + u[4], Rf[1] / p.m + u[5], Rf[2] / p.m + u[6])
    else:
        Rf = matvec(R1, f)
        a = (Rf[0] / p.m, Rf[1] / p.m, Rf[2] / p.m)
    out[0] = x[3]  # Eq. (3): xi_1_dot = V_1
    out[1] = x[4]
    out[2] = x[5]
    out[3] = a[0] + w[0] / p.m  # Eq. (3): m V_1_dot = -m g e3 + R_t1 f + d_f
    out[4] = a[1] + w[1] / p.m
    out[5] = a[2] + w[2] / p.m - p.g
    Om = (x[9], x[10], x[11])
    eta_dot = matvec(R_r(eta), Om)  # Eq. (3): eta_1_dot = R_r1 Omega_1
    gyro = cross(Om, (p.I_x * Om[0], p.I_y * Om[1], p.I_z * Om[2]))
    out[6] = eta_dot[0]
    out[7] = eta_dot[1]
    out[8] = eta_dot[2]
    out[9] = (-gyro[0] + tau[0] + w[3]) / p.I_x  # Eq. (3): I Omega_dot = -Omega x I Omega + tau + d_tau
    out[10] = (-gyro[1] + tau[1] + w[4]) / p.I_y
    out[11] = (-gyro[2] + tau[2] + w[5]) / p.I_z


def hover_trim(p, tol=1e-13, max_iter=100):
    """Hover trim of the truth plant (level attitude, zero rates, no wind).

    Solves f_x = f_y = 0 in the inertial frame (z thrust balances m g) and tau = 0
    for u = [T_m, T_t, a_s, b_s] with a Newton iteration on the full Eq. (3)
    using finite-difference Jacobians. Level attitude is not exactly a trim (the
    side force T_t and T_m sin a_s need a small tilt); here we trim the *wrench*:
    returns (u, eta) with eta = [phi, theta, 0] such that R_t(eta) f = m g e3 and tau = 0.
    """

    def residual(z):
        f, tau = rotor_wrench(z[:4], p)
        R = np.array(R_t(np.array([z[4], z[5], 0.0])))
        F = R @ np.array(f) - np.array([0.0, 0.0, p.m * p.g])
        return np.concatenate([F, np.array(tau)])

    z = np.array([p.m * p.g, 3.0, 0.0, 0.0, 0.0, 0.0])
    for _ in range(max_iter):
        r = residual(z)
        if np.max(np.abs(r)) < tol:
            break
        J = np.empty((6, 6))
        for j in range(6):
            dz = np.zeros(6)
            dz[j] = 1e-7 * max(1.0, abs(z[j]))
            J[:, j] = (residual(z + dz) - residual(z - dz)) / (2 * dz[j])
        z = z - np.linalg.solve(J, r)
    return z[:4].copy(), np.array([z[4], z[5], 0.0])
