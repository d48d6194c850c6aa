"""Per-axis sliding-mode control laws: the paper's fixed-time NTSM and two comparators.

All functions are scalar (one axis); the caller loops over the components of the
vector laws. Exponents are passed as floats:

* surface (16)/(22)/(33)/(34): ``a = m/n``, ``b = p/q``, ``c = q/p`` with
  ``1 < c < 2`` and ``a - b > 1`` (paper values 9/5, 7/9, 9/7, so ``a - b = 46/45``);
* reaching law: ``r1 = m'/n' > 1``, ``r2 = p'/q' < 1`` (paper 5/3, 5/9).

Power conventions (REVIEW §1): ``|e|^(a-b)`` (even numerator 46), ``sig(e, a-b-1)``
(odd numerator 1), ``|v|^(c-1)`` (even numerator 2), ``sig(v, 2-c)``, ``sig(kv, c)``.
Several powers of one base share one ``log|x|``.

Closed loop (own derivation, agrees with REVIEW §2.10). With ``e_dot = v`` and
``v_dot = F + Pi + d``, ``k_dot = -alpha_s (a-b) k^2 sig(e, a-b-1) v``, so

    s_dot = v + c |k v|^(c-1) (k v_dot - alpha_s (a-b) k^2 sig(e, a-b-1) v^2).

Substituting :func:`ntsm_fixed_time`, the ``v^2`` terms cancel, the ``sig(v, 2-c)``
term gives ``-c |kv|^(c-1) k (1/c) k^(-c) |v|^(2-c) sign v = -v`` and the reaching term
gives ``-|v|^(c-1) nu(v) G(s) = -mu(v) G(s)``, hence

    s_dot = -mu(v) G(s) + c |k v|^(c-1) k (d - d_hat).
"""

import math

import numba

from shipland.control.powers import mu_nu_from_x, sig


@numba.njit(cache=True, nogil=True, error_model="numpy")
def reaching_law(s, alpha_r, beta_r, r1, r2):
    """G(s) = alpha_r sig(s, r1) + beta_r sig(s, r2) (bracket of (18), Lemma 1 form)."""
    if s == 0.0:
        return 0.0
    ls = math.log(abs(s))
    return math.copysign(alpha_r * math.exp(r1 * ls) + beta_r * math.exp(r2 * ls), s)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _surface_terms(e, v, alpha_s, beta_s, a, b, c):
    """Shared pieces of (16): (s, k, k^(-c), sig(e, a-b-1), x = |v|^(c-1), |k v|^(c-1))."""
    ab = a - b
    if e == 0.0:
        e_ab = 0.0
        sig_e = 0.0
    else:
        e_ab = math.exp(ab * math.log(abs(e)))  # |e|^(a-b): even numerator, so k > 0 always
        sig_e = e_ab / e  # sig(e, a-b-1) = |e|^(a-b)/e (0 only if |e|^(a-b) underflows, |e| < 1e-300)
    den = alpha_s * e_ab + beta_s
    k = 1.0 / den  # Eq. (16): k = (alpha |e|^(a-b) + beta)^-1
    k_mc = math.exp(c * math.log(den))  # k^(-c)
    if v == 0.0:
        return e, k, k_mc, sig_e, 0.0, 0.0
    x = math.exp((c - 1.0) * math.log(abs(v)))  # |v|^(c-1), the mu argument
    kv_cm1 = x * den / k_mc  # |k v|^(c-1) = k^(c-1) |v|^(c-1)
    s = e + math.copysign(kv_cm1 * k * abs(v), v)  # Eq. (16)/(22)/(33)/(34): e + sig(k v, c)
    return s, k, k_mc, sig_e, x, kv_cm1


@numba.njit(cache=True, nogil=True, error_model="numpy")
def ntsm_surface(e, v, alpha, beta, a, b, c):
    """Nonsingular fixed-time terminal sliding surface s = e + sig(k v, c), Eq. (16)."""
    return _surface_terms(e, v, alpha, beta, a, b, c)[0]


@numba.njit(cache=True, nogil=True, error_model="numpy")
def ntsm_s_dot(e, v, v_dot, alpha_s, beta_s, a, b, c):
    """Analytic derivative of (16) along e_dot = v (corrected Eq. (17)).

    DEVIATION: (17) prints the exponent (m1-p1)/n1 - p1/q1 - 1 (= -1.378); the chain
    rule gives m1/n1 - p1/q1 - 1 = a - b - 1 (= 1/45). The factor (k v)^(q/p-1) has an
    even numerator and is |k v|^(c-1).
    """
    _, k, _, sig_e, _, kv_cm1 = _surface_terms(e, v, alpha_s, beta_s, a, b, c)
    return v + c * kv_cm1 * (k * v_dot - alpha_s * (a - b) * k * k * sig_e * v * v)  # Eq. (17)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def ntsm_fixed_time(e, v, F, d_hat, alpha_s, beta_s, alpha_r, beta_r, a, b, c, r1, r2, varpi):
    """Fixed-time NTSM law (18)/(23)/(35)/(36), corrected per REVIEW §2.10; returns (Pi, s).

    Pi = -F - d_hat + alpha_s (a-b) k sig(e, a-b-1) v^2
         - (1/c) k^(-c) sig(v, 2-c) - (1/c) k^(-c) nu(v) G(s).
    """
    s, k, k_mc, sig_e, x, _ = _surface_terms(e, v, alpha_s, beta_s, a, b, c)
    nu = mu_nu_from_x(x, varpi)[1]  # nu = mu |v|^(1-c), Eq. (19) times |v|^(1-c)
    G = reaching_law(s, alpha_r, beta_r, r1, r2)
    sig_v = v / x if v != 0.0 else 0.0  # sig(v, 2-c) = v |v|^(1-c)
    # DEVIATION: (18) prints exponent (m1-p1)/n1 - p1/q1 - 1 (-1.378, singular at e = 0)
    # and (23) prints (m3-p3)/n3 - 1 and dot-eta^[(2-q3)/p3]; the derivation gives
    # a-b-1 (1/45) and 2-c (5/7), as (35)/(36) print. "-d_dot_1" in (18) is the
    # estimate d_hat_1 = zeta_2. mu |v|^(1-c) is the single bounded nu (REVIEW §2.10).
    return (
        -F - d_hat + alpha_s * (a - b) * k * sig_e * v * v - k_mc / c * (sig_v + nu * G)  # Eq. (18)
    ), s


@numba.njit(cache=True, nogil=True, error_model="numpy")
def finite_time(e, v, F, d_hat, k_alpha, k_beta, gamma, rho):
    """Finite-time comparator of Remark 9 (reconstruction); returns (Pi, s).

    s = e + (1/k_beta) sig(v, gamma),  Pi = -F - d_hat - (k_beta/gamma) sig(v, 2-gamma)
    - k_alpha sig(s, rho), with 1 < gamma < 2 and 0 < rho < 1. Closed loop:
    s_dot = (gamma/k_beta) |v|^(gamma-1) (d - d_hat - k_alpha sig(s, rho)); on s = 0,
    e_dot = -k_beta^(1/gamma) sig(e, 1/gamma) (finite, not fixed, time).
    (REVIEW §2.15 writes "+ d - d_hat" inside the bracket with an overall minus sign; the
    derivation gives the opposite sign of the disturbance term. No effect when d = d_hat.)
    """
    # DEVIATION: Remark 9 prints a linear surface s = e + v/k_alpha, a term
    # k_beta (p/q) e^[2-p/q] and s^[m/n]: that has no finite-time property. This is the
    # Feng-Yu-Man NTSM reconstruction of REVIEW §2.15 (v in place of e, 2-q/p in place
    # of 2-p/q, nonlinear surface, reaching exponent rho < 1); vartheta_t = 1 (no faults).
    if v == 0.0:
        s = e
        sig_v = 0.0
    else:
        v_g = math.exp(gamma * math.log(abs(v)))  # |v|^gamma
        s = e + math.copysign(v_g, v) / k_beta  # Remark 9 surface (reconstructed)
        sig_v = v * abs(v) / v_g  # sig(v, 2-gamma)
    return -F - d_hat - k_beta / gamma * sig_v - k_alpha * sig(s, rho), s  # Remark 9 law


@numba.njit(cache=True, nogil=True, error_model="numpy")
def adaptive_smc(e, v, F, d_hat, c_lin, k_hat, phi):
    """Adaptive sliding-mode comparator standing in for reference [50]; returns (Pi, s).

    NOT the paper's law: [50] ("traditional adaptive sliding mode") is not specified in
    the paper, so this is the textbook reconstruction of REVIEW §2.15: s = v + c_lin e,
    Pi = -F - d_hat - c_lin v - k_hat sat(s/phi) with boundary layer phi, adapted by
    :func:`adaptive_smc_k_dot`. Pass d_hat = 0 for the "traditional" method without
    the disturbance observer. Closed loop: s_dot = d - d_hat - k_hat sat(s/phi).
    """
    # DEVIATION: reconstruction of the unspecified method [50] (REVIEW §2.15).
    s = v + c_lin * e
    y = s / phi
    sat = max(-1.0, min(1.0, y))
    return -F - d_hat - c_lin * v - k_hat * sat, s


@numba.njit(cache=True, nogil=True, error_model="numpy")
def adaptive_smc_k_dot(s, gamma_k):
    """Adaptation rate k_hat_dot = gamma_k |s| of :func:`adaptive_smc` (not from the paper).

    Without a dead zone k_hat grows monotonically (also inside the boundary layer).
    """
    return gamma_k * abs(s)
