"""SimResult: what ``simulate`` returns. Plotting and reporting only read it."""

from dataclasses import dataclass

import numpy as np

from shipland.core import layout as L
from shipland.sim.realize import DRAW_NAMES

INFO_TEXT = {L.INFO_DISTANCE: "relative distance beyond envelope.max_distance"}


@dataclass(frozen=True)
class SimResult:
    """Results of a batch of runs (a single run is a batch of one).

    summaries : (n_runs, N_S) run summaries (``layout.S_*``).
    logs : (n_runs, n_rows, N_LOG) time series at the log rate (``layout.LOG_NAMES``);
        rows past ``n_logged[i]`` are unused (the run ended earlier).
    truth : (n_runs,) truth records (``sim.records.TRUTH_DTYPE``) the plant ran on.
    nominal : the nominal record (``NOMINAL_DTYPE``) every run's controller was given.
    draws : (n_runs, len(DRAW_NAMES)) each run's truth draws (``truth_draws``).
    controller_state, control_out : each run's controller state and output at its end.
    """

    scenario: object
    runs: np.ndarray
    root_seed: int
    summaries: np.ndarray
    logs: np.ndarray
    n_logged: np.ndarray
    truth: np.ndarray
    nominal: object
    draws: np.ndarray
    controller_state: np.ndarray
    control_out: np.ndarray

    @property
    def n_runs(self):
        return len(self.runs)

    def status(self, i=0):
        return L.STATUS_NAMES[int(self.summaries[i, L.S_STATUS])]

    def reason(self, i=0):
        """Why a run ended early, in words (empty for touchdown/completed/timeout)."""
        s, info = self.summaries[i, L.S_STATUS], self.summaries[i, L.S_INFO]
        t = self.summaries[i, L.S_T_END]
        if s == L.STATUS_DIVERGED:
            return f"non-finite state {L.X_NAMES[int(info)]} at t = {t:.3f} s"
        if s == L.STATUS_LEFT_ENVELOPE:
            what = INFO_TEXT.get(int(info)) or f"|{L.X_NAMES[int(info)]}| beyond envelope.max_tilt_deg"
            return f"{what} at t = {t:.3f} s"
        return ""

    def touchdown(self, i=0):
        """Touchdown record or None: time, relative x, y, radius, sink rate, relative attitude
        (to the landing spot), and the deck's roll, pitch [rad] and the spot's vertical
        velocity [m/s] (``deck_phi``, ``deck_theta``, ``deck_vz``)."""
        s = self.summaries[i]
        if s[L.S_STATUS] != L.STATUS_TOUCHDOWN:
            return None
        x, y = float(s[L.S_TD_X]), float(s[L.S_TD_Y])
        return {"time_s": float(s[L.S_TD_T]), "x": x, "y": y, "radius": float(np.hypot(x, y)),
                "vz": float(s[L.S_TD_VZ]), "phi": float(s[L.S_TD_PHI]),
                "theta": float(s[L.S_TD_THETA]), "psi": float(s[L.S_TD_PSI]),
                "deck_phi": float(s[L.S_TD_DECK_PHI]), "deck_theta": float(s[L.S_TD_DECK_THETA]),
                "deck_vz": float(s[L.S_TD_DECK_VZ])}

    def wait_time(self, i=0):
        """Time run i's controller held for a landing window [s] (``out.holding``; 0 with
        ``mission.timing = "ready"``)."""
        return float(self.summaries[i, L.S_WAIT])

    def success(self, i=0):
        """Touchdown within the success radius, sink rate and attitude limits."""
        td = self.touchdown(i)
        if td is None:
            return False
        m = self.scenario.mission
        return bool(td["radius"] <= m.success_radius and abs(td["vz"]) <= m.max_sink_rate
                    and max(abs(td["phi"]), abs(td["theta"]), abs(td["psi"]))
                    <= np.radians(m.max_attitude_deg))

    def truth_draws(self, i=0):
        """Run i's uncertainty draws, {name: value} (``sim.realize.DRAW_NAMES``)."""
        return {k: float(v) for k, v in zip(DRAW_NAMES, self.draws[i])}

    def series(self, name, i=0):
        """One logged channel of run i (valid rows only)."""
        return self.logs[i, :self.n_logged[i], L.LOG_NAMES.index(name)]

    def dataset(self):
        """The time series as an ``xarray.Dataset`` with dims (run, time); NaN after a run ends."""
        import xarray as xr

        n = self.logs.shape[1]
        dt_log = self.scenario.log_every * self.scenario.sim.dt
        time = np.arange(n) * dt_log
        data = self.logs.copy()
        for i, k in enumerate(self.n_logged):
            data[i, k:] = np.nan
        ds = xr.Dataset(coords={"run": self.runs, "time": time})
        for j, name in enumerate(L.LOG_NAMES):
            if name != "t":
                ds[name] = (("run", "time"), data[:, :, j])
        ds["status"] = ("run", [self.status(i) for i in range(self.n_runs)])
        for j, name in enumerate(L.SUMMARY_NAMES):
            ds[name] = ("run", self.summaries[:, j])
        ds.attrs.update(scenario=self.scenario.name, root_seed=self.root_seed,
                        scenario_toml=self.scenario.to_toml(), time_units="s")
        return ds
