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

from shipland.experiments.schema import ScenarioError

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
    from shipland.experiments.scenario import parse_override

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
    from shipland.experiments.scenario import load_scenario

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
    from shipland.experiments.scenario import list_scenarios, load_scenario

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


def bound_gains(sc):
    """The gains dict of ``shipland.control.bounds`` and (L_1, L_2, L_3, L_4) of a scenario."""
    c, o = sc.control, sc.control.observer
    g = {"p_d": o.p_d}
    for i in range(8):
        for name in ("alpha", "beta", "m", "n", "p", "q"):
            g[f"{name}_{i + 1}"] = getattr(c, name)[i]
    for i in range(4):
        g[f"varpi_{i + 1}"] = c.varpi[i]
    for j in range(1, 13):
        g[f"lambda_{j}"] = getattr(o, f"lambda_{j}")
    return g, (o.L_1, o.L_2, o.L_3, o.L_4)


@app.command()
def bounds(
    scenario: ScenarioArg,
    form: Annotated[Form, typer.Option(
        "--form", case_sensitive=False,
        help="Which bounds (all in seconds): 'corrected' (re-derived, REVIEW.md), 'printed' "
             "(the formulas as printed in the paper) or 'both'.")] = Form.corrected,
    sets: SetOpt = None,
):
    """Print the settling-time bounds of Theorems 1-4 (seconds) as JSON.

    Per form: "theorem2" (RPC: observer bounds T0, T1 of Theorem 1, T_a..T_t, T_max) and
    "theorem4" (RAC: T2, T3 of Theorem 3, ..., T_max). Gains from the scenario's control
    section; L_1..L_4 from control.observer.
    """
    sc = load_cli_scenario(scenario, sets)
    from shipland.control.bounds import theorem2_bounds, theorem4_bounds
    from shipland.sim.io import json_text

    gains, (L1, L2, L3, L4) = bound_gains(sc)
    forms = ("corrected", "printed") if form is Form.both else (form.value,)
    out = {"scenario": sc.name}
    for f in forms:
        out[f] = {"theorem2": theorem2_bounds(gains, L1, L2, form=f),
                  "theorem4": theorem4_bounds(gains, L3, L4, form=f)}
    typer.echo(json_text(out), nl=False)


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

    s = run_montecarlo(sc, runs, root_seed, out_dir, chunk=chunk, scheduler=scheduler,
                       progress=not quiet)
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


# --------------------------------------------------------------------------------------
# entry point: the only place that maps outcomes to exit codes
# --------------------------------------------------------------------------------------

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
