"""The cores this process may run on: the one answer that the thread pools (``sim.simulate``,
the vector env) and the ``--workers`` checks (``experiments.schedulers``) share. Standard
library only, so that validating a command line imports no kernel."""

import os


def available_cores():
    """The cores this process may run on (its scheduler affinity; at least 1)."""
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)
