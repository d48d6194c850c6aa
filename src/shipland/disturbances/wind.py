"""Steady wind and discrete gust, evaluated inside the simulation loop (numba).

Sec. 5 wind profile (the unnumbered wind equation of Section 5)::

    [W_x, W_y, W_z] = [W_phi, W_theta, W_psi]
        = [0.5 - 0.04 cos(0.5 t), 0.5 + 0.05 cos(0.5 t), 0.5 - 0.03 cos(0.5 t)]

The paper calls this "the combination of constant and '1-cosine' model", but it is a
constant plus a cosine, not the standard discrete 1-cosine gust. :func:`steady_wind`
implements the printed formula, with ``base`` = 0.5 (wind condition 1, "steady wind
disturbance 0.5 N") or 1.0 (wind condition 2, "1 N"; the cosine terms are kept unchanged,
an assumption), ``c = (0.04, 0.05, 0.03)`` and ``omega = 0.5`` rad/s. The same vector is
applied to the forces [N] and to the torques [N m]; the caller does that.

:func:`one_minus_cosine_gust` is a true discrete 1-cosine gust (not used by the paper's
printed profile; off unless the caller adds it).
"""

from __future__ import annotations

import math

import numba

from shipland.core.jit import INLINE
from shipland.core.vmath import cos3

__all__ = [
    "PAPER_WIND_BASE_CONDITION_1",
    "PAPER_WIND_BASE_CONDITION_2",
    "PAPER_WIND_C",
    "PAPER_WIND_OMEGA",
    "one_minus_cosine_gust",
    "steady_wind",
    "steady_wind3",
]

PAPER_WIND_BASE_CONDITION_1 = 0.5
PAPER_WIND_BASE_CONDITION_2 = 1.0
PAPER_WIND_C = (0.04, 0.05, 0.03)
PAPER_WIND_OMEGA = 0.5


@numba.njit(**INLINE)
def steady_wind(t, base, c_1, c_2, c_3, omega):
    """Sec. 5 wind profile.

    Returns (base - c_1 cos(omega t), base + c_2 cos(omega t), base - c_3 cos(omega t)).

    Paper values: base = 0.5 (condition 1) or 1.0 (condition 2), c = (0.04, 0.05, 0.03),
    omega = 0.5 rad/s. Returns the tuple (W1, W2, W3), applied to both the forces [N] and
    the torques [N m].
    """
    return _profile(math.cos(omega * t), base, c_1, c_2, c_3)


@numba.njit(**INLINE)
def _profile(co, base, c_1, c_2, c_3):
    # Eq.: Sec. 5 wind profile (unnumbered wind equation of Section 5)
    return base - c_1 * co, base + c_2 * co, base - c_3 * co


@numba.njit(**INLINE)
def steady_wind3(t_a, t_b, t_c, base, c_1, c_2, c_3, omega):
    """:func:`steady_wind` at three times (the RK4 stage times), one SIMD cosine call."""
    co = cos3(omega * t_a, omega * t_b, omega * t_c)
    return (_profile(co[0], base, c_1, c_2, c_3), _profile(co[1], base, c_1, c_2, c_3),
            _profile(co[2], base, c_1, c_2, c_3))


@numba.njit(**INLINE)
def one_minus_cosine_gust(t, amplitude, duration, t_start):
    """Discrete 1-cosine gust: (amplitude/2)(1 - cos(2 pi (t - t_start)/duration)).

    Non-zero only for ``t_start <= t <= t_start + duration``; ``amplitude`` is the PEAK
    value, reached at mid-window ``t_start + duration/2``. The gust and its first derivative
    are continuous at both edges (the second derivative jumps). Returns 0 when
    ``duration <= 0``.
    """
    if duration <= 0.0:
        return 0.0
    tau = t - t_start
    if tau < 0.0 or tau > duration:
        return 0.0
    # Standard discrete gust v = (V_m/2)(1 - cos(pi x/d_m)), 0 <= x <= 2 d_m, in time
    return 0.5 * amplitude * (1.0 - math.cos(2.0 * math.pi * tau / duration))
