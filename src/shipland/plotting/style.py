"""Shared figure style: clean publication look, PNG + PDF output. Plotting reads results only."""

from pathlib import Path

RC = {
    "figure.dpi": 110,
    "savefig.dpi": 200,
    "font.size": 9,
    "axes.titlesize": 9,
    "axes.labelsize": 9,
    "legend.fontsize": 8,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "lines.linewidth": 1.2,
    "axes.spines.top": False,
    "axes.spines.right": False,
}


def figure(nrows=1, ncols=1, width=7.0, height=None, **kw):
    """A matplotlib figure in the package style (Agg backend, no display needed)."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    plt.rcParams.update(RC)
    height = height or 2.2 * nrows + 0.4
    return plt.subplots(nrows, ncols, figsize=(width, height), squeeze=False, **kw)


def save(fig, path, formats=("png", "pdf")):
    """Write ``path`` with each suffix in ``formats`` (``path`` may carry any suffix)."""
    import matplotlib.pyplot as plt

    stem = Path(path).with_suffix("")
    stem.parent.mkdir(parents=True, exist_ok=True)
    fig.tight_layout()
    out = []
    for fmt in formats:
        p = stem.with_suffix("." + fmt)
        fig.savefig(p)
        out.append(p)
    plt.close(fig)
    return out
