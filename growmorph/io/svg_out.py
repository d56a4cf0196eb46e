"""SVG output: static pictures, the decomposition in colour, and SMIL animations.

Coordinates are fitted into a ``size`` x ``size`` viewBox (y flipped to
SVG's y-down) and written with ``precision`` decimals, so files stay small
whatever units the shapes came in.
"""

import numpy as np

from .. import morphs as _morphs
from .. import options as _opt
from ..tolerance import bounding_box
from .atomic import write_text

__all__ = ["Fit", "animated_svg", "decomposition_svg", "filmstrip_svg", "fit_morph",
           "path_data", "rings_path_data", "static_svg", "write_text"]

#: Most decimals of SVG coordinates (in pixels: far below what anyone sees).
MAX_PRECISION = 12
#: Colours of the decomposition: core, vanishing parts, growing parts.
COLOURS = {"core": "#f2b134", "vanish": "#e4572e", "grow": "#4f9d69"}


class Fit:
    """Maps y-up shape coordinates into a y-down viewBox of ``size`` pixels with a margin."""

    def __init__(self, points, size: float = 400, margin: float = 0.05):
        lo, hi = bounding_box(points)
        span = float((hi - lo).max()) or 1.0
        self.size = float(size)
        self.scale = size * (1 - 2 * margin) / span
        # centre the drawing in the square
        self.offset = np.array([size / 2, size / 2]) - self.scale * (lo + hi) / 2 * [1, -1]

    def __call__(self, points) -> np.ndarray:
        p = np.asarray(points, dtype=np.float64)
        return p * [self.scale, -self.scale] + self.offset


def fit_morph(morph, size: float = 400, margin: float = 0.05) -> Fit:
    """One :class:`Fit` for every frame of a morph: the extent of 65 frames.

    SVG, GIF and PNG output all use it, so a frame is drawn in the same place
    at the same scale by each of them.
    """
    return Fit(morph.frames(65), size, margin)


def _numbers(values, precision: int) -> np.ndarray:
    """Compact decimal strings: fixed precision, trailing zeros and '-0' dropped."""
    v = np.round(np.asarray(values, dtype=np.float64), precision) + 0.0  # -0.0 -> 0.0
    s = np.char.mod(f"%.{precision}f", v)
    if precision > 0:
        s = np.char.rstrip(np.char.rstrip(s, "0"), ".")
    return np.where(s == "-0", "0", s)


def path_data(ring, precision: int = 2) -> str:
    """Path data ``Mx yLx y x y ... Z`` of one ring given in viewBox coordinates.

    Every ring with the same vertex count gets the same command structure,
    which SMIL needs to interpolate between values.
    """
    s = _numbers(ring, precision)
    pairs = np.char.add(np.char.add(s[:, 0], " "), s[:, 1])
    return "M" + pairs[0] + "L" + " ".join(pairs[1:].tolist()) + "Z"


def rings_path_data(frame, rings, precision: int = 2) -> str:
    """Path data of a frame of several rings: one closed subpath ``M...Z`` per ring.

    ``rings`` are ``(start, stop)`` slices (:attr:`growmorph.Morph.rings`);
    every frame of a morph gets the same commands, so SMIL interpolates
    them. A collapsed ring (all its vertices on one point) draws nothing.
    Fill it with ``fill-rule="evenodd"``.
    """
    return "".join(path_data(frame[lo:hi], precision) for lo, hi in rings)


def _svg(size, body, background=None) -> str:
    bg = f'<rect width="100%" height="100%" fill="{background}"/>' if background else ""
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{size:g}" height="{size:g}" '
            f'viewBox="0 0 {size:g} {size:g}">{bg}{body}</svg>\n')


def static_svg(rings, size: float = 400, fill="#3a7bd5", stroke="#1d3d6b",
               stroke_width: float = 1.0, opacity: float = 1.0, precision: int | None = None,
               background=None, fit: bool = True) -> str:
    """An SVG of one or more rings (y-up), each filled (``fill`` may be a list).

    With ``fit`` the drawing is scaled into a ``size`` pixel square
    (``precision`` 2 decimals by default); without, coordinates are kept as
    they are (y negated; ``precision`` 6 by default), so shapes written one
    per file keep their mutual position when read back.
    """
    size = _opt.number(size, "size", 0.0, above=True)
    if precision is not None:
        precision = _opt.whole(precision, "precision", 0, MAX_PRECISION)
    fill = ([_opt.colour(f, "fill", allow_none=True) or "none" for f in fill]
            if isinstance(fill, (list, tuple)) else _opt.colour(fill, "fill", allow_none=True))
    stroke = _opt.colour(stroke, "stroke", allow_none=True)
    background = _opt.colour(background, "background", allow_none=True)
    rings = [np.asarray(r, dtype=np.float64) for r in rings]
    pts = np.concatenate(rings)
    if fit:
        mapping = Fit(pts, size)
        precision = 2 if precision is None else precision
        width = height = f"{size:g}"
        view = f"0 0 {size:g} {size:g}"
    else:
        precision = 6 if precision is None else precision
        lo, hi = bounding_box(pts)
        pad = 0.05 * float((hi - lo).max() or 1.0)
        w, h = hi - lo + 2 * pad

        def mapping(r):
            return r * [1.0, -1.0]

        scale = size / max(w, h)
        width, height = f"{w * scale:.6g}", f"{h * scale:.6g}"
        view = f"{lo[0] - pad:.9g} {-hi[1] - pad:.9g} {w:.9g} {h:.9g}"
        stroke_width = stroke_width / scale
    fills = fill if isinstance(fill, (list, tuple)) else [fill or "none"] * len(rings)
    body = "".join(
        f'<path d="{path_data(mapping(r), precision)}" fill="{f}" fill-opacity="{opacity:g}" '
        f'stroke="{stroke or "none"}" stroke-width="{stroke_width:.6g}"/>'
        for r, f in zip(rings, fills))
    bg = (f'<rect x="-1e9" y="-1e9" width="2e9" height="2e9" fill="{background}"/>'
          if background else "")
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
            f'viewBox="{view}">{bg}{body}</svg>\n')


def decomposition_svg(decomposition, size: float = 400, precision: int = 2,
                      background="white") -> str:
    """The decomposition in colour: core, vanishing and growing parts, and both outlines."""
    size = _opt.number(size, "size", 0.0, above=True)
    precision = _opt.whole(precision, "precision", 0, MAX_PRECISION)
    background = _opt.colour(background, "background", allow_none=True)
    d = decomposition
    fit = Fit(np.concatenate([d.source, d.target]), size)
    body = []
    for part in d.parts:
        body.append(f'<path d="{path_data(fit(part.ring), precision)}" '
                    f'fill="{COLOURS[part.kind]}" fill-opacity="0.8" stroke="none">'
                    f'<title>part {part.id}: {part.kind}</title></path>')
    body.append(f'<path d="{path_data(fit(d.core), precision)}" fill="{COLOURS["core"]}" '
                'stroke="none"><title>core</title></path>')
    for ring, dash in ((d.source, ""), (d.target, ' stroke-dasharray="4 3"')):
        body.append(f'<path d="{path_data(fit(ring), precision)}" fill="none" '
                    f'stroke="#222" stroke-width="1"{dash}/>')
    return _svg(size, "".join(body), background)


def animated_svg(morph, frames: int = 60, duration: float = 2.0, loop: bool = True,
                 pingpong: bool = False, size: float = 400, fill="#3a7bd5",
                 stroke="#1d3d6b", stroke_width: float = 1.0, precision: int = 1,
                 background=None) -> str:
    """One ``<path>`` whose ``d`` is animated with SMIL through ``frames`` frames.

    Parameters
    ----------
    morph : Morph
    frames : int
        Frames at ``linspace(0, 1, frames)`` (>= 2).
    duration : float
        Seconds for one pass (forward and back with ``pingpong``).
    loop : bool
        Repeat forever; otherwise play once and keep the last frame.
    pingpong : bool
        Play forward then backward.
    size : float
        Width and height of the picture in pixels (> 0).
    fill, stroke, background : str
        Colours (see :func:`growmorph.options.colour`); ``stroke`` and
        ``background`` may be ``None`` or ``'none'``.
    precision : int
        Decimals of the coordinates, in pixels (0..12).

    Returns
    -------
    str
        The SVG document. Every value has the same command structure (the
        morph has a constant vertex count), so browsers interpolate them.
        A morph of several rings (:attr:`growmorph.Morph.rings`) is one
        subpath per ring, filled with ``fill-rule="evenodd"``.

    Raises
    ------
    InvalidOptionError
        An option out of its range, or a colour that is not one.
    """
    frames = _opt.whole(frames, "frames", 2)
    duration = _opt.number(duration, "duration", 0.0, above=True)
    size = _opt.number(size, "size", 0.0, above=True)
    precision = _opt.whole(precision, "precision", 0, MAX_PRECISION)
    stroke_width = _opt.number(stroke_width, "stroke_width", 0.0)
    fill = _opt.colour(fill, "fill", allow_none=True) or "none"
    stroke = _opt.colour(stroke, "stroke", allow_none=True)
    background = _opt.colour(background, "background", allow_none=True)
    f = morph.frames(frames)
    fit = fit_morph(morph, size)
    rings = morph.rings
    values = [rings_path_data(fit(frame), rings, precision) for frame in f]
    rule = "evenodd" if len(rings) > 1 else "nonzero"
    times = np.linspace(0.0, 1.0, len(values))
    if pingpong:
        values = values + values[-2::-1]
        times = np.concatenate([times / 2, 0.5 + times[1:] / 2])
    key_times = ";".join(_numbers(times, 4).tolist())
    repeat = 'repeatCount="indefinite"' if loop else 'repeatCount="1" fill="freeze"'
    body = (f'<path d="{values[0]}" fill="{fill}" stroke="{stroke or "none"}" '
            f'stroke-width="{stroke_width:g}" fill-rule="{rule}">'
            f'<animate attributeName="d" dur="{duration:g}s" {repeat} calcMode="linear" '
            f'keyTimes="{key_times}" values="{";".join(values)}"/></path>')
    return _svg(size, body, background)


def filmstrip_svg(frames, cell: int = 120, fill: str = "#3a7bd5", precision: int = 1,
                  rings=None) -> str:
    """Frames ``(n, M, 2)`` side by side in one SVG, all on the same scale.

    ``rings``: the ``(start, stop)`` slices of the rings (default one ring).
    """
    cell = _opt.whole(cell, "cell", 1)
    precision = _opt.whole(precision, "precision", 0, MAX_PRECISION)
    fill = _opt.colour(fill, "fill")
    f = np.asarray(frames, dtype=np.float64)
    rings = ((0, f.shape[1]),) if rings is None else tuple(rings)
    fit = Fit(f, cell)
    cells = "".join(
        f'<path transform="translate({i * cell} 0)" '
        f'd="{rings_path_data(fit(frame), rings, precision)}" fill="{fill}" '
        f'fill-rule="evenodd"/>' for i, frame in enumerate(f))
    return (f'<svg xmlns="http://www.w3.org/2000/svg" width="{cell * len(f)}" '
            f'height="{cell}">{cells}</svg>')


# Jupyter draws morphs with this: the core never imports the io layer.
_morphs.svg_filmstrip = filmstrip_svg
