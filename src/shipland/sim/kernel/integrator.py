"""Fixed-step classical RK4 with the input held (ZOH) and the exogenous input given at the
stage times; one source, bound to its right-hand side by ``core.jit.specialise``."""

import numba
import numpy as np

from shipland.core.jit import LINKED, specialise
from shipland.sim.kernel.plant import plant_rhs


def _rk4_step(t, x, u, w0, wm, w1, p, h, n, out, k1, k2, k3, k4, xs):
    """Classical RK4 step of x_dot = f(t, x, u, w, p) on the first ``n`` states of x, with u
    held (ZOH) and the exogenous input w given at the stage times: w0 at t, wm at t + h/2,
    w1 at t + h.

    ``k1``..``k4`` and ``xs`` are scratch arrays of x's length (stage derivatives and the
    stage state); separate arrays, since a row view of one (5, n) array would cost
    atomic reference-count updates in every step.
    """
    f(t, x, u, w0, p, k1)  # noqa: F821 (bound by specialise)
    for i in range(n):
        xs[i] = x[i] + 0.5 * h * k1[i]
    f(t + 0.5 * h, xs, u, wm, p, k2)  # noqa: F821 (bound by specialise)
    for i in range(n):
        xs[i] = x[i] + 0.5 * h * k2[i]
    f(t + 0.5 * h, xs, u, wm, p, k3)  # noqa: F821 (bound by specialise)
    for i in range(n):
        xs[i] = x[i] + h * k3[i]
    f(t + h, xs, u, w1, p, k4)  # noqa: F821 (bound by specialise)
    for i in range(n):
        out[i] = x[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])


def make_rk4(f):
    """Compiled RK4 step ``step(t, x, u, w0, wm, w1, p, h, out)`` for the right-hand side ``f``
    (every state of x)."""
    core = numba.njit(nogil=True, error_model="numpy")(specialise(_rk4_step, f=f))

    @numba.njit(nogil=True, error_model="numpy")
    def step(t, x, u, w0, wm, w1, p, h, out):
        n = x.shape[0]
        core(t, x, u, w0, wm, w1, p, h, n, out, np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n))

    return step


#: the truth plant's RK4 step: ``rk4_plant(t, x, u, w0, wm, w1, pt, h, n, out, k1..k4, xs)``
rk4_plant = numba.njit(**LINKED)(specialise(_rk4_step, f=plant_rhs))
