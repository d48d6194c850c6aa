"""The scalar-libm floor of one simulation step: how many distinct elementary-function
values (sin, cos, exp, log, ...) a step needs, and what they cost on this machine.

``math_calls_per_step`` runs the kernel's pure-Python twin (``python_reference``) with
``np`` and ``math`` replaced by counting proxies and counts each distinct
(function, argument) once, i.e. assuming perfect sharing of repeated evaluations (the
compiled code shares most, not all). Python's ``**`` operator is not seen (the NTSM path
of the benchmark does not use it; ``powers.sig`` of the other laws does).
``libm_ns_per_call`` times the same mix of functions as independent calls in a compiled
loop. Their product is a lower bound on the
step time of any scalar implementation that calls the C math library.
"""

import collections
import math
import time

import numba
import numpy as np

FUNCS = ("sin", "cos", "tan", "exp", "log", "arcsin", "arctan", "asin", "atan", "pow")
CANON = {"asin": "arcsin", "atan": "arctan"}


class _Counting:
    def __init__(self, module, counts, seen):
        self._module, self._counts, self._seen = module, counts, seen

    def __getattr__(self, name):
        f = getattr(self._module, name)
        if name not in FUNCS:
            return f

        def counted(*args):
            key = (CANON.get(name, name),) + tuple(float(a) for a in args)
            if key not in self._seen:
                self._seen.add(key)
                self._counts[key[0]] += 1
            return f(*args)
        return counted


def math_calls_per_step(scenario):
    """Distinct elementary-function evaluations per RK4 step of ``scenario`` (dict by name)."""
    import shipland.sim.simulate as S
    from shipland.sim.engine import batch_kernel, python_reference

    counts, seen, twins = collections.Counter(), set(), {}
    ref = python_reference(batch_kernel(None), twins)
    for f in twins.values():  # counting np/math in each twin's own copy of the globals
        for mod in ("np", "math"):
            if mod in f.__globals__:
                f.__globals__[mod] = _Counting(f.__globals__[mod], counts, seen)
    original = S.python_reference
    S.python_reference = lambda kernel: ref
    try:
        S.simulate(scenario, log=False, threads=1, backend="python")
    finally:
        S.python_reference = original
    return {k: v / scenario.n_steps for k, v in counts.items()}


@numba.njit(error_model="numpy")
def _mix(x, n_sin, n_cos, n_exp, n_log, n_pow, out):
    for i in range(x.shape[0]):
        a = x[i]
        s = 0.0
        for j in range(n_sin):
            s += math.sin(a + j)
        for j in range(n_cos):
            s += math.cos(a + j)
        for j in range(n_exp):
            s += math.exp(a - j)
        for j in range(n_log):
            s += math.log(a + j)
        for j in range(n_pow):
            s += math.pow(a + j, 0.37)
        out[i] = s


def libm_ns_per_call(calls):
    """Mean cost [ns] of one call of the C math library for the mix ``calls`` (per step).

    sin, cos, exp, log and pow are timed in their proportions; the rare others (arcsin,
    arctan: 2 of ~118 per step) are priced at that mean.
    """
    n = {k: round(calls.get(k, 0.0)) for k in ("sin", "cos", "exp", "log", "pow")}
    total = sum(n.values())
    x = np.random.default_rng(0).uniform(0.5, 3.0, 20000)
    out = np.empty_like(x)
    _mix(x[:10], n["sin"], n["cos"], n["exp"], n["log"], n["pow"], out)
    best = math.inf
    for _ in range(5):
        t = time.perf_counter()
        _mix(x, n["sin"], n["cos"], n["exp"], n["log"], n["pow"], out)
        best = min(best, time.perf_counter() - t)
    return best / (x.shape[0] * total) * 1e9
