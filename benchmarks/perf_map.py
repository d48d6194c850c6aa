"""Profile a scenario's runs with Linux ``perf``, with the kernels' functions named.

    python benchmarks/perf_map.py rpc sim.duration=20 [--seconds 25]
    perf record -F 3000 -p <pid it prints> -o run.perf -- sleep 20
    perf report -i run.perf --no-children --sort symbol

perf cannot name JIT code: it shows ``[JIT] tid ...`` addresses. This script compiles the
scenario's kernel in this process (``SHIPLAND_WARM_CHILD=1``, a fresh kernel cache in a
temporary folder: a kernel loaded from numba's cache keeps no LLVM module to read names
from), writes ``/tmp/perf-<pid>.map`` (address, size, name of every compiled function,
which perf reads by itself), prints its pid and runs batches of 20 runs on one thread for
``--seconds``. A function inlined into its caller (``core.jit.INLINE``, ``LINKED``)
counts as its caller. The sizes are the gaps to the next function (an upper bound).
"""

import argparse
import gc
import os
import shutil
import sys
import tempfile
import time


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("scenario")
    ap.add_argument("sets", nargs="*", help="KEY=VALUE overrides")
    ap.add_argument("--seconds", type=float, default=25.0)
    args = ap.parse_args()
    cache = tempfile.mkdtemp(prefix="shipland-perf-")
    os.environ.update(SHIPLAND_WARM_CHILD="1", XDG_CACHE_HOME=cache)
    try:
        profile(args)
    finally:
        shutil.rmtree(cache, ignore_errors=True)


def profile(args):
    from numba.core.registry import CPUDispatcher

    from shipland.config.scenario import load_scenario
    from shipland.sim.simulate import simulate

    sc = load_scenario(args.scenario, args.sets)
    simulate(sc, n_runs=2, log=False, threads=1)  # compiles here: the libraries keep their modules
    names = {}
    for d in (o for o in gc.get_objects() if isinstance(o, CPUDispatcher)):
        for cres in d.overloads.values():
            for fn in cres.library._final_module.functions:
                if not fn.is_declaration:
                    addr = cres.library.get_pointer_to_function(fn.name)
                    if addr:
                        names[addr] = fn.name
    if not names:
        sys.exit("no compiled functions found (was the kernel loaded from a cache?)")
    addrs = sorted(names)
    with open(f"/tmp/perf-{os.getpid()}.map", "w") as f:
        for a, b in zip(addrs, addrs[1:] + [addrs[-1] + 4096]):
            f.write(f"{a:x} {min(b - a, 1 << 20):x} {names[a]}\n")
    print(f"pid {os.getpid()}: {len(addrs)} functions in /tmp/perf-{os.getpid()}.map", flush=True)
    t0, n = time.perf_counter(), 0
    while time.perf_counter() - t0 < args.seconds:
        simulate(sc, n_runs=20, log=False, threads=1)
        n += 20
    print(f"{n} runs in {time.perf_counter() - t0:.1f} s", flush=True)


if __name__ == "__main__":
    main()
