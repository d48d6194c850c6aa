"""ShipLandingVectorEnv: N episodes in one compiled call, each the single env's episode bit for
bit, next-step autoreset, bad input."""

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

from shipland.envs import ShipLandingEnv, ShipLandingVectorEnv
from shipland.core.cores import available_cores

pytestmark = pytest.mark.slow  # the vector environment compiles its own step kernel

SETS = ["sim.duration=0.05"]  # 5 env steps of 10 ms


def hover(env, n=None):
    p = env.nominal
    a = np.array([p.m * p.g, 0.0, 0.3, -0.2], dtype=np.float32)  # some torque: a moving state
    return a if n is None else np.tile(a, (n, 1))


@pytest.mark.parametrize("n", [0, -3, True, 2.5, "4"])
def test_bad_num_envs_is_refused(n):
    with pytest.raises(ValueError, match="num_envs"):
        ShipLandingVectorEnv(n, "rpc", SETS)


@pytest.mark.parametrize("threads", [1, 2])
def test_each_env_is_the_single_env_bit_for_bit(threads):
    if threads > available_cores():
        pytest.skip("one core: no second thread")
    n = 6  # a whole set of lanes (0-3) and a part of one (4, 5)
    venv = ShipLandingVectorEnv(n, "rpc", SETS, threads=threads)
    assert venv._core.threads == threads
    obs, info = venv.reset(options={"root_seed": 5})
    assert obs.shape == (n, 12) and obs.dtype == np.float32 and list(info["run"]) == list(range(n))
    traj = [obs]
    # the calling thread's block (_Core._own): none, all, then parts that split sets of lanes
    # so that some environments step alone (one active in a set's part), the others in lanes
    own = iter([0, n, 1, 5])
    venv._core._own = lambda loads: next(own)
    for _ in range(4):
        obs, rew, term, trunc, info = venv.step(hover(venv, n))
        traj.append(obs)
    for i in range(n):
        env = ShipLandingEnv("rpc", SETS)
        o, _ = env.reset(options={"run": i, "root_seed": 5})
        single = [o] + [env.step(hover(env))[0] for _ in range(4)]
        np.testing.assert_array_equal(np.array(traj)[:, i], np.array(single))
        np.testing.assert_array_equal(venv._core.e.X[i], env.state)
    venv.close()
    assert venv._core._pool is None
    x = venv._core.e.X.copy()
    venv.step(hover(venv, n))  # after close(): every block still steps, in the caller
    assert not np.any(np.all(venv._core.e.X == x, axis=1))


@pytest.mark.parametrize("threads", [0, -1, True, 1.5, 10**6])
def test_bad_threads_are_refused(threads):
    with pytest.raises(ValueError, match=r"threads .* must be a whole number in \[1, "):
        ShipLandingVectorEnv(2, "rpc", SETS, threads=threads)


@pytest.mark.parametrize("threads", [1, 2])
def test_next_step_autoreset(threads):
    if threads > available_cores():
        pytest.skip("one core: no second thread")
    venv = ShipLandingVectorEnv(2, "rpc", SETS, threads=threads)  # 2: each episode starts again in its own thread
    assert venv.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.NEXT_STEP
    venv.reset(options={"root_seed": 1})
    for k in range(5):
        obs, rew, term, trunc, info = venv.step(hover(venv, 2))
    assert np.all(trunc) and not np.any(term) and list(info["status"]) == ["completed"] * 2
    obs, rew, term, trunc, info = venv.step(hover(venv, 2))  # the action is ignored
    assert not np.any(term | trunc) and np.all(rew == 0.0) and list(info["run"]) == [2, 3]
    for i, run in enumerate((2, 3)):  # the next runs of the same root seed
        env = ShipLandingEnv("rpc", SETS)
        np.testing.assert_array_equal(obs[i], env.reset(options={"run": run, "root_seed": 1})[0])
    obs2, *_ = venv.step(hover(venv, 2))
    assert np.all(obs2 != obs)  # stepping again


def test_bad_actions_and_order():
    venv = ShipLandingVectorEnv(2, "rpc", SETS)
    with pytest.raises(RuntimeError, match="reset"):
        venv.step(hover(venv, 2))
    venv.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        venv.step(hover(venv, 3))
    bad = hover(venv, 2).astype(float)
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match="non-finite"):
        venv.step(bad)


def test_make_vec_and_spaces():
    venv = gymnasium.make_vec(
        "ShipLanding-v0", num_envs=4, vectorization_mode="vector_entry_point", scenario="rpc", overrides=SETS
    )
    assert venv.num_envs == 4
    assert venv.observation_space.shape == (4, 12) and venv.action_space.shape == (4, 4)
    obs, _ = venv.reset(seed=3)
    assert venv.observation_space.contains(obs)
    venv.close()


def test_the_calling_thread_s_block_balances_its_loads():
    """_Core._own: the calling thread loads the new episodes, then steps a block sized so that
    every thread has the same work at the last measured costs (an even split before any)."""
    if available_cores() < 2:
        pytest.skip("one core: no second thread")
    core = ShipLandingVectorEnv(10, "rpc", SETS, threads=2)._core
    assert core._own(4) == 5  # nothing measured yet
    core._cost = [1.0, 3.0]  # s per env step, per load
    assert (core._own(0), core._own(2), core._own(3), core._own(9)) == (5, 2, 0, 0)
