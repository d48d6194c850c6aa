"""The cores this process may run on: the one answer that the thread pools (``sim.simulate``,
the vector env) and the ``--workers`` checks (``experiments.schedulers``) share. Standard
library only, so that validating a command line imports no kernel."""

import numbers
import os


def available_cores():
    """The cores this process may run on (its scheduler affinity; at least 1)."""
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


def is_core_count(n):
    """Whether ``n`` is a whole number of threads or workers in 1 .. :func:`available_cores`
    (a bool is not)."""
    return not isinstance(n, bool) and isinstance(n, numbers.Integral) and 1 <= n <= available_cores()
