"""The built-in landing mission: the state machine that flies the control laws.

``builtin_control(t, c, y, p, user, out)`` is the built-in controller of the engine's
contract (docs/controllers.md); it keeps its phase in ``out.phase`` and its state in the
private state ``c``. Phases and transitions (docs/controllers.md "Mission logic")::

    approach / hover --(hover criterion or t_switch; quiescent gate; gust gate)--> descent
    descent --(monitor: the predicted touchdown breaks a limit, above the decision
               height, and the climb-out clears the deck)--> wave-off
    wave-off --(the climb-out reference is back at the hover height)--> approach (retry)

The approach flies a line to the hover point at ``mission.approach_speed``
(:func:`approach_reference`; 0: the paper's step). The touchdown monitor
(:func:`touchdown_prediction`) predicts the touchdown against the touchdown limits: the
radius the position loop can still reach within the authority the attitude band leaves
(:func:`predicted_offset`, :func:`band_margin`), the sink rate, the relative attitude, the
deck; the gust gate (:func:`lull_gate`) holds the hover for a lull with the same
prediction.

Every phase but the paper's descent flies one **position law** through
:func:`position_law` (the one dispatch on ``p.law``), on a deck-relative reference
(r, r_dot, r_ddot), with a yaw command psi_d and a deck-alignment weight att_w; the paper's
descent is the RAC (``cascade.rac_step``). The contract of a position law::

    law_step(t, c, y, p, out, r, r_dot, r_ddot, pos_group, psi_d, att_w)

* r, r_dot, r_ddot: 3-tuples, the reference of the relative position xi = xi_1 - xi_spot
  (inertial axes, m) and its derivatives; pos_group: the gain group of the reference
  (``GROUP_POSITION`` for the hover point, ``GROUP_TRACK`` for the tracking descent and
  its climb-out); psi_d: the yaw command [rad]; att_w in [0, 1]: how closely the roll and
  pitch commands are held to the deck's (0: free; 1: within ``align_margin_deg``);
* it writes ``out.u`` (the four rotor inputs), ``out.Pi_1`` (its designed translational
  acceleration), ``out.eta_1d`` (the attitude reference it tracks: the hover criterion
  reads it), ``out.saturated``, and ``out.d_hat_f``: its estimate of the translational
  disturbance acceleration [m/s^2, inertial] (the fixed-time observer (11) for
  ``rpc_step``; an integrator or integral state for others), which the monitor's gust
  gate reads;
* its private state lives in the laws' slots of c (``cascade``: 0-35, 45; a new law's:
  64-79); the mission's slots are 36-63, the quiescent gate's 80-95, the deck-motion
  predictor's from ``layout.N_C`` on (``control.quiescent.predictor_layout``).

The wave-off (:func:`start_wave_off`, :func:`climb_reference`, :func:`wave_off_attitude`):
the climb-out starts from the measured relative height and rate, accelerates upward at
``control.tracking.climb_accel`` to ``climb_rate`` and arrives at the hover height with zero
rate; the yaw command goes back from its value at the abort to psi_1d as the reference
climbs, and the deck alignment is blended out by the same function of the measured height
as in the descent, so every command is continuous. A wave-off is started only when the
climb-out reference stops above ``mission.wave_off_clearance`` (:func:`climb_out_clears`);
otherwise the descent is committed. Touchdown stays armed: a contact during a wave-off
ends the run as a touchdown whose phase (summary ``S_TD_PHASE``) is the wave-off.
"""

import numba
import numpy as np

from shipland.control.cascade import (
    C_INIT,
    C_KHAT,
    C_RPC_RESTART,
    C_Z2,
    C_Z4,
    C_Z5,
    C_Z6,
    C_Z7,
    C_Z8,
    GROUP_POSITION,
    GROUP_TRACK,
    clamp,
    open_loop_step,
    rac_step,
    rpc_step,
    vec3,
)
from shipland.control.lqr import lqr_step
from shipland.control.quiescent import (
    C_Q_STATE,
    C_Q_T0,
    C_Q_FRESH,
    C_Q_OK,
    Q_IDLE,
    Q_HOLD,
    Q_DONE,
    Q_ABANDONED,
    deck_sample,
)
from shipland.control.pid import pid_step
from shipland.core.jit import FAST, INLINE, STEP
from shipland.core.switches import CASCADE, LQR, OPEN_LOOP, PID, QUIESCENT, RAC, WAVE_OFF
from shipland.core.layout import (
    ABORT_ATTITUDE,
    ABORT_DECK,
    ABORT_RADIUS,
    ABORT_SINK,
    ABORT_TILT,
    DESCENT_TRACKING,
    FALLBACK_RELAX,
    LAW_LQR,
    LAW_OPEN_LOOP,
    LAW_PID,
    MISSION_APPROACH,
    MISSION_DESCENT,
    PHASE_APPROACH,
    PHASE_DESCENT,
    PHASE_WAVE_OFF,
    SWITCH_HOVER,
    TIMEOUT_LAND,
    TIMING_QUIESCENT,
    Y_REL,
)
from shipland.models.rotations import R_r, R_t, matvec

# --- the mission's slots of the private state c (36-63) ------------------------------------
C_ZREF = 39  # descent / climb-out reference: relative height [m], its rate [m/s]
C_VZREF = 40
C_T_APPROACH = 41  # when the current approach began (hover-switch fallback)
C_RELAXED = 42  # 1 once the hover tolerances are relaxed (fallback)
C_GAVE_UP = 43  # 1 once the mission stopped trying to land (stays in hover)
C_HOVER_SEEN = 44  # 1 once the position error came within the hover tolerance
C_Z0 = 46  # relative height at the start of the tracking descent
C_DWELL = 47  # how long the hover criterion has held without a break [s]
C_PSI_D = 48  # the yaw command of the last sample [rad]
C_WO_PSI = 49  # the yaw command at the abort [rad] (the climb-out turns it back)
C_WO_Z0 = 50  # the climb-out reference's height at the abort [m]
C_LULL = 51  # 1 while the gust gate holds the hover for a lull (mission.gust_gate)
C_LULL_T0 = 52  # when that hold began [s]
C_APP_Q = 53  # the approach reference (mission.approach_speed > 0): distance along
C_APP_V = 54  # the line from the start to the hover point, its rate, the line's
C_APP_D = 55  # length and unit direction (3)
C_APP_DIR = 56
C_ETA_D_PREV = 59  # the roll and pitch reference the law tracked one sample earlier (2) [rad]
N_C_MISSION = 64  # the mission's slots end here; a position law's private state: 64-79
assert N_C_MISSION + 16 <= C_Q_STATE  # the laws' 64-79 end before the timing's


# --- the position law: one dispatch ---------------------------------------------------------


@numba.njit(**INLINE)
def position_law(t, c, y, p, out, r, r_dot, r_ddot, pos_group, psi_d, att_w):
    """The position-loop law of every phase (approach, hover, tracking descent, climb-out),
    chosen by ``p.law`` (the module docstring has the contract every law meets). The
    fixed-time cascade and its comparator sliding laws: ``cascade.rpc_step``; the baselines:
    ``pid.pid_step`` (law "pid") and ``lqr.lqr_step`` (law "lqr")."""
    if PID and p.law == LAW_PID:
        pid_step(t, c, y, p, out, r, r_dot, r_ddot, pos_group, psi_d, att_w)
    elif LQR and p.law == LAW_LQR:
        lqr_step(t, c, y, p, out, r, r_dot, r_ddot, pos_group, psi_d, att_w)
    elif CASCADE:
        rpc_step(t, c, y, p, out, r, r_dot, r_ddot, pos_group, psi_d, att_w)


# --- the switch to the descent: hover criterion, quiescent gate -----------------------------


@numba.njit(**FAST)
def hover_reached(y, out, p, f):
    """Hover criterion: |dxi| < tol, |dxi_dot| < tol and |deta_1| < tol (docs/corrections.md §7), the
    attitude error against the reference the law tracked at the last sample (out.eta_1d);
    tolerances times f."""
    r = Y_REL
    e = np.sqrt((y[r] - p.x_d) ** 2 + (y[r + 1] - p.y_d) ** 2 + (y[r + 2] - p.z_d) ** 2)
    v = np.sqrt(y[r + 3] ** 2 + y[r + 4] ** 2 + y[r + 5] ** 2)
    a = 0.0
    for i in range(3):
        a += (y[6 + i] - out.eta_1d[i]) ** 2
    return e < f * p.hover_pos_tol and v < f * p.hover_vel_tol and np.sqrt(a) < f * p.hover_att_tol


@numba.njit(**STEP)
def hold_for_window(t, c, p, out, ready):
    """The quiescent-period gate between "the switch condition holds" (``ready``) and the
    descent: with ``p.timing`` quiescent, hold (out.holding, the engine counts the wait)
    until a fresh predictor sample finds the deck motion over the descent's window within
    the limits, or until ``p.q_timeout`` (then land anyway, or give the landing up: the
    helicopter keeps hovering, the run ends waved_off). Returns whether the descent starts now; ``ready`` itself
    with timing "ready"."""
    if not QUIESCENT or p.timing != TIMING_QUIESCENT:
        return ready
    state = c[C_Q_STATE]
    if state == Q_IDLE:
        if not ready:
            return False
        c[C_Q_STATE] = Q_HOLD
        c[C_Q_T0] = t
    elif state != Q_HOLD:
        out.holding = False
        return False
    go = c[C_Q_FRESH] == 1.0 and c[C_Q_OK] == 1.0
    c[C_Q_FRESH] = 0.0
    if not go and t - c[C_Q_T0] >= p.q_timeout:
        if p.q_timeout_action == TIMEOUT_LAND:
            go = True
        else:  # the landing is given up (as the hover fallback's wave-off)
            c[C_Q_STATE] = Q_ABANDONED
            c[C_GAVE_UP] = 1.0
            out.wave_offs += 1
            out.holding = False
            return False
    if go:
        c[C_Q_STATE] = Q_DONE
    out.holding = not go
    return go


# --- the approach ------------------------------------------------------------------------------


@numba.njit(**FAST)
def start_approach(c, y, p):
    """The approach reference of ``mission.approach_speed`` > 0: a straight line from the
    measured relative position to the hover point xi_d, flown at most at approach_speed
    with at most approach_accel (from the measured speed along the line)."""
    r = Y_REL
    ex, ey, ez = p.x_d - y[r], p.y_d - y[r + 1], p.z_d - y[r + 2]
    D = np.sqrt(ex * ex + ey * ey + ez * ez)
    c[C_APP_D] = D
    c[C_APP_Q] = 0.0
    if D > 0.0:
        c[C_APP_DIR], c[C_APP_DIR + 1], c[C_APP_DIR + 2] = ex / D, ey / D, ez / D
    v = y[r + 3] * c[C_APP_DIR] + y[r + 4] * c[C_APP_DIR + 1] + y[r + 5] * c[C_APP_DIR + 2]
    c[C_APP_V] = min(max(v, 0.0), p.app_speed)


@numba.njit(**INLINE)
def far_from_reference(c, y, p):
    """Whether the helicopter is more than ``mission.approach_replan`` from the approach
    reference (a gust beyond the authority blew it away): the approach then starts again
    from where it is, so it flies back at approach_speed instead of at whatever speed the
    position law would take."""
    D, q, r = c[C_APP_D], c[C_APP_Q], Y_REL
    back = max(D - q, 0.0)
    ex = y[r] - (p.x_d - c[C_APP_DIR] * back)
    ey = y[r + 1] - (p.y_d - c[C_APP_DIR + 1] * back)
    ez = y[r + 2] - (p.z_d - c[C_APP_DIR + 2] * back)
    return ex * ex + ey * ey + ez * ez > p.app_replan * p.app_replan


@numba.njit(**FAST)
def approach_reference(c, p):
    """Advance the approach reference one sample: its distance q along the line goes to the
    line's length D at a rate min(approach_speed, sqrt(2 a (D - q))) reached with
    |dq_dot/dt| <= a = approach_accel, so it arrives at xi_d with zero rate; then xi_d.
    Returns (r, r_dot, r_ddot) (3-tuples, deck-relative)."""
    D, q, v, T, a = c[C_APP_D], c[C_APP_Q], c[C_APP_V], p.T_s, p.app_accel
    if p.app_speed <= 0.0 or q >= D:
        return (p.x_d, p.y_d, p.z_d), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0)
    target = min(p.app_speed, np.sqrt(2.0 * a * max(D - q, 0.0)))
    dv = clamp(target - v, -a * T, a * T)
    v += dv
    q = min(q + T * v, D)
    if q >= D:
        v = 0.0
    c[C_APP_Q], c[C_APP_V] = q, v
    u = vec3(c, C_APP_DIR)
    back = D - q
    acc = dv / T
    return (
        (p.x_d - u[0] * back, p.y_d - u[1] * back, p.z_d - u[2] * back),
        (u[0] * v, u[1] * v, u[2] * v),
        (u[0] * acc, u[1] * acc, u[2] * acc),
    )


# --- the tracking descent ----------------------------------------------------------------------


@numba.njit(**FAST)
def descent_reference(c, p):
    """Advance the tracking descent's reference one sample: relative height z_r and rate
    v_r with |dv_r/dt| <= sink_accel, v_r -> -v_target(z_r), where
    v_target = v_td + (v_max - v_td) min(1, z_r / slow_height) (v_td at the deck), down to
    below_deck under the deck. Returns (r, r_dot, r_ddot) (3-tuples, deck-relative)."""
    z, vz, T = c[C_ZREF], c[C_VZREF], p.T_s
    frac = min(1.0, max(0.0, z / p.trk_slow_height))
    target = -(p.trk_td_sink_rate + (p.trk_sink_rate - p.trk_td_sink_rate) * frac)
    if z <= -p.trk_below_deck:
        target = 0.0
    dv = min(max(target - vz, -p.trk_sink_accel * T), p.trk_sink_accel * T)
    c[C_VZREF] = vz + dv
    c[C_ZREF] = max(z + T * c[C_VZREF], -p.trk_below_deck)
    return (p.x_d, p.y_d, c[C_ZREF]), (0.0, 0.0, c[C_VZREF]), (0.0, 0.0, dv / T)


@numba.njit(**INLINE)
def align_weight(y, p):
    """The roll/pitch alignment weight att_w of the tracking descent and the climb-out.
    Height band (``tracking.align_rate_deg_s`` = 0), by the measured relative height z: 0
    above align_height z_a, 1 from z_a / 4 down, linear between (the helicopter lags its
    reference, so the measured height decides). Time band (omega = align_rate > 0): the
    margin m = m_f + omega max(0, t_go - t_s) (m_f = align_margin, t_s = align_settle_s,
    t_go = :func:`time_to_go`): the roll and pitch commands may leave the deck's by as much
    as the attitude loop can take back, at omega, before the last t_s (in which the command
    filter and the attitude loop settle); att_w = (90 deg - m) / (90 deg - m_f), clipped to
    [0, 1]."""
    if p.trk_align_rate > 0.0:
        m = p.trk_align_margin + p.trk_align_rate * max(0.0, time_to_go(y, p) - p.trk_align_settle)
        return min(1.0, max(0.0, (0.5 * np.pi - m) / (0.5 * np.pi - p.trk_align_margin)))
    za = p.trk_align_height
    return min(1.0, max(0.0, (za - y[Y_REL + 2]) / (0.75 * za)))


@numba.njit(**FAST)
def descent_attitude(c, y, p):
    """The tracking descent's attitude commands: yaw from psi_1d to the deck's yaw as the
    reference sinks from its start height to align_height, and the roll/pitch alignment
    weight of :func:`align_weight`. Returns (psi_d, att_w)."""
    z, z0, za = c[C_ZREF], c[C_Z0], p.trk_align_height
    w_yaw = min(1.0, max(0.0, (z0 - z) / max(z0 - za, 1e-9))) if p.trk_align_yaw else 0.0
    return (1.0 - w_yaw) * p.psi_1d + w_yaw * y[17], align_weight(y, p)


# --- the wave-off ------------------------------------------------------------------------------


@numba.njit(**INLINE)
def climb_out_clears(y, p):
    """Whether a climb-out started now stays above the deck by design: the reference starts
    at the measured relative height z and rate v_z and accelerates upward at climb_accel
    a; the helicopter follows after its response time t_r (mission.wave_off_response_s), so
    its lowest point is z - v t_r - v^2 / (2 a) with v = max(0, -v_z); it must not be below
    mission.wave_off_clearance."""
    sink = max(0.0, -y[Y_REL + 5])
    return y[Y_REL + 2] - sink * p.wo_response - sink * sink / (2.0 * p.trk_climb_accel) >= p.wo_clearance


@numba.njit(**FAST)
def climb_reference(c, p):
    """Advance the climb-out reference one sample: from the measured state at the abort,
    its rate v_r goes to min(climb_rate, sqrt(2 a (z_d - z_r))) with |dv_r/dt| <= a =
    climb_accel, so it arrives at the hover height z_d with zero rate."""
    z, vz, T, a = c[C_ZREF], c[C_VZREF], p.T_s, p.trk_climb_accel
    target = min(p.trk_climb_rate, np.sqrt(2.0 * a * max(p.z_d - z, 0.0)))
    dv = clamp(target - vz, -a * T, a * T)
    c[C_VZREF] = vz + dv
    c[C_ZREF] = min(z + T * c[C_VZREF], p.z_d)
    if c[C_ZREF] >= p.z_d:
        c[C_VZREF] = 0.0
    return (p.x_d, p.y_d, c[C_ZREF]), (0.0, 0.0, c[C_VZREF]), (0.0, 0.0, dv / T)


@numba.njit(**FAST)
def wave_off_attitude(c, y, p):
    """The climb-out's attitude commands: the yaw command turns from its value at the abort
    back to psi_1d as the reference climbs from its abort height to z_d; the roll/pitch
    alignment is :func:`align_weight` (kept near the deck, blended out above it)."""
    w = min(1.0, max(0.0, (p.z_d - c[C_ZREF]) / max(p.z_d - c[C_WO_Z0], 1e-9)))
    return p.psi_1d + w * (c[C_WO_PSI] - p.psi_1d), align_weight(y, p)


@numba.njit(**INLINE)
def profile_sink(z, p):
    """The tracking descent's sink rate at relative height z: v_td + (v_max - v_td) min(1, z / z_s)."""
    return p.trk_td_sink_rate + (p.trk_sink_rate - p.trk_td_sink_rate) * min(1.0, max(z, 0.0) / p.trk_slow_height)


@numba.njit(**INLINE)
def time_to_go(y, p):
    """Time to touchdown t_go from the measured relative height z: along the tracking
    descent's sink profile (docs/controllers.md "The touchdown monitor"), at the measured sink
    rate (at least v_td) for the paper's descent."""
    h = max(y[Y_REL + 2] - p.td_z, 0.0)
    vt = p.trk_td_sink_rate
    if p.descent != DESCENT_TRACKING:
        return h / max(-y[Y_REL + 5], vt)
    vm, zs = p.trk_sink_rate, p.trk_slow_height
    k = (vm - vt) / zs
    if k <= 1e-9:
        return h / vt
    if h <= zs:
        return np.log1p(k * h / vt) / k
    return (h - zs) / vm + np.log(vm / vt) / k


@numba.njit(**INLINE)
def profile_height(s, p):
    """The relative height from which the tracking descent's sink profile reaches the
    touchdown height in s seconds (the inverse of :func:`time_to_go`)."""
    vt, vm, zs = p.trk_td_sink_rate, p.trk_sink_rate, p.trk_slow_height
    k = (vm - vt) / zs
    if k <= 1e-9:
        return p.td_z + vt * s
    s_slow = np.log1p(k * zs / vt) / k
    if s <= s_slow:
        return p.td_z + vt * np.expm1(k * s) / k
    return p.td_z + zs + vm * (s - s_slow)


@numba.njit(**INLINE)
def band_margin(s, p):
    """The largest roll/pitch command relative to the deck [rad] the descent allows at time
    to go s (:func:`align_weight`; at most the guard's tilt): the time band's
    m_f + omega max(0, s - t_s), or the height band's margin at the profile's height."""
    if p.trk_align_rate > 0.0:
        m = p.trk_align_margin + p.trk_align_rate * max(0.0, s - p.trk_align_settle)
    else:
        za = p.trk_align_height
        w = min(1.0, max(0.0, (za - profile_height(s, p)) / (0.75 * za)))
        m = (1.0 - w) * 0.5 * np.pi + w * p.trk_align_margin
    return min(m, p.guard_tilt_max)


MONITOR_STEPS = 20  # steps of the monitor's forward prediction
MONITOR_OMEGA = 2.0  # rad/s: the position loop of the prediction (critically damped)


@numba.njit(**FAST)
def predicted_offset(y, out, p, tgo, horizon):
    """The horizontal offset (x, y) from the target at touchdown that the monitor predicts:
    the relative position and velocity now, carried forward over t_go in MONITOR_STEPS
    steps under d(t) + u(t), where d(t) = d0 exp(-t / horizon) is the law's disturbance
    estimate out.d_hat_f[0:2] plus the thrust's horizontal acceleration when aligned with
    the deck (the estimate is trusted for about ``horizon``), and u(t) the
    best effort of a critically damped position loop (MONITOR_OMEGA) that cancels d,
    within the authority the attitude band leaves at that time to go,
    |u| <= g tan(band_margin(t_go - t)) (docs/controllers.md "The touchdown monitor")."""
    r = Y_REL
    R = R_t((y[15], y[16], y[8]))
    d0x = out.d_hat_f[0] + p.g * R[0][2] / R[2][2]
    d0y = out.d_hat_f[1] + p.g * R[1][2] / R[2][2]
    px, py = y[r] - p.x_d, y[r + 1] - p.y_d
    vx, vy = y[r + 3], y[r + 4]
    dt = tgo / MONITOR_STEPS
    w = MONITOR_OMEGA
    for k in range(MONITOR_STEPS):
        t = (k + 0.5) * dt
        f = np.exp(-t / horizon)
        dx, dy = d0x * f, d0y * f
        ux = -(w * w * px + 2.0 * w * vx) - dx
        uy = -(w * w * py + 2.0 * w * vy) - dy
        a = p.g * np.tan(band_margin(tgo - t, p))
        n = np.sqrt(ux * ux + uy * uy)
        if n > a:
            ux, uy = ux * a / n, uy * a / n
        vx += (dx + ux) * dt
        vy += (dy + uy) * dt
        px += vx * dt
        py += vy * dt
    return px, py


@numba.njit(**FAST)
def touchdown_prediction(c, y, out, p, horizon):
    """The touchdown monitor (docs/controllers.md "The touchdown monitor"): the ABORT_* bits
    of the touchdown limits the predicted touchdown breaks (0: none), from the measurement
    and the law's disturbance estimate (trusted for ``horizon`` seconds: abort_horizon in
    the descent, for ever in the gust gate), with t_go = :func:`time_to_go` and
    tau = min(t_go, abort_horizon):

    * radius: the offset of :func:`predicted_offset` (the position loop's best effort
      within the authority the attitude band leaves, against the estimated disturbance)
      beyond abort_radius (the paper's descent, which does not control x and y: position +
      velocity x tau);
    * sink rate: beyond abort_sink_rate, or (tracking descent) above the profile's rate by
      more than half the touchdown margin max_sink_rate - v_td;
    * tilt beyond abort_tilt; attitude: the tracking error |eta_1 - out.eta_1d| (roll,
      pitch) beyond abort_attitude, or (time band) a relative roll or pitch the band cannot
      take back by touchdown (|eta| - omega t_go > max_attitude_deg);
    * deck inclination: roll/pitch + rate x tau beyond max_deck_inclination."""
    r = Y_REL
    vz = y[r + 5]
    tgo = time_to_go(y, p)
    tau = min(tgo, p.abort_horizon)
    if p.descent == DESCENT_TRACKING:
        px, py = predicted_offset(y, out, p, tgo, horizon)
    else:  # the paper's descent does not control x, y: constant velocity
        px, py = y[r] + y[r + 3] * tau - p.x_d, y[r + 1] + y[r + 4] * tau - p.y_d
    track = max(abs(y[6] - out.eta_1d[0]), abs(y[7] - out.eta_1d[1]))  # the active law's reference
    deck_rate = matvec(R_r(vec3(y, 15)), vec3(y, 21))
    deck = max(abs(y[15] + deck_rate[0] * tau), abs(y[16] + deck_rate[1] * tau))
    mask = 0
    if np.sqrt(px * px + py * py) > p.abort_radius:
        mask |= ABORT_RADIUS
    excess = -vz - profile_sink(y[r + 2], p) if p.descent == DESCENT_TRACKING else 0.0
    if -vz > p.abort_sink_rate or excess > 0.5 * (p.td_max_sink - p.trk_td_sink_rate):
        mask |= ABORT_SINK
    if abs(y[6]) > p.abort_tilt or abs(y[7]) > p.abort_tilt:
        mask |= ABORT_TILT
    rel = max(abs(y[r + 6]), abs(y[r + 7]))
    if track > p.abort_attitude or (p.trk_align_rate > 0.0 and rel - p.trk_align_rate * tgo > p.td_max_att):
        mask |= ABORT_ATTITUDE
    if p.abort_att_lead > 0.0 and p.trk_align_rate > 0.0 and tgo <= p.trk_align_settle + p.abort_att_lead:
        lead = min(tgo, p.abort_att_lead)
        for i in range(2):  # the tracking error at its rate (eta_1_dot: the relative rate + the deck's)
            e = y[6 + i] - out.eta_1d[i]
            e_dot = y[r + 9 + i] + deck_rate[i] - (out.eta_1d[i] - c[C_ETA_D_PREV + i]) / p.T_s
            if abs(e + e_dot * lead) > p.td_max_att - p.trk_align_margin:
                mask |= ABORT_ATTITUDE
    if deck > p.max_deck_inclination:
        mask |= ABORT_DECK
    return mask


@numba.njit(**FAST)
def descent_monitor(t, c, y, p, out):
    """The monitor of a descent (``mission.wave_off``): above the decision height, a
    wave-off when :func:`touchdown_prediction` finds a limit broken and the climb-out clears
    the deck (:func:`climb_out_clears`); below it the descent is committed."""
    if y[Y_REL + 2] > p.decision_height:
        mask = touchdown_prediction(c, y, out, p, p.abort_horizon)
        if mask != 0 and climb_out_clears(y, p):
            start_wave_off(t, c, y, p, out, mask)


@numba.njit(**FAST)
def lull_gate(t, c, y, p, out):
    """The gust gate (``mission.gust_gate``) between the release of the descent (hover
    criterion, quiescent gate) and its start: hold the hover (out.holding) while
    :func:`touchdown_prediction` from the hover, with the estimated disturbance persisting
    through the whole descent, finds a limit broken (a gust the final attitude band could
    not hold, a drift, the deck), as the quiescent gate waits for the deck; descend in the
    first lull, or after gust_hold_timeout_s anyway (the monitor
    still watches the descent). Returns whether the descent starts now."""
    if c[C_LULL] == 0.0:
        c[C_LULL] = 1.0
        c[C_LULL_T0] = t
    if (
        not (WAVE_OFF and p.gust_gate)
        or touchdown_prediction(c, y, out, p, np.inf) == 0
        or t - c[C_LULL_T0] >= p.gust_hold_timeout
    ):
        c[C_LULL] = 0.0
        out.holding = False
        return True
    out.holding = True
    return False


@numba.njit(**FAST)
def start_descent(t, c, y, p, out):
    """Approach -> descent: the descent law takes over continuously."""
    out.phase = PHASE_DESCENT
    out.attempts += 1
    c[C_DWELL] = 0.0
    if p.descent == DESCENT_TRACKING:  # the sinking reference starts where the helicopter is
        c[C_ZREF] = y[Y_REL + 2]
        c[C_Z0] = y[Y_REL + 2]
        c[C_VZREF] = 0.0
    else:  # continuous hand-over: RAC observers start from the RPC estimates
        c[C_Z5] = y[Y_REL + 5]
        c[C_Z6] = c[C_Z2 + 2]
        for i in range(3):
            c[C_Z7 + i] = y[Y_REL + 9 + i]
            c[C_Z8 + i] = c[C_Z4 + i]


@numba.njit(**FAST)
def start_wave_off(t, c, y, p, out, mask):
    """Descent -> wave-off (``mask``: the monitor's ABORT_* bits): the climb-out reference
    starts from the measured relative height and rate, the yaw command from its last value
    (the helicopter's yaw after the paper's descent); after the paper's descent the RPC
    observers and filter restart from the measurement and the RAC estimates."""
    out.phase = PHASE_WAVE_OFF
    out.wave_offs += 1
    out.abort_mask |= mask
    c[C_Q_STATE] = Q_IDLE  # a retry waits for a new deck window (mission.timing)
    if out.attempts >= p.max_attempts:
        c[C_GAVE_UP] = 1.0
    c[C_ZREF] = y[Y_REL + 2]
    c[C_VZREF] = y[Y_REL + 5]
    c[C_WO_Z0] = y[Y_REL + 2]
    if p.descent == DESCENT_TRACKING:
        c[C_WO_PSI] = c[C_PSI_D]
    else:
        c[C_WO_PSI] = y[8]
        c[C_Z2 + 2] = c[C_Z6]  # the RAC estimates d_hat_3, d_hat_4 carry over
        for i in range(3):
            c[C_Z4 + i] = c[C_Z8 + i]
        c[C_RPC_RESTART] = 1.0


# --- the mission ---------------------------------------------------------------------------------


@numba.njit(**FAST)
def switch_to_descent(t, c, y, p, out):
    """In the approach: the hover-switch fallback, the switch condition (hover criterion
    held for hover_dwell, or t_switch) and the quiescent gate; starts the descent when they
    let it."""
    if p.hover_timeout > 0.0 and c[C_RELAXED] == 0.0 and t - c[C_T_APPROACH] > p.hover_timeout:
        if p.hover_fallback == FALLBACK_RELAX:
            c[C_RELAXED] = 1.0
        else:  # wave-off: the landing is given up, the helicopter holds the hover point
            c[C_GAVE_UP] = 1.0
            out.wave_offs += 1
    f = p.hover_relax if c[C_RELAXED] != 0.0 else 1.0
    if p.switch_mode == SWITCH_HOVER:  # the criterion must hold for hover_dwell without a break
        reached = hover_reached(y, out, p, f)
        c[C_DWELL] = c[C_DWELL] + p.T_s if reached else 0.0
        go = reached and c[C_DWELL] >= p.hover_dwell
    else:
        go = t >= p.t_switch
    if c[C_LULL] != 0.0 or hold_for_window(t, c, p, out, go and c[C_GAVE_UP] == 0.0):
        if lull_gate(t, c, y, p, out):  # mission.timing, then mission.gust_gate
            start_descent(t, c, y, p, out)


@numba.njit(**FAST)
def builtin_control(t, c, y, p, user, out):
    """The mission: approach under the position law to the hover point, switch (time or
    hover criterion, with the hover-timeout fallback), descend (the paper's RAC or the
    tracking descent), and, with ``mission.wave_off``, abort an unsafe descent, climb back
    and retry up to ``mission.max_attempts`` times.

    Phase (``out.phase``): approach (hover point), descent, wave-off (the climb-out).
    Touchdown is armed in every phase of a landing or descent mission (a contact is a
    physical event, recorded with the phase it happened in), never in the approach-only
    mission. With
    ``mission.timing = "quiescent"`` the switch waits in the hover for a predicted deck
    window (:func:`hold_for_window`, fed by :func:`deck_sample`). The ship acceleration
    the laws compensate is that of the landing spot (lever arm ``r_spot``; 0 for the
    paper's ship).
    """
    if OPEN_LOOP and p.law == LAW_OPEN_LOOP:
        open_loop_step(t, c, y, p, out)
        return
    if QUIESCENT and p.timing == TIMING_QUIESCENT:
        deck_sample(c, y, p)  # the deck-motion predictor, every sample from the first on
    if c[C_INIT] == 0.0:
        out.phase = PHASE_APPROACH
        c[C_T_APPROACH] = t
        c[C_PSI_D] = p.psi_1d
        for i in range(6):
            c[C_KHAT + i] = p.asmc_k0
        start_approach(c, y, p)
        if p.mission == MISSION_DESCENT:
            start_descent(t, c, y, p, out)
    elif out.phase == PHASE_APPROACH and p.mission != MISSION_APPROACH and c[C_GAVE_UP] == 0.0:
        switch_to_descent(t, c, y, p, out)
    elif WAVE_OFF and out.phase == PHASE_DESCENT and p.wave_off:
        descent_monitor(t, c, y, p, out)
    elif WAVE_OFF and out.phase == PHASE_WAVE_OFF and c[C_ZREF] >= p.z_d:
        out.phase = PHASE_APPROACH  # back at the hover height: hover, then retry
        c[C_T_APPROACH] = t
    if out.phase == PHASE_APPROACH:
        if p.app_speed > 0.0 and far_from_reference(c, y, p):
            start_approach(c, y, p)  # blown away (a gust beyond the authority): fly back
        if c[C_HOVER_SEEN] != 0.0:
            out.t_hover += p.T_s
        elif hover_reached(y, out, p, p.hover_relax):
            c[C_HOVER_SEEN] = 1.0
    out.touchdown_armed = p.mission != MISSION_APPROACH  # the approach-only mission never lands
    if RAC and out.phase == PHASE_DESCENT and p.descent != DESCENT_TRACKING:
        rac_step(t, c, y, p, out)
    else:
        if out.phase == PHASE_APPROACH:
            r, r_dot, r_ddot = approach_reference(c, p)
            psi_d, att_w, group = p.psi_1d, 0.0, np.int64(GROUP_POSITION)
        elif WAVE_OFF and out.phase == PHASE_WAVE_OFF:
            r, r_dot, r_ddot = climb_reference(c, p)
            psi_d, att_w = wave_off_attitude(c, y, p)
            group = np.int64(GROUP_TRACK if p.descent == DESCENT_TRACKING else GROUP_POSITION)
        else:
            r, r_dot, r_ddot = descent_reference(c, p)
            psi_d, att_w = descent_attitude(c, y, p)
            group = np.int64(GROUP_TRACK)
        c[C_PSI_D] = psi_d  # one call site: one compiled specialisation (group a run-time int64)
        c[C_ETA_D_PREV], c[C_ETA_D_PREV + 1] = out.eta_1d[0], out.eta_1d[1]  # the monitor's rate
        position_law(t, c, y, p, out, r, r_dot, r_ddot, group, psi_d, att_w)
    c[C_INIT] = 1.0
