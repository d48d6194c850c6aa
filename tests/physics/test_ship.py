"""Ship model (Eqs. 5, 6) and sea states (Table 2), integrated with the engine's RK4.

Expected values come from closed-form solutions of Eq. (6) and from Table 2 typed in
here: surge/sway are first-order lags to T_x/d11 and T_y/d22 with time constant
m11/d11 = m22/d22 = 1 s; heave, roll and pitch are acceleration-level sinusoids
zeta sin(vartheta t + varrho) with zeta = A (2 pi f)^2, whose displacement has
amplitude A and no secular drift only with the consistent initial rates
-(zeta/vartheta) cos(varrho) (docs/corrections.md §2.6, §5).
"""

import numba
import numpy as np
import pytest

from shipland.config.scenario import load_scenario
from shipland.sim.initial import to_state
from shipland.sim.records import pack_truth
from shipland.models.ship import paper_wave, ship_rhs
from shipland.sim.kernel.integrator import make_rk4

# Table 2 (displacement amplitudes: m, deg, deg; frequencies Hz) -- [heave, roll, pitch]
TABLE_2 = {"2": ((0.137, 0.216, 0.399), (0.082, 0.114, 0.086)), "6": ((1.652, 2.59, 4.791), (0.082, 0.114, 0.086))}
# docs/corrections.md §5: zeta = A vartheta^2
TABLE2_ZETA = {"2": (0.03637, 1.934e-3, 2.033e-3), "6": (0.4385, 2.319e-2, 2.442e-2)}
PHASES = (0.3, 1.0, 2.0)  # heave, roll, pitch; cos = 0.955, 0.540, -0.416 (all drift)
H = 0.01


@numba.njit
def _ship_f(t, x, u, w, p, out):
    ship_rhs(t, x, p, out, 0, paper_wave(t, p))


_rk4 = make_rk4(_ship_f)


def _integrate(x0, p, h, n):
    """RK4 trajectory rows [t, x (12)] at every step 0..n (Python loop over the compiled
    step: compiling a whole njit driver over the 200-field record costs ~10 s)."""
    out = np.empty((n + 1, 13))
    x = x0.copy()
    xn = np.empty(12)
    u = np.zeros(4)
    w = np.zeros(6)
    out[0, 0] = 0.0
    out[0, 1:] = x
    for k in range(n):
        _rk4(k * h, x, u, w, w, w, p, h, xn)
        x, xn = xn, x
        out[k + 1, 0] = (k + 1) * h
        out[k + 1, 1:] = x
    return out


def ship_case(sea="2", rates="consistent", thrust=True, extra=()):
    over = [
        f'ship.sea_state="{sea}"',
        "ship.random_phases=false",
        f"ship.phases=[{PHASES[0]}, {PHASES[1]}, {PHASES[2]}]",
        f'ship.initial_rates="{rates}"',
        *extra,
    ]
    if not thrust:
        over += ["ship.T_x=0.0", "ship.T_y=0.0"]
    sc = load_scenario("rpc", over)
    varrho = np.array(PHASES)
    return pack_truth(sc, varrho), to_state(sc, varrho)[0][12:24].copy()


def run(p, x0, T):
    return _integrate(x0, p, H, int(round(T / H)))


def fit(t, y, omega):
    """Least squares y ~ c0 + c1 t + a sin(omega t) + b cos(omega t): (amplitude, slope)."""
    A = np.column_stack([np.ones_like(t), t, np.sin(omega * t), np.cos(omega * t)])
    c = np.linalg.lstsq(A, y, rcond=None)[0]
    return np.hypot(c[2], c[3]), c[1]


@pytest.mark.slow
def test_surge_sway_first_order_lag():
    p, x0 = ship_case("calm")
    tr = run(p, x0, 10.0)
    t = tr[:, 0]
    u_ss, v_ss = 100.0 / 150.0, -50.0 / 150.0  # T_x/d11, T_y/d22 (Table 1)
    np.testing.assert_allclose(tr[:, 7], u_ss * (1 - np.exp(-t)), atol=1e-9)
    np.testing.assert_allclose(tr[:, 8], v_ss * (1 - np.exp(-t)), atol=1e-9)
    i1 = int(round(1.0 / H))  # one time constant: 63.2 %
    assert tr[i1, 7] / u_ss == pytest.approx(1 - np.exp(-1), rel=1e-8)
    assert tr[-1, 7] == pytest.approx(u_ss, rel=1e-4)
    assert tr[-1, 8] == pytest.approx(v_ss, rel=1e-4)
    np.testing.assert_array_equal(tr[:, 12], 0.0)  # T_z = 0, m11 = m22: no yaw
    # calm sea, zero yaw: xi_2 = xi_2(0) + integral of [u2, v2]
    np.testing.assert_allclose(tr[:, 1], 1.0 + u_ss * (t - 1 + np.exp(-t)), atol=1e-9)
    np.testing.assert_allclose(tr[:, 2], 1.0 + v_ss * (t - 1 + np.exp(-t)), atol=1e-9)


@pytest.mark.slow
def test_ship_reaches_rac_start_at_14_35_s():
    """docs/corrections.md §7: from (1, 1) the ship is at the RAC start (9.9, -3.45) after 14.35 s."""
    p, x0 = ship_case("calm")
    tr = run(p, x0, 14.35)
    assert tr[-1, 1] == pytest.approx(9.9, abs=2e-3)
    assert tr[-1, 2] == pytest.approx(-3.45, abs=2e-3)


@pytest.mark.slow
def test_yaw_rate_decays_with_d33():
    p, x0 = ship_case("calm", extra=["initial.Omega_2=[0.0, 0.0, 0.2]"])
    tr = run(p, x0, 3.0)
    np.testing.assert_allclose(tr[:, 12], 0.2 * np.exp(-tr[:, 0] * 100.0 / 100.0), atol=1e-9)
    np.testing.assert_allclose(tr[:, 6], 0.2 * (1 - np.exp(-tr[:, 0])), atol=1e-8)  # psi_2


@pytest.mark.parametrize("sea", ["2", "6"])
def test_zeta_from_table_2(sea):
    p, _ = ship_case(sea)
    A, f = TABLE_2[sea]
    A = np.array([A[0], np.radians(A[1]), np.radians(A[2])])
    w = 2 * np.pi * np.array(f)
    np.testing.assert_allclose([p.vartheta_1, p.vartheta_2, p.vartheta_3], w, rtol=1e-14)
    np.testing.assert_allclose([p.zeta_1, p.zeta_2, p.zeta_3], A * w**2, rtol=1e-13)
    np.testing.assert_allclose([p.zeta_1, p.zeta_2, p.zeta_3], TABLE2_ZETA[sea], rtol=2e-3)
    np.testing.assert_allclose([p.varrho_1, p.varrho_2, p.varrho_3], PHASES)


@pytest.mark.parametrize("sea", ["2", "6"])
def test_consistent_rates_no_drift(sea):
    """Consistent initial rates: heave, roll and pitch displacements are sinusoids of the
    Table 2 amplitude (within 1 %) with no secular drift. Surge/sway thrust is off so
    that the inertial heave is not mixed with the pitch x surge kinematic term."""
    p, x0 = ship_case(sea, "consistent", thrust=False)
    A, f = TABLE_2[sea]
    A = np.array([A[0], np.radians(A[1]), np.radians(A[2])])
    w = 2 * np.pi * np.array(f)
    np.testing.assert_allclose([x0[8], x0[9], x0[10]], -(A * w) * np.cos(PHASES), rtol=1e-12)
    T = 120.0  # ~10 periods
    tr = run(p, x0, T)
    t = tr[:, 0]
    n_per = [int(round(2 * np.pi / w[j] * 9 / H)) for j in range(3)]  # 9 whole periods
    for j, col in enumerate((9, 10, 11)):  # w2, p2, q2: zero-mean rates
        assert abs(tr[: n_per[j], col].mean()) < 1e-3 * A[j] * w[j]
    for j, col in enumerate((3, 4, 5)):  # z_2, phi_2, theta_2
        amp, slope = fit(t, tr[:, col], w[j])
        assert amp == pytest.approx(A[j], rel=1e-2)
        # no secular drift: over 120 s less than 0.2 % of A (SS2) / 2 % of A (SS6, where
        # the inertial heave cos(theta2) cos(phi2) w2 carries a slow beat at
        # vartheta_3 - vartheta_1 = 0.025 rad/s), and < 1 % of the zero-rate drift slope
        assert abs(slope) * T < (2e-3 if sea == "2" else 2e-2) * A[j]
        assert abs(slope) < 1e-2 * A[j] * w[j] * abs(np.cos(PHASES[j]))
        assert abs(tr[:, col].mean() - A[j] * np.sin(PHASES[j])) < 0.1 * A[j]


@pytest.mark.parametrize("sea", ["2", "6"])
def test_paper_zero_rates_drift(sea):
    """The paper's zero initial rates: the mean rate is (zeta/vartheta) cos(varrho) != 0,
    so the displacement drifts linearly (docs/corrections.md §2.6)."""
    p, x0 = ship_case(sea, "zero", thrust=False)
    np.testing.assert_array_equal(x0[6:12], 0.0)
    A, f = TABLE_2[sea]
    A = np.array([A[0], np.radians(A[1]), np.radians(A[2])])
    w = 2 * np.pi * np.array(f)
    T = 24.0
    tr = run(p, x0, T)
    t = tr[:, 0]
    expected = A * w * np.cos(PHASES)  # (zeta / vartheta) cos(varrho)
    for j, (rate_col, disp_col) in enumerate(((9, 3), (10, 4), (11, 5))):
        # body rates are exact: w2 = (zeta/vartheta)(cos rho - cos(vartheta t + rho))
        r_exact = A[j] * w[j] * (np.cos(PHASES[j]) - np.cos(w[j] * t + PHASES[j]))
        np.testing.assert_allclose(tr[:, rate_col], r_exact, atol=1e-9 * A[j] * w[j] + 1e-12)
        amp, slope = fit(t, tr[:, disp_col], w[j])
        assert np.sign(slope) == np.sign(expected[j])
        tol = 0.02 if sea == "2" else 0.15  # SS6 angles grow large: Euler coupling
        assert slope == pytest.approx(expected[j], rel=tol)
        assert abs(slope) * T > 0.5 * A[j]  # the drift is not small
    # with consistent rates the same window shows (almost) no drift: what is left is the
    # slow beat of cos(theta2) cos(phi2) w2 (heave) at vartheta_1 - vartheta_3 (SS6: 0.3 % of
    # the zero-rate slope)
    p, x0 = ship_case(sea, "consistent", thrust=False)
    tr = run(p, x0, T)
    for j, col in enumerate((3, 4, 5)):
        _, slope = fit(tr[:, 0], tr[:, col], w[j])
        assert abs(slope) < 1e-2 * abs(expected[j])


@pytest.mark.parametrize("name", ["rpc", "mc-sea-ss5-d2"])
def test_ship_ratios_are_the_quotients_of_the_run_s_own_fields(name):
    """Eq. (6)'s constant quotients travel in the truth record (derived once, not per RK4
    stage): in every realised run, uncertainty drawn, they are the quotients of that run's
    own Table 1 fields, bit for bit (a draw or a setting that changed a field after the
    derivation would fail here)."""
    from shipland.sim.realize import realize_run
    from shipland.sim.records import SHIP_RATIOS

    sc = load_scenario(name, ["ship.m_22=1.7e6"])
    for run in range(3):
        pt = realize_run(sc, run).pt
        for field, (num, den) in SHIP_RATIOS.items():
            top = pt[num[0]] - pt[num[1]] if isinstance(num, tuple) else pt[num]
            assert pt[field] == top / pt[den], field
        assert pt["m22_m11"] == np.float64(1.7e6) / pt["m_11"]
