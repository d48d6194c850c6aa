"""Ship kinematics (Eq. 5), dynamics (Eq. 6) and sea states (Table 2).

Surge, sway and yaw follow Fossen's 3-DOF vessel model with the Table 1
parameters; heave, roll and pitch are acceleration-level sinusoids
zeta_i sin(vartheta_i t + varrho_i) built from the Table 2 displacement
amplitudes A_i and frequencies f_i: vartheta = 2 pi f, zeta = A vartheta^2
(angles in rad). Ship body-frame velocities V_2 = [u2, v2, w2], Omega_2 = [p2, q2, r2].

Ship state (12): [xi_2 (3, inertial), eta_2 (3), V_2 (3, body), Omega_2 (3, body)].
"""

from dataclasses import dataclass

import numba

from shipland.core.jit import INLINE
import numpy as np

from shipland.models.rotations import R_r, R_t, matvec
from shipland.core.vmath import sin3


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
        return 2 * np.pi * np.array([self.heave_frequency_hz, self.roll_frequency_hz,
                                     self.pitch_frequency_hz])

    def zeta(self):
        """Acceleration amplitudes [heave m/s^2, roll rad/s^2, pitch rad/s^2]: zeta = A vartheta^2."""
        A = np.array([self.heave_amplitude, np.deg2rad(self.roll_amplitude_deg),
                      np.deg2rad(self.pitch_amplitude_deg)])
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


@numba.njit(**INLINE)
def ship_accelerations(t, x2, p, i0=0):
    """Body-frame ship accelerations (u2, v2, w2, p2, q2, r2)_dot of Eq. (6) at time t.

    x2 = [xi_2, eta_2, V_2, Omega_2] (12), starting at index ``i0`` of ``x2`` (the plant
    passes its 24-state with i0 = 12, avoiding a slice in the hot loop).
    """
    u2, v2, r2 = x2[i0 + 6], x2[i0 + 7], x2[i0 + 11]
    d = ship_disturbance(t, p)
    w = sin3(p.vartheta_1 * t + p.varrho_1, p.vartheta_2 * t + p.varrho_2,
             p.vartheta_3 * t + p.varrho_3)  # one SIMD call (models.vmath)
    return (
        (p.m_22 / p.m_11) * v2 * r2 - (p.d_11 / p.m_11) * u2 + (p.T_x + d[0]) / p.m_11,  # Eq. (6)
        -(p.m_11 / p.m_22) * u2 * r2 - (p.d_22 / p.m_22) * v2 + (p.T_y + d[1]) / p.m_22,  # Eq. (6)
        p.zeta_1 * w[0] + d[2],  # Eq. (6): heave
        p.zeta_2 * w[1] + d[3],  # Eq. (6): roll
        p.zeta_3 * w[2] + d[4],  # Eq. (6): pitch
        ((p.m_11 - p.m_22) / p.m_33) * u2 * v2 - (p.d_33 / p.m_33) * r2 + (p.T_z + d[5]) / p.m_33,  # Eq. (6)
    )


@numba.njit(**INLINE)
def ship_disturbance(t, p):
    """Bounded ship disturbances [d_t1, d_t2, d_t3, d_s1, d_s2, d_s3] of Eq. (6):
    sinusoids of amplitude d_* and frequency dship_omega with seeded phases (0 by default)."""
    if p.d_t1 == 0.0 and p.d_t2 == 0.0 and p.d_t3 == 0.0 and p.d_s1 == 0.0 and p.d_s2 == 0.0 \
            and p.d_s3 == 0.0:
        return 0.0, 0.0, 0.0, 0.0, 0.0, 0.0
    ws = p.dship_omega * t
    a = sin3(ws + p.dship_phase_1, ws + p.dship_phase_2, ws + p.dship_phase_3)
    b = sin3(ws + p.dship_phase_4, ws + p.dship_phase_5, ws + p.dship_phase_6)
    return (p.d_t1 * a[0], p.d_t2 * a[1], p.d_t3 * a[2], p.d_s1 * b[0], p.d_s2 * b[1],
            p.d_s3 * b[2])


@numba.njit(**INLINE)
def ship_rhs(t, x2, p, out, i0=0):
    """Derivative of the 12-element ship state [Eqs. 5, 6] held at x2[i0:i0 + 12],
    written into out[i0:i0 + 12]."""
    eta2 = (x2[i0 + 3], x2[i0 + 4], x2[i0 + 5])
    v = matvec(R_t(eta2), (x2[i0 + 6], x2[i0 + 7], x2[i0 + 8]))  # Eq. (5): xi_2_dot = R_t2 V_2
    e = matvec(R_r(eta2), (x2[i0 + 9], x2[i0 + 10], x2[i0 + 11]))  # Eq. (5): eta_2_dot = R_r2 Omega_2
    acc = ship_accelerations(t, x2, p, i0)
    for i in range(3):
        out[i0 + i] = v[i]
        out[i0 + 3 + i] = e[i]
    for i in range(6):
        out[i0 + 6 + i] = acc[i]
