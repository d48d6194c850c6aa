"""The small LTI tools used for the turbulence filters agree with scipy.signal exactly."""

import numpy as np
import pytest
import scipy.signal

from shipland.disturbances.lti import c2d_zoh, lfilter_columns, lfilter_tdf2, ss2tf, tf2ss
from shipland.disturbances.turbulence import shaping_filter


@pytest.mark.parametrize("form,L", [("x", 23.0), ("j", 3.0), ("j", 23.0)])
def test_matches_scipy_signal(form, L):
    num, den = shaping_filter(form, 2.0, L, 10.0)
    ours = tf2ss(num, den)
    ref = scipy.signal.tf2ss(num, den)
    for a, b in zip(ours, ref):
        assert np.array_equal(a, b)
    d_ours = c2d_zoh(*ours, 0.01)
    d_ref = scipy.signal.cont2discrete(ref, 0.01, method="zoh")[:4]
    for a, b in zip(d_ours, d_ref):
        assert np.allclose(a, b, rtol=1e-14, atol=1e-15)
    b_o, a_o = ss2tf(*d_ours)
    b_r, a_r = scipy.signal.ss2tf(*d_ref)
    assert np.allclose(b_o, b_r.ravel(), rtol=1e-12, atol=1e-15) and np.allclose(a_o, a_r)
    x = np.random.default_rng(0).standard_normal(500)
    zi = np.random.default_rng(1).standard_normal(len(a_o) - 1)
    y_ref, _ = scipy.signal.lfilter(b_o, a_o, x, zi=zi)
    assert np.array_equal(lfilter_tdf2(b_o, a_o, x, zi), y_ref)


@pytest.mark.slow
def test_simulation_does_not_import_scipy_signal():
    """scipy.signal costs ~1 s at import; a simulation with turbulence must not need it."""
    import subprocess
    import sys

    code = (
        "import sys; from shipland.config.scenario import load_scenario; "
        "from shipland.sim.simulate import simulate; "
        "simulate(load_scenario('rpc', ['sim.duration=0.05'])); "
        "print('scipy.signal' in sys.modules)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "False"


def test_columns_filter_each_column_as_on_its_own():
    """``lfilter_columns`` (the turbulence channels in one pass) gives each column exactly
    what scipy's lfilter gives it alone, for filters of every order it has a path for (the
    shaping filters' orders 2 and 3 with the state in locals, orders 1 and 4 in memory),
    with the input and output gains applied as separate products."""
    designs = [ss2tf(*c2d_zoh(*tf2ss(*shaping_filter(f, 1.0, L, 10.0)), 0.01)) for f, L in (("x", 23.0), ("j", 3.0))]
    designs += [
        (np.array([0.3, 0.2]), np.array([1.0, -0.5])),
        (np.array([0.1, 0.2, 0.1, 0.05, 0.02]), np.poly([0.5, -0.4, 0.3, 0.2])),
    ]
    rng = np.random.default_rng(2)
    x = rng.standard_normal((300, 4))
    g_in, g_out = np.array([0.7, 1.3, 1.1, 0.9]), np.array([2.0, 0.3, 1.5, 0.8])
    b, a, zi = np.zeros((4, 5)), np.zeros((4, 5)), np.zeros((4, 4))
    n = np.array([len(bc) for bc, _ in designs])
    assert list(n) == [3, 4, 2, 5]
    zs = [rng.standard_normal(k - 1) for k in n]
    for c, ((bc, ac), z) in enumerate(zip(designs, zs)):
        b[c, : n[c]], a[c, : n[c]], zi[c, : n[c] - 1] = bc, ac, z
        b[c, n[c] :] = a[c, n[c] :] = zi[c, n[c] - 1 :] = np.nan  # never read
    y = np.empty_like(x)
    lfilter_columns(b, a, n, x, zi, g_in, g_out, y)
    for c, ((bc, ac), z) in enumerate(zip(designs, zs)):
        ref = scipy.signal.lfilter(bc, ac, g_in[c] * x[:, c], zi=z)[0]
        assert np.array_equal(y[:, c], g_out[c] * ref), c
