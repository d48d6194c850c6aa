"""The child process of the kernels' first compilation (``python -m shipland.sim.compile_child``,
started by :func:`shipland.sim.warm.ensure_compiled`; ``sim.warm`` says why a child): short
runs that compile the built-in kernels into the on-disk cache, then the marker."""

import sys

from shipland.core.switches import GENERIC, key
from shipland.sim.warm import marker, switches_of_key


def compile_builtin(keys=None):
    """Compile the built-in batch kernel, specialised as each of ``keys`` says
    (``core.switches.key``), into the cache (what the child process runs), with a marker each."""
    from shipland.config.scenario import load_scenario
    from shipland.sim.simulate import simulate

    sc = load_scenario("landing", ["sim.duration=0.01"])
    for k in keys or (key(GENERIC),):
        switches = switches_of_key(k)
        simulate(sc, threads=1, specialise=switches)
        marker(switches).write_text(f"the built-in kernel {k} of this source version is in this cache\n")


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
    compile_builtin(sys.argv[1:])
