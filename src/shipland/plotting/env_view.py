"""The gym environment's picture (``ShipLandingEnv(render_mode="rgb_array")``): side and top
views of the helicopter over the deck, as an RGB array."""

import numpy as np


def render_rgb(x, sc, size=(480, 320)):
    """An RGB image (uint8, H x W x 3) of plant state x: side (x-z) and top (x-y) views of the
    helicopter (position and attitude) over the deck (position, roll/pitch/yaw)."""
    try:
        from matplotlib.backends.backend_agg import FigureCanvasAgg
        from matplotlib.figure import Figure
    except ImportError:
        raise ImportError("render_mode='rgb_array' needs matplotlib: pip install 'shipland[plot]'") from None
    from shipland.models.rotations import R_t, as_array

    fig = Figure(figsize=(size[0] / 80, size[1] / 80), dpi=80)
    canvas = FigureCanvasAgg(fig)
    R1 = as_array(R_t(tuple(float(v) for v in x[6:9])))
    R2 = as_array(R_t(tuple(float(v) for v in x[15:18])))
    xi1, xi2 = x[0:3], x[12:15]
    deck = np.array([[s * 1.5, q * 1.0, 0.0] for s, q in ((-1, -1), (1, -1), (1, 1), (-1, 1), (-1, -1))])
    deck = xi2 + deck @ R2.T
    body = xi1 + np.array([[-0.95, 0, 0], [0.45, 0, 0]]) @ R1.T
    rotor = xi1 + np.array([[-0.8, 0, 0.14], [0.8, 0, 0.14]]) @ R1.T
    for k, (i, j, name) in enumerate(((0, 2, "side: x-z [m]"), (0, 1, "top: x-y [m]"))):
        ax = fig.add_subplot(1, 2, k + 1)
        ax.plot(deck[:, i], deck[:, j], color="0.3", lw=2)
        ax.plot(body[:, i], body[:, j], color="C0", lw=3)
        ax.plot(rotor[:, i], rotor[:, j], color="C0", lw=1)
        ax.plot(xi1[i], xi1[j], "o", color="C0", ms=4)
        c = (xi1 + xi2) / 2
        half = max(2.5, 0.6 * float(np.abs(xi1 - xi2)[[i, j]].max()) + 1.0)
        ax.set_xlim(c[i] - half, c[i] + half)
        ax.set_ylim(c[j] - half, c[j] + half)
        ax.set_aspect("equal")
        ax.set_title(name, fontsize=9)
        ax.tick_params(labelsize=7)
    fig.tight_layout()
    canvas.draw()
    img = np.asarray(canvas.buffer_rgba())[:, :, :3].copy()
    return img
