r"""Atmospheric turbulence: the shaping filters of Sec. 5 and their sampled realisations.

Setup-time code (numpy / scipy). A realisation is generated once per run at a fixed
sample rate and looked up (zero-order hold) inside the simulation loop.

Shaping filters (Sec. 5, "The transfer function of the shaping filter are [43]")
--------------------------------------------------------------------------------
With ``q = V_wind / L``, the two forms are the standard rational approximations of the
von Karman spectra (longitudinal "x" form, lateral/vertical "j" form)::

    T_x(s) = g_x (1.258 s + 5.033 q) / (s^2 + 6.829 q s + 5.033 q^2)
    T_j(s) = g_j (2.208 s^2 + 17.855 q s + 6.498 q^2)
                 / (s^3 + 12.836 q s^2 + 19.466 q^2 s + 6.498 q^3)

The coefficients are those of
``H_u = sigma sqrt(2L/(pi V)) (1 + 0.25 tau s) / (1 + 1.357 tau s + 0.1987 tau^2 s^2)`` and
``H_v = sigma sqrt(L/(pi V)) (1 + 2.7478 tau s + 0.3398 tau^2 s^2) /
(1 + 2.9958 tau s + 1.9754 tau^2 s^2 + 0.1539 tau^3 s^3)`` (tau = L/V), divided through by
the leading denominator coefficient: x form 1/0.1987 = 5.033, 0.25/0.1987 = 1.258,
1.357/0.1987 = 6.829; j form 0.3398/0.1539 = 2.208, 2.7478/0.1539 = 17.855,
1/0.1539 = 6.498, 1.9754/0.1539 = 12.836 and 2.9958/0.1539 = 19.466.

DEVIATION (printed T_j): the paper prints the T_j denominator as
``s^3 + 12.836 q s^2 + 6.498 q^3`` (no s^1 term). That polynomial fails Routh's criterion
(a missing coefficient): for L = 23 m, V = 10 m/s its poles are -5.598 and
+0.0085 +/- 0.309j, for L = 3 m -42.92 and +0.065 +/- 2.367j, so the printed filter is
unstable and has no stationary output. The von Karman coefficients give the missing term
``19.466 q^2 s``, which is restored here. ``printed=True`` builds the printed (unstable)
polynomial, for the test that documents the typo. (The T_x form is printed correctly.)

Normalisation (the paper states neither the white-noise intensity nor a gain convention)
----------------------------------------------------------------------------------------
The white noise ``w(t)`` has two-sided power spectral density ``S_w``, i.e.
``E[w(t) w(t + tau)] = S_w delta(tau)``, so that an output ``y = T w`` has variance
``(1/2 pi) int_{-inf}^{inf} |T(j omega)|^2 S_w d omega`` (equivalently
``int_0^inf 2 S_w |T(j 2 pi f)|^2 df`` with a one-sided spectrum in Hz).

* ``normalization="std"`` (default): gains ``g_x = sigma sqrt(2 q / pi)`` and
  ``g_j = sigma sqrt(q / pi)`` (the MIL-F-8785C / MIL-HDBK-1797 von Karman convention),
  driven by white noise with two-sided PSD ``S_w = pi``. The output standard deviation is
  then sigma times the exact ratios (independent of q, obtained by integrating
  ``|T(j omega)|^2 S_w`` in closed form, i.e. the H2 norm)::

      x form: std / sigma = sqrt((1.258^2 + 5.033) / 6.829)           = 0.98424877
      j form: std / sigma = sqrt(H2^2 of the unit-q j filter)          = 0.98100120
              with H2^2 = (b2^2 a0 a1 + (b1^2 - 2 b0 b2) a0 + b0^2 a2) / (2 a0 (a1 a2 - a0))
                        = 0.96236336  (b = 2.208, 17.855, 6.498; a = 12.836, 19.466, 6.498)

  The ~1.6 % / 1.9 % shortfall is the error of the rational approximation of the exact
  von Karman spectrum (whose variance is exactly sigma^2).

* ``normalization="paper"``: the literal printed gain ``g = sigma sqrt(q)`` with
  unit-intensity white noise ``S_w = 1``::

      x form: std / sigma = sqrt((1.258^2 + 5.033) / (2 * 6.829))     = 0.69596898
      j form: std / sigma = 0.98100120  (identical to "std": q/pi * pi = q * 1)

  So in the j form the two conventions produce statistically identical outputs; they
  differ only in the x form, by a factor 1/sqrt(2).

These ratios are returned by :func:`std_ratio`.

Discrete realisation
--------------------
The white noise is held constant over each sample interval ``h = 1/rate_hz``; the
discrete sample ``w_k = sqrt(S_w * rate_hz) N(0, 1)`` has the variance that matches the
continuous PSD (held noise with the same low-frequency PSD ``S_w``). Each filter is
discretised exactly for that zero-order-hold input (:func:`discretize`) and the initial
filter state is drawn from the stationary covariance of the discrete system (discrete
Lyapunov equation), so the realisation is stationary from its first sample (no start-up
transient). Sample k is the value of the turbulence on ``[k/rate_hz, (k+1)/rate_hz)``.

Random-number order (prefix property): all initial filter states are drawn first
(``N_STATES = 16`` standard normals, channel by channel), then the driving noise as a
``(n_samples, 6)`` array in time-major order. The realisation is therefore a fixed function
of (rng state, rate, sample index): a longer ``duration`` extends the sequence and leaves
its beginning unchanged.

Channels (6): forces x, y, z [N] and torques phi, theta, psi [N m]. The T_x form is used
for x and phi, the T_j form for y, z, theta, psi ("the model can be extended to rotational
velocity components in the same form": the phi/theta/psi assignment is an assumption).
Default length scales ``L = (23, 3, 23, 23, 3, 23)`` m (L_x = L_z = L_phi = L_psi = 23 m,
L_y = L_theta = 3 m), ``V_wind = 10`` m/s. The outputs are added directly to the force
[N] and torque [N m] disturbances (the units of sigma are not given by the paper).
"""

from __future__ import annotations

import functools
import math

import numpy as np

from shipland.disturbances.lti import c2d_zoh, lfilter_columns, ss2tf, tf2ss

__all__ = [
    "CHANNELS",
    "CHANNEL_FORMS",
    "DEFAULT_L",
    "DEFAULT_V_WIND",
    "N_STATES",
    "discretize",
    "filter_poles",
    "mil_low_altitude",
    "noise_psd",
    "shaping_filter",
    "std_ratio",
    "turbulence_realization",
    "velocity_turbulence_realization",
]

CHANNELS: tuple[str, ...] = ("x", "y", "z", "phi", "theta", "psi")
CHANNEL_FORMS: tuple[str, ...] = ("x", "j", "j", "x", "j", "j")
DEFAULT_L: tuple[float, ...] = (23.0, 3.0, 23.0, 23.0, 3.0, 23.0)
DEFAULT_V_WIND: float = 10.0
_ORDER = {"x": 2, "j": 3}
N_STATES: int = sum(_ORDER[f] for f in CHANNEL_FORMS)  # 16 initial-state normals

_NORMALIZATIONS = ("std", "paper")


def _check_form(form: str) -> None:
    if form not in _ORDER:
        raise ValueError(f"form must be 'x' or 'j', got {form!r}")


def _check_normalization(normalization: str) -> None:
    if normalization not in _NORMALIZATIONS:
        raise ValueError(f"normalization must be 'std' or 'paper', got {normalization!r}")


def noise_psd(normalization: str = "std") -> float:
    """Two-sided PSD ``S_w`` of the driving white noise: pi ("std") or 1 ("paper")."""
    _check_normalization(normalization)
    return math.pi if normalization == "std" else 1.0


def _gain(form: str, sigma: float, q: float, normalization: str) -> float:
    if normalization == "paper":
        return sigma * math.sqrt(q)
    if form == "x":
        return sigma * math.sqrt(2.0 * q / math.pi)
    return sigma * math.sqrt(q / math.pi)


def _denominator(form: str, q: float, printed: bool) -> np.ndarray:
    if form == "x":
        return np.array([1.0, 6.829 * q, 5.033 * q**2])
    if printed:
        # As printed in Sec. 5 (typo): no s^1 term -> unstable.
        return np.array([1.0, 12.836 * q, 0.0, 6.498 * q**3])
    # DEVIATION: the printed T_j denominator lacks the 19.466 q^2 s term (1.9754/0.1539 of
    # the von Karman approximation); without it the filter is unstable (Routh), so it is
    # restored here. printed=True gives the literal polynomial.
    return np.array([1.0, 12.836 * q, 19.466 * q**2, 6.498 * q**3])


def shaping_filter(
    form: str,
    sigma: float,
    L: float,
    V_wind: float,
    normalization: str = "std",
    printed: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """Continuous-time shaping filter T(s) = num(s)/den(s), coefficients highest power first.

    ``form`` is "x" (2nd order, longitudinal) or "j" (3rd order, lateral/vertical);
    ``q = V_wind / L``. See the module docstring for the gain conventions ("std": gain
    sigma*sqrt(2q/pi) or sigma*sqrt(q/pi) with noise PSD pi; "paper": sigma*sqrt(q) with
    unit noise PSD) and for ``printed`` (the unstable printed T_j denominator).
    """
    _check_form(form)
    _check_normalization(normalization)
    if not (L > 0.0 and V_wind > 0.0):
        raise ValueError("L and V_wind must be positive")
    if not sigma >= 0.0:
        raise ValueError("sigma must be non-negative")
    # Eq.: Sec. 5 shaping filters T_x(s), T_j(s) (unnumbered), q = V_wind / L
    q = V_wind / L
    g = _gain(form, float(sigma), q, normalization)
    if form == "x":
        num = g * np.array([1.258, 5.033 * q])
    else:
        num = g * np.array([2.208, 17.855 * q, 6.498 * q**2])
    return num, _denominator(form, q, printed)


def filter_poles(form: str, L: float, V_wind: float, printed: bool = False) -> np.ndarray:
    """Poles [rad/s] of the shaping filter (roots of its denominator)."""
    _check_form(form)
    if not (L > 0.0 and V_wind > 0.0):
        raise ValueError("L and V_wind must be positive")
    return np.roots(_denominator(form, V_wind / L, printed))


def discretize(num: np.ndarray, den: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Exact zero-order-hold discretisation (step ``h`` [s]) of num(s)/den(s).

    Returns the discrete state-space matrices (A, B, C, D) with
    ``x_{k+1} = A x_k + B u_k``, ``y_k = C x_k + D u_k`` for an input held constant on
    each interval.
    """
    if not h > 0.0:
        raise ValueError("h must be positive")
    return c2d_zoh(*tf2ss(num, den), h)


def std_ratio(form: str, normalization: str = "std") -> float:
    """Exact stationary std/sigma of the continuous filter output (independent of q).

    Computed from the H2 norm (continuous Lyapunov equation) of the unit-sigma filter with
    q = 1, scaled by the noise PSD; see the module docstring for the closed forms.
    """
    import scipy.linalg

    num, den = shaping_filter(form, 1.0, 1.0, 1.0, normalization)
    a, b, c, _ = tf2ss(num, den)
    p = scipy.linalg.solve_continuous_lyapunov(a, -b @ b.T)
    return float(math.sqrt(noise_psd(normalization) * (c @ p @ c.T).item()))


def _psd_sqrt(p: np.ndarray) -> np.ndarray:
    p = 0.5 * (p + p.T)
    try:
        return np.linalg.cholesky(p)
    except np.linalg.LinAlgError:
        w, v = np.linalg.eigh(p)
        return v * np.sqrt(np.clip(w, 0.0, None))


@functools.lru_cache(maxsize=256)
def _channel_design(
    form: str, L: float, V_wind: float, rate_hz: float, normalization: str
) -> tuple[np.ndarray, np.ndarray, np.ndarray, float]:
    """Unit-sigma discrete design for the transposed-direct-form-II filter (lfilter).

    Returns (b, a, S, noise_std) where (b, a) is the exact ZOH discrete transfer function,
    S a square root of the stationary covariance of lfilter's state (transposed direct
    form II, i.e. observer canonical form), and noise_std = sqrt(S_w * rate_hz).
    """
    import scipy.linalg

    num, den = shaping_filter(form, 1.0, L, V_wind, normalization)
    ad, bd, cd, dd = discretize(num, den, 1.0 / rate_hz)
    b, a = ss2tf(ad, bd, cd, dd)
    b = np.asarray(b, dtype=float).ravel()
    a = np.asarray(a, dtype=float).ravel()
    b, a = b / a[0], a / a[0]
    n = len(a) - 1
    # lfilter state z: y_k = b0 u_k + z_0; z_i <- z_{i+1} + b_{i+1} u_k - a_{i+1} y_k.
    a_z = np.zeros((n, n))
    a_z[:, 0] = -a[1:]
    a_z[np.arange(n - 1), np.arange(1, n)] = 1.0
    noise_var = noise_psd(normalization) * rate_hz
    # Stationary covariance: solved in the (better conditioned) state-space realisation and
    # mapped to the lfilter state by z = O_z^{-1} O_x x (O = observability matrices; O_z is
    # unit lower triangular). Solving the Lyapunov equation directly in the observer form
    # loses ~5e-6 relative accuracy for poles close to z = 1.
    p_x = scipy.linalg.solve_discrete_lyapunov(ad, noise_var * (bd @ bd.T))
    o_x = np.vstack([cd @ np.linalg.matrix_power(ad, i) for i in range(n)])
    e1 = np.zeros((1, n))
    e1[0, 0] = 1.0
    o_z = np.vstack([e1 @ np.linalg.matrix_power(a_z, i) for i in range(n)])
    t_zx = scipy.linalg.solve_triangular(o_z, o_x, lower=True, unit_diagonal=True)
    p_z = t_zx @ p_x @ t_zx.T
    s = _psd_sqrt(p_z)
    for arr in (b, a, s):
        arr.setflags(write=False)
    return b, a, s, math.sqrt(noise_var)


def turbulence_realization(
    rng: np.random.Generator,
    duration: float,
    rate_hz: float,
    sigma,
    L=DEFAULT_L,
    V_wind: float = DEFAULT_V_WIND,
    normalization: str = "std",
) -> np.ndarray:
    """Stationary sampled turbulence, shape ``(floor(duration*rate_hz) + 2, 6)``.

    Columns: forces x, y, z [N], torques phi, theta, psi [N m] (forms x, j, j, x, j, j).
    Row k is the value held on ``[k/rate_hz, (k+1)/rate_hz)``. ``sigma`` and ``L`` are
    scalars or length-6 arrays. The draws are: ``N_STATES`` normals for the stationary
    initial filter states, then the ``(n_samples, 6)`` noise array in time-major order,
    so the same rng state and rate give the same leading samples for any duration.
    """
    return _realize(rng, duration, rate_hz, sigma, L, V_wind, normalization, CHANNEL_FORMS)


def _realize(rng, duration, rate_hz, sigma, L, V_wind, normalization, forms):
    """Stationary sampled outputs of the shaping filters ``forms`` (one column each)."""
    if not duration >= 0.0:
        raise ValueError("duration must be non-negative")
    if not rate_hz > 0.0:
        raise ValueError("rate_hz must be positive")
    _check_normalization(normalization)
    nch = len(forms)
    sigma = np.broadcast_to(np.asarray(sigma, dtype=float), (nch,))
    L = np.broadcast_to(np.asarray(L, dtype=float), (nch,))
    if np.any(sigma < 0.0) or not np.all(np.isfinite(sigma)):
        raise ValueError("sigma must be finite and non-negative")
    # floor(duration * rate) + 2; the 1e-9 guards against 0.29*100 = 28.999999999999996.
    n_samples = math.floor(duration * rate_hz + 1e-9) + 2
    designs = [_channel_design(f, float(l), float(V_wind), float(rate_hz), normalization) for f, l in zip(forms, L)]
    z0 = rng.standard_normal(sum(_ORDER[f] for f in forms))
    w = rng.standard_normal((n_samples, nch))
    orders = np.array([len(d[0]) for d in designs])  # coefficients per channel (filter order + 1)
    m = int(orders.max())
    b, a, zi = np.zeros((nch, m)), np.zeros((nch, m)), np.zeros((nch, m - 1))
    i0 = 0
    for ch, (bc, ac, s, _) in enumerate(designs):
        n = s.shape[0]
        b[ch, : n + 1], a[ch, : n + 1] = bc, ac
        zi[ch, :n] = s @ z0[i0 : i0 + n]
        i0 += n
    out = np.empty((n_samples, nch))
    lfilter_columns(b, a, orders, w, zi, np.array([d[3] for d in designs]), sigma.astype(float), out)
    return out


# --------------------------------------------------------------------------------------
# Velocity turbulence (m/s): the same von Karman filters, MIL-HDBK-1797 low-altitude model
# --------------------------------------------------------------------------------------
#: forms of the velocity channels [u (along the mean wind), v (across), w (vertical)]
VELOCITY_FORMS: tuple[str, ...] = ("x", "j", "j")
FT = 0.3048  #: m per ft
#: the low-altitude model holds below 1000 ft; the height is floored at 10 ft (3.05 m),
#: below which the formulas' scales (L_w = h) stop describing the flow around a hull
LOW_ALTITUDE_MAX_M = 1000.0 * FT
LOW_ALTITUDE_MIN_M = 10.0 * FT


def mil_low_altitude(h, W20):
    """MIL-F-8785C / MIL-HDBK-1797 low-altitude turbulence (h < 1000 ft) at height ``h`` [m]
    for the mean wind speed ``W20`` [m/s] at 20 ft: (sigma (3,), L (3,)) for [u, v, w].

    With h in feet: L_w = h, L_u = L_v = h / (0.177 + 0.000823 h)^1.2 (ft);
    sigma_w = 0.1 W20, sigma_u = sigma_v = sigma_w / (0.177 + 0.000823 h)^0.4.
    ``h`` is clipped to [10 ft, 1000 ft] (the model's range; below 10 ft see
    ``LOW_ALTITUDE_MIN_M``).
    """
    if not (np.isfinite(W20) and W20 >= 0.0):
        raise ValueError(f"W20 = {W20!r} must be finite and >= 0")
    h_ft = float(np.clip(h, LOW_ALTITUDE_MIN_M, LOW_ALTITUDE_MAX_M)) / FT
    c = 0.177 + 0.000823 * h_ft
    L_uv = h_ft / c**1.2 * FT
    sigma_w = 0.1 * W20
    sigma_uv = sigma_w / c**0.4
    return np.array([sigma_uv, sigma_uv, sigma_w]), np.array([L_uv, L_uv, h_ft * FT])


def velocity_turbulence_realization(rng, duration, rate_hz, sigma, L, V, normalization="std"):
    """Stationary sampled velocity turbulence [m/s], shape ``(floor(duration*rate_hz) + 2, 3)``:
    columns [u (along the mean wind), v (across it), w (vertical)], forms (x, j, j) of the
    von Karman filters of this module, q = V / L per channel (Taylor's frozen turbulence
    carried past the helicopter at the mean air speed ``V`` [m/s], > 0). Draws as in
    :func:`turbulence_realization` (the same prefix property)."""
    if not (np.isfinite(V) and V > 0.0):
        raise ValueError(f"V = {V!r} must be finite and > 0")
    return _realize(rng, duration, rate_hz, sigma, L, V, normalization, VELOCITY_FORMS)
