"""Gymnasium environment ``ShipLanding-v0``: land the helicopter on the moving deck.

Optional extra: ``pip install 'shipland[rl]'`` (gymnasium). Importing this module
registers ``ShipLanding-v0``, so ``gymnasium.make("ShipLanding-v0", scenario="landing")``
works after ``import shipland.envs``.

The environment wraps the library's own plant, nothing else: each step holds the
rotor inputs and advances the compiled truth plant (``shipland.sim.engine.plant_rhs``
through ``rk4_plant``, with the scenario's wind, gust and turbulence from
``engine.disturbance`` and actuator faults from ``engine.apply_faults``) by one control
period; the per-episode randomness (waves, ship phases, turbulence, sensor noise,
dispersion) is ``shipland.sim.simulate.realize``; observations come from
``engine.measure`` (sensor noise and the measurement delay included). With
``control_period`` equal to the scenario's controller period and the built-in
controller in the loop (``examples/gym_rollout.py``), the trajectory is the one
``simulate`` computes.
"""

import math

import numba
import numpy as np

try:
    import gymnasium
    from gymnasium import spaces
except ImportError as e:  # pragma: no cover - exercised only without the extra
    raise ImportError("shipland.envs needs gymnasium, an optional extra: "
                      "pip install 'shipland[rl]' (or pip install 'gymnasium>=0.29')") from e

from shipland.control.cascade import apply_limits
from shipland.models.helicopter import allocate, tau_gamma_of
from shipland.models.relative import relative_state
from shipland.sim import layout as L
from shipland.sim.engine import apply_faults, disturbance, measure, rk4_plant, state_event

ENV_ID = "ShipLanding-v0"


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _command(a, P, h, u, c):
    """Rotor inputs u (7) from the action a = [T_m, tau_gamma (3)] (Eq. 4 allocation), then
    the scenario's actuator limits (robust fidelity), exactly as the built-in controllers."""
    p = P[0]
    allocate(a[0], (a[1], a[2], a[3]), p, u)
    u[4] = 0.0
    u[5] = 0.0
    u[6] = 0.0
    apply_limits(u, p, h, c)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _advance(t0, x, u, P, turb, h, n_sub, xn, w, ua, work, rel):
    """``n_sub`` RK4 steps of the truth plant with u held (ZOH), the engine's events.

    Returns (status, info, steps done); ``rel`` holds the true relative state at the end.
    Touchdown: relative height <= z_td after a step. On a non-finite state x keeps the
    last finite value.
    """
    p = P[0]
    for j in range(n_sub):
        t = t0 + j * h
        disturbance(t, p, turb, w)
        for i in range(7):
            ua[i] = u[i]
        apply_faults(t, ua, w, p)
        rk4_plant(t, x, ua, w, p, h, xn, work[0], work[1], work[2], work[3], work[4])
        status, info = state_event(xn, p)
        if status == L.STATUS_DIVERGED:
            relative_state(x, rel)  # keep the last finite state
            return status, info, j + 1
        for i in range(L.N_X):
            x[i] = xn[i]
        relative_state(x, rel)
        if status != L.STATUS_RUNNING:
            return status, info, j + 1
        if rel[2] <= p.z_td:
            return L.STATUS_TOUCHDOWN, -1, j + 1
    return L.STATUS_RUNNING, -1, n_sub


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _measure(t, x, P, noise, k, y):
    measure(t, x, P[0], noise, k, y)


@numba.njit(cache=True, nogil=True, error_model="numpy")
def _tau_gamma(u, P):
    return tau_gamma_of(u, P[0])


def action_bounds(p):
    """(low, high) of [T_m (N), tau_gamma (3, N m)] for the parameter record ``p``: the thrust
    limits, and per axis the range of tau_gamma = A_tau M + tau_B (Eq. 4) over the corners
    of the actuator box (T_m limits, |T_t| <= T_t_max, |a_s|, |b_s| <= flap_max)."""
    P = np.array([p], dtype=L.PARAM_DTYPE)
    taus = []
    for T_m in (p["T_m_min"], p["T_m_max"]):
        for T_t in (p["T_t_min"], p["T_t_max"]):
            for a_s in (-p["flap_max"], p["flap_max"]):
                for b_s in (-p["flap_max"], p["flap_max"]):
                    taus.append(_tau_gamma(np.array([T_m, T_t, a_s, b_s]), P))
    taus = np.array(taus)
    low = np.concatenate([[p["T_m_min"]], taus.min(axis=0)]).astype(np.float32)
    high = np.concatenate([[p["T_m_max"]], taus.max(axis=0)]).astype(np.float32)
    return low, high


class ShipLandingEnv(gymnasium.Env):
    """Land the helicopter on the moving ship deck (the library's truth plant, Eqs. 3, 5-6).

    Observation (float32, 12): the measured relative state of Eq. (7),
    ``[xi (3, m), V (3, m/s), eta (3, rad), eta_dot (3, rad/s)]`` with xi = xi_1 - xi_2,
    V = V_1 - R_t2 V_2, eta = eta_1 - eta_2 (sensor noise and delay of the scenario).

    Action (float32, 4): ``[T_m (N), tau_gamma_x, tau_gamma_y, tau_gamma_z (N m)]``, the
    control-model inputs of Eq. (4); Box bounds from the actuator limits
    (:func:`action_bounds`). They are mapped to rotor inputs [T_m, T_t, a_s, b_s] with
    ``shipland.models.helicopter.allocate`` and, in the robust fidelity, clipped to the
    actuator limits like the built-in controllers.

    Step: the rotor inputs are held for ``control_period`` seconds (default 0.01 s = 10 RK4
    steps of the default 1 ms), integrating the plant with the scenario's disturbances.

    Reward per step, with dt = control_period, xi_d = ``target`` (default the deck target
    [0, 0, 0]) and weights (w_p, w_v, w_a) = ``weights`` (default (1, 0.1, 0.1))::

        r = -dt (w_p |xi - xi_d| + w_v |V| + w_a |eta|)        (true relative state)
          + success_bonus  (100)  on touchdown meeting the scenario's success criteria
                                  (radius <= mission.success_radius, sink rate and relative
                                  attitude limits)
          - crash_penalty  (100)  on divergence (non-finite state) or leaving the envelope.

    The running term is an integral over time, so returns do not depend on the step length.

    Termination: touchdown (true relative height <= mission.z_touchdown), divergence, or
    leaving the envelope (tilt beyond envelope.max_tilt_deg or distance beyond
    envelope.max_distance). Truncation: the scenario's sim.duration is reached.

    Seeding: ``reset(seed=S)`` seeds ``np_random``, which draws the episode's root seed;
    the realisation is ``simulate.realize(scenario, run, root_seed)``. ``reset(options=
    {"run": i, "root_seed": S})`` reproduces exactly run i of ``simulate(..., root_seed=S)``.

    Info: ``t`` (s), ``status`` (running / touchdown / diverged / left_envelope / timeout, or
    completed for an approach-only mission that reaches the duration, as ``simulate``),
    ``u`` (applied rotor inputs), ``xi`` (true relative position), ``touchdown`` (dict or
    None), ``success``, ``saturated_time_s``, ``run``, ``root_seed``.
    Attributes for controllers: ``t``, ``measurement`` (the 42-vector y a built-in
    controller samples), ``params`` (1-element ``PARAM_DTYPE`` array; ``params[0]`` is the
    record ``p``), ``control_period``, ``state`` (true plant state, 24).
    """

    metadata = {"render_modes": []}

    def __init__(self, scenario="landing", overrides=(), control_period=0.01, target=(0.0, 0.0, 0.0),
                 weights=(1.0, 0.1, 0.1), success_bonus=100.0, crash_penalty=100.0,
                 render_mode=None):
        from shipland.experiments.scenario import load_scenario
        from shipland.sim.simulate import realize

        if render_mode is not None:
            raise ValueError(f"render_mode {render_mode!r} is not supported (none are)")
        self.render_mode = None
        sc = scenario if hasattr(scenario, "sim") else load_scenario(scenario, overrides)
        if overrides and hasattr(scenario, "sim"):
            raise ValueError("overrides apply to a scenario name or path, not a Scenario object")
        self.scenario = sc
        h = sc.sim.dt
        n_sub = control_period / h
        if control_period <= 0 or abs(n_sub - round(n_sub)) > 1e-9 * max(1.0, n_sub):
            raise ValueError(f"control_period {control_period!r} s must be a positive whole "
                             f"multiple of sim.dt = {h:g} s")
        self.n_sub = int(round(n_sub))
        self.h = h
        self.control_period = self.n_sub * h
        self.delay = int(round(sc.noise.delay / self.control_period))
        self.n_max = int(round(sc.sim.duration / self.control_period))
        p0 = realize(sc, 0)[0]
        if p0["ideal_outer_loop"] > 0.5:
            raise ValueError("control.fidelity = 'ideal-outer-loop' feeds the designed Pi_1 to the "
                             "plant, which [T_m, tau_gamma] actions cannot express; use 'paper' or "
                             "'robust'")
        self.target = np.asarray(target, dtype=float)
        self.weights = tuple(float(w) for w in weights)
        self.success_bonus, self.crash_penalty = float(success_bonus), float(crash_penalty)
        low, high = action_bounds(p0)
        self.action_space = spaces.Box(low=low, high=high, dtype=np.float32)
        self.observation_space = spaces.Box(low=-np.inf, high=np.inf, shape=(12,), dtype=np.float32)
        # work arrays (reused, no allocation per step)
        self.state = np.zeros(L.N_X)
        self._xn = np.empty(L.N_X)
        self._u = np.zeros(7)
        self._w = np.zeros(6)
        self._ua = np.zeros(7)
        self._work = np.empty((5, L.N_X))
        self._rel = np.zeros(12)
        self._c = np.zeros(L.N_C)
        self._ybuf = np.zeros((self.delay + 1, L.N_Y))
        self.measurement = np.zeros(L.N_Y)
        self.params = None
        self.run = self.root_seed = None
        self.t = 0.0
        self._k = 0
        self._done = True

    # -- helpers ---------------------------------------------------------------------------
    def _sample(self):
        """Measurement at the current time into the delay buffer; returns the delayed one."""
        k = self._k
        slot = self._ybuf[k % (self.delay + 1)]
        _measure(self.t, self.state, self.params, self._noise, k, slot)
        src = self._ybuf[(k - self.delay) % (self.delay + 1)] if k >= self.delay else self._ybuf[0]
        self.measurement[:] = src
        return self.measurement[L.Y_REL:L.Y_REL + 12].astype(np.float32)

    def _info(self, status, touchdown=None):
        return {"t": self.t, "status": status, "u": self._ua[:4].copy(), "xi": self._rel[:3].copy(),
                "touchdown": touchdown, "success": bool(touchdown and touchdown["success"]),
                "saturated_time_s": float(self._c[L.C_SAT]), "run": self.run,
                "root_seed": self.root_seed}

    # -- gymnasium API ------------------------------------------------------------------------
    def reset(self, *, seed=None, options=None):
        from shipland.sim.simulate import realize

        super().reset(seed=seed)
        options = dict(options or {})
        if "root_seed" in options or "run" in options:
            self.run = int(options.get("run", 0))
            self.root_seed = int(options.get("root_seed", self.scenario.sim.seed))
        else:
            self.run = 0
            self.root_seed = int(self.np_random.integers(0, 2**62))
        p, x0, turb, noise = realize(self.scenario, self.run, self.root_seed)
        self.params = np.array([p], dtype=L.PARAM_DTYPE)
        self._turb = np.ascontiguousarray(turb, dtype=float)
        self._noise = np.ascontiguousarray(noise, dtype=float)
        self.state[:] = x0
        relative_state(self.state, self._rel)
        self._u[:] = 0.0
        self._ua[:] = 0.0
        self._c[:] = 0.0
        self._ybuf[:] = 0.0
        self.t = 0.0
        self._k = 0
        self._done = False
        return self._sample(), self._info("running")

    def step(self, action):
        if self._done:
            raise RuntimeError("step() after the episode ended: call reset()")
        a = np.asarray(action, dtype=float).reshape(4)
        if not np.all(np.isfinite(a)):
            raise ValueError(f"non-finite action {a!r}")
        _command(a, self.params, self.control_period, self._u, self._c)
        status, info_code, n_done = _advance(self.t, self.state, self._u, self.params, self._turb,
                                             self.h, self.n_sub, self._xn, self._w, self._ua,
                                             self._work, self._rel)
        self.t = (self._k * self.n_sub + n_done) * self.h
        self._k += 1
        rel = self._rel
        wp, wv, wa = self.weights
        reward = -(n_done * self.h) * (wp * float(np.linalg.norm(rel[:3] - self.target))
                                       + wv * float(np.linalg.norm(rel[3:6]))
                                       + wa * float(np.linalg.norm(rel[6:9])))
        terminated = truncated = False
        touchdown = None
        if status == L.STATUS_TOUCHDOWN:
            m = self.scenario.mission
            x, y = float(rel[0]), float(rel[1])
            touchdown = {"time_s": self.t, "x": x, "y": y, "radius": math.hypot(x, y),
                         "vz": float(rel[5]), "phi": float(rel[6]), "theta": float(rel[7]),
                         "psi": float(rel[8])}
            touchdown["success"] = bool(
                touchdown["radius"] <= m.success_radius and abs(touchdown["vz"]) <= m.max_sink_rate
                and max(abs(rel[6]), abs(rel[7]), abs(rel[8])) <= math.radians(m.max_attitude_deg))
            if touchdown["success"]:
                reward += self.success_bonus
            terminated = True
        elif status in (L.STATUS_DIVERGED, L.STATUS_LEFT_ENVELOPE):
            reward -= self.crash_penalty
            terminated = True
        elif self._k >= self.n_max:
            truncated = True
        if status != L.STATUS_RUNNING:
            name = L.STATUS_NAMES[int(status)]
        elif truncated:  # as simulate: an approach-only mission that lasts is "completed"
            name = "completed" if self.scenario.mission.mode == "approach" else "timeout"
        else:
            name = "running"
        obs = self._sample()
        self._done = terminated or truncated
        info = self._info(name, touchdown)
        if status in (L.STATUS_DIVERGED, L.STATUS_LEFT_ENVELOPE):
            info["reason_code"] = int(info_code)
        return obs, float(reward), terminated, truncated, info


if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="shipland.envs:ShipLandingEnv")
