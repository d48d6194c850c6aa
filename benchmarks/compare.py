"""Before/after speed of the compiled engine in one invocation, interleaved.

    python benchmarks/compare.py --before /path/to/old/src [--after src] [--rounds 5]
                                 [--scenario rpc] [--set sim.duration=20 ...]

Each source tree (a checkout's ``src`` folder) runs in child processes with its own
warm kernel cache (compiled once, before timing); the rounds alternate before/after so
both see the same machine state. Per round and tree: the median of 5 single 20 s runs
(one thread, no log) and the Monte-Carlo throughput of 100 runs on all cores. Prints one
JSON object with the medians over the rounds and the after/before ratios (a ratio above
1 means the change is slower for single_run_s, faster for mc_runs_per_s).
"""

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile

CHILD = """
import json, statistics, sys, time
try:
    from shipland.config.scenario import load_scenario
except ImportError:  # trees from before the config layer
    from shipland.experiments.scenario import load_scenario
from shipland.sim.simulate import simulate
sc = load_scenario({name!r}, {sets!r})
simulate(sc, log=False, threads=1)
times = []
for _ in range(5):
    t = time.perf_counter(); simulate(sc, log=False, threads=1); times.append(time.perf_counter() - t)
t = time.perf_counter(); simulate(sc, n_runs={mc}, log=False); mc = {mc} / (time.perf_counter() - t)
print(json.dumps({{"single_run_s": statistics.median(times), "mc_runs_per_s": mc}}))
"""


def run(src, cache, code):
    env = dict(os.environ, PYTHONPATH=os.path.abspath(src), NUMBA_CACHE_DIR=cache)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    if out.returncode:
        sys.exit(f"{src}: {out.stderr.strip().splitlines()[-1] if out.stderr.strip() else out.returncode}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--before", required=True, help="src folder of the earlier version")
    ap.add_argument("--after", default="src", help="src folder of the new version (default: src)")
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--mc", type=int, default=100, help="runs of the Monte-Carlo figure")
    ap.add_argument("--scenario", default="rpc")
    ap.add_argument("--set", action="append", default=None, dest="sets")
    args = ap.parse_args()
    sets = args.sets or ["sim.duration=20"]
    code = CHILD.format(name=args.scenario, sets=sets, mc=args.mc)
    res = {"before": [], "after": []}
    with tempfile.TemporaryDirectory() as cb, tempfile.TemporaryDirectory() as ca:
        warm = CHILD.format(name=args.scenario, sets=["sim.duration=0.01"], mc=2)
        run(args.before, cb, warm)  # compile both into their caches before timing
        run(args.after, ca, warm)
        for _ in range(args.rounds):
            res["before"].append(run(args.before, cb, code))
            res["after"].append(run(args.after, ca, code))
    out = {"scenario": args.scenario, "sets": sets, "rounds": args.rounds}
    for k in ("single_run_s", "mc_runs_per_s"):
        b = statistics.median(r[k] for r in res["before"])
        a = statistics.median(r[k] for r in res["after"])
        out[k] = {"before": b, "after": a, "after_over_before": a / b,
                  "before_all": [r[k] for r in res["before"]], "after_all": [r[k] for r in res["after"]]}
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
