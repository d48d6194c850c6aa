"""The compiled kernels and their pure-Python twin (``backend="python"``) are one source.

``python_reference`` rebinds every compiled callee to its Python function, so the
interpreted run executes exactly the code numba compiles. The two agree to rounding
(numpy's and the C library's sin/exp differ in the last bit), which fails if compiled
semantics ever diverge from Python's (fastmath, integer wrap-around, a stale cache).
"""

import types

import numpy as np
import pytest
from numba.core.registry import CPUDispatcher

from shipland.config.scenario import load_scenario
from shipland.core.jit import python_reference
from shipland.sim.kernel.loop import batch_kernel, run_batch
from shipland.sim.simulate import simulate


@pytest.mark.parametrize("name", ["rpc", "paper-rpc", "mc-d1", "hover-open-loop"])
def test_compiled_and_python_backends_agree(name):
    sc = load_scenario(name, ["sim.duration=0.05", "sim.log_rate_hz=1000"])
    a = simulate(sc, threads=1)
    b = simulate(sc, threads=1, backend="python")
    assert a.n_logged[0] == b.n_logged[0] > 10
    np.testing.assert_allclose(b.logs, a.logs, rtol=1e-10, atol=1e-10, equal_nan=True)
    np.testing.assert_allclose(b.summaries, a.summaries, rtol=1e-10, atol=1e-10, equal_nan=True)


def _reachable(f):
    """Every function the twin ``f`` can call: globals, closure cells, defaults."""
    seen, stack = {}, [f]
    while stack:
        f = stack.pop()
        if id(f) in seen:
            continue
        seen[id(f)] = f
        refs = [f.__globals__.get(n) for n in f.__code__.co_names]
        refs += [c.cell_contents for c in f.__closure__ or ()]
        refs += list(f.__defaults__ or ()) + list((f.__kwdefaults__ or {}).values())
        for v in refs:
            assert not isinstance(v, CPUDispatcher), f"{f.__name__} still calls compiled {v}"
            if isinstance(v, types.FunctionType) and v.__module__ != "math":
                stack.append(v)
    return list(seen.values())


def test_python_reference_reaches_no_compiled_code():
    funcs = _reachable(python_reference(run_batch))
    assert len(funcs) > 20  # the walk really went through the models and controllers
    assert {"helicopter_rhs_wrench", "ntsm_terms3x2", "ftdo_vector_step", "advance", "sample"} <= {
        f.__name__ for f in funcs
    }


def test_python_reference_of_a_user_kernel_reaches_no_compiled_code():
    import numba

    from shipland.control.powers import sig

    @numba.njit
    def helper(x):
        return sig(x, 0.5)

    @numba.njit
    def user_step(t, c, y, p, user, out, law=helper):  # a compiled default argument, too
        out.u[0] = law(1.0) * p.m * p.g

    funcs = _reachable(python_reference(batch_kernel(user_step)))
    assert {"user_step", "helper", "sig", "measure"} <= {f.__name__ for f in funcs}


def test_unknown_backend_is_refused():
    with pytest.raises(ValueError, match="backend"):
        simulate(load_scenario("rpc", ["sim.duration=0.01"]), backend="cuda")


def test_python_backend_runs_a_user_controller_uncompiled():
    import numba

    samples = []

    @numba.njit(nogil=True)
    def hover_step(t, c, y, p, user, out):
        samples.append(t)  # plain Python (numba cannot compile this): proves nothing compiled
        out.u[0] = p.m * p.g
        out.u[1] = out.u[2] = out.u[3] = 0.0

    sc = load_scenario("rpc", ["sim.duration=0.02", "sim.control_rate_hz=500"])
    simulate(sc, controller=hover_step, backend="python")
    assert np.allclose(samples, np.arange(11) * 0.002)


def test_python_reference_follows_closures():
    """make_rk4 closes over its compiled core: the twin must be Python all the way down."""
    import numba

    from shipland.sim.kernel.integrator import make_rk4

    @numba.njit
    def f(t, x, u, w, p, out):
        out[0] = -x[0]

    step = python_reference(make_rk4(f))
    core = step.__closure__[0].cell_contents
    assert not isinstance(core, CPUDispatcher)
    x, out = np.array([1.0]), np.zeros(1)
    step(0.0, x, None, None, None, None, None, 0.1, out)
    assert out[0] == pytest.approx(np.exp(-0.1), abs=1e-6)  # RK4, one step of x' = -x
