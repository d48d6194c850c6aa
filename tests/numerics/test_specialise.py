"""A kernel specialised on a scenario's switches (``core.switches``, ``core.jit.specialise_tree``)
computes what the generic kernel does, bit for bit: summaries and logs compared with
``np.array_equal`` for scenarios that switch different features off (the test suite runs the
generic kernel otherwise: tests/conftest.py)."""

import numba
import numpy as np
import pytest

from shipland.config.scenario import load_scenario
from shipland.core import switches as S
from shipland.core.jit import specialise_tree
from shipland.sim.simulate import simulate
from shipland.sim.warm import features_of, switches_of_key

CASES = {
    "landing": ("landing", ["sim.duration=20"], 1),
    "d2": ("mc-landing-d2", ["sim.duration=15"], 3),
    "sea-quiescent": ("mc-sea-ss5", ['mission.timing="quiescent"', "sim.duration=25"], 2),
    "aero": ("envelope-frigate", ["sim.duration=30"], 1),
    "pid": ("tuned-pid", ["sim.duration=8"], 2),
    "open-loop": ("hover-open-loop", ["sim.duration=5"], 1),
    "rpc": ("rpc", ["sim.duration=5"], 1),
}


FAST_TIER = ("landing", "d2")  # the others compile a specialisation each (~40 s): slow tier


@pytest.mark.parametrize(
    "case", [c if c in FAST_TIER else pytest.param(c, marks=pytest.mark.slow) for c in sorted(CASES)]
)
def test_specialised_kernel_is_the_generic_one(case):
    name, sets, n = CASES[case]
    sc = load_scenario(name, sets)
    assert features_of(sc) != S.GENERIC  # something is switched off
    a = simulate(sc, n_runs=n, threads=1, specialise=features_of(sc))
    b = simulate(sc, n_runs=n, threads=1, specialise=False)
    assert np.array_equal(a.summaries, b.summaries, equal_nan=True)
    assert np.array_equal(a.logs, b.logs, equal_nan=True)
    assert np.array_equal(a.n_logged, b.n_logged)


def test_switches_follow_the_scenario():
    on = dict(zip(S.NAMES, features_of(load_scenario("landing"))))
    assert on["RAC"] and on["CASCADE"]
    assert not (on["ACTUATOR"] or on["AERO"] or on["SPECTRAL_SEA"] or on["QUIESCENT"] or on["PID"])
    on = dict(zip(S.NAMES, features_of(load_scenario("mc-landing-d2"))))
    assert on["ACTUATOR"] and on["WAVE_OFF"] and not on["RAC"]
    for sw in (S.GENERIC, features_of(load_scenario("tuned-lqr"))):
        assert switches_of_key(S.key(sw)) == sw


SW = True


@numba.njit
def _never_typed(x):
    return x.no_such_attribute  # a float has none: typing this fails


@numba.njit(inline="always")
def _guarded(x, flag):
    if SW and flag:
        return _never_typed(x)
    return x + 1.0


@numba.njit
def _root(x, flag):
    return 2.0 * _guarded(x, flag)


def test_a_switched_off_branch_is_not_compiled():
    off = specialise_tree(_root, {"SW": False}, "test")
    assert off(1.0, True) == 4.0  # the branch was pruned before typing
    assert off.py_func.__qualname__.endswith("__test")
    assert specialise_tree(_never_typed, {"SW": False}, "test") is _never_typed  # reaches no switch
