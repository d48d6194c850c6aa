"""``simulate``: scenario -> per-run realisations -> compiled engine (threads) -> SimResult.

Every run of a batch gets its own truth record (``realize``: the uncertainty draws, wave
and ship phases, turbulence, noise, the spectral ship's sea); the controller of every run gets the one nominal
record of the scenario (``records.pack_nominal``) and the ``[control.user]`` record.
"""

import threading
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from shipland.config.scenario import from_dict, is_validated
from shipland.config.schema import to_dict
from shipland.control.quiescent import builtin_state_size, deck_prewarm
from shipland.core import layout as L
from shipland.core.cores import available_cores
from shipland.core.jit import python_reference
from shipland.core.switches import GENERIC
from shipland.sim.kernel.loop import Batch, Clock, batch_kernel
from shipland.sim.realize import (  # noqa: F401 (run_seed: API)
    DRAW_NAMES,
    realize_air,
    realize_run,
    run_seed,
    sea_table_shape,
    wake_grid,
)
from shipland.sim.records import (
    TRUTH_DTYPE,
    new_record,
    pack_nominal,
    pack_truth,
    pack_user,
)
from shipland.sim.result import SimResult
from shipland.sim.warm import ensure_compiled, scenario_switches

_BLOCK = 2  # runs a worker thread realises, then simulates, at a time


def simulate(
    scenario,
    *,
    runs=None,
    n_runs=1,
    root_seed=None,
    controller=None,
    log=True,
    threads=None,
    backend="compiled",
    specialise=True,
):
    """Simulate runs of a scenario and return a :class:`SimResult`.

    Parameters
    ----------
    scenario : Scenario (see ``load_scenario``).
    runs : sequence of run indices (default ``range(n_runs)``); run i's randomness
        depends only on (root_seed, i).
    root_seed : root seed (default ``scenario.sim.seed``).
    controller : None for the built-in controllers (``scenario.control.law``), or a
        numba-compiled ``control_step(t, c, y, p, user, out)`` (docs/controllers.md).
    log : record time series at ``sim.log_rate_hz`` (False: summaries only, faster).
    threads : worker threads (default: all cores); results do not depend on it.
    backend : "compiled" (numba) or "python": the same kernel source interpreted (about
        1000x slower, always in one thread), for stepping through it with a debugger
        (``pdb``) and as the benchmark's numpy reference. Where the compiled kernel turns
        an overflow or log(0) into inf/NaN (a ``diverged`` run), Python's ``math`` raises.
    specialise : True: the built-in kernel compiled with only the features the scenario
        uses (``core.switches``; the same numbers, a shorter first compilation); False: the
        generic kernel; or a tuple of switches (``core.switches.NAMES`` order).
    """
    if backend not in ("compiled", "python"):
        raise ValueError(f"backend must be 'compiled' or 'python', not {backend!r}")
    # A Scenario from load_scenario is valid; one edited with dataclasses.replace may not
    # be: validate it again so the kernels never see an invalid configuration.
    sc = scenario if is_validated(scenario) else from_dict(to_dict(scenario))
    runs = list(range(n_runs) if runs is None else runs)
    root_seed = sc.sim.seed if root_seed is None else int(root_seed)
    N = len(runs)
    base = pack_truth(sc)
    pn = pack_nominal(sc)
    user = pack_user(sc.control.user)
    # the built-in predictor with quiescent timing learns the ship's record before the flight
    prewarm = controller is None and sc.mission.timing == "quiescent" and sc.control.deck_predictor.ship_record_s > 0.0

    def realized(i):
        return realize_run(sc, runs[i], root_seed, base, lazy_sea=True, record=prewarm)

    # run 0 here: its input lengths (every run of a scenario has the same) size the arrays,
    # and a bad input raises before any worker starts
    first = realized(0) if N else None
    PT = new_record(TRUTH_DTYPE, N)
    X0 = np.zeros((N, L.N_X))
    turb = np.zeros((N,) + (first.turb.shape if N else (0, 6)))
    noise = np.zeros((N,) + (first.noise.shape if N else (0, 12)))
    draws = np.ones((N, len(DRAW_NAMES)))
    # the sea's knot tables are filled by the engine as each run advances (one per run of a
    # block, allocated by its worker), from each run's coefficients
    sea_coef = np.zeros((N,) + (first.sea_coef.shape if N else (0, 0)))
    sea_shape = sea_table_shape(sc)
    # the aero wind: per-run turbulence samples and the airwake grid (one for every run)
    air = np.zeros((N,) + (realize_air(sc, runs[0], root_seed) if N else np.zeros((0, 6))).shape)
    wake = np.ascontiguousarray(wake_grid(sc))
    # the built-in controller with quiescent timing keeps its deck-motion predictor in c
    C = np.zeros((N, L.N_C if controller is not None else builtin_state_size(pn)))
    outs = np.zeros(N, dtype=L.CONTROL_OUT_DTYPE)
    n_steps, h = sc.n_steps, sc.sim.dt
    log_every = sc.log_every if log else 0
    n_rows = n_steps // log_every + 1 if log else 0
    logs = np.zeros((N, n_rows, L.N_LOG))
    summaries = np.zeros((N, L.N_S))
    n_logged = np.zeros(N, dtype=np.int64)

    if specialise is True:
        switches = scenario_switches(sc, base, pn)
    else:
        switches = GENERIC if specialise is False else tuple(bool(v) for v in specialise)
    ensure_compiled(switches=switches if controller is None else GENERIC)
    kernel = batch_kernel(controller, switches)
    if backend == "python":
        kernel = python_reference(kernel)
        outs = outs.view(np.recarray)  # out.u in pure Python too

    clock = Clock(0.0, h, n_steps, sc.ctrl_every, log_every)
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
                r = first if i == 0 else realized(i)
                PT[i], X0[i], turb[i], noise[i], draws[i], sea_coef[i] = r[:5] + (r.sea_coef,)
                if air.shape[1]:
                    air[i] = realize_air(sc, runs[i], root_seed)
                if prewarm:
                    deck_prewarm(C[i], pn, r.record)
            kernel(
                clock,
                pn,
                user,
                Batch(
                    X0[a:b],
                    PT[a:b],
                    turb[a:b],
                    np.zeros((b - a,) + sea_shape),
                    noise[a:b],
                    C[a:b],
                    logs[a:b],
                    summaries[a:b],
                    n_logged[a:b],
                    outs[a:b],
                    air[a:b],
                    wake,
                    sea_coef[a:b],
                    np.zeros(b - a, dtype=np.int64),
                ),
            )

    k = 1 if backend == "python" else min(N, threads or available_cores())  # GIL: no gain
    if k <= 1:
        work()
    else:
        with ThreadPoolExecutor(k) as ex:
            for f in [ex.submit(work) for _ in range(k)]:
                f.result()
    return SimResult(
        scenario=sc,
        runs=np.array(runs),
        root_seed=root_seed,
        summaries=summaries,
        logs=logs,
        n_logged=n_logged,
        truth=PT,
        nominal=pn,
        draws=draws,
        controller_state=C,
        control_out=outs,
    )
