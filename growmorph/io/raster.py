"""Raster output: animated GIFs (Pillow) and PNG filmstrips (matplotlib).

Frames are drawn by Pillow at ``supersample`` times the size and scaled
down by averaging, which antialiases the edges.
"""

import io

import numpy as np

from .. import options as _opt
from .._progress import Progress
from .atomic import check_target, write_bytes
from .svg_out import fit_morph

__all__ = ["MAX_SIZE", "filmstrip_png", "render_frames", "write_gif"]

#: Largest picture side in pixels.
MAX_SIZE = 8192


def _rgb(colour, name, allow_none=False):
    """An ``(r, g, b)`` tuple through the one colour check (:func:`growmorph.options.colour`)."""
    hex_ = _opt.colour(colour, name, allow_none)
    return None if hex_ is None else tuple(int(hex_[i:i + 2], 16) for i in (1, 3, 5))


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

    size = _opt.whole(size, "size", 1, MAX_SIZE)
    supersample = _opt.whole(supersample, "supersample", 1, 8)
    fill_rgb, bg = _rgb(fill, "fill"), _rgb(background, "background")
    line = _rgb(stroke, "stroke", allow_none=True)
    if not isinstance(frames, (int, np.integer)) or isinstance(frames, bool):
        frames = np.asarray(frames, dtype=np.float64)
    else:
        frames = _opt.whole(frames, "frames", 1)
    f = morph.frames(frames)
    k = supersample if antialias else 1
    fit = fit_morph(morph, size * k)
    images = []
    rings = morph.rings
    with Progress(len(f), "rendering", progress) as bar:
        for ring in f:
            img = Image.new("RGB", (size * k, size * k), bg)
            if len(rings) == 1:
                pts = [tuple(p) for p in fit(ring).tolist()]
                ImageDraw.Draw(img).polygon(pts, fill=fill_rgb, outline=line, width=max(1, k))
            else:
                _draw_rings(img, fit(ring), rings, fill_rgb, line, max(1, k))
            if k > 1:
                img = img.reduce(k)  # box filter: each pixel averages k x k samples
            images.append(img)
            bar.update()
            if on_frame is not None:
                on_frame(len(images), len(f))
    return images


def _draw_rings(img, frame, rings, fill, line, width):
    """Fill the rings of one frame by the even-odd rule, then outline them.

    Each ring is filled into its own mask and the masks are combined by
    exclusive or: a pixel is filled when an odd number of rings cover it,
    so holes stay open. Collapsed rings (less than a pixel of area) draw
    nothing, as in SVG.
    """
    from PIL import Image, ImageDraw

    from ..geometry import signed_area

    mask = np.zeros((img.size[1], img.size[0]), bool)
    drawn = []
    for lo, hi in rings:
        pts = frame[lo:hi]
        if abs(signed_area(pts)) < 0.5:
            continue
        xy = [tuple(p) for p in pts.tolist()]
        one = Image.new("1", img.size, 0)
        ImageDraw.Draw(one).polygon(xy, fill=1)
        mask ^= np.asarray(one, dtype=bool)
        drawn.append(xy)
    img.paste(fill, (0, 0, *img.size), Image.fromarray(mask.astype(np.uint8) * 255, "L"))
    if line is not None:
        draw = ImageDraw.Draw(img)
        for xy in drawn:
            draw.line(xy + xy[:1], fill=line, width=width)


def write_gif(morph, path, frames: int = 60, fps: float | None = None,
              duration: float = 2.0, size: int = 400, fill="#3a7bd5", stroke="#1d3d6b",
              background="white", loop: bool = True, antialias: bool = True,
              colours: int = 64, pingpong: bool = False, progress=None,
              on_frame=None, inputs=()):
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
    inputs : iterable of path-like
        Files the GIF must not overwrite (see :mod:`growmorph.io.atomic`).

    Returns
    -------
    pathlib.Path or str
        ``path`` (``"-"``: written to standard output).

    Raises
    ------
    InvalidOptionError
        An option out of range or a colour that is not one.
    WriteError
        ``path`` cannot be written.
    """
    frames = _opt.whole(frames, "frames", 2)
    colours = _opt.whole(colours, "colours", 2, 256)
    duration = _opt.number(duration, "duration", 0.0, above=True)
    if fps is not None:
        fps = _opt.number(fps, "fps", 0.0, above=True)
    check_target(path)  # a wrong name fails before the frames are drawn
    images = render_frames(morph, frames, size, fill, stroke, background, antialias,
                           progress=progress, on_frame=on_frame)
    if pingpong:
        images = images + images[-2:0:-1]
    rate = fps if fps else frames / duration
    ms = max(int(round(1000.0 / rate)), 20)  # browsers treat < 20 ms as slow
    pal = [im.convert("P", palette=1, colors=colours) for im in images]  # 1 = ADAPTIVE
    buf = io.BytesIO()
    pal[0].save(buf, format="GIF", save_all=True, append_images=pal[1:], duration=ms,
                loop=0 if loop else None, optimize=False, disposal=1)
    return write_bytes(buf.getvalue(), path, inputs)


def _rings_patch(frame, rings, **style):
    """A matplotlib patch of several rings, filled by the even-odd rule (holes open)."""
    from matplotlib.patches import PathPatch
    from matplotlib.path import Path as MplPath

    verts, codes = [], []
    for lo, hi in rings:
        r = frame[lo:hi]
        verts.extend([*r.tolist(), r[0].tolist()])
        codes.extend([MplPath.MOVETO] + [MplPath.LINETO] * (len(r) - 1) + [MplPath.CLOSEPOLY])
    return PathPatch(MplPath(verts, codes), **style)


def filmstrip_png(morph, path, n: int = 7, size: float = 1.6, fill: str = "#3a7bd5",
                  show_core: bool = True, mark_crossings: bool = True, title: str | None = None,
                  inputs=()):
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
    inputs : iterable of path-like
        Files the PNG must not overwrite (see :mod:`growmorph.io.atomic`).
    """
    n = _opt.whole(n, "n", 1, 100)
    size = _opt.number(size, "size", 0.0, 20.0, above=True)
    fill = _opt.colour(fill, "fill")
    check_target(path)
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.patches import Polygon as Patch

    from ..geometry import crossing_pairs
    from ..tolerance import bounding_box, scale_of

    frames = morph.frames(n)
    lo, hi = bounding_box(frames)
    pad = 0.05 * (hi - lo).max()
    fig, axes = plt.subplots(1, n, figsize=(size * n, size + (0.3 if title else 0)), dpi=100)
    axes = np.atleast_1d(axes)
    dec = morph.meta.get("decomposition")
    scale = scale_of(frames.reshape(-1, 2))
    rings = morph.rings
    for ax, f, t in zip(axes, frames, np.linspace(0, 1, n)):
        if len(rings) == 1:
            ax.add_patch(Patch(f, closed=True, facecolor=fill, edgecolor="#1d3d6b", lw=0.6))
        else:
            ax.add_patch(_rings_patch(f, rings, facecolor=fill, edgecolor="#1d3d6b", lw=0.6))
        if show_core and dec is not None:
            ax.add_patch(Patch(dec.core, closed=True, fill=False, edgecolor="#e0a000",
                               lw=0.8, ls="--"))
        if mark_crossings:  # within each ring
            for start, stop in rings:
                r = f[start:stop]
                pairs = crossing_pairs(r, scale) if len(r) >= 4 else np.empty((0, 2), int)
                for e in np.unique(pairs):
                    s = r[[e, (e + 1) % len(r)]]
                    ax.plot(s[:, 0], s[:, 1], color="red", lw=1.5)
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
        ax.set_aspect("equal")
        ax.set_axis_off()
        ax.set_title(f"t={t:.2f}", fontsize=7)
    if title:
        fig.suptitle(title, fontsize=8)
    buf = io.BytesIO()
    try:
        fig.savefig(buf, format="png", bbox_inches="tight")
    finally:
        plt.close(fig)
    return write_bytes(buf.getvalue(), path, inputs)
