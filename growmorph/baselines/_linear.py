"""The linear baseline: what flubber and KUTE.js do, for one ring or several."""

import numpy as np
from shapely.geometry import MultiPolygon

from ..geometry import as_ring, subdivide_to
from ..shapes import as_polygons, is_simple
from ._common import best_shift, straight_morph
from .rings import correspond_rings, straight_rings_morph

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


def _linear_rings(source, target, method):
    def pair(a, b):
        p, q, shift = _corresponding(a, b)
        return p, q, {"shift": shift}

    return straight_rings_morph(correspond_rings(source, target, pair, ccw=False), method)
