"""The ``shipland`` command line (typer). Thin: load a scenario, call the library, print.

Adding a command: write a small function decorated with ``@app.command()`` and use the
shared pieces below: ``SetOpt`` (the repeatable ``--set dotted.key=value`` option),
``load_cli_scenario`` (scenario + overrides, every problem reported at once), ``CliError``
(bad input). Exit codes are decided only in :func:`main`:

* 0 success (a run that diverges is a result, not an error);
* 1 internal error (one line; the traceback with ``SHIPLAND_DEBUG=1``);
* 2 bad input (``ScenarioError``, ``CliError`` or a usage error): one ``error: ...`` line
  per problem on stderr, nothing written.
"""

import os
import sys
import traceback
from enum import Enum
from pathlib import Path
from typing import Annotated, Optional

import typer

from shipland.config.schema import ScenarioError

EXIT_OK, EXIT_INTERNAL, EXIT_USAGE = 0, 1, 2

# typer >= 0.2x vendors click; find its exception bases through the public typer.BadParameter
_BASES = {c.__name__: c for c in typer.BadParameter.__mro__}
UsageError, ClickException = _BASES["UsageError"], _BASES["ClickException"]


class CliError(ScenarioError):
    """Bad command-line input (exit code 2); ``errors`` holds one line per problem."""


app = typer.Typer(
    name="shipland",
    help="Simulate and control the autonomous landing of a helicopter on a moving ship.",
    add_completion=False,
    no_args_is_help=True,
    pretty_exceptions_enable=False,
)

# --------------------------------------------------------------------------------------
# shared options and helpers
# --------------------------------------------------------------------------------------

ScenarioArg = Annotated[str, typer.Argument(
    metavar="SCENARIO",
    help="Shipped scenario name (see `shipland list`) or path to a scenario .toml file.")]

SetOpt = Annotated[Optional[list[str]], typer.Option(
    "--set", "-s", metavar="KEY=VALUE",
    help="Override one scenario field, repeatable: dotted key = TOML value, in the unit the "
         "field is documented in (`shipland show`, docs/scenarios.md), e.g. "
         "--set sim.duration=5 (seconds), --set helicopter.m=8.0 (kg), "
         "--set 'wind.cosine=[0.04, 0.05, 0.03]' (N, N m).")]


def parse_sets(items):
    """``--set`` strings -> (list of (keys, value), list of error lines)."""
    from shipland.config.scenario import parse_override

    parsed, errors = [], []
    for item in items or ():
        try:
            keys, value = parse_override(item)
        except ScenarioError as e:
            errors += e.errors
            continue
        if not all(k.strip() for k in keys):
            errors.append(f"--set: {item!r}: empty part in the dotted key")
            continue
        parsed.append(([k.strip() for k in keys], value))
    return parsed, errors


def load_cli_scenario(source, sets=None, seed=None):
    """Load and validate a scenario with ``--set`` overrides (and ``--seed``).

    Raises ``ScenarioError`` listing every problem found (syntax and validation).
    """
    from shipland.config.scenario import load_scenario

    parsed, errors = parse_sets(sets)
    if seed is not None:
        parsed.append((["sim", "seed"], seed))
    try:
        sc = load_scenario(source, parsed)
    except ScenarioError as e:
        errors += e.errors
    if errors:
        raise ScenarioError(errors)
    return sc


def check_out_dir(out_dir):
    """Refuse an output directory that cannot be a directory (before anything runs)."""
    p = Path(out_dir)
    while not p.exists() and p != p.parent:
        p = p.parent
    if p.exists() and not p.is_dir():
        raise CliError([f"--out: {str(p)!r} exists and is not a directory"])


def echo(text=""):
    typer.echo(text)


def note(text):
    typer.echo(text, err=True)


# --------------------------------------------------------------------------------------
# commands
# --------------------------------------------------------------------------------------

@app.command("list")
def list_cmd():
    """List the shipped scenarios with their one-line descriptions."""
    from shipland.config.scenario import list_scenarios, load_scenario

    names = list_scenarios()
    width = max(map(len, names), default=0)
    for name in names:
        try:
            desc = load_scenario(name).description
        except ScenarioError as e:
            desc = f"(invalid: {e.errors[0]})"
        echo(f"{name:<{width}}  {desc}")


@app.command()
def show(scenario: ScenarioArg, sets: SetOpt = None):
    """Print the fully resolved scenario as TOML (every field, defaults included)."""
    echo(load_cli_scenario(scenario, sets).to_toml().rstrip("\n"))


@app.command()
def validate(
    scenario: Annotated[str, typer.Argument(
        metavar="FILE_OR_NAME", help="Scenario .toml file or shipped scenario name.")],
    sets: SetOpt = None,
):
    """Validate a scenario without running it: prints `ok: NAME` or every error."""
    echo(f"ok: {load_cli_scenario(scenario, sets).name}")


def _fmt(v, unit="", digits=4):
    if v is None:
        return "-"
    if isinstance(v, float):
        return f"{v:.{digits}g}{(' ' + unit) if unit else ''}"
    return f"{v}{(' ' + unit) if unit else ''}"


def summary_table(summary):
    """Compact human-readable lines of a ``run_summary`` dict."""
    s = summary
    status = s["status"] + (f" ({s['reason']})" if s.get("reason") else "")
    rows = [("scenario", f"{s['scenario']}  (root seed {s['root_seed']}, run {s['seed_run']})"),
            ("status", status), ("t_end", _fmt(s["t_end_s"], "s")),
            ("t_switch", _fmt(s.get("t_switch_s"), "s"))]
    if "settling_time_s" in s:
        rows.append(("settling 2 % [s]", "  ".join(f"{k} {_fmt(v)}" for k, v in s["settling_time_s"].items())))
        rows.append(("IAE [m s]", "  ".join(f"{k} {_fmt(v)}" for k, v in s["iae"].items())))
    rows.append(("peak thrust", _fmt(s["peak_thrust_N"], "N")))
    rows.append(("saturated", _fmt(s["saturated_time_s"], "s")))
    td = s.get("touchdown")
    if td is None:
        rows.append(("touchdown", "none"))
    else:
        rows.append(("touchdown", f"t {_fmt(td['time_s'], 's')}, radius {_fmt(td['radius'], 'm')} "
                                  f"(x {_fmt(td['x'])}, y {_fmt(td['y'])}), sink {_fmt(td['vz'], 'm/s')}, "
                                  f"attitude phi/theta/psi {_fmt(td['phi'])}/{_fmt(td['theta'])}/"
                                  f"{_fmt(td['psi'])} rad"))
        rows.append(("success", "yes" if s.get("success") else "no"))
    width = max(len(k) for k, _ in rows)
    return "\n".join(f"{k:<{width}}  {v}" for k, v in rows)


@app.command()
def run(
    scenario: ScenarioArg,
    sets: SetOpt = None,
    out: Annotated[Optional[Path], typer.Option(
        "--out", "-o", metavar="DIR",
        help="Output directory for summary.json, scenario.toml and timeseries.nc (created if "
             "missing, files replaced atomically). Default: runs/<scenario name>.")] = None,
    seed: Annotated[Optional[int], typer.Option(
        "--seed", metavar="S",
        help="Root random seed (non-negative integer, dimensionless); overrides sim.seed.")] = None,
):
    """Run one simulation, write its result files and print a summary."""
    sc = load_cli_scenario(scenario, sets, seed)
    out_dir = out if out is not None else Path("runs") / sc.name
    check_out_dir(out_dir)

    from shipland.experiments.metrics import run_summary
    from shipland.sim.io import save_run
    from shipland.sim.simulate import simulate

    note(f"simulating {sc.name}: {sc.sim.duration:g} s at dt = {sc.sim.dt:g} s ...")
    result = simulate(sc)
    summary = run_summary(result)
    paths = save_run(result, out_dir, summary=summary)
    echo(summary_table(summary))
    echo(f"wrote {', '.join(str(p) for p in paths.values())}")


class Form(str, Enum):
    corrected = "corrected"
    printed = "printed"
    both = "both"


@app.command()
def bounds(
    scenario: ScenarioArg,
    form: Annotated[Form, typer.Option(
        "--form", case_sensitive=False,
        help="Which bounds (all in seconds): 'corrected' (re-derived, docs/corrections.md §9), 'printed' "
             "(the formulas as printed in the paper) or 'both'.")] = Form.corrected,
    sets: SetOpt = None,
):
    """Print the settling-time bounds of Theorems 1-4 (seconds) as JSON.

    Per form: "theorem2" (RPC: observer bounds T0, T1 of Theorem 1, T_a..T_t, T_max) and
    "theorem4" (RAC: T2, T3 of Theorem 3, ..., T_max). Gains from the scenario's control
    section; L_1..L_4 from control.observer.
    """
    sc = load_cli_scenario(scenario, sets)
    from shipland.control.bounds import scenario_bounds
    from shipland.sim.io import json_text

    forms = ("corrected", "printed") if form is Form.both else (form.value,)
    typer.echo(json_text({"scenario": sc.name, **scenario_bounds(sc, forms)}), nl=False)


@app.command()
def montecarlo(
    scenario: ScenarioArg,
    runs: Annotated[int, typer.Option(
        "--runs", "-n", metavar="N", help="Number of runs (run indices 0 .. N-1).")],
    seed: Annotated[Optional[int], typer.Option(
        "--seed", metavar="S",
        help="Root random seed (non-negative integer); run i uses SeedSequence(S, spawn_key=(i,)). "
             "Default: the scenario's sim.seed.")] = None,
    out: Annotated[Optional[Path], typer.Option(
        "--out", "-o", metavar="DIR",
        help="Study directory (manifest.json, chunks/, landings.csv, summary.json, "
             "landing_points.png). Rerunning into it resumes; other arguments are refused. "
             "Default: runs/<scenario name>-mc-seed<S>-n<N>.")] = None,
    scheduler: Annotated[Optional[str], typer.Option(
        "--scheduler", metavar="SPEC",
        help="Where runs execute: omitted = threads in this process; 'local:K' = a dask "
             "LocalCluster of K worker processes; 'tcp://HOST:PORT' = a running dask scheduler.")] = None,
    chunk: Annotated[int, typer.Option(
        "--chunk", metavar="M",
        help="Runs per chunk (unit of resume and of dask tasks); results do not depend on it.")] = 64,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar.")] = False,
    sets: SetOpt = None,
):
    """Monte-Carlo landing study: N runs, resumable, byte-reproducible (docs/montecarlo.md)."""
    sc = load_cli_scenario(scenario, sets, seed)
    root_seed = sc.sim.seed
    out_dir = out if out is not None else Path("runs") / f"{sc.name}-mc-seed{root_seed}-n{runs}"
    check_out_dir(out_dir)

    from shipland.experiments.montecarlo import run_montecarlo
    from shipland.plotting.montecarlo import plot_study

    s = run_montecarlo(sc, runs, root_seed, out_dir, chunk=chunk, scheduler=scheduler,
                       progress=not quiet)
    plot_study(out_dir)
    lo, hi = s["success_ci95"]
    rows = [("scenario", f"{s['scenario']}  (root seed {s['seed']}, {s['n_runs']} runs)"),
            ("success", f"{s['successes']}/{s['n_runs']} = {s['success_rate']:.4g} "
                        f"(Wilson 95 % [{lo:.4g}, {hi:.4g}])"),
            ("statuses", "  ".join(f"{k} {v}" for k, v in s["counts"].items())),
            ("radius [m]", f"mean {_fmt(s['radius_mean'])}  p95 {_fmt(s['radius_p95'])}  "
                           f"max {_fmt(s['radius_max'])}  (over {s['touchdowns']} touchdowns)"),
            ("within", "  ".join(f"{k} m: {v}" for k, v in s["touchdowns_within_m"].items())),
            ("runs/s", _fmt(s["runs_per_s"]))]
    width = max(len(k) for k, _ in rows)
    echo("\n".join(f"{k:<{width}}  {v}" for k, v in rows))
    echo(f"wrote {out_dir}/landings.csv, summary.json, landing_points.png")


@app.command()
def compare(
    scenario: ScenarioArg,
    controllers: Annotated[str, typer.Option(
        "--controllers", metavar="A,B,...",
        help="Comma-separated built-in laws to compare: fixed-time, finite-time, adaptive-smc.")]
        = "fixed-time,finite-time,adaptive-smc",
    initial_distance: Annotated[str, typer.Option(
        "--initial-distance", metavar="D1,D2,...",
        help="Initial-condition study (Figs. 10-11): initial position errors in metres along "
             "the paper's [1, 1, 0.9] direction, comma-separated, each > 0; 'none' skips it.")]
        = "5,10,20,50",
    out: Annotated[Optional[Path], typer.Option(
        "--out", "-o", metavar="DIR",
        help="Output directory for table3.csv, the figures and initial_conditions.csv. "
             "Default: runs/<scenario name>-compare.")] = None,
    sets: SetOpt = None,
):
    """Compare the fixed-time law with the baselines (Table 3, Figs. 5, 8-11; docs/comparison.md)."""
    from shipland.experiments import compare as cmp

    errors = []
    try:
        names = cmp.parse_list(controllers)
        errors += ["--" + m for m in cmp.controller_errors(names)]
    except ValueError as e:
        errors.append(f"--controllers: {e}")
    distances = None
    if initial_distance.strip().lower() != "none":
        try:
            distances = cmp.parse_list(initial_distance, float)
            errors += [m.replace("initial distances:", "--initial-distance:", 1)
                       for m in cmp.distance_errors(distances)]
        except ValueError as e:
            errors.append(f"--initial-distance: {e}")
    try:
        sc = load_cli_scenario(scenario, sets)
    except ScenarioError as e:
        errors += e.errors
    if errors:
        raise CliError(errors)
    out_dir = out if out is not None else Path("runs") / f"{sc.name}-compare"
    check_out_dir(out_dir)
    note(f"comparing {', '.join(names)} on {sc.name} (seed {sc.sim.seed}, common random numbers) ...")
    from shipland.plotting.compare import plot_comparison

    res = cmp.compare_study(sc, names, out_dir, distances)
    written = res.written + plot_comparison(res, out_dir)
    echo(cmp.format_table(res.table))
    if res.initial_conditions:
        echo("")
        echo(f"{'controller':<16} {'d0 [m]':>8} {'2 % settling [s]':>17} {'< 0.1 m [s]':>12}  status")
        for r in res.initial_conditions:
            echo(f"{r['controller']:<16} {r['initial_distance_m']:>8g} {r['settling_time_s']:>17.4g} "
                 f"{r['settling_time_10cm_s']:>12.4g}  {r['status']}")
    echo(f"wrote {', '.join(str(p) for p in written)}")


def _tune_lines(s):
    """Human-readable lines of a ``run_tune`` summary: search, in-sample vs held-out, verdict."""
    c, ev, t = s["counts"], s["evaluation"], s["timing"]
    lines = [f"study      {s['study']}: {c['finished']} trials ({c['complete']} complete, "
             f"{c['pruned']} pruned), {s['config']['runs']} runs each, seed {s['config']['seed']}",
             f"objectives {', '.join(s['objectives'])}"
             + (f"; constraints {', '.join(s['constraints'])}" if s["constraints"] else "")]
    metrics = list(dict.fromkeys([o.split(':', 1)[1] for o in s["objectives"]]))

    def side(x):
        if not x:
            return "-"
        lo, hi = x["success_ci95"]
        ms = "  ".join(f"{m} {_fmt(x['metrics'].get(m))}" for m in metrics)
        return f"success {x['successes']}/{x['n_runs']} [{lo:.3f}, {hi:.3f}]  {ms}"

    a, b = ev["in_sample_runs"], ev["held_out_runs"]
    lines.append(f"{'':<22} in-sample (runs {a[0]}..{a[1] - 1})  |  held-out (runs {b[0]}..{b[1] - 1})")
    for e in [ev["baseline"]] + ev["candidates"]:
        lines.append(f"{e['label']:<22} {side(e['in_sample'])}  |  {side(e['held_out'])}")
    for e in ev["candidates"][:1]:
        params = ", ".join(f"{k} = {_fmt(v)}" for k, v in e["params"].items())
        lines.append(f"tuned      {params}")
        for m, imp in (e.get("improvement_held_out") or {}).items():
            if imp:
                lines.append(f"held-out   {m}: {_fmt(imp['baseline'])} -> {_fmt(imp['tuned'])}, change "
                             f"{imp['delta']:+.4g} (paired bootstrap 95 % [{imp['ci95'][0]:+.4g}, "
                             f"{imp['ci95'][1]:+.4g}])")
    v = s.get("verdict")
    if v:
        lines.append(f"verdict    {'wins' if v['wins'] else 'does not win'} on held-out runs: {v['why']}")
    if s.get("note"):
        lines.append(f"note       {s['note']}")
    lines.append(f"timing     {t['elapsed_s']:.1f} s in all, {t['runs_simulated']} runs "
                 f"({_fmt(t['runs_per_s'])} runs/s); search {t['search_s']:.1f} s, "
                 f"{t['search_runs']} runs ({_fmt(t['search_runs_per_s'])} runs/s)")
    return lines


@app.command()
def tune(
    scenario: ScenarioArg,
    trials: Annotated[int, typer.Option(
        "--trials", metavar="N", help="Finished trials the study should have (complete or "
                                      "pruned); rerunning continues up to N.")],
    runs: Annotated[int, typer.Option(
        "--runs", metavar="M", help="Monte-Carlo runs per trial: runs 0 .. M-1, the same for "
                                    "every trial (common random numbers).")],
    seed: Annotated[Optional[int], typer.Option(
        "--seed", metavar="S", help="Root seed of every trial's runs (default: sim.seed).")] = None,
    objective: Annotated[Optional[list[str]], typer.Option(
        "--objective", metavar="DIR:METRIC",
        help="maximize:METRIC or minimize:METRIC, repeatable (several: NSGA-II Pareto front). "
             "Metrics (docs/tuning.md has them all): success_rate, success_ci95_low, radius_p95, "
             "itae_z, saturated_fraction, peak_thrust, touchdown_time, sink_rate_p95. "
             "Default: maximize:success_ci95_low.")] = None,
    constraint: Annotated[Optional[list[str]], typer.Option(
        "--constraint", metavar="METRIC<=B",
        help="METRIC<=BOUND or METRIC>=BOUND, repeatable, e.g. saturated_fraction<=0.05.")] = None,
    space: Annotated[Optional[list[str]], typer.Option(
        "--space", metavar="KEY=LOW:HIGH[:log]",
        help="A dimension of the search space, repeatable: dotted key of a number "
             "(control.alpha[0] for a list item, control.observer.lambda_4, "
             "mission.hover_position_tol), range in the field's unit; ':log' = log-uniform. "
             "Default: the scenario's [tune.space] table.")] = None,
    storage: Annotated[Optional[str], typer.Option(
        "--storage", metavar="URL",
        help="Optuna storage (SQLAlchemy URL, e.g. postgresql://USER@HOST/DB). Default: "
             "sqlite:///DIR/study.db. Processes given the same storage share the study.")] = None,
    study: Annotated[Optional[str], typer.Option(
        "--study", metavar="NAME", help="Study name in the storage (default: the scenario name).")] = None,
    out: Annotated[Optional[Path], typer.Option(
        "--out", "-o", metavar="DIR",
        help="Output directory: tune.json, study.db, trials.csv, best.toml, summary.json, figures. "
             "Rerunning into it resumes. Default: runs/<scenario name>-tune.")] = None,
    scheduler: Annotated[Optional[str], typer.Option(
        "--scheduler", metavar="SPEC",
        help="omitted = trials in this process (runs on threads); 'local:K' = dask LocalCluster "
             "of K workers (K trials at once); 'tcp://HOST:PORT' = a running dask scheduler.")] = None,
    timeout: Annotated[Optional[float], typer.Option(
        "--timeout", metavar="SEC", help="Start no new trial after SEC seconds.")] = None,
    chunk: Annotated[Optional[int], typer.Option(
        "--chunk", metavar="C", help="Runs per chunk: the pruner sees each trial after every "
                                     "chunk (default: M/4 rounded up).")] = None,
    holdout: Annotated[Optional[int], typer.Option(
        "--holdout", metavar="H", help="Held-out runs M .. M+H-1 for the final evaluation "
                                       "(default: M; 0 skips it).")] = None,
    pruner: Annotated[str, typer.Option(
        "--pruner", metavar="NAME", help="median (default), hyperband or none (one objective only).")]
        = "median",
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar.")] = False,
    sets: SetOpt = None,
):
    """Tune gains over Monte-Carlo outcomes with Optuna; held-out evaluation (docs/tuning.md)."""
    from shipland.experiments import tune as tn

    tn.require_optuna()
    try:
        sc = load_cli_scenario(scenario, sets, seed)
    except ScenarioError as e:
        errors = list(e.errors)
        errors += tn.parse_objectives(objective)[1] + tn.parse_constraints(constraint)[1]
        raise CliError(errors) from None
    out_dir = out if out is not None else Path("runs") / f"{sc.name}-tune"
    check_out_dir(out_dir)
    from shipland.plotting.tune import plot_tune

    s = tn.run_tune(sc, scenario, trials=trials, runs=runs, out_dir=out_dir, objectives=objective,
                    constraints=constraint, space=space, storage=storage, study_name=study,
                    scheduler=scheduler, timeout=timeout, chunk=chunk, holdout=holdout,
                    pruner=pruner, progress=not quiet)
    figs = plot_tune(out_dir)
    echo("\n".join(_tune_lines(s)))
    written = ["trials.csv", "summary.json"] + (["best.toml"] if s["best_trial"] is not None else [])
    echo(f"wrote {out_dir}/{', '.join(written + [Path(p).name for p in figs])}")


ResultDirArg = Annotated[Path, typer.Argument(
    metavar="RESULT_DIR", help="Result directory written by `shipland run` (timeseries.nc inside).")]


def _result_dir(path, need):
    """A result directory holding one of the files in ``need`` (CliError otherwise)."""
    p = Path(path)
    if not p.is_dir():
        raise CliError([f"RESULT_DIR: {str(p)!r} is not a directory"])
    if not any((p / n).is_file() for n in need):
        raise CliError([f"RESULT_DIR: {str(p)!r} holds no {' or '.join(need)} "
                        f"(write one with `shipland run`"
                        + (" or `shipland montecarlo`)" if len(need) > 1 else ")")])
    return p


@app.command()
def animate(
    result_dir: ResultDirArg,
    out: Annotated[Optional[Path], typer.Option(
        "--out", "-o", metavar="GIF",
        help="Output GIF (written atomically). Default: RESULT_DIR/landing.gif.")] = None,
    fps: Annotated[int, typer.Option(
        "--fps", metavar="N", min=1, max=100, help="GIF frames per second.")] = 20,
    stride: Annotated[Optional[int], typer.Option(
        "--stride", metavar="K", min=1,
        help="Draw every K-th logged sample. Default: real time at --fps, coarsened to at most "
             "160 frames (the frame shows the playback speed-up).")] = None,
    deck_scale: Annotated[float, typer.Option(
        "--deck-attitude-scale", metavar="F", min=0.0,
        help="Factor on the drawn deck roll/pitch (1 = true motion; other values are labelled "
             "as exaggerated in every frame).")] = 1.0,
):
    """Animate a run as a GIF: helicopter and moving deck in 3-D, time stamp and phase."""
    d = _result_dir(result_dir, ("timeseries.nc",))
    try:
        from shipland.plotting.animate import animate as make_gif
    except ImportError as e:
        raise CliError([f"animate needs matplotlib and Pillow: pip install 'shipland[plot]' ({e})"]) from None
    note(f"animating {d} ...")
    path = make_gif(d, out=out, fps=fps, stride=stride, deck_attitude_scale=deck_scale)
    echo(f"wrote {path}")


@app.command()
def report(
    result_dir: Annotated[Path, typer.Argument(
        metavar="RESULT_DIR", help="Run directory (`shipland run`: timeseries.nc) or Monte-Carlo "
                                   "directory (`shipland montecarlo`: landings.csv).")],
    out: Annotated[Optional[Path], typer.Option(
        "--out", "-o", metavar="HTML",
        help="Output file (self-contained, works offline). Default: RESULT_DIR/report.html.")] = None,
):
    """Write an interactive, self-contained HTML report (plotly inline, no network needed)."""
    d = _result_dir(result_dir, ("timeseries.nc", "landings.csv"))
    from shipland.plotting.report import write_report

    try:
        path = write_report(d, out=out)
    except ImportError as e:
        raise CliError([str(e)]) from None
    echo(f"wrote {path}")


# --------------------------------------------------------------------------------------
# entry point: the only place that maps outcomes to exit codes
# --------------------------------------------------------------------------------------

@app.command()
def reproduce(
    out: Annotated[Path, typer.Option(
        "--out", "-o", metavar="DIR",
        help="Output directory for Figs. 4-14 (PNG + PDF), table3.csv, bounds.json, claims.md "
             "and the underlying run/study directories.")] = Path("reproduce"),
    quick: Annotated[bool, typer.Option(
        "--quick", help="20 instead of 100 Monte-Carlo runs per condition (under 2 minutes "
                        "with a warm numba cache).")] = False,
    quiet: Annotated[bool, typer.Option("--quiet", "-q", help="No progress bar.")] = False,
):
    """Regenerate every figure (4-14), Table 3 (both conventions), the bounds and claims.md."""
    check_out_dir(out)
    from shipland.experiments.reproduce import reproduce as run_reproduce
    from shipland.plotting.paper import paper_figures

    rep = run_reproduce(out, quick=quick, progress=not quiet)
    paper_figures(rep)
    d = rep.out
    echo((d / "claims.md").read_text())
    echo(f"wrote {d}")


def _error(line):
    typer.echo(f"error: {line}", err=True)


def main(argv=None):
    """Console entry point; returns the exit code (0 ok, 1 internal error, 2 bad input)."""
    command = typer.main.get_command(app)
    try:
        rv = command.main(args=argv, prog_name="shipland", standalone_mode=False)
    except ScenarioError as e:
        for line in e.errors or [str(e)]:
            _error(line)
        return EXIT_USAGE
    except UsageError as e:
        if type(e).__name__ == "NoArgsIsHelpError":  # bare `shipland`: the help
            if e.format_message().strip():
                typer.echo(e.format_message(), err=True)
        else:
            _error(" ".join(e.format_message().split()))
        return EXIT_USAGE
    except ClickException as e:
        _error(" ".join(e.format_message().split()))
        return e.exit_code
    except typer.Abort:
        _error("aborted")
        return EXIT_INTERNAL
    except KeyboardInterrupt:
        _error("interrupted")
        return 130
    except Exception as e:  # noqa: BLE001 - the one place internal errors are reported
        if os.environ.get("SHIPLAND_DEBUG") == "1":
            traceback.print_exc()
        msg = " ".join(str(e).split()) or "(no message)"
        _error(f"internal error: {type(e).__name__}: {msg} (set SHIPLAND_DEBUG=1 for the traceback)")
        return EXIT_INTERNAL
    return rv if isinstance(rv, int) else EXIT_OK


if __name__ == "__main__":
    sys.exit(main())
