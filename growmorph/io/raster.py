"""Raster output: animated GIFs (Pillow) and PNG filmstrips (matplotlib).

Frames are drawn by Pillow at ``supersample`` times the size and scaled
down by averaging, which antialiases the edges.
"""

from pathlib import Path

import numpy as np

from .._progress import Progress
from .svg_out import fit_morph

__all__ = ["filmstrip_png", "render_frames", "write_gif"]


def _rgb(colour):
    from PIL import ImageColor

    return ImageColor.getrgb(colour) if isinstance(colour, str) else tuple(colour)


def render_frames(morph, frames=60, size: int = 400, fill="#3a7bd5", stroke="#1d3d6b",
                  background="white", antialias: bool = True, supersample: int = 3,
                  progress=None, on_frame=None):
    """Draw frames of ``morph`` as RGB Pillow images of ``size`` x ``size`` pixels.

    Parameters
    ----------
    frames : int or (T,) array-like
        A number of frames at ``linspace(0, 1, n)`` or the times.
    progress : bool, optional
        Show a progress bar (default: when stderr is a terminal).
    on_frame : callable, optional
        Called as ``on_frame(done, total)`` after each frame; a GUI can show
        progress with it, and cancel by raising an exception from it.
    """
    from PIL import Image, ImageDraw

    f = morph.frames(frames)
    k = supersample if antialias else 1
    fit = fit_morph(morph, size * k)
    fill_rgb, bg = _rgb(fill), _rgb(background)
    line = _rgb(stroke) if stroke else None
    images = []
    with Progress(len(f), "rendering", progress) as bar:
        for ring in f:
            img = Image.new("RGB", (size * k, size * k), bg)
            pts = [tuple(p) for p in fit(ring).tolist()]
            ImageDraw.Draw(img).polygon(pts, fill=fill_rgb, outline=line, width=max(1, k))
            if k > 1:
                img = img.reduce(k)  # box filter: each pixel averages k x k samples
            images.append(img)
            bar.update()
            if on_frame is not None:
                on_frame(len(images), len(f))
    return images


def write_gif(morph, path, frames: int = 60, fps: float | None = None,
              duration: float = 2.0, size: int = 400, fill="#3a7bd5", stroke="#1d3d6b",
              background="white", loop: bool = True, antialias: bool = True,
              colours: int = 64, pingpong: bool = False, progress=None,
              on_frame=None) -> Path:
    """Write an animated GIF of ``morph``.

    Parameters
    ----------
    frames : int
        Number of frames (>= 2).
    fps : float, optional
        Frames per second; by default ``frames / duration``.
    duration : float
        Seconds for one pass when ``fps`` is not given.
    loop : bool
        Loop forever, or play once.
    colours : int
        Palette size (2..256).
    pingpong : bool
        Play forward then backward.
    on_frame : callable, optional
        See :func:`render_frames`; nothing is written if it raises.
    """
    if frames < 2:
        raise ValueError("frames: a GIF needs at least 2 frames")
    if not 2 <= colours <= 256:
        raise ValueError(f"colours: expected 2..256, got {colours}")
    images = render_frames(morph, frames, size, fill, stroke, background, antialias,
                           progress=progress, on_frame=on_frame)
    if pingpong:
        images = images + images[-2:0:-1]
    rate = fps if fps else frames / duration
    ms = max(int(round(1000.0 / rate)), 20)  # browsers treat < 20 ms as slow
    pal = [im.convert("P", palette=1, colors=colours) for im in images]  # 1 = ADAPTIVE
    path = Path(path)
    tmp = path.with_name(f".{path.name}.tmp")
    pal[0].save(tmp, format="GIF", save_all=True, append_images=pal[1:], duration=ms,
                loop=0 if loop else None, optimize=False, disposal=1)
    tmp.replace(path)
    return path


def filmstrip_png(morph, path, n: int = 7, size: float = 1.6, fill: str = "#3a7bd5",
                  show_core: bool = True, mark_crossings: bool = True, title: str | None = None):
    """Write ``n`` frames of ``morph`` side by side to a PNG file (matplotlib).

    Parameters
    ----------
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
    path = Path(path)
    fig.savefig(path, bbox_inches="tight")
    plt.close(fig)
    return path
