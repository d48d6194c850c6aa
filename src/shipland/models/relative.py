"""Relative motion of helicopter and ship (Eq. 7) and the ship-state reconstruction (Remark 4).

Definitions (all inertial unless noted): xi = xi_1 - xi_2, V = V_1 - R_t2 V_2,
eta = eta_1 - eta_2 = [phi, theta, psi], eta_dot = R_r1 Omega_1 - R_r2 Omega_2,
Omega = Omega_1 - R_r1^-1 R_r2 Omega_2 (helicopter body frame).

Landing spot. The relative position and velocity are taken to a deck point at the lever
arm r (ship body frame F_c, m) from the ship's CG: xi = xi_1 - (xi_2 + R_t2 r),
V = V_1 - R_t2 (V_2 + Omega_2 x r), and its acceleration adds R_t2 (Omega_2_dot x r +
Omega_2 x (Omega_2 x r)) (rigid-body kinematics). The paper's ship has r = 0 (its landing
point is the CG), and with r = 0 every added term is an exact zero, so Eq. (7) is computed
bit for bit as printed (docs/seas.md "Deck spot").

Plant state layout (24): [xi_1, V_1, eta_1, Omega_1, xi_2, eta_2, V_2, Omega_2]
(``shipland.core.layout.X_NAMES``).
"""

import numba

from shipland.core.jit import INLINE

from shipland.models.rotations import R_r, R_r_inv, R_t, cross, matTvec, matvec


@numba.njit(**INLINE)
def ship_inertial_acceleration(x2, acc_body, i0=0, j0=0, r=(0.0, 0.0, 0.0)):
    """xi_2_ddot = R_t2 (Omega_2 x V_2 + V_2_dot) [docs/corrections.md §2.5]; acc_body = [V_2_dot, Omega_2_dot].

    The ship state starts at index ``i0`` of ``x2`` and the accelerations at ``j0`` of
    ``acc_body`` (a controller passes its measurement twice: ``(y, y, 12, Y_ACC)``). With a
    lever arm ``r`` (m, ship body frame) it is the acceleration of that deck point:
    R_t2 (Omega_2 x V_2 + V_2_dot + Omega_2_dot x r + Omega_2 x (Omega_2 x r)); r = 0 adds
    exact zeros.
    """
    Om = (x2[i0 + 9], x2[i0 + 10], x2[i0 + 11])
    c = cross(Om, (x2[i0 + 6], x2[i0 + 7], x2[i0 + 8]))
    a = cross((acc_body[j0 + 3], acc_body[j0 + 4], acc_body[j0 + 5]), r)
    b = cross(Om, cross(Om, r))
    return matvec(
        R_t((x2[i0 + 3], x2[i0 + 4], x2[i0 + 5])),
        (
            c[0] + acc_body[j0] + (a[0] + b[0]),
            c[1] + acc_body[j0 + 1] + (a[1] + b[1]),
            c[2] + acc_body[j0 + 2] + (a[2] + b[2]),
        ),
    )


@numba.njit(**INLINE)
def relative_position(x, r=(0.0, 0.0, 0.0)):
    """Relative position xi = xi_1 - (xi_2 + R_t2 r) of Eq. (7) (inertial, to the deck point at
    the lever arm ``r``) from the plant state x (24): the first three components of
    :func:`relative_state`, bit for bit."""
    rs = matvec(R_t((x[15], x[16], x[17])), r)
    return x[0] - (x[12] + rs[0]), x[1] - (x[13] + rs[1]), x[2] - (x[14] + rs[2])  # Eq. (7)


@numba.njit(**INLINE)
def relative_state(x, out, j0=0, r=(0.0, 0.0, 0.0)):
    """Relative state [xi (3), V (3), eta (3), eta_dot (3)] of Eq. (7) from the plant state
    x (24), written into out[j0:j0 + 12] (x may be the measurement y, out too), taken to the
    deck point at the lever arm ``r`` (m, ship body frame) from the ship's CG (module
    docstring; r = 0: the CG, Eq. (7) exactly)."""
    eta1 = (x[6], x[7], x[8])
    eta2 = (x[15], x[16], x[17])
    Rt2 = R_t(eta2)
    w = cross((x[21], x[22], x[23]), r)
    V2i = matvec(Rt2, (x[18] + w[0], x[19] + w[1], x[20] + w[2]))  # velocity of the spot
    xi = relative_position(x, r)  # Eq. (7): xi = xi_1 - xi_2 (to the spot)
    e1 = matvec(R_r(eta1), (x[9], x[10], x[11]))
    e2 = matvec(R_r(eta2), (x[21], x[22], x[23]))
    for i in range(3):
        out[j0 + i] = xi[i]
        out[j0 + 3 + i] = x[3 + i] - V2i[i]  # Eq. (7): V = V_1 - R_t2 V_2 (to the spot)
        out[j0 + 6 + i] = x[6 + i] - x[15 + i]  # Eq. (7): eta = eta_1 - eta_2
        out[j0 + 9 + i] = e1[i] - e2[i]  # eta_dot = R_r1 Omega_1 - R_r2 Omega_2


@numba.njit(**INLINE)
def relative_Omega(x):
    """Omega = Omega_1 - R_r12 Omega_2 with R_r12 = R_r1^-1 R_r2 [Eq. 7], helicopter body frame."""
    e2 = matvec(R_r((x[15], x[16], x[17])), (x[21], x[22], x[23]))
    o = matvec(R_r_inv((x[6], x[7], x[8])), e2)
    return x[9] - o[0], x[10] - o[1], x[11] - o[2]


@numba.njit(**INLINE)
def reconstruct_ship(x1, rel, out):
    """Remark 4: ship state [xi_2, eta_2, V_2, Omega_2] (12) from the helicopter state
    x1 (12) and the relative measurement rel = [xi, V, eta, eta_dot] (12)."""
    for i in range(3):
        out[i] = x1[i] - rel[i]
        out[3 + i] = x1[6 + i] - rel[6 + i]
    eta2 = (out[3], out[4], out[5])
    v2 = matTvec(R_t(eta2), (x1[3] - rel[3], x1[4] - rel[4], x1[5] - rel[5]))  # V_2 = R_t2^T (V_1 - V)
    e1 = matvec(R_r((x1[6], x1[7], x1[8])), (x1[9], x1[10], x1[11]))
    o2 = matvec(R_r_inv(eta2), (e1[0] - rel[9], e1[1] - rel[10], e1[2] - rel[11]))
    for i in range(3):
        out[6 + i] = v2[i]  # Omega_2 = R_r2^-1 (R_r1 Omega_1 - eta_dot)
        out[9 + i] = o2[i]
