"""The spectral ship through the engine (``ship.model = "spectral"``).

A 600 s approach over a sea-state-5 spectral sea (frigate at 15 kn, bow seas, 256 wave
components; the helicopter only follows): the integrated ship's heave, roll and pitch must
follow the analytic wave sums of the run (rebuilt from its seed by
``sim.realize.ship_motion``). A 3-hour record of the ship alone through the engine's plant
step: it still follows the sums, its Welch spectra match |RAO|^2 S(omega) mapped to the
encounter frequency, and the run's sea has the configured Hs. The landing spot: the
logged relative state is taken at the lever arm, and the ship acceleration the controller
compensates is the spot's (finite differences). A calm spectral ship with a zero lever arm is
the calm paper ship. Fixed seeds throughout.
"""

import math

import numba
import numpy as np
import pytest
from scipy.signal import welch

from shipland.config.scenario import encounter_speed, load_scenario
from shipland.core import layout as L
from shipland.disturbances import sea
from shipland.models.relative import ship_inertial_acceleration
from shipland.models.ship import ship_accelerations
from shipland.sim.realize import realize, ship_motion
from shipland.sim.records import pack_truth
from shipland.sim.kernel.integrator import rk4_plant
from shipland.sim.kernel.loop import Inputs
from shipland.sim.kernel.plant import exogenous3, plant_input
from shipland.sim.simulate import simulate
from support.frames import Rt as _rt  # the independent numpy R_t (docs/frames.md)

LONG = [
    'mission.mode="approach"',
    "sim.duration=600",
    "sim.log_rate_hz=10",
    "ship.spectral.components=256",
    "dispersion.initial_position_std=0",
    "dispersion.initial_velocity_std=0",
    "dispersion.initial_attitude_std=0",
]


@pytest.fixture(scope="module")
def long_run():
    sc = load_scenario("mc-sea-ss5", LONG)
    res = simulate(sc, runs=[3], root_seed=7)
    assert res.status(0) == "completed", res.reason(0)
    return sc, res, ship_motion(sc, 3, 7)


def _records(res):
    return (res.series("xi_2_z"), res.series("eta_2_phi"), res.series("eta_2_theta"))


@pytest.mark.slow
def test_integrated_ship_follows_the_analytic_sum(long_run):
    """Heave, roll and pitch of the integrated ship (RK4 at 1 kHz on the 50 Hz Hermite
    table, at 15 kn: the Eq. (6) rows are solved for the seakeeping accelerations) equal the
    run's analytic sums within 3e-6 of their rms over 600 s (measured 6e-7: the knots'
    (omega h)^4 error integrates to a slow drift; 2.4e-5 with 20 Hz knots)."""
    sc, res, motion = long_run
    t = res.series("t")
    exact = motion.motion(t, 0)
    for rec, ex in zip(_records(res), exact):
        err = np.max(np.abs(rec - ex)) / np.std(ex)
        assert err < 3e-6, err
    # the ship moves at the encounter speed: steady surge U = ship.spectral.speed (the surge
    # row couples to the wave rates; its RK4 residual is 3e-9 of U)
    assert np.allclose(res.series("V_2_x"), encounter_speed(sc), rtol=1e-7)  # 3e-9 measured


def _expected_band_variance(sc, edges):
    """Variance of heave, roll, pitch in encounter-frequency bands from the continuous
    |H(omega)|^2 S(omega) over the components' band [0.5, 5] omega_p (head/bow seas: omega_e
    increases with omega, so a band in omega_e is an interval in omega)."""
    sp = sc.ship.spectral
    Hs, Tp = sp.hs_tp()
    wp = 2 * math.pi / Tp
    w = np.linspace(0.5 * wp, 5.0 * wp, 40001)
    we = sea.encounter_frequency(w, encounter_speed(sc), sp.heading_deg)
    assert np.all(np.diff(we) > 0)
    H = sea.rao_table(sp.rao_file).transfer(w, sp.heading_deg, we)[:, list(sea.HRP)]
    dens = np.abs(H.T) ** 2 * sea.spectrum(sp.spectrum, w, Hs, Tp, sp.gamma)  # per d omega
    dw = np.gradient(w)
    out = np.zeros((3, len(edges) - 1))
    for j in range(len(edges) - 1):
        m = (we >= edges[j]) & (we < edges[j + 1])
        out[:, j] = np.sum(dens[:, m] * dw[m], axis=1)
    return out


@numba.njit
def _ship_only(x0, pt, sea_table, h, n_steps, every, out):
    """The engine's plant step (its exogenous input at the RK4 stage times,
    ``exogenous3``, and its RK4 step, ``rk4_plant``) for the ship alone: the helicopter
    part of the state is reset every step (the ship's equations do not read it), so a
    3-hour record needs no controller. out[j] = (xi_2z, phi_2, theta_2) at t = j every h."""
    x = x0.copy()
    n = x.shape[0]
    xn, k1, k2, k3, k4, xs = (np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n))
    inp = Inputs(pt, np.zeros((0, 6)), sea_table, np.zeros((0, 12)), np.zeros((0, 6)), np.zeros((0, 0, 0, 6)))
    u = plant_input(x, (pt.m * pt.g, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), pt)  # held: the rotor wrench once
    for k in range(n_steps + 1):
        t = k * h
        if k % every == 0:
            out[k // every, 0] = x[14]
            out[k // every, 1] = x[15]
            out[k // every, 2] = x[16]
        if k == n_steps:
            break
        w, wm, w1 = exogenous3(t, h, k, x, pt, inp, (0.0, 0.0, 0.0))
        rk4_plant(t, x, u, w, wm, w1, pt, h, n, xn, k1, k2, k3, k4, xs)
        for i in range(12, 24):
            x[i] = xn[i]


@pytest.fixture(scope="module")
def ship_record():
    """3 hours of the spectral ship (SS5, 15 kn, bow seas, 256 components), 100 Hz RK4
    through the engine's plant step, sampled at 10 Hz; with the run's analytic motion."""
    sc = load_scenario(
        "mc-sea-ss5",
        [
            'mission.mode="approach"',
            "sim.duration=10800",
            "sim.dt=0.01",
            "sim.control_rate_hz=100",
            "sim.log_rate_hz=1",
            "ship.spectral.components=256",
        ],
    )
    pt, x0, _, _, _, table = realize(sc, 5, 11)
    n = sc.n_steps
    out = np.empty((n // 10 + 1, 3))
    _ship_only(x0, pt, table, sc.sim.dt, n, 10, out)
    return sc, out, ship_motion(sc, 5, 11)


@pytest.mark.slow
def test_ship_only_record_follows_the_analytic_sum(ship_record):
    """Over 3 hours (100 Hz RK4) the ship stays within 1e-4 of the rms of the analytic sums
    (measured ~1e-5: the slow drift of the knots' error)."""
    sc, rec, motion = ship_record
    t = np.arange(rec.shape[0]) * 0.1
    exact = motion.motion(t, 0)
    for c in range(3):
        assert np.max(np.abs(rec[:, c] - exact[c])) / np.std(exact[c]) < 1e-4


@pytest.mark.slow
def test_welch_spectra_match_rao_squared_times_spectrum(ship_record):
    """Welch PSDs of the integrated heave, roll and pitch (3 hours at 10 Hz, 200 s Hann
    segments) against |RAO|^2 S(omega) mapped to omega_e: every 0.3 rad/s band of omega_e
    holding >= 5 % of a channel's variance within 12 %, the total variance within 5 % (one
    realisation of 256 jittered components: finite-record beats between close components)."""
    sc, rec, _ = ship_record
    edges = np.arange(0.2, 3.2 + 1e-9, 0.3)  # 0.15 rad/s bands hold too few components
    expected = _expected_band_variance(sc, edges)
    for c in range(3):
        x = rec[:, c] - rec[:, c].mean()
        f, P = welch(x, fs=10.0, nperseg=2000, detrend="constant")
        w, Pw = 2 * np.pi * f, P / (2 * np.pi)  # one-sided PSD per rad/s
        dw = w[1] - w[0]
        got = np.array([np.sum(Pw[(w >= edges[j]) & (w < edges[j + 1])]) * dw for j in range(len(edges) - 1)])
        exp = expected[c]
        big = exp >= 0.05 * exp.sum()
        assert big.sum() >= 2
        np.testing.assert_allclose(got[big], exp[big], rtol=0.12)
        assert np.sum(Pw) * dw == pytest.approx(exp.sum(), rel=0.05)


@pytest.mark.slow
def test_hs_of_the_realised_sea(ship_record):
    """Hs = 4 std of the run's wave elevation over 3 hours within 5 % of the sea state's
    3.25 m (and the components' variance within 3 % of Hs^2/16 over the band)."""
    sc, _, motion = ship_record
    t = np.arange(0.0, 3 * 3600.0, 0.25)
    eta = motion.elevation(t)
    Hs = sc.ship.spectral.hs_tp()[0]
    assert 4.0 * np.std(eta) == pytest.approx(Hs, rel=0.05)
    assert motion.waves.variance == pytest.approx(Hs**2 / 16, rel=0.03)


@pytest.fixture(scope="module")
def short_run():
    sc = load_scenario("mc-sea-ss6", ['mission.mode="approach"', "sim.duration=4", "sim.log_rate_hz=1000"])
    return sc, simulate(sc, runs=[1], root_seed=3)


def test_relative_state_is_taken_at_the_landing_spot(short_run):
    """Logged xi = xi_1 - (xi_2 + R_t2 r) and V = V_1 - R_t2 (V_2 + Omega_2 x r)
    (independent rotations) to 1e-12; the spot velocity R_t2 (V_2 + Omega_2 x r) is the time
    derivative of the spot position (central differences, 1e-6 m/s; Omega_2 x r alone is
    ~1 m/s at SS6)."""
    sc, res = short_run
    r = np.array(sc.ship.spectral.lever_arm)
    X = res.logs[0, : res.n_logged[0], L.L_X : L.L_X + L.N_X]
    R = np.array([_rt(x[15:18]) for x in X])
    spot = X[:, 12:15] + R @ r
    v_spot = np.einsum("kij,kj->ki", R, X[:, 18:21] + np.cross(X[:, 21:24], r))
    xi = np.stack([res.series(f"xi_{a}") for a in "xyz"], axis=1)
    V = np.stack([res.series(f"V_{a}") for a in "xyz"], axis=1)
    np.testing.assert_allclose(xi, X[:, 0:3] - spot, atol=1e-12)
    np.testing.assert_allclose(V, X[:, 3:6] - v_spot, atol=1e-12)
    np.testing.assert_allclose(v_spot[1:-1], (spot[2:] - spot[:-2]) / 2e-3, atol=1e-6)
    lever = np.einsum("kij,kj->ki", R, np.cross(X[:, 21:24], r))
    assert np.max(np.abs(lever)) > 0.5
    assert np.ptp(spot[:, 2]) > 0.5  # the spot heaves (SS6): the test has something to see


@pytest.mark.slow
def test_controller_ship_acceleration_is_the_spots(short_run):
    """ship_inertial_acceleration with the lever arm, on the engine's ship accelerations
    (Eq. 6 rows with the Hermite wave input), equals the second central difference of the
    spot's logged position (1e-4 m/s^2; the spot accelerates by ~1 m/s^2 at SS6); without
    the lever-arm terms it is off by more than 0.1 m/s^2."""
    sc, res = short_run
    pt, x0, _, _, _, table = realize(sc, 1, 3)
    r = tuple(sc.ship.spectral.lever_arm)
    X = res.logs[0, : res.n_logged[0], L.L_X : L.L_X + L.N_X]
    t = res.series("t")
    spot = np.array([x[12:15] + _rt(x[15:18]) @ np.array(r) for x in X])
    fd = (spot[2:] - 2 * spot[1:-1] + spot[:-2]) / 1e-6
    ks = range(100, len(t) - 100, 97)
    worst, worst_cg = 0.0, 0.0
    for k in ks:
        wave = sea.hermite(table, pt.knot_dt, t[k])
        acc = np.array(ship_accelerations(t[k], X[k], pt, 12, wave))
        a = np.array(ship_inertial_acceleration(X[k], acc, 12, 0, r))
        a_cg = np.array(ship_inertial_acceleration(X[k], acc, 12, 0))
        worst = max(worst, np.max(np.abs(a - fd[k - 1])))
        worst_cg = max(worst_cg, np.max(np.abs(a_cg - fd[k - 1])))
    assert worst < 1e-4, worst
    assert worst_cg > 0.1, worst_cg


def test_calm_spectral_ship_with_zero_lever_arm_is_the_calm_paper_ship():
    """Hs = 0, lever arm 0: the spectral Eq. (6) rows, the spot kinematics and the
    realisation reduce exactly to the paper's calm ship (the same landing, to rounding)."""
    common = ["sim.duration=12", 'ship.sea_state="calm"']
    a = simulate(load_scenario("landing", common), runs=[2])
    b = simulate(
        load_scenario(
            "landing",
            common
            + [
                'ship.model="spectral"',
                "ship.spectral.Hs=0",
                "ship.spectral.lever_arm=[0.0, 0.0, 0.0]",
            ],
        ),
        runs=[2],
    )
    assert a.status(0) == b.status(0) == "touchdown"
    np.testing.assert_allclose(b.logs[0], a.logs[0], rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.summaries[0], a.summaries[0], rtol=0, atol=1e-9)


def test_speed_sets_the_surge_thrust_and_the_encounter_frequency():
    """ship.spectral.speed U: truth T_x = d_11 U and U is the encounter speed; unset: the
    3-DOF steady surge T_x / d_11 (Table 1: 2/3 m/s)."""
    sc = load_scenario("mc-sea-ss5")
    assert pack_truth(sc)["T_x"] == pytest.approx(sc.ship.d_11 * 7.7)
    assert encounter_speed(sc) == 7.7
    sc0 = load_scenario("landing", ['ship.model="spectral"'])
    assert encounter_speed(sc0) == pytest.approx(100.0 / 150.0)
    assert pack_truth(sc0)["T_x"] == 100.0
    m7, m0 = ship_motion(sc, 0), ship_motion(load_scenario("mc-sea-ss5", ["ship.spectral.speed=0.0"]), 0)
    np.testing.assert_array_equal(m7.waves.omega, m0.waves.omega)  # same waves...
    assert np.all(m7.omega_e > m0.omega_e)  # ...met faster in bow seas


def test_paper_ship_has_no_knot_table_and_a_zero_lever_arm():
    sc = load_scenario("landing")
    pt, _, _, _, _, table = realize(sc, 0)
    assert table.shape == (0, 6)
    assert (pt.r_spot_x, pt.r_spot_y, pt.r_spot_z) == (0.0, 0.0, 0.0)
    sc = load_scenario("mc-sea-ss5", ["sim.duration=100", "mission.t_switch=50"])
    table = realize(sc, 0)[5]
    # O(duration x 20 Hz) memory: 100 s + 1 s margin at 20 Hz, 6 columns
    assert table.shape == (int(math.ceil(101.0 / sea.KNOT_DT - 1e-9)) + 1, 6)
