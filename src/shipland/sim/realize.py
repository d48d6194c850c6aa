"""Per-run realisations: seeds, the truth record with this run's uncertainty draws, the
initial state, turbulence, sensor noise and the spectral ship's sea.

Randomness: run ``i`` of root seed ``S`` gets ``SeedSequence(S, spawn_key=(i,))``, the
same child as ``SeedSequence(S).spawn(N)[i]`` for any N. Its children are the
independent streams for waves (the paper's phases), turbulence, sensor noise, dispersion,
ship disturbances and the spectral sea (frequency jitter and phases of its components).
So run i is identical whatever the batch size, chunking or workers.

Truth and nominal: the ``helicopter`` section is the nominal model. The uncertainty draws
of ``[dispersion]`` multiply fields of the **truth** record only (``TRUTH_DRAWS``); the
controller keeps the nominal record (``records.pack_nominal``). Each run's draws are
returned with it, under the names ``DRAW_NAMES``, and recorded with the run.
"""

from collections import namedtuple

import numpy as np

from shipland.config.scenario import encounter_speed, lever_arm
from shipland.disturbances import sea
from shipland.disturbances.turbulence import turbulence_realization
from shipland.models.ship import spectral_initial_state
from shipland.sim.initial import to_state
from shipland.sim.records import copy_record, pack_truth, set_phases

# (spawning more children leaves the first ones unchanged: SeedSequence.spawn)
STREAM_WAVES, STREAM_TURBULENCE, STREAM_NOISE, STREAM_DISPERSION, STREAM_SHIP, STREAM_SEA = range(6)
STREAM_AIR = 6  # the aero wind's velocity turbulence (atmosphere, then the wake's fluctuation)
N_STREAMS = 7

#: (dispersion key, truth fields each multiplied by its own factor 1 + U(-1, 1) pct/100),
#: in the order they are drawn
TRUTH_DRAWS = (
    ("mass_pct", ("m",)),
    ("inertia_pct", ("I_x", "I_y", "I_z")),
    ("rotor_pct", ("C_m", "D_m", "C_t", "D_t", "M_a", "L_b")),
    ("main_efficiency_pct", ("eff_m",)),
    ("tail_efficiency_pct", ("eff_t",)),
)
#: additive draws after the factors: CG offset [m] (uniform +/- dispersion.cg_offset per
#: axis) and sensor bias of [xi_1 (m), V_1 (m/s), eta_1 (rad)] (normal, noise.*_bias_std)
OFFSET_NAMES = ("cg_x_m", "cg_y_m", "cg_z_m")
BIAS_NAMES = tuple(
    f"bias_{q}_{a}" for q, axes in (("xi", "xyz"), ("V", "xyz"), ("eta", ("phi", "theta", "psi"))) for a in axes
)
_FACTOR_NAME = {"m": "mass_factor", "eff_m": "T_m_efficiency", "eff_t": "T_t_efficiency"}
DRAW_NAMES = (
    tuple(_FACTOR_NAME.get(n, f"{n}_factor") for _, names in TRUTH_DRAWS for n in names) + OFFSET_NAMES + BIAS_NAMES
)


def run_seed(root_seed, run):
    """The SeedSequence of run ``run`` under ``root_seed``."""
    return np.random.SeedSequence(int(root_seed), spawn_key=(int(run),))


def stream(run, root_seed, k):
    """Random stream k (``STREAM_*``) of run ``run``: the generator of child k of
    :func:`run_seed`, ``run_seed(root_seed, run).spawn(N_STREAMS)[k]``, made directly
    (that child is ``SeedSequence(root_seed, spawn_key=(run, k))``): a run makes only the
    streams it draws from."""
    return np.random.default_rng(np.random.SeedSequence(int(root_seed), spawn_key=(int(run), int(k))))


def _motion(sc, rng):
    sp = sc.ship.spectral
    Hs, Tp = sp.hs_tp()
    return sea.spectral_ship(
        rng,
        Hs=Hs,
        Tp=Tp,
        spectrum_name=sp.spectrum,
        gamma=sp.gamma,
        n_components=sp.components,
        speed=encounter_speed(sc),
        heading_deg=sp.heading_deg,
        rao=sea.rao_table(sp.rao_file),
    )


def ship_motion(sc, run, root_seed=None):
    """The spectral ship's wave motion of run ``run`` (``disturbances.sea.ShipMotion``, about
    the CG; ``.deck_spot(lever_arm)`` for the landing spot): the same draws as
    :func:`realize`, so the analytic sums of a simulated run can be rebuilt from its seed."""
    if sc.ship.model != "spectral":
        raise ValueError(f"ship.model = {sc.ship.model!r}: only the spectral ship has a wave motion")
    root_seed = sc.sim.seed if root_seed is None else root_seed
    return _motion(sc, stream(run, root_seed, STREAM_SEA))


def deck_samples(sc, motion, t):
    """What the deck-motion predictor measures (``control.cascade.deck_sample``) of the
    spectral ship's wave motion ``motion`` at times t [s]: (len(t), 3) rows of (vertical
    velocity of the landing spot [m/s], deck roll, pitch [rad]), the angles about the mean
    attitude of ``[initial]``. Exact rigid-body kinematics: the spot's vertical velocity is
    the CG's heave rate plus d/dt of e_z^T R_t2 r (r: ``lever_arm``)."""
    d, v = motion.derivatives(t, (0, 1))  # heave, roll, pitch and their rates
    eta0 = to_state(sc, (0.0, 0.0, 0.0))[0][15:17]
    phi, theta = eta0[0] + d[1], eta0[1] + d[2]
    rx, ry, rz = lever_arm(sc)
    sf, cf, st, ct = np.sin(phi), np.cos(phi), np.sin(theta), np.cos(theta)
    fd, td = v[1], v[2]
    vz = v[0] - ct * td * rx + (cf * ct * fd - sf * st * td) * ry - (sf * ct * fd + cf * st * td) * rz
    return np.stack([vz, phi, theta], axis=1)


def _record_times(sc):
    """The times of the ship's record before the flight (empty without one)."""
    dpr = sc.control.deck_predictor
    n = int(round(dpr.ship_record_s * dpr.rate_hz))
    if n == 0 or sc.ship.model != "spectral" or sc.mission.timing != "quiescent":
        return np.zeros(0)
    return -np.arange(n, 0, -1) / dpr.rate_hz


def ship_record(sc, run, root_seed=None, motion=None):
    """The ship's own motion before the flight, for the deck-motion predictor
    (``control.deck_predictor.ship_record_s``): :func:`deck_samples` at t = -n dt, ..., -dt
    (dt = 1 / ``rate_hz``), (n, 3); empty (0, 3) without a record. The ship's motion does
    not depend on the helicopter, so run ``run``'s sea gives its past as well as its future
    (``motion``: that run's :func:`ship_motion`, if the caller has it)."""
    t = _record_times(sc)
    if t.size == 0:
        return np.zeros((0, 3))
    return deck_samples(sc, ship_motion(sc, run, root_seed) if motion is None else motion, t)


#: one run's realisation (:func:`realize_run`)
Realization = namedtuple("Realization", "pt x0 turb noise draws sea sea_coef record")


def realize(sc, run, root_seed=None, base=None):
    """Per-run kernel inputs: (truth record, x0, turbulence (n, 6), noise (n, 9), draws,
    sea (n_knots, 6)) (:func:`realize_run`, the whole knot table)."""
    return tuple(realize_run(sc, run, root_seed, base))[:6]


def realize_run(sc, run, root_seed=None, base=None, *, lazy_sea=False, record=False):
    """Run ``run``'s :class:`Realization`: the truth record, x0, turbulence (n, 6), noise
    (n, 12), draws, the sea's knot table and coefficients, the ship's record.

    ``base``: ``pack_truth(sc)`` if the caller already has it (a batch packs it once).
    ``draws``: float64 array of this run's truth draws, in the order of ``DRAW_NAMES``
    (factors 1, offsets and biases 0 without uncertainty). ``sea``: the spectral ship's knot
    table (``ShipMotion.knot_table``: wave accelerations and jerks of heave, roll and pitch
    every ``disturbances.sea.KNOT_DT`` over the run, ``sea.knot_rows`` rows; memory
    O(duration x 50 Hz)), empty (0, 6) for the paper's ship and with ``lazy_sea``;
    ``sea_coef``: with ``lazy_sea``, the (7, n) coefficients the engine computes the table
    from as the run advances (``sim.kernel.plant.sea_ahead``), else (0, 0). ``record``: with
    ``record=True``, :func:`ship_record` of the same motion (no second realisation), else
    (0, 3).
    """
    root_seed = sc.sim.seed if root_seed is None else root_seed
    varrho = (
        stream(run, root_seed, STREAM_WAVES).uniform(0.0, 2 * np.pi, 3)
        if sc.ship.random_phases
        else np.array(sc.ship.phases, dtype=float)
    )
    ship_phases = stream(run, root_seed, STREAM_SHIP).uniform(0.0, 2 * np.pi, 6)
    pt = copy_record(pack_truth(sc) if base is None else base)
    set_phases(pt, varrho, ship_phases)
    x0 = to_state(sc, varrho)[0]
    if sc.ship.model == "spectral":
        motion = _motion(sc, stream(run, root_seed, STREAM_SEA))
        disp, rates = motion.initial_conditions()
        x0[12:24] = spectral_initial_state(x0[12:24], disp, rates)
        knots, coef = (
            (np.zeros((0, 6)), motion.knot_coefficients())
            if lazy_sea
            else (motion.knot_table(sc.sim.duration, sea.KNOT_DT, margin=1.0), np.zeros((0, 0)))
        )
        rec = ship_record(sc, run, root_seed, motion) if record else np.zeros((0, 3))
    else:
        knots, coef, rec = np.zeros((0, 6)), np.zeros((0, 0)), np.zeros((0, 3))
    d = sc.dispersion
    g = stream(run, root_seed, STREAM_DISPERSION)
    x0[0:3] += g.normal(0.0, 1.0, 3) * d.initial_position_std
    x0[3:6] += g.normal(0.0, 1.0, 3) * d.initial_velocity_std
    x0[6:9] += g.normal(0.0, 1.0, 3) * d.initial_attitude_std
    draws = []
    for key, names in TRUTH_DRAWS:
        factors = 1.0 + g.uniform(-1.0, 1.0, len(names)) * getattr(d, key) / 100.0
        for name, f in zip(names, factors):
            pt[name] *= f
            draws.append(f)
    cg = g.uniform(-1.0, 1.0, 3) * np.array(d.cg_offset)
    pt["cg_x"], pt["cg_y"], pt["cg_z"] = cg
    nz = sc.noise
    bias = g.normal(0.0, 1.0, 9) * np.repeat([nz.position_bias_std, nz.velocity_bias_std, nz.attitude_bias_std], 3)
    pt["bias"] = bias
    draws += list(cg) + list(bias)
    tu = sc.turbulence
    if tu.enabled and any(tu.sigma):
        scale = np.array([tu.translational_scale] * 3 + [tu.rotational_scale] * 3)
        turb = turbulence_realization(
            stream(run, root_seed, STREAM_TURBULENCE),
            sc.sim.duration,
            tu.rate_hz,
            np.array(tu.sigma) * scale,
            tu.length_scale,
            tu.V_wind,
            tu.normalization,
        )
    else:
        turb = np.zeros((0, 6))
    if nz.position_std > 0 or nz.velocity_std > 0 or nz.attitude_std > 0 or nz.rate_std > 0:
        n = int(round(sc.sim.duration * sc.sim.control_rate_hz)) + 2
        std = np.repeat([nz.position_std, nz.velocity_std, nz.attitude_std], 3)
        gn = stream(run, root_seed, STREAM_NOISE)
        noise = np.zeros((n, 12))
        noise[:, :9] = gn.standard_normal((n, 9)) * std
        noise[:, 9:] = gn.standard_normal((n, 3)) * nz.rate_std  # drawn after: the first 9 keep
    else:  # their values
        noise = np.zeros((0, 12))
    return Realization(pt, x0, turb, noise, np.array(draws, dtype=float), knots, coef, rec)


def sea_table_shape(sc):
    """(rows, 6) of a run's knot table ((0, 6) for the paper's ship)."""
    if sc.ship.model != "spectral":
        return 0, 6
    return sea.knot_rows(sc.sim.duration, sea.KNOT_DT, 1.0), 6


def realize_air(sc, run, root_seed=None):
    """The aero wind's per-run samples (``disturbances.airwake.air_table``: the atmosphere's
    velocity turbulence, inertial, and the wake's unit fluctuation, held at
    ``turbulence.rate_hz``), (n, 6); empty (0, 6) with the paper's wind."""
    if sc.wind.model != "aero":
        return np.zeros((0, 6))
    from shipland.config.spec import initial_attitudes, wind_over_deck_of
    from shipland.disturbances.airwake import air_table, sfs2_params
    from shipland.disturbances.wind import KT

    root_seed = sc.sim.seed if root_seed is None else root_seed
    S, az = wind_over_deck_of(sc)
    psi2 = initial_attitudes(sc.initial)[1][2]
    return air_table(
        stream(run, root_seed, STREAM_AIR),
        sc.sim.duration,
        sc.turbulence.rate_hz,
        S,
        az,
        sc.wind.speed_kt * KT,
        psi2,
        sc.aero.turbulence_height,
        sfs2_params(sc.airwake),
        turbulence=sc.aero.turbulence,
    )


def wake_grid(sc):
    """The airwake of the scenario's relative wind on the run grid (``airwake.run_grid``),
    the same for every run; empty without the aero wind or with airwake.model = 'none'."""
    if sc.wind.model != "aero" or sc.airwake.model == "none":
        return np.zeros((0, 0, 0, 6))
    from shipland.config.spec import wind_over_deck_of
    from shipland.disturbances import airwake

    S, az = wind_over_deck_of(sc)
    table = airwake.load_table(sc.airwake.table) if sc.airwake.model == "table" else None
    return airwake.run_grid(sc.airwake.model, S, az, airwake.sfs2_params(sc.airwake), table)
