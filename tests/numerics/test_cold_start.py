"""A cold kernel cache: the process that compiles runs the same code as every later process
(``shipland.sim.engine.ensure_compiled``): results agree bit for bit across processes."""

import os
import subprocess
import sys

import numpy as np
import pytest

CODE = """
import sys, numpy as np
from shipland.config.scenario import load_scenario
from shipland.sim.simulate import simulate
r = simulate(load_scenario("rpc", ["turbulence.enabled=false", "sim.duration=6"]), threads=1)
np.save(sys.argv[1], r.logs[0])
"""


@pytest.mark.slow
def test_first_process_runs_the_cached_code(tmp_path):
    env = {k: v for k, v in os.environ.items() if k not in ("SHIPLAND_WARM_CHILD",)}
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "cache")  # cold
    for name in ("cold", "warm"):
        subprocess.run([sys.executable, "-c", CODE, str(tmp_path / f"{name}.npy")], env=env,
                       check=True, timeout=900)
    a, b = np.load(tmp_path / "cold.npy"), np.load(tmp_path / "warm.npy")
    np.testing.assert_array_equal(a, b)
    assert list((tmp_path / "cache").rglob(".shipland-kernels-compiled"))
