"""2D merging (thesis 3.6, after Gomes et al. 1999)."""

from functools import partial

import numpy as np
import shapely
from shapely.geometry import Polygon, box

from ..errors import UnsupportedShapeError, check_choice
from ..geometry import arc_parameters, as_ring
from ..shapes import as_polygons, is_simple
from ..tolerance import tol
from ._common import straight_morph
from .rings import correspond_rings, straight_rings_morph

__all__ = ["PARAMETRISATIONS", "merged_rings", "merging", "star_point"]

PARAMETRISATIONS = ("arc", "angle")


def star_point(ring):
    """A point from which the whole ring is visible (the kernel's centroid), or None."""
    p = np.asarray(ring, dtype=np.float64)
    lo, hi = p.min(axis=0), p.max(axis=0)
    big = float((hi - lo).max()) * 4 + 1.0
    kernel = box(*(lo - 1), *(hi + 1))
    d = np.roll(p, -1, axis=0) - p
    for a, e in zip(p, d):
        n = np.array([-e[1], e[0]]) / (np.hypot(*e) or 1.0)  # inward normal (ccw ring)
        t = e / (np.hypot(*e) or 1.0)
        half = Polygon([a - big * t, a + big * t, a + big * t + big * n, a - big * t + big * n])
        kernel = kernel.intersection(half)
        if kernel.is_empty or kernel.area <= tol.area * big * big:
            return None
    return np.asarray(shapely.centroid(kernel).coords[0])


def _parameters(ring, parametrisation, name):
    if parametrisation == "arc":
        return arc_parameters(ring)
    c = star_point(ring)
    if c is None:
        raise UnsupportedShapeError(
            f"{name} is not star-shaped, so it cannot be parametrised by angle; "
            "use parametrisation='arc'")
    ang = np.arctan2(ring[:, 1] - c[1], ring[:, 0] - c[0]) / (2 * np.pi) % 1.0
    return ang


def _at(ring, params, u):
    """Points of the closed ring at parameters ``u`` (piecewise linear, period 1)."""
    order = np.argsort(params, kind="stable")
    x = np.interp(u, params[order], ring[order, 0], period=1.0)
    y = np.interp(u, params[order], ring[order, 1], period=1.0)
    return np.column_stack([x, y])


def _snap(u, ref, eps: float = tol.relative):
    """``u`` with values within ``eps`` of one in ``ref`` (circularly) replaced by it.

    Two vertices at nearly the same parameter would otherwise give the merged
    rings a sliver edge whose direction is rounding noise.
    """
    r = np.sort(ref)
    k = np.searchsorted(r, u) % len(r)
    out = u.copy()
    for cand in (r[k], r[k - 1]):
        d = np.abs((u - cand + 0.5) % 1.0 - 0.5)
        out = np.where(d < eps, cand, out)
    return out


def _best_offset(a, ua, b, ub, samples: int = 128):
    """The parameter offset of ``b`` (one of its vertices) that best matches ``a``."""
    u = np.arange(samples) / samples
    pa = _at(a, ua, u) - a.mean(axis=0) + b.mean(axis=0)  # compare shapes, not positions
    shifted = (u[None, :] + ub[:, None]) % 1.0  # candidate: b's vertex k at a's u = 0
    order = np.argsort(ub, kind="stable")
    bx = np.interp(shifted, ub[order], b[order, 0], period=1.0)
    by = np.interp(shifted, ub[order], b[order, 1], period=1.0)
    cost = ((bx - pa[:, 0]) ** 2 + (by - pa[:, 1]) ** 2).sum(axis=1)
    return float(ub[int(np.argmin(cost))])


def merged_rings(a, b, parametrisation: str = "arc", align: bool = True):
    """Two counter-clockwise rings on the unit circle, each with the other's vertices.

    Returns
    -------
    p, q : (K, 2) float64
        Corresponding vertices of ``a`` and ``b``.
    info : dict
        ``parametrisation``, ``offset`` (of ``b``'s parameters) and ``vertices``.
    """
    ua = _parameters(a, parametrisation, "source")
    ub = _parameters(b, parametrisation, "target")
    offset = 0.0
    if parametrisation == "arc" and align:
        offset = _best_offset(a, ua, b, ub)
    # b's parameters near one of a's become it, for the merge and for b's own
    # evaluation alike: evaluated at the unsnapped ones, b would get points a
    # rounding step off its vertices instead of the vertices themselves
    ub = _snap((ub - offset) % 1.0, ua)
    u = np.unique(np.concatenate([ua, ub]))
    info = {"parametrisation": parametrisation, "offset": offset, "vertices": len(u)}
    return _at(a, ua, u), _at(b, ub, u), info


def merging(source, target, method: str = "merging", parametrisation: str = "arc",
            align: bool = True):
    """2D merging: both outlines on the unit circle, each gets the other's vertices.

    Both rings are parametrised over the unit circle, by normalised arc
    length from their start points (``'arc'``), or by the angle around a
    star point (``'angle'``, for star-shaped rings: the centroid of the
    kernel). The two parameter sets are merged, every ring is evaluated at
    all merged parameters (so each keeps its own vertices and gains the
    other's), and corresponding vertices move on straight lines.

    Shapes with holes or several pieces: the rings are paired as for
    :func:`growmorph.baselines.linear` (:mod:`growmorph.baselines.rings`:
    pieces with pieces, holes with holes of paired pieces, by an assignment
    on position and size; an unpaired ring shrinks to, or grows from, a
    point). Each pair is merged as above; a hole is parametrised
    counter-clockwise (reversed) and reversed back, so it stays clockwise,
    and with ``'angle'`` every ring, hole or not, must be star-shaped about
    its own star point.

    Parameters
    ----------
    source, target : (N, 2) array-like, shapely.geometry.Polygon or MultiPolygon
    parametrisation : {'arc', 'angle'}
    align : bool
        With ``'arc'``: start the target at its vertex that makes the two
        parametrised outlines closest (least squares over 128 samples, with
        the source moved onto the target's vertex centroid);
        otherwise both start at their first vertex (lowest x). With
        ``'angle'`` the start is angle 0 for both. For several rings, per
        pair of rings.

    Returns
    -------
    PathMorph
        ``meta`` has ``parametrisation``, ``offset`` and ``vertices``; for
        several rings ``meta["ring_pairs"]`` has them per pair (as for
        :func:`growmorph.baselines.linear`).

    Raises
    ------
    UnsupportedShapeError
        ``'angle'`` with a ring that is not star-shaped (for several rings
        the message names the pair).
    """
    check_choice("parametrisation", parametrisation, PARAMETRISATIONS)
    if not (is_simple(source) and is_simple(target)):
        return straight_rings_morph(
            correspond_rings(as_polygons(source, "source"), as_polygons(target, "target"),
                             partial(merged_rings, parametrisation=parametrisation, align=align)),
            method, {"parametrisation": parametrisation})
    a = as_ring(source, "source")
    b = as_ring(target, "target")
    p, q, meta = merged_rings(a, b, parametrisation, align)
    return straight_morph(a, b, p, q, method, meta)
