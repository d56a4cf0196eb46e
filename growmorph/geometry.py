"""Rings: conversion and validation, orientation, resampling, crossings.

A *ring* is an ``(N, 2) float64`` array: x right, y up, counter-clockwise,
with no repeated closing vertex. Every public function that takes a shape
accepts an ``(N, 2)`` array-like or a shapely ``Polygon`` and converts it
with :func:`as_ring` on entry; the caller's array is never changed.
"""

import numpy as np
import shapely
from shapely.geometry import MultiPolygon, Polygon

from ._jit import kernel
from ._ring_simplicity import SIMPLE, frames_simple_compiled
from .errors import InvalidOptionError, InvalidShapeError, UnsupportedShapeError
from .tolerance import scale_of, tol

__all__ = [
    "as_ring",
    "box_pairs",
    "crossing_frames",
    "crossing_pairs",
    "pole",
    "proper_crossings",
    "resample",
    "ring_polygon",
    "signed_area",
    "without_repeats",
]


def without_repeats(ring) -> np.ndarray:
    """``ring`` (``(N, D)``) without the vertices equal to the one before them, the first
    compared with the last (stacked growth vertices; a closing vertex); a float64 array.

    Examples
    --------
    >>> without_repeats([[0, 0], [1, 0], [1, 0], [0, 1], [0, 0]]).tolist()
    [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
    """
    r = np.asarray(ring, dtype=np.float64)
    return r[np.any(r != np.roll(r, 1, axis=0), axis=1)]


def signed_area(ring) -> float:
    """Shoelace area: positive for a counter-clockwise ring.

    Taken about the first vertex: the products of coordinates far from the
    origin would otherwise lose the area of a small or thin shape to rounding.
    """
    p = np.asarray(ring, dtype=np.float64)
    p = p - p[0]
    x, y = p[:, 0], p[:, 1]
    return 0.5 * float(np.dot(x[:-1], y[1:]) - np.dot(y[:-1], x[1:]) + x[-1] * y[0] - y[-1] * x[0])


def pole(polygon, scale: float) -> np.ndarray:
    """The point of ``polygon``'s inside farthest from its outline (to ``1e-3 * scale``).

    Shapely's ``polylabel``; its grid can miss a thin polygon, and then any
    inside point (``representative_point``) is taken.
    """
    from shapely.ops import polylabel

    p = polylabel(polygon, tolerance=1e-3 * scale)
    if not polygon.contains(p):
        p = polygon.representative_point()
    return np.array([p.x, p.y])


def ring_polygon(ring) -> Polygon:
    """The shapely polygon of a ring (no copy of the ring is kept)."""
    return Polygon(np.asarray(ring, dtype=np.float64))


def distinct_vertices(pts):
    """:func:`as_ring`'s first pass over an ``(N, 2)`` float64 array, compiled:
    ``(bad, kept, lo, hi)``.

    ``bad``: the first vertex with a coordinate that is not finite (-1: none;
    then nothing else is computed); ``kept``: a new array of the vertices not
    equal to the one before them, the first compared with the last (all of
    them equal: the first); ``lo, hi``: the corners of their bounding box.
    One loop where numpy took a dozen calls (a third of ``as_ring``'s time);
    comparisons and minima only, so the numbers are numpy's.
    """
    n = len(pts)
    lo, hi = np.full(2, np.inf), np.full(2, -np.inf)
    for t in range(n):
        if not (np.isfinite(pts[t, 0]) and np.isfinite(pts[t, 1])):
            return t, pts[:0].copy(), lo, hi
    keep = np.empty(n, np.bool_)
    m = 0
    for t in range(n):
        u = t - 1 if t > 0 else n - 1
        keep[t] = n == 1 or pts[t, 0] != pts[u, 0] or pts[t, 1] != pts[u, 1]
        m += keep[t]
    if n and m == 0:
        keep[0] = True
        m = 1
    kept = np.empty((m, 2))
    k = 0
    for t in range(n):
        if keep[t]:
            for c in range(2):
                kept[k, c] = pts[t, c]
                lo[c] = min(lo[c], pts[t, c])
                hi[c] = max(hi[c], pts[t, c])
            k += 1
    return -1, kept, lo, hi


distinct_vertices_compiled = kernel(distinct_vertices)


def as_ring(shape, name: str = "shape") -> np.ndarray:
    """Convert and check a simple polygon; return a new normalised ring.

    Parameters
    ----------
    shape : (N, 2) array-like or shapely.geometry.Polygon
        The outline. A closing vertex equal to the first is dropped,
        consecutive duplicate vertices are merged, and the ring is made
        counter-clockwise.
    name : str
        How the shape is called in error messages ("source", "target").

    Returns
    -------
    ring : (M, 2) float64
        A new array; ``shape`` itself is never modified.

    Raises
    ------
    InvalidShapeError
        Checked in this order: type, ndim, shape, finite values, at least
        three distinct vertices, not all on one line, simple outline (a bow
        tie is reported at its crossing), non-zero area.
    UnsupportedShapeError
        A polygon with holes, or several pieces (a MultiPolygon of one piece
        is that polygon).

    Examples
    --------
    >>> as_ring([[0, 0], [0, 1], [1, 0]]).tolist()   # clockwise in, ccw out
    [[1.0, 0.0], [0.0, 1.0], [0.0, 0.0]]
    """
    if isinstance(shape, MultiPolygon) and len(shape.geoms) == 1:
        shape = shape.geoms[0]  # one piece is a plain polygon
    if isinstance(shape, shapely.Geometry):
        if shape.is_empty:
            raise InvalidShapeError(f"{name}: the {shape.geom_type.lower()} is empty")
        pieces = len(shape.geoms) if isinstance(shape, MultiPolygon) else 1
        holes = (sum(len(p.interiors) for p in shape.geoms) if isinstance(shape, MultiPolygon)
                 else len(shape.interiors) if isinstance(shape, Polygon) else 0)
        if isinstance(shape, MultiPolygon) or holes:
            raise UnsupportedShapeError(
                f"{name}: the shape has {pieces} piece(s) and {holes} hole(s), and this takes "
                "one outline; growmorph.morph takes shapes with holes and several pieces "
                "with every method (growmorph.shapes.as_polygons gives their rings)"
            )
        if not isinstance(shape, Polygon):
            raise InvalidShapeError(
                f"{name}: expected a Polygon or an (N, 2) array, got a {shape.geom_type}"
            )
        shape = np.asarray(shape.exterior.coords)  # not empty: refused above
    try:
        pts = np.array(shape, dtype=np.float64)  # a copy: the caller's array stays as it was
    except (TypeError, ValueError) as err:
        raise InvalidShapeError(
            f"{name}: expected an (N, 2) array of numbers, got {type(shape).__name__}"
        ) from err
    if pts.ndim != 2:
        raise InvalidShapeError(f"{name}: expected a 2-d (N, 2) array, got ndim={pts.ndim}")
    if pts.shape[1] != 2:
        raise InvalidShapeError(f"{name}: expected shape (N, 2), got {pts.shape}")
    # finite values, closing and repeated vertices dropped, the box: one compiled pass
    bad, kept, lo, hi = distinct_vertices_compiled(np.ascontiguousarray(pts))
    if bad >= 0:
        raise InvalidShapeError(f"{name}: vertex {bad} is not finite ({pts[bad].tolist()})")
    pts = kept
    if len(pts) < 3:
        raise InvalidShapeError(
            f"{name}: a polygon needs at least 3 distinct vertices, {len(pts)} provided"
        )
    area = signed_area(pts)
    span = hi - lo
    size2 = float(span @ span)
    # all vertices within tol.length of one line (a bow tie is not: it crosses).
    # Flat means the smallest singular value of the centred vertices is at most
    # ``thin``, so every vertex lies within ``thin`` of one line and the ring in a
    # strip 2 thin wide and at most sqrt(size2) long; winding at most n times,
    # it then bounds |area| <= 2 n thin sqrt(size2). A larger area proves the
    # ring is not flat without the SVD (a tenth of this function's time).
    thin = tol.length * np.sqrt(size2 * len(pts))
    if abs(area) <= 2.0 * len(pts) * thin * np.sqrt(size2):
        centred = pts - pts.mean(axis=0)
        if np.linalg.svd(centred, compute_uv=False)[-1] <= thin:  # every vertex on one line
            raise InvalidShapeError(f"{name}: the polygon has zero area (all vertices on a line)")
    # simplicity before area: a bow tie has zero signed area but is a crossing.
    # With three distinct vertices and no holes, GEOS's polygon validity is
    # the ring's simplicity (no two edges meet but neighbours at their shared
    # vertex): GEOS's own test, compiled (growmorph._ring_simplicity), with no
    # geometry built at all.
    if frames_simple_compiled(pts[None]) != SIMPLE:
        raise InvalidShapeError(
            f"{name}: the outline is not simple "
            f"({shapely.is_valid_reason(Polygon(pts))}); remove the self-intersection or loop"
        )
    if abs(area) <= tol.area * size2:
        raise InvalidShapeError(f"{name}: the polygon has zero area")
    if area < 0:
        pts = pts[::-1].copy()
    return pts


def resample(ring, edge_length: float) -> np.ndarray:
    """Subdivide edges so that no edge is longer than ``edge_length``.

    The thesis (8.2.6) resamples both outlines to equal edge length before
    decomposition. We keep every original vertex and split each longer edge
    into equal pieces, so the outline (and hence the morph's end shapes) is
    exactly preserved while long straight edges get vertices as dense as
    the rest.

    Parameters
    ----------
    ring : (N, 2) float64
    edge_length : float
        Largest edge length after resampling, > 0.

    Returns
    -------
    (M, 2) float64, M >= N
    """
    if not (np.isfinite(edge_length) and edge_length > 0):
        raise InvalidOptionError(f"resample: expected an edge length > 0, got {edge_length!r}")
    p = np.asarray(ring, dtype=np.float64)
    d = np.roll(p, -1, axis=0) - p
    pieces = np.maximum(1, np.ceil(np.hypot(d[:, 0], d[:, 1]) / edge_length).astype(np.int64))
    start = np.repeat(np.arange(len(p)), pieces)
    frac = np.arange(pieces.sum()) - np.repeat(np.cumsum(pieces) - pieces, pieces)
    frac = frac / np.repeat(pieces, pieces)
    return p[start] + frac[:, None] * d[start]


def crossing_pairs(ring, scale, period=None):
    """Index pairs (a, b) of non-adjacent edges of ``ring`` that cross properly.

    With ``period`` the array holds several rings of ``period`` vertices one
    after the other (edges wrap within each ring); they must lie apart in x.
    """
    n = len(ring)
    period = n if period is None else period
    p = ring
    local = np.arange(n) % period
    q = ring[np.arange(n) - local + (local + 1) % period]
    lo = np.minimum(p, q)
    hi = np.maximum(p, q)
    order = np.argsort(lo[:, 0], kind="stable")
    xs = lo[order, 0]
    upto = np.searchsorted(xs, hi[order, 0], side="right")
    counts = np.maximum(upto - np.arange(n) - 1, 0)
    total = int(counts.sum())
    if total == 0:
        return np.empty((0, 2), np.int64)
    first = np.repeat(np.arange(n), counts)
    second = np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts) + first + 1
    a, b = order[first], order[second]
    keep = (lo[a, 1] <= hi[b, 1]) & (lo[b, 1] <= hi[a, 1])
    gap = (a - b) % period
    keep &= (gap != 1) & (gap != period - 1)
    a, b = a[keep], b[keep]
    da = q[a] - p[a]
    db = q[b] - p[b]

    def cross(u, v):
        return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]

    # A point counts as on a line when it is within tol.collinear * scale of it.
    eps_a = tol.collinear * scale * np.hypot(da[:, 0], da[:, 1])
    eps_b = tol.collinear * scale * np.hypot(db[:, 0], db[:, 1])
    o1 = cross(da, p[b] - p[a])
    o2 = cross(da, q[b] - p[a])
    o3 = cross(db, p[a] - p[b])
    o4 = cross(db, q[a] - p[b])
    proper = (((o1 > eps_a) & (o2 < -eps_a)) | ((o1 < -eps_a) & (o2 > eps_a))) & (
        ((o3 > eps_b) & (o4 < -eps_b)) | ((o3 < -eps_b) & (o4 > eps_b))
    )
    return np.column_stack([a[proper], b[proper]])


#: Below this many (a, b) combinations box_pairs compares every pair at once.
DENSE_BOX_PAIRS = 4096


def box_pairs(alo, ahi, blo, bhi, b_order=None, dense_below: int = DENSE_BOX_PAIRS):
    """Index pairs ``(i, j)`` of the boxes ``a[i]`` and ``b[j]`` that meet.

    Boxes are ``(n, 2)`` lower and upper corners; closed boxes, so touching
    counts. A sweep in x in two halves: the pairs whose b box starts inside
    the a box's x range, and those whose a box starts inside the b box's
    (strictly after it), which together are the pairs overlapping in x, each
    once; then the y ranges are compared. ``b_order`` is
    ``argsort(blo[:, 0], kind="stable")`` when the caller keeps the b boxes
    for many queries. Fewer than ``dense_below`` combinations are compared
    all at once instead: for the small queries of geodesic growth (a median
    of 15 segments against 23 edges) the sweep's dozen numpy calls cost more
    than the whole table. Pairs come in no particular order.

    Examples
    --------
    >>> lo = np.array([[0.0, 0.0], [5.0, 5.0]]); hi = lo + 1
    >>> [x.tolist() for x in box_pairs(lo, hi, np.array([[0.5, 0.5]]), np.array([[2.0, 2.0]]))]
    [[0], [0]]
    """
    def starts_within(plo, phi, qlo, order=None):
        # pairs (p, q): q's left side in [p's left, p's right]
        if order is None:
            order = np.argsort(qlo[:, 0], kind="stable")
        qx = qlo[order, 0]
        first = np.searchsorted(qx, plo[:, 0], side="left")
        last = np.searchsorted(qx, phi[:, 0], side="right")
        counts = np.maximum(last - first, 0)
        total = int(counts.sum())
        i = np.repeat(np.arange(len(plo)), counts)
        j = order[np.arange(total) - np.repeat(np.cumsum(counts) - counts, counts)
                  + np.repeat(first, counts)]
        return i, j

    if not len(alo) or not len(blo):
        return np.empty(0, np.int64), np.empty(0, np.int64)
    if len(alo) * len(blo) < dense_below:
        meet = ((alo[:, None, 0] <= bhi[None, :, 0]) & (blo[None, :, 0] <= ahi[:, None, 0])
                & (alo[:, None, 1] <= bhi[None, :, 1]) & (blo[None, :, 1] <= ahi[:, None, 1]))
        i, j = np.nonzero(meet)
        return i.astype(np.int64), j.astype(np.int64)
    i1, j1 = starts_within(alo, ahi, blo, b_order)
    j2, i2 = starts_within(blo, bhi, alo)
    strict = alo[i2, 0] > blo[j2, 0]  # ties are in the first half already
    i = np.concatenate([i1, i2[strict]])
    j = np.concatenate([j1, j2[strict]])
    keep = (blo[j, 1] <= ahi[i, 1]) & (alo[i, 1] <= bhi[j, 1])
    return i[keep], j[keep]


def proper_crossings(ring, scale: float | None = None) -> int:
    """Number of proper crossings of a closed ring.

    A proper crossing is two non-adjacent edges that cross transversally.
    Touching, shared vertices, and collinear overlapping (collapsed) edges do
    not count: growth methods stack vertices on core arcs by design, and those
    are invisible when the shape is filled.

    Parameters
    ----------
    ring : (N, 2) array-like
    scale : float, optional
        Size used for the collinearity tolerance; by default the ring's own.
    """
    p = np.asarray(ring, dtype=np.float64)
    if len(p) < 4:
        return 0
    return len(crossing_pairs(p, scale_of(p) if scale is None else scale))


def crossing_frames(frames, inner_only: bool = True) -> np.ndarray:
    """Proper crossings per frame of a ``(T, M, 2)`` stack (see :func:`proper_crossings`).

    With ``inner_only`` the first and last frame are reported as 0: they are
    the input shapes, simple by construction. All frames are tested in one
    sweep, laid side by side in x so that they cannot meet.
    """
    f = np.asarray(frames, dtype=np.float64)
    t, m = f.shape[:2]
    out = np.zeros(t, dtype=np.int64)
    sel = np.arange(1, t - 1) if inner_only else np.arange(t)
    if len(sel) == 0 or m < 4:
        return out
    scale = scale_of(f.reshape(-1, 2))
    shifted = f[sel].copy()
    shifted[:, :, 0] += (3.0 * scale) * np.arange(len(sel))[:, None]
    pairs = crossing_pairs(shifted.reshape(-1, 2), scale, period=m)
    out[sel] = np.bincount(pairs[:, 0] // m, minlength=len(sel)) if len(pairs) else 0
    return out


def subdivide_to(ring, n: int) -> np.ndarray:
    """Insert vertices into the longest edges until the ring has ``n`` vertices.

    Every original vertex is kept (so the outline is unchanged); the new ones
    split edges evenly, longest edges first, as flubber does to match counts.
    """
    p = np.asarray(ring, dtype=np.float64)
    extra = int(n) - len(p)
    if extra <= 0:
        return p.copy()
    d = np.roll(p, -1, axis=0) - p
    lengths = np.hypot(d[:, 0], d[:, 1])
    pieces = np.ones(len(p), np.int64)
    # Give each new vertex to the edge whose pieces are currently longest:
    # the k-th split of edge e has piece length L_e / (k + 1).
    k = np.arange(1, extra + 1)
    cand = (lengths[:, None] / (k[None, :] + 1)).ravel()
    owner = np.repeat(np.arange(len(p)), extra)
    best = np.argpartition(-cand, extra - 1)[:extra]
    np.add.at(pieces, owner[best], 1)
    start = np.repeat(np.arange(len(p)), pieces)
    frac = np.arange(pieces.sum()) - np.repeat(np.cumsum(pieces) - pieces, pieces)
    return p[start] + (frac / np.repeat(pieces, pieces))[:, None] * d[start]


def arc_parameters(ring) -> np.ndarray:
    """(N,) normalised arc length of each vertex along the closed ring, from 0."""
    p = np.asarray(ring, dtype=np.float64)
    seg = np.hypot(*(np.roll(p, -1, axis=0) - p).T)
    cum = np.concatenate([[0.0], np.cumsum(seg)[:-1]])
    return cum / seg.sum()
