"""A batch is the same as its runs done one by one, whatever the thread count.

``rpc`` scenario (robust truth cascade) with random wave phases and turbulence, 2 s.
Run i's randomness depends only on (root seed, i), so ``simulate(sc, n_runs=4)``
must equal four separate ``simulate(sc, runs=[i])`` and threads=1 must equal threads=2.
"""

import numpy as np
import pytest

from shipland.config.scenario import load_scenario
from shipland.core import layout as L
from shipland.sim.simulate import simulate

TOL = 1e-12


@pytest.fixture(scope="module")
def sc():
    s = load_scenario("rpc", ["sim.duration=2"])
    assert s.ship.random_phases and s.turbulence.enabled and any(s.turbulence.sigma)
    return s


@pytest.fixture(scope="module")
def batch(sc):
    return simulate(sc, n_runs=4, threads=1)


def assert_same(a, b, ia=0, ib=0):
    assert a.n_logged[ia] == b.n_logged[ib]
    n = a.n_logged[ia]
    np.testing.assert_allclose(a.logs[ia, :n], b.logs[ib, :n], rtol=0, atol=TOL)
    np.testing.assert_allclose(a.summaries[ia], b.summaries[ib], rtol=0, atol=TOL, equal_nan=True)
    assert a.status(ia) == b.status(ib)


def test_runs_differ(batch):
    """The runs are really random (otherwise the equalities below prove nothing)."""
    ph = np.array([[r["varrho_1"], r["varrho_2"], r["varrho_3"]] for r in batch.truth])
    assert len(np.unique(ph[:, 0])) == 4
    d = batch.logs[:, :, L.L_W]  # d_f_x carries the turbulence
    assert np.min(np.abs(d[0] - d[1]).max()) > 1e-3
    assert np.max(np.abs(batch.logs[0, -1] - batch.logs[1, -1])) > 1e-6
    assert batch.n_logged.tolist() == [201] * 4


@pytest.mark.parametrize("i", range(4))
def test_batch_equals_single(sc, batch, i):
    single = simulate(sc, runs=[i], threads=1)
    assert single.runs.tolist() == [i]
    assert_same(batch, single, i, 0)
    np.testing.assert_array_equal(batch.truth[i], single.truth[0])


def test_threads_do_not_matter(sc, batch):
    two = simulate(sc, n_runs=4, threads=2)
    for i in range(4):
        assert_same(batch, two, i, i)
    np.testing.assert_allclose(batch.controller_state, two.controller_state, rtol=0, atol=TOL)


def test_dynamic_blocks_and_threads_do_not_matter(sc, batch):
    """Seven runs on three threads: the workers take blocks of runs in whatever order they
    free up, several blocks each, and a run ends at a different time in each block."""
    seven = simulate(sc, n_runs=7, threads=3)
    one = simulate(sc, n_runs=7, threads=1)
    for i in range(7):
        assert_same(one, seven, i, i)
        if i < 4:
            assert_same(batch, seven, i, i)


def test_runs_subset_and_order(sc, batch):
    """runs=[3, 1] gives runs 3 and 1 of the batch, in that order."""
    sub = simulate(sc, runs=[3, 1], threads=2)
    assert_same(batch, sub, 3, 0)
    assert_same(batch, sub, 1, 1)


def test_root_seed_changes_runs(sc, batch):
    other = simulate(sc, runs=[0], root_seed=sc.sim.seed + 1, threads=1)
    assert np.max(np.abs(other.logs[0, -1] - batch.logs[0, -1])) > 1e-6


@pytest.mark.parametrize("run, root_seed", [(0, 0), (3, 2024), (17, 2**40 + 5)])
def test_streams_are_the_children_of_the_run_s_seed(run, root_seed):
    """Stream k of run i is child k of ``SeedSequence(S, spawn_key=(i,))``, as the docs
    state, though ``realize.stream`` makes it without spawning the others."""
    from shipland.sim.realize import N_STREAMS, run_seed, stream

    children = run_seed(root_seed, run).spawn(N_STREAMS)
    for k in range(N_STREAMS):
        want = np.random.default_rng(children[k]).standard_normal(8)
        np.testing.assert_array_equal(stream(run, root_seed, k).standard_normal(8), want)
    assert not np.array_equal(
        stream(run, root_seed, 0).standard_normal(8), stream(run, root_seed, 1).standard_normal(8)
    )
