"""sig, mu and nu (Eq. 19/24/37/38, docs/corrections.md §1, §2.10)."""

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from shipland.control.powers import mu_nu, sig

C = 9.0 / 7.0  # q1/p1
VARPI = 0.4

reals = st.floats(-1e6, 1e6, allow_nan=False)
exps = st.floats(0.0, 3.0)


@settings(deadline=None, max_examples=200)
@given(reals, exps)
def test_sig_is_odd_with_modulus_power(x, r):
    assert sig(-x, r) == -sig(x, r)
    assert math.isclose(abs(sig(x, r)), abs(x) ** r, rel_tol=1e-14) or x == 0.0
    assert math.copysign(1.0, sig(x, r)) == math.copysign(1.0, x) or x == 0.0


def test_sig_zero_even_for_negative_exponent():
    assert sig(0.0, 0.5) == 0.0
    assert sig(-0.0, -0.3) == 0.0
    assert sig(-8.0, 1.0 / 3.0) == -2.0


def _v_at_x(x, c=C):
    """Velocity with |v|^(c-1) = x."""
    return x ** (1.0 / (c - 1.0))


def test_nu_at_zero_and_mu_zero():
    mu, nu = mu_nu(0.0, C, VARPI)
    assert mu == 0.0
    assert nu == math.pi / (2 * VARPI)


def test_nu_continuous_at_band_edge():
    for sign in (1.0, -1.0):
        below = mu_nu(sign * _v_at_x(VARPI * (1 - 1e-9)), C, VARPI)
        above = mu_nu(sign * _v_at_x(VARPI * (1 + 1e-9)), C, VARPI)
        assert math.isclose(below[1], 1.0 / VARPI, rel_tol=1e-6)
        assert math.isclose(above[1], 1.0 / VARPI, rel_tol=1e-6)
        assert math.isclose(below[0], 1.0, rel_tol=1e-6) and above[0] == 1.0


def test_nu_continuous_near_zero():
    assert math.isclose(mu_nu(1e-30, C, VARPI)[1], math.pi / (2 * VARPI), rel_tol=1e-12)


@settings(deadline=None, max_examples=300)
@given(st.floats(-10.0, 10.0), st.sampled_from([0.1, 0.4, 1.0]), st.sampled_from([9 / 7, 1.5]))
def test_mu_range_nu_bound_and_product(v, varpi, c):
    mu, nu = mu_nu(v, c, varpi)
    assert 0.0 <= mu <= 1.0
    assert 0.0 <= nu <= math.pi / (2 * varpi) * (1 + 1e-15)
    if v != 0.0:  # nu = mu |v|^(1-c), computed here as two factors
        assert math.isclose(nu, mu * abs(v) ** (1 - c), rel_tol=1e-12)


def test_mu_even_in_v():
    """The mu argument |v|^(2/7) has an even numerator: mu(v) = mu(-v) (docs/corrections.md §0.2)."""
    for v in np.linspace(-0.1, 0.1, 41):
        assert mu_nu(v, C, VARPI) == mu_nu(-v, C, VARPI)
