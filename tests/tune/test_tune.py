"""Tuning studies (``shipland.experiments.tune``): storage, resume, cooperation, pruning,
common random numbers, held-out evaluation, best.toml, Pareto fronts.

Every study here is a short Fig. 14 D1 descent (touchdown at about 1 s: a run costs a few
ms), few trials and few runs.
"""

import csv
import json
import os
import signal
import subprocess
import sys
import textwrap
import time
import tomllib
from pathlib import Path

import pytest

optuna = pytest.importorskip("optuna")
pytestmark = pytest.mark.slow  # Optuna studies of many short missions (the slow tier)

from shipland.config.scenario import Scenario, load_scenario  # noqa: E402
from shipland.config.schema import to_dict  # noqa: E402
from shipland.experiments import tune as tn  # noqa: E402

from shipland.experiments.montecarlo import FIG14_CONVENTION  # noqa: E402
from shipland.experiments.stats import wilson_interval  # noqa: E402
from shipland.store import StudyMismatchError  # noqa: E402

# Short Fig. 14 D1 descent in the convention that lands (docs/results/montecarlo.md): touchdown at
# about 1 s, a few ms per run; the RAC altitude gains below change the outcome a lot.
SHORT = ["sim.duration=2", *FIG14_CONVENTION]
SPACE = ["control.alpha[4]=0.2:20:log", "control.beta[4]=0.2:20:log"]
OBJ = ["minimize:radius_p95"]
SRC = str(Path(__file__).resolve().parents[2] / "src")


@pytest.fixture(scope="module")
def sc():
    s = load_scenario("mc-d1", SHORT)
    assert s.control.alpha[4] == 2.5 and s.control.beta[4] == 2.5  # inside SPACE: trial 0
    return s


def tune(sc, out, **kw):
    args = dict(
        trials=6, runs=6, chunk=2, space=SPACE, objectives=OBJ, progress=False, threads=2, crash_limit=None
    )  # 6 runs cannot meet the default crash constraint
    args.update(kw)
    return tn.run_tune(sc, "mc-d1", out_dir=out, **args)


def trials_of(out, name="mc-d1"):
    return sorted(
        optuna.load_study(study_name=name, storage=f"sqlite:///{out}/study.db").trials, key=lambda t: t.number
    )


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


@pytest.fixture(scope="module")
def study(sc, tmp_path_factory):
    """A finished single-objective study (also warms the kernel cache for the subprocesses)."""
    out = tmp_path_factory.mktemp("tune") / "study"
    s = tune(sc, out, trials=8, holdout=6)
    return out, s


# --------------------------------------------------------------------------------------


def test_outputs(study, sc):
    out, s = study
    assert sorted(p.name for p in out.iterdir()) == [
        "best.toml",
        "manifest.json",
        "study.db",
        "summary.json",
        "trials.csv",
    ]
    assert json.loads((out / "summary.json").read_text())["best_trial"] == s["best_trial"]
    rows = read_csv(out / "trials.csv")
    assert [int(r["number"]) for r in rows] == list(range(8))
    assert rows[0]["baseline"] == "1" and rows[0]["control.alpha[4]"] == "2.5"  # the hand-tuned gains
    assert s["counts"]["finished"] == 8
    complete = [r for r in rows if r["state"] == "complete"]
    best = min(float(r["minimize:radius_p95"]) for r in complete)
    assert float(rows[-1]["best_so_far"]) == best
    t = trials_of(out)[s["best_trial"]]
    assert t.value == best
    ev = s["evaluation"]
    assert ev["in_sample_runs"] == [0, 6] and ev["held_out_runs"] == [6, 12]
    cand = ev["candidates"][0]
    for side in ("in_sample", "held_out"):
        for e in (ev["baseline"], cand):
            x = e[side]
            assert x["n_runs"] == 6
            lo, hi = x["success_ci95"]
            assert (lo, hi) == pytest.approx(wilson_interval(x["successes"], 6))
    assert cand["in_sample"]["metrics"]["radius_p95"] == best
    imp = cand["improvement_held_out"]["radius_p95"]
    assert imp["baseline"] == ev["baseline"]["held_out"]["metrics"]["radius_p95"]
    assert imp["tuned"] == cand["held_out"]["metrics"]["radius_p95"]
    assert imp["ci95"][0] <= imp["delta"] <= imp["ci95"][1] or imp["ci95"][0] == imp["ci95"][1]
    assert s["verdict"]["objective"] == "minimize:radius_p95"
    assert s["timing"]["runs_per_s"] > 0
    assert set(s["importances"]["minimize:radius_p95"]) == {"control.alpha[4]", "control.beta[4]"}


def test_common_random_numbers(study, sc):
    """Trial 0 holds the hand-tuned gains: its in-sample outcome equals the separate
    baseline evaluation of the same runs bit for bit (same seeds, same results)."""
    out, s = study
    t0 = trials_of(out)[0]
    assert t0.user_attrs.get("baseline") and t0.state.name == "COMPLETE"
    assert t0.user_attrs["eval"]["metrics"] == s["evaluation"]["baseline"]["in_sample"]["metrics"]
    assert t0.user_attrs["eval"]["summary"] == s["evaluation"]["baseline"]["in_sample"]


def test_every_trial_runs_the_same_seeds_and_held_out_seeds_are_disjoint(sc, tmp_path, monkeypatch):
    calls = []
    real = tn.run_chunk

    def spy(toml_text, lo, hi, root_seed, threads=None, log=False):
        calls.append((toml_text, lo, hi, root_seed))
        return real(toml_text, lo, hi, root_seed, threads=threads, log=log)

    monkeypatch.setattr(tn.study, "run_chunk", spy)  # where the runner calls it
    s = tune(sc, tmp_path / "t", trials=5, runs=6, holdout=4, pruner="none")
    search = [c for c in calls if c[2] <= 6]
    held = [c for c in calls if c[1] >= 6]
    assert len(search) + len(held) == len(calls)
    assert {c[3] for c in calls} == {sc.sim.seed}
    by_trial = {}
    for text, lo, hi, _ in search:
        c = tomllib.loads(text)["control"]
        by_trial.setdefault((c["alpha"][4], c["beta"][4]), []).append((lo, hi))
    # 5 trials + the baseline's in-sample evaluation (the same text as trial 0)
    assert len(by_trial) == 5
    for spans in by_trial.values():
        runs = sorted(i for lo, hi in spans for i in range(lo, hi))
        assert runs == sorted(list(range(6)) * runs.count(0))  # every trial: runs 0..5 (chunks 2)
    held_runs = {i for _, lo, hi, _ in held for i in range(lo, hi)}
    assert held_runs == set(range(6, 10))
    assert held_runs.isdisjoint(range(6))
    assert s["evaluation"]["held_out_runs"] == [6, 10]


def test_resume_extends_and_does_not_redo(sc, tmp_path):
    out = tmp_path / "r"
    s1 = tune(sc, out, trials=4, holdout=2)
    before = [(t.number, t.params, t.values, t.state) for t in trials_of(out)]
    assert len(before) == 4
    s2 = tune(sc, out, trials=4, holdout=2)  # nothing to do but the evaluation
    assert [(t.number, t.params, t.values, t.state) for t in trials_of(out)] == before
    assert s2["timing"]["runs_simulated"] == 6 + 2 + 2  # baseline in-sample + 2 held-out sets
    assert {k: v for k, v in s2.items() if k != "timing"} == {k: v for k, v in s1.items() if k != "timing"}
    s3 = tune(sc, out, trials=7, holdout=2)
    after = [(t.number, t.params, t.values, t.state) for t in trials_of(out)]
    assert after[:4] == before and len(after) == 7 and s3["counts"]["finished"] == 7


def test_other_arguments_in_the_same_directory_are_refused(sc, tmp_path):
    out = tmp_path / "m"
    tune(sc, out, trials=2, holdout=0)
    snap = {p.name: p.read_bytes() for p in out.iterdir()}
    for kw in (
        {"space": SPACE[:1]},
        {"runs": 4},
        {"objectives": ["minimize:radius_max"]},
        {"constraints": ["touchdown_rate>=0.5"]},
        {"study_name": "other"},
    ):
        with pytest.raises(StudyMismatchError) as e:
            tune(sc, out, trials=2, holdout=0, **kw)
        assert "refusing to mix" in e.value.errors[0]
    assert {p.name: p.read_bytes() for p in out.iterdir()} == snap


def test_pruning_prunes_after_the_first_chunk(sc, tmp_path):
    s = tune(sc, tmp_path / "p", trials=14, runs=8, chunk=2, holdout=0)
    trials = trials_of(tmp_path / "p")
    pruned = [t for t in trials if t.state.name == "PRUNED"]
    assert s["counts"]["pruned"] == len(pruned) >= 2
    for t in pruned:
        assert t.user_attrs["eval"]["runs"] < 8 and t.intermediate_values
        assert t.number >= 5  # MedianPruner(n_startup_trials=5)
    assert any(t.user_attrs["eval"]["runs"] == 2 for t in pruned)  # after the first chunk
    complete = [t for t in trials if t.state.name == "COMPLETE"]
    simulated = sum(t.user_attrs["eval"]["runs"] for t in trials)
    assert simulated < 14 * 8
    assert s["timing"]["runs_simulated"] == simulated + 8  # + the baseline's in-sample runs
    # a pruned trial was worse than the median of the complete trials at its step
    for t in pruned:
        step = max(t.intermediate_values)
        earlier = [
            c.intermediate_values[step] for c in complete if c.number < t.number and step in c.intermediate_values
        ]
        earlier.sort()
        assert t.intermediate_values[step] > earlier[(len(earlier) - 1) // 2] - 1e-12


def test_constraints_and_pareto_front(sc, tmp_path):
    out = tmp_path / "pf"
    s = tune(
        sc,
        out,
        trials=10,
        runs=4,
        chunk=4,
        holdout=4,
        objectives=["minimize:radius_p95", "minimize:touchdown_time"],
        constraints=["touchdown_rate>=0.5"],
    )
    rows = read_csv(out / "trials.csv")
    o0, o1 = "minimize:radius_p95", "minimize:touchdown_time"
    feas = [r for r in rows if r["feasible"] == "1"]
    assert feas and all(float(r["constraint:touchdown_rate>=0.5"]) >= 0.5 for r in feas)
    infeas = [r for r in rows if r["state"] == "complete" and r["feasible"] == "0"]
    assert all(float(r["touchdown_rate"]) < 0.5 for r in infeas)
    front = [r for r in rows if r["pareto"] == "1"]
    assert front and {int(r["number"]) for r in front} == set(s["pareto_front"])

    def dominates(a, b):
        va, vb = (float(a[o0]), float(a[o1])), (float(b[o0]), float(b[o1]))
        return all(x <= y for x, y in zip(va, vb)) and va != vb

    for r in feas:
        dominated = any(dominates(q, r) for q in feas)
        assert dominated == (r["pareto"] == "0"), r["number"]
    assert all(r["feasible"] == "1" for r in front)
    # best.toml: the front's best in the first objective (in-sample)
    first = min(front, key=lambda r: (float(r[o0]), int(r["number"])))
    assert s["best_trial"] == int(first["number"])
    evaluated = [c["trial"] for c in s["evaluation"]["candidates"]]
    assert evaluated[0] == s["best_trial"] and set(evaluated) <= set(s["pareto_front"])
    assert len(evaluated) == min(len(front), tn.PARETO_MAX)
    files = sorted(p.name for p in (out / "pareto").iterdir())
    assert files == sorted(f"trial-{n}.toml" for n in evaluated)
    assert s["counts"]["pruned"] == 0  # several objectives: no pruning
    from shipland.plotting.tune import plot_tune

    names = [Path(p).name for p in plot_tune(out)]
    assert names[:2] == ["history.png", "pareto.png"]
    assert (out / "pareto.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_best_toml_is_the_tuned_scenario(study, sc, tmp_path):
    out, s = study
    best = load_scenario(str(out / "best.toml"))
    t = trials_of(out)[s["best_trial"]]
    assert best.control.alpha[4] == t.params["control.alpha[4]"]
    assert best.control.beta[4] == t.params["control.beta[4]"]
    from shipland.config import space

    dims, errs = space.parse_space(SPACE, Scenario, sc)
    expect = to_dict(tn.tuned_scenario(sc, dims, t.params))
    got = to_dict(best)
    assert got.pop("name") == "mc-d1-tuned"
    got.pop("description"), expect.pop("name"), expect.pop("description")
    expect["expect_failure"] = ""  # the base's expected-failure note is not inherited
    assert got == expect  # base + --set overrides + tuned values, nothing else
    text = (out / "best.toml").read_text()
    assert 'base = "mc-d1"' in text and "[sim]\nduration = 2.0" in text
    from shipland.cli import main

    assert main(["run", str(out / "best.toml"), "--out", str(tmp_path / "run")]) == 0
    summary = json.loads((tmp_path / "run" / "summary.json").read_text())
    assert summary["scenario"] == "mc-d1-tuned"


# --------------------------------------------------------------------------------------
# several processes, one storage; kill and rerun
# --------------------------------------------------------------------------------------

SCRIPT = textwrap.dedent("""
    import sys
    from shipland.config.scenario import load_scenario
    from shipland.experiments.tune import run_tune
    out, trials = sys.argv[1], int(sys.argv[2])
    sc = load_scenario("mc-d1", {short!r})
    run_tune(sc, "mc-d1", trials=trials, runs=6, chunk=2, space={space!r}, objectives={obj!r},
             out_dir=out, progress=False, threads=1, holdout=2, heartbeat=(1, 3), crash_limit=None)
""").format(short=SHORT, space=SPACE, obj=OBJ)


def spawn(out, trials):
    env = dict(os.environ, PYTHONPATH=SRC + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.Popen(
        [sys.executable, "-c", SCRIPT, str(out), str(trials)],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )


def test_two_processes_share_one_storage(study, tmp_path):
    out = tmp_path / "two"
    procs = [spawn(out, 12), spawn(out, 12)]
    errs = [p.communicate(timeout=300)[1].decode() for p in procs]
    assert [p.returncode for p in procs] == [0, 0], errs
    trials = trials_of(out)
    finished = [t for t in trials if t.state.name in ("COMPLETE", "PRUNED")]
    assert 12 <= len(finished) <= 13  # at most one extra: both may start the last one
    assert [t.number for t in trials] == list(range(len(trials)))
    pids = {t.user_attrs["eval"]["pid"] for t in finished}
    assert len(pids) == 2, "both processes ran trials"
    assert not [t for t in trials if t.state.name in ("RUNNING", "WAITING")]
    s = json.loads((out / "summary.json").read_text())
    assert s["counts"]["finished"] == len(finished)


def test_kill_and_rerun_continues(study, tmp_path):
    out = tmp_path / "kill"
    proc = spawn(out, 8)
    url = f"sqlite:///{out}/study.db"
    killed_running = None
    try:
        deadline = time.monotonic() + 240
        while True:
            assert proc.poll() is None, proc.stderr.read().decode()
            assert time.monotonic() < deadline, "no trial finished"
            try:
                trials = optuna.load_study(study_name="mc-d1", storage=url).trials
            except Exception:  # noqa: BLE001 - the storage is being created
                trials = []
            done = [t for t in trials if t.state.name == "COMPLETE"]
            # a running trial whose values are drawn (a kill before that leaves nothing to retry)
            running = [t for t in trials if t.state.name == "RUNNING" and t.params]
            if len(done) >= 2 and running:
                proc.send_signal(signal.SIGKILL)
                killed_running = running[0].number
                break
            time.sleep(0.01)
    finally:
        proc.wait()
        proc.stderr.close()
    assert not (out / "summary.json").exists()
    before = {
        t.number: (t.params, t.values)
        for t in optuna.load_study(study_name="mc-d1", storage=url).trials
        if t.state.name == "COMPLETE"
    }
    p2 = spawn(out, 8)
    err = p2.communicate(timeout=300)[1].decode()
    assert p2.returncode == 0, err
    trials = trials_of(out)
    finished = [t for t in trials if t.state.name in ("COMPLETE", "PRUNED")]
    assert len(finished) == 8
    for n, (params, values) in before.items():  # finished work is kept, not redone
        assert (trials[n].params, trials[n].values) == (params, values)
    killed = trials[killed_running]
    assert killed.state.name in ("FAIL", "COMPLETE", "PRUNED")
    if killed.state.name == "FAIL":  # stale: failed after the grace period, queued again
        retried = [t for t in trials if t.system_attrs.get("failed_trial") == killed_running]
        # the retry keeps every value the killed trial had drawn; a kill between two draws
        # leaves the rest to be drawn anew (optuna enqueues the drawn params only)
        assert retried and killed.params
        assert {k: retried[0].params.get(k) for k in killed.params} == killed.params
    assert not [t for t in trials if t.state.name in ("RUNNING", "WAITING")]
    assert json.loads((out / "summary.json").read_text())["counts"]["finished"] == 8


@pytest.mark.slow
def test_dask_local_cluster(study, sc, tmp_path):
    """Trials on a 2-worker dask LocalCluster: the same baseline outcome (CRN does not
    depend on where the runs execute)."""
    pytest.importorskip("distributed")
    out, ref = study
    s = tune(sc, tmp_path / "dask", trials=4, holdout=6, scheduler="local:2", threads=None)
    assert s["counts"]["finished"] == 4 and s["timing"]["parallel_trials"] == 2
    assert s["evaluation"]["baseline"] == ref["evaluation"]["baseline"]


def test_a_trial_that_crashes_is_infeasible_by_default(sc, tmp_path):
    """The default crash constraint (crash_rate_ci95_high <= 0.02 over 200 runs): a trial whose
    gains crash (a RAC altitude surface far too weak for the paper's descent) is infeasible,
    the best trial is a feasible one, and the held-out side reports its crash rate."""
    s = tn.run_tune(
        sc,
        "mc-d1",
        out_dir=tmp_path / "c",
        trials=3,
        runs=200,
        chunk=200,
        progress=False,
        threads=2,
        objectives=["maximize:success_rate"],
        holdout=20,
        space=["control.alpha[4]=0.001:20:log"],
    )
    assert s["constraints"] == ["crash_rate_ci95_high<=0.02"]
    rows = list(csv.DictReader((tmp_path / "c" / "trials.csv").open()))
    upper = [float(r["constraint:crash_rate_ci95_high<=0.02"]) for r in rows]
    assert [r["feasible"] == "1" for r in rows] == [u <= 0.02 for u in upper]
    assert max(upper) > 0.02  # a trial that crashed
    best = s["best_trial"]
    assert best is None or rows[best]["feasible"] == "1"
    ho = s["evaluation"]["baseline"]["held_out"]
    assert "crash_ci95" in ho and ho["crashed"] <= ho["n_runs"]
