"""The child process of the kernels' first compilation (``python -m shipland.sim.compile_child
KEY ...``, started by :func:`shipland.sim.warm.ensure_compiled`; ``sim.warm`` says why a
child): short runs that compile the built-in kernels into the on-disk cache, then the marker.

With two cores or more the compilation runs in two processes. One kernel (a first run): a
helper (``--control KEY``) compiles its controller (``sim.kernel.loop.control_kernel``, with
the types the run loop calls it with) while this process compiles the plant side (the run
loop without its controller: ``loop.no_control``); then this process compiles the whole
kernel, which finds the controller in the cache. Several kernels (``shipland warm``): a
helper (``--whole KEY ...``) compiles every other one, this process the rest. The cache
holds each function's code and a caller links its callees' optimised IR whether it
compiled them or loaded them, so the kernels are the same code as one process compiling
everything (tests/numerics/test_cold_start.py: bit for bit), in about 0.6 of the time
(docs/performance.md, issue 21, seventh round).
"""

import os
import subprocess
import sys

from shipland.core.cores import available_cores
from shipland.core.switches import GENERIC, key
from shipland.sim.warm import marker, switches_of_key

#: how long the compile child waits for its helper, per kernel (a hung helper must not hang
#: the first run; the controller then compiles in the child, as on one core)
HELPER_TIMEOUT_S = 600.0


def _short():
    from shipland.config.scenario import load_scenario

    return load_scenario("landing", ["sim.duration=0.01"])


def compile_control(keys):
    """Compile the built-in controllers of the kernels specialised as ``keys`` say (the helper
    process's part)."""
    from shipland.sim.kernel.loop import control_kernel, control_signature
    from shipland.sim.records import pack_nominal, pack_user

    sc = _short()
    sig = control_signature(pack_nominal(sc), pack_user(sc.control.user))
    for k in keys:
        control_kernel(switches_of_key(k)).compile(sig)


def _helper(mode, keys):
    """The helper process compiling ``keys`` (``mode``: ``--control`` or ``--whole``)."""
    return subprocess.Popen(
        [sys.executable, "-m", "shipland.sim.compile_child", mode, *keys],
        env=os.environ,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )


def _wait(helper, n_keys):
    """Wait for ``helper``, at most ``HELPER_TIMEOUT_S`` per key: whatever it did, what is
    not in the cache is compiled where it is next needed."""
    try:
        helper.wait(timeout=HELPER_TIMEOUT_S * n_keys)
    except subprocess.TimeoutExpired:
        helper.kill()
        helper.wait()


def compile_builtin(keys=None, split=True):
    """Compile the built-in batch kernel, specialised as each of ``keys`` says
    (``core.switches.key``), into the cache (what the child process runs), with a marker each
    that says whether the controller came from the helper's cache entries. With two cores
    and ``split``: one key, its controller in a helper process (module docstring); several
    (``shipland warm``), every other one whole in a helper, the rest here."""
    from shipland.sim.kernel.loop import control_kernel, no_control
    from shipland.sim.simulate import simulate

    keys = list(keys or (key(GENERIC),))
    sc = _short()
    whole, others = None, keys[1::2]
    if split and available_cores() > 1 and others:
        whole, keys = _helper("--whole", others), keys[::2]
    elif split and available_cores() > 1:
        control = _helper("--control", keys)
        simulate(sc, threads=1, specialise=switches_of_key(keys[0]), controller=no_control)
        _wait(control, 1)
    for k in keys:
        switches = switches_of_key(k)
        simulate(sc, threads=1, specialise=switches)
        hits = sum(control_kernel(switches).stats.cache_hits.values())
        marker(switches).write_text(
            f"the built-in kernel {k} of this source version is in this cache\n"
            f"controller compiled by the helper process: {'yes' if hits else 'no'}\n"
        )
    if whole is not None:
        _wait(whole, len(others))


def compile_studies():
    """Compile the kernels of the studies beyond the batch engine (the spectral sea's knot
    table, the deck-motion predictor's warm-up from the ship's record): a short quiescent
    run over the spectral ship (``shipland warm``)."""
    from shipland.config.scenario import load_scenario
    from shipland.sim.simulate import simulate

    simulate(
        load_scenario("mc-sea-ss5", ['mission.timing="quiescent"', "sim.duration=0.01", "mission.t_switch=0.005"]),
        threads=1,
    )


if __name__ == "__main__":
    if sys.argv[1:2] == ["--control"]:
        compile_control(sys.argv[2:])
    elif sys.argv[1:2] == ["--whole"]:
        compile_builtin(sys.argv[2:], split=False)
    else:
        compile_builtin(sys.argv[1:])
