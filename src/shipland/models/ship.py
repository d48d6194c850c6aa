"""Ship kinematics (Eq. 5), dynamics (Eq. 6) and sea states (Table 2).

Surge, sway and yaw follow Fossen's 3-DOF vessel model with the Table 1
parameters; heave, roll and pitch are acceleration-level sinusoids
zeta_i sin(vartheta_i t + varrho_i) built from the Table 2 displacement
amplitudes A_i and frequencies f_i: vartheta = 2 pi f, zeta = A vartheta^2
(angles in rad). Ship body-frame velocities V_2 = [u2, v2, w2], Omega_2 = [p2, q2, r2].

Ship state (12): [xi_2 (3, inertial), eta_2 (3), V_2 (3, body), Omega_2 (3, body)].

Two ship models (``ship.model``, truth field ``ship_model``): ``SHIP_PAPER`` above, and
``SHIP_SPECTRAL``, whose heave, roll and pitch follow an irregular sea through the hull's
RAOs (``shipland.disturbances.sea``): the engine evaluates the wave accelerations of the CG
heave and of the roll and pitch angles (zeta_ddot, phi_ddot, theta_ddot) at the RK4 stage
times and passes them in (``wave``); :func:`spectral_rows` turns them into the body-frame
rows of Eq. (6) so that the integrated ship has exactly those accelerations, at any speed.
"""

import math
from dataclasses import dataclass

import numba

from shipland.core.jit import INLINE, STEP
import numpy as np

from shipland.models.rotations import R_r, R_r_dot, R_r_inv, R_t, cross, matvec
from shipland.core.vmath import sin3

SHIP_PAPER, SHIP_SPECTRAL = 0, 1  #: ``ship.model`` (truth field ``ship_model``)
SHIP_MODELS = {"paper": SHIP_PAPER, "spectral": SHIP_SPECTRAL}


@dataclass(frozen=True)
class SeaState:
    """Displacement amplitudes and frequencies of ship motion (Table 2).

    heave_amplitude [m], roll/pitch amplitudes [deg], frequencies [Hz].
    """

    heave_amplitude: float
    roll_amplitude_deg: float
    pitch_amplitude_deg: float
    heave_frequency_hz: float
    roll_frequency_hz: float
    pitch_frequency_hz: float

    def vartheta(self):
        """Angular frequencies [heave, roll, pitch] in rad/s: vartheta = 2 pi f."""
        return 2 * np.pi * np.array([self.heave_frequency_hz, self.roll_frequency_hz, self.pitch_frequency_hz])

    def zeta(self):
        """Acceleration amplitudes [heave m/s^2, roll rad/s^2, pitch rad/s^2]: zeta = A vartheta^2."""
        A = np.array([self.heave_amplitude, np.deg2rad(self.roll_amplitude_deg), np.deg2rad(self.pitch_amplitude_deg)])
        return A * self.vartheta() ** 2


#: Table 2 of the paper (sea states 2 and 6).
SEA_STATES = {
    2: SeaState(0.137, 0.216, 0.399, 0.082, 0.114, 0.086),
    6: SeaState(1.652, 2.59, 4.791, 0.082, 0.114, 0.086),
}


def consistent_rates(zeta, vartheta, varrho):
    """Initial heave/roll/pitch rates -(zeta/vartheta) cos(varrho) that remove the secular drift.

    DEVIATION: the paper starts the ship with zero rates, which with random phases
    makes heave, roll and pitch drift linearly (docs/corrections.md §2.6). This is the default;
    the paper's zero rates remain available (ship.initial_rates = "zero").
    Test: tests/physics/test_ship.py::test_consistent_rates_no_drift.
    """
    return -(np.asarray(zeta) / np.asarray(vartheta)) * np.cos(varrho)


def spot_height(lever_arm, phi, theta):
    """Height of a point at ``lever_arm`` (m, ship frame) above the ship's CG at deck roll
    ``phi`` and pitch ``theta`` (rad): (R_t2 r)_z, the third row of R_t2 (docs/frames.md)."""
    r = lever_arm
    return -math.sin(theta) * r[0] + math.cos(theta) * math.sin(phi) * r[1] + math.cos(theta) * math.cos(phi) * r[2]


@numba.njit(**INLINE)
def paper_wave(t, p):
    """The paper's ship's wave accelerations at time t: zeta_i sin(vartheta_i t + varrho_i)
    for heave [m/s^2], roll and pitch [rad/s^2] (Eq. 6; one SIMD call, ``core.vmath``). The
    engine evaluates them once per RK4 stage time, like the spectral ship's."""
    w = sin3(p.vartheta_1 * t + p.varrho_1, p.vartheta_2 * t + p.varrho_2, p.vartheta_3 * t + p.varrho_3)
    return p.zeta_1 * w[0], p.zeta_2 * w[1], p.zeta_3 * w[2]  # Eq. (6)


@numba.njit(**INLINE)
def ship_accelerations(t, x2, p, i0, wave):
    """Body-frame ship accelerations (u2, v2, w2, p2, q2, r2)_dot of Eq. (6) at time t.

    x2 = [xi_2, eta_2, V_2, Omega_2] (12), starting at index ``i0`` of ``x2`` (the plant
    passes its 24-state with i0 = 12, avoiding a slice in the hot loop). ``wave``: the
    wave accelerations (heave, roll, pitch) at t: :func:`paper_wave` for the paper's ship,
    the spectral ship's (zeta_ddot, phi_ddot, theta_ddot).
    """
    d = ship_disturbance(t, p)
    if p.ship_model == SHIP_SPECTRAL:
        return spectral_rows(x2, i0, p, d, wave)
    u_dot, v_dot, r_dot = surge_sway_yaw(x2, i0, p, d)
    return (
        u_dot,
        v_dot,
        wave[0] + d[2],  # Eq. (6): heave
        wave[1] + d[3],  # Eq. (6): roll
        wave[2] + d[4],  # Eq. (6): pitch
        r_dot,
    )


@numba.njit(**INLINE)
def surge_sway_yaw(x2, i0, p, d):
    """(u2, v2, r2)_dot of Eq. (6): Fossen's 3-DOF vessel model with the Table 1 parameters
    and the ship disturbances d (:func:`ship_disturbance`), for both ship models."""
    u2, v2, r2 = x2[i0 + 6], x2[i0 + 7], x2[i0 + 11]
    return (
        p.m22_m11 * v2 * r2 - p.d11_m11 * u2 + (p.T_x + d[0]) / p.m_11,  # Eq. (6)
        -p.m11_m22 * u2 * r2 - p.d22_m22 * v2 + (p.T_y + d[1]) / p.m_22,  # Eq. (6)
        p.m11_m22_m33 * u2 * v2 - p.d33_m33 * r2 + (p.T_z + d[5]) / p.m_33,  # Eq. (6)
    )


@numba.njit(**INLINE)
def spectral_rows(x2, i0, p, d, wave):
    """Eq. (6) of the spectral ship: surge, sway and yaw as the paper's (Fossen 3-DOF, Table 1);
    heave, roll and pitch rows (w2, p2, q2)_dot chosen so that the inertial acceleration of
    the CG is zeta_ddot + d_t3 vertically and the Euler angles have phi_ddot + d_s1 and
    theta_ddot + d_s2, with (zeta_ddot, phi_ddot, theta_ddot) = ``wave`` (the seakeeping
    motions are the CG heave in the steadily moving frame and the roll and pitch angles).

    Vertical: e_z^T R_t2 (Omega_2 x V_2 + V_2_dot) = zeta_ddot (the derivative of
    xi_2_dot = R_t2 V_2), solved for w2_dot. Angles: eta_2_ddot = R_r_dot Omega_2 +
    R_r Omega_2_dot (first two rows), solved for q2_dot, then p2_dot. Exact at any speed
    and angle; the small-angle shortcut w2_dot = zeta_ddot would add the heave u2 theta_2
    of the pitched surge velocity (0.16 m/s rms at 15 kn, SS5).
    """
    u2, v2, w2 = x2[i0 + 6], x2[i0 + 7], x2[i0 + 8]
    Om = (x2[i0 + 9], x2[i0 + 10], x2[i0 + 11])
    eta = (x2[i0 + 3], x2[i0 + 4], x2[i0 + 5])
    u_dot, v_dot, r_dot = surge_sway_yaw(x2, i0, p, d)
    c = cross(Om, (u2, v2, w2))
    R = R_t(eta)
    w_dot = (wave[0] + d[2] - R[2][0] * (c[0] + u_dot) - R[2][1] * (c[1] + v_dot)) / R[2][2] - c[2]
    W = R_r(eta)
    g = matvec(R_r_dot(eta, matvec(W, Om)), Om)
    # rows 1-2 of eta_ddot = g + W Omega_dot, W = [[1, sf tt, cf tt], [0, cf, -sf], ...]
    q_dot = (wave[2] + d[4] - g[1] - W[1][2] * r_dot) / W[1][1]
    p_dot = wave[1] + d[3] - g[0] - W[0][1] * q_dot - W[0][2] * r_dot
    return u_dot, v_dot, w_dot, p_dot, q_dot, r_dot


def spectral_initial_state(x2, disp, rates):
    """The spectral ship's initial state (12, a new array): the mean state x2 (from
    ``[initial]``) plus the wave motion at t = 0, disp = (heave, roll, pitch) [m, rad] and
    rates = their time derivatives, so that the integrated ship follows the analytic sum from
    the start: xi_2z += heave, phi_2 += roll, theta_2 += pitch; the Euler rates R_r2 Omega_2
    gain the roll and pitch rates; the body surge and sway stay as given (the 3-DOF model
    holds them) and the body heave w2 is chosen so that the inertial vertical velocity gains
    the heave rate."""
    out = np.array(x2, dtype=float)
    _spectral_initial_state(out, np.asarray(disp, dtype=float), np.asarray(rates, dtype=float))
    return out


@numba.njit(**STEP)
def _spectral_initial_state(x, disp, rates):
    vz = matvec(R_t((x[3], x[4], x[5])), (x[6], x[7], x[8]))[2] + rates[0]
    e_d = matvec(R_r((x[3], x[4], x[5])), (x[9], x[10], x[11]))
    x[2] += disp[0]
    x[3] += disp[1]
    x[4] += disp[2]
    eta = (x[3], x[4], x[5])
    R = R_t(eta)
    x[8] = (vz - R[2][0] * x[6] - R[2][1] * x[7]) / R[2][2]
    o = matvec(R_r_inv(eta), (e_d[0] + rates[1], e_d[1] + rates[2], e_d[2]))
    for i in range(3):
        x[9 + i] = o[i]


@numba.njit(**INLINE)
def ship_disturbance(t, p):
    """Bounded ship disturbances [d_t1, d_t2, d_t3, d_s1, d_s2, d_s3] of Eq. (6):
    sinusoids of amplitude d_* and frequency dship_omega with seeded phases (0 by default)."""
    if p.d_t1 == 0.0 and p.d_t2 == 0.0 and p.d_t3 == 0.0 and p.d_s1 == 0.0 and p.d_s2 == 0.0 and p.d_s3 == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    ws = p.dship_omega * t
    a = sin3(ws + p.dship_phase_1, ws + p.dship_phase_2, ws + p.dship_phase_3)
    b = sin3(ws + p.dship_phase_4, ws + p.dship_phase_5, ws + p.dship_phase_6)
    return (p.d_t1 * a[0], p.d_t2 * a[1], p.d_t3 * a[2], p.d_s1 * b[0], p.d_s2 * b[1], p.d_s3 * b[2])


@numba.njit(**INLINE)
def ship_rhs(t, x2, p, out, i0, wave):
    """Derivative of the 12-element ship state [Eqs. 5, 6] held at x2[i0:i0 + 12],
    written into out[i0:i0 + 12]; ``wave``: see :func:`ship_accelerations`."""
    eta2 = (x2[i0 + 3], x2[i0 + 4], x2[i0 + 5])
    v = matvec(R_t(eta2), (x2[i0 + 6], x2[i0 + 7], x2[i0 + 8]))  # Eq. (5): xi_2_dot = R_t2 V_2
    e = matvec(R_r(eta2), (x2[i0 + 9], x2[i0 + 10], x2[i0 + 11]))  # Eq. (5): eta_2_dot = R_r2 Omega_2
    acc = ship_accelerations(t, x2, p, i0, wave)
    for i in range(3):
        out[i0 + i] = v[i]
        out[i0 + 3 + i] = e[i]
    for i in range(6):
        out[i0 + 6 + i] = acc[i]
