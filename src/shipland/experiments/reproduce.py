"""``shipland reproduce``: every figure (4-14), Table 3, the bounds and claims.md, from nothing.

Layout of OUT:
  runs/<scenario>/       summary.json, scenario.toml, timeseries.nc of each single run
  compare_ideal/         Table 3 in the ideal-outer-loop mode (what the paper's numbers reflect)
  compare_robust/        Table 3 and Figs. 5, 8, 9, 10-11 in the robust truth cascade
  montecarlo/<name>/     D1, D2, D3 landing studies (landings.csv, summary.json)
  fig04..fig14 *.png/pdf, table3.csv (both conventions), bounds.json, claims.json, claims.md

claims.json holds, for each quantitative claim of Section 5, the paper's value, ours
(read back from the result files above), a status and a reason; claims.md renders it.
"""

import csv
import json
import shutil
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from shipland.config.scenario import load_scenario
from shipland.experiments.compare import PAPER_TABLE3

FIGS = {
    "fig04": "fig04_trajectories_rpc", "fig05": "fig05_errors_rpc", "fig06": "fig06_inputs_rpc",
    "fig07": "fig07_disturbances_rpc", "fig08": "fig08_errors_finite_time",
    "fig09": "fig09_errors_adaptive_smc", "fig10_11": "fig10_11_initial_conditions",
    "fig12a": "fig12a_wind_condition_1", "fig12b": "fig12b_wind_condition_2",
    "fig13": "fig13_errors_rac", "fig14": "fig14_landing_points",
    "fig14b": "fig14_landing_points_fig14_convention",
}
MC_STUDIES = {"D1": "mc-d1", "D2": "mc-d2", "D3": "mc-d3"}
MC_CONVENTIONS = ("literal", "fig14")  # shipped mc-d* / the convention that reproduces Fig. 14


def _progress(items, enabled):
    if not enabled:
        return items
    from tqdm import tqdm

    return tqdm(items, desc="reproduce", unit="step")


def _single(name, out):
    """Run a shipped scenario once and save it under OUT/runs/<name>."""
    from shipland.experiments.metrics import run_summary
    from shipland.sim.io import save_run
    from shipland.sim.simulate import simulate

    r = simulate(load_scenario(name))
    save_run(r, out / "runs" / name, run_summary(r))
    return r


@dataclass
class Reproduction:
    """What :func:`reproduce` computed, for the figures (``plotting.paper.paper_figures``):
    single runs {scenario: SimResult}, the robust comparison (``compare.Comparison``) and
    the Monte-Carlo rows {convention: {"D1": rows, ...}}."""

    out: Path
    runs: dict = field(default_factory=dict)
    comparison: object = None
    montecarlo: dict = field(default_factory=dict)


def reproduce(out_dir="reproduce", quick=False, progress=True):
    """Regenerate the paper's runs and studies, Table 3, bounds and claims into ``out_dir``
    (data files); returns a :class:`Reproduction` for the figures."""
    from shipland.control.bounds import scenario_bounds
    from shipland.experiments.compare import compare_study
    from shipland.experiments.montecarlo import (FIG14_CONVENTION, PAPER_RAC_LAW, read_landings,
                                                 run_montecarlo)
    from shipland.sim.io import write_json

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rep = Reproduction(out)
    n_mc = 20 if quick else 100
    distances = (5.0, 10.0, 20.0, 50.0)
    steps = ["rpc", "compare-ideal", "compare-robust", "rac", "montecarlo", "bounds", "claims"]
    for step in _progress(steps, progress):
        if step == "rpc":
            for name in ("rpc", "paper-rpc", "paper-rpc-ideal", "landing"):
                rep.runs[name] = _single(name, out)
        elif step == "compare-ideal":
            compare_study("paper-rpc-ideal", out_dir=out / "compare_ideal")
            shutil.copyfile(out / "compare_ideal" / "table3.csv", out / "table3.csv")
        elif step == "compare-robust":
            rep.comparison = compare_study("rpc", out_dir=out / "compare_robust",
                                           initial_distances=distances,
                                           ic_duration=30.0 if not quick else 25.0)
        elif step == "rac":
            for name in ("rac", "mc-d2", "paper-rac"):
                rep.runs[name] = _single(name, out)
        elif step == "montecarlo":
            sets = {"literal": (), "fig14": FIG14_CONVENTION + PAPER_RAC_LAW}
            for conv in MC_CONVENTIONS:
                conditions = {}
                for label, name in MC_STUDIES.items():
                    d = out / "montecarlo" / conv / name
                    if d.exists():
                        shutil.rmtree(d)  # a reproduction starts from nothing
                    run_montecarlo(load_scenario(name, list(sets[conv])), n_mc, 0, d, progress=False)
                    conditions[label] = read_landings(d / "landings.csv")
                rep.montecarlo[conv] = conditions
        elif step == "bounds":
            write_json(out / "bounds.json", {name: scenario_bounds(load_scenario(name),
                                                                   ("corrected", "printed"))
                                             for name in ("rpc", "rac")})
        elif step == "claims":
            claims = collect_claims(out)
            write_json(out / "claims.json", claims)
            (out / "claims.md").write_text(render_claims(claims))
    return rep


# --------------------------------------------------------------------------------------
# claims: paper value, ours (read back from the files), status, reason
# --------------------------------------------------------------------------------------

def _load(out, *parts):
    return json.loads((out.joinpath(*parts)).read_text())


def _table3(path):
    rows = list(csv.DictReader(open(path)))
    return {(r["controller"], r["metric"], r["convention"]): [float(r[a]) for a in "xyz"]
            for r in rows}


def _f(v):
    """A JSON number back to float (write_json stores inf as "inf" and NaN as null)."""
    return float("nan") if v is None else float(v)


def _status(ok, partly=False):
    return "reproduced" if ok else ("partly" if partly else "not reproduced")


def _attitude_time(nc_path, band):
    """First time after which every relative-attitude error stays within ``band`` [rad]."""
    import xarray as xr

    with xr.open_dataset(nc_path) as ds:
        r = ds.isel(run=0)
        t = r["time"].values
        e = np.max([np.abs(r[f"eta_{a}"].values) for a in ("phi", "theta", "psi")], axis=0)
    valid = np.isfinite(e)
    t, e = t[valid], e[valid]
    outside = np.nonzero(e > band)[0]
    return float(t[0]) if outside.size == 0 else float(t[min(outside[-1] + 1, t.size - 1)])


def collect_claims(out):
    """The claims of Section 5 with our values, read from the files written by reproduce."""
    out = Path(out)
    rpc = _load(out, "runs", "rpc", "summary.json")
    ideal = _load(out, "runs", "paper-rpc-ideal", "summary.json")
    prpc = _load(out, "runs", "paper-rpc", "summary.json")
    rac = _load(out, "runs", "rac", "summary.json")
    land = _load(out, "runs", "landing", "summary.json")
    t3 = _table3(out / "table3.csv")
    t3r = _table3(out / "compare_robust" / "table3.csv")
    bounds = _load(out, "bounds.json")
    ic = list(csv.DictReader(open(out / "compare_robust" / "initial_conditions.csv")))
    mc = {(conv, k): _load(out, "montecarlo", conv, v, "summary.json")
          for conv in MC_CONVENTIONS for k, v in MC_STUDIES.items()}
    claims = []

    def add(cid, claim, paper, ours, status, reason, source):
        claims.append(dict(id=cid, claim=claim, paper=paper, ours=ours, status=status,
                           reason=reason, source=source))

    pos = lambda s: max(_f(s["settling_time_s"][a]) for a in "xyz")  # noqa: E731
    att = lambda s: max(_f(s["settling_time_s"][a]) for a in ("phi", "theta", "psi"))  # noqa: E731
    add(1, "relative position -> 0 (z -> 0.5 m) within 8 s (Fig. 5)", "8 s",
        f"ideal {pos(ideal):.2f} s, robust {pos(rpc):.2f} s (2 % band)",
        _status(pos(ideal) <= 8.0, pos(rpc) <= 9.0),
        "the truth cascade needs the guard and faster attitude gains (docs/deviations.md)",
        "runs/paper-rpc-ideal, runs/rpc")
    add(2, "paper-rpc (printed law in the truth plant) is stable", "stable",
        f"{prpc['status']} at {prpc['t_end_s']:.2f} s", _status(prpc["status"] == "completed"),
        "the initial demand Pi_13 < 0 tilts the thrust beyond 60 deg (docs/corrections.md §2.11)", "runs/paper-rpc")
    tmax = _f(bounds["rpc"]["corrected"]["theorem2"]["T_max"])
    add(3, "8 s verifies that the bound of Theorem 2 is reasonable", "bound ~ 8 s",
        f"corrected T_max = {tmax:.1f} s", _status(False, pos(rpc) <= tmax),
        "the corrected bound holds but is ~20x loose; it says nothing about 8 s", "bounds.json")
    add(4, "inner-loop attitude errors -> 0 within 5 s", "5 s", f"robust {att(rpc):.2f} s",
        _status(att(rpc) <= 5.0, att(rpc) <= 10.0), "2 % band of the peak attitude error",
        "runs/rpc")
    for ctrl, paper_t in (("finite-time", 12.0), ("adaptive-smc", 20.0)):
        row = [r for r in ic if r["controller"] == ctrl and float(r["initial_distance_m"]) == 5.0]
        t = float(row[0]["settling_time_s"]) if row else float("nan")
        add(5 if ctrl == "finite-time" else 6, f"{ctrl}: relative position -> 0 within {paper_t:g} s",
            f"{paper_t:g} s", f"{t:.2f} s (2 % band, robust cascade)",
            _status(abs(t - paper_t) <= 0.25 * paper_t, t > pos(rpc)),
            "baseline gains are ours (fairness rule, docs/comparison.md)", "compare_robust")
    for (ctrl, metric), pv in PAPER_TABLE3.items():
        ours = t3[(ctrl, metric, "paper")]
        rel = [o / p - 1 for o, p in zip(ours, pv)]
        ok = all(abs(x) <= 0.05 for x in rel)
        add(f"T3-{ctrl}-{metric}", f"Table 3 {ctrl} {metric} (sum convention, 100 Hz)",
            " / ".join(f"{v:.4g}" for v in pv), " / ".join(f"{v:.4g}" for v in ours),
            _status(ok, all(abs(x) <= 0.25 for x in rel)),
            "ideal-outer-loop mode; " + ("within 5 %" if ok else
                                         "relative error " + ", ".join(f"{x:+.0%}" for x in rel)),
            "table3.csv")
    fx = [t3r[("fixed-time", "IAE", c)] for c in ("paper", "integral")]
    fi = [t3r[("finite-time", "IAE", c)] for c in ("paper", "integral")]
    better = all(a < b for u, v in zip(fx, fi) for a, b in zip(u, v))
    add("T3-order", "fixed-time IAE below finite-time IAE (robust cascade, both conventions)",
        "yes", "yes" if better else "no", _status(better), "same disturbance realisation",
        "compare_robust/table3.csv")
    ft = {r["initial_distance_m"]: float(r["settling_time_s"]) for r in ic if r["controller"] == "fixed-time"}
    fn = {r["initial_distance_m"]: float(r["settling_time_s"]) for r in ic if r["controller"] == "finite-time"}
    spread_fx = max(ft.values()) - min(ft.values())
    spread_fn = max(fn.values()) - min(fn.values())
    add(10, "large initial values do not affect the fixed-time convergence time; finite-time grows",
        "independent / grows", f"fixed-time spread {spread_fx:.2f} s, finite-time spread {spread_fn:.2f} s "
        f"over {', '.join(sorted(ft, key=float))} m", _status(spread_fx < 0.25 * min(ft.values()),
                                                             spread_fx < spread_fn),
        "fixed-time bounds the on-surface time, but the reaching phase still grows", "compare_robust")
    td = rac["touchdown"] or {}
    t_att = _attitude_time(out / "runs" / "rac" / "timeseries.nc", 0.01)
    add(11, "RAC: relative altitude and attitude -> 0 within 1 s (Fig. 13)", "1 s",
        f"touchdown (z <= 1 cm) at {_f(td.get('time_s')):.2f} s, |eta_1 - eta_2| <= 0.01 rad "
        f"from {t_att:.2f} s", _status(_f(td.get("time_s")) <= 1.0 and t_att <= 1.0,
                                        _f(td.get("time_s")) <= 1.5),
        "robust RAC (observer gains raised, docs/claims.md)", "runs/rac")
    add(12, "touchdown error x = -0.21 m, y = -0.16 m (radius 0.26 m)", "0.26 m",
        f"x = {td.get('x', float('nan')):.3f}, y = {td.get('y', float('nan')):.3f}, "
        f"radius {td.get('radius', float('nan')):.3f} m", _status(td.get("radius", 9) <= 0.45),
        "one turbulence realisation; x, y are not controlled in RAC", "runs/rac")
    for (conv, k), s in mc.items():
        R = 0.4 if k == "D1" else 0.45
        within = s["touchdowns_within_m"].get(f"{R:g}", 0)
        how = ("shipped mc-* scenario: sigma on all six channels, std normalisation, robust RAC"
               if conv == "literal" else
               "force turbulence x 0.1, no torque turbulence, the paper's RAC law and gains")
        add(f"14-{k}-{conv}", f"Fig. 14 {k}: every touchdown within {R} m ({conv} turbulence)",
            f"{s['n_runs']} of {s['n_runs']}",
            f"{within} of {s['n_runs']} (max radius {_f(s['radius_max']):.3f} m)",
            _status(within == s["n_runs"], within >= 0.9 * s["n_runs"]),
            how + " (docs/montecarlo.md)", f"montecarlo/{conv}/{MC_STUDIES[k]}")
    add("landing", "full dual-phase mission lands (approach, hover, descent, touchdown)", "lands",
        f"{land['status']}, radius {((land['touchdown'] or {}).get('radius', float('nan'))):.3f} m",
        _status(bool(land["success"])), "robust mode, hover switch", "runs/landing")
    return claims


def render_claims(claims):
    lines = ["# Section 5 claims: the paper against this reproduction", "",
             "Generated by `shipland reproduce`; every number is read back from the result files.", "",
             "| # | claim | paper | ours | status | reason | source |", "|---|---|---|---|---|---|---|"]
    for c in claims:
        lines.append(f"| {c['id']} | {c['claim']} | {c['paper']} | {c['ours']} | **{c['status']}** | "
                     f"{c['reason']} | `{c['source']}` |")
    return "\n".join(lines) + "\n"


def figure_paths(out):
    """Every figure file reproduce writes (PNG and PDF), for tests."""
    out = Path(out)
    return [out / f"{stem}.{ext}" for stem in FIGS.values() for ext in ("png", "pdf")]


__all__ = ["reproduce", "Reproduction", "collect_claims", "render_claims", "figure_paths", "FIGS"]
