"""The touchdown monitor, the attitude band, the approach reference and the gust gate
(control.mission; equations in docs/controllers.md "The touchdown monitor")."""

import math

import numpy as np
import pytest

from shipland.config.scenario import load_scenario
from shipland.config.schema import ScenarioError
from shipland.control import mission as M
from shipland.core import layout as L
from shipland.sim.records import pack_nominal
from shipland.sim.simulate import simulate


def _nominal(sets=()):
    return pack_nominal(load_scenario("mc-landing-d1", list(sets)))


def _y(z=0.5, vz=0.0, xy=(0.0, 0.0), vxy=(0.0, 0.0)):
    """A measurement at relative height z over a level deck, helicopter level."""
    y = np.zeros(L.N_Y)
    r = L.Y_REL
    y[r], y[r + 1], y[r + 2] = xy[0], xy[1], z
    y[r + 3], y[r + 4], y[r + 5] = vxy[0], vxy[1], vz
    y[2] = z
    return y


def _out(d=(0.0, 0.0)):
    out = L.new_control_out()[0]
    out.d_hat_f[0], out.d_hat_f[1] = d
    return out


def test_time_to_go_follows_the_sink_profile_and_profile_height_inverts_it():
    p = _nominal()
    for z in (0.02, 0.1, 0.3, 0.5, 1.2):
        s = M.time_to_go(_y(z), p)
        assert M.profile_height(s, p) == pytest.approx(z, abs=1e-9)
    # below slow_height the rate is v_td + k h: ds/dh = 1 / (v_td + k h)
    h, dh = 0.1, 1e-6
    k = (p.trk_sink_rate - p.trk_td_sink_rate) / p.trk_slow_height
    ds = M.time_to_go(_y(p.td_z + h + dh), p) - M.time_to_go(_y(p.td_z + h), p)
    assert ds / dh == pytest.approx(1.0 / (p.trk_td_sink_rate + k * h), rel=1e-4)


def test_the_time_band_opens_at_the_align_rate_before_the_settle_time():
    p = _nominal()
    m_f, w, ts = p.trk_align_margin, p.trk_align_rate, p.trk_align_settle
    assert M.band_margin(0.0, p) == pytest.approx(m_f)
    assert M.band_margin(ts, p) == pytest.approx(m_f)
    assert M.band_margin(ts + 0.1, p) == pytest.approx(m_f + 0.1 * w)
    assert M.band_margin(10.0, p) == pytest.approx(p.guard_tilt_max)  # at most the guard
    # the law's margin (1 - att_w) 90 deg + att_w m_f is the band's at the time to go
    for z in (0.03, 0.08, 0.15):
        y = _y(z)
        a = M.align_weight(y, p)
        law = (1.0 - a) * 0.5 * math.pi + a * m_f
        assert law == pytest.approx(min(M.band_margin(M.time_to_go(y, p), p), 0.5 * math.pi))


def test_the_predicted_offset_is_the_drift_the_band_cannot_hold():
    p = _nominal()
    y = _y(0.03)
    tgo = M.time_to_go(y, p)
    assert tgo < p.trk_align_settle  # inside the final band: authority g tan(m_f)
    assert M.predicted_offset(y, _out(), p, tgo, np.inf) == pytest.approx((0.0, 0.0), abs=1e-12)
    a_f = p.g * math.tan(p.trk_align_margin)
    held = M.predicted_offset(y, _out((0.5 * a_f, 0.0)), p, tgo, np.inf)
    assert abs(held[0]) < 1e-3  # a disturbance the band holds: no drift
    d = 3.0  # m/s^2 (22 N): the residual d - a_f acts for t_go: (d - a_f) t_go^2 / 2
    px, py = M.predicted_offset(y, _out((0.0, d)), p, tgo, np.inf)
    assert px == pytest.approx(0.0, abs=1e-12)
    assert py == pytest.approx(0.5 * (d - a_f) * tgo**2, rel=0.1)
    # trusted for a shorter horizon, the same estimate predicts less drift
    assert 0 < M.predicted_offset(y, _out((0.0, d)), p, tgo, 0.05)[1] < py


def test_the_monitor_names_the_limit_it_predicts_broken():
    p = _nominal()
    assert M.touchdown_prediction(np.zeros(L.N_C), _y(0.3, vz=-0.45), _out(), p, p.abort_horizon) == 0
    cases = {
        L.ABORT_RADIUS: dict(y=_y(0.1, vz=-0.3, vxy=(2.5, 0.0))),
        L.ABORT_SINK: dict(y=_y(0.1, vz=-0.6)),
    }
    for bit, kw in cases.items():
        assert M.touchdown_prediction(np.zeros(L.N_C), kw["y"], _out(), p, p.abort_horizon) == bit
    y = _y(0.1, vz=-0.3)
    y[7] = y[L.Y_REL + 7] = math.radians(20.0)  # pitched 20 deg relative to the deck, 0.2 s to go
    assert M.touchdown_prediction(np.zeros(L.N_C), y, _out(), p, p.abort_horizon) & L.ABORT_ATTITUDE
    y = _y(0.1, vz=-0.3)
    y[15] = math.radians(12.0)  # the deck rolled beyond max_deck_inclination
    assert M.touchdown_prediction(np.zeros(L.N_C), y, _out(), p, p.abort_horizon) & L.ABORT_DECK


def test_the_attitude_lead_aborts_a_swing_the_loop_cannot_stop_before_touchdown():
    """mission.abort_attitude_lead_s: in the last align_settle + lead of a time-band descent,
    the tracking error carried forward at its rate, |e + e_dot min(t_go, lead)|, against
    max_attitude - align_margin; off (0) it never fires, and a calm descent never trips it."""
    p0 = _nominal(["mission.abort_attitude_lead_s=0"])
    p = _nominal(["mission.abort_attitude_lead_s=0.08"])
    c = np.zeros(L.N_C)
    y = _y(0.03, vz=-0.3)  # inside the settle time
    assert M.time_to_go(y, p) < p.trk_align_settle + p.abort_att_lead
    limit = p.td_max_att - p.trk_align_margin
    assert M.touchdown_prediction(c, y, _out(), p, p.abort_horizon) == 0  # calm: nothing
    # pitching at 60 deg/s with a 2 deg error: 2 + 60 x min(t_go, 0.08) > 4 deg
    y[7] = y[L.Y_REL + 7] = math.radians(2.0)
    y[L.Y_REL + 10] = math.radians(60.0)
    e_lead = math.radians(2.0) + math.radians(60.0) * min(M.time_to_go(y, p), p.abort_att_lead)
    assert e_lead > limit and math.radians(2.0) < limit
    assert M.touchdown_prediction(c, y, _out(), p, p.abort_horizon) == L.ABORT_ATTITUDE
    assert M.touchdown_prediction(c, y, _out(), p0, p.abort_horizon) == 0  # the lead off
    # the same error swinging back towards the reference: no abort
    y[L.Y_REL + 10] = -math.radians(20.0)
    assert M.touchdown_prediction(c, y, _out(), p, p.abort_horizon) == 0
    # the reference moving with the helicopter (its last-sample rate in c) is no error rate
    y[L.Y_REL + 10] = math.radians(60.0)
    out = _out()
    out.eta_1d[1] = math.radians(1.0)
    c[M.C_ETA_D_PREV + 1] = out.eta_1d[1] - math.radians(60.0) * p.T_s
    assert M.touchdown_prediction(c, y, out, p, p.abort_horizon) == 0
    # high above the deck (t_go beyond settle + lead) the lead test is not armed
    y_hi = _y(0.6, vz=-0.45)
    y_hi[7], y_hi[L.Y_REL + 7], y_hi[L.Y_REL + 10] = math.radians(2.0), math.radians(2.0), math.radians(60.0)
    assert M.time_to_go(y_hi, p) > p.trk_align_settle + p.abort_att_lead
    assert not M.touchdown_prediction(np.zeros(L.N_C), y_hi, _out(), p, p.abort_horizon) & L.ABORT_ATTITUDE


def test_the_climb_out_is_started_only_if_it_stops_above_the_clearance():
    p = _nominal()
    a, tr, c = p.trk_climb_accel, p.wo_response, p.wo_clearance
    v = 0.4
    z_min = c + v * tr + v * v / (2 * a)
    assert M.climb_out_clears(_y(z_min + 1e-4, vz=-v), p)
    assert not M.climb_out_clears(_y(z_min - 1e-4, vz=-v), p)
    assert M.climb_out_clears(_y(c, vz=0.2), p)  # climbing already


def test_the_approach_reference_flies_the_line_at_the_approach_speed():
    quiet = ["turbulence.enabled=false", "sim.duration=14", "sim.log_rate_hz=100"]
    line = simulate(load_scenario("mc-landing-d1", quiet), n_runs=1)
    step = simulate(load_scenario("mc-landing-d1", quiet + ["mission.approach_speed=0"]), n_runs=1)
    speed = np.hypot(np.hypot(line.series("V_x"), line.series("V_y")), line.series("V_z"))
    app = line.series("phase") == 0
    assert speed[app].max() < 1.3  # 1 m/s along the line (and the tracking error)
    assert line.summaries[0][L.S_PEAK_TILT] < 0.7 * step.summaries[0][L.S_PEAK_TILT]
    assert line.status() == "touchdown" and line.success()


def test_a_helicopter_blown_away_flies_back_at_the_approach_speed():
    """A 2 s sideways gust of 150 N in the hover pushes the helicopter 28 m away; with the
    replan the approach starts again from there (back at 1 m/s), without it the position
    law takes the whole error at once (13 m/s, overshooting by 9 m)."""
    gust = [
        "turbulence.enabled=false",
        "sim.duration=25",
        "mission.hover_position_tol=1e-6",
        "wind.gust_amplitude=150",
        "wind.gust_start=12",
        "wind.gust_duration=2",
        "wind.gust_direction=[0,1,0,0,0,0]",
    ]

    def back_speed(sets):
        r = simulate(load_scenario("mc-landing-d1", gust + sets), n_runs=1)
        t, vy, y = r.series("t"), r.series("V_y"), r.series("xi_y")
        assert y.max() > 1.5  # blown away
        return np.abs(vy[t > 17.0]).max()  # after it stopped, 28 m away

    assert back_speed([]) < 1.4 < back_speed(["mission.approach_replan=100"])


def test_the_gust_gate_holds_the_hover_for_a_lull():
    """A sideways 1-cosine gust of 35 N peak at 12 s (24 s long) in the hover: without the
    gate the first descent meets it and waves off; the gate holds the hover (a few seconds
    of wait) until the predicted drift under the final band is within the abort radius,
    then lands at the first attempt."""
    wind = [
        "turbulence.enabled=false",
        "wind.gust_amplitude=35",
        "wind.gust_start=0",
        "wind.gust_duration=24",
        "wind.gust_direction=[0,1,0,0,0,0]",
        "mission.gust_hold_timeout_s=20",
        "sim.duration=40",
    ]
    on = simulate(load_scenario("mc-landing-d1", wind + ["mission.gust_gate=true"]), n_runs=1)
    off = simulate(load_scenario("mc-landing-d1", wind), n_runs=1)
    assert off.wait_time() == 0.0 and off.summaries[0][L.S_WAVE_OFFS] >= 1
    assert 1.0 < on.wait_time() < 20.0  # a lull came before the timeout
    assert on.summaries[0][L.S_WAVE_OFFS] == 0 and on.success()


@pytest.mark.parametrize(
    "sets, key",
    [
        (["mission.gust_gate=true", "control.descent=paper"], "mission.gust_gate"),
        (["control.tracking.climb_accel=20"], "control.tracking.climb_accel"),
        (["mission.wave_off_clearance=0.005"], "mission.wave_off_clearance"),
    ],
)
def test_the_fail_safe_keys_are_validated(sets, key):
    with pytest.raises(ScenarioError, match=key.replace(".", r"\.")):
        load_scenario("mc-landing-d1", sets)


@pytest.mark.slow
def test_d2_lands_without_crashing_on_fresh_seeds():
    """mc-landing-d2 on 300 runs of a seed no study used: no crash, >= 80 % landings."""
    r = simulate(load_scenario("mc-landing-d2"), n_runs=300, root_seed=31337, log=False)
    crashed = sum(r.crashed(i) for i in range(300))
    landed = sum(r.success(i) for i in range(300))
    assert crashed <= 1 and landed >= 240
    assert not any(r.touchdown(i) and r.touchdown(i)["phase"] == "wave-off" for i in range(300))
