"""Figures of the irregular-sea study (``shipland.experiments.sea_prediction``)."""

import numpy as np

from shipland.plotting.style import figure, save

_UNITS = (("heave", "m", 1.0), ("roll", "deg", 180.0 / np.pi), ("pitch", "deg", 180.0 / np.pi))


def plot_prediction_error(study, path, formats=("png", "pdf")):
    """rms forecast error of deck-spot heave, roll and pitch against horizon, one line per sea
    state (solid), with the signal rms (dashed: the error of forecasting zero)."""
    fig, axs = figure(1, 3, width=7.5, height=2.6)
    for j, (name, unit, f) in enumerate(_UNITS):
        ax = axs[0, j]
        for i, ss in enumerate(study.rms_error):
            c = f"C{i}"
            ax.plot(study.horizons, f * study.rms_error[ss][j], color=c, label=f"SS{ss}")
            ax.axhline(f * study.signal_rms[ss][j], color=c, ls="--", lw=0.8)
        ax.set_xlabel("horizon [s]")
        ax.set_ylabel(f"rms error, {name} [{unit}]")
        ax.set_xlim(0.0, study.horizons[-1])
        ax.set_ylim(bottom=0.0)
    axs[0, 0].legend(loc="upper left")
    s = study.settings
    axs[0, 1].set_title(f"AR({s.get('order')}) RLS, {1.0 / s.get('dt', 1.0):g} Hz, "
                        f"lambda {s.get('lam')}; dashed: signal rms")
    return save(fig, path, formats=formats, dpi=110)
