"""Quiescent-period timing's deck-motion side (``mission.timing = "quiescent"``): where the
deck-motion predictor lives in the built-in controller's private state c, its warm-up on the
ship's own motion record, and its sample of the measured deck motion with the landing
window it evaluates. The gate that holds the descent for that window is the mission's
(``control.mission.hold_for_window``)."""

import numba

from shipland.control import deck_predictor as dp
from shipland.control.cascade import vec3
from shipland.core.jit import INLINE, STEP
from shipland.core.layout import N_C, TIMING_QUIESCENT
from shipland.models.rotations import R_t, cross

# quiescent-period timing (mission.timing = "quiescent"): slots 80-95 of c, then the deck-motion
# predictor from index N_C on (``predictor_layout``; ``builtin_state_size``)
C_Q_STATE = 80  # Q_IDLE, Q_HOLD (switch condition met, waiting), Q_DONE, Q_ABANDONED
C_Q_T0 = 81  # time the hold began [s]
C_Q_COUNT = 82  # controller samples seen (decimation to the predictor rate)
C_Q_FRESH = 83  # 1 after a predictor sample whose window was evaluated
C_Q_OK = 84  # 1 if that window was within the limits (the window itself: the
# predictor's last 4 floats, ``predictor_layout``)
Q_IDLE, Q_HOLD, Q_DONE, Q_ABANDONED = 0.0, 1.0, 2.0, 3.0


def predictor_layout(order, n_window):
    """Where the deck-motion predictor lives in the private state c: (offset, stride, buf,
    size): three AR(order) channel states of ``stride`` = deck_predictor.state_size(order)
    floats from ``offset`` = N_C, then the forecast (3, buf = n_window) and the window (4);
    ``size`` = the whole c the built-in controller then needs (AR(60): 11 655 floats,
    91 kB per run)."""
    stride = dp.state_size(order)
    buf = n_window
    return N_C, stride, buf, N_C + 3 * stride + 3 * buf + 4


def builtin_state_size(p):
    """Length of the built-in controller's private state for the nominal record ``p``:
    ``layout.N_C`` (96), or the predictor's ``predictor_layout`` size with quiescent timing."""
    if int(p["timing"]) != TIMING_QUIESCENT:
        return N_C
    return predictor_layout(int(p["pred_order"]), int(p["q_n_window"]))[3]


@numba.njit(**INLINE)
def _predictor_init(st, p):
    """The three AR/RLS channel states (heave velocity in m/s, roll and pitch in rad) at rest."""
    for ch in range(3):
        dp.rls_init(st[ch], p.pred_order, 1.0 if ch == 0 else 0.017453292519943295, p.pred_p0)


@numba.njit(**STEP)
def deck_prewarm(c, p, record):
    """Feed the deck-motion predictor the ship's own motion record before the flight
    (``control.deck_predictor.ship_record_s``): rows of (spot heave velocity [m/s], deck roll,
    pitch [rad]) at the predictor's rate, the last one a predictor sample before t = 0, as
    :func:`deck_sample` would have measured them; the flight's first sample continues the
    series. The ship's motion does not depend on the helicopter: its motion system runs long
    before the helicopter arrives. Call it on a zeroed ``c`` before the run."""
    order, off, S = p.pred_order, p.pred_offset, p.pred_stride
    st = c[off : off + 3 * S].reshape((3, S))
    _predictor_init(st, p)
    for j in range(record.shape[0]):
        dp.predictor_update(st, order, p.pred_lambda, record[j, 0], record[j, 1], record[j, 2], p.pred_trace_max)
    c[C_Q_COUNT] = record.shape[0] * p.pred_every  # a whole number of predictor samples


@numba.njit(**INLINE)
def deck_sample(c, y, p):
    """Every ``p.pred_every`` controller samples: feed the deck-motion predictor
    (``control.deck_predictor``, AR/RLS) the measured landing-spot heave velocity
    [R_t2 (V_2 + Omega_2 x r)]_z, deck roll phi_2 and pitch theta_2 (ship states of y only),
    forecast ``q_n_window`` samples and evaluate the landing window over them
    (C_Q_FRESH, C_Q_OK; the window stays in the predictor's block). Nothing is declared before ``pred_warmup`` samples.
    The count is inlined into the controller's step; the predictor sample is a call."""
    n = c[C_Q_COUNT]
    c[C_Q_COUNT] = n + 1.0
    if int(n) % p.pred_every == 0:  # n counts samples (a whole number): integer arithmetic
        _predictor_sample(c, y, p, n == 0.0)


@numba.njit(**STEP)
def _predictor_sample(c, y, p, first):
    """One sample of :func:`deck_sample` (``first``: the run's first, the predictor still unset)."""
    order, off, S, nb = p.pred_order, p.pred_offset, p.pred_stride, p.pred_buf
    st = c[off : off + 3 * S].reshape((3, S))
    if first:
        _predictor_init(st, p)
    eta2 = vec3(y, 15)
    w = cross(vec3(y, 21), (p.r_spot_x, p.r_spot_y, p.r_spot_z))
    R = R_t(eta2)
    vz = R[2][0] * (y[18] + w[0]) + R[2][1] * (y[19] + w[1]) + R[2][2] * (y[20] + w[2])
    dp.predictor_update(st, order, p.pred_lambda, vz, eta2[0], eta2[1], p.pred_trace_max)
    pred = c[off + 3 * S : off + 3 * S + 3 * nb].reshape((3, nb))
    win = c[off + 3 * S + 3 * nb : off + 3 * S + 3 * nb + 4]
    dp.predictor_predict(st, order, p.q_n_window, pred)
    ok = dp.deck_window_rate(st, order, pred, 0, p.q_n_window, win) == 1
    ok = ok and st[0, 0] >= p.pred_warmup
    ok = ok and dp.quiescent(win, p.q_max_roll, p.q_max_pitch, p.q_max_heave_rate)
    c[C_Q_FRESH] = 1.0
    c[C_Q_OK] = 1.0 if ok else 0.0
