"""Run metrics: settling times, IAE/ITAE (true integrals and the paper's sums), peaks.

Error signals (docs/metrics.md):
* position e = xi - xi_d during the approach (RPC) and e = xi - [0, 0, 0] during the
  descent (RAC); attitude e = eta_1 - eta_1d (RPC) or eta_1 - eta_2 (RAC), where the
  reference is the one the controller used at that sample (logged ``eta_1d_*``).
* 2 % settling time of a channel: the first time after which |e| stays within 2 % of
  its peak |e| over the run (``inf`` if it never settles; 0 if the error is always 0).
* IAE = int |e| dt, ITAE = int t |e| dt (trapezoid on the log grid); the paper's
  convention (docs/corrections.md §8, Table 3): IAE_paper = sum_k |e_k|, ITAE_paper = sum_k k |e_k|
  with samples every 0.01 s (the log is resampled onto that grid when needed).
"""

import numpy as np

from shipland.core import layout as L

AXES = ("x", "y", "z")
ANGLES = ("phi", "theta", "psi")
PAPER_H = 0.01  # s, the sample step implied by Table 3


def errors(result, i=0):
    """(t, position errors (n, 3), attitude errors (n, 3)) of run i."""
    sc = result.scenario
    t = result.series("t", i)
    descent = result.series("phase", i) >= 1.0
    xi = np.stack([result.series(f"xi_{a}", i) for a in AXES], axis=1)
    xi_d = np.where(descent[:, None], 0.0, np.array(sc.control.xi_d)[None, :])
    eta = np.stack([result.series(f"eta_1_{a}", i) for a in ANGLES], axis=1)
    eta_ref = np.stack([result.series(f"eta_1d_{a}", i) for a in ANGLES], axis=1)
    return t, xi - xi_d, eta - eta_ref


def settling_time(t, e, band=0.02):
    """First time after which |e| stays within ``band`` times its peak |e|."""
    a = np.abs(e)
    peak = a.max() if a.size else 0.0
    if peak == 0.0:
        return 0.0
    outside = np.nonzero(a > band * peak)[0]
    if outside.size == 0:
        return float(t[0])
    k = outside[-1]
    return float(t[k + 1]) if k + 1 < t.size else float("inf")


def iae_itae(t, e):
    """True integrals (int |e| dt, int t |e| dt) and the paper's sums at 100 Hz."""
    a = np.abs(e)
    iae = float(np.trapezoid(a, t)) if t.size > 1 else 0.0
    itae = float(np.trapezoid(t * a, t)) if t.size > 1 else 0.0
    tk = np.arange(0.0, t[-1] + 1e-9, PAPER_H)
    ak = np.interp(tk, t, a)
    k = np.arange(tk.size)
    return iae, itae, float(ak.sum()), float((k * ak).sum())


def run_summary(result, i=0):
    """The summary.json content of run i."""
    st = result.status(i)
    out = {"status": st, "reason": result.reason(i), "t_end_s": float(result.summaries[i, L.S_T_END]),
           "seed_run": int(result.runs[i]), "root_seed": int(result.root_seed),
           "scenario": result.scenario.name}
    t_sw = result.summaries[i, L.S_T_SWITCH]
    out["t_switch_s"] = None if np.isnan(t_sw) else float(t_sw)
    if result.n_logged[i] > 1:
        t, ep, ea = errors(result, i)
        out["settling_time_s"] = {a: settling_time(t, ep[:, j]) for j, a in enumerate(AXES)}
        out["settling_time_s"].update({a: settling_time(t, ea[:, j]) for j, a in enumerate(ANGLES)})
        vals = [iae_itae(t, ep[:, j]) for j in range(3)]
        for k, name in enumerate(("iae", "itae", "iae_paper", "itae_paper")):
            out[name] = {a: vals[j][k] for j, a in enumerate(AXES)}
    s = result.summaries[i]
    out["peak_thrust_N"] = float(s[L.S_PEAK_TM])
    out["peak_torque_Nm"] = {a: float(s[L.S_PEAK_TAU_X + j]) for j, a in enumerate(AXES)}
    out["saturated_time_s"] = float(s[L.S_SAT_TIME])
    out["peak_tilt_deg"] = float(np.degrees(s[L.S_PEAK_TILT]))
    out["attempts"] = int(s[L.S_ATTEMPTS])
    out["wave_offs"] = int(s[L.S_WAVE_OFFS])
    out["hover_time_s"] = float(s[L.S_T_HOVER])
    out["wait_time_s"] = result.wait_time(i)  # held for a landing window (mission.timing)
    out["truth"] = result.truth_draws(i)  # the model error this run's controller did not know
    out["touchdown"] = result.touchdown(i)
    out["success"] = result.success(i) if out["touchdown"] else False
    return out
