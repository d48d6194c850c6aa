"""Gymnasium environment ``ShipLanding-v0``: land the helicopter on the moving deck.

Optional extra: ``pip install 'shipland[rl]'`` (gymnasium). Importing this module
registers ``ShipLanding-v0``, so ``gymnasium.make("ShipLanding-v0", scenario="landing")``
works after ``import shipland.envs``.

The environment is the engine's own plant step: each ``step`` holds the rotor inputs and
calls ``shipland.sim.kernel.loop.advance`` (disturbance stage, actuator faults, RK4 of the
truth plant, the events) for one control period, and observes through
``shipland.sim.kernel.plant.sample`` (sensor noise and delay). The per-episode randomness is
``shipland.sim.realize.realize_run``. With the same realisation and the same rotor inputs at
the same period, the trajectory is the one ``simulate`` computes, to rounding
(tests/control/test_gym_env.py checks 1e-12).

``ShipLandingVectorEnv`` (``gymnasium.vector.VectorEnv``, also ``gymnasium.make_vec(
"ShipLanding-v0", num_envs=N, vectorization_mode="vector_entry_point")``) steps N episodes in
one compiled call (``sim.kernel.env_step.env_steps``, the one step both environments use;
sets of four episodes advance in SIMD lanes), with next-step autoreset.
"""

from collections import namedtuple
from concurrent.futures import ThreadPoolExecutor
import time

import numba
import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover - exercised only without the extra
    raise ImportError("shipland.envs needs gymnasium, an optional extra: pip install 'shipland[rl]'") from e

from shipland.config.scenario import load_scenario
from shipland.core import layout as L
from shipland.core.cores import available_cores, is_core_count
from shipland.core.jit import KERNEL
from shipland.core.lanes import LANES, float_fields, pack_lane
from shipland.models.helicopter import tau_gamma_of
from shipland.sim.kernel.env_step import MODE, Envs, Steps, env_steps
from shipland.sim.kernel.lanes import PER_RUN, new_lane_work
from shipland.sim.kernel.loop import Clock, Inputs, new_work
from shipland.sim.kernel.plant import sample
from shipland.sim.realize import realize_air, realize_run, sea_table_shape, wake_grid
from shipland.sim.records import pack_nominal, pack_truth
from shipland.sim.result import touchdown_record, touchdown_safe

ENV_ID = "ShipLanding-v0"
ACTIONS = ("wrench", "normalized", "rotor")


@numba.njit(**KERNEL)
def _tau_gamma(u, pn):
    return tau_gamma_of(u, pn)


def action_bounds(pn):
    """(low, high) of [T_m (N), tau_gamma (3, N m)] for the nominal record ``pn``: the thrust
    limits, and per axis the range of tau_gamma = A_tau M + tau_B (Eq. 4) over the corners
    of the actuator box (T_m limits, |T_t| <= T_t_max, |a_s|, |b_s| <= flap_max)."""
    taus = []
    for T_m in (pn.T_m_min, pn.T_m_max):
        for T_t in (pn.T_t_min, pn.T_t_max):
            for a_s in (-pn.flap_max, pn.flap_max):
                for b_s in (-pn.flap_max, pn.flap_max):
                    taus.append(_tau_gamma(np.array([T_m, T_t, a_s, b_s]), pn))
    taus = np.array(taus)
    low = np.concatenate([[pn.T_m_min], taus.min(axis=0)])
    high = np.concatenate([[pn.T_m_max], taus.max(axis=0)])
    return low, high


def rotor_bounds(pn):
    """(low, high) of the rotor inputs [T_m, T_t, a_s, b_s] (N, N, rad, rad)."""
    return (
        np.array([pn.T_m_min, pn.T_t_min, -pn.flap_max, -pn.flap_max]),
        np.array([pn.T_m_max, pn.T_t_max, pn.flap_max, pn.flap_max]),
    )


class ShipLandingEnv(gymnasium.Env):
    """Land the helicopter on the moving ship deck (the library's truth plant, Eqs. 3, 5-6).

    Observation (float32, 12): the measured relative state of Eq. (7),
    ``[xi (3, m), V (3, m/s), eta (3, rad), eta_dot (3, rad/s)]`` with xi = xi_1 - xi_2,
    V = V_1 - R_t2 V_2, eta = eta_1 - eta_2 (sensor noise and delay of the scenario).

    Action, chosen by ``action``:

    * ``"wrench"`` (default; float32): ``[T_m (N), tau_gamma_x, tau_gamma_y, tau_gamma_z (N m)]``,
      the control-model inputs of Eq. (4), Box bounds from the actuator limits
      (:func:`action_bounds`); mapped to rotor inputs with the **nominal** model's allocation
      (``shipland.models.helicopter.allocate``) and, in the robust fidelity, clipped to the
      actuator limits like the built-in controllers;
    * ``"normalized"`` (float32): the same wrench scaled to [-1, 1] per component
      (-1 = low bound, +1 = high bound), the form RL libraries expect;
    * ``"rotor"`` (float64): the rotor inputs ``[T_m (N), T_t (N), a_s (rad), b_s (rad)]``
      applied as given (:func:`rotor_bounds` for the Box), for replaying a controller exactly.

    Step: the rotor inputs are held for ``control_period`` seconds (default 0.01 s = 10 RK4
    steps of the default 1 ms), integrating the plant with the scenario's disturbances.

    Reward per step, with dt = control_period, xi_d = ``target`` (default the deck target
    [0, 0, 0]) and weights (w_p, w_v, w_a) = ``weights`` (default (1, 0.1, 0.1))::

        r = -dt (w_p |xi - xi_d| + w_v |V| + w_a |eta|)        (true relative state)
          + success_bonus  (100)  on touchdown meeting the scenario's success criteria
          - crash_penalty  (100)  on divergence or leaving the envelope.

    Termination: touchdown (true relative height <= mission.z_touchdown), divergence, or
    leaving the envelope. Truncation: the scenario's sim.duration is reached.

    Seeding: ``reset(seed=S)`` seeds ``np_random``, which draws the episode's root seed;
    ``reset(options={"run": i, "root_seed": S})`` reproduces exactly run i of
    ``simulate(..., root_seed=S)`` (truth uncertainty draws included).

    Info: ``t`` (s), ``status``, ``u`` (applied rotor inputs), ``xi`` (true relative
    position), ``touchdown`` (dict or None), ``success``, ``saturated_time_s``, ``run``,
    ``root_seed``, ``truth`` (the episode's uncertainty draws).
    Attributes for controllers: ``t``, ``measurement`` (the 42-vector y a built-in
    controller samples), ``nominal`` (the nominal record a controller is designed with),
    ``control_period``, ``state`` (true plant state, 24).

    Rendering: ``render_mode="rgb_array"`` returns an RGB image (side and top views of the
    helicopter over the deck; needs matplotlib, ``pip install 'shipland[plot]'``).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 25}

    def __init__(
        self,
        scenario="landing",
        overrides=(),
        control_period=0.01,
        target=(0.0, 0.0, 0.0),
        weights=(1.0, 0.1, 0.1),
        success_bonus=100.0,
        crash_penalty=100.0,
        action="wrench",
        render_mode=None,
    ):
        if render_mode not in (None, "rgb_array"):
            raise ValueError(f"render_mode {render_mode!r} is not supported (None or 'rgb_array')")
        self.render_mode = render_mode
        self._core = core = _Core(
            1, scenario, overrides, control_period, target, weights, success_bonus, crash_penalty, action
        )
        for name in (
            "scenario",
            "action_mode",
            "n_sub",
            "h",
            "control_period",
            "delay",
            "n_steps",
            "nominal",
            "target",
            "weights",
            "success_bonus",
            "crash_penalty",
        ):
            setattr(self, name, getattr(core, name))
        self.action_space, self.observation_space = core.action_space, core.observation_space
        self.state = core.e.X[0]
        self.measurement = core.e.Y[0]
        self.run = self.root_seed = None
        self.t = 0.0
        self._sat_time = 0.0
        self._draws = {}
        self._done = True

    def _info(self, status, touchdown=None):
        core = self._core
        return {
            "t": self.t,
            "status": status,
            "u": core.e.U[0, :4].copy(),
            "xi": core.out.REL[0, :3].copy(),
            "touchdown": touchdown,
            "success": bool(touchdown and touchdown["success"]),
            "saturated_time_s": self._sat_time,
            "run": self.run,
            "root_seed": self.root_seed,
            "truth": dict(self._draws),
        }

    # -- gymnasium API ------------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        options = dict(options or {})
        if "root_seed" in options or "run" in options:
            self.run = int(options.get("run", 0))
            self.root_seed = int(options.get("root_seed", self.scenario.sim.seed))
        else:
            self.run = 0
            self.root_seed = int(self.np_random.integers(0, 2**62))
        obs, self._draws = self._core.load(0, self.run, self.root_seed)
        self.t = 0.0
        self._sat_time = 0.0
        self._done = False
        return obs, self._info("running")

    def step(self, action):
        if self._done:
            raise RuntimeError("step() after the episode ended: call reset()")
        core = self._core
        core.step(np.asarray(action, dtype=float).reshape(1, 4))
        o = core.outcome(0)
        if o.saturated:
            self._sat_time += self.control_period
        self.t = o.t
        self._done = o.terminated or o.truncated
        info = self._info(o.status, o.touchdown)
        if o.reason_code is not None:
            info["reason_code"] = o.reason_code
        return o.obs, o.reward, o.terminated, o.truncated, info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        from shipland.plotting.env_view import render_rgb

        return render_rgb(self.state, self.scenario)


Outcome = namedtuple("Outcome", "obs reward terminated truncated status t touchdown saturated reason_code")


class _Core:
    """N environments of one scenario in arrays (:class:`Envs`), stepped together by the
    compiled :func:`env_steps`; the settings and spaces of one environment. Shared by
    :class:`ShipLandingEnv` (N = 1) and :class:`ShipLandingVectorEnv`."""

    def __init__(
        self, n, scenario, overrides, control_period, target, weights, success_bonus, crash_penalty, action, threads=1
    ):
        if action not in ACTIONS:
            raise ValueError(f"action {action!r} is not one of {', '.join(ACTIONS)}")
        if overrides and hasattr(scenario, "sim"):
            raise ValueError("overrides apply to a scenario name or path, not a Scenario object")
        sc = scenario if hasattr(scenario, "sim") else load_scenario(scenario, overrides)
        if sc.control.fidelity == "ideal-outer-loop":
            raise ValueError(
                "control.fidelity = 'ideal-outer-loop' feeds the designed Pi_1 to the "
                "plant, which rotor-input actions cannot express; use 'paper' or "
                "'robust'"
            )
        self.scenario = sc
        h = sc.sim.dt
        n_sub = control_period / h
        if control_period <= 0 or abs(n_sub - round(n_sub)) > 1e-9 * max(1.0, n_sub):
            raise ValueError(
                f"control_period {control_period!r} s must be a positive whole multiple of sim.dt = {h:g} s"
            )
        self.action_mode = action
        self.n_sub = int(round(n_sub))
        self.h = h
        self.control_period = self.n_sub * h
        self.delay = int(round(sc.noise.delay / self.control_period))
        self.n_steps = sc.n_steps
        self.nominal = pack_nominal(sc)
        self._truth = pack_truth(sc)  # the truth record before the run's draws (realize_run's base)
        self.target = np.asarray(target, dtype=float)
        self.weights = tuple(float(w) for w in weights)
        self.success_bonus, self.crash_penalty = float(success_bonus), float(crash_penalty)
        self._lo, self._hi = action_bounds(self.nominal)
        if action == "wrench":
            self.action_space = spaces.Box(self._lo.astype(np.float32), self._hi.astype(np.float32), dtype=np.float32)
        elif action == "normalized":
            self.action_space = spaces.Box(-1.0, 1.0, shape=(4,), dtype=np.float32)
        else:
            lo, hi = rotor_bounds(self.nominal)
            self.action_space = spaces.Box(lo, hi, dtype=np.float64)
        self.observation_space = spaces.Box(low=-np.inf, high=np.inf, shape=(12,), dtype=np.float32)
        # the tables of every episode of a scenario have one shape: realise run 0 to size them
        r = realize_run(sc, 0, sc.sim.seed, lazy_sea=True)
        air = realize_air(sc, 0, sc.sim.seed)
        r.pt["delay_steps"] = self.delay  # the sensor delay in env steps
        # the fields every episode's truth record shares (sets of LANES steps in lanes), and the
        # float fields per lane: run 0's until an episode loads, so an empty lane computes on
        # finite numbers
        self._shared = np.frombuffer(bytearray(r.pt.tobytes()), dtype=r.pt.dtype)
        lanes = np.zeros(((n + LANES - 1) // LANES, len(float_fields(r.pt.dtype)), LANES))
        for lane in range(LANES):
            pack_lane(lanes[0], lane, self._shared, self._shared)
        lanes[:] = lanes[0]
        self.n = n
        self.e = Envs(
            np.zeros(n, dtype=r.pt.dtype).view(np.recarray),
            np.zeros((n,) + r.turb.shape),
            np.zeros((n,) + sea_table_shape(sc)),
            np.zeros((n,) + r.noise.shape),
            np.zeros((n, L.N_X)),
            np.zeros((n, 7)),
            np.zeros(n, dtype=L.CONTROL_OUT_DTYPE).view(np.recarray),
            np.full((n, L.N_S), np.nan),
            np.zeros((n, L.N_Y)),
            np.zeros((n, self.delay + 1, L.N_Y)),
            np.zeros(n, dtype=np.int64),
            np.zeros(n, dtype=np.int64),
            np.zeros((n,) + air.shape),
            np.ascontiguousarray(wake_grid(sc)),
            np.zeros((n,) + r.sea_coef.shape),
            np.zeros(n, dtype=np.int64),
            lanes,
        )
        self._pt = self.e.PT.view(np.ndarray)  # the truth records as a plain array (pack_lane)
        self.out = Steps(
            np.zeros((n, 12)),
            np.zeros(n),
            np.zeros(n, dtype=np.int64),
            np.zeros(n, dtype=np.int64),
            np.zeros(n),
            np.zeros(n, dtype=np.bool_),
        )
        self.clock = Clock(0.0, h, self.n_steps, self.n_sub, 0)
        # blocks of environments step in parallel, one thread and one scratch bundle each
        self.threads = max(1, min(threads, n))
        self._works = [(new_work(0), new_lane_work()) for _ in range(self.threads)]
        self._pool = ThreadPoolExecutor(self.threads - 1) if self.threads > 1 else None
        self._cost = [0.0, 0.0]  # seconds per env step and per episode load, as last measured
        self.active = np.ones(n, dtype=np.bool_)
        self._no_log, self._n_log = np.zeros((0, L.N_LOG)), np.zeros(1, dtype=np.int64)
        self._mode = MODE[action]

    def obs(self, i):
        return self.e.Y[i, L.Y_REL : L.Y_REL + 12].astype(np.float32)

    def load(self, i, run, root_seed):
        """Start environment i on run ``run`` of ``root_seed`` (``realize``): returns its first
        observation and the episode's uncertainty draws (dict)."""
        from shipland.sim.realize import DRAW_NAMES

        e = self.e
        pt, x0, turb, noise, draws, _, coef, _ = realize_run(self.scenario, run, root_seed, self._truth, lazy_sea=True)
        pt["delay_steps"] = self.delay  # the sensor delay in env steps
        e.PT[i], e.X[i], e.TURB[i], e.NOISE[i], e.SEA_COEF[i] = pt, x0, turb, noise, coef
        pack_lane(e.LANE[i // LANES], i % LANES, self._pt[i : i + 1], self._shared, PER_RUN)
        e.SEA_N[i] = 0  # the engine computes the episode's knot table as it advances
        if e.AIR.shape[1]:
            e.AIR[i] = realize_air(self.scenario, run, root_seed)
        e.U[i] = 0.0
        e.OUTS[i] = L.new_control_out()[0]
        e.SUMM[i] = np.nan
        e.YBUF[i] = 0.0
        e.K[i] = e.J[i] = 0
        self.out.REL[i] = 0.0
        sample(
            0.0,
            e.X[i],
            e.PT[i],
            Inputs(e.PT[i], e.TURB[i], e.SEA[i], e.NOISE[i], e.AIR[i], e.WAKE, e.SEA_COEF[i], e.SEA_N[i : i + 1]),
            0,
            e.YBUF[i],
            e.Y[i],
        )
        return self.obs(i), dict(zip(DRAW_NAMES, map(float, draws)))

    def step(self, actions, active=None, starts=()):
        """One env step of the active environments (all by default) with ``actions`` (n, 4).
        ``starts`` ((i, run, root_seed), inactive environments) start new episodes
        (:meth:`load`).

        Blocks of environments step in the pool's threads while the calling thread loads the
        new episodes, then steps a block of its own (:meth:`_own`): an inactive environment
        is not read in this step and the compiled step releases the GIL, so the Python of the
        loads runs beside the other blocks. The blocks do not change the episodes."""
        a = np.ascontiguousarray(actions, dtype=float)
        if not np.all(np.isfinite(a)):
            raise ValueError(f"non-finite action {a if self.n == 1 else 'in the batch'}")
        active = self.active if active is None else active
        weights = np.array(self.weights)

        def block(j, i0, i1):
            t = time.perf_counter()
            env_steps(
                self.clock,
                self.nominal,
                self._mode,
                a,
                self._lo,
                self._hi,
                self.e,
                active,
                self.target,
                weights,
                *self._works[j],
                self.out,
                self._no_log,
                self._n_log,
                i0,
                i1,
            )
            return time.perf_counter() - t

        if self._pool is None:  # one thread, or closed
            for s in starts:
                self.load(*s)
            block(0, 0, self.n)
            return
        m, k = self._own(len(starts)), self.threads
        b = [m + (self.n - m) * j // (k - 1) for j in range(k)]
        rest = [self._pool.submit(block, j, b[j - 1], b[j]) for j in range(1, k)]
        t = time.perf_counter()
        try:
            for s in starts:
                self.load(*s)
            t = time.perf_counter() - t
            block(0, 0, m)
        finally:
            spent = sum(f.result() for f in rest)
        self._cost = [spent / max(self.n - m, 1), t / len(starts) if starts else self._cost[1]]

    def _own(self, loads):
        """How many environments the calling thread steps after its ``loads`` episode loads:
        its share of the work (the loads counted as env steps at the last measured costs),
        so that every thread ends at about the same time."""
        per_step, per_load = self._cost
        if per_step <= 0.0:
            return self.n // self.threads
        work = self.n + loads * per_load / per_step
        return int(min(max(work / self.threads - loads * per_load / per_step, 0.0), self.n))

    def close(self):
        """Stop the block threads (a later :meth:`step` runs every block in the caller)."""
        if self._pool is not None:
            self._pool.shutdown()
            self._pool = None

    def outcome(self, i):
        """Environment i's :class:`Outcome` of the last step: the bonus or penalty of its
        event, termination (touchdown, crash) or truncation (the duration), its status name."""
        o = self.out
        status, reward, touchdown = int(o.STATUS[i]), float(o.REWARD[i]), None
        terminated = truncated = False
        if status == L.STATUS_TOUCHDOWN:
            touchdown = touchdown_record(self.e.SUMM[i])  # as the engine recorded it
            touchdown["success"] = touchdown_safe(touchdown, self.scenario.mission)
            if touchdown["success"]:
                reward += self.success_bonus
            terminated = True
        elif status in (L.STATUS_DIVERGED, L.STATUS_LEFT_ENVELOPE):
            reward -= self.crash_penalty
            terminated = True
        elif self.e.K[i] >= self.n_steps:
            truncated = True
        if status != L.STATUS_RUNNING:
            name = L.STATUS_NAMES[status]
        elif truncated:  # as simulate: an approach-only mission that lasts is "completed"
            name = "completed" if self.scenario.mission.mode == "approach" else "timeout"
        else:
            name = "running"
        crash = status in (L.STATUS_DIVERGED, L.STATUS_LEFT_ENVELOPE)
        return Outcome(
            self.obs(i),
            reward,
            terminated,
            truncated,
            name,
            float(o.T[i]),
            touchdown,
            bool(o.SAT[i]),
            int(o.INFO[i]) if crash else None,
        )


class ShipLandingVectorEnv(gymnasium.vector.VectorEnv):
    """``num_envs`` :class:`ShipLandingEnv` episodes stepped together in one compiled call
    (:func:`env_steps`), for reinforcement learning (``gymnasium.vector.VectorEnv``).

    The same scenario, plant, actions, observation and reward as :class:`ShipLandingEnv` (its
    keyword arguments, but ``render_mode``). Batched: observations (num_envs, 12) float32,
    actions (num_envs, 4), rewards, terminations and truncations (num_envs,). **Autoreset**
    (``metadata["autoreset_mode"]`` = next-step, gymnasium's default): the step that ends an
    episode returns its last observation with terminated or truncated set; the next ``step``
    starts that environment on a new episode (its action is ignored) and returns the first
    observation, reward 0 and neither flag.

    Episodes: ``reset(seed=S)`` draws the root seed from ``np_random`` (or
    ``options={"root_seed": S}``); environment i starts on run i of that root seed, and every
    later episode takes the next run number, as ``simulate(..., runs=...)`` would realise it
    (``info["run"]``). ``info``: arrays ``t`` (s), ``status`` (names), ``success`` (a
    touchdown within the scenario's limits), ``run``.

    ``threads`` (default: all cores, at most ``num_envs``): contiguous blocks of environments
    step in parallel, one per thread (the compiled step releases the GIL); the episodes do
    not depend on it. ``close()`` stops the threads.
    """

    def __init__(
        self,
        num_envs,
        scenario="landing",
        overrides=(),
        control_period=0.01,
        target=(0.0, 0.0, 0.0),
        weights=(1.0, 0.1, 0.1),
        success_bonus=100.0,
        crash_penalty=100.0,
        action="wrench",
        threads=None,
    ):
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or num_envs < 1:
            raise ValueError(f"num_envs {num_envs!r} must be a whole number >= 1")
        cores = available_cores()
        if threads is not None and not is_core_count(threads):
            raise ValueError(f"threads {threads!r} must be a whole number in [1, {cores}] (this machine's cores)")
        self._core = core = _Core(
            int(num_envs),
            scenario,
            overrides,
            control_period,
            target,
            weights,
            success_bonus,
            crash_penalty,
            action,
            int(threads or cores),
        )
        self.num_envs = core.n
        self.scenario, self.nominal, self.control_period = core.scenario, core.nominal, core.control_period
        self.metadata = {"autoreset_mode": gymnasium.vector.AutoresetMode.NEXT_STEP}
        self.single_action_space = core.action_space
        self.single_observation_space = core.observation_space
        self.action_space = gymnasium.vector.utils.batch_space(core.action_space, core.n)
        self.observation_space = gymnasium.vector.utils.batch_space(core.observation_space, core.n)
        self._obs = np.zeros((core.n, 12), dtype=np.float32)
        self._run = np.zeros(core.n, dtype=np.int64)
        self._ended = np.zeros(core.n, dtype=np.bool_)
        self._next_run = 0
        self.root_seed = None

    def _next(self, i):
        """Environment i's next episode: (i, run, root seed); run numbers in order of i."""
        self._run[i] = self._next_run
        self._next_run += 1
        return i, int(self._run[i]), self.root_seed

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        options = dict(options or {})
        self.root_seed = int(options["root_seed"]) if "root_seed" in options else int(self.np_random.integers(0, 2**62))
        self._next_run = 0
        for i in range(self.num_envs):
            self._core.load(*self._next(i))
        self._obs[:] = self._core.e.Y[:, L.Y_REL : L.Y_REL + 12]
        self._ended[:] = False
        n = self.num_envs
        info = {
            "t": np.zeros(n),
            "status": np.full(n, "running", dtype=object),
            "success": np.zeros(n, dtype=bool),
            "run": self._run.copy(),
        }
        return self._obs.copy(), info

    def step(self, actions):
        if self.root_seed is None:
            raise RuntimeError("step() before reset()")
        n, core = self.num_envs, self._core
        a = np.asarray(actions, dtype=float)
        if a.shape != (n, 4):
            raise ValueError(f"actions of shape {a.shape} must be ({n}, 4)")
        restart = self._ended.copy()
        # next-step autoreset: the ended episodes start again (their first observation)
        starts = [self._next(i) for i in np.flatnonzero(restart)]
        core.step(np.where(restart[:, None], 0.0, a), active=~restart, starts=starts)
        out, status = core.out, core.out.STATUS
        # vectorised for the running majority; Python only for the episodes that end or start
        rewards = np.where(restart, 0.0, out.REWARD)
        term = ~restart & (
            (status == L.STATUS_TOUCHDOWN) | (status == L.STATUS_DIVERGED) | (status == L.STATUS_LEFT_ENVELOPE)
        )
        trunc = ~restart & ~term & (core.e.K >= core.n_steps)
        self._obs[:] = core.e.Y[:, L.Y_REL : L.Y_REL + 12]
        names = np.full(n, "running", dtype=object)
        info = {
            "t": np.where(restart, 0.0, out.T),
            "status": names,
            "success": np.zeros(n, dtype=bool),
            "run": self._run.copy(),
        }
        for i in np.flatnonzero(term | trunc):
            o = core.outcome(i)
            rewards[i], names[i] = o.reward, o.status
            info["success"][i] = bool(o.touchdown and o.touchdown["success"])
        self._ended = term | trunc
        return self._obs.copy(), rewards, term, trunc, info

    def close_extras(self, **kwargs):
        self._core.close()


if ENV_ID not in gymnasium.registry:
    gymnasium.register(
        id=ENV_ID, entry_point="shipland.envs:ShipLandingEnv", vector_entry_point="shipland.envs:ShipLandingVectorEnv"
    )
