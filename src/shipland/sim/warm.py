"""The kernels' first compilation, in a child process, into the on-disk cache.

Why a child: on a cold cache the kernels are compiled in a child process (``python -m
shipland.sim.compile_child``), and every process, the caller included, loads the same
cached code, so results do not depend on which process compiled first (a resumed study,
dask workers, the CLI and the library agree bit for bit). The child began when the step
kernels used FMA contraction (issue 21, fourth round: then code JIT-compiled and run in one
process differed in the last bit from the same kernel loaded from its cache); no kernel
uses fastmath now (``core.jit.FAST``), and the child still splits the first compilation
over two processes.

The kernel modules (``sim.kernel``) know nothing of this; ``sim.simulate`` calls
:func:`ensure_compiled` before it runs them; the child's entry point, which runs
``simulate``, is ``sim.compile_child`` (so this module imports nothing of ``simulate``);
on two cores it compiles the controllers in a helper process while it compiles the plant.
"""

import os
import subprocess
import sys
from pathlib import Path

import numba

from shipland.core.switches import GENERIC, NAMES, key

WARM_MARKER = ".shipland-kernels-compiled"
_warm_checked = set()


def marker(switches=GENERIC):
    """The file that says the built-in kernel of this source version specialised with
    ``switches`` (``core.switches``; default: the generic kernel) is in the cache."""
    return Path(numba.config.CACHE_DIR) / f"{WARM_MARKER}-{key(switches)}"


def switches_of_key(k):
    """The switches of a specialisation's key (``core.switches.key``)."""
    return tuple(bool(int(k, 16) >> i & 1) for i in range(len(NAMES)))


def scenario_switches(sc, pt=None, pn=None):
    """The switches of a scenario's built-in kernel (``sim.kernel.loop.switches_of``); the
    generic kernel's with ``SHIPLAND_SPECIALISE=0`` (one compilation for every scenario: the
    test suite, a study over many configurations). ``pt``, ``pn``: its truth and nominal
    records, if the caller has them (:func:`features_of`)."""
    return GENERIC if os.environ.get("SHIPLAND_SPECIALISE", "1") == "0" else features_of(sc, pt, pn)


def features_of(sc, pt=None, pn=None):
    """The switches of the features the scenario's runs use (``sim.kernel.loop.switches_of``),
    from its truth and nominal records ``pt``, ``pn`` (packed here if not given: packing the
    nominal record of an open-loop scenario solves the hover trim, milliseconds)."""
    from shipland.sim.kernel.loop import switches_of
    from shipland.sim.records import pack_nominal, pack_truth

    pt = pack_truth(sc) if pt is None else pt
    return switches_of(pt, pack_nominal(sc) if pn is None else pn, sc.sim.duration)


def shipped_switches():
    """The generic kernel's switches and every shipped scenario's (what ``shipland warm``
    compiles), each once."""
    from shipland.config.load import list_scenarios
    from shipland.config.scenario import load_scenario

    out = [GENERIC]
    if os.environ.get("SHIPLAND_SPECIALISE", "1") == "0":
        return out
    for name in list_scenarios():
        sw = features_of(load_scenario(name))
        if sw not in out:
            out.append(sw)
    return out


def ensure_compiled(notify=None, switches=GENERIC):
    """Make sure the built-in kernel specialised with ``switches`` (or each of a list of
    them) runs from the on-disk cache, in this process too.

    On a cold cache they are compiled in a child process first (module docstring), one
    marker per specialisation. ``notify()`` is called once before a compilation (the CLI
    shows a notice). Where the cache cannot be written, the kernels compile in this process
    as usual.
    """
    wanted = [switches] if isinstance(switches[0], bool) else list(switches)
    if os.environ.get("SHIPLAND_WARM_CHILD") or numba.config.DISABLE_JIT:
        return
    keys = []
    for sw in wanted:
        k = key(sw)
        if k in _warm_checked or k in keys:
            continue
        _warm_checked.add(k)
        if not marker(sw).exists():
            keys.append(k)
    if not keys:
        return
    if notify is not None:
        notify()
    subprocess.run(
        [sys.executable, "-m", "shipland.sim.compile_child", *keys],
        env=dict(os.environ, SHIPLAND_WARM_CHILD="1"),
        capture_output=True,
    )
