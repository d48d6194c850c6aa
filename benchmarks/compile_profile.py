"""Where the first compilation of a scenario's kernel goes: numba's compile events, per function.

    python benchmarks/compile_profile.py [SCENARIO] [--top N]

Compiles the scenario's specialised built-in kernel in this process, from an empty cache
(a temporary ``NUMBA_CACHE_DIR``), and prints one JSON object: the whole compile's wall and
CPU seconds, and per compiled function its inclusive seconds (its own compilation with its
callees') and exclusive seconds (less the callees compiled inside it), the largest first.
A function numba inlines at its IR level (``inline="always"``) is compiled inside its
callers and does not appear on its own: its cost is in theirs.
"""

import argparse
import json
import os
import sys
import tempfile
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("scenario", nargs="?", default="landing")
    ap.add_argument("--top", type=int, default=20)
    a = ap.parse_args()
    os.environ["NUMBA_CACHE_DIR"] = tempfile.mkdtemp(prefix="shipland-compile-profile-")
    os.environ["SHIPLAND_WARM_CHILD"] = "1"  # compile here, not in a child (sim.warm)
    from numba.core import event

    from shipland.config.scenario import load_scenario
    from shipland.sim.simulate import simulate

    sc = load_scenario(a.scenario, ["sim.duration=0.01"])
    with event.install_recorder("numba:compile") as rec:
        w0, c0 = time.perf_counter(), time.process_time()
        simulate(sc, threads=1)
        wall, cpu = time.perf_counter() - w0, time.process_time() - c0
    incl, excl, stack = {}, {}, []
    for ts, ev in rec.buffer:
        name = ev.data["dispatcher"].py_func.__qualname__
        if ev.is_start:
            stack.append([name, ts, 0.0])
            continue
        name, t0, inner = stack.pop()
        dt = ts - t0
        incl[name] = incl.get(name, 0.0) + dt
        excl[name] = excl.get(name, 0.0) + dt - inner
        if stack:
            stack[-1][2] += dt
    top = sorted(incl, key=incl.get, reverse=True)[: a.top]
    out = {
        "scenario": a.scenario,
        "wall_s": round(wall, 1),
        "cpu_s": round(cpu, 1),
        "functions": {n: {"inclusive_s": round(incl[n], 2), "exclusive_s": round(excl[n], 2)} for n in top},
    }
    json.dump(out, sys.stdout, indent=1)
    print()


if __name__ == "__main__":
    main()
