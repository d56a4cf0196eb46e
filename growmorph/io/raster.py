"""Raster output: PNG filmstrips of a morph (matplotlib, no screen needed)."""

import numpy as np

__all__ = ["filmstrip_png"]


def filmstrip_png(morph, path, n: int = 7, size: float = 1.6, fill: str = "#3a7bd5",
                  show_core: bool = True, mark_crossings: bool = True, title: str | None = None):
    """Write ``n`` frames of ``morph`` side by side to a PNG file.

    Parameters
    ----------
    morph : Morph
    path : str or path-like
    n : int
        Number of frames, at ``linspace(0, 1, n)``.
    size : float
        Height of a cell in inches (100 dpi).
    show_core : bool
        Outline the core (core-increment morphs) in every cell.
    mark_crossings : bool
        Draw the edges of proper crossings in red.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon as Patch

    from ..geometry import _crossing_pairs
    from ..tolerance import scale_of

    frames = morph.frames(n)
    lo = frames.reshape(-1, 2).min(axis=0)
    hi = frames.reshape(-1, 2).max(axis=0)
    pad = 0.05 * (hi - lo).max()
    fig, axes = plt.subplots(1, n, figsize=(size * n, size + (0.3 if title else 0)), dpi=100)
    axes = np.atleast_1d(axes)
    dec = morph.meta.get("decomposition")
    scale = scale_of(frames.reshape(-1, 2))
    for ax, f, t in zip(axes, frames, np.linspace(0, 1, n)):
        ax.add_patch(Patch(f, closed=True, facecolor=fill, edgecolor="#1d3d6b", lw=0.6))
        if show_core and dec is not None:
            ax.add_patch(Patch(dec.core, closed=True, fill=False, edgecolor="#e0a000",
                               lw=0.8, ls="--"))
        if mark_crossings:
            pairs = _crossing_pairs(f, scale)
            for e in np.unique(pairs):
                s = f[[e, (e + 1) % len(f)]]
                ax.plot(s[:, 0], s[:, 1], color="red", lw=1.5)
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
        ax.set_aspect("equal")
        ax.set_axis_off()
        ax.set_title(f"t={t:.2f}", fontsize=7)
    if title:
        fig.suptitle(title, fontsize=8)
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)
