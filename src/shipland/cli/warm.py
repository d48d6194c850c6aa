"""``shipland warm``: compile every built-in kernel into the on-disk cache now."""

import time
from typing import Annotated

import typer

from shipland.cli.app import app
from shipland.cli.preamble import warm_kernels


@app.command()
def warm(
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="Print nothing.")] = False,
):
    """Compile every built-in kernel into the on-disk kernel cache (one time per source
    version; later commands start at once).

    The batch engine with the built-in controllers (what `shipland run` and every study
    use: the generic kernel and each shipped scenario's specialisation), the spectral sea, the deck-motion predictor and its warm-up from the ship's
    record, and, with the `rl` extra, the Gymnasium environments' step. A fresh machine
    or CI job runs this once; a command run on a cold cache compiles what it needs itself.
    """
    t0 = time.monotonic()
    warm_kernels(every=True)  # the batch engine's specialisations, in a child process (sim.warm)
    from shipland.sim.compile_child import compile_studies

    compile_studies()
    try:
        from shipland.envs import ShipLandingVectorEnv
    except ImportError:  # without the rl extra there is no environment to compile
        envs = "skipped (no gymnasium: pip install 'shipland[rl]')"
    else:
        import numpy as np

        venv = ShipLandingVectorEnv(2, "landing", ["sim.duration=0.05"])
        venv.reset(seed=0)
        venv.step(np.tile(venv.single_action_space.low, (2, 1)))
        venv.close()
        envs = "compiled"
    if not quiet:
        typer.echo(f"kernels in the cache ({time.monotonic() - t0:.0f} s); gym environments: {envs}")
