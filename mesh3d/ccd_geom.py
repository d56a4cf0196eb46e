"""Static geometry for the CCD checks, vectorised: distances and Moller's test.

Distances are the checks at a candidate time (``mesh3d.ccd`` reports a root
of the collision equation only if the primitives are that close there).
They work in 3D and, for the degenerate (coplanar) families, in 2D
(``(R, 2)`` points): the same formulas with the 2D cross product.

:func:`triangles_intersect` is Moller's static triangle-triangle test, the
one the thesis samples against in tables 7.3/7.4.
"""

import numpy as np

__all__ = [
    "point_segment_distance",
    "point_triangle_distance",
    "point_triangle_within",
    "segment_segment_distance",
    "segment_segment_within",
    "segment_segment_within_planes",
    "point_triangle_within_planes",
    "triangles_intersect",
]


def _dot(x, y):
    return np.einsum("...i,...i->...", x, y)


def _cross2(x, y):
    return x[..., 0] * y[..., 1] - x[..., 1] * y[..., 0]


def point_segment_distance(p, a, b):
    """Distance of points ``p`` to segments ``ab``; (R, D) each, D = 2 or 3 -> (R,).

    >>> point_segment_distance(np.array([[0.0, 1.0]]), np.array([[-1.0, 0.0]]),
    ...                        np.array([[1.0, 0.0]]))
    array([1.])
    """
    ab = b - a
    ap = p - a
    den = _dot(ab, ab)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.where(den > 0, _dot(ap, ab) / den, 0.0)
    s = np.clip(np.nan_to_num(s), 0.0, 1.0)
    d = ap - s[..., None] * ab
    return np.sqrt(_dot(d, d))


def point_triangle_distance(p, a, b, c):
    """Distance of points ``p`` to (filled) triangles ``abc``; (R, D) each -> (R,).

    In 3D: the distance to the plane where ``p`` projects inside the
    triangle, else to the nearest edge; a degenerate triangle is the union of
    its edges. In 2D: 0 inside, else the distance to the nearest edge.

    >>> o = np.zeros((1, 3))
    >>> point_triangle_distance(np.array([[0.2, 0.2, 3.0]]), o, np.array([[1.0, 0, 0]]),
    ...                         np.array([[0.0, 1, 0]]))
    array([3.])
    """
    edges = np.minimum(np.minimum(point_segment_distance(p, a, b),
                                  point_segment_distance(p, b, c)),
                       point_segment_distance(p, c, a))
    u, v, w = b - a, c - a, p - a
    if p.shape[-1] == 2:
        s1, s2, s3 = _cross2(u, w), _cross2(c - b, p - b), _cross2(a - c, p - c)
        area = _cross2(u, v)
        inside = (area != 0) & (((s1 >= 0) & (s2 >= 0) & (s3 >= 0))
                                | ((s1 <= 0) & (s2 <= 0) & (s3 <= 0)))
        return np.where(inside, 0.0, edges)
    n = np.cross(u, v)
    nn = _dot(n, n)
    scale = _dot(u, u) * _dot(v, v)
    with np.errstate(divide="ignore", invalid="ignore"):
        beta = _dot(n, np.cross(w, v)) / nn
        gamma = _dot(n, np.cross(u, w)) / nn
        plane = np.abs(_dot(n, w)) / np.sqrt(nn)
    ok = (nn > 1e-24 * scale) & (beta >= 0) & (gamma >= 0) & (beta + gamma <= 1)
    return np.where(ok, np.minimum(plane, edges), edges)


def point_triangle_within(p, a, b, c, tol):
    """``point_triangle_distance(p, a, b, c) <= tol``, (R, 3) each, deciding most rows early.

    Inside the triangle (barycentric coordinates all >= 0) the distance is
    the plane's; farther than ``tol`` from the plane, or from an edge's line
    on its outer side, it is farther than ``tol``; the rest get the full
    distance.

    >>> o = np.zeros((2, 3)); b = np.array([[1.0, 0, 0]] * 2); c = np.array([[0.0, 1, 0]] * 2)
    >>> point_triangle_within(np.array([[0.2, 0.2, 1e-3], [-0.1, 0.2, 0]]), o, b, c, 1e-2)
    array([ True, False])
    """
    u, v, w = b - a, c - a, p - a
    n = np.cross(u, v)
    nn = _dot(n, n)
    nl = np.sqrt(nn)
    with np.errstate(divide="ignore", invalid="ignore"):
        beta = _dot(n, np.cross(w, v)) / nn
        gamma = _dot(n, np.cross(u, w)) / nn
        plane = np.abs(_dot(n, w)) / nl
    alpha = 1.0 - beta - gamma
    good = nn > 1e-24 * _dot(u, u) * _dot(v, v)
    inside = good & (alpha >= 0) & (beta >= 0) & (gamma >= 0)
    with np.errstate(divide="ignore", invalid="ignore"):
        far_edge = ((alpha < 0) & (-alpha * nl > tol * np.sqrt(_dot(c - b, c - b))))
        far_edge |= (beta < 0) & (-beta * nl > tol * np.sqrt(_dot(v, v)))
        far_edge |= (gamma < 0) & (-gamma * nl > tol * np.sqrt(_dot(u, u)))
    far = good & ~inside & ((plane > tol) | far_edge)
    out = inside & (plane <= tol)
    rest = np.flatnonzero(~inside & ~far)
    if len(rest):
        out[rest] = point_triangle_distance(p[rest], a[rest], b[rest], c[rest]) <= tol[rest]
    return out


def segment_segment_within(a, b, c, d, tol):
    """``segment_segment_distance(a, b, c, d) <= tol``, (R, 3) each, deciding most rows early.

    Where the lines' closest points lie inside both segments the distance is
    the lines'; where the lines are farther apart than ``tol`` so are the
    segments; the rest get the full distance.

    >>> a, b = np.zeros((1, 3)), np.array([[1.0, 0, 0]])
    >>> segment_segment_within(a, b, np.array([[0.5, -1, 1e-3]]), np.array([[0.5, 1, 1e-3]]),
    ...                        np.array([1e-2]))
    array([ True])
    """
    u, v, w = b - a, d - c, a - c
    uu, uv, vv, uw, vw = _dot(u, u), _dot(u, v), _dot(v, v), _dot(u, w), _dot(v, w)
    den = uu * vv - uv * uv
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (uv * vw - vv * uw) / den
        t = (uu * vw - uv * uw) / den
    good = den > 1e-24 * uu * vv
    s0, t0 = np.where(good, s, 0.0), np.where(good, t, 0.0)
    gap = w + s0[:, None] * u - t0[:, None] * v
    line = np.sqrt(_dot(gap, gap))
    interior = good & (s > 0) & (s < 1) & (t > 0) & (t < 1)
    out = interior & (line <= tol)
    rest = np.flatnonzero(~interior & ~(good & (line > tol)))
    if len(rest):
        out[rest] = segment_segment_distance(a[rest], b[rest], c[rest], d[rest]) <= tol[rest]
    return out


def _dot_p(x, y):
    out = x[0] * y[0]
    out += x[1] * y[1]
    out += x[2] * y[2]
    return out


def _cross_p(x, y):
    out = np.empty((3,) + x.shape[1:])
    np.multiply(x[1], y[2], out=out[0])
    out[0] -= x[2] * y[1]
    np.multiply(x[2], y[0], out=out[1])
    out[1] -= x[0] * y[2]
    np.multiply(x[0], y[1], out=out[2])
    out[2] -= x[1] * y[0]
    return out


def point_triangle_within_planes(p, a, b, c, tol):
    """:func:`point_triangle_within` on coordinate planes: ``p, a, b, c`` (3, R) each.

    The same decisions, computed on contiguous (R,) planes (no (R, 3)
    temporaries); the undecided rows get :func:`point_triangle_distance`.

    >>> o = np.zeros((3, 2)); b = np.array([[1.0] * 2, [0] * 2, [0] * 2]); c = b[[1, 0, 2]]
    >>> p = np.array([[0.2, -0.1], [0.2, 0.2], [1e-3, 0]])
    >>> point_triangle_within_planes(p, o, b, c, np.full(2, 1e-2))
    array([ True, False])
    """
    u, v, w = b - a, c - a, p - a
    n = _cross_p(u, v)
    nn = _dot_p(n, n)
    nl = np.sqrt(nn)
    uu, vv = _dot_p(u, u), _dot_p(v, v)
    with np.errstate(divide="ignore", invalid="ignore"):
        beta = _dot_p(n, _cross_p(w, v))
        beta /= nn
        gamma = _dot_p(n, _cross_p(u, w))
        gamma /= nn
        plane = np.abs(_dot_p(n, w))
        plane /= nl
    alpha = 1.0 - beta
    alpha -= gamma
    good = nn > 1e-24 * uu * vv
    inside = good & (alpha >= 0) & (beta >= 0) & (gamma >= 0)
    cb = c - b
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        far_edge = (alpha < 0) & (-alpha * nl > tol * np.sqrt(_dot_p(cb, cb)))
        far_edge |= (beta < 0) & (-beta * nl > tol * np.sqrt(vv))
        far_edge |= (gamma < 0) & (-gamma * nl > tol * np.sqrt(uu))
    far = good & ~inside & ((plane > tol) | far_edge)
    out = inside & (plane <= tol)
    rest = np.flatnonzero(~inside & ~far)
    if len(rest):
        out[rest] = point_triangle_distance(p[:, rest].T, a[:, rest].T, b[:, rest].T,
                                            c[:, rest].T) <= tol[rest]
    return out


def segment_segment_within_planes(a, b, c, d, tol):
    """:func:`segment_segment_within` on coordinate planes, (3, R) each, with one more
    early decision.

    Where the lines' closest points ``(s, t)`` lie outside the segments, the
    squared distance ``|w + s u - t v|**2`` is a convex quadratic with its
    minimum there, so over the segments (``0 <= s <= 1``) it is at least the
    lines' plus ``ds**2 (|u|**2 |v|**2 - (u.v)**2) / |v|**2``, ``ds`` the
    distance of ``s`` from [0, 1] (the same for ``t``, with ``|u|**2``).
    Where that bound is above ``2 tol`` and the lines are at least 0.01 rad
    from parallel (``s`` and ``t`` are then accurate to about 1e-11 of the
    query's size), the segments are farther than ``tol``: at a root of the
    edge-edge cubic the lines meet, so this decides the misses that pass an
    end, which the line distance cannot.

    >>> a, b = np.zeros((3, 1)), np.array([[1.0], [0], [0]])
    >>> segment_segment_within_planes(a, b, np.array([[0.5], [-1], [1e-3]]),
    ...                               np.array([[0.5], [1], [1e-3]]), np.array([1e-2]))
    array([ True])
    """
    u, v, w = b - a, d - c, a - c
    uu, uv, vv, uw, vw = _dot_p(u, u), _dot_p(u, v), _dot_p(v, v), _dot_p(u, w), _dot_p(v, w)
    den = uu * vv
    uuvv = den.copy()
    den -= uv * uv
    with np.errstate(divide="ignore", invalid="ignore"):
        s = uv * vw
        s -= vv * uw
        s /= den
        t = uu * vw
        t -= uv * uw
        t /= den
    good = den > 1e-24 * uuvv
    s0, t0 = np.where(good, s, 0.0), np.where(good, t, 0.0)
    gap = w + s0 * u
    gap -= t0 * v
    line = np.sqrt(_dot_p(gap, gap))
    interior = good & (s > 0) & (s < 1) & (t > 0) & (t < 1)
    out = interior & (line <= tol)
    decided = interior | (good & (line > tol))
    wide = ~decided & (den > 1e-4 * uuvv)
    if wide.any():
        ds = np.maximum(np.maximum(s - 1.0, -s), 0.0)
        dt = np.maximum(np.maximum(t - 1.0, -t), 0.0)
        tt = 4.0 * tol * tol
        with np.errstate(invalid="ignore", over="ignore"):
            far = (ds * ds * den > tt * vv) | (dt * dt * den > tt * uu)
        decided |= wide & far
    rest = np.flatnonzero(~decided)
    if len(rest):
        out[rest] = segment_segment_distance(a[:, rest].T, b[:, rest].T, c[:, rest].T,
                                             d[:, rest].T) <= tol[rest]
    return out


def segment_segment_distance(a, b, c, d):
    """Distance between segments ``ab`` and ``cd``; (R, D) each, D = 2 or 3 -> (R,).

    The smallest of the four endpoint-segment distances and, where the
    closest points of the two lines lie inside both segments, the distance of
    the lines (in 2D: 0 where the segments cross properly).

    >>> segment_segment_distance(np.array([[0.0, 0, 0]]), np.array([[1.0, 0, 0]]),
    ...                          np.array([[0.5, -1, 2]]), np.array([[0.5, 1, 2]]))
    array([2.])
    """
    ends = np.minimum(np.minimum(point_segment_distance(a, c, d), point_segment_distance(b, c, d)),
                      np.minimum(point_segment_distance(c, a, b), point_segment_distance(d, a, b)))
    u, v, w = b - a, d - c, a - c
    if a.shape[-1] == 2:
        o1, o2 = _cross2(u, c - a), _cross2(u, d - a)
        o3, o4 = _cross2(v, a - c), _cross2(v, b - c)
        cross = (o1 * o2 < 0) & (o3 * o4 < 0)
        return np.where(cross, 0.0, ends)
    uu, uv, vv, uw, vw = _dot(u, u), _dot(u, v), _dot(v, v), _dot(u, w), _dot(v, w)
    den = uu * vv - uv * uv
    with np.errstate(divide="ignore", invalid="ignore"):
        s = (uv * vw - vv * uw) / den
        t = (uu * vw - uv * uw) / den
    ok = (den > 1e-24 * uu * vv) & (s > 0) & (s < 1) & (t > 0) & (t < 1)
    s = np.where(ok, s, 0.0)
    t = np.where(ok, t, 0.0)
    gap = w + s[..., None] * u - t[..., None] * v
    line = np.sqrt(_dot(gap, gap))
    return np.where(ok, np.minimum(line, ends), ends)


def triangles_intersect(tri_a, tri_b, eps=0.0):
    """Moller's static triangle-triangle test, vectorised: do ``tri_a[k]``, ``tri_b[k]`` meet?

    Parameters
    ----------
    tri_a, tri_b : (R, 3, 3) float64
        Triangles, vertex-major.
    eps : float
        Signed distances to the other plane below ``eps`` (relative to the
        pair's size, and never below 1e-12 of it: rounding) count as zero, so
        touching counts as meeting.

    Returns
    -------
    (R,) bool

    Notes
    -----
    Each triangle's vertices are tested against the other's plane (all on one
    side: no intersection); otherwise both triangles cut the planes' common
    line in an interval, and they meet iff the intervals overlap. Coplanar
    pairs are tested in 2D (an edge pair crossing or a vertex inside).

    Examples
    --------
    >>> a = np.array([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]])
    >>> b = np.array([[[0.2, 0.2, -1], [0.2, 0.2, 1], [2, 2, 0]]])
    >>> triangles_intersect(a, b), triangles_intersect(a, b + [0, 0, 5])
    (array([ True]), array([False]))
    """
    ta = np.asarray(tri_a, dtype=np.float64)
    tb = np.asarray(tri_b, dtype=np.float64)
    org = ta[:, :1, :]
    ta, tb = ta - org, tb - org
    size = np.maximum(np.abs(ta).max(axis=(1, 2)), np.abs(tb).max(axis=(1, 2)))
    size = np.maximum(size, np.finfo(np.float64).tiny)
    tol = eps * size

    def plane_dists(t, o):
        n = np.cross(t[:, 1] - t[:, 0], t[:, 2] - t[:, 0])
        nl = np.sqrt(_dot(n, n))
        with np.errstate(divide="ignore", invalid="ignore"):
            nu = n / nl[:, None]
        d = np.einsum("rj,rij->ri", nu, o - t[:, :1, :])
        d = np.where(np.abs(d) <= np.maximum(tol, 1e-12 * size)[:, None], 0.0, d)
        return nu, d, nl

    na, db, nla = plane_dists(ta, tb)  # tb's vertices vs ta's plane
    nb, da, nlb = plane_dists(tb, ta)
    sep = np.all(db > 0, axis=1) | np.all(db < 0, axis=1) | np.all(da > 0, axis=1) | np.all(
        da < 0, axis=1)
    # coplanar: the other's vertices on the plane up to rounding, or parallel planes
    flat = 1e-12 * size
    par = _norm3(np.cross(np.nan_to_num(na), np.nan_to_num(nb))) <= 1e-12
    copl = (np.all(np.abs(db) <= flat[:, None], axis=1) | (par & ~sep)
            | ~np.isfinite(db).all(axis=1) | ~np.isfinite(da).all(axis=1))
    out = np.zeros(len(ta), dtype=bool)
    copl &= ~sep
    gen = ~sep & ~copl
    if gen.any():
        out[gen] = _interval_overlap(ta[gen], tb[gen], na[gen], nb[gen], da[gen], db[gen])
    if copl.any():
        out[copl] = _coplanar(ta[copl], tb[copl], na[copl], np.maximum(tol, flat)[copl])
    return out


def _norm3(x):
    return np.sqrt(_dot(x, x))


def _interval(tri, d, axis):
    """The interval a triangle cuts on the planes' line (projected on ``axis``)."""
    p = tri[np.arange(len(tri))[:, None], :, axis[:, None]][:, 0, :]  # (R, 3)
    lo = np.full(len(tri), np.inf)
    hi = np.full(len(tri), -np.inf)
    for i, j in ((0, 1), (1, 2), (2, 0)):
        di, dj = d[:, i], d[:, j]
        on = di == 0
        lo = np.where(on, np.minimum(lo, p[:, i]), lo)
        hi = np.where(on, np.maximum(hi, p[:, i]), hi)
        cut = di * dj < 0
        with np.errstate(divide="ignore", invalid="ignore"):
            x = p[:, i] + (p[:, j] - p[:, i]) * di / (di - dj)
        lo = np.where(cut, np.minimum(lo, x), lo)
        hi = np.where(cut, np.maximum(hi, x), hi)
    return lo, hi


def _interval_overlap(ta, tb, na, nb, da, db):
    line = np.cross(na, nb)
    axis = np.argmax(np.abs(line), axis=1)
    alo, ahi = _interval(ta, da, axis)
    blo, bhi = _interval(tb, db, axis)
    return (alo <= bhi) & (blo <= ahi)


def _coplanar(ta, tb, n, tol):
    n = np.where(np.isfinite(n), n, 0.0)
    drop = np.argmax(np.abs(n), axis=1)
    keep = np.array([[1, 2], [0, 2], [0, 1]])[drop]  # (R, 2)
    r = np.arange(len(ta))[:, None, None]
    a2 = ta[r, np.arange(3)[None, :, None], keep[:, None, :]]
    b2 = tb[r, np.arange(3)[None, :, None], keep[:, None, :]]
    hit = np.zeros(len(ta), dtype=bool)
    for i in range(3):
        for j in range(3):
            hit |= segment_segment_distance(a2[:, i], a2[:, (i + 1) % 3], b2[:, j],
                                            b2[:, (j + 1) % 3]) <= tol
        hit |= point_triangle_distance(a2[:, i], b2[:, 0], b2[:, 1], b2[:, 2]) <= tol
        hit |= point_triangle_distance(b2[:, i], a2[:, 0], a2[:, 1], a2[:, 2]) <= tol
    return hit
