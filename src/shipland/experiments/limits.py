"""The physical limit: what the actuators can produce about hover, against the disturbances.

Which disturbance levels are beyond any controller, and which are a failure of a given
law? About hover (T_m = m g, level), the rotor inputs are boxed by the actuator limits
(``control.limits``): |T_t| <= T_t_max, |a_s|, |b_s| <= flap_max, T_m_min <= T_m <= T_m_max.
The largest body torque on each axis is the range of the control-model torque
tau_gamma = A_tau(T_m) M + tau_B (Eq. 4) over the corners of that box (it is linear in M
= [T_t, a_s, b_s], so a corner holds the extreme). The largest horizontal force is the
thrust tilted to the guard's ``control.guard.tilt_max_deg`` with its vertical part holding
the weight, m g tan(tilt), or without the guard the thrust limit, sqrt(T_m_max^2 - (m g)^2).
"""

import math

import numpy as np

from shipland.models.helicopter import tau_gamma_of


def hover_authority(sc):
    """{"torque_Nm": {axis: (low, high)}, "torque_authority_Nm": {axis: min(|low|, high)},
    "horizontal_force_N": ..., "climb_force_N", "sink_force_N"} about hover (nominal model)."""
    from shipland.sim.records import pack_nominal

    p = pack_nominal(sc)
    T_h = p.m * p.g
    taus = np.array([tau_gamma_of(np.array([T_h, T_t, a_s, b_s]), p)
                     for T_t in (p.T_t_min, p.T_t_max) for a_s in (-p.flap_max, p.flap_max)
                     for b_s in (-p.flap_max, p.flap_max)])
    lo, hi = taus.min(axis=0), taus.max(axis=0)
    axes = ("roll", "pitch", "yaw")
    horizontal = (T_h * math.tan(p.guard_tilt_max) if sc.control.fidelity == "robust"
                  else math.sqrt(max(p.T_m_max ** 2 - T_h ** 2, 0.0)))
    return {"hover_thrust_N": float(T_h),
            "torque_Nm": {a: (float(lo[i]), float(hi[i])) for i, a in enumerate(axes)},
            "torque_authority_Nm": {a: float(min(-lo[i], hi[i])) for i, a in enumerate(axes)},
            "horizontal_force_N": float(horizontal),
            "climb_force_N": float(p.T_m_max - T_h), "sink_force_N": float(T_h - p.T_m_min)}


def disturbance_margins(sc):
    """The hover authority of :func:`hover_authority` against the scenario's turbulence:
    {"sigma_force_N": (3), "sigma_torque_Nm": (3), "force_margin": authority / (3 sigma)
    per force axis (horizontal x, y; vertical z), "torque_margin": per torque axis}.
    A margin below 1 means a 3-sigma gust exceeds what any controller can command."""
    a = hover_authority(sc)
    tu = sc.turbulence
    on = tu.enabled
    sf = [s * tu.translational_scale if on else 0.0 for s in tu.sigma[:3]]
    st = [s * tu.rotational_scale if on else 0.0 for s in tu.sigma[3:]]
    force = (a["horizontal_force_N"], a["horizontal_force_N"], a["sink_force_N"])
    torque = tuple(a["torque_authority_Nm"].values())

    def margin(avail, sigma):
        return float("inf") if sigma == 0 else avail / (3.0 * sigma)

    return {"sigma_force_N": sf, "sigma_torque_Nm": st,
            "force_margin": [margin(f, s) for f, s in zip(force, sf)],
            "torque_margin": [margin(t, s) for t, s in zip(torque, st)], "authority": a}
