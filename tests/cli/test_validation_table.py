"""Every validation rule, one invalid input each, through the command line.

Each row is (``--set`` overrides, key the error line must name). Both ``shipland validate``
and ``shipland run --out DIR`` must exit with code 2, print ``error: <key>...`` on stderr
(no traceback) and write nothing. The overrides are self-contained: they set every field a
rule depends on, so tuning the shipped scenarios does not change what is tested.
"""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from shipland.cli import main

BASE = "landing"
OBSERVER_OK = ["control.observer.lambda_1=3.0", "control.observer.lambda_2=0.5",
               "control.observer.lambda_3=4.0", "control.observer.lambda_4=3.0",
               "control.observer.lambda_5=0.2", "control.observer.lambda_6=0.5",
               "control.observer.lambda_7=3.0", "control.observer.lambda_8=0.5",
               "control.observer.lambda_9=4.0", "control.observer.lambda_10=3.0",
               "control.observer.lambda_11=0.2", "control.observer.lambda_12=0.5"]
EXPONENTS_OK = ["control.m=[9, 5, 9, 5, 9, 5, 9, 5]", "control.n=[5, 3, 5, 3, 5, 3, 5, 3]",
                "control.p=[7, 5, 7, 5, 7, 5, 7, 5]", "control.q=[9, 9, 9, 9, 9, 9, 9, 9]"]
GEOMETRY = ["initial.xi_1=[6.0, 6.0, 5.0]", "initial.xi_2=[1.0, 1.0, 0.0]",
            'initial.angle_order="phi,theta,psi"', "initial.eta_1=[0.1, 0.1, 0.1]"]
ROBUST = ['control.fidelity="robust"', "helicopter.m=7.4", "helicopter.g=9.81",
          "dispersion.mass_pct=0.0"]


def _exp(name, values):
    return [e for e in EXPONENTS_OK if not e.startswith(f"control.{name}=")] + [
        f"control.{name}=[{', '.join(map(str, values))}]"]


def _obs(**gains):
    over = [f"control.observer.{k}={v}" for k, v in gains.items()]
    return [o for o in OBSERVER_OK if o.split("=")[0].split(".")[-1] not in gains] + over


RULES = {
    # --- types, finiteness, unknown keys, list lengths, choices (schema) ----------------
    "string for a number": (['sim.duration="long"'], "sim.duration"),
    "not-a-number": (["sim.duration=nan"], "sim.duration"),
    "infinite": (["helicopter.m=inf"], "helicopter.m"),
    "bool for a number": (["helicopter.I_x=true"], "helicopter.I_x"),
    "number for a bool": (["turbulence.enabled=1"], "turbulence.enabled"),
    "unknown key": (["sim.dutation=2"], "sim.dutation"),
    "unknown section": (["bogus.x=1"], "bogus"),
    "value for a table": (["sim=3"], "sim"),
    "wrong list length": (["initial.xi_1=[1.0, 2.0]"], "initial.xi_1"),
    "not a choice": (['ship.sea_state="4"'], "ship.sea_state"),
    "whole number": (["sim.seed=1.5"], "sim.seed"),
    "negative seed": (["sim.seed=-1"], "sim.seed"),
    # --- physical ranges -------------------------------------------------------------------
    "mass positive": (["helicopter.m=-7.4"], "helicopter.m"),
    "inertia positive": (["helicopter.I_y=0"], "helicopter.I_y"),
    "ship mass positive": (["ship.m_11=0"], "ship.m_11"),
    "sea amplitude >= 0": (['ship.sea_state="custom"', "ship.sea.heave_amplitude=-0.1"],
                           "ship.sea.heave_amplitude"),
    "sea frequency > 0": (['ship.sea_state="custom"', "ship.sea.roll_frequency_hz=0"],
                          "ship.sea.roll_frequency_hz"),
    "step size positive": (["sim.dt=0"], "sim.dt"),
    "step size <= 0.05 s": (["sim.dt=0.1"], "sim.dt"),
    "duration positive": (["sim.duration=-1"], "sim.duration"),
    "gust duration positive": (["wind.gust_duration=0"], "wind.gust_duration"),
    "log rate positive": (["sim.log_rate_hz=0"], "sim.log_rate_hz"),
    "control rate positive": (["sim.control_rate_hz=-100"], "sim.control_rate_hz"),
    "turbulence sigma >= 0": (["turbulence.sigma=[2.0, 2.0, -1.0, 2.0, 2.0, 2.0]"], "turbulence.sigma[2]"),
    "length scale > 0": (["turbulence.length_scale=[23.0, 0.0, 23.0, 23.0, 3.0, 23.0]"],
                         "turbulence.length_scale[1]"),
    "noise std >= 0": (["noise.position_std=-0.01"], "noise.position_std"),
    "delay >= 0": (["noise.delay=-0.01"], "noise.delay"),
    "fault multiplier >= 0": (["faults.thrust_mult=-1.0", "faults.start=1.0"], "faults.thrust_mult"),
    "mass dispersion <= 50 %": (["dispersion.mass_pct=60"], "dispersion.mass_pct"),
    # --- timing ------------------------------------------------------------------------------
    "control rate integer fraction": (["sim.dt=0.001", "sim.control_rate_hz=300"], "sim.control_rate_hz"),
    "control rate <= integration rate": (["sim.dt=0.001", "sim.control_rate_hz=2000"], "sim.control_rate_hz"),
    "log rate <= integration rate": (["sim.dt=0.001", "sim.log_rate_hz=5000"], "sim.log_rate_hz"),
    "log at least once": (["sim.duration=30", "sim.log_rate_hz=0.01"], "sim.log_rate_hz"),
    "duration at least one step": (["sim.dt=0.001", "sim.duration=0.0001"], "sim.duration"),
    "step count bounded": (["sim.dt=0.001", "sim.duration=1e6"], "sim.duration"),
    "turbulence rate <= integration rate": (["sim.dt=0.001", "turbulence.enabled=true",
                                             "turbulence.rate_hz=5000"], "turbulence.rate_hz"),
    # --- paper: exponents (docs/corrections.md §2.10, §2.18) --------------------------------------------
    "exponent odd": (_exp("n", [5, 3, 5, 3, 5, 3, 5, 4]), "control.n[7]"),
    "exponent positive": (_exp("p", [-7, 5, 7, 5, 7, 5, 7, 5]), "control.p[0]"),
    "exponent bounded": (_exp("q", [9, 9, 9, 9, 9, 9, 9, 100001]), "control.q[7]"),
    "m > n": (_exp("n", [5, 7, 5, 3, 5, 3, 5, 3]), "control.m[1]"),
    "surface p < q < 2p": (_exp("q", [15, 9, 9, 9, 9, 9, 9, 9]), "control.q[0]"),
    "surface m/n - p/q > 1": (_exp("m", [7, 5, 9, 5, 9, 5, 9, 5]), "control.m[0]"),
    "reaching law p < q": (_exp("p", [7, 11, 7, 5, 7, 5, 7, 5]), "control.p[1]"),
    "alpha > 0": (["control.alpha=[0.0, 1.3, 0.5, 3.0, 2.5, 3.0, 2.5, 3.0]"], "control.alpha[0]"),
    "beta > 0": (["control.beta=[0.5, 1.3, 2.5, -3.0, 2.5, 3.0, 2.5, 3.0]"], "control.beta[3]"),
    "varpi > 0": (["control.varpi=[0.4, 0.0, 0.1, 0.1]"], "control.varpi[1]"),
    # --- paper: observer gains, Theorems 1 and 3 (docs/corrections.md §2.9, §2.17) ---------------------
    "obs (11) lambda_1 > sqrt(2 lambda_3)": (_obs(lambda_1=2.0), "control.observer.lambda_1"),
    "obs (11) lambda_2 > 0": (_obs(lambda_2=0.0), "control.observer.lambda_2"),
    "obs (11) lambda_3 > 4 L_1": (_obs() + ["control.observer.L_1=1.5"], "control.observer.lambda_3"),
    "obs (12) lambda_4 > sqrt(2 lambda_6)": (_obs(lambda_6=8.0), "control.observer.lambda_4"),
    "obs (12) lambda_6 > 4 L_2": (_obs() + ["control.observer.L_2=1.0"], "control.observer.lambda_6"),
    "obs (31) lambda_7 > sqrt(2 lambda_9)": (_obs(lambda_7=2.0), "control.observer.lambda_7"),
    "obs (31) lambda_9 > 4 L_3": (_obs() + ["control.observer.L_3=2.0"], "control.observer.lambda_9"),
    "obs (32) lambda_10 > sqrt(2 lambda_12)": (_obs(lambda_10=0.5), "control.observer.lambda_10"),
    "obs (32) lambda_12 > 4 L_4": (_obs() + ["control.observer.L_4=1.0"], "control.observer.lambda_12"),
    "p_d > 1": (["control.observer.p_d=1.0"], "control.observer.p_d"),
    # --- phase logic ------------------------------------------------------------------------
    "switch time inside duration": (['mission.mode="landing"', 'mission.switch="time"',
                                     "sim.duration=30", "mission.t_switch=40"], "mission.t_switch"),
    "touchdown below initial height": (GEOMETRY + ['mission.mode="landing"', "mission.z_touchdown=6.0"],
                                       "mission.z_touchdown"),
    "z_touchdown >= 0": (["mission.z_touchdown=-0.1"], "mission.z_touchdown"),
    "hover switch not in approach": (['mission.mode="approach"', 'mission.switch="hover"'], "mission.switch"),
    "hover switch not in descent": (GEOMETRY + ['mission.mode="descent"', 'mission.switch="hover"'],
                                    "mission.switch"),
    "desired height above deck": (['mission.mode="landing"', "mission.z_touchdown=0.01",
                                   "control.xi_d=[0.0, 0.0, -1.0]"], "control.xi_d[2]"),
    "initial tilt inside envelope": (GEOMETRY[:3] + ["initial.eta_1=[1.5, 0.0, 0.0]",
                                                     "envelope.max_tilt_deg=80"], "initial.eta_1[0]"),
    "initial distance inside envelope": (GEOMETRY + ["envelope.max_distance=2.0"], "initial.xi_1"),
    "gust inside duration": (["sim.duration=30", "wind.gust_amplitude=1.0", "wind.gust_start=50"],
                             "wind.gust_start"),
    "fault inside duration": (["sim.duration=30", "faults.thrust_mult=0.5", "faults.start=1e9"],
                              "faults.start"),
    "delay shorter than duration": (["sim.duration=2", "noise.delay=3"], "noise.delay"),
    # --- robust-mode limits --------------------------------------------------------------
    "thrust limits ordered": (ROBUST + ["control.limits.T_m_max=181.5", "control.limits.T_m_min=200"],
                              "control.limits.T_m_min"),
    "hover thrust below T_m_max": (ROBUST + ["control.limits.T_m_min=0", "control.limits.T_m_max=50"],
                                   "control.limits.T_m_max"),
    "guard floor below 1 g": (ROBUST + ["control.guard.Pi13_min_g=1.5"], "control.guard.Pi13_min_g"),
    "guard tilt below envelope": (ROBUST + ["envelope.max_tilt_deg=80", "control.guard.tilt_max_deg=85"],
                                  "control.guard.tilt_max_deg"),
}


def _args(overrides):
    out = []
    for o in overrides:
        out += ["--set", o]
    return out


def _check(code, err, key):
    assert code == 2, err
    assert "Traceback" not in err, err
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert lines and all(ln.startswith("error: ") for ln in lines), err
    assert any(ln[len("error: "):].startswith(key) for ln in lines), (key, err)


@pytest.mark.parametrize("overrides, key", list(RULES.values()), ids=list(RULES))
def test_rule_rejected(overrides, key, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    code = main(["validate", BASE] + _args(overrides))
    out, err = capsys.readouterr()
    _check(code, err, key)
    assert "ok:" not in out

    out_dir = tmp_path / "out"
    code = main(["run", BASE] + _args(overrides) + ["--out", str(out_dir)])
    out, err = capsys.readouterr()
    _check(code, err, key)
    assert not out_dir.exists()
    assert list(tmp_path.iterdir()) == []          # no runs/<name> either


@pytest.mark.parametrize("picks", [
    # field rules (types, ranges, unknown keys): all reported together
    ["mass positive", "string for a number", "unknown key", "sea frequency > 0", "exponent positive"],
    # cross-field rules (checked once every field is valid): all reported together
    ["surface p < q < 2p", "obs (32) lambda_12 > 4 L_4", "delay shorter than duration",
     "guard floor below 1 g", "control rate integer fraction", "hover switch not in approach"],
], ids=["fields", "structural"])
def test_all_errors_reported_at_once(picks, tmp_path, capsys):
    overrides, keys = [], []
    for name in picks:
        ov, key = RULES[name]
        overrides += ov
        keys.append(key)
    out_dir = tmp_path / "out"
    code = main(["run", BASE] + _args(overrides) + ["--out", str(out_dir)])
    _, err = capsys.readouterr()
    assert code == 2 and "Traceback" not in err
    named = [ln[len("error: "):] for ln in err.splitlines()]
    for key in keys:
        assert any(ln.startswith(key) for ln in named), (key, err)
    assert not out_dir.exists()


def test_messages_give_value_and_rule(capsys):
    """A structural message names the key, the offending value and the rule."""
    code = main(["validate", BASE] + _args(RULES["obs (11) lambda_1 > sqrt(2 lambda_3)"][0]))
    _, err = capsys.readouterr()
    assert code == 2
    line = next(ln for ln in err.splitlines() if "control.observer.lambda_1" in ln)
    assert "2" in line and "sqrt(2 lambda_3)" in line
    code = main(["validate", BASE, "--set", "sim.duration=2", "--set", "noise.delay=3"])
    _, err = capsys.readouterr()
    assert "noise.delay: 3 s must be shorter than sim.duration = 2 s" in err


def test_valid_input_passes(capsys):
    code = main(["validate", BASE] + _args(EXPONENTS_OK + OBSERVER_OK + GEOMETRY))
    out, err = capsys.readouterr()
    assert code == 0, err
    assert out.startswith("ok: ")


def _console():
    exe = Path(sys.executable).with_name("shipland")
    if exe.exists():
        return [str(exe)]
    found = shutil.which("shipland")
    return [found] if found else [sys.executable, "-m", "shipland.cli"]


@pytest.mark.parametrize("name", ["surface m/n - p/q > 1", "switch time inside duration", "string for a number"])
def test_console_script(name, tmp_path):
    """The installed entry point: exit code 2, one error line per problem, nothing written."""
    overrides, key = RULES[name]
    out_dir = tmp_path / "out"
    env = dict(os.environ, SHIPLAND_DEBUG="0")
    proc = subprocess.run(_console() + ["run", BASE] + _args(overrides) + ["--out", str(out_dir)],
                          capture_output=True, text=True, timeout=120, cwd=tmp_path, env=env)
    _check(proc.returncode, proc.stderr, key)
    assert proc.stdout == ""
    assert not out_dir.exists() and list(tmp_path.iterdir()) == []
