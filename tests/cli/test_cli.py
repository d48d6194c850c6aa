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
    code, out, err = cli(capsys, "run", "hover-open-loop", "--set", "sim.duration=0.5",
                         "--out", str(out_dir), "--seed", "3")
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
    assert sorted(p.name for p in out_dir.iterdir()) == ["manifest.json", "scenario.toml",
                                                         "summary.json", "timeseries.nc"]
    assert [p.name for p in out_dir.parent.iterdir()] == ["hover"]  # no lock, no staging left
    manifest = json.loads((out_dir / "manifest.json").read_text())
    assert manifest["format"] == "shipland-run/1" and manifest["seed"] == 3
    assert manifest["files"] == ["scenario.toml", "summary.json", "timeseries.nc"]


@pytest.mark.parametrize("setting,key", [
    ("control.nonsense=1", "control.nonsense"),
    ('sim.duration="abc"', "sim.duration"),
    ("sim.duration=abc", "sim.duration"),
    ("sim.duration=nan", "sim.duration"),
    ("helicopter.m=-1", "helicopter.m"),
])
def test_bad_set_is_a_usage_error(capsys, tmp_path, setting, key):
    out_dir = tmp_path / "out"
    code, out, err = cli(capsys, "run", "hover-open-loop", "--set", setting, "--out", str(out_dir))
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error: ") and key in lines[0]
    assert "Traceback" not in err + out
    assert not out_dir.exists()


@pytest.mark.parametrize("args,needle", [
    (["run", "no-such-scenario"], "no-such-scenario"),
    (["run", "rpc", "--set", "sim.duration"], "dotted.key=value"),
    (["run", "rpc", "--seed", "-1"], "sim.seed"),
    (["run", "rpc", "--seed", "abc"], "--seed"),
    (["bounds", "rpc", "--form", "typo"], "--form"),
    (["nocommand"], "nocommand"),
])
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
    code, out, err = cli(capsys, "validate", "rpc", "--set", "control.nonsense=1",
                         "--set", "helicopter.m=-1")
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 2 and all(ln.startswith("error: ") for ln in lines)
    assert any("control.nonsense" in ln for ln in lines)
    assert any("helicopter.m" in ln for ln in lines)
    code, out, err = cli(capsys, "validate", "rpc")
    assert code == 0 and out.strip() == "ok: rpc"
    path = tmp_path / "mine.toml"
    path.write_text('[sim]\nduration = 2.0\n')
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


def test_console_script(tmp_path):
    exe = Path(sys.executable).with_name("shipland")
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "shipland.cli"]
    env = dict(os.environ)
    env.pop("SHIPLAND_DEBUG", None)
    r = subprocess.run(cmd + ["validate", "rpc", "--set", "control.nonsense=1"],
                       capture_output=True, text=True, cwd=tmp_path, env=env)
    assert r.returncode == 2
    assert r.stderr.startswith("error: control.nonsense") and "Traceback" not in r.stderr
    r = subprocess.run(cmd + ["list"], capture_output=True, text=True, cwd=tmp_path, env=env)
    assert r.returncode == 0 and "landing" in r.stdout
