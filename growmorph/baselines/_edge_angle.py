"""Intrinsic shape blending (Sederberg, Gao, Wang, Mu 1993): edge lengths and angles."""

import inspect
from functools import partial

import numpy as np

from ..errors import InvalidOptionError, check_choice
from ..geometry import as_ring
from ..morphs import Morph
from ..shapes import as_polygons, is_simple
from ..tolerance import TINY, tol
from ._common import straight_morph
from ._merging import merged_rings, merging
from ._sederberg import correspondence, least_work_rings
from .rings import StackedMorph, correspond_rings

__all__ = ["CORRESPONDENCES", "EdgeAngleMorph", "edge_angle"]

CORRESPONDENCES = ("sederberg", "merging")


def _edges(p):
    """Lengths and unwrapped directions of a ring's edges.

    A zero-length edge (a repeated vertex of the correspondence) has no
    direction of its own and takes the previous edge's, so it adds no turn.
    """
    d = np.roll(p, -1, axis=0) - p
    length = np.hypot(d[:, 0], d[:, 1])
    ang = np.arctan2(d[:, 1], d[:, 0])
    real = length > tol.length * max(float(length.max()), TINY)
    if not real.any():
        return length, np.zeros_like(ang)
    idx = np.maximum.accumulate(np.where(real, np.arange(len(p)), -1))
    idx[idx < 0] = np.flatnonzero(real)[-1]  # before the first real edge: the last one
    return length, np.unwrap(ang[idx])


class EdgeAngleMorph(Morph):
    """Blends the intrinsic description (edge lengths, turning angles) of two rings.

    At time t the edge lengths and the turning angles are interpolated
    linearly, the first edge's direction turns the short way from its start
    to its end direction, and the other directions follow from the turning
    angles. The lengths are then changed as little as possible, in the
    weighted least-squares sense of the paper's Lagrange solution, so that
    the polygon closes: with weights ``w_i = max(|L0_i - L1_i|, eps)``, edges
    whose length changes most absorb most, and an edge of constant length
    hardly moves. The polygon is placed so that its vertex centroid follows
    the straight path between the two centroids.

    Parameters
    ----------
    source, target : (N, 2) float64
        The normalised input rings.
    start, end : (M, 2) float64
        Corresponding rings (same M; vertices may repeat).
    """

    def __init__(self, source, target, start, end, method="edge-angle", meta=None):
        super().__init__(source, target, method, meta)
        self.start = np.asarray(start, dtype=np.float64)
        self.end = np.asarray(end, dtype=np.float64)
        self.l0, a0 = _edges(self.start)
        self.l1, a1 = _edges(self.end)
        # turning angles at vertices 1..M-1 (between edge i-1 and edge i)
        self.turn0 = np.diff(a0)
        self.turn1 = np.diff(a1)
        self.first0 = a0[0]
        self.first_turn = (a1[0] - a0[0] + np.pi) % (2 * np.pi) - np.pi
        mean = max(float(np.mean(self.l0 + self.l1)) / 2, TINY)
        self.weights = np.maximum(np.abs(self.l0 - self.l1), 1e-3 * mean)
        self.centre0 = self.start.mean(axis=0)
        self.centre1 = self.end.mean(axis=0)

    @property
    def n_vertices(self) -> int:
        return len(self.start)

    def lengths_and_directions(self, ts):
        """Closed edge lengths ``(T, M)`` and directions ``(T, M)`` at times ``ts``."""
        t = np.asarray(ts, dtype=np.float64)[:, None]
        length = (1 - t) * self.l0 + t * self.l1
        turn = (1 - t) * self.turn0 + t * self.turn1
        first = self.first0 + t[:, 0] * self.first_turn
        ang = np.concatenate([first[:, None], first[:, None] + np.cumsum(turn, axis=1)], axis=1)
        c, s = np.cos(ang), np.sin(ang)
        w = self.weights
        # minimise sum (S - L)^2 / w  subject to  sum S c = 0, sum S s = 0
        m11 = (w * c * c).sum(axis=1)
        m12 = (w * c * s).sum(axis=1)
        m22 = (w * s * s).sum(axis=1)
        r1 = -(length * c).sum(axis=1)
        r2 = -(length * s).sum(axis=1)
        det = m11 * m22 - m12 * m12
        det = np.where(np.abs(det) > 0, det, 1.0)
        lam1 = (r1 * m22 - r2 * m12) / det
        lam2 = (m11 * r2 - m12 * r1) / det
        closed = length + w * (lam1[:, None] * c + lam2[:, None] * s)
        return closed, ang

    def _evaluate(self, ts):
        closed, ang = self.lengths_and_directions(ts)
        steps = np.stack([closed * np.cos(ang), closed * np.sin(ang)], axis=2)
        pts = np.concatenate([np.zeros((len(ts), 1, 2)), np.cumsum(steps[:, :-1], axis=1)],
                             axis=1)
        t = np.asarray(ts, dtype=np.float64)[:, None]
        centre = (1 - t) * self.centre0 + t * self.centre1
        out = pts - pts.mean(axis=1, keepdims=True) + centre[:, None, :]
        # The end frames are the inputs themselves (the blend closes them only up to rounding).
        out[ts == 0.0] = self.start
        out[ts == 1.0] = self.end
        return out


def edge_angle(source, target, method: str = "edge-angle", correspondence_method="sederberg",
               **options):
    """Sederberg et al.'s intrinsic blend, on a correspondence from another method.

    Shapes with holes or several pieces: the rings are paired as for
    :func:`growmorph.baselines.linear` (:mod:`growmorph.baselines.rings`)
    and each pair is corresponded by ``correspondence_method`` (a hole
    reversed to counter-clockwise and back) and blended on its own, as one
    ring: its edge lengths and turning angles are interpolated and its
    vertex centroid moves straight. A ring without a partner has no angles
    at the other end to blend to, so it shrinks to (or grows from) its
    point along straight paths, which is what the blend of its own angles
    with lengths going to zero would give. Rings are placed independently:
    nothing keeps a blended hole inside its blended exterior, so such a
    morph may cross where straight paths would not (check frames with
    :func:`growmorph.baselines.rings.first_invalid_time`).

    Parameters
    ----------
    source, target : (N, 2) array-like, shapely.geometry.Polygon or MultiPolygon
    correspondence_method : {'sederberg', 'merging'}
        Which method pairs the vertices; ``options`` go to it (``ks``, ``kb``
        ... for sederberg, ``parametrisation`` for merging).

    Returns
    -------
    EdgeAngleMorph or StackedMorph
        One ring: an :class:`EdgeAngleMorph`. Several rings: a
        :class:`growmorph.baselines.rings.StackedMorph` whose ``parts`` are
        one morph per ring (an :class:`EdgeAngleMorph` per pair, straight
        paths for a ring without a partner), with ``meta["ring_pairs"]`` as
        for :func:`growmorph.baselines.linear`.
    """
    check_choice("correspondence_method", correspondence_method, CORRESPONDENCES)
    pairing = correspondence if correspondence_method == "sederberg" else merging
    try:  # the options go to the pairing method: check them the same way as for it
        inspect.signature(pairing).bind(source, target, **options)
    except TypeError as err:
        raise InvalidOptionError(
            f"method 'edge-angle' with correspondence_method={correspondence_method!r}: {err}"
        ) from err
    if not (is_simple(source) and is_simple(target)):
        return _edge_angle_rings(source, target, method, correspondence_method, options)
    a = as_ring(source, "source")
    b = as_ring(target, "target")
    if correspondence_method == "sederberg":
        i, j, work = correspondence(a, b, **options)
        start, end = a[i], b[j]
        meta = {"correspondence": "sederberg", "work": work}
    else:
        base = merging(a, b, **options)
        start, end = base.paths.start(), base.paths.end()
        meta = {"correspondence": "merging", **base.meta}
    return EdgeAngleMorph(a, b, start, end, method, meta)


def _edge_angle_rings(source, target, method, correspondence_method, options):
    pairing = least_work_rings if correspondence_method == "sederberg" else merged_rings
    rings = correspond_rings(as_polygons(source, "source"), as_polygons(target, "target"),
                             partial(pairing, **options))
    parts = []
    for pair, start, end, about in zip(rings.pairs, rings.starts, rings.ends, rings.about):
        if pair.source is not None and pair.target is not None:
            parts.append(EdgeAngleMorph(pair.source, pair.target, start, end, method,
                                        dict(about)))
        else:  # a collapsed end has no angles: straight paths to (from) the point
            parts.append(straight_morph(start if pair.source is not None else end,
                                        end if pair.source is not None else start,
                                        start, end, method, about))
    return StackedMorph(rings.source, rings.target, parts, method,
                        rings.meta(correspondence=correspondence_method))
