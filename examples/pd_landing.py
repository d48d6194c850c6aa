"""A user controller: PD plus feedforward, compared with the fixed-time NTSM controller.

The controller follows the protocol of docs/controllers.md: a numba-compiled
``control_step(t, c, y, p, u, h)`` that reads the measurement ``y`` and the parameter
record ``p``, writes the rotor inputs ``u`` and keeps its memory in ``c``.

    outer loop  Pi = a_2 + g e_z - Kp (xi - xi_d) - Kd V
                (gravity and ship-acceleration feedforward + PD on the relative
                position; thrust-vector guard Pi_z >= 0.5 g, tilt <= 30 deg)
    thrust      T_m = m |Pi|,  desired attitude from Pi and psi_1d (Eq. 20)
    inner loop  eta_ddot_des = -Kp_a (eta_1 - eta_1d) - Kd_a eta_1_dot
                tau_gamma = I R_r^-1 eta_ddot_des + Omega x I Omega
    allocation  shipland.models.helicopter.allocate(T_m, tau_gamma, p, u), then limits.

Run:  python examples/pd_landing.py     (about 30-60 s, most of it numba compilation)
"""

import math
import time

import numba
import numpy as np

from shipland.experiments.compare import compare, format_table
from shipland.experiments.scenario import load_scenario
from shipland.models.helicopter import allocate
from shipland.models.relative import ship_inertial_acceleration
from shipland.models.rotations import R_r, R_r_inv, cross, matvec
from shipland.sim.layout import C_ETA_D, C_PI, C_TAU_G, Y_ACC, Y_REL

KP, KD = 1.0, 1.6        # position PD [1/s^2, 1/s]
KP_A, KD_A = 100.0, 20.0  # attitude PD [1/s^2, 1/s]


@numba.njit(nogil=True)
def pd_step(t, c, y, p, u, h):
    """PD + feedforward landing controller (approach phase: hold xi_d above the deck)."""
    rel = y[Y_REL:Y_REL + 12]  # relative [xi, V, eta, eta_dot]
    eta1 = (y[6], y[7], y[8])
    Om1 = (y[9], y[10], y[11])
    a2 = ship_inertial_acceleration(y[12:24], y[Y_ACC:Y_ACC + 6])
    Pi = np.empty(3)
    Pi[0] = a2[0] - KP * (rel[0] - p.x_d) - KD * rel[3]
    Pi[1] = a2[1] - KP * (rel[1] - p.y_d) - KD * rel[4]
    Pi[2] = a2[2] + p.g - KP * (rel[2] - p.z_d) - KD * rel[5]
    # thrust-vector guard: vertical component >= floor, tilt <= max
    Pi[2] = max(Pi[2], p.guard_Pi13_min)
    hor = math.sqrt(Pi[0] ** 2 + Pi[1] ** 2)
    h_max = Pi[2] * math.tan(p.guard_tilt_max)
    if hor > h_max:
        Pi[0] *= h_max / hor
        Pi[1] *= h_max / hor
    nP = math.sqrt(Pi[0] ** 2 + Pi[1] ** 2 + Pi[2] ** 2)
    T_m = p.m * nP
    sp, cp = math.sin(p.psi_1d), math.cos(p.psi_1d)
    eta_d = (math.asin(min(max((Pi[0] * sp - Pi[1] * cp) / nP, -1.0), 1.0)),
             math.atan((Pi[0] * cp + Pi[1] * sp) / Pi[2]), p.psi_1d)
    # attitude PD (derivative on the measurement), torque with gyroscopic feedforward
    eta_dot = matvec(R_r(eta1), Om1)
    acc = (-KP_A * (eta1[0] - eta_d[0]) - KD_A * eta_dot[0],
           -KP_A * (eta1[1] - eta_d[1]) - KD_A * eta_dot[1],
           -KP_A * (eta1[2] - eta_d[2]) - KD_A * eta_dot[2])
    o = matvec(R_r_inv(eta1), acc)
    gyro = cross(Om1, (p.I_x * Om1[0], p.I_y * Om1[1], p.I_z * Om1[2]))
    tau = (p.I_x * o[0] + gyro[0], p.I_y * o[1] + gyro[1], p.I_z * o[2] + gyro[2])
    allocate(T_m, tau, p, u)
    # actuator limits (the same numbers as the built-in robust mode)
    u[0] = min(max(u[0], p.T_m_min), p.T_m_max)
    u[1] = min(max(u[1], p.T_t_min), p.T_t_max)
    u[2] = min(max(u[2], -p.flap_max), p.flap_max)
    u[3] = min(max(u[3], -p.flap_max), p.flap_max)
    # logged diagnostics (eta_1d is what the metrics compare the attitude with)
    for i in range(3):
        c[C_ETA_D + i] = eta_d[i]
        c[C_PI + i] = Pi[i]
        c[C_TAU_G + i] = tau[i]


def main():
    t0 = time.perf_counter()
    sc = load_scenario("rpc", ["sim.duration=10.0"])  # Sec. 5.1 approach, shortened to 10 s
    rows = compare(sc, controllers=("fixed-time",), user_controllers={"pd": pd_step})
    print(format_table(rows, paper=False))
    iae = {(r["controller"]): (r["x"], r["y"], r["z"]) for r in rows
           if r["metric"] == "IAE" and r["convention"] == "integral"}
    for name, v in iae.items():
        print(f"{name:<11} IAE [m s]  x {v[0]:.3f}  y {v[1]:.3f}  z {v[2]:.3f}")
    print(f"done in {time.perf_counter() - t0:.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
