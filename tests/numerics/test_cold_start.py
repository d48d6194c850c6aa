"""A cold kernel cache: the process that compiles runs the same code as every later process
(``shipland.sim.warm.ensure_compiled``): results agree bit for bit across processes.

The cold process is the command line, which also shows the one-time compile notice
(``shipland.cli.preamble.COMPILE_NOTICE``) exactly once; a warm one shows none.
"""

import os
import subprocess
import sys

import numpy as np
import pytest

from shipland.cli.preamble import COMPILE_NOTICE as NOTICE

CODE = """
import sys, numpy as np
from shipland.config.scenario import load_scenario
from shipland.sim.simulate import simulate
r = simulate(load_scenario("rpc", ["turbulence.enabled=false", "sim.duration=6"]), threads=1)
np.save(sys.argv[1], r.logs[0])
"""
CLI = [
    sys.executable,
    "-m",
    "shipland.cli",
    "run",
    "rpc",
    "--set",
    "turbulence.enabled=false",
    "--set",
    "sim.duration=6",
]


@pytest.mark.cold
def test_first_process_runs_the_cached_code(tmp_path):
    xr = pytest.importorskip("xarray")
    from shipland.core import layout as L

    env = {k: v for k, v in os.environ.items() if k not in ("SHIPLAND_WARM_CHILD", "SHIPLAND_SPECIALISE")}
    env["NUMBA_CACHE_DIR"] = str(tmp_path / "cache")  # cold
    cold = subprocess.run(CLI + ["--out", str(tmp_path / "cold")], env=env, capture_output=True, text=True, timeout=900)
    assert cold.returncode == 0, cold.stderr
    assert cold.stderr.count(NOTICE) == 1, cold.stderr
    subprocess.run([sys.executable, "-c", CODE, str(tmp_path / "warm.npy")], env=env, check=True, timeout=900)
    warm_cli = subprocess.run(
        CLI + ["--out", str(tmp_path / "warm_cli")], env=env, capture_output=True, text=True, timeout=900
    )
    assert warm_cli.returncode == 0 and NOTICE not in warm_cli.stderr, warm_cli.stderr
    b = np.load(tmp_path / "warm.npy")
    with xr.open_dataset(tmp_path / "cold" / "timeseries.nc") as ds:
        a = np.stack([ds[name].values[0] for name in L.LOG_NAMES[1:]], axis=1)
        np.testing.assert_allclose(ds["time"].values, b[:, 0], rtol=0, atol=1e-9)
    np.testing.assert_array_equal(a, b[:, 1:])
    assert list((tmp_path / "cache").rglob(".shipland-kernels-compiled-*"))


LANDING = """
import sys, numpy as np
from shipland.config.scenario import load_scenario
from shipland.sim.simulate import simulate
r = simulate(load_scenario("landing", ["sim.duration=12"]), threads=1)
np.save(sys.argv[1], np.concatenate([r.logs[0].ravel(), r.summaries[0]]))
"""


def _one_core():
    os.sched_setaffinity(0, {min(os.sched_getaffinity(0))})


@pytest.mark.cold
@pytest.mark.skipif(not hasattr(os, "sched_setaffinity") or len(os.sched_getaffinity(0)) < 2, reason="needs two cores")
def test_two_process_compilation_is_the_one_process_kernel(tmp_path):
    """On two cores the first compilation splits between two processes (the controller in a
    helper: ``sim.compile_child``); the kernel it leaves in the cache computes what one
    process compiling everything (one core) leaves, bit for bit, and the markers say which
    way each was compiled."""
    results, markers = {}, {}
    for way, preexec in (("two", None), ("one", _one_core)):
        env = {k: v for k, v in os.environ.items() if k not in ("SHIPLAND_WARM_CHILD", "SHIPLAND_SPECIALISE")}
        env["NUMBA_CACHE_DIR"] = str(tmp_path / way)
        out = tmp_path / f"{way}.npy"
        subprocess.run([sys.executable, "-c", LANDING, str(out)], env=env, check=True, timeout=900, preexec_fn=preexec)
        results[way] = np.load(out)
        (m,) = (tmp_path / way).rglob(".shipland-kernels-compiled-*")
        markers[way] = m.read_text()
    assert "controller compiled by the helper process: yes" in markers["two"]
    assert "controller compiled by the helper process: no" in markers["one"]
    assert np.isfinite(results["one"]).any()
    np.testing.assert_array_equal(results["two"], results["one"])
