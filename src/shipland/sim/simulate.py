"""``simulate``: scenario -> per-run realisations -> compiled engine (threads) -> SimResult.

Randomness: run ``i`` of root seed ``S`` gets ``SeedSequence(S, spawn_key=(i,))``, the
same child as ``SeedSequence(S).spawn(N)[i]`` for any N. Its children are the
independent streams for waves, turbulence, sensor noise, dispersion and ship
disturbances. So run i is identical whatever the batch size, chunking or workers.
"""

import os
import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from shipland.disturbances.turbulence import turbulence_realization
from shipland.experiments.scenario import from_dict, is_validated, pack_params, set_phases, to_state
from shipland.experiments.schema import to_dict
from shipland.sim import layout as L
from shipland.sim.engine import batch_kernel, python_reference
from shipland.sim.result import SimResult

STREAM_WAVES, STREAM_TURBULENCE, STREAM_NOISE, STREAM_DISPERSION, STREAM_SHIP = range(5)
_BLOCK = 2  # runs a worker thread realises, then simulates, at a time


def run_seed(root_seed, run):
    """The SeedSequence of run ``run`` under ``root_seed``."""
    return np.random.SeedSequence(int(root_seed), spawn_key=(int(run),))


def realize(sc, run, root_seed=None, base=None):
    """Per-run kernel inputs: (params record, x0, turbulence (n, 6), noise (n, 9)).

    ``base``: ``pack_params(sc)`` if the caller already has it (a batch packs it once).
    """
    root_seed = sc.sim.seed if root_seed is None else root_seed
    streams = [np.random.default_rng(s) for s in run_seed(root_seed, run).spawn(5)]
    varrho = (streams[STREAM_WAVES].uniform(0.0, 2 * np.pi, 3) if sc.ship.random_phases
              else np.array(sc.ship.phases, dtype=float))
    ship_phases = streams[STREAM_SHIP].uniform(0.0, 2 * np.pi, 6)
    p = (pack_params(sc) if base is None else base).copy()
    set_phases(p, varrho, ship_phases)
    x0 = to_state(sc, varrho)[0]
    d = sc.dispersion
    g = streams[STREAM_DISPERSION]
    x0[0:3] += g.normal(0.0, 1.0, 3) * d.initial_position_std
    x0[3:6] += g.normal(0.0, 1.0, 3) * d.initial_velocity_std
    x0[6:9] += g.normal(0.0, 1.0, 3) * d.initial_attitude_std
    for names, pct in ((("m",), d.mass_pct), (("I_x", "I_y", "I_z"), d.inertia_pct),
                       (("C_m", "D_m", "C_t", "D_t", "M_a", "L_b"), d.rotor_pct)):
        factors = 1.0 + g.uniform(-1.0, 1.0, len(names)) * pct / 100.0
        for name, f in zip(names, factors):
            p[name] *= f
    tu = sc.turbulence
    if tu.enabled and any(tu.sigma):
        scale = np.array([tu.translational_scale] * 3 + [tu.rotational_scale] * 3)
        turb = turbulence_realization(streams[STREAM_TURBULENCE], sc.sim.duration, tu.rate_hz,
                                      np.array(tu.sigma) * scale, tu.length_scale, tu.V_wind,
                                      tu.normalization)
    else:
        turb = np.zeros((0, 6))
    nz = sc.noise
    if nz.position_std > 0 or nz.velocity_std > 0 or nz.attitude_std > 0:
        n = int(round(sc.sim.duration * sc.sim.control_rate_hz)) + 2
        std = np.repeat([nz.position_std, nz.velocity_std, nz.attitude_std], 3)
        noise = streams[STREAM_NOISE].standard_normal((n, 9)) * std
    else:
        noise = np.zeros((0, 9))
    return p, x0, turb, noise


def default_threads():
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


def simulate(scenario, *, runs=None, n_runs=1, root_seed=None, controller=None, log=True,
             threads=None, backend="compiled"):
    """Simulate runs of a scenario and return a :class:`SimResult`.

    Parameters
    ----------
    scenario : Scenario (see ``load_scenario``).
    runs : sequence of run indices (default ``range(n_runs)``); run i's randomness
        depends only on (root_seed, i).
    root_seed : root seed (default ``scenario.sim.seed``).
    controller : None for the built-in controllers (``scenario.control.law``), or a
        numba-compiled ``control_step(t, c, y, p, u, h)`` (docs/controllers.md).
    log : record time series at ``sim.log_rate_hz`` (False: summaries only, faster).
    threads : worker threads (default: all cores); results do not depend on it.
    backend : "compiled" (numba) or "python": the same kernel source interpreted (about
        1000x slower, always in one thread), for stepping through it with a debugger
        (``pdb``) and as the benchmark's numpy reference. Where the compiled kernel turns
        an overflow or log(0) into inf/NaN (a ``diverged`` run), Python's ``math`` raises.
    """
    if backend not in ("compiled", "python"):
        raise ValueError(f"backend must be 'compiled' or 'python', not {backend!r}")
    # A Scenario from load_scenario is valid; one edited with dataclasses.replace may not
    # be: validate it again so the kernels never see an invalid configuration.
    sc = scenario if is_validated(scenario) else from_dict(to_dict(scenario))
    runs = list(range(n_runs) if runs is None else runs)
    root_seed = sc.sim.seed if root_seed is None else int(root_seed)
    N = len(runs)
    base = pack_params(sc)
    # run 0 here: its input lengths (every run of a scenario has the same) size the arrays,
    # and a bad input raises before any worker starts
    first = realize(sc, runs[0], root_seed, base) if N else (base, None, np.zeros((0, 6)),
                                                             np.zeros((0, 9)))
    P = np.zeros(N, dtype=L.PARAM_DTYPE).view(np.recarray)  # p.m in pure Python too
    X0 = np.zeros((N, L.N_X))
    turb = np.zeros((N,) + first[2].shape)
    noise = np.zeros((N,) + first[3].shape)
    C = np.zeros((N, L.N_C))
    n_steps, h = sc.n_steps, sc.sim.dt
    log_every = sc.log_every if log else 0
    n_rows = n_steps // log_every + 1 if log else 0
    logs = np.zeros((N, n_rows, L.N_LOG))
    summaries = np.zeros((N, L.N_S))
    n_logged = np.zeros(N, dtype=np.int64)

    kernel = batch_kernel(controller)
    if backend == "python":
        kernel = python_reference(kernel)

    blocks = iter(range(0, N, _BLOCK))
    lock = threading.Lock()

    def work():
        # Workers take blocks of runs as they free up (runs end at different times), and
        # realise them themselves: the Python part (GIL) of one thread overlaps the
        # compiled runs (no GIL) of the others. Run i's result does not depend on who runs it.
        while True:
            with lock:
                a = next(blocks, None)
            if a is None:
                return
            b = min(a + _BLOCK, N)
            for i in range(a, b):
                P[i], X0[i], turb[i], noise[i] = (first if i == 0
                                                  else realize(sc, runs[i], root_seed, base))
            kernel(0.0, X0[a:b], C[a:b], P[a:b], turb[a:b], noise[a:b], n_steps, h,
                   sc.ctrl_every, log_every, logs[a:b], summaries[a:b], n_logged[a:b])

    k = 1 if backend == "python" else min(N, threads or default_threads())  # GIL: no gain
    if k <= 1:
        work()
    else:
        with ThreadPoolExecutor(k) as ex:
            for f in [ex.submit(work) for _ in range(k)]:
                f.result()
    return SimResult(scenario=sc, runs=np.array(runs), root_seed=root_seed, summaries=summaries,
                     logs=logs, n_logged=n_logged, params=P, controller_state=C)
