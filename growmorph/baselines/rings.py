"""Pairing the rings of two shapes with several rings, for the correspondence baselines.

The thesis's baselines morph one ring into one ring. For shapes with holes
and several pieces we pair first, then morph each pair as before:

1. **Pieces.** The source's polygons are paired with the target's by an
   assignment (:func:`scipy.optimize.linear_sum_assignment`) minimising
   ``|c_a - c_b|^2 + (sqrt(A_a) - sqrt(A_b))^2`` over the exterior rings
   (``c`` the centroid, ``A`` the area): close pieces of similar size pair.
   Exteriors pair only with exteriors.
2. **Holes**, within each pair of pieces, by the same assignment over the
   holes: holes pair only with holes, and only within their pieces.
3. **Unpaired rings** collapse to a point, so the vertex count stays the
   same for every t: a piece that the other shape lacks shrinks into (or
   grows from) its *pole*, the point of its inside farthest from its
   outline (shapely's ``polylabel``), holes and all (the linear baseline
   makes that a homothety about the pole); an unpaired hole closes into
   (or opens from) its own pole.

The result is a list of :class:`RingPair`; a method turns each into vertex
paths and the lists become one morph with :attr:`growmorph.Morph.rings`.
"""

from typing import NamedTuple

import numpy as np
import shapely
from shapely.geometry import Polygon

from ..geometry import signed_area
from ..tolerance import scale_of

__all__ = ["RingPair", "assign", "first_invalid_time", "pair_rings", "pole"]


class RingPair(NamedTuple):
    """One ring of the morph: where it starts and where it ends.

    Attributes
    ----------
    kind : {'exterior', 'hole'}
    source, target : (N, 2) float64 or None
        The ring at t = 0 and t = 1; ``None`` where it is absent (collapsed
        to ``point``).
    point : (2,) float64 or None
        Where an unpaired ring is collapsed (``None`` for a pair).
    """

    kind: str
    source: np.ndarray | None
    target: np.ndarray | None
    point: np.ndarray | None = None


def _centroid(ring) -> np.ndarray:
    c = Polygon(ring).centroid
    return np.array([c.x, c.y])


def assign(rings_a, rings_b, scale: float) -> list:
    """Pairs ``(i, j)`` of rings of ``a`` and ``b`` by least cost (see the module notes).

    ``min(len(a), len(b))`` pairs, sorted by ``i``; costs are in units of
    ``scale ** 2``, so the choice does not depend on the shapes' units.
    """
    if not len(rings_a) or not len(rings_b):
        return []
    from scipy.optimize import linear_sum_assignment

    ca = np.array([_centroid(r) for r in rings_a])
    cb = np.array([_centroid(r) for r in rings_b])
    sa = np.sqrt(np.abs([signed_area(r) for r in rings_a]))
    sb = np.sqrt(np.abs([signed_area(r) for r in rings_b]))
    cost = ((ca[:, None, :] - cb[None, :, :]) ** 2).sum(axis=2) + (sa[:, None] - sb[None, :]) ** 2
    rows, cols = linear_sum_assignment(cost / scale ** 2)
    return sorted(zip(rows.tolist(), cols.tolist()))


def pole(polygon, scale: float) -> np.ndarray:
    """The point of ``polygon``'s inside farthest from its outline (to ``1e-3 * scale``)."""
    from shapely.ops import polylabel

    p = polylabel(polygon, tolerance=1e-3 * scale)
    if not polygon.contains(p):  # polylabel's grid can miss a thin polygon
        p = polygon.representative_point()
    return np.array([p.x, p.y])


def pair_rings(source, target) -> list:
    """Pair the rings of two shapes given as :class:`growmorph.shapes.PolygonRings`.

    Parameters
    ----------
    source, target : sequence of PolygonRings

    Returns
    -------
    list of RingPair
        For each pair of pieces: the exteriors, the paired holes, the
        source's unpaired holes, the target's; then the source's unpaired
        pieces (exterior, then holes), then the target's.
    """
    scale = scale_of(*[p.exterior for p in (*source, *target)])
    out = []
    pieces = assign([p.exterior for p in source], [p.exterior for p in target], scale)
    for i, j in pieces:
        a, b = source[i], target[j]
        out.append(RingPair("exterior", a.exterior, b.exterior))
        holes = assign(a.holes, b.holes, scale)
        out.extend(RingPair("hole", a.holes[h], b.holes[k]) for h, k in holes)
        done_a = {h for h, _ in holes}
        done_b = {k for _, k in holes}
        out.extend(RingPair("hole", h, None, pole(Polygon(h), scale))
                   for n, h in enumerate(a.holes) if n not in done_a)
        out.extend(RingPair("hole", None, h, pole(Polygon(h), scale))
                   for n, h in enumerate(b.holes) if n not in done_b)
    for side, polys, used in (("source", source, {i for i, _ in pieces}),
                              ("target", target, {j for _, j in pieces})):
        for n, p in enumerate(polys):
            if n in used:
                continue
            point = pole(p.polygon(), scale)
            for kind, ring in (("exterior", p.exterior), *(("hole", h) for h in p.holes)):
                out.append(RingPair(kind, ring, None, point) if side == "source"
                           else RingPair(kind, None, ring, point))
    return out


def first_invalid_time(morph, frames: int = 201):
    """The first of ``frames`` sampled times at which the rings cross or touch, or None.

    A frame is valid when its rings, less those collapsed to a point or a
    segment, neither cross nor touch themselves or each other (GEOS
    ``is_simple`` of all rings as one multi-line string, repeated
    consecutive vertices dropped). This samples; it is no certificate
    (:func:`growmorph.validity` takes one ring).
    """
    ts = np.linspace(0.0, 1.0, int(frames))
    stack = morph.frames(ts)
    lines = []
    for frame in stack:
        parts = []
        for lo, hi in morph.rings:
            r = frame[lo:hi]
            r = r[np.any(r != np.roll(r, 1, axis=0), axis=1)]
            if len(r) >= 3 and abs(signed_area(r)) > 0:
                parts.append(np.vstack([r, r[:1]]))
        lines.append(shapely.MultiLineString(parts) if parts else None)
    ok = np.array([line is None or bool(shapely.is_simple(line)) for line in lines])
    bad = np.flatnonzero(~ok)
    return float(ts[bad[0]]) if len(bad) else None
