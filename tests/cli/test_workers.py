"""``--workers N`` on every command that runs a study: bad counts are exit 2 with one line and
nothing written; the count reaches the study (threads, or a dask LocalCluster of N)."""

import numpy as np
import pytest

from shipland.cli import main
from shipland.experiments.schedulers import (
    SchedulerError,
    available_cores,
    resolve_workers,
)

STUDIES = [
    ["montecarlo", "rpc", "--runs", "2"],
    ["sweep", "rpc", "--runs", "2", "--grid", "wind.steady=0.5"],
    ["seas", "landing", "--runs", "2", "--sea-states", "5"],
    ["tune", "mc-d1", "--trials", "2", "--runs", "2"],
]


@pytest.mark.parametrize("args", STUDIES, ids=lambda a: a[0])
@pytest.mark.parametrize("n", ["0", "-2", str(available_cores() + 1)])
def test_bad_worker_counts_are_refused_before_any_work(args, n, tmp_path, capsys):
    out = tmp_path / "out"
    code = main(args + ["--workers", n, "--out", str(out), "--set", "sim.duration=0.1"])
    err = capsys.readouterr().err.strip().splitlines()
    assert code == 2 and len(err) == 1 and err[0].startswith("error: --workers:"), err
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_resolve_workers():
    cores = available_cores()
    assert resolve_workers(None, None) == (None, None)  # every core
    assert resolve_workers(None, 1) == (None, 1)
    assert resolve_workers("local", None) == (f"local:{cores}", None)
    assert resolve_workers("local", 1) == ("local:1", None)
    assert resolve_workers("local:2", None) == ("local:2", None)
    for spec in ("local:2", "tcp://127.0.0.1:8786"):
        with pytest.raises(SchedulerError, match="--workers"):
            resolve_workers(spec, 1)
    for bad in (0, -1, cores + 1, True, 1.5):
        with pytest.raises(SchedulerError, match="--workers"):
            resolve_workers(None, bad)


def test_one_worker_gives_the_same_study(tmp_path, capsys):
    a, b = tmp_path / "a", tmp_path / "b"
    base = ["montecarlo", "rpc", "--runs", "3", "--no-figures", "--quiet", "--set", "sim.duration=0.2"]
    assert main(base + ["--workers", "1", "--out", str(a)]) == 0
    assert main(base + ["--out", str(b)]) == 0
    assert (a / "landings.csv").read_bytes() == (b / "landings.csv").read_bytes()


def test_one_core_count_rule_for_workers_and_threads():
    """--workers and the vector env's threads share core.cores.is_core_count: whole numbers
    (numpy's too) in 1 .. the cores this process may use; no bool, float or string."""
    from shipland.core.cores import is_core_count

    cores = available_cores()
    assert is_core_count(1) and is_core_count(cores) and is_core_count(np.int64(cores))
    for bad in (0, -1, cores + 1, True, 1.0, "1", None):
        assert not is_core_count(bad)
