"""Before/after speed of the compiled engine in one invocation, interleaved.

    python benchmarks/compare.py --before 7fe044a [--after src] [--rounds 3]
                                 [--mc 100] [--d2 100] [--sea 0] [--env 256]

``--before`` is a commit (checked out as a ``git worktree`` under the system temp folder,
removed afterwards) or a source folder (a checkout's ``src``); ``--after`` likewise
(default: this checkout's ``src``). Each tree runs in child processes with its own warm
kernel cache (compiled once, before timing); each round runs both trees, the one going first
alternating, so both see the same machine state. Per round and tree: the median and the
fastest of ``--singles`` single runs (one thread, no log; of ``--single`` with its ``--set``
overrides, default 20 s ``rpc``: ``single_run_s``, ``single_run_min_s``, the latter the
steadier figure on a shared machine), the Monte-Carlo throughput of ``--mc`` 20 s ``rpc`` runs on all cores,
of ``--d2`` ``mc-landing-d2`` runs and (``--sea N``) of N ``mc-sea-ss5`` landings with
quiescent timing, with the CPU seconds per run of each (``*_cpu_s``: the process's CPU
time over the runs, all threads; less sensitive than the wall clock to the machine's other
load); with ``--env N``, the gym figures of ``benchmarks/run.py`` (the single env's steps/s
and, where the tree has it, the vector env's with N environments on all cores), and
``vector_env_over_before_single``: the after-tree's vector env over the before-tree's single
env, per round (issue 21's figure). Prints one JSON object: per figure the medians over the rounds, every round's value
and the after/before ratio (above 1: slower for ``single_run_s`` and the CPU times, faster
for the throughputs).
"""

import argparse
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

CHILD = """
import json, statistics, sys, time
try:
    from shipland.config.scenario import load_scenario
except ImportError:  # trees from before the config layer
    from shipland.experiments.scenario import load_scenario
from shipland.sim.simulate import simulate
sc = load_scenario("rpc", ["sim.duration={duration}"])
single = load_scenario({single!r}, {sets!r}) if {singles} else sc
simulate(single, log=False, threads=1)
out = {{}}
times = []
for _ in range({singles}):
    t = time.perf_counter(); simulate(single, log=False, threads=1); times.append(time.perf_counter() - t)
if times:
    out["single_run_s"] = statistics.median(times)
    out["single_run_min_s"] = min(times)
def rate(key, sc, n):
    simulate(sc, n_runs=2, log=False)
    t, c = time.perf_counter(), time.process_time()
    simulate(sc, n_runs=n, log=False)
    out[key] = n / (time.perf_counter() - t)
    out[key.replace("_per_s", "_cpu_s")] = (time.process_time() - c) / n
if {mc}:
    rate("mc_runs_per_s", sc, {mc})
if {d2}:
    rate("mc_landing_d2_runs_per_s", load_scenario("mc-landing-d2"), {d2})
if {sea}:
    rate("mc_sea_ss5_landings_per_s", load_scenario("mc-sea-ss5", ['mission.timing="quiescent"']), {sea})
if {env}:
    sys.path.insert(0, {bench!r})
    from run import gym_steps_per_s  # this checkout's loop, on the tree under test
    single, vector = gym_steps_per_s(20000, {env}, rounds=1)
    out["gym_steps_per_s"] = single
    if vector:
        out["vector_env_steps_per_s"] = vector
print(json.dumps(out))
"""
KEYS = (
    "single_run_s",
    "single_run_min_s",
    "mc_runs_per_s",
    "mc_landing_d2_runs_per_s",
    "mc_sea_ss5_landings_per_s",
    "mc_runs_cpu_s",
    "mc_landing_d2_runs_cpu_s",
    "mc_sea_ss5_landings_cpu_s",
    "gym_steps_per_s",
    "vector_env_steps_per_s",
)


def run(src, cache, code):
    """Run ``code`` on the tree ``src`` with the kernel cache under ``cache`` (an
    XDG_CACHE_HOME: the trees key their kernel caches by their source)."""
    env = dict(os.environ, PYTHONPATH=os.path.abspath(src), XDG_CACHE_HOME=cache)
    env.pop("NUMBA_CACHE_DIR", None)
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    if out.returncode:
        sys.exit(f"{src}: {out.stderr.strip().splitlines()[-1] if out.stderr.strip() else out.returncode}")
    return json.loads(out.stdout.strip().splitlines()[-1])


def tree(spec, tmp):
    """The src folder of ``spec``: a folder as given, else a commit checked out in ``tmp``."""
    if Path(spec).is_dir():
        return spec, None
    repo = Path(__file__).resolve().parent.parent
    wt = Path(tmp) / f"tree-{spec}"
    subprocess.run(
        ["git", "-C", str(repo), "worktree", "add", "--detach", str(wt), spec], check=True, capture_output=True
    )
    return str(wt / "src"), wt


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("--before", required=True, help="commit or src folder of the earlier version")
    ap.add_argument("--after", default="src", help="commit or src folder of the new version (default: src)")
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--mc", type=int, default=100, help="rpc runs of the Monte-Carlo figure (0: skip)")
    ap.add_argument("--d2", type=int, default=0, help="mc-landing-d2 runs (0: skip)")
    ap.add_argument("--sea", type=int, default=0, help="mc-sea-ss5 quiescent landings (0: skip)")
    ap.add_argument("--singles", type=int, default=5, help="single runs per round (0: skip)")
    ap.add_argument("--single", default="rpc", help="scenario of the single runs (default: rpc, 20 s)")
    ap.add_argument(
        "--set", action="append", default=None, metavar="KEY=VALUE", help="override of the single runs' scenario"
    )
    ap.add_argument("--env", type=int, default=0, help="vector env size of the gym figures (0: skip)")
    ap.add_argument(
        "--caches",
        nargs=2,
        metavar=("BEFORE", "AFTER"),
        help="XDG_CACHE_HOME folders to reuse (default: new temporary ones)",
    )
    args = ap.parse_args()
    bench = str(Path(__file__).resolve().parent)
    sets = args.set if args.set is not None else (["sim.duration=20"] if args.single == "rpc" else [])
    fig = dict(single=args.single, sets=sets, bench=bench)
    code = CHILD.format(duration=20, singles=args.singles, mc=args.mc, d2=args.d2, sea=args.sea, env=args.env, **fig)
    warm = CHILD.format(duration=0.01, singles=min(args.singles, 1), mc=0, d2=0, sea=0, env=0, **fig)
    res = {"before": [], "after": []}
    worktrees = []
    with tempfile.TemporaryDirectory() as tmp:
        try:
            before, wb = tree(args.before, tmp)
            after, wa = tree(args.after, tmp)
            worktrees = [w for w in (wb, wa) if w is not None]
            cb, ca = args.caches or (os.path.join(tmp, "cache-before"), os.path.join(tmp, "cache-after"))
            run(before, cb, warm)  # compile both into their caches before timing
            run(after, ca, warm)
            for i in range(args.rounds):  # the order alternates: neither tree always runs first
                for key, src, cache in (("before", before, cb), ("after", after, ca))[:: 1 if i % 2 == 0 else -1]:
                    res[key].append(run(src, cache, code))
        finally:
            repo = Path(__file__).resolve().parent.parent
            for w in worktrees:
                subprocess.run(["git", "-C", str(repo), "worktree", "remove", "--force", str(w)], capture_output=True)
                shutil.rmtree(w, ignore_errors=True)
    out = {"before": args.before, "after": args.after, "rounds": args.rounds}
    for k in KEYS:
        b_all = [r[k] for r in res["before"] if k in r]
        a_all = [r[k] for r in res["after"] if k in r]
        b = statistics.median(b_all) if b_all else None
        a = statistics.median(a_all) if a_all else None
        if b is None and a is None:
            continue
        out[k] = {
            "before": b,
            "after": a,
            "after_over_before": a / b if a and b else None,
            "before_all": b_all,
            "after_all": a_all,
        }
    if out.get("vector_env_steps_per_s", {}).get("after") and out["gym_steps_per_s"]["before"]:
        # the figure: the new vector env against the earlier tree's single env, per round
        out["vector_env_over_before_single"] = {
            "median": out["vector_env_steps_per_s"]["after"] / out["gym_steps_per_s"]["before"],
            "per_round": [
                a["vector_env_steps_per_s"] / b["gym_steps_per_s"] for b, a in zip(res["before"], res["after"])
            ],
        }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
