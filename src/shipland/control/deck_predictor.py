"""Online deck-motion predictor: autoregressive models fitted by recursive least squares.

Each channel (deck-spot heave [m], roll [rad], pitch [rad]) has its own AR(p) model on
samples taken every ``dt`` seconds (decimated from the controller rate):

    y_n = sum_{j=1..p} a_j y_{n-j} + e_n,

with the coefficients a fitted online by recursive least squares with exponential
forgetting factor lam (effective memory 1/(1 - lam) samples), and the forecast made by
iterating the model on its own predictions, y_hat_{n+k} = sum_j a_j y_hat_{n+k-j}
(y_hat = measured for indices <= n). Defaults (docs/seas.md, measured with
``shipland.experiments.sea_prediction``): dt = 0.5 s (2 Hz), p = 60 (a 30 s memory, about
three roll periods), lam = 0.998 (500 samples = 250 s memory).

Why AR + RLS and not a Kalman filter on a wave-component model: the ship's response is a
narrow-band random process whose spectrum depends on the sea state, heading and speed,
which change during an approach. A Kalman filter on a sum of oscillators (as in
Triantafyllou, Bodson and Athans, IEEE J. Oceanic Eng. 8(1), 1983) needs those frequencies
and damping ratios (from the RAOs and a sea-spectrum estimate); fitting them online makes
the filter nonlinear (extended Kalman filter on the frequencies). An AR model is linear in
its parameters, needs no ship or sea model, is fitted exactly by RLS at O(p^2) per sample,
adapts through the forgetting factor, and its iterated forecast is the minimum-variance
linear predictor of a stationary process once p exceeds the spectrum's memory (the approach
of, e.g., Yumori, "Real time prediction of ship response to ocean waves using time series
analysis", OCEANS 1981). The limit of any such predictor is the same: the forecast of a
random sea decays toward zero over a few wave-group periods.

Everything here is compiled without numba's runtime (``core.jit.STEP``): the functions
allocate nothing (compilation would fail otherwise) and write into caller-provided arrays,
so they can run inside the compiled controller. State of one channel, a float64 vector of
:func:`state_size` (order) = 3 + order (order + 4) entries:

    [0] samples seen, [1] ring-buffer head (next slot), [2] scale (units of the channel),
    [3 : 3+p] coefficients a_1..a_p, [3+p : 3+p+p^2] covariance P (row-major),
    [3+p+p^2 : 3+2p+p^2] ring buffer of the last p samples (divided by scale),
    [3+2p+p^2 : 3+4p+p^2] scratch (P phi and the regressor phi).

Three channels form a (3, state_size(order)) array, :func:`predictor_size` elements.
"""

import math

import numba
import numpy as np

from shipland.core.jit import INLINE, STEP

N_CHANNELS = 3  #: deck-spot heave [m], roll [rad], pitch [rad]
#: default sampling interval [s], AR order and forgetting factor (docs/seas.md)
DEFAULT_DT = 0.5
DEFAULT_ORDER = 60
DEFAULT_LAMBDA = 0.998
MAX_ORDER = 200  #: largest AR order accepted
#: default channel scales: the sample units the covariance P0 refers to (1 m, 1 deg, 1 deg)
DEFAULT_SCALES = (1.0, math.radians(1.0), math.radians(1.0))
DEFAULT_P0 = 100.0
#: STANAG 4154-style landing limits: max |roll| [rad], max |pitch| [rad], rms heave rate [m/s]
LIMITS = (math.radians(2.5), math.radians(1.5), 1.0)

_I_N, _I_HEAD, _I_SCALE, _I_A = 0, 1, 2, 3


def state_size(order):
    """Length of one channel's state vector for an AR(order) model: 3 + order (order + 4)."""
    return 3 + order * (order + 4)


def default_trace_max(order, p0=DEFAULT_P0):
    """The anti-windup bound of :func:`rls_update` used by the study: the initial trace of P,
    order * p0."""
    return order * p0


def predictor_size(order):
    """Elements of the three-channel state, N_CHANNELS * state_size(order) (as (3, S))."""
    return N_CHANNELS * state_size(order)


@numba.njit(**STEP)
def rls_init(state, order, scale, p0):
    """Reset one channel: no samples, a = 0, P = p0 I, samples divided by ``scale``."""
    for i in range(state.shape[0]):
        state[i] = 0.0
    state[_I_SCALE] = scale
    ip = _I_A + order
    for i in range(order):
        state[ip + i * order + i] = p0


@numba.njit(**INLINE)
def _hist(state, order, j):
    """Sample y_{n-j} (scaled) for j = 0 .. order-1, n the latest sample."""
    head = int(state[_I_HEAD])
    k = (head - 1 - j) % order
    return state[_I_A + order + order * order + k]


@numba.njit(**STEP)
def rls_update(state, order, lam, y, trace_max):
    """Add sample y (channel units) and update the AR coefficients by RLS; returns the
    one-step prediction error (scaled units; 0 before ``order`` samples were seen).

    RLS with forgetting: phi = [y_{n-1} .. y_{n-p}], e = y_n - a.phi,
    k = P phi / (lam + phi' P phi), a += k e, P = (P - k phi' P) / lam. Anti-windup: the
    division by lam is skipped while trace(P) would exceed ``trace_max`` (a narrow-band
    signal leaves directions of P unexcited, which forgetting would inflate).
    """
    p = order
    ia, ip, ih = _I_A, _I_A + p, _I_A + p + p * p
    iq, iphi = ih + p, ih + 2 * p
    z = y / state[_I_SCALE]
    n = state[_I_N]
    err = 0.0
    if n >= p:
        for j in range(p):
            state[iphi + j] = _hist(state, p, j)
        pred = 0.0
        for j in range(p):
            pred += state[ia + j] * state[iphi + j]
        err = z - pred
        # P phi, each sum over j in ascending order; P is exactly symmetric (below), so row j
        # of P is its column j and the sums run along contiguous rows (vectorised over i)
        for i in range(p):
            state[iq + i] = 0.0
        for j in range(p):
            pj = state[iphi + j]
            for i in range(p):
                state[iq + i] += state[ip + j * p + i] * pj
        den = lam
        for i in range(p):
            den += state[iphi + i] * state[iq + i]
        for i in range(p):
            state[ia + i] += state[iq + i] / den * err
        tr = 0.0
        for i in range(p):
            tr += state[ip + i * p + i] - state[iq + i] * state[iq + i] / den
        inv = 1.0 / lam if tr / lam <= trace_max else 1.0
        # P = (P - k phi' P) / lam: entry (i, j) and (j, i) are the same operations on the same
        # values (q_i q_j = q_j q_i), so P stays exactly symmetric from its diagonal start
        for i in range(p):
            qi = state[iq + i]
            for j in range(p):
                state[ip + i * p + j] = (state[ip + i * p + j] - qi * state[iq + j] / den) * inv
    head = int(state[_I_HEAD])
    state[ih + head] = z
    state[_I_HEAD] = (head + 1) % p
    state[_I_N] = n + 1.0
    return err


@numba.njit(**STEP)
def ar_predict(state, order, n_steps, out):
    """Iterated forecast: out[k] = y_hat_{n+k+1} (channel units), k = 0 .. n_steps-1.

    Before ``order`` samples were seen the forecast holds the last sample (0 if none)."""
    p = order
    ia = _I_A
    sc = state[_I_SCALE]
    if state[_I_N] < p:
        last = 0.0
        if state[_I_N] > 0:
            last = _hist(state, p, 0) * sc
        for k in range(n_steps):
            out[k] = last
        return
    for k in range(n_steps):
        s = 0.0
        for j in range(p):  # y_hat_{n+k+1} = sum_j a_{j+1} y_{n+k-j}
            m = k - 1 - j  # index into out of y_{n+k-j} (negative: measured history)
            v = out[m] / sc if m >= 0 else _hist(state, p, -m - 1)
            s += state[ia + j] * v
        out[k] = s * sc


@numba.njit(**STEP)
def predictor_init(state, order, scales, p0):
    """Reset the three-channel state (3, state_size(order)) with channel ``scales`` (3,)."""
    for c in range(N_CHANNELS):
        rls_init(state[c], order, scales[c], p0)


@numba.njit(**STEP)
def predictor_update(state, order, lam, heave, roll, pitch, trace_max):
    """Feed one decimated sample of deck-spot heave [m], roll [rad] and pitch [rad]."""
    rls_update(state[0], order, lam, heave, trace_max)
    rls_update(state[1], order, lam, roll, trace_max)
    rls_update(state[2], order, lam, pitch, trace_max)


@numba.njit(**STEP)
def predictor_predict(state, order, n_steps, out):
    """Forecast all channels: out[c, k] at t_now + (k + 1) dt, out of shape (3, >= n_steps)."""
    for c in range(N_CHANNELS):
        ar_predict(state[c], order, n_steps, out[c])


@numba.njit(**INLINE)
def _seq(state, order, pred, k):
    """Heave sequence z_k: z_k = pred[0, k-1] for k >= 1, the measured y_{n+k} for k <= 0."""
    if k >= 1:
        return pred[0, k - 1]
    return _hist(state[0], order, -k) * state[0, _I_SCALE]


@numba.njit(**STEP)
def deck_window(state, order, pred, n_pred, dt, k0, k1, out):
    """Landing-window quantities over samples k0..k1 (times t_now + k dt, 0 <= k0 <= k1 <=
    n_pred) of a forecast ``pred`` (3, >= n_pred) from :func:`predictor_predict`:

        out[0] = max |roll| [rad], out[1] = max |pitch| [rad],
        out[2] = rms heave velocity [m/s], out[3] = max |heave velocity| [m/s].

    k = 0 is the latest measurement. Heave velocity by the fourth-order central difference
    (z_{k-2} - 8 z_{k-1} + 8 z_{k+1} - z_{k+2}) / (12 dt) (second order, then one-sided, at
    the forecast's end); it reads two samples before k0 from the measured history.
    Requires order >= 3. Returns 1 if the window fits the forecast, 0 otherwise (out zeroed).
    """
    for i in range(4):
        out[i] = 0.0
    if k0 < 0 or k1 < k0 or k1 > n_pred or order < 3:
        return 0
    for k in range(k0, k1 + 1):
        for c in (1, 2):
            v = abs(pred[c, k - 1]) if k >= 1 else abs(_hist(state[c], order, -k) * state[c, _I_SCALE])
            if v > out[c - 1]:
                out[c - 1] = v
        if k + 2 <= n_pred:
            v = (
                _seq(state, order, pred, k - 2)
                - 8.0 * _seq(state, order, pred, k - 1)
                + 8.0 * _seq(state, order, pred, k + 1)
                - _seq(state, order, pred, k + 2)
            ) / (12.0 * dt)
        elif k + 1 <= n_pred:
            v = (_seq(state, order, pred, k + 1) - _seq(state, order, pred, k - 1)) / (2.0 * dt)
        else:
            v = (_seq(state, order, pred, k) - _seq(state, order, pred, k - 1)) / dt
        out[2] += v * v
        if abs(v) > out[3]:
            out[3] = abs(v)
    out[2] = math.sqrt(out[2] / (k1 - k0 + 1))
    return 1


@numba.njit(**STEP)
def deck_window_rate(state, order, pred, k0, k1, out):
    """:func:`deck_window` for a predictor whose channel 0 is the heave *velocity* [m/s]
    (the built-in controller's choice: measured directly, zero-mean, no differencing): over
    forecast samples k0..k1 (k = 0 the latest measurement, 0 <= k0 <= k1 <= pred's length),
    out = [max |roll|, max |pitch|, rms heave velocity, max |heave velocity|]."""
    for i in range(4):
        out[i] = 0.0
    if k0 < 0 or k1 < k0 or k1 > pred.shape[1]:
        return 0
    for k in range(k0, k1 + 1):
        for ch in range(3):
            if k >= 1:
                v = pred[ch, k - 1]
            else:
                v = _hist(state[ch], order, -k) * state[ch, _I_SCALE]
            if ch == 0:
                out[2] += v * v
                if abs(v) > out[3]:
                    out[3] = abs(v)
            elif abs(v) > out[ch - 1]:
                out[ch - 1] = abs(v)
    out[2] = math.sqrt(out[2] / (k1 - k0 + 1))
    return 1


@numba.njit(**STEP)
def quiescent(window, max_roll, max_pitch, max_heave_rate_rms):
    """True when a :func:`deck_window` result is inside the limits (rad, rad, m/s rms)."""
    return window[0] <= max_roll and window[1] <= max_pitch and window[2] <= max_heave_rate_rms


def make_predictor(order=DEFAULT_ORDER, scales=DEFAULT_SCALES, p0=DEFAULT_P0):
    """A fresh (3, state_size(order)) state, initialised (Python helper, allocates)."""
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or not 3 <= order <= MAX_ORDER:
        raise ValueError(f"order = {order!r} must be an integer in [3, {MAX_ORDER}]")
    if not (np.isfinite(p0) and p0 > 0):
        raise ValueError(f"p0 = {p0!r} must be > 0")
    state = np.zeros((N_CHANNELS, state_size(int(order))))
    predictor_init(state, int(order), np.asarray(scales, float), float(p0))
    return state


def run_predictor(
    samples, order=DEFAULT_ORDER, lam=DEFAULT_LAMBDA, n_steps=20, scales=DEFAULT_SCALES, p0=DEFAULT_P0, trace_factor=1.0
):
    """Offline driver: feed samples (3, n) one by one and forecast n_steps after each.

    Returns forecasts (n, 3, n_steps): forecasts[m, c, k] predicts samples[c, m + k + 1].
    trace_max = trace_factor * default_trace_max(order, p0) (see :func:`rls_update`)."""
    if not (0.0 < lam <= 1.0):
        raise ValueError(f"lam = {lam!r} must be a forgetting factor in (0, 1]")
    state = make_predictor(order, scales, p0)
    samples = np.ascontiguousarray(samples, dtype=float)
    out = np.zeros((samples.shape[1], N_CHANNELS, n_steps))
    _run(state, int(order), float(lam), samples, int(n_steps), out, trace_factor * default_trace_max(order, p0))
    return out


@numba.njit(**STEP)
def _run(state, order, lam, samples, n_steps, out, trace_max):
    for m in range(samples.shape[1]):
        predictor_update(state, order, lam, samples[0, m], samples[1, m], samples[2, m], trace_max)
        predictor_predict(state, order, n_steps, out[m])
