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
4. **Each pair** is then corresponded by the method (:func:`correspond_rings`
   with the method's pairing of two rings). A method written for
   counter-clockwise rings sees a hole reversed, and its answer is reversed
   back, so holes stay clockwise without a second code path; an unpaired
   ring keeps its own vertices and moves straight to (from) its point.

:func:`straight_rings_morph` makes the usual morph of it (vertex paths,
:class:`growmorph.morphs.PathMorph`); a method whose frames are not vertex
paths (edge-angle) blends each pair its own way and stacks them in a
:class:`StackedMorph`. Either way ``m.rings`` says where each ring is and
``m.geometry(t)`` gives the frame as shapely.
"""

from typing import NamedTuple

import numpy as np
import shapely
from shapely.geometry import Polygon

from ..errors import GrowmorphError
from ..geometry import pole, signed_area, without_repeats
from ..morphs import Morph, PathMorph
from ..paths import VertexPaths
from ..shapes import stack_rings
from ..tolerance import scale_of, tol

__all__ = ["RingCorrespondence", "RingPair", "StackedMorph", "assign", "collapsed",
           "correspond_rings", "first_invalid_time", "pair_rings", "pole", "straight_rings_morph"]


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


class RingCorrespondence(NamedTuple):
    """Corresponding rings of two shapes: what a morph of several rings is built from.

    Attributes
    ----------
    starts, ends : list of (K, 2) float64
        Per ring of the morph, its vertices at t = 0 and t = 1 (same K;
        a collapsed ring repeats its point).
    pairs : list of RingPair
        Per ring, the input rings behind it.
    about : list of dict
        Per ring: ``kind``, ``source`` and ``target`` (indices among the
        input rings, ``None`` where collapsed), ``point`` and what the
        method says about the pair (its shift, work ...).
    source, target : (N, 2) float64
        All input rings one after the other (per polygon: exterior, holes).
    source_rings, target_rings : tuple of (start, stop)
        Where each input ring is in ``source`` and ``target``.
    """

    starts: list
    ends: list
    pairs: list
    about: list
    source: np.ndarray
    target: np.ndarray
    source_rings: tuple
    target_rings: tuple

    @property
    def rings(self) -> tuple:
        """``(start, stop)`` of each ring among the morph's vertices."""
        return stack_rings(self.starts)[1]

    def meta(self, **extra) -> dict:
        """The ``meta`` of a morph of these rings (see :func:`growmorph.baselines.linear`)."""
        return {"vertices": int(sum(len(r) for r in self.starts)), "ring_pairs": self.about,
                "source_rings": self.source_rings, "target_rings": self.target_rings, **extra}


def _labels(polygons) -> list:
    """``'piece 0'``, ``'piece 0 hole 1'`` ... for every ring, in :func:`_stack` order."""
    return [f"piece {i}" + ("" if k < 0 else f" hole {k}")
            for i, p in enumerate(polygons) for k in range(-1, len(p.holes))]


def correspond_rings(source, target, correspond, ccw: bool = True) -> RingCorrespondence:
    """Pair the rings of two shapes (:func:`pair_rings`), then each pair's vertices.

    Parameters
    ----------
    source, target : sequence of PolygonRings
    correspond : callable
        ``correspond(a, b) -> (p, q, info)``: the method's correspondence of
        ring ``a`` with ring ``b``; ``p`` and ``q`` have equal lengths and
        trace ``a`` and ``b`` (vertices may repeat), ``info`` is a dict
        kept in ``about``.
    ccw : bool
        Whether ``correspond`` expects counter-clockwise rings. Holes
        (clockwise) are then given reversed and the answer is reversed back.

    Raises
    ------
    GrowmorphError
        Whatever ``correspond`` raises, of the same class, its message
        prefixed with the rings of the pair.
    """
    src_rings = [r for p in source for r in (p.exterior, *p.holes)]
    tgt_rings = [r for p in target for r in (p.exterior, *p.holes)]
    src_index = {id(r): k for k, r in enumerate(src_rings)}
    tgt_index = {id(r): k for k, r in enumerate(tgt_rings)}
    src_label, tgt_label = _labels(source), _labels(target)
    starts, ends, pairs, about = [], [], [], []
    for pair in pair_rings(source, target):
        i = None if pair.source is None else src_index[id(pair.source)]
        j = None if pair.target is None else tgt_index[id(pair.target)]
        info = {}
        if i is not None and j is not None:
            flip = ccw and pair.kind == "hole"
            a, b = (pair.source[::-1], pair.target[::-1]) if flip else (pair.source, pair.target)
            try:
                p, q, info = correspond(a, b)
            except GrowmorphError as err:
                raise type(err)(f"source {src_label[i]} with target {tgt_label[j]}: {err}") \
                    from err
            p, q = (p[::-1], q[::-1]) if flip else (p, q)
        elif i is not None:
            p, q = pair.source, np.repeat(pair.point[None], len(pair.source), 0)
        else:
            p, q = np.repeat(pair.point[None], len(pair.target), 0), pair.target
        starts.append(np.ascontiguousarray(p, dtype=np.float64))
        ends.append(np.ascontiguousarray(q, dtype=np.float64))
        pairs.append(pair)
        about.append({"kind": pair.kind, "source": i, "target": j, **info,
                      "point": None if pair.point is None else pair.point.tolist()})
    a, a_rings = stack_rings(src_rings)
    b, b_rings = stack_rings(tgt_rings)
    return RingCorrespondence(starts, ends, pairs, about, a, b, a_rings, b_rings)


def straight_rings_morph(rings: RingCorrespondence, method: str, meta: dict | None = None,
                   interpolation: str = "linear") -> PathMorph:
    """The morph in which every vertex of ``rings`` moves straight from start to end."""
    start, slices = stack_rings(rings.starts)
    end, _ = stack_rings(rings.ends)
    paths = VertexPaths(np.tile([0.0, 1.0], (len(start), 1)), np.stack([start, end], axis=1))
    return PathMorph(rings.source, rings.target, paths, method, interpolation,
                     rings.meta(**(meta or {})), rings=slices)


class StackedMorph(Morph):
    """One morph per ring, side by side: the vertices of part k are ring k.

    For methods whose frames are not vertex paths (edge-angle): each part
    is evaluated on its own and the frames are concatenated.

    Parameters
    ----------
    source, target : (N, 2) float64
        All input rings one after the other.
    parts : sequence of Morph
        One per ring, each of one ring.
    method : str
    meta : dict, optional

    Attributes
    ----------
    parts : tuple of Morph
    """

    def __init__(self, source, target, parts, method: str, meta: dict | None = None):
        super().__init__(source, target, method, meta)
        self.parts = tuple(parts)
        stops = np.cumsum([m.n_vertices for m in self.parts]).tolist()
        self._rings = tuple(zip([0] + stops[:-1], stops))

    @property
    def n_vertices(self) -> int:
        return self._rings[-1][1]

    @property
    def rings(self) -> tuple:
        """``(start, stop)`` of each part's ring (see :attr:`growmorph.Morph.rings`)."""
        return self._rings

    def _evaluate(self, ts):
        return np.concatenate([m._evaluate(ts) for m in self.parts], axis=1)


def collapsed(ring) -> bool:
    """Whether a ring is a point or a segment: fewer than 3 distinct vertices, or all on a line.

    "On a line" is to ``tol.length`` of the ring's own size (the smallest
    singular value of its centred vertices), so a ring that a morph lays
    flat counts as collapsed although rounding leaves it a sliver of area,
    while a small ring of any real shape does not.
    """
    r = without_repeats(ring)
    if len(np.unique(r, axis=0)) < 3:
        return True
    centred = r - r.mean(axis=0)
    span = np.ptp(r, axis=0)
    size = float(np.hypot(*span))
    return bool(np.linalg.svd(centred, compute_uv=False)[-1] <= tol.length * size * np.sqrt(len(r)))


def first_invalid_time(morph, frames: int = 201):
    """The first of ``frames`` sampled times at which the rings cross or touch, or None.

    A frame is valid when its rings, less those collapsed to a point or a
    segment (:func:`collapsed`: they are absent from the frame), neither
    cross nor touch themselves or each other (GEOS ``is_simple`` of all
    rings as one multi-line string, repeated consecutive vertices dropped).
    This samples; it is no certificate (:func:`growmorph.validity` takes one
    ring).
    """
    ts = np.linspace(0.0, 1.0, int(frames))
    stack = morph.frames(ts)
    lines = []
    for frame in stack:
        parts = []
        for lo, hi in morph.rings:
            r = frame[lo:hi]
            if not collapsed(r):
                r = without_repeats(r)
                parts.append(np.vstack([r, r[:1]]))
        lines.append(shapely.MultiLineString(parts) if parts else None)
    ok = np.array([line is None or bool(shapely.is_simple(line)) for line in lines])
    bad = np.flatnonzero(~ok)
    return float(ts[bad[0]]) if len(bad) else None
