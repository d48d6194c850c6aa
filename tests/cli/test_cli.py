"""The `shipland` command line: commands, result files, exit codes and error lines."""

import json
import os
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

from shipland.cli import main
from shipland.config.scenario import from_dict, list_scenarios, load_scenario


def cli(capsys, *args):
    code = main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


def test_list_shows_shipped_scenarios(capsys):
    code, out, err = cli(capsys, "list")
    assert code == 0
    lines = out.splitlines()
    names = list_scenarios()
    assert {"landing", "rpc", "hover-open-loop"} <= set(names)
    assert [ln.split()[0] for ln in lines] == names
    for name, line in zip(names, lines):
        assert load_scenario(name).description in line


@pytest.mark.parametrize("name", ["landing", "paper-rac"])
def test_show_round_trips(capsys, name):
    code, out, err = cli(capsys, "show", name, "--set", "sim.duration=7.5")
    assert code == 0
    data = tomllib.loads(out)
    assert data["sim"]["duration"] == 7.5
    expected = load_scenario(name, ["sim.duration=7.5"])
    assert from_dict(data) == expected


def test_run_writes_result_files(capsys, tmp_path):
    xr = pytest.importorskip("xarray")
    out_dir = tmp_path / "a" / "hover"
    code, out, err = cli(
        capsys, "run", "hover-open-loop", "--set", "sim.duration=0.5", "--out", str(out_dir), "--seed", "3"
    )
    assert code == 0, err
    assert "status" in out and "peak thrust" in out
    summary = json.loads((out_dir / "summary.json").read_text())
    assert summary["scenario"] == "hover-open-loop"
    assert summary["root_seed"] == 3
    assert summary["status"] in out
    sc = from_dict(tomllib.loads((out_dir / "scenario.toml").read_text()))
    assert sc.sim.duration == 0.5 and sc.sim.seed == 3
    with xr.open_dataset(out_dir / "timeseries.nc") as ds:
        assert ds["xi_1_z"].dims == ("run", "time")
        assert ds.sizes["run"] == 1 and ds.sizes["time"] == 51
    assert sorted(p.name for p in out_dir.iterdir()) == [
        "manifest.json",
        "scenario.toml",
        "summary.json",
        "timeseries.nc",
    ]
    assert [p.name for p in out_dir.parent.iterdir()] == ["hover"]  # no lock, no staging left
    manifest = json.loads((out_dir / "manifest.json").read_text())
    assert manifest["format"] == "shipland-run/1" and manifest["seed"] == 3
    assert manifest["files"] == ["scenario.toml", "summary.json", "timeseries.nc"]


@pytest.mark.parametrize(
    "setting,key",
    [
        ("control.nonsense=1", "control.nonsense"),
        ('sim.duration="abc"', "sim.duration"),
        ("sim.duration=abc", "sim.duration"),
        ("sim.duration=nan", "sim.duration"),
        ("helicopter.m=-1", "helicopter.m"),
    ],
)
def test_bad_set_is_a_usage_error(capsys, tmp_path, setting, key):
    out_dir = tmp_path / "out"
    code, out, err = cli(capsys, "run", "hover-open-loop", "--set", setting, "--out", str(out_dir))
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and key in lines[0]
    assert "Traceback" not in err + out
    assert not out_dir.exists()


@pytest.mark.parametrize(
    "args,needle",
    [
        (["run", "no-such-scenario"], "no-such-scenario"),
        (["run", "rpc", "--set", "sim.duration"], "dotted.key=value"),
        (["run", "rpc", "--seed", "-1"], "sim.seed"),
        (["run", "rpc", "--seed", "abc"], "--seed"),
        (["bounds", "rpc", "--form", "typo"], "--form"),
        (["nocommand"], "nocommand"),
    ],
)
def test_bad_arguments_are_usage_errors(capsys, tmp_path, args, needle):
    out_dir = tmp_path / "out"
    code, out, err = cli(capsys, *args, *(["--out", str(out_dir)] if args[0] == "run" else []))
    assert code == 2
    assert err.startswith("error: ") and needle in err
    assert "Traceback" not in err + out
    assert not out_dir.exists()


def test_out_that_is_a_file_is_refused(capsys, tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    code, out, err = cli(capsys, "run", "hover-open-loop", "--out", str(f / "sub"))
    assert code == 2 and "--out" in err and f.read_text() == "x"


def test_validate_reports_all_errors(capsys, tmp_path):
    code, out, err = cli(capsys, "validate", "rpc", "--set", "control.nonsense=1", "--set", "helicopter.m=-1")
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 2 and all(ln.startswith("error: ") for ln in lines)
    assert any("control.nonsense" in ln for ln in lines)
    assert any("helicopter.m" in ln for ln in lines)
    code, out, err = cli(capsys, "validate", "rpc")
    assert code == 0 and out.strip() == "ok: rpc"
    path = tmp_path / "mine.toml"
    path.write_text("[sim]\nduration = 2.0\n")
    code, out, err = cli(capsys, "validate", str(path))
    assert code == 0 and out.strip() == "ok: mine"


def test_bounds_json(capsys):
    code, out, err = cli(capsys, "bounds", "rpc")
    assert code == 0
    data = json.loads(out)
    assert data["scenario"] == "rpc" and set(data) == {"scenario", "corrected"}
    rpc = data["corrected"]["theorem2"]
    assert {"T0", "T1", "T_max"} <= set(rpc)
    assert rpc["T0"] == pytest.approx(65.8, abs=0.05)  # tests/control/test_bounds.py
    assert {"T2", "T3", "T_max"} <= set(data["corrected"]["theorem4"])
    code, out, err = cli(capsys, "bounds", "rpc", "--form", "both")
    assert code == 0 and {"corrected", "printed"} <= set(json.loads(out))


def test_internal_error_exit_1(capsys, monkeypatch, tmp_path):
    import shipland.sim.simulate as simulate_mod

    def boom(*a, **k):
        raise RuntimeError("kaboom\nsecond line")

    monkeypatch.setattr(simulate_mod, "simulate", boom)
    monkeypatch.delenv("SHIPLAND_DEBUG", raising=False)
    code, out, err = cli(capsys, "run", "hover-open-loop", "--out", str(tmp_path / "o"))
    assert code == 1
    errors = [ln for ln in err.splitlines() if ln.startswith("error: ")]
    assert len(errors) == 1 and "kaboom" in errors[0] and "Traceback" not in err
    assert not (tmp_path / "o").exists()
    monkeypatch.setenv("SHIPLAND_DEBUG", "1")
    code, out, err = cli(capsys, "run", "hover-open-loop", "--out", str(tmp_path / "o"))
    assert code == 1 and "Traceback" in err


@pytest.mark.slow
def test_console_script(tmp_path):
    exe = Path(sys.executable).with_name("shipland")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "shipland.cli"]
    env = dict(os.environ)
    env.pop("SHIPLAND_DEBUG", None)
    r = subprocess.run(
        cmd + ["validate", "rpc", "--set", "control.nonsense=1"], capture_output=True, text=True, cwd=tmp_path, env=env
    )
    assert r.returncode == 2
    assert r.stderr.startswith("error: control.nonsense") and "Traceback" not in r.stderr
    r = subprocess.run(cmd + ["list"], capture_output=True, text=True, cwd=tmp_path, env=env)
    assert r.returncode == 0 and "landing" in r.stdout


# --------------------------------------------------------------------------------------
# CLI basics (issue 16): version, -h, suggestions, show with units, notes, Ctrl-C
# --------------------------------------------------------------------------------------


def test_version_and_short_help(capsys):
    import shipland

    code, out, err = cli(capsys, "--version")
    assert code == 0 and out.strip() == f"shipland {shipland.__version__}"
    code, out, err = cli(capsys, "-h")
    assert code == 0 and "Usage: shipland" in out and "run" in out
    code, out, err = cli(capsys, "run", "-h")
    assert code == 0 and "--seed" in out and "--force" in out


@pytest.mark.parametrize(
    "args,hint",
    [
        (["run", "landng"], "did you mean 'landing'?"),
        (["validate", "rpc", "--set", "sim.duraton=5"], "did you mean 'duration'?"),
        (["validate", "rpc", "--set", 'control.law="fixed_time"'], "did you mean 'fixed-time'?"),
        (["rn", "rpc"], "Did you mean 'run'?"),
    ],
)
def test_misspelt_names_get_a_suggestion(capsys, args, hint):
    code, out, err = cli(capsys, *args)
    assert code == 2 and hint in err and len(err.splitlines()) == 1, err


def test_show_prints_units_ranges_and_never(capsys):
    code, out, err = cli(capsys, "show", "rpc")
    assert code == 0
    lines = out.splitlines()
    assert "m = 7.4  # mass (Table 1) [kg]; number > 0" in lines
    assert any(ln.startswith("dt = 0.001  # RK4 integration step [s]; number > 0 and <= 0.05") for ln in lines)
    start = next(ln for ln in lines if ln.startswith("start = "))
    assert start.startswith('start = "never"') and "1e+09" not in start.split("#")[0]
    assert "1000000000.0" not in out
    data = tomllib.loads(out)  # still a valid scenario file
    assert from_dict(data) == load_scenario("rpc")
    code, out, err = cli(capsys, "validate", "rpc", "--set", "faults.start=never")
    assert code == 0


def test_summary_table_explains_a_channel_that_never_settles():
    from shipland.cli import summary_table

    s = {
        "status": "touchdown",
        "reason": "",
        "scenario": "x",
        "root_seed": 0,
        "seed_run": 0,
        "t_end_s": 10.0,
        "t_switch_s": 5.0,
        "settling_time_s": {"x": float("inf"), "z": 1.5},
        "iae": {"x": 1.0, "z": 2.0},
        "peak_thrust_N": 80.0,
        "saturated_time_s": 0.0,
        "touchdown": {
            "time_s": 10.0,
            "radius": 0.1,
            "x": 0.1,
            "y": 0.0,
            "vz": -0.2,
            "phi": 0.0,
            "theta": 0.0,
            "psi": 0.0,
        },
        "success": True,
    }
    text = summary_table(s)
    assert "x never*" in text and "inf" not in text
    assert "* never: the error did not stay within 2 % of its peak" in text
    s["settling_time_s"] = {"x": 1.0}
    assert "never" not in summary_table(s)


def test_expected_failure_note_and_no_inheritance(capsys, tmp_path):
    code, out, err = cli(
        capsys,
        "montecarlo",
        "mc-d1",
        "--runs",
        "2",
        "--quiet",
        "--no-figures",
        "--set",
        "sim.duration=0.3",
        "--out",
        str(tmp_path / "mc"),
    )
    assert code == 0, err
    notes = [ln for ln in out.splitlines() if ln.startswith("note: mc-d1 is expected to fail")]
    assert len(notes) == 1 and "docs/results/montecarlo.md" in notes[0]
    assert load_scenario("paper-rpc").expect_failure
    child = tmp_path / "child.toml"
    child.write_text('base = "paper-rpc"\n[control]\nfidelity = "robust"\n')
    assert load_scenario(str(child)).expect_failure == ""  # a declaration is not inherited
    assert load_scenario("rpc").expect_failure == ""


def test_run_output_policy(capsys, tmp_path):
    d = tmp_path / "r"
    base = ["run", "hover-open-loop", "--set", "sim.duration=0.3", "--out", str(d)]
    assert cli(capsys, *base, "--seed", "1")[0] == 0
    first = (d / "timeseries.nc").stat().st_ino
    assert cli(capsys, *base, "--seed", "1")[0] == 0  # the same run: replaced
    assert (d / "timeseries.nc").stat().st_ino != first
    code, out, err = cli(capsys, *base, "--seed", "2")  # another run: refused
    assert code == 2 and "--force" in err and json.loads((d / "summary.json").read_text())["root_seed"] == 1
    assert cli(capsys, *base, "--seed", "2", "--force")[0] == 0
    assert json.loads((d / "summary.json").read_text())["root_seed"] == 2
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r"]


def test_default_run_directory_has_the_seed(capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert cli(capsys, "run", "hover-open-loop", "--set", "sim.duration=0.3", "--seed", "7")[0] == 0
    assert (tmp_path / "runs" / "hover-open-loop-seed7" / "summary.json").is_file()
    assert sorted(p.name for p in (tmp_path / "runs").iterdir()) == ["hover-open-loop-seed7"]


def test_compile_notice_is_shown_once(monkeypatch, capsys):
    import shipland.sim.warm as warm
    from shipland import cli as cli_mod

    calls = []

    def fake(notify=None, switches=None):
        calls.append(1)
        if len(calls) == 1 and notify is not None:  # cold only the first time, as the real one
            notify()

    monkeypatch.setattr(warm, "ensure_compiled", fake)
    cli_mod.warm_kernels()
    cli_mod.warm_kernels()
    err = capsys.readouterr().err
    assert err.count(cli_mod.preamble.COMPILE_NOTICE) == 1
    assert err.count("compiled kernels in") == 1


@pytest.mark.slow
def test_ctrl_c_in_montecarlo_says_how_to_resume(tmp_path):
    import glob
    import signal
    import time

    d = tmp_path / "mc"
    args = [
        sys.executable,
        "-m",
        "shipland.cli",
        "montecarlo",
        "mc-d1",
        "--runs",
        "400",
        "--chunk",
        "10",
        "--quiet",
        "--no-figures",
        "--set",
        "sim.duration=2",
        "--out",
        str(d),
    ]
    # a child of a background job inherits SIGINT ignored (and Python then keeps it so):
    # give it the default disposition a terminal's Ctrl-C meets
    proc = subprocess.Popen(
        args,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    try:
        deadline = time.monotonic() + 240
        while not glob.glob(str(d / "chunks" / "chunk-*.csv")):
            assert proc.poll() is None and time.monotonic() < deadline
            time.sleep(0.01)
        proc.send_signal(signal.SIGINT)
        err = proc.communicate(timeout=120)[1]
    finally:
        proc.kill()
    assert proc.returncode == 130, err
    last = err.strip().splitlines()[-1]
    assert last.startswith("interrupted: ") and "rerun the same command to resume" in last, err
    assert "Traceback" not in err and not (d / "summary.json").exists()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["mc"]  # the lock went with it


def test_rerun_of_a_study_removes_stale_temporaries(capsys, tmp_path):
    pytest.importorskip("matplotlib")
    from shipland.store import atomic as io

    d = tmp_path / "mc"
    args = ["montecarlo", "mc-d1", "--runs", "2", "--quiet", "--set", "sim.duration=0.3", "--out", str(d)]
    assert cli(capsys, *args)[0] == 0
    legacy = d / ".landing_points.png.a1b2c3d4.tmp"  # what older versions left
    tagged = d / f".timeseries.nc.p999999999h{io._HOST}.abcdefgh.tmp"
    chunk_tmp = d / "chunks" / ".chunk-0-2.csv.zzzzzzzz.tmp"
    for p in (legacy, tagged, chunk_tmp):
        p.write_bytes(b"x" * 1000)
    assert cli(capsys, *args)[0] == 0  # resumes: nothing to compute
    assert not list(d.rglob("*.tmp"))
    assert json.loads((d / "summary.json").read_text())["timing"]["runs_reused"] == 2


def test_a_file_without_a_name_is_named_after_it(tmp_path, capsys):
    f = tmp_path / "my first scenario.toml"
    f.write_text('base = "rpc"\n')
    code, out, err = cli(capsys, "validate", str(f))
    assert code == 0 and out.strip() == "ok: my-first-scenario", err
