"""The linear baseline: what flubber and KUTE.js do, for one ring or several."""

import numpy as np
from shapely.geometry import MultiPolygon

from ..geometry import as_ring, subdivide_to
from ..morphs import PathMorph
from ..paths import VertexPaths
from ..shapes import as_polygons, is_simple
from ._common import best_shift, straight_morph
from .rings import pair_rings

__all__ = ["linear"]


def _corresponding(a, b):
    """Both rings with equal vertex counts, ``b`` at its best cyclic shift; and the shift."""
    n = max(len(a), len(b))
    p, q = subdivide_to(a, n), subdivide_to(b, n)
    shift = best_shift(p, q)
    return p, np.roll(q, -shift, axis=0), shift


def linear(source, target, method: str = "linear"):
    """Straight vertex paths after matching vertex counts and the best cyclic shift.

    The ring with fewer vertices gets new ones on its longest edges (both
    outlines are kept exactly, so the end shapes are exact); then the
    target's start vertex is the cyclic shift minimising the sum of squared
    distances between corresponding vertices (all shifts at once by FFT).
    Both inputs are normalised to counter-clockwise on entry, so only that
    orientation is matched: pairing one ring backwards would turn the shape
    inside out half-way (its area passes through zero).

    Shapes with holes or several pieces: rings are paired first
    (:mod:`growmorph.baselines.rings`: pieces with pieces, holes with holes
    of paired pieces, by an assignment on position and size), each pair is
    morphed as above, and a ring without a partner collapses to a point
    (a piece into its pole, holes and all; a hole into its own pole), so the
    vertex count stays the same. ``m.rings`` says where each ring is.

    Parameters
    ----------
    source, target : (N, 2) array-like, shapely.geometry.Polygon or MultiPolygon

    Returns
    -------
    PathMorph
        ``meta["shift"]`` is the chosen shift (one ring); for several rings
        ``meta["ring_pairs"]`` lists per ring its kind, the source and target
        ring indices (``None``: collapsed) and the shift, and
        ``meta["source_rings"]``/``meta["target_rings"]`` are the slices of
        the rings in ``m.source``/``m.target`` (all rings, one after the other).

    Examples
    --------
    >>> m = linear([[0, 0], [1, 0], [1, 1], [0, 1]], [[2, 0], [3, 0], [3, 1], [2, 1]])
    >>> m.at(0.5).tolist()
    [[1.0, 0.0], [2.0, 0.0], [2.0, 1.0], [1.0, 1.0]]
    """
    if is_simple(source) and is_simple(target):
        a = as_ring(_one(source), "source")
        b = as_ring(_one(target), "target")
        p, q, shift = _corresponding(a, b)
        return straight_morph(a, b, p, q, method, {"shift": shift, "vertices": len(p)})
    return _linear_rings(as_polygons(source, "source"), as_polygons(target, "target"), method)


def _one(shape):
    """The polygon of a multipolygon of one piece; anything else as it is."""
    return shape.geoms[0] if isinstance(shape, MultiPolygon) else shape


def _stack(rings):
    rings = [np.asarray(r, dtype=np.float64) for r in rings]
    stops = np.cumsum([len(r) for r in rings]).tolist()
    return np.concatenate(rings), tuple(zip([0] + stops[:-1], stops))


def _linear_rings(source, target, method):
    src_rings = [r for p in source for r in (p.exterior, *p.holes)]
    tgt_rings = [r for p in target for r in (p.exterior, *p.holes)]
    src_index = {id(r): k for k, r in enumerate(src_rings)}
    tgt_index = {id(r): k for k, r in enumerate(tgt_rings)}
    starts, ends, about = [], [], []
    for pair in pair_rings(source, target):
        if pair.source is not None and pair.target is not None:
            p, q, shift = _corresponding(pair.source, pair.target)
        elif pair.source is not None:
            p, q, shift = pair.source, np.repeat(pair.point[None], len(pair.source), 0), None
        else:
            q, p, shift = pair.target, np.repeat(pair.point[None], len(pair.target), 0), None
        starts.append(p)
        ends.append(q)
        about.append({"kind": pair.kind,
                      "source": None if pair.source is None else src_index[id(pair.source)],
                      "target": None if pair.target is None else tgt_index[id(pair.target)],
                      "shift": shift,
                      "point": None if pair.point is None else pair.point.tolist()})
    start, rings = _stack(starts)
    end, _ = _stack(ends)
    a, a_rings = _stack(src_rings)
    b, b_rings = _stack(tgt_rings)
    paths = VertexPaths(np.tile([0.0, 1.0], (len(start), 1)), np.stack([start, end], axis=1))
    meta = {"vertices": len(start), "ring_pairs": about,
            "source_rings": a_rings, "target_rings": b_rings}
    return PathMorph(a, b, paths, method, "linear", meta, rings=rings)
