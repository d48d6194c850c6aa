"""Model errors the controller does not know: actuator dynamics, CG offset, thrust
efficiencies and sensor bias act on the truth plant only."""

import numba
import numpy as np
import pytest

from shipland.config.scenario import load_scenario
from shipland.config.schema import ScenarioError
from shipland.core import layout as L
from shipland.models.helicopter import helicopter_rhs
from shipland.sim.kernel.plant import measure, plant_input, plant_rhs, rotor_inputs
from shipland.sim.realize import realize
from shipland.sim.records import pack_truth
from shipland.sim.simulate import simulate

pytestmark = pytest.mark.slow  # the plant kernels compiled for these direct calls


def _truth(sets=()):
    return pack_truth(load_scenario("rpc", list(sets)))


def _rhs(x, u, pt, out):
    """The truth plant's derivative at t = 0 for the held commands u (7), no disturbance."""
    plant_rhs(0.0, x, plant_input(x, u, pt), (0.0,) * L.N_EXO, pt, out)


def test_actuator_rhs_is_a_rate_limited_first_order_lag():
    pt = _truth(
        [
            "actuator.enabled=true",
            "actuator.time_constant=[0.02, 0.05, 0.02, 0.02]",
            "actuator.rate_limit=[1000, 300, 5, 5]",
        ]
    )
    x = np.zeros(L.N_X)
    x[2], x[X := L.X_ACT] = 5.0, 70.0
    out = np.zeros(L.N_X)
    u = (75.0, 1.0, 0.5, -0.001, 0.0, 0.0, 0.0)
    _rhs(x, u, pt, out)
    assert out[X] == pytest.approx((75.0 - 70.0) / 0.02)  # 250 N/s, under the limit
    assert out[X + 1] == pytest.approx(1.0 / 0.05)
    assert out[X + 2] == pytest.approx(5.0)  # 0.5/0.02 = 25 > 5 rad/s
    assert out[X + 3] == pytest.approx(-0.001 / 0.02)
    u = (500.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)  # beyond T_m_max: the lag targets the limit
    _rhs(x, u, pt, out)
    assert out[X] == pytest.approx(1000.0)  # rate-limited
    x[X] = pt.act_hi[0]
    _rhs(x, u, pt, out)
    assert out[X] == 0.0  # saturated at T_m_max = 181.5 N


def test_the_rotors_see_the_actuator_output_not_the_command():
    pt = _truth(["actuator.enabled=true"])
    x = np.zeros(L.N_X)
    x[L.X_ACT] = 72.594
    a, b = np.zeros(L.N_X), np.zeros(L.N_X)
    _rhs(x, (0.0,) * 7, pt, a)  # no command, actuator at hover
    _rhs(x, (150.0,) + (0.0,) * 6, pt, b)
    assert a[5] == pytest.approx(b[5]) and abs(a[5]) < 0.1  # the command has no effect yet


def test_cg_offset_adds_minus_r_cross_f_to_the_torque():
    pt = _truth()
    pc = pt.copy()
    pc["cg_x"], pc["cg_y"], pc["cg_z"] = 0.01, -0.02, 0.015
    x = np.zeros(12)
    u = np.array([70.0, 3.0, 0.05, -0.03, 0.0, 0.0, 0.0])
    a, b = np.zeros(12), np.zeros(12)
    helicopter_rhs(0.0, x, u, np.zeros(6), pt, a)
    helicopter_rhs(0.0, x, u, np.zeros(6), pc, b)
    f = np.array([70.0 * np.sin(0.05), -70.0 * np.sin(-0.03) + 3.0, 70.0 * np.cos(0.05) * np.cos(-0.03)])
    dtau = -np.cross([0.01, -0.02, 0.015], f)
    np.testing.assert_allclose((b[9:12] - a[9:12]) * [pt.I_x, pt.I_y, pt.I_z], dtau, rtol=1e-12)
    np.testing.assert_array_equal(a[:9], b[:9])


def test_thrust_efficiency_scales_the_main_rotor_force():
    pt = _truth()
    pe = pt.copy()
    pe["eff_m"] = 0.9
    x = np.zeros(L.N_X)
    a, b = np.zeros(L.N_X), np.zeros(L.N_X)
    u = (72.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    _rhs(x, u, pt, a)
    _rhs(x, u, pe, b)
    assert b[5] - a[5] == pytest.approx(-0.1 * 72.0 / pt.m, rel=1e-12)


@pytest.mark.slow
def test_sensor_bias_is_drawn_per_run_recorded_and_measured():
    sc = load_scenario("rpc", ["noise.position_bias_std=0.05", "noise.attitude_bias_std=0.01"])
    pt, x0, turb, noise, draws, sea = realize(sc, 3)
    assert np.all(pt.bias[3:6] == 0.0) and np.all(pt.bias[:3] != 0.0)
    y = np.zeros(L.N_Y)
    measure(0.0, x0, pt, noise, 0, y, sea)
    np.testing.assert_allclose(y[:9] - x0[:9], pt.bias, rtol=0, atol=1e-15)
    r = simulate(sc, runs=[3], log=False)
    assert r.truth_draws(0)["bias_xi_x"] == pt.bias[0]


def test_uncertainty_draws_are_in_their_stated_ranges():
    sc = load_scenario("mc-landing-d1")
    r = simulate(load_scenario("mc-landing-d1", ["sim.duration=0.01"]), n_runs=32, log=False)
    d = {k: r.draws[:, j] for j, k in enumerate(realize.__globals__["DRAW_NAMES"])}
    assert np.all(np.abs(d["mass_factor"] - 1) <= 0.10) and np.ptp(d["mass_factor"]) > 0.1
    assert np.all(np.abs(d["I_y_factor"] - 1) <= 0.15)
    assert np.all(np.abs(d["cg_z_m"]) <= 0.02) and np.ptp(d["cg_z_m"]) > 0.01
    assert sc.actuator.enabled and sc.actuator.time_constant[0] == 0.02


@pytest.mark.parametrize(
    "key, value",
    [
        ("actuator.time_constant", "[-0.02, 0.02, 0.02, 0.02]"),
        ("actuator.rate_limit", "[0, 1, 1, 1]"),
        ("mission.max_attempts", "0"),
        ("dispersion.cg_offset", "[0.6, 0, 0]"),
    ],
)
def test_bad_uncertainty_input_names_the_key(key, value):
    with pytest.raises(ScenarioError) as e:
        load_scenario("rpc", [f"{key}={value}"])
    assert any(line.startswith(key) for line in e.value.errors), e.value.errors


@numba.njit(nogil=True)
def step_controller(t, c, y, p, user, out):
    """Hover trim thrust, then a step of user.step N at user.t_step."""
    out.u[0] = p.m * p.g + (user.step if t >= user.t_step else 0.0)
    out.touchdown_armed = False


@pytest.mark.slow
def test_actuator_step_response_in_the_engine():
    """The logged actuator output follows 1 - exp(-t/tau) for a small step and the rate
    limit for a large one."""
    base = [
        "actuator.enabled=true",
        "turbulence.enabled=false",
        "wind.steady=0",
        "wind.cosine=[0, 0, 0]",
        "sim.duration=0.3",
        "sim.log_rate_hz=1000",
        "control.user.t_step=0.1",
    ]
    small = simulate(load_scenario("rpc", base + ["control.user.step=10"]), controller=step_controller)
    big = simulate(load_scenario("rpc", base + ["control.user.step=100"]), controller=step_controller)
    t = small.series("t")
    k = int(np.argmin(np.abs(t - 0.12)))  # one time constant after the step
    T0 = small.series("act_T_m")[0]
    assert (small.series("act_T_m")[k] - T0) / 10.0 == pytest.approx(1 - np.exp(-1), abs=0.01)
    kb = int(np.argmin(np.abs(t - 0.15)))
    assert big.series("act_T_m")[kb] - T0 == pytest.approx(1000.0 * 0.05, rel=0.02)  # 1000 N/s


def test_the_held_rotor_wrench_is_the_rotor_model_of_the_step():
    """Without actuator model and aero the engine computes the rotor wrench once per step
    (plant_input); the derivative is the helicopter's Eq. (3) of what the rotors see, bit for
    bit, and zero padding (a wrench not given) is never read there."""
    pt = _truth()
    pt["eff_m"], pt["eff_t"] = 0.95, 0.9
    x = np.zeros(L.N_X)
    x[6:12] = 0.05, -0.04, 0.3, 0.1, -0.2, 0.05
    u = (70.0, 3.0, 0.05, -0.03, 0.0, 0.0, 0.0)
    held = plant_input(x, u, pt)
    assert held[:7] == u and any(v != 0.0 for v in held[7:])
    a, b = np.zeros(L.N_X), np.zeros(L.N_X)
    plant_rhs(0.0, x, held, (0.0,) * L.N_EXO, pt, a)
    helicopter_rhs(0.0, x[:12], np.array(rotor_inputs(x, u, pt)), np.zeros(6), pt, b)
    np.testing.assert_array_equal(a[:12], b[:12])
    pa = _truth(["actuator.enabled=true"])  # the actuator states move within the step: no held wrench
    assert plant_input(x, u, pa)[7:] == (0.0,) * 6
