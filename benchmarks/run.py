"""Speed figures of the compiled engine, printed as one JSON object.

    python benchmarks/run.py [--runs 200] [--quick]

Keys:
* ``single_run_s``: median wall time of one compiled 20 s simulation (1 kHz RK4, truth
  plant, sea state 2, turbulence, fixed-time controller at 1 kHz), compile excluded;
* ``single_run_spectral_s``: the same run over the spectral ship (``ship.model =
  "spectral"``, 64 wave components, sea state 5, realisation of its sea included), timed
  interleaved with ``single_run_s``; ``spectral_over_paper`` is their ratio (target <= 1.5);
* ``realtime_factor``: simulated seconds per wall second of one run;
* ``mc_runs_per_s``: Monte-Carlo throughput of 20 s runs on all cores (no time-series log);
* ``mc_landing_d2_runs_per_s``: the same for the full robust mission ``mc-landing-d2``
  (D2 turbulence, model errors, 20 ms actuator lag, tracking descent with wave-off; each
  run ends at touchdown, wave-off or 45 s);
* ``law_single_run_s``: {law: median wall time of one 20 s approach run (the ``rpc``
  scenario) with ``control.law`` = fixed-time, pid, lqr}, timed interleaved, compile
  excluded; ``pid_over_fixed_time``, ``lqr_over_fixed_time``: the baselines' cost per run
  against the paper's law (target <= 1.2, issue #24);
* ``gym_steps_per_s``: ``shipland.envs.ShipLandingEnv("rpc")`` stepped (10 ms, 10 RK4 steps)
  with a constant hover-trim rotor action (Gymnasium installed; else null);
  ``vector_env_steps_per_s``: ``ShipLandingVectorEnv(256, "rpc")`` env steps per second
  (all 256 per call, blocks of them on every core), ``vector_over_single`` their ratio,
  timed interleaved, ``vector_env_steps_per_s_per_core`` the vector figure per core;
* ``rk4_steps_per_s_single``: integration steps per second of one run (full plant,
  turbulence, the controller at every step), one core; ``rk4_steps_per_s_per_core_mc``:
  the same over the Monte-Carlo batch, per core;
* ``numpy_reference_s_per_sim_s``: the *same* step run as plain Python/numpy in this
  process (``simulate(..., backend="python")``: every compiled callee rebound to its
  Python source), in wall seconds per simulated second; ``speedup_vs_numpy`` is the ratio;
* ``compile_s``: time to compile every kernel from an empty cache (child process);
* ``cached_start_s``: time for a fresh process to import and run a 0.01 s simulation
  with a warm cache;
* ``elementary_values_per_step``: distinct elementary-function values (sin, cos, exp,
  log, ...) one step needs (``libm_floor.py``); ``simd_calls_per_step``: how many distinct
  three-value SIMD calls (``shipland.core.vmath``) compute most of them;
  ``libm_ns_per_call``: the cost of one value as an independent scalar C math-library
  call; ``scalar_libm_floor_run_s`` = values x cost x steps, the lower bound of a 20 s run
  for any code computing them one scalar call each; ``floor_over_single`` is
  scalar_libm_floor_run_s / single_run_s (above 1: faster than any scalar-libm code;
  medians of interleaved measurements; ``floor_over_single_best`` from the fastest of
  each); ``scalar_libm_mc_limit_runs_per_s`` = cores / scalar_libm_floor_run_s.
Speed is never asserted in the test suite; docs/performance.md records these figures.
"""

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time

SCENARIO = "rpc"
SETS = ["sim.duration=20"]
N_ENVS = 256  # the vector env figure
SPECTRAL_SETS = SETS + ['ship.model="spectral"', "ship.spectral.components=64"]

CHILD = """
import time, sys
t0 = time.perf_counter()
from shipland.config.scenario import load_scenario
from shipland.sim.simulate import simulate
sc = load_scenario({name!r}, {sets!r})
t1 = time.perf_counter()
simulate(sc, log=False, threads=1)
t2 = time.perf_counter()
print(t1 - t0, t2 - t1)
"""


def child(code, env_extra):
    env = dict(os.environ, **env_extra)
    if "XDG_CACHE_HOME" in env_extra:
        env.pop("NUMBA_CACHE_DIR", None)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    return [float(v) for v in out.stdout.split()]


def gym_steps_per_s(n_steps, n_envs=0, rounds=3):
    """Env steps per second of ShipLandingEnv("rpc") (rotor actions at the hover trim) and,
    with ``n_envs``, of ShipLandingVectorEnv(n_envs, "rpc"), interleaved (medians of
    ``rounds``); (None, None) without Gymnasium, (single, None) on a tree without the vector
    env (benchmarks/compare.py runs this on earlier trees)."""
    try:
        from shipland.envs import ShipLandingEnv
    except ImportError:
        return None, None
    try:
        from shipland.envs import ShipLandingVectorEnv
    except ImportError:
        n_envs = 0
    import numpy as np

    env = ShipLandingEnv("rpc", action="rotor")
    env.reset(options={"run": 0})
    trim = np.array([env.nominal.m * env.nominal.g, 0.0, 0.0, 0.0])
    env.step(trim)  # compile
    if n_envs:
        venv = ShipLandingVectorEnv(n_envs, "rpc", action="rotor")
        venv.reset(seed=0)
        trims = np.tile(trim, (venv.num_envs, 1))
        venv.step(trims)
    single, vector = [], []
    for _ in range(rounds):
        k, t = 0, time.perf_counter()
        while k < n_steps:
            _, _, term, trunc, _ = env.step(trim)
            k += 1
            if term or trunc:
                env.reset(options={"run": 0})
        single.append(k / (time.perf_counter() - t))
        if n_envs:
            calls = max(1, n_steps // n_envs * 4)
            t = time.perf_counter()
            for _ in range(calls):
                venv.step(trims)
            vector.append(calls * n_envs / (time.perf_counter() - t))
    if n_envs:
        venv.close()
    return statistics.median(single), statistics.median(vector) if vector else None


def law_single_run_s(reps):
    """{law: median single-thread wall time of one 20 s approach run}, the laws interleaved."""
    from shipland.config.scenario import load_scenario
    from shipland.sim.simulate import simulate

    laws = ("fixed-time", "pid", "lqr")
    scs = {law: load_scenario(SCENARIO, SETS + [f'control.law="{law}"']) for law in laws}
    for sc in scs.values():
        simulate(sc, log=False, threads=1)  # compile / load the cache
    times = {law: [] for law in laws}
    for _ in range(reps):
        for law, sc in scs.items():
            t = time.perf_counter()
            simulate(sc, log=False, threads=1)
            times[law].append(time.perf_counter() - t)
    return {law: statistics.median(v) for law, v in times.items()}


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--runs", type=int, default=200, help="Monte-Carlo runs for mc_runs_per_s")
    ap.add_argument("--quick", action="store_true", help="fewer repetitions (smoke test)")
    args = ap.parse_args()

    from libm_floor import libm_ns_per_call, math_calls_per_step

    from shipland.config.scenario import load_scenario
    from shipland.core import vmath
    from shipland.core.cores import available_cores
    from shipland.sim.simulate import simulate

    sc = load_scenario(SCENARIO, SETS)
    sc_sea = load_scenario(SCENARIO, SPECTRAL_SETS)
    simulate(sc, log=False, threads=1)  # compile / load the cache
    simulate(sc_sea, log=False, threads=1)
    calls = math_calls_per_step(load_scenario(SCENARIO, ["sim.duration=0.05" if args.quick else "sim.duration=0.3"]))
    simd_calls = calls.pop("simd_calls", 0.0)
    n_calls = sum(calls.values())
    reps = 3 if args.quick else 7
    times, ns_calls, sea_times = [], [], []
    for _ in range(reps):  # interleaved, so the floor and the run see the same machine state
        t = time.perf_counter()
        simulate(sc, log=False, threads=1)
        times.append(time.perf_counter() - t)
        ns_calls.append(libm_ns_per_call(calls))
        t = time.perf_counter()
        simulate(sc_sea, log=False, threads=1)
        sea_times.append(time.perf_counter() - t)
    single = statistics.median(times)
    single_sea = statistics.median(sea_times)
    ns_call = statistics.median(ns_calls)
    floor = n_calls * ns_call * 1e-9 * sc.n_steps

    n = 20 if args.quick else args.runs
    t = time.perf_counter()
    simulate(sc, n_runs=n, log=False)
    mc = n / (time.perf_counter() - t)

    sc_d2 = load_scenario("mc-landing-d2")
    n_d2 = 20 if args.quick else args.runs
    simulate(sc_d2, n_runs=2, log=False)  # compile / load the cache
    t = time.perf_counter()
    simulate(sc_d2, n_runs=n_d2, log=False)
    mc_d2 = n_d2 / (time.perf_counter() - t)
    gym, vec = gym_steps_per_s(2000 if args.quick else 20000, N_ENVS)
    law_s = law_single_run_s(3 if args.quick else 7)

    ref_duration = 0.05 if args.quick else 0.2
    ref_sc = load_scenario(SCENARIO, [f"sim.duration={ref_duration}"])
    t = time.perf_counter()
    simulate(ref_sc, log=False, threads=1, backend="python")
    ref = time.perf_counter() - t
    with tempfile.TemporaryDirectory() as d:
        load_c, run_c = child(CHILD.format(name=SCENARIO, sets=["sim.duration=0.01"]), {"XDG_CACHE_HOME": d})
        load_w, run_w = child(CHILD.format(name=SCENARIO, sets=["sim.duration=0.01"]), {"XDG_CACHE_HOME": d})
    numpy_per_sim_s = ref / ref_duration
    out = {
        "machine": f"{platform.machine()} {platform.processor() or ''}".strip(),
        "cores": available_cores(),
        "python": platform.python_version(),
        "single_run_s": single,
        "single_run_spectral_s": single_sea,
        "spectral_over_paper": single_sea / single,
        "realtime_factor": sc.sim.duration / single,
        "mc_runs_per_s": mc,
        "mc_runs": n,
        "mc_landing_d2_runs_per_s": mc_d2,
        "gym_steps_per_s": gym,
        "vector_env_steps_per_s": vec,
        "vector_over_single": vec / gym if gym and vec else None,
        "vector_env_steps_per_s_per_core": vec / min(N_ENVS, available_cores()) if vec else None,
        "rk4_steps_per_s_single": sc.n_steps / single,
        "rk4_steps_per_s_per_core_mc": mc * sc.n_steps / available_cores(),
        "law_single_run_s": law_s,
        "pid_over_fixed_time": law_s["pid"] / law_s["fixed-time"],
        "lqr_over_fixed_time": law_s["lqr"] / law_s["fixed-time"],
        "numpy_reference_s_per_sim_s": numpy_per_sim_s,
        "speedup_vs_numpy": numpy_per_sim_s * sc.sim.duration / single,
        "compile_s": run_c - run_w,
        "cached_start_s": load_w + run_w,
        "simd": vmath.SIMD,
        "elementary_values_per_step": n_calls,
        "simd_calls_per_step": simd_calls,
        "libm_ns_per_call": ns_call,
        "scalar_libm_floor_run_s": floor,
        "floor_over_single": floor / single,
        "floor_over_single_best": min(ns_calls) * n_calls * 1e-9 * sc.n_steps / min(times),
        "scalar_libm_mc_limit_runs_per_s": available_cores() / floor,
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
