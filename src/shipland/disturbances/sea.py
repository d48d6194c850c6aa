"""Irregular sea for the spectral ship: wave spectra, sea-state table, random wave
components, encounter frequency, hull RAOs and the engine's Hermite knot table.

Setup-time numpy (the engine only reads the knot table, through :func:`hermite`). The
paper's sinusoidal ship (``shipland.models.ship``, Eq. 6, Table 2) is unchanged; this module
builds the alternative forcing: heave, roll and pitch of a frigate in a long-crested random
sea, from a wave spectrum through the hull's RAOs computed with Capytaine
(``scripts/hydro/frigate_raos.py``, data file ``shipland/data/frigate_rao.nc``).

Conventions (docs/seas.md):

* omega [rad/s] wave angular frequency, omega_e [rad/s] encounter frequency, t [s].
* Heading ``heading_deg`` = direction in which the waves TRAVEL, measured in the ship's
  horizontal plane from the bow (x_c) toward port (y_c): **180 deg = head seas**, 0 deg =
  following seas, 90 deg = beam seas from starboard (Capytaine's ``wave_direction``).
  Headings in (180, 360) use the mirror image of the port-starboard symmetric hull.
* Ship frame F_c of docs/frames.md: x bow, y port, z up; roll phi about x (> 0 lifts port),
  pitch theta about y (> 0 bow DOWN), both in rad. Motions are about the centre of gravity.
* Each response is a sum of cosines x(t) = sum_i amp_i cos(omega_e_i t + phase_i); complex
  amplitudes c_i = amp_i exp(i phase_i), so x(t) = Re(sum_i c_i exp(i omega_e_i t)).
"""

import functools
import importlib.resources
import math
from dataclasses import dataclass
from pathlib import Path

import numba
import numpy as np

from shipland.core.jit import INLINE, STEP

G = 9.81  #: gravity [m/s^2], the scenario default

#: sea-state code -> (Hs [m], Tp [s]): WMO sea-state code heights with the most probable
#: modal (peak) periods of the open-ocean North Atlantic table of Bales (1983) (Bales, Lee and
#: Voelker, "Standardized wave and wind environments for NATO operational areas",
#: DTNSRDC/SPD-0919-01, 1981). Hs is the mean of the code's height band (0-0.1, 0.1-0.5,
#: 0.5-1.25, 1.25-2.5, 2.5-4, 4-6, 6-9 m). The table gives no period for codes 0-1: Tp = 1.1 s
#: is the fully developed Pierson-Moskowitz value 5.0 sqrt(Hs) for Hs = 0.05 m (code 0 is a
#: flat sea, Hs = 0, whatever Tp).
SEA_STATE_TABLE = {
    0: (0.0, 1.1),
    1: (0.05, 1.1),
    2: (0.3, 7.5),
    3: (0.88, 7.5),
    4: (1.88, 8.8),
    5: (3.25, 9.7),
    6: (5.0, 12.4),
    7: (7.5, 15.0),
}

DOFS = ("surge", "sway", "heave", "roll", "pitch", "yaw")
HRP = (2, 3, 4)  #: indices of heave, roll, pitch in DOFS
#: variables the RAO file must hold, with their dimensions
RAO_VARIABLES = {
    "added_mass": ("omega", "dof", "dof_j"),
    "radiation_damping": ("omega", "dof", "dof_j"),
    "viscous_damping": ("dof", "dof_j"),
    "inertia_matrix": ("dof", "dof_j"),
    "hydrostatic_stiffness": ("dof", "dof_j"),
    "excitation_force_real": ("heading", "omega", "dof"),
    "excitation_force_imag": ("heading", "omega", "dof"),
    **{f"{d}_rao_amplitude": ("heading", "omega") for d in DOFS},
    **{f"{d}_rao_phase": ("heading", "omega") for d in DOFS},
}


def _check_hs_tp(Hs, Tp):
    if not (np.isfinite(Hs) and Hs >= 0.0):
        raise ValueError(f"Hs = {Hs!r} must be a finite significant wave height >= 0 [m]")
    if not (np.isfinite(Tp) and Tp > 0.0):
        raise ValueError(f"Tp = {Tp!r} must be a finite peak period > 0 [s]")


def sea_state(number):
    """(Hs [m], Tp [s]) of sea-state code ``number`` (0-7) from :data:`SEA_STATE_TABLE`."""
    if isinstance(number, bool) or not isinstance(number, (int, np.integer)) or int(number) not in SEA_STATE_TABLE:
        raise ValueError(f"sea_state = {number!r} must be an integer sea-state code 0-7")
    return SEA_STATE_TABLE[int(number)]


# ----------------------------------------------------------------------------- spectra
def bretschneider(omega, Hs, Tp):
    """Bretschneider / ITTC two-parameter spectrum S(omega) [m^2 s/rad] (Pierson-Moskowitz shape).

        S(omega) = (5/16) Hs^2 omega_p^4 omega^-5 exp(-(5/4) (omega_p/omega)^4),  omega_p = 2 pi/Tp

    (DNV-RP-C205 Sec. 3.5.5, "Pierson-Moskowitz spectrum" with Hs and Tp; the ITTC 1978
    two-parameter spectrum written with Tp). Its integral over (0, inf) is exactly Hs^2/16.
    omega [rad/s] (array or scalar), Hs [m] >= 0, Tp [s] > 0.
    """
    _check_hs_tp(Hs, Tp)
    w = np.asarray(omega, dtype=float)
    wp = 2.0 * np.pi / Tp
    out = np.zeros_like(w)
    pos = w > 0.0
    x = w[pos] / wp
    out[pos] = (Hs * Hs / 16.0) / wp * 5.0 * x**-5 * np.exp(-1.25 * x**-4)
    return out


def _jonswap_shape(x, gamma):
    """Un-normalised JONSWAP shape over x = omega/omega_p: 5 x^-5 exp(-1.25 x^-4) gamma^r."""
    x = np.asarray(x, dtype=float)
    out = np.zeros_like(x)
    pos = x > 0.0
    xp = x[pos]
    sigma = np.where(xp <= 1.0, 0.07, 0.09)
    r = np.exp(-((xp - 1.0) ** 2) / (2.0 * sigma**2))
    out[pos] = 5.0 * xp**-5 * np.exp(-1.25 * xp**-4) * gamma**r
    return out


@functools.lru_cache(maxsize=64)
def jonswap_normalisation(gamma):
    """Exact normalisation C(gamma) = 1 / int_0^inf 5 x^-5 exp(-1.25 x^-4) gamma^r(x) dx.

    Numerical quadrature (scipy.integrate.quad, split at the peak x = 1, relative tolerance
    1e-12), so that the JONSWAP spectrum integrates to Hs^2/16 exactly. The Goda/DNV
    approximation A_gamma = 1 - 0.287 ln(gamma) (DNV-RP-C205 Sec. 3.5.5) agrees within 0.3 %
    for gamma = 3.3 (0.6573 against the exact 0.6558); it is not used.
    """
    from scipy.integrate import quad

    def f(x):
        return float(_jonswap_shape(np.array([x]), gamma)[0])

    total = 0.0
    for a, b in ((0.0, 0.7), (0.7, 1.0), (1.0, 1.4), (1.4, 4.0), (4.0, np.inf)):
        val, _ = quad(f, a, b, epsabs=0.0, epsrel=1e-12, limit=200)
        total += val
    return 1.0 / total


def jonswap(omega, Hs, Tp, gamma=3.3):
    """JONSWAP spectrum S(omega) [m^2 s/rad] (DNV-RP-C205 Sec. 3.5.5).

        S(omega) = C(gamma) (5/16) Hs^2 omega_p^4 omega^-5 exp(-(5/4)(omega_p/omega)^4) gamma^r,
        r = exp(-(omega - omega_p)^2 / (2 sigma^2 omega_p^2)),  omega_p = 2 pi / Tp,
        sigma = 0.07 for omega <= omega_p, 0.09 above,

    with the exact numerical normalisation C(gamma) of :func:`jonswap_normalisation`
    (m0 = Hs^2/16 holds to quadrature accuracy; DNV's A_gamma = 1 - 0.287 ln(gamma) is the
    approximation of it). gamma = 1 is the Bretschneider spectrum. omega [rad/s], Hs [m] >= 0,
    Tp [s] > 0, 1 <= gamma <= 10 (DNV recommends 1-7; 3.3 is the JONSWAP mean).
    """
    _check_hs_tp(Hs, Tp)
    if not (np.isfinite(gamma) and 1.0 <= gamma <= 10.0):
        raise ValueError(f"gamma = {gamma!r} must be a JONSWAP peak-enhancement factor in [1, 10]")
    wp = 2.0 * np.pi / Tp
    w = np.asarray(omega, dtype=float)
    return (Hs * Hs / 16.0) / wp * jonswap_normalisation(float(gamma)) * _jonswap_shape(w / wp, gamma)


SPECTRA = ("jonswap", "bretschneider", "ittc")  #: names accepted by :func:`spectrum`


def spectrum(name, omega, Hs, Tp, gamma=3.3):
    """S(omega) [m^2 s/rad] of the named spectrum: "jonswap" (uses gamma), "bretschneider" or
    its synonym "ittc" (gamma ignored)."""
    key = str(name).lower()
    if key == "jonswap":
        return jonswap(omega, Hs, Tp, gamma)
    if key in ("bretschneider", "ittc"):
        return bretschneider(omega, Hs, Tp)
    raise ValueError(f"spectrum = {name!r} is not one of {', '.join(SPECTRA)}")


# ------------------------------------------------------------------- wave components
@dataclass(frozen=True)
class WaveComponents:
    """One realisation of a long-crested sea: component i has wave frequency omega[i] [rad/s],
    bin width d_omega[i] [rad/s], amplitude amplitude[i] = sqrt(2 S(omega_i) d_omega_i) [m]
    and random phase phase[i] [rad]; the elevation at the ship's origin (zero speed) is
    eta(t) = sum_i amplitude_i cos(omega_i t - phase_i) (a crest at t = phase_i / omega_i)."""

    omega: np.ndarray
    d_omega: np.ndarray
    amplitude: np.ndarray
    phase: np.ndarray
    Hs: float
    Tp: float
    spectrum: str
    gamma: float

    @property
    def variance(self):
        """Variance of the realised elevation sum_i a_i^2 / 2 [m^2] (Hs_est = 4 sqrt of it)."""
        return float(0.5 * np.sum(self.amplitude**2))


def wave_components(rng, Hs, Tp, *, spectrum_name="jonswap", gamma=3.3, n_components=128, band=(0.5, 5.0)):
    """Random wave components of one run (see :class:`WaveComponents`).

    The band [band[0] omega_p, band[1] omega_p] (default 0.5-5 omega_p; it holds all but
    ~0.2 % of the Pierson-Moskowitz variance and more of a JONSWAP one) is cut into
    ``n_components`` bins of equal width in log(omega) (finer where the long waves that move
    a ship are); each component's frequency is drawn uniformly inside its bin (a fresh
    jitter per run) and its amplitude is sqrt(2 S(omega_i) d_omega_i), its phase uniform in
    [0, 2 pi). With fixed, equally spaced frequencies the sum would repeat every
    2 pi / d_omega (a few hundred seconds); with jittered frequencies the components are
    incommensurate and the record never repeats, and the expected variance is still
    int S d omega over the band.

    ``rng`` is a numpy Generator (no global random state). n_components >= 8 (>= 64
    recommended; 128 is the default).
    """
    if not isinstance(rng, np.random.Generator):
        raise TypeError(f"rng must be a numpy.random.Generator, got {type(rng).__name__}")
    _check_hs_tp(Hs, Tp)
    if isinstance(n_components, bool) or not isinstance(n_components, (int, np.integer)) or n_components < 8:
        raise ValueError(f"n_components = {n_components!r} must be an integer >= 8 (>= 64 recommended)")
    lo, hi = float(band[0]), float(band[1])
    if not (0.0 < lo < hi and np.isfinite(hi)):
        raise ValueError(f"band = {band!r} must be (lo, hi) multiples of omega_p with 0 < lo < hi")
    spectrum(spectrum_name, 1.0, Hs, Tp, gamma)  # validates the name and gamma
    wp = 2.0 * np.pi / Tp
    edges = wp * np.geomspace(lo, hi, int(n_components) + 1)
    d_omega = np.diff(edges)
    omega = edges[:-1] + rng.random(int(n_components)) * d_omega
    phase = rng.uniform(0.0, 2.0 * np.pi, int(n_components))
    amplitude = np.sqrt(2.0 * spectrum(spectrum_name, omega, Hs, Tp, gamma) * d_omega)
    return WaveComponents(
        omega, d_omega, amplitude, phase, float(Hs), float(Tp), str(spectrum_name).lower(), float(gamma)
    )


def encounter_frequency(omega, speed, heading_deg, g=G):
    """Signed encounter frequency omega_e = omega - omega^2 U cos(beta) / g [rad/s] (deep water).

    omega [rad/s], speed U [m/s] along the bow, heading beta [deg] (180 = head seas, so
    cos(beta) < 0 raises omega_e; 0 = following seas). In following and quartering seas
    (cos(beta) > 0) omega_e falls to 0 at omega = g / (U cos beta) and is negative beyond:
    the ship overtakes those waves, which then pass it from bow to stern. The mapping is
    not monotonic there (maximum g / (4 U cos beta) at omega = g / (2 U cos beta)), so several
    wave frequencies give the same |omega_e|. :func:`spectral_ship` keeps each component in
    the time domain at |omega_e| with its phase sign flipped, which is exact
    (cos(-w t + p) = cos(w t - p)), so no spectrum in omega_e needs to be formed.
    """
    w = np.asarray(omega, dtype=float)
    return w - w * w * speed * math.cos(math.radians(heading_deg)) / g


def encounter_spectrum(omega, S, speed, heading_deg, g=G):
    """(omega_e, S_e) with S_e(omega_e) |d omega_e| = S(omega) d omega, i.e.
    S_e = S / |d omega_e / d omega|, d omega_e / d omega = 1 - 2 omega U cos(beta) / g.

    Only meaningful where the mapping is monotonic (all omega for cos(beta) <= 0; omega below
    g / (2 U cos beta) otherwise). omega [rad/s], S [m^2 s/rad]."""
    w = np.asarray(omega, dtype=float)
    jac = 1.0 - 2.0 * w * speed * math.cos(math.radians(heading_deg)) / g
    return encounter_frequency(w, speed, heading_deg, g), np.asarray(S) / np.abs(jac)


# ------------------------------------------------------------------------- RAO table
class RaoTable:
    """Hydrodynamic data of the hull, read by :func:`load_rao`.

    Attributes: omega (n_w,) [rad/s]; heading_deg (n_h,) in [0, 180]; M, C, Bv (6, 6) rigid
    inertia, hydrostatic stiffness and added viscous damping about the CG; A, Bp (n_w, 6, 6)
    added mass and radiation damping; X (n_h, n_w, 6) complex excitation per metre of wave
    amplitude (Capytaine phase convention); rao (n_h, n_w, 6) the stored zero-speed RAOs
    (Capytaine convention, x(t) = Re(rao A exp(-i omega t))); attrs (the file's attributes).
    """

    def __init__(self, omega, heading_deg, M, C, Bv, A, Bp, X, rao, attrs, path=None):
        from scipy.interpolate import CubicSpline

        self.omega = np.asarray(omega, float)
        self.heading_deg = np.asarray(heading_deg, float)
        self.M, self.C, self.Bv = (np.asarray(a, float) for a in (M, C, Bv))
        self.A, self.Bp = np.asarray(A, float), np.asarray(Bp, float)
        self.X, self.rao = np.asarray(X, complex), np.asarray(rao, complex)
        self.attrs = dict(attrs)
        self.path = path
        # cubic splines in omega (coefficients are smooth; interpolating them, not the
        # resonant RAO amplitude, resolves the narrow roll peak between table frequencies)
        self._A = CubicSpline(self.omega, self.A, axis=0)
        self._B = CubicSpline(self.omega, self.Bp, axis=0)
        self._X = CubicSpline(self.omega, self.X, axis=1)
        self._X_at = {}  # heading -> (spline of X at that heading, sign): a run's sea needs one

    def impedance(self, omega_e):
        """Z(omega_e) = -omega_e^2 (M + A) - i omega_e (Bp + Bv) + C, shape (n, 6, 6).

        A and Bp are evaluated at |omega_e| (they are even in frequency), clamped to the table
        range; below the lowest table frequency Bp is scaled by |omega_e| / omega_min (radiation
        damping vanishes at zero frequency) and A held. Negative omega_e gives conj(Z(|omega_e|)).
        """
        we = np.asarray(omega_e, float)
        aw = np.clip(np.abs(we), self.omega[0], self.omega[-1])
        A = self._A(aw)
        Bp = self._B(aw) * np.minimum(1.0, np.abs(we) / self.omega[0])[:, None, None]
        w = we[:, None, None]
        return -w * w * (self.M + A) - 1j * w * (Bp + self.Bv) + self.C

    def excitation(self, omega, heading_deg):
        """Excitation X(omega, beta) (n, 6) complex per metre of wave amplitude, linear in
        heading and cubic in omega. Headings in (180, 360) mirror the hull (sway, roll, yaw
        negated). Zero above the highest table frequency (short waves do not move the hull:
        |RAO| there is below 1 % for heave and pitch); held at the lowest below it."""
        w = np.asarray(omega, float)
        key = float(heading_deg) % 360.0
        if key not in self._X_at:
            from scipy.interpolate import CubicSpline

            b = key
            sign = np.ones(6)
            if b > 180.0:
                b = 360.0 - b
                sign[[1, 3, 5]] = -1.0
            h = self.heading_deg
            j = int(np.clip(np.searchsorted(h, b, side="right") - 1, 0, len(h) - 2))
            f = (b - h[j]) / (h[j + 1] - h[j])
            # splines are linear in their data: the spline of the heading-interpolated X is
            # the heading interpolation of the splines
            self._X_at[key] = (CubicSpline(self.omega, (1.0 - f) * self.X[j] + f * self.X[j + 1], axis=0), sign)
        spline, sign = self._X_at[key]
        X = spline(np.clip(w, self.omega[0], self.omega[-1]))  # (n, 6)
        X[w > self.omega[-1]] = 0.0
        return X * sign

    def transfer(self, omega, heading_deg, omega_e=None, omega_e_min=0.05):
        """Complex RAOs H (n, 6) per metre of wave amplitude, Capytaine convention, for wave
        frequencies ``omega`` [rad/s] met at encounter frequencies ``omega_e`` [rad/s] (signed;
        default omega, zero speed): H = Z(omega_e)^-1 X(omega, beta).

        The excitation belongs to the wave (its length), the ship's dynamic response to the
        encounter frequency: zero-speed BEM data with the encounter-frequency correction
        (no speed terms in A, B, X). Components with |omega_e| < omega_e_min get H = 0 (the
        quasi-static surf-riding limit, for which the free surge/sway/yaw are singular).
        At zero speed and on the table's frequencies H equals the stored RAOs.
        """
        w = np.asarray(omega, float)
        we = w if omega_e is None else np.asarray(omega_e, float)
        H = np.zeros((w.size, 6), complex)
        ok = np.abs(we) >= omega_e_min
        if np.any(ok):
            H[ok] = np.linalg.solve(self.impedance(we[ok]), self.excitation(w[ok], heading_deg)[..., None])[..., 0]
        return H


def _packaged_rao_path():
    return Path(str(importlib.resources.files("shipland.data") / "frigate_rao.nc"))


def load_rao(rao_file=None):
    """Read the hull data file (default: the packaged frigate, ``shipland/data/frigate_rao.nc``)
    into a :class:`RaoTable`. Raises ValueError naming ``rao_file`` when it is missing,
    unreadable, or lacks a variable / has the wrong dimensions or units."""
    import xarray as xr

    path = _packaged_rao_path() if rao_file is None else Path(rao_file)
    if not path.is_file():
        raise ValueError(f"rao_file = {str(path)!r}: no such file")
    try:
        with xr.open_dataset(path, engine="netcdf4") as ds:
            ds = ds.load()
    except Exception as e:  # netCDF4/HDF5 raise OSError, RuntimeError, ValueError...
        raise ValueError(f"rao_file = {str(path)!r}: not a readable netCDF RAO file ({e})") from None
    for name, dims in RAO_VARIABLES.items():
        if name not in ds:
            raise ValueError(f"rao_file = {str(path)!r}: missing variable {name!r}")
        if ds[name].dims != dims:
            raise ValueError(
                f"rao_file = {str(path)!r}: variable {name!r} has dimensions {ds[name].dims}, expected {dims}"
            )
    if ds.omega.attrs.get("units") != "rad s-1" or ds.heading.attrs.get("units") != "degree":
        raise ValueError(f"rao_file = {str(path)!r}: omega must be in 'rad s-1' and heading in 'degree'")
    if list(ds.dof.values) != list(DOFS):
        raise ValueError(f"rao_file = {str(path)!r}: dof must be {DOFS}")
    omega, heading = ds.omega.values, ds.heading.values
    if (
        omega.size < 4
        or np.any(np.diff(omega) <= 0)
        or heading.size < 2
        or np.any(np.diff(heading) <= 0)
        or heading[0] != 0.0
        or heading[-1] != 180.0
    ):
        raise ValueError(
            f"rao_file = {str(path)!r}: omega must increase (>= 4 values) and heading must increase from 0 to 180 deg"
        )
    X = ds.excitation_force_real.values + 1j * ds.excitation_force_imag.values
    rao = np.stack([ds[f"{d}_rao_amplitude"].values * np.exp(1j * ds[f"{d}_rao_phase"].values) for d in DOFS], axis=-1)
    arrays = [
        ds[v].values
        for v in ("inertia_matrix", "hydrostatic_stiffness", "viscous_damping", "added_mass", "radiation_damping")
    ]
    if not all(np.all(np.isfinite(a)) for a in arrays + [X, rao]):
        raise ValueError(f"rao_file = {str(path)!r}: non-finite values")
    return RaoTable(omega, heading, *arrays[:3], arrays[3], arrays[4], X, rao, ds.attrs, path)


@functools.lru_cache(maxsize=1)
def default_rao():
    """The packaged frigate :class:`RaoTable` (read once)."""
    return load_rao()


@functools.lru_cache(maxsize=8)
def _cached_rao(path, mtime_ns, size):
    return load_rao(path)


def rao_table(rao_file=""):
    """The :class:`RaoTable` of a scenario's ``ship.spectral.rao_file`` ("" or None: the
    packaged frigate), read once per file version (path, modification time, size)."""
    if not rao_file:
        return default_rao()
    path = Path(rao_file)
    if not path.is_file():
        raise ValueError(f"rao_file = {str(path)!r}: no such file")
    st = path.stat()
    return _cached_rao(str(path.resolve()), st.st_mtime_ns, st.st_size)


# ------------------------------------------------------------------------- ship motion
@dataclass(frozen=True)
class ShipMotion:
    """Deterministic wave-frequency motion of one run.

    Six DOFs (surge, sway, heave [m]; roll, pitch, yaw [rad]) about the CG (or a deck spot,
    see :meth:`deck_spot`), each x_k(t) = Re(sum_i c[k, i] exp(i omega_e[i] t)) =
    sum_i amplitude[k, i] cos(omega_e[i] t + phase[k, i]); t [s] from the start of the run.
    ``waves`` is the wave realisation, ``wave_c`` the complex amplitudes of the elevation at
    the ship's origin in the same form, ``speed`` [m/s], ``heading_deg`` [deg].
    """

    omega_e: np.ndarray
    c: np.ndarray
    wave_c: np.ndarray
    waves: WaveComponents
    speed: float
    heading_deg: float

    @property
    def amplitude(self):
        """(6, n) amplitudes [m or rad]."""
        return np.abs(self.c)

    @property
    def phase(self):
        """(6, n) phases [rad] (x = amplitude cos(omega_e t + phase))."""
        return np.angle(self.c)

    def variance(self, dofs=HRP):
        """Variances sum_i |c_i|^2 / 2 of the listed DOFs (indices into DOFS) [m^2 or rad^2]."""
        return 0.5 * np.sum(np.abs(self.c[list(dofs)]) ** 2, axis=1)

    def _series(self, c, t, derivs, chunk=128):
        """sum over components for each complex row of c (m, n) at times t, for each
        derivative order in derivs: array (len(derivs), m, len(t)). Chunked in time, so the
        memory is O(n + len(t)); chunks of 128 times keep each product below the size at
        which OpenBLAS wakes its threads (for a few ms, on a busy machine, per product; the
        numbers do not depend on the chunk)."""
        t = np.atleast_1d(np.asarray(t, dtype=float))
        out = np.empty((len(derivs), c.shape[0], t.size))
        iw = 1j * self.omega_e
        coefs = [c * iw**k for k in derivs]
        for s in range(0, t.size, chunk):
            e = np.exp(1j * np.multiply.outer(t[s : s + chunk], self.omega_e))  # (m_t, n)
            for j, cc in enumerate(coefs):
                out[j, :, s : s + chunk] = (e @ cc.T).real.T
        return out

    def motion(self, t, deriv=0, dofs=HRP):
        """Displacement (deriv 0), velocity (1), acceleration (2) or jerk (3) of the listed
        DOFs at times t [s]: array (len(dofs), len(t)) [m, rad and their time derivatives]."""
        if deriv not in (0, 1, 2, 3):
            raise ValueError(f"deriv = {deriv!r} must be 0, 1, 2 or 3")
        return self._series(self.c[list(dofs)], t, (deriv,))[0]

    def derivatives(self, t, derivs=(0, 1), dofs=HRP):
        """:meth:`motion` for each order in ``derivs`` at once (the exponentials computed
        once): array (len(derivs), len(dofs), len(t)), the same numbers."""
        if any(d not in (0, 1, 2, 3) for d in derivs):
            raise ValueError(f"derivs = {derivs!r} must be orders 0, 1, 2 or 3")
        return self._series(self.c[list(dofs)], t, tuple(derivs))

    def elevation(self, t):
        """Wave elevation at the ship's origin (encounter time) [m] at times t [s]."""
        return self._series(self.wave_c[None, :], t, (0,))[0, 0]

    def initial_conditions(self):
        """(x0, v0): heave [m], roll, pitch [rad] and their rates [m/s, rad/s] at t = 0,
        consistent with the forcing (no secular drift when the accelerations are integrated)."""
        c = self.c[list(HRP)]
        return c.sum(axis=1).real, (c * 1j * self.omega_e).sum(axis=1).real

    def knot_table(self, duration, knot_dt=0.01, margin=1.0):
        """Knot table for the engine: (n_knots, 6) = [acc_heave, acc_roll, acc_pitch,
        jerk_heave, jerk_roll, jerk_pitch] [m/s^2, rad/s^2, m/s^3, rad/s^3] at t_k = k knot_dt,
        k = 0 .. ceil((duration + margin) / knot_dt), evaluated with :func:`hermite`."""
        if not (np.isfinite(duration) and duration >= 0.0):
            raise ValueError(f"duration = {duration!r} must be >= 0 [s]")
        if not (np.isfinite(knot_dt) and knot_dt > 0.0):
            raise ValueError(f"knot_dt = {knot_dt!r} must be > 0 [s]")
        if not (np.isfinite(margin) and margin >= 0.0):
            raise ValueError(f"margin = {margin!r} must be >= 0 [s]")
        out = np.empty((knot_rows(duration, knot_dt, margin), 6))
        coef = self.knot_coefficients()
        _knots(coef[0], coef[1:4], coef[4:7], float(knot_dt), out)
        return out

    def knot_coefficients(self):
        """(7, n) rows [omega_e, Re c (heave, roll, pitch), Im c (same)]: what
        :func:`knot_block` needs to compute the knot table (the engine fills it as a run
        advances)."""
        c = self.c[list(HRP)]
        return np.ascontiguousarray(np.vstack([self.omega_e[None, :], c.real, c.imag]), dtype=float)

    def deck_spot(self, lever_arm):
        """Motion of a deck point r = (x_s, y_s, z_s) [m] from the CG in the ship body frame
        (x bow, y port, z up), small angles: translation xi + alpha x r with alpha = (roll,
        pitch, yaw), i.e.

            surge_s = surge + z_s pitch - y_s yaw
            sway_s  = sway  - z_s roll  + x_s yaw
            heave_s = heave + y_s roll  - x_s pitch

        (pitch > 0 is bow down, docs/frames.md: a spot aft of the CG, x_s < 0, rises).
        Rotations are unchanged. Returns a new ShipMotion."""
        x, y, z = (float(v) for v in lever_arm)
        c = self.c.copy()
        c[0] = self.c[0] + z * self.c[4] - y * self.c[5]
        c[1] = self.c[1] - z * self.c[3] + x * self.c[5]
        c[2] = self.c[2] + y * self.c[3] - x * self.c[4]
        return ShipMotion(self.omega_e, c, self.wave_c, self.waves, self.speed, self.heading_deg)


KNOT_BLOCK = 256  # knots between exact restarts of the rotation recurrence


def knot_rows(duration, knot_dt=0.01, margin=1.0):
    """Rows of the knot table of a run of ``duration`` s: t_k = k knot_dt for k = 0 ..
    ceil((duration + margin) / knot_dt) (at least 2)."""
    return max(int(math.ceil((duration + margin) / knot_dt - 1e-9)) + 1, 2)


@numba.njit(**STEP)
def knot_block(omega, c_re, c_im, knot_dt, out, k0):
    """Rows k0 .. k0 + KNOT_BLOCK - 1 (at most the table's end) of the knot table of
    :meth:`ShipMotion.knot_table`, compiled (no BLAS, no GIL): out[k, j] = Re(sum_i c_ji
    (i w_i)^2 z_ik) = -sum_i w_i^2 Re(c_ji z_ik) (accelerations) and out[k, 3 + j] = sum_i
    w_i^3 Im(c_ji z_ik) (jerks), z_ik = exp(i w_i k knot_dt), advanced by the rotation
    z <- z exp(i w_i knot_dt) from an exact start at k0 (round-off stays below 1e-13 of the
    amplitudes). k0 is a multiple of KNOT_BLOCK: the whole table and one filled block by
    block as a run needs it (the engine's lazy table) are the same numbers, bit for bit.
    O(n_components x KNOT_BLOCK) time."""
    k1 = min(k0 + KNOT_BLOCK, out.shape[0])
    for k in range(k0, k1):
        for j in range(6):
            out[k, j] = 0.0
    for i in range(omega.shape[0]):
        w = omega[i]
        w2 = w * w
        w3 = w2 * w
        cr, si = math.cos(w * knot_dt), math.sin(w * knot_dt)
        zr, zi = math.cos(w * k0 * knot_dt), math.sin(w * k0 * knot_dt)
        for k in range(k0, k1):
            for j in range(3):
                a = c_re[j, i] * zr - c_im[j, i] * zi
                b = c_re[j, i] * zi + c_im[j, i] * zr
                out[k, j] -= w2 * a
                out[k, 3 + j] += w3 * b
            zr, zi = zr * cr - zi * si, zr * si + zi * cr


@numba.njit(**STEP)
def _knots(omega, c_re, c_im, knot_dt, out):
    """The whole knot table of :meth:`ShipMotion.knot_table`, block by block
    (:func:`knot_block`)."""
    for k0 in range(0, out.shape[0], KNOT_BLOCK):
        knot_block(omega, c_re, c_im, knot_dt, out, k0)


def spectral_ship(
    rng,
    *,
    sea_state_code=5,
    Hs=None,
    Tp=None,
    spectrum_name="jonswap",
    gamma=3.3,
    n_components=128,
    speed=7.7,
    heading_deg=150.0,
    band=(0.5, 5.0),
    rao=None,
    omega_e_min=0.05,
    g=G,
):
    """The deterministic component set of one run of the spectral ship.

    rng: numpy Generator (frequency jitter and phases). Hs [m] and Tp [s] default to
    sea_state_code's row of :data:`SEA_STATE_TABLE`. spectrum_name "jonswap" (gamma) or
    "bretschneider"/"ittc". n_components >= 8. speed U [m/s] >= 0 along the bow (default
    7.7 m/s = 15 kn, a typical recovery speed); heading_deg [deg] (180 = head seas; default
    150 = bow seas 30 deg off the starboard bow, since exact head seas give no roll on a
    symmetric hull). rao: a RaoTable (default the packaged frigate). omega_e_min [rad/s]:
    components met slower than this are dropped (see RaoTable.transfer).

    Each wave component (omega_i, a_i, eps_i) gives the elevation at the moving ship
    Re(a_i e^{i eps_i} e^{-i omega_e_i t}); the motion is Re(H_i a_i e^{i eps_i} e^{-i omega_e_i t})
    with H = Z(omega_e)^-1 X(omega, beta) (Capytaine's e^{-i omega t} convention). This module
    writes Re(c e^{+i |omega_e| t}): c = conj(H a e^{i eps}) for omega_e > 0 and
    c = H a e^{i eps} for omega_e < 0 (the phase sign flip), at frequency |omega_e|.
    """
    if Hs is None or Tp is None:
        hs0, tp0 = sea_state(sea_state_code)
        Hs = hs0 if Hs is None else Hs
        Tp = tp0 if Tp is None else Tp
    if not (np.isfinite(speed) and speed >= 0.0):
        raise ValueError(f"speed = {speed!r} must be >= 0 [m/s]")
    if not np.isfinite(heading_deg):
        raise ValueError(f"heading_deg = {heading_deg!r} must be finite [deg]")
    waves = wave_components(rng, Hs, Tp, spectrum_name=spectrum_name, gamma=gamma, n_components=n_components, band=band)
    table = default_rao() if rao is None else rao
    we = encounter_frequency(waves.omega, speed, heading_deg, g)
    H = table.transfer(waves.omega, heading_deg, we, omega_e_min)  # (n, 6)
    w_c = waves.amplitude * np.exp(1j * waves.phase)  # Capytaine-convention wave phasor
    resp = (H * w_c[:, None]).T  # (6, n)
    neg = we < 0.0
    c = np.where(neg, resp, np.conj(resp))
    wave_c = np.where(neg, w_c, np.conj(w_c))
    return ShipMotion(np.abs(we), c, wave_c, waves, float(speed), float(heading_deg))


# ------------------------------------------------------------------ Hermite evaluator
#: knot spacing of the engine's table [s] (50 Hz: Hermite error ~1e-8 of the peak
#: acceleration; the integrated ship drifts from the analytic sum by ~1e-9 of its rms per
#: second, the knots' (omega h)^4 error; memory 48 bytes x 50 Hz x duration)
KNOT_DT = 0.02


def _hermite(table, knot_dt, t):
    """(acc_heave, acc_roll, acc_pitch) at time t [s] from a :meth:`ShipMotion.knot_table`
    by cubic Hermite interpolation of the accelerations with the jerks as slopes.

    Scalar code, no allocation (usable inside the compiled engine). Outside
    [0, (n_knots - 1) knot_dt] the end interval's cubic is extrapolated.
    """
    n = table.shape[0]
    s = t / knot_dt
    k = int(math.floor(s))
    if k < 0:
        k = 0
    elif k > n - 2:
        k = n - 2
    u = s - k
    u2 = u * u
    u3 = u2 * u
    h00 = 2.0 * u3 - 3.0 * u2 + 1.0
    h10 = (u3 - 2.0 * u2 + u) * knot_dt
    h01 = -2.0 * u3 + 3.0 * u2
    h11 = (u3 - u2) * knot_dt
    a0 = h00 * table[k, 0] + h10 * table[k, 3] + h01 * table[k + 1, 0] + h11 * table[k + 1, 3]
    a1 = h00 * table[k, 1] + h10 * table[k, 4] + h01 * table[k + 1, 1] + h11 * table[k + 1, 4]
    a2 = h00 * table[k, 2] + h10 * table[k, 5] + h01 * table[k + 1, 2] + h11 * table[k + 1, 5]
    return a0, a1, a2


#: compiled without numba's runtime (nothing allocates); ``hermite_inline``: the same source
#: inlined into the engine's step (three stage times per step)
hermite = numba.njit(**STEP)(_hermite)
hermite_inline = numba.njit(**INLINE)(_hermite)


@numba.njit(**STEP)
def hermite_many(table, knot_dt, t, out):
    """:func:`hermite` at each t[j], written into out[j, :3] (out: (len(t), 3))."""
    for j in range(t.shape[0]):
        a = hermite(table, knot_dt, t[j])
        out[j, 0] = a[0]
        out[j, 1] = a[1]
        out[j, 2] = a[2]
    return out
