"""Quality metrics of morphs, each with its definition.

All functions take a :class:`~growmorph.Morph` (and a number of frames where
they sample it) and return plain numbers or arrays.
"""

import numpy as np
import shapely
from shapely.geometry import Polygon

from ..certificate import first_crossing_time as _first_crossing_time
from ..certificate import invalid_frames
from ..geometry import crossing_frames, signed_area
from ..morphs import PathMorph
from ..tolerance import TINY, scale_of, tol

__all__ = [
    "area_curve",
    "crossing_share",
    "edge_length_distortion",
    "endpoint_error",
    "first_crossing_time",
    "growth_containment",
    "invalid_share",
    "travel",
    "turning_distortion",
]


def crossing_share(morph, frames: int = 21) -> tuple:
    """``(frames with a proper crossing, share of inner frames with one)``.

    A proper crossing is two non-adjacent edges of one frame crossing
    transversally; touching, shared vertices and collapsed edges lying on one
    another do not count (:func:`growmorph.crossing_frames`). The first and
    last frames are the inputs and are not counted.
    """
    c = crossing_frames(morph.frames(frames))
    inner = max(frames - 2, 1)
    return int((c > 0).sum()), float((c > 0).sum() / inner)


def invalid_share(morph, frames: int = 201) -> tuple:
    """``(inner frames invalid for GEOS, share of inner frames)``.

    The quality standard: a frame must be a valid polygon for GEOS after
    dropping repeated consecutive vertices (:func:`growmorph.invalid_frames`),
    so crossings, self-touching and zero-width spikes (hairlines) all count.
    The first and last frames are the inputs and are not counted.
    """
    f = morph.frames(frames)[1:-1]
    if not len(f):
        return 0, 0.0
    bad = int(invalid_frames(f).sum())
    return bad, bad / len(f)


def first_crossing_time(morph, eps: float | None = None):
    """The exact first time of a proper crossing, or None.

    Continuous collision detection in 2D; see
    :func:`growmorph.certificate.first_crossing_time`, which this is.
    """
    return _first_crossing_time(morph, eps)


def area_curve(morph, frames: int = 65) -> dict:
    """Signed area per frame and summaries.

    Returns
    -------
    dict
        ``areas`` (T,), ``min_area_ratio`` (smallest area over the smaller
        end area: 1 means the shape never thins below its ends),
        ``monotonic`` (areas change in one direction only).
    """
    f = morph.frames(frames)
    areas = np.array([signed_area(r) for r in f])
    lo = min(abs(areas[0]), abs(areas[-1]))
    d = np.diff(areas)
    mono = bool((d >= -tol.area * lo).all() or (d <= tol.area * lo).all())
    return {"areas": areas, "min_area_ratio": float(areas.min() / lo) if lo else float("nan"),
            "monotonic": mono}


def travel(morph, frames: int = 65) -> float:
    """Total distance travelled by all vertices, relative to the size of the shapes.

    For vertex-path morphs the exact length of every path; otherwise summed
    over ``frames`` samples.
    """
    size = scale_of(morph.source, morph.target)
    if isinstance(morph, PathMorph):
        return float(morph.paths.travel().sum() / size)
    f = morph.frames(frames)
    return float(np.linalg.norm(np.diff(f, axis=0), axis=2).sum() / size)


def edge_length_distortion(morph, frames: int = 65) -> float:
    """How far the edge lengths stray from the straight blend of their end lengths.

    At each frame, every edge's length is compared with ``(1 - t) L(0) + t L(1)``;
    the metric is the mean absolute difference over all edges and frames,
    relative to the mean blended edge length. Zero when every edge changes
    length linearly (uniform scaling, Sederberg's edge-angle blend); large
    when edges collapse half-way (a shape turning by straight vertex paths)
    or stretch and come back.
    """
    ts = np.linspace(0.0, 1.0, frames)
    f = morph.frames(ts)
    length = np.hypot(*(np.roll(f, -1, axis=1) - f).transpose(2, 0, 1))
    blend = (1 - ts)[:, None] * length[0] + ts[:, None] * length[-1]
    unit = max(float(blend.mean()), tol.length * scale_of(f.reshape(-1, 2)))
    return float(np.abs(length - blend).mean() / unit)


def turning_distortion(morph, frames: int = 65) -> float:
    """Mean absolute change of the turning angles between consecutive frames, in radians.

    Zero-length edges (stacked vertices) are skipped; low values mean the
    outline bends smoothly over time, high values that corners flip.
    """
    f = morph.frames(frames)
    d = np.roll(f, -1, axis=1) - f
    ang = np.arctan2(d[..., 1], d[..., 0])
    turn = (ang - np.roll(ang, 1, axis=1) + np.pi) % (2 * np.pi) - np.pi
    real = np.hypot(d[..., 0], d[..., 1]) > tol.length * scale_of(f.reshape(-1, 2))
    ok = real & np.roll(real, 1, axis=1)
    both = ok[1:] & ok[:-1]
    change = np.abs((turn[1:] - turn[:-1] + np.pi) % (2 * np.pi) - np.pi)
    return float(change[both].mean()) if both.any() else 0.0


def endpoint_error(morph) -> float:
    """Largest relative area of the symmetric difference between an end frame and its input."""
    errs = []
    for ring, ref in ((morph.at(0.0), morph.source), (morph.at(1.0), morph.target)):
        region = shapely.make_valid(Polygon(ring))
        region = shapely.union_all([g for g in shapely.get_parts(region)
                                    if g.geom_type in ("Polygon", "MultiPolygon")])
        ref = Polygon(ref)
        errs.append(region.symmetric_difference(ref).area / ref.area)
    return float(max(errs))


def growth_containment(morph, frames: int = 21) -> dict:
    """For core-increment morphs: how well the frames respect core and parts.

    Returns
    -------
    dict
        ``core_covered``: the smallest share of the core covered by a frame
        (1: the core never shows through); ``vanish_monotonic`` /
        ``grow_monotonic``: whether the area of each vanishing part inside
        the frame only shrinks, and of each growing part only grows (within
        1e-9 of the part's area). Empty for other morphs.
    """
    dec = morph.meta.get("decomposition")
    if dec is None:
        return {}
    core = Polygon(dec.core)
    parts = [(p.kind, Polygon(p.ring).buffer(0)) for p in dec.parts]
    covered, inside = [], []
    for ring in morph.frames(frames):
        region = shapely.make_valid(Polygon(ring))
        covered.append(region.intersection(core).area / core.area)
        inside.append([region.intersection(poly).area for _, poly in parts])
    inside = np.array(inside).reshape(frames, len(parts))
    ok = {"vanish": True, "grow": True}
    for k, (kind, poly) in enumerate(parts):
        d = np.diff(inside[:, k])
        slack = tol.relative * max(poly.area, TINY)
        ok[kind] &= bool((d <= slack).all() if kind == "vanish" else (d >= -slack).all())
    return {"core_covered": float(min(covered)), "vanish_monotonic": ok["vanish"],
            "grow_monotonic": ok["grow"]}
