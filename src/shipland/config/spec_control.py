"""The controller's and the mission's tables of the scenario schema (``[observer]``,
``[control]`` and its laws, ``[mission]``): frozen dataclasses, one per TOML table, declared
like those of :mod:`shipland.config.spec` (which re-exports them; import them from there)."""

import math
from dataclasses import dataclass

from shipland.config.schema import NONNEG, POS, section, spec, table
from shipland.control import deck_predictor as dp
from shipland.core import layout as L

PI8 = math.pi / 8  # Sec. 5: the desired yaw psi_1d


@dataclass(frozen=True)
class ObserverSpec:
    p_d: float = spec(1.5, "", "high-power exponent p_d > 1 (Theorem 1)", lo=1.0, lo_open=True)
    lambda_1: float = spec(3.0, "", "observer (11) gain", **POS)
    lambda_2: float = spec(0.5, "", "observer (11) gain", **POS)
    lambda_3: float = spec(4.0, "", "observer (11) gain", **POS)
    lambda_4: float = spec(3.0, "", "observer (12) gain (missing in the paper; docs/corrections.md §4)", **POS)
    lambda_5: float = spec(0.2, "", "observer (12) gain", **POS)
    lambda_6: float = spec(0.5, "", "observer (12) gain", **POS)
    lambda_7: float = spec(3.0, "", "observer (31) gain (= lambda_1)", **POS)
    lambda_8: float = spec(0.5, "", "observer (31) gain (= lambda_2)", **POS)
    lambda_9: float = spec(4.0, "", "observer (31) gain (= lambda_3)", **POS)
    lambda_10: float = spec(3.0, "", "observer (32) gain (= lambda_4)", **POS)
    lambda_11: float = spec(0.2, "", "observer (32) gain (= lambda_5)", **POS)
    lambda_12: float = spec(0.5, "", "observer (32) gain (= lambda_6)", **POS)
    L_1: float = spec(0.0, "m/s^3", "bound on |d1_dot| (Assumption 3; bounds only)", **NONNEG)
    L_2: float = spec(0.0, "rad/s^3", "bound on |d2_dot| (bounds only)", **NONNEG)
    L_3: float = spec(0.0, "m/s^3", "bound on |d3_dot| (bounds only)", **NONNEG)
    L_4: float = spec(0.0, "rad/s^3", "bound on |d4_dot| (bounds only)", **NONNEG)


@dataclass(frozen=True)
class GuardSpec:
    Pi13_min_g: float = spec(0.5, "g", "robust mode: floor of the vertical acceleration demand Pi_13", **POS)
    tilt_max_deg: float = spec(30.0, "deg", "robust mode: maximum commanded tilt", lo=0.0, lo_open=True, hi=89.0)


@dataclass(frozen=True)
class LimitsSpec:
    T_m_min: float = spec(0.0, "N", "robust mode: main rotor thrust lower limit", **NONNEG)
    T_m_max: float = spec(181.5, "N", "robust mode: main rotor thrust upper limit (2.5 m g)", **POS)
    T_t_max: float = spec(15.0, "N", "robust mode: |tail rotor thrust| limit", **POS)
    flap_max_deg: float = spec(17.0, "deg", "robust mode: |a_s|, |b_s| limit", lo=0.0, lo_open=True, hi=45.0)


@dataclass(frozen=True)
class FiniteTimeSpec:
    k_alpha: tuple = spec(
        [1.62, 119.0, 29.6, 119.0],
        "",
        "reaching gains k_alpha [position, attitude, RAC altitude, RAC attitude]",
        n=4,
        **POS,
    )
    k_beta: tuple = spec(
        [0.41, 3.25, 3.25, 3.25],
        "",
        "surface gains k_beta [position, attitude, RAC altitude, RAC attitude]",
        n=4,
        **POS,
    )
    gamma: float = spec(
        9 / 7, "", "surface exponent gamma in (1, 2) (= q1/p1)", lo=1.0, hi=2.0, lo_open=True, hi_open=True
    )
    rho: float = spec(
        5 / 9, "", "reaching exponent rho in (0, 1) (= p2/q2)", lo=0.0, hi=1.0, lo_open=True, hi_open=True
    )


@dataclass(frozen=True)
class AdaptiveSMCSpec:
    c: tuple = spec(
        [0.52, 3.0, 5.0, 5.0],
        "1/s",
        "linear surface slopes [position, attitude, RAC altitude, RAC attitude]",
        n=4,
        **POS,
    )
    phi: float = spec(2.0, "", "boundary-layer width", **POS)
    gamma_k: float = spec(3.08, "", "adaptation rate of the switching gain", **NONNEG)
    k0: float = spec(0.0, "", "initial switching gain", **NONNEG)
    use_d_hat: bool = spec(True, "", "feed the fixed-time observers' estimate forward")


@dataclass(frozen=True)
class TrackingSpec:
    sink_rate: float = spec(0.5, "m/s", "tracking descent: largest reference sink rate", **POS)
    touchdown_sink_rate: float = spec(0.15, "m/s", "tracking descent: reference sink rate at the deck", **POS)
    slow_height: float = spec(
        0.3,
        "m",
        "tracking descent: below this reference height the sink rate falls linearly to touchdown_sink_rate",
        **POS,
    )
    sink_accel: float = spec(0.5, "m/s^2", "tracking descent: largest reference vertical acceleration", **POS)
    below_deck: float = spec(
        0.05,
        "m",
        "tracking descent: the reference keeps sinking to this depth below the deck (contact is sure)",
        **NONNEG,
    )
    climb_rate: float = spec(0.5, "m/s", "wave-off: reference climb rate back to the hover point", **POS)
    climb_accel: float = spec(
        6.0,
        "m/s^2",
        "wave-off: the climb-out reference starts from the measured height and rate and accelerates upward at this rate (below the climb authority T_m_max / m - g)",
        **POS,
    )
    align_height: float = spec(
        0.3,
        "m",
        "tracking descent: below this reference height the roll and pitch commands are held ever closer to the deck's",
        **POS,
    )
    align_margin_deg: float = spec(
        3.0, "deg", "tracking descent: largest roll/pitch command relative to the deck at touchdown", lo=0.0, hi=45.0
    )
    align_rate_deg_s: float = spec(
        0.0,
        "deg/s",
        "tracking descent: 0 = the roll/pitch band by height (align_height); > 0 = by time to touchdown: the commands may leave the deck's attitude by align_margin_deg + this rate x time to go (what the attitude loop can take back before touchdown)",
        **NONNEG,
    )
    align_settle_s: float = spec(
        0.25,
        "s",
        "tracking descent, time band (align_rate_deg_s > 0): the last seconds before touchdown in which the band stays at align_margin_deg (the command filter and the attitude loop settle)",
        **NONNEG,
    )
    align_yaw: bool = spec(
        True, "", "tracking descent: the yaw command turns from psi_1d to the deck's yaw during the descent"
    )
    alpha: tuple = spec(
        [0.02, 1.3],
        "",
        "tracking descent position NTSM gains [alpha_s (surface), alpha_r (reaching)] (defaults: the RPC's alpha_1, alpha_2)",
        n=2,
        **POS,
    )
    beta: tuple = spec(
        [0.5, 1.3],
        "",
        "tracking descent position NTSM gains [beta_s, beta_r] (defaults: the RPC's beta_1, beta_2)",
        n=2,
        **POS,
    )


@dataclass(frozen=True)
class DeckPredictorSpec:
    rate_hz: float = spec(
        1.0 / dp.DEFAULT_DT,
        "Hz",
        "deck-motion predictor sample rate (decimated from the controller; must divide sim.control_rate_hz)",
        **POS,
    )
    order: int = spec(
        dp.DEFAULT_ORDER, "", "autoregressive order p of each channel", lo=3, hi=dp.MAX_ORDER, integer=True
    )
    forgetting: float = spec(
        dp.DEFAULT_LAMBDA, "", "recursive-least-squares forgetting factor", lo=0.9, hi=1.0, lo_open=True
    )
    warmup_s: float = spec(
        90.0,
        "s",
        "no landing window is declared before this much ship motion was measured (the fit needs it; docs/seas.md)",
        **NONNEG,
    )
    ship_record_s: float = spec(
        0.0,
        "s",
        "the ship's own motion record fed to the predictor before "
        "the flight starts (its motion does not depend on the helicopter; "
        "the spectral ship only; 0: it learns in flight)",
        lo=0.0,
        hi=3600.0,
    )


@dataclass(frozen=True)
class PIDSpec:
    """control.law = "pid": the cascaded PID of control/pid.py (docs/controllers.md)."""

    position_p: tuple = spec(
        [2.5, 2.5],
        "1/s",
        "PID position loop: velocity correction per metre of position error [horizontal, vertical]",
        n=2,
        **NONNEG,
    )
    velocity_max: tuple = spec(
        [2.0, 1.0], "m/s", "PID position loop: largest velocity correction [horizontal (norm), vertical]", n=2, **POS
    )
    velocity_p: tuple = spec([6.0, 7.0], "1/s", "PID velocity loop: P gain [horizontal, vertical]", n=2, **NONNEG)
    velocity_i: tuple = spec([6.0, 8.0], "1/s^2", "PID velocity loop: I gain [horizontal, vertical]", n=2, **NONNEG)
    velocity_d: tuple = spec(
        [0.2, 0.0],
        "",
        "PID velocity loop: D gain on the filtered derivative of the velocity error [horizontal, vertical]",
        n=2,
        **NONNEG,
    )
    velocity_d_tau: float = spec(
        0.02, "s", "PID velocity loop: time constant of the derivative's low-pass filter", **POS
    )
    velocity_i_max: float = spec(
        5.0,
        "m/s^2",
        "PID velocity loop: integrator limit per axis (the largest disturbance acceleration it can hold)",
        **POS,
    )
    attitude_p: tuple = spec(
        [11.0, 11.0, 4.0],
        "1/s",
        "PID attitude loop: Euler-rate command per radian of attitude error [roll, pitch, yaw]",
        n=3,
        **NONNEG,
    )
    rate_max_deg: tuple = spec(
        [220.0, 220.0, 200.0], "deg/s", "PID attitude loop: body-rate command limit [roll, pitch, yaw]", n=3, **POS
    )
    rate_p: tuple = spec(
        [35.0, 35.0, 15.0],
        "1/s",
        "PID rate loop: angular acceleration per rad/s of rate error [roll, pitch, yaw]",
        n=3,
        **NONNEG,
    )
    rate_i: tuple = spec([10.0, 10.0, 5.0], "1/s^2", "PID rate loop: I gain [roll, pitch, yaw]", n=3, **NONNEG)
    rate_d: tuple = spec(
        [0.02, 0.02, 0.0],
        "",
        "PID rate loop: D gain on the filtered derivative of the body rates [roll, pitch, yaw]",
        n=3,
        **NONNEG,
    )
    rate_d_tau: float = spec(0.008, "s", "PID rate loop: time constant of the derivative's low-pass filter", **POS)
    rate_i_max: float = spec(20.0, "rad/s^2", "PID rate loop: integrator limit per axis", **POS)


@dataclass(frozen=True)
class LQRSpec:
    """control.law = "lqr": the LQR of control/lqr.py, designed with python-control at load."""

    q_position: tuple = spec(
        [1000.0, 400.0],
        "1/m^2",
        "LQR state weight of the position error [horizontal (x and y of the heading frame), vertical]",
        n=2,
        **POS,
    )
    q_velocity: tuple = spec(
        [20.0, 10.0], "s^2/m^2", "LQR state weight of the velocity error [horizontal, vertical]", n=2, **POS
    )
    q_attitude: tuple = spec(
        [100.0, 100.0], "1/rad^2", "LQR state weight of the attitude [roll and pitch, yaw error]", n=2, **POS
    )
    q_rate: tuple = spec(
        [1.0, 1.0], "s^2/rad^2", "LQR state weight of the body rates [roll and pitch, yaw]", n=2, **POS
    )
    q_integral: tuple = spec(
        [500.0, 100.0],
        "1/(m^2 s^2)",
        "LQR state weight of the integral of the position error [horizontal, vertical]",
        n=2,
        **POS,
    )
    q_heading_integral: float = spec(
        25.0, "1/(rad^2 s^2)", "LQR state weight of the integral of the heading error", **POS
    )
    r: tuple = spec(
        [0.0025, 0.25, 0.25],
        "1/N^2, 1/(N m)^2",
        "LQR input weight [thrust, roll and pitch torque, yaw torque]",
        n=3,
        **POS,
    )
    error_max: tuple = spec(
        [2.0, 1.0],
        "m",
        "LQR: the position error it sees is clipped to this [horizontal (norm), vertical] (its linear region)",
        n=2,
        **POS,
    )
    integral_max: float = spec(
        5.0, "m/s^2", "LQR: limit per axis of the integral action's acceleration (anti-windup)", **POS
    )


@dataclass(frozen=True)
class ControlSpec:
    law: str = spec(
        "fixed-time",
        "",
        "position law: the sliding laws 'fixed-time' (the paper's), "
        "'finite-time', 'adaptive-smc', the baselines 'pid', 'lqr' (docs/controllers.md), "
        "or 'open-loop'",
        choices=tuple(L.LAWS),
    )
    fidelity: str = spec(
        "robust",
        "",
        "'paper' (printed law, typos fixed), 'ideal-outer-loop' "
        "(designed Pi_1 reaches the translational dynamics), 'robust' (guard + limits)",
        choices=("paper", "ideal-outer-loop", "robust"),
    )
    xi_d: tuple = spec([0.0, 0.0, 0.5], "m", "desired relative position (RPC)", n=3)
    psi_1d: float = spec(PI8, "rad", "desired yaw (RPC)")
    filter_reference: str = spec(
        "literal",
        "",
        "attitude error against the raw command ('literal', the paper) or the filter output X1 ('filtered')",
        choices=("literal", "filtered"),
    )
    omega_n: float = spec(25.0, "rad/s", "command filter natural frequency (Eq. 10)", **POS)
    Lambda: float = spec(1.5, "", "command filter damping (Eq. 10)", **POS)
    alpha: tuple = spec(
        [0.02, 1.3, 0.5, 3.0, 2.5, 3.0, 2.5, 3.0],
        "",
        "alpha_1..alpha_8 (Sec. 5; alpha_3, alpha_4, alpha_7, alpha_8 missing, docs/corrections.md §4)",
        n=8,
        **POS,
    )
    beta: tuple = spec([0.5, 1.3, 2.5, 3.0, 2.5, 3.0, 2.5, 3.0], "", "beta_1..beta_8", n=8, **POS)
    m: tuple = spec([9, 5, 9, 5, 9, 5, 9, 5], "", "exponents m_1..m_8 (odd)", n=8, lo=1, hi=999, integer=True)
    n: tuple = spec([5, 3, 5, 3, 5, 3, 5, 3], "", "exponents n_1..n_8 (odd)", n=8, lo=1, hi=999, integer=True)
    p: tuple = spec([7, 5, 7, 5, 7, 5, 7, 5], "", "exponents p_1..p_8 (odd)", n=8, lo=1, hi=999, integer=True)
    q: tuple = spec([9, 9, 9, 9, 9, 9, 9, 9], "", "exponents q_1..q_8 (odd)", n=8, lo=1, hi=999, integer=True)
    varpi: tuple = spec([0.4, 0.4, 0.1, 0.1], "", "mu-function thresholds varpi_1..varpi_4 (printed eps_i)", n=4, **POS)
    observer: ObserverSpec = section(ObserverSpec)
    guard: GuardSpec = section(GuardSpec)
    limits: LimitsSpec = section(LimitsSpec)
    finite_time: FiniteTimeSpec = section(FiniteTimeSpec)
    adaptive_smc: AdaptiveSMCSpec = section(AdaptiveSMCSpec)
    deck_predictor: DeckPredictorSpec = section(DeckPredictorSpec)
    open_loop_u: tuple = spec([0.0, 0.0, 0.0, 0.0], "N, N, rad, rad", "open-loop rotor inputs; all 0 = hover trim", n=4)
    descent: str = spec(
        "paper",
        "",
        "descent law: 'paper' (RAC, Sec. 4.2: altitude and relative attitude) or "
        "'tracking' (RPC position loop on a sinking deck-relative reference; docs/controllers.md)",
        choices=tuple(L.DESCENTS),
    )
    tracking: TrackingSpec = section(TrackingSpec)
    pid: PIDSpec = section(PIDSpec)
    lqr: LQRSpec = section(LQRSpec)
    user: dict = table(
        "gains of a user controller: name = number or list of numbers, passed to "
        "it as a record (docs/controllers.md); unused by the built-in laws"
    )


@dataclass(frozen=True)
class MissionSpec:
    mode: str = spec(
        "approach", "", "'approach' (RPC only), 'descent' (RAC only) or 'landing' (both)", choices=tuple(L.MISSIONS)
    )
    switch: str = spec(
        "time", "", "RPC -> RAC switch on a fixed 'time' or on the 'hover' criterion", choices=("time", "hover")
    )
    t_switch: float = spec(
        14.35, "s", "switch time (docs/corrections.md §7: the paper's RPC phase lasted 14.35 s)", **NONNEG
    )
    hover_position_tol: float = spec(0.02, "m", "hover criterion: |dxi|", **POS)
    hover_velocity_tol: float = spec(0.02, "m/s", "hover criterion: |dxi_dot|", **POS)
    hover_attitude_tol: float = spec(0.02, "rad", "hover criterion: |deta_1|", **POS)
    hover_dwell_s: float = spec(
        0.0,
        "s",
        "the hover criterion must hold this long without a break (0: one sample, the paper's reading)",
        **NONNEG,
    )
    z_touchdown: float = spec(0.01, "m", "touchdown when the relative height is <= this", **NONNEG)
    success_radius: float = spec(0.45, "m", "landing requirement R (Sec. 5.2)", **POS)
    max_sink_rate: float = spec(0.5, "m/s", "touchdown sink-rate limit (our choice; docs/claims.md)", **POS)
    max_attitude_deg: float = spec(5.0, "deg", "touchdown relative-attitude limit (our choice)", **POS)
    max_deck_inclination_deg: float = spec(
        10.0, "deg", "touchdown deck-inclination limit (deck roll and pitch, our choice)", **POS
    )
    hover_timeout_s: float = spec(
        0.0, "s", "hover-switch fallback after this long in the approach (0 = none)", **NONNEG
    )
    hover_fallback: str = spec(
        "relax",
        "",
        "after hover_timeout_s: 'relax' (tolerances x hover_relax_factor) or 'wave-off' (end the mission as waved_off)",
        choices=tuple(L.FALLBACKS),
    )
    hover_relax_factor: float = spec(2.0, "", "factor on the hover tolerances after hover_timeout_s", lo=1.0)
    wave_off: bool = spec(
        False, "", "safety monitor: abort a descent that will not meet the touchdown limits, climb back, retry"
    )
    max_attempts: int = spec(3, "", "descents allowed (wave-off)", lo=1, hi=100, integer=True)
    decision_height: float = spec(0.15, "m", "wave-off: below this relative height the descent is committed", **NONNEG)
    approach_speed: float = spec(
        0.0,
        "m/s",
        "approach: 0 = the paper's step to the hover point xi_d; > 0 = a reference along the straight line from the start to xi_d, flown at most this fast",
        **NONNEG,
    )
    approach_accel: float = spec(0.5, "m/s^2", "approach: the largest acceleration of that reference", **POS)
    approach_replan: float = spec(
        1.0,
        "m",
        "approach (approach_speed > 0): a helicopter farther than this from the approach reference (blown away) starts the approach again from where it is",
        **POS,
    )
    wave_off_response_s: float = spec(
        0.05,
        "s",
        "wave-off: the helicopter's response time to the climb-out (the climb-out is started only if z - v t_r - v^2 / (2 climb_accel) >= wave_off_clearance)",
        **NONNEG,
    )
    gust_gate: bool = spec(
        False,
        "",
        "wave-off: before a descent starts, hold the hover while the touchdown monitor (with the law's disturbance estimate) predicts a limit broken (a gust the final attitude band could not hold), up to gust_hold_timeout_s, as the quiescent gate waits for the deck (tracking descent)",
    )
    gust_hold_timeout_s: float = spec(
        5.0,
        "s",
        "gust gate: the longest hold for a lull; then the descent starts anyway (the monitor still watches it)",
        **POS,
    )
    wave_off_clearance: float = spec(
        0.03,
        "m",
        "wave-off: a wave-off is started only if the climb-out reference stops above this relative height (its lowest point z - v_sink^2 / (2 climb_accel)); otherwise the descent is committed",
        **POS,
    )
    abort_radius: float = spec(
        0.35, "m", "wave-off: predicted touchdown radius above which the descent is aborted", **POS
    )
    abort_sink_rate: float = spec(0.8, "m/s", "wave-off: relative sink rate above which the descent is aborted", **POS)
    abort_tilt_deg: float = spec(
        30.0, "deg", "wave-off: helicopter tilt above which the descent is aborted", lo=0.0, lo_open=True, hi=89.0
    )
    abort_attitude_deg: float = spec(
        8.0, "deg", "wave-off: attitude tracking error (roll or pitch) above which the descent is aborted", **POS
    )
    abort_attitude_lead_s: float = spec(
        0.0,
        "s",
        "wave-off: 0 = off; > 0 = in the last align_settle_s + this of a time-band descent the descent is aborted when the attitude tracking error carried forward at its rate this far (or to touchdown) is beyond max_attitude_deg - align_margin_deg (an attitude swing the loop cannot stop before touchdown)",
        **NONNEG,
    )
    abort_horizon_s: float = spec(
        0.5,
        "s",
        "wave-off: the monitor predicts the touchdown radius and deck inclination at most this far ahead",
        **POS,
    )
    timing: str = spec(
        "ready",
        "",
        "'ready': descend once the switch condition holds; 'quiescent': "
        "then hold the hover until the predicted deck motion over quiescent_window_s "
        "is within the quiescent_max_* limits (docs/seas.md)",
        choices=tuple(L.TIMINGS),
    )
    quiescent_window_s: float = spec(
        5.0,
        "s",
        "quiescent timing: the descent's duration, over which the predicted deck motion must stay within the limits",
        lo=0.0,
        lo_open=True,
        hi=30.0,
    )
    quiescent_max_roll_deg: float = spec(
        2.5, "deg", "quiescent timing: max |deck roll| over the window (STANAG 4154: 2.5)", **POS
    )
    quiescent_max_pitch_deg: float = spec(
        1.5, "deg", "quiescent timing: max |deck pitch| over the window (STANAG 4154: 1.5)", **POS
    )
    quiescent_max_heave_rate: float = spec(
        1.0, "m/s", "quiescent timing: rms heave velocity of the landing spot over the window (STANAG 4154: 1.0)", **POS
    )
    quiescent_timeout_s: float = spec(
        120.0, "s", "quiescent timing: longest hold, then quiescent_timeout_action", **POS
    )
    quiescent_timeout_action: str = spec(
        "land",
        "",
        "quiescent timing, after the timeout: 'land' "
        "anyway or 'wave-off' (give the landing up: hover to the end of "
        "the run, status waved_off)",
        choices=tuple(L.TIMEOUT_ACTIONS),
    )
