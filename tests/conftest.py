"""Test tiers and the one kernel compile of a test run.

Tiers, by marker (pyproject.toml, README "Tests"):

* the default ``python -m pytest -q`` is the **fast tier**: every test not marked below
  (under 3 min in a fresh virtual environment with an empty kernel cache, the compile
  included, on a 2-core machine);
* ``-m slow``: long tests (many runs, big records, subprocess kills, hypothesis sweeps, a
  test that compiles kernels of its own);
* ``-m paper``: the paper's quantitative claims (docs/claims.md);
* ``-m cold``: the cold-start test (compiles the kernels again, into an empty cache);
* ``-m ""``: everything. ``.ci/run`` runs every tier, and the kernel tests once more with
  ``NUMBA_BOUNDSCHECK=1``.

The built-in kernels are compiled once per run, before the first test (the session fixture
below; in a child process, as every command does: ``shipland.sim.warm``), so no test pays
for it and every test loads the same cached code. The tests run the generic kernel
(``SHIPLAND_SPECIALISE=0``: one compilation for all their scenarios);
tests/numerics/test_specialise.py checks that every specialisation computes the same.
"""

import os

import pytest

os.environ.setdefault("SHIPLAND_SPECIALISE", "0")


@pytest.fixture(scope="session", autouse=True)
def compiled_kernels():
    """Compile the built-in kernels into the on-disk cache once per test run."""
    from shipland.sim.warm import ensure_compiled

    ensure_compiled()
