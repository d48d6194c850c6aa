"""Truth is not nominal: uncertainty draws change the plant only, never the controller's model."""

import numpy as np
import pytest

from shipland.config.scenario import load_scenario
from shipland.core import layout as L
from shipland.sim.realize import BIAS_NAMES, DRAW_NAMES, OFFSET_NAMES, realize
from shipland.sim.simulate import simulate

NEUTRAL = np.array([0.0 if n in OFFSET_NAMES + BIAS_NAMES else 1.0 for n in DRAW_NAMES])
QUIET = [
    "ship.random_phases=false",
    "turbulence.enabled=false",
    "dispersion.initial_position_std=0",
    "dispersion.initial_velocity_std=0",
    "dispersion.initial_attitude_std=0",
    "sim.duration=3",
]


@pytest.fixture(scope="module")
def dispersed():
    return simulate(load_scenario("mc-landing", QUIET + ["dispersion.mass_pct=10"]), n_runs=4)


def test_first_thrust_is_the_same_in_every_run_while_trajectories_differ(dispersed):
    r = dispersed
    T_m0 = r.logs[:, 0, L.L_U]
    assert np.all(T_m0 == T_m0[0]) and T_m0[0] > 0  # the controller knows the nominal mass only
    masses = np.array([r.truth[i]["m"] for i in range(4)])
    assert len(set(masses)) == 4 and np.all(np.abs(masses / 7.4 - 1) <= 0.1)
    n = min(r.n_logged)
    z = r.logs[:, n - 1, L.L_X + 2]
    assert np.ptp(z) > 1e-3  # the plants differ
    assert r.nominal.m == 7.4


def test_draws_are_recorded_with_each_run(dispersed):
    r = dispersed
    for i in range(4):
        d = r.truth_draws(i)
        assert list(d) == list(DRAW_NAMES)
        assert d["mass_factor"] == pytest.approx(r.truth[i]["m"] / 7.4, rel=1e-15)
        assert all(v == n for (k, v), n in zip(d.items(), NEUTRAL) if k != "mass_factor")
    from shipland.experiments.metrics import run_summary

    assert run_summary(r, 2)["truth"]["mass_factor"] == r.draws[2, 0]


def test_truth_factors_one_give_identical_runs():
    r = simulate(load_scenario("mc-landing", QUIET), n_runs=3)
    assert np.all(r.draws == NEUTRAL)  # factors 1, offsets and biases 0
    for i in (1, 2):
        np.testing.assert_array_equal(r.logs[0], r.logs[i])


def test_a_run_is_its_draws_whatever_the_batch():
    sc = load_scenario("mc-landing", QUIET + ["dispersion.inertia_pct=15", "dispersion.rotor_pct=5"])
    a = realize(sc, 5, 11)[4]
    b = simulate(sc, runs=[3, 5], root_seed=11, log=False).draws[1]
    np.testing.assert_array_equal(a, b)
    assert np.all(np.abs(a[1:4] - 1) <= 0.15) and np.ptp(a[1:4]) > 0


def test_a_run_s_truth_record_is_a_copy_of_the_scenario_s():
    """realize copies the scenario's truth record byte for byte (records.copy_record) and the
    run's draws change the copy only."""
    from shipland.sim.records import copy_record, pack_truth

    sc = load_scenario("mc-landing", ["dispersion.mass_pct=10"])
    base = pack_truth(sc)
    before = base.tobytes()
    c = copy_record(base)
    assert isinstance(c, np.record) and c.dtype == base.dtype and c.tobytes() == before and c.m == base.m
    c["m"] *= 2.0
    assert base.tobytes() == before and c.m == 2.0 * base.m
    pt = realize(sc, 1, base=base)[0]
    assert base.tobytes() == before and pt.m != base.m and pt.I_x == base.I_x
