"""The truth plant's RK4 step in SIMD lanes (``sim.kernel.lanes.rk4_lanes``: four runs per
call) against the one-run step (``integrator.rk4_plant``), on one thread and on two.

    python benchmarks/lanes.py [--steps 20000] [--rounds 9]

Prints one JSON object: ns per run-step of each (the fastest round), their ratio, and for
two threads each stepping the same work the time against one thread's (1.0: the second
core adds a whole core; 2.0: it adds nothing). Four ``mc-landing-d2`` runs (their own
uncertainty draws), the hover thrust, fixed disturbances; the lanes' results are checked
bit for bit against the one-run step before timing.
"""

import argparse
import json
import threading
import time

import numba
import numpy as np

from shipland.config.scenario import load_scenario
from shipland.core.jit import STEP
from shipland.core.lanes import LANES, float_fields, pack_lane
from shipland.core.layout import N_BODY, N_X
from shipland.sim.kernel.integrator import rk4_plant
from shipland.sim.kernel.lanes import PER_RUN, new_lane_work, rk4_lanes
from shipland.sim.kernel.plant import plant_input
from shipland.sim.realize import realize_run
from shipland.sim.records import TRUTH_DTYPE


@numba.njit(**STEP)
def lanes(lw, table, rec, h, n):
    for _ in range(n):
        rk4_lanes(lw, table, rec, h, N_BODY)
        for i in range(N_BODY):
            for lane in range(LANES):
                lw.X[i, lane] = lw.XN[i, lane]


@numba.njit(**STEP)
def one(t, x, ua, w, pt, h, n, x_n, k1, k2, k3, k4, xs):
    for _ in range(n):
        rk4_plant(t, x, plant_input(x, ua, pt), w, w, w, pt, h, N_BODY, x_n, k1, k2, k3, k4, xs)
        for i in range(N_BODY):
            x[i] = x_n[i]


def setup():
    sc = load_scenario("mc-landing-d2")
    runs = [realize_run(sc, i, 1) for i in range(LANES)]
    recs = [np.frombuffer(bytearray(r.pt.tobytes()), dtype=TRUTH_DTYPE) for r in runs]
    lw = new_lane_work()
    table = np.zeros((len(float_fields(TRUTH_DTYPE)), LANES))
    for lane, (r, rec) in enumerate(zip(runs, recs)):
        pack_lane(table, lane, rec, recs[0], PER_RUN)
        lw.X[:, lane] = r.x0
        lw.UA[:, lane] = [r.pt.m * 9.81, 0.4, 0.0, 0.0, 0.0, 0.0, 0.0]
        lw.W0[:, lane] = lw.WM[:, lane] = lw.W1[:, lane] = 0.5
    return sc.sim.dt, runs, lw, table


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--steps", type=int, default=20000)
    ap.add_argument("--rounds", type=int, default=9)
    args = ap.parse_args()
    h, runs, lw0, table = setup()
    x0 = lw0.X.copy()

    def run_lanes(n):
        lw = new_lane_work()
        for a, b in zip(lw, lw0):
            a[...] = b
        lanes(lw, table, runs[0].pt, h, n)
        return lw.X

    def run_one(n):
        out = []
        for lane, r in enumerate(runs):
            x = x0[:, lane].copy()
            one(0.0, x, lw0.UA[:, lane].copy(), (0.5,) * 12, r.pt, h, n, *(np.zeros(N_X) for _ in range(6)))
            out.append(x)
        return np.array(out).T

    if not np.array_equal(run_lanes(100)[:N_BODY], run_one(100)[:N_BODY]):
        raise SystemExit("the lanes differ from the one-run step")

    def best(f, threads=1):
        ts = []
        for _ in range(args.rounds):
            th = [threading.Thread(target=f, args=(args.steps,)) for _ in range(threads)]
            t = time.perf_counter()
            for x in th:
                x.start()
            for x in th:
                x.join()
            ts.append(time.perf_counter() - t)
        return min(ts)

    per = LANES * args.steps * 1e-9
    a, b = best(run_lanes), best(run_one)
    a2, b2 = best(run_lanes, 2), best(run_one, 2)
    print(
        json.dumps(
            {
                "lanes_ns_per_run_step": round(a / per, 1),
                "one_run_ns_per_run_step": round(b / per, 1),
                "lanes_speedup": round(b / a, 2),
                "two_threads_over_one_lanes": round(a2 / a, 2),
                "two_threads_over_one_one_run": round(b2 / b, 2),
                "lanes_speedup_two_threads": round(b2 / a2, 2),
            }
        )
    )


if __name__ == "__main__":
    main()
