"""ShipLanding-v0: gymnasium API compliance, seeding, events, and the same plant as simulate."""

import subprocess
import sys
import warnings
from pathlib import Path

import numpy as np
import pytest

gymnasium = pytest.importorskip("gymnasium")

import shipland.envs  # noqa: E402,F401 - registers ShipLanding-v0
from shipland.control.mission import builtin_control  # noqa: E402
from shipland.envs import ShipLandingEnv  # noqa: E402
from shipland.config.scenario import load_scenario  # noqa: E402
from shipland.core import layout as L  # noqa: E402

pytestmark = pytest.mark.slow  # the environments compile their own step kernel (sim.kernel.env_step.env_steps)

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow
def test_check_env_passes():
    from gymnasium.utils.env_checker import check_env

    env = ShipLandingEnv("landing", ["sim.duration=1"])
    with warnings.catch_warnings():
        # physical (not normalised) action bounds and an unbounded observation are by design
        warnings.filterwarnings("ignore", message=".*symmetric and normalized space.*")
        warnings.filterwarnings("ignore", message=".*infinity.*")
        check_env(env, skip_render_check=True)


def test_registered_and_spaces_are_physical():
    env = gymnasium.make("ShipLanding-v0", scenario="landing", overrides=["sim.duration=1"])
    sc = load_scenario("landing")
    assert env.observation_space.shape == (12,) and env.observation_space.dtype == np.float32
    a = env.action_space
    assert a.shape == (4,) and a.dtype == np.float32
    assert a.low[0] == np.float32(sc.control.limits.T_m_min)
    assert a.high[0] == np.float32(sc.control.limits.T_m_max)
    assert np.all(a.low[1:] < 0) and np.all(a.high[1:] > 0)  # torques of both signs, N m
    obs, info = env.reset(seed=0)
    x0 = env.unwrapped.state
    assert obs.dtype == np.float32
    np.testing.assert_allclose(obs[:3], x0[0:3] - x0[12:15], rtol=1e-6)  # xi = xi_1 - xi_2
    env.close()


def hover_action(env):
    p = env.unwrapped.nominal
    return np.array([p.m * p.g, 0.0, 0.0, 0.0], dtype=np.float32)


def roll(env, seed, n, options=None):
    obs, _ = env.reset(seed=seed, options=options)
    out = [obs]
    for _ in range(n):
        obs, *_ = env.step(hover_action(env))
        out.append(obs)
    return np.array(out)


def test_seeding_is_reproducible_and_seeds_differ():
    env = ShipLandingEnv("landing", ["sim.duration=1"])
    a, b, c = roll(env, 7, 5), roll(env, 7, 5), roll(env, 8, 5)
    np.testing.assert_array_equal(a, b)
    assert np.abs(a - c).max() > 0.0  # other waves / ship phases / turbulence
    d = roll(env, None, 0, options={"run": 3, "root_seed": 11})
    e = roll(env, 123, 0, options={"run": 3, "root_seed": 11})
    np.testing.assert_array_equal(d, e)  # an explicit realisation ignores the np_random seed


def test_truncated_at_the_duration():
    env = ShipLandingEnv("rpc", ["sim.duration=0.05"], control_period=0.01)
    env.reset(seed=0)
    for k in range(5):
        _, _, terminated, truncated, info = env.step(hover_action(env))
    assert truncated and not terminated
    assert info["status"] == "completed" and info["t"] == pytest.approx(0.05)
    with pytest.raises(RuntimeError):
        env.step(hover_action(env))


def test_no_torque_leaves_the_envelope_with_a_penalty():
    env = ShipLandingEnv("landing", control_period=0.01)
    env.reset(seed=0)
    for _ in range(2000):
        _, reward, terminated, truncated, info = env.step(hover_action(env))
        if terminated or truncated:
            break
    assert terminated and info["status"] in ("left_envelope", "diverged")
    assert reward < -50.0
    assert np.all(np.isfinite(env.unwrapped.state))


def test_control_period_must_be_a_multiple_of_dt():
    with pytest.raises(ValueError, match="multiple"):
        ShipLandingEnv("rpc", control_period=0.0015)


def test_ideal_outer_loop_is_refused():
    with pytest.raises(ValueError, match="ideal-outer-loop"):
        ShipLandingEnv("paper-rpc-ideal")


def builtin_rollout(env, options):
    """The built-in controller through the env (as examples/gym_rollout.py): rotor actions."""
    from shipland.sim.records import pack_user

    env.reset(options=options)
    user = pack_user(env.scenario.control.user)
    c, out = np.zeros(L.N_C), L.new_control_out()[0]
    states, rewards = [env.state.copy()], []
    while True:
        builtin_control(env.t, c, env.measurement, env.nominal, user, out)
        _, r, terminated, truncated, info = env.step(out.u.copy())
        states.append(env.state.copy())
        rewards.append(r)
        if terminated or truncated:
            return np.array(states), rewards, info


@pytest.mark.parametrize(
    "name, overrides",
    [
        ("rac", []),
        ("rpc", ["sim.duration=1"]),
        ("landing", ["noise.position_std=0.01", "noise.delay=0.003", "dispersion.mass_pct=10"]),
    ],
)
def test_same_plant_as_simulate(name, overrides):
    """At the controller's own rate, the env stepped with the built-in controller's rotor
    inputs is `simulate`'s run to 1e-12 over the whole episode (the same compiled plant
    step, measurement, noise, delay and truth draws)."""
    from shipland.sim.simulate import simulate

    sc = load_scenario(name, overrides + ["sim.log_rate_hz=1000"])
    env = ShipLandingEnv(sc, control_period=sc.ctrl_every * sc.sim.dt, action="rotor")
    states, rewards, info = builtin_rollout(env, {"run": 0, "root_seed": sc.sim.seed})
    res = simulate(sc, threads=1)
    n = res.n_logged[0]
    logged = res.logs[0, :n, L.L_X : L.L_X + L.N_X]
    assert len(states) == n
    assert np.abs(states - logged).max() <= 1e-12
    assert info["status"] == res.status()
    assert info["truth"] == res.truth_draws()
    if res.status() == "touchdown":
        td = res.touchdown()
        assert info["touchdown"]["time_s"] == pytest.approx(td["time_s"], abs=1e-12)
        assert info["touchdown"]["radius"] == pytest.approx(td["radius"], abs=1e-12)
        assert info["success"] == res.success()
        assert rewards[-1] > 50.0 if res.success() else rewards[-1] < 1.0


def test_normalized_actions_map_onto_the_wrench_bounds():
    """action="normalized": [-1, 1] per component, -1/+1 = the physical wrench bounds; the
    two action forms then give the same trajectory."""
    from gymnasium.utils.env_checker import check_env

    a = ShipLandingEnv("landing", ["sim.duration=0.2"], action="normalized")
    b = ShipLandingEnv("landing", ["sim.duration=0.2"])
    assert np.all(a.action_space.low == -1) and np.all(a.action_space.high == 1)
    check_env(a, skip_render_check=True)
    lo, hi = b.action_space.low.astype(float), b.action_space.high.astype(float)
    hover = np.array([b.nominal.m * b.nominal.g, 0.0, 0.0, 0.0])
    a.reset(options={"run": 1}), b.reset(options={"run": 1})
    for _ in range(10):
        a.step((2 * (hover - lo) / (hi - lo) - 1).astype(np.float32))
        b.step(hover.astype(np.float32))
    np.testing.assert_allclose(a.state, b.state, rtol=0, atol=1e-5)


def test_rgb_array_render():
    pytest.importorskip("matplotlib")
    env = ShipLandingEnv("landing", ["sim.duration=1"], render_mode="rgb_array")
    env.reset(seed=0)
    img = env.render()
    assert img.dtype == np.uint8 and img.ndim == 3 and img.shape[2] == 3
    assert img.std() > 5  # something is drawn
    with pytest.raises(ValueError, match="render_mode"):
        ShipLandingEnv("landing", render_mode="human")


def test_example_rolls_out():
    """examples/gym_rollout.py lands rac (its wall time: benchmarks/checks.py)."""
    proc = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "gym_rollout.py"), "--scenario", "rac"],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr[-2000:]
    assert "episode return" in proc.stdout and "status touchdown" in proc.stdout
