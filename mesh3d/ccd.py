"""Continuous collision detection of linearly moving triangles (thesis chapter 7, appendix C).

Every vertex moves on a straight line from its position at ``t = 0`` to its
position at ``t = 1``. A point ``p`` meets the plane of a triangle ``abc``
where the triple product

    f(t) = ((b - a) x (c - a)) . (p - a)        (thesis eq. 7.6, 7.8)

vanishes, and two lines ``ab``, ``cd`` meet where
``f(t) = ((b - a) x (d - c)) . (c - a)`` does (eq. 7.9). With ``u = b - a``,
``v = c - a`` (or ``d - c``), ``w = p - a`` (or ``c - a``) moving linearly,
``n(t) = u(t) x v(t) = n0 + n1 t + n2 t**2`` (the t-variant cross product,
eq. 7.1) and ``f(t) = n(t) . w(t)`` is the cubic
``n0.w0 + (n1.w0 + n0.dw) t + (n2.w0 + n1.dw) t**2 + n2.dw t**3``
(:func:`collision_cubic`). The special cases of tables 7.1 and 7.2 lower its
degree with exactly zero coefficients: a static or translating plane or line
makes ``n1``, ``n2`` vanish, and the reference vertex is chosen so that a
point (or edge end) moving like a vertex of the plane makes ``dw = 0``.

The earliest contact is then found in three steps (:mod:`mesh3d.ccd_poly`):

1. early rejects (Bernstein coefficients of ``f`` all of one sign; appendix
   C's monotone-with-equal-end-signs test);
2. the times where ``|f| <= eps`` (``eps`` a bound on ``f``'s rounding error),
   at most three intervals in order, by Newton's method in a bisection
   bracket on the monotone pieces between ``f``'s critical points (deflation
   by Horner's scheme starts the next root);
3. the inside test at each root in order: the 3D distance of the point to the
   triangle (of the two segments) at the root, which must be at most the
   near-miss tolerance plus the distance the primitives can move within the
   root's uncertainty.

Speed: queries go in blocks of :data:`CHUNK`, each on coordinate planes
(contiguous (K,) arrays per coordinate, no (K, 3) temporaries). After the
rejects, the usual rows (every monotone piece of ``f`` either clear of
``[-eps, eps]`` or crossing it with ``|f| > eps`` at both ends) take the fast
path: piece by piece in time order, only on the rows still without a contact,
one Newton root (:func:`mesh3d.ccd_poly.newton_band`, its band's ends checked
as in step 2) and one distance test at the band's middle. The other rows (an
end of a piece within ``eps``, a band the check does not confirm, a band too
wide for one test) are gathered from all blocks and take the careful path
above, so the answer is the same either way (the tests compare them).

Where ``|f| <= eps`` holds on a long interval (the cubic is identically zero
up to rounding: coplanar motion, edges staying parallel, no motion) the root
can be anywhere in it, and the test reduces to the 2D problem in the common
plane: the point is in the triangle at the interval's start, or enters it by
crossing an edge's line; the edges meet at the start, or an end crosses the
other edge's line. Crossing a line is a quadratic (a component of the cross
product of the edge and the point's offset; the plane may turn, so it is
taken in 3D), each root checked with the 3D distance, less the distance off
the plane that ``|f| <= eps`` allows (at most the near-miss tolerance).
Collinear motion reduces once more, to 1D: the point passes an edge's end (a
linear equation).

Tolerance
---------
All tolerances are relative to the query's size ``S``, the largest distance
of its points (at ``t = 0`` and ``t = 1``) from the triangle's first vertex
(the first edge's first end) at ``t = 0``. A contact is never
missed and never reported later than it happens. A reported contact means
the primitives come within ``2 * NEAR * S`` (``NEAR = 1e-9``) of each other
at a time in ``[toi, toi + uncertainty]`` (plus rounding, ~1e-14 S), so near
misses closer than that may be reported; misses farther than ``3 * NEAR * S``
(the coplanar families: 2 for the root's band, 1 for the off-plane allowance)
never are. One theoretical gap: in a wide band of a sliver triangle (area
below about ``1e-5 S**2``) or of edges within about 1e-5 rad of parallel,
a contact that exists only at an exact root, with the primitives farther
than the tolerance apart at every candidate time, is not seen.
"""

from collections import namedtuple

import numpy as np

from mesh3d.ccd_geom import (
    point_triangle_distance,
    point_triangle_within,
    point_triangle_within_planes,
    segment_segment_distance,
    segment_segment_within,
    segment_segment_within_planes,
)
from mesh3d.ccd_poly import UNIT, bands, bernstein, monotone_pieces, newton_band, rejects_planes
from mesh3d.errors import InvalidMeshError

__all__ = [
    "CCD",
    "Contact",
    "KEPS",
    "NEAR",
    "candidate_pairs",
    "collision_cubic",
    "edge_edge",
    "edge_edge_cubic",
    "first_contact",
    "point_triangle",
    "point_triangle_cubic",
    "triangle_triangle",
]

#: Near-miss tolerance: distances below ``NEAR * S`` may count as contact
#: (``S`` the query's size). Belongs in growmorph.tolerance when it is shared.
NEAR = 1e-9
#: The rounding bound of ``f`` is ``KEPS * unit roundoff * |u| |v| |w|`` (the
#: magnitudes of the three vectors over the motion): a margin of about 40 over the measured
#: worst error (0.4 u |u||v||w| on random queries, exact arithmetic).
KEPS = 16.0

_TINY = float(np.finfo(np.float64).tiny)
#: Queries are solved in blocks of this many (see :func:`_solve`).
CHUNK = 8192
#: first_contact cuts [0, 1] into at most this many time slabs.
MAX_SLABS = 16

#: ``hit`` (K,) bool and ``toi`` (K,) float64 (``inf`` where no hit).
CCD = namedtuple("CCD", ["hit", "toi"])
#: The earliest contact of a morph: ``time`` in [0, 1] and the two face indices.
Contact = namedtuple("Contact", ["time", "faces"])

_PT, _EE = 0, 1
#: 2D events (edge start, edge end, point) in the vertex order of each kind:
#: point-triangle [p, a, b, c], edge-edge [a, b, c, d].
_EVENTS = {_PT: ((1, 2, 0), (2, 3, 0), (3, 1, 0)),
           _EE: ((0, 1, 2), (0, 1, 3), (2, 3, 0), (2, 3, 1))}


def _norm(x):
    return np.sqrt(np.einsum("...i,...i->...", x, x))


def _check(args, names):
    """Convert and check (K, 3) position arrays; broadcast them; (8, K, 3)."""
    out = []
    for name, x in zip(names, args):
        try:
            a = np.asarray(x, dtype=np.float64)
        except (TypeError, ValueError) as err:
            raise InvalidMeshError(f"{name}: expected an array of 3D points, got "
                                   f"{type(x).__name__}") from err
        if a.ndim not in (1, 2):
            raise InvalidMeshError(f"{name}: expected shape (K, 3), got ndim {a.ndim}")
        if a.shape[-1] != 3:
            raise InvalidMeshError(f"{name}: expected shape (K, 3), got {a.shape}")
        out.append(a.reshape(-1, 3))
    try:
        out = np.broadcast_arrays(*out)
    except ValueError as err:
        shapes = ", ".join(str(a.shape) for a in out)
        raise InvalidMeshError(f"positions: expected one length K for all, got {shapes}") from err
    arr = np.stack(out)
    if not np.isfinite(arr).all():
        bad = [n for n, a in zip(names, arr) if not np.isfinite(a).all()]
        raise InvalidMeshError(f"{', '.join(bad)}: expected finite coordinates, got NaN or inf")
    return arr


def collision_cubic(u0, du, v0, dv, w0, dw):
    """Coefficients of ``f(t) = (u(t) x v(t)) . w(t)`` for linear ``u, v, w``.

    Parameters
    ----------
    u0, du, v0, dv, w0, dw : (K, 3) float64
        Each vector at ``t = 0`` and its change over ``[0, 1]``.

    Returns
    -------
    (K, 4) float64
        ``c[:, k]`` multiplies ``t**k``: ``n0.w0``, ``n1.w0 + n0.dw``,
        ``n2.w0 + n1.dw``, ``n2.dw`` with ``n(t) = n0 + n1 t + n2 t**2`` the
        t-variant cross product (eq. 7.1).

    Examples
    --------
    >>> e = np.eye(3)[None]
    >>> collision_cubic(e[:, 0], 0 * e[:, 0], e[:, 1], 0 * e[:, 0], -e[:, 2], 2 * e[:, 2])
    array([[-1.,  2.,  0.,  0.]])
    """
    n0 = np.cross(u0, v0)
    n1 = np.cross(u0, dv) + np.cross(du, v0)
    n2 = np.cross(du, dv)
    d = np.einsum
    return np.stack([d("ij,ij->i", n0, w0), d("ij,ij->i", n1, w0) + d("ij,ij->i", n0, dw),
                     d("ij,ij->i", n2, w0) + d("ij,ij->i", n1, dw), d("ij,ij->i", n2, dw)],
                    axis=1)


def _setup(kind, arr):
    """Relative positions X0 (K, 4, 3), motions D (K, 4, 3), cubic (K, 4), eps, S, V.

    ``arr`` is (8, K, 3) in the argument order (point or edge ends at t = 0
    and t = 1); positions are taken relative to the first triangle vertex
    (first edge end) at t = 0. See :func:`_planes`.
    """
    XT, DT, cub, eps, S, V, _ = _planes(kind, arr)
    return XT.transpose(2, 0, 1), DT.transpose(2, 0, 1), cub.T, eps, S, V


def _planes(kind, arr):
    """The query on coordinate planes: XT, DT (4, 3, K), the cubic (4, K), eps, S, V, delta.

    ``XT[j, i]`` is coordinate ``i`` of point ``j`` at ``t = 0`` relative to
    the origin (the triangle's first vertex, the first edge's first end, at
    ``t = 0``), ``DT[j, i]`` its motion over [0, 1]; ``cub[k]`` multiplies
    ``t**k``. Contiguous (K,) planes throughout: no (K, 3) temporaries.
    """
    A = arr.transpose(0, 2, 1)  # (8, 3, K) view
    x0, x1 = A[0::2], A[1::2]
    org = x0[1] if kind == _PT else x0[0]
    XT = x0 - org[None]
    DT = x1 - x0
    XE = x1 - org[None]

    def norms(Z):
        q = Z[:, 0] * Z[:, 0]
        q += Z[:, 1] * Z[:, 1]
        q += Z[:, 2] * Z[:, 2]
        return np.sqrt(q, out=q)

    nX, nD, nE = norms(XT), norms(DT), norms(XE)  # (4, K)
    S = np.maximum(np.maximum(nX.max(axis=0), nE.max(axis=0)), _TINY)
    if kind == _PT:
        V = nD[0] + nD[1:].max(axis=0)
    else:
        V = nD[:2].max(axis=0) + nD[2:].max(axis=0)
    cub, eps = _cubic(kind, XT, DT, nX, nD)
    delta = nX.max(axis=0)
    delta += nD.max(axis=0)
    delta += S
    delta *= 64.0 * UNIT
    delta += NEAR * S
    return XT, DT, cub, eps, S, V, delta


def _cubic_rows(XT, DT, nX, nD, iu, iv, iw):
    """The cubic (4, R) and its bound from component-major (4, 3, R) positions and motions.

    ``iu, iv, iw`` are (start, end) point indices of the vectors u, v, w.
    """
    def vec(i):
        m = nX[i[1]] + nX[i[0]]
        m += nD[i[1]]
        m += nD[i[0]]
        return XT[i[1]] - XT[i[0]], DT[i[1]] - DT[i[0]], m

    (ux, uy, uz), (dux, duy, duz), mu = vec(iu)
    (vx, vy, vz), (dvx, dvy, dvz), mv = vec(iv)
    w, dw, mw = vec(iw)

    def cross(ay, az, by, bz):
        r = ay * bz
        r -= az * by
        return r

    n0 = (cross(uy, uz, vy, vz), cross(uz, ux, vz, vx), cross(ux, uy, vx, vy))
    n1 = []
    for (ay, az, by, bz, cy, cz, ey, ez) in ((uy, uz, dvy, dvz, duy, duz, vy, vz),
                                           (uz, ux, dvz, dvx, duz, dux, vz, vx),
                                           (ux, uy, dvx, dvy, dux, duy, vx, vy)):
        r = cross(ay, az, by, bz)
        r += cross(cy, cz, ey, ez)
        n1.append(r)
    n2 = (cross(duy, duz, dvy, dvz), cross(duz, dux, dvz, dvx), cross(dux, duy, dvx, dvy))

    cub = np.empty((4,) + ux.shape)

    def dot(out, a, b):
        np.multiply(a[0], b[0], out=out)
        out += a[1] * b[1]
        out += a[2] * b[2]
        return out

    dot(cub[0], n0, w)
    dot(cub[1], n1, w)
    cub[1] += dot(cub[3], n0, dw)
    dot(cub[2], n2, w)
    cub[2] += dot(cub[3], n1, dw)
    dot(cub[3], n2, dw)
    mu *= mv
    mu *= mw
    mu *= KEPS * UNIT
    mu += _TINY
    return cub, mu


def _cubic(kind, XT, DT, nX, nD):
    """The collision cubic (4, K) and its rounding bound (K,); (4, 3, K) inputs."""
    def same(i, j):
        e = DT[i, 0] == DT[j, 0]
        e &= DT[i, 1] == DT[j, 1]
        e &= DT[i, 2] == DT[j, 2]
        return e

    if kind == _PT:  # points p, a, b, c
        # Reference vertex: one of a, b, c moving like p makes dw = 0 (table
        # 7.1's last case, one degree less); the cyclic order keeps f the same.
        cub, eps = _cubic_rows(XT, DT, nX, nD, (1, 2), (1, 3), (1, 0))
        s0 = [None, same(1, 0), same(2, 0), same(3, 0)]
        if s0[2].any() or s0[3].any():
            for ref, nxt, nn in ((2, 3, 1), (3, 1, 2)):
                m = s0[ref] & ~s0[1]
                if ref == 3:
                    m &= ~s0[2]
                k = np.flatnonzero(m)
                if len(k):
                    cub[:, k], eps[k] = _cubic_rows(XT[:, :, k], DT[:, :, k], nX[:, k],
                                                    nD[:, k], (ref, nxt), (ref, nn), (ref, 0))
    else:  # points a, b, c, d
        # w from an end of ab to an end of cd moving alike, if any (dw = 0)
        cub, eps = _cubic_rows(XT, DT, nX, nD, (0, 1), (2, 3), (0, 2))
        taken = same(0, 2)
        for i, j in ((0, 3), (1, 2), (1, 3)):
            sij = same(i, j)
            if not sij.any():
                continue
            k = np.flatnonzero(sij & ~taken)
            taken |= sij
            if len(k):
                cub[:, k], eps[k] = _cubic_rows(XT[:, :, k], DT[:, :, k], nX[:, k], nD[:, k],
                                                (0, 1), (2, 3), (i, j))
    return cub, eps


def _at(X0, D, t):
    return X0 + t[:, None, None] * D


def _dist(kind, Y, feps=None, cap=None):
    """Distance of the two primitives, positions Y (R, 4, 3).

    With ``feps`` (R,), the rounding bound of the collision cubic, the
    distance is lowered by ``2 feps / |n|`` (``n`` the triangle's or the two
    edges' normal at that time), at most by ``cap``: how far from the common
    plane the primitives may be while ``|f| <= feps``, the allowance for the
    coplanar families, where the exact root is anywhere in the band. The cap
    (the near-miss tolerance) keeps parallel edges and slivers, whose ``n``
    vanishes, from counting as touching.
    """
    if kind == _PT:
        d = point_triangle_distance(Y[:, 0], Y[:, 1], Y[:, 2], Y[:, 3])
    else:
        d = segment_segment_distance(Y[:, 0], Y[:, 1], Y[:, 2], Y[:, 3])
    if feps is None:
        return d
    if kind == _PT:
        n = np.cross(Y[:, 2] - Y[:, 1], Y[:, 3] - Y[:, 1])
    else:
        n = np.cross(Y[:, 1] - Y[:, 0], Y[:, 3] - Y[:, 2])
    with np.errstate(divide="ignore"):
        return d - np.minimum(2.0 * feps / _norm(n), cap)


def _earliest(kind, X0, D, lo, hi, c, eps, delta, V, wide_solver, feps=None):
    """Earliest time in the bands of ``c`` on [lo, hi] that passes the check, or inf."""
    valid, ta, tb = bands(c, eps, lo, hi)
    best = np.full(len(c), np.inf)
    for j in range(3):
        open_ = valid[:, j] & np.isinf(best)
        w = tb[:, j] - ta[:, j]
        slack = 0.5 * V * w
        narrow = open_ & (slack <= delta)
        k = np.flatnonzero(narrow)
        if len(k):
            tm = 0.5 * (ta[k, j] + tb[k, j])
            Y = _at(X0[k], D[k], tm)
            if feps is None:  # the usual case: decided early mostly
                within = point_triangle_within if kind == _PT else segment_segment_within
                ok = within(Y[:, 0], Y[:, 1], Y[:, 2], Y[:, 3], delta[k] + slack[k])
            else:
                ok = _dist(kind, Y, feps[k], delta[k]) <= delta[k] + slack[k]
            best[k[ok]] = ta[k[ok], j]
        k = np.flatnonzero(open_ & ~narrow)
        if len(k):
            best[k] = wide_solver(k, ta[k, j], tb[k, j])
    return best


def _solve(kind, arr, fast=True):
    """The earliest contact of each query, ``arr`` (8, K, 3); ``fast=False`` takes the
    careful path (:func:`_earliest`) for every row (the tests compare the two).

    Long inputs go in blocks of ``CHUNK`` queries: the temporaries stay small
    (in cache, and reused by the allocator instead of mapped afresh). The rows
    the fast path leaves (degenerate ones) are gathered from all blocks and
    solved in one call of the careful path.
    """
    K = arr.shape[1]
    toi = np.empty(K)
    slow = []
    for i in range(0, max(K, 1), CHUNK):
        t, rows, data = _solve_block(kind, arr[:, i:i + CHUNK], fast)
        toi[i:i + len(t)] = t
        if len(rows):
            slow.append((rows + i, data))
    if slow:
        rows = np.concatenate([r for r, _ in slow])
        data = [np.concatenate([d[j] for _, d in slow], axis=-1) for j in range(6)]
        toi[rows] = _careful(kind, *data)
    return CCD(np.isfinite(toi), toi)


def _careful(kind, XT, DT, cub, eps, delta, V):
    """:func:`_earliest` on [0, 1] (bands, then 2D and 1D events) for rows given as planes."""
    Xs = XT.transpose(2, 0, 1)  # (n, 4, 3)
    Ds = DT.transpose(2, 0, 1)

    def wide(k, lo, hi):
        return _events(kind, Xs[k], Ds[k], lo, hi, delta[k], V[k], eps[k])

    n = len(eps)
    return _earliest(kind, Xs, Ds, np.zeros(n), np.ones(n), np.ascontiguousarray(cub.T), eps,
                     delta, V, wide)


def _solve_block(kind, arr, fast):
    """One block: ``(toi, slow rows, their planes)``; ``toi`` is final except on the slow rows."""
    XT, DT, cub, eps, S, V, delta = _planes(kind, arr)
    K = XT.shape[-1]
    live = ~rejects_planes(cub[0], cub[1], cub[2], cub[3], eps)
    if live.all():
        rows = None
    else:
        rows = np.flatnonzero(live)
        if len(rows) == 0:
            return np.full(K, np.inf), rows, None
        XT, DT, cub, eps, V, delta = (XT[:, :, rows], DT[:, :, rows], cub[:, rows], eps[rows],
                                      V[rows], delta[rows])
    R = XT.shape[-1]
    if fast:
        t, slow = _fast_earliest(kind, XT, DT, cub, eps, delta, V)
        slow = np.flatnonzero(slow)
    else:
        t, slow = np.full(R, np.inf), np.arange(R)
    data = None
    if len(slow):
        data = (XT[:, :, slow], DT[:, :, slow], cub[:, slow], eps[slow], delta[slow], V[slow])
    if rows is None:
        return t, slow, data
    toi = np.full(K, np.inf)
    toi[rows] = t
    return toi, rows[slow], data


def _fast_earliest(kind, XT, DT, c, eps, delta, V):
    """:func:`_earliest` on [0, 1] for the usual rows, piece by piece, only where still open.

    Every monotone piece of ``f`` either keeps ``|f| > eps`` or changes sign
    clearly (``|f| > eps`` at both ends); the band of each such piece comes
    from :func:`newton_band`, and is narrow enough to be decided by one
    distance test at its middle. Pieces are taken in time order, each only on
    the rows without a contact yet (the arrays compressed to them). Rows
    outside the usual case (an end of a piece within ``eps``, a band not
    confirmed, a wide band) are flagged: the caller solves them with
    :func:`_earliest`. ``XT, DT`` (4, 3, R), ``c`` (4, R). Returns ``(toi, slow)``.
    """
    R = c.shape[1]
    c0, c1, c2, c3 = c
    k1, k2 = monotone_pieces(c0, c1, c2, c3)
    f0 = c0
    fa = _horner4(c0, c1, c2, c3, k1)
    fb = _horner4(c0, c1, c2, c3, k2)
    f1 = ((c3 + c2) + c1) + c0  # Horner at t = 1
    neps = -eps
    pieces = ((None, k1, f0, fa, None), (k1, k2, fa, fb, k2 > k1), (k2, None, fb, f1, k2 < 1))
    slow = np.zeros(R, dtype=bool)
    info = []
    for lo, hi, flo, fhi, exists in pieces:
        up = fhi >= flo
        s = np.where(up, 1.0, -1.0)
        glo = np.where(up, flo, -flo)
        ghi = np.where(up, fhi, -fhi)
        clear = (glo < neps) & (ghi > eps)
        none = (glo > eps) | (ghi < neps)
        if exists is not None:
            clear &= exists
            none |= ~exists
        slow |= ~(clear | none)
        info.append((lo, hi, s, glo, ghi, clear))
    best = np.full(R, np.inf)
    open_ = ~slow
    within = point_triangle_within_planes if kind == _PT else segment_segment_within_planes
    for lo, hi, s, glo, ghi, clear in info:
        k = np.flatnonzero(open_ & clear)
        if len(k) == 0:
            continue
        ek = eps[k]
        lk = np.zeros(len(k)) if lo is None else lo[k]
        hk = np.ones(len(k)) if hi is None else hi[k]
        ok, ta, tb = newton_band(c0[k], c1[k], c2[k], c3[k], s[k], lk, hk, glo[k], ghi[k], ek)
        slack = tb - ta
        slack *= 0.5 * V[k]
        dk = delta[k]
        ok &= slack <= dk
        if not ok.all():
            bad = k[~ok]
            slow[bad] = True
            open_[bad] = False
            k, ta, tb, slack, dk = k[ok], ta[ok], tb[ok], slack[ok], dk[ok]
            if len(k) == 0:
                continue
        tm = ta + tb
        tm *= 0.5
        Y = DT[:, :, k]
        Y *= tm
        Y += XT[:, :, k]
        dk += slack
        hit = within(Y[0], Y[1], Y[2], Y[3], dk)
        kh = k[hit]
        best[kh] = ta[hit]
        open_[kh] = False
    return best, slow


def _horner4(c0, c1, c2, c3, t):
    return ((c3 * t + c2) * t + c1) * t + c0


def _cross2(x, y):
    return x[..., 0] * y[..., 1] - x[..., 1] * y[..., 0]


def _line_component(a0, da, q0, dq):
    """The collinearity polynomial of a point and a line, (R, 4): the 2D cross
    product, or in 3D the component of the cross product with the largest
    coefficients (it vanishes whenever the point is on the line)."""
    if a0.shape[-1] == 2:
        c = np.stack([_cross2(a0, q0), _cross2(a0, dq) + _cross2(da, q0), _cross2(da, dq)], axis=1)
    else:
        c = np.stack([np.cross(a0, q0), np.cross(a0, dq) + np.cross(da, q0), np.cross(da, dq)],
                     axis=1)  # (R, 3 coefficients, 3 axes)
        axis = np.argmax(np.abs(c).sum(axis=1), axis=1)
        c = c[np.arange(len(c)), :, axis]
    return np.concatenate([c, np.zeros((len(c), 1))], axis=1)


def _events(kind, Y0, E, lo, hi, delta, V, feps):
    """Earliest contact in [lo, hi] where ``|f| <= feps`` throughout: the 2D problem.

    The primitives stay (nearly) coplanar, in a plane that may turn (or, for
    parallel edges, in no one plane), so contact starts at ``lo`` or when a
    point (an end) crosses an edge's line: a component of their cross
    product vanishes (a quadratic; the component with the largest
    coefficients). Each such time is checked with the 3D distance, less the
    off-plane allowance of ``feps``. Y0, E (R, 4, 3).
    """
    best = np.where(_dist(kind, _at(Y0, E, lo), feps, delta) <= delta, lo, np.inf)
    for i0, i1, q in _EVENTS[kind]:
        todo = np.flatnonzero(best > lo)  # a later event can still come earlier
        if len(todo) == 0:
            break
        y0, e = Y0[todo], E[todo]
        c = _line_component(y0[:, i1] - y0[:, i0], e[:, i1] - e[:, i0],
                            y0[:, q] - y0[:, i0], e[:, q] - e[:, i0])
        m = _norm(y0[:, [i0, i1, q]]).sum(axis=1) + _norm(e[:, [i0, i1, q]]).sum(axis=1)
        eps = KEPS * UNIT * m * m + _TINY
        dl, vl, fl = delta[todo], V[todo], feps[todo]

        def wide(k, lo1, hi1, y0=y0, e=e, dl=dl, vl=vl, fl=fl, ev=(i0, i1, q)):
            return _collinear(kind, y0[k], e[k], lo1, hi1, dl[k], vl[k], fl[k], ev)

        t = _earliest(kind, y0, e, lo[todo], hi[todo], c, eps, dl, vl, wide, fl)
        best[todo] = np.minimum(best[todo], t)
    return best


def _collinear(kind, Y0, E, lo, hi, delta, V, feps, event):
    """Earliest contact in [lo, hi] while a point stays on an edge's line: 1D.

    The point enters the edge through one of its ends: where its coordinate
    along the line passes the end's (a linear equation).
    """
    i0, i1, q = event
    best = np.where(_dist(kind, _at(Y0, E, lo), feps, delta) <= delta, lo, np.inf)
    Ym = _at(Y0, E, 0.5 * (lo + hi))
    line = Ym[:, i1] - Ym[:, i0]
    alt = Ym[:, q] - Ym[:, i0]
    line = np.where((_norm(line) >= _norm(alt))[:, None], line, alt)
    ln = _norm(line)
    unit = np.eye(Y0.shape[-1])[0]
    line = np.where(ln[:, None] > 0, line / np.where(ln > 0, ln, 1.0)[:, None], unit)
    for end in (i0, i1):
        todo = np.flatnonzero(best > lo)  # a later event can still come earlier
        if len(todo) == 0:
            break
        y0, e, ll = Y0[todo], E[todo], line[todo]
        c0 = np.einsum("ij,ij->i", ll, y0[:, q] - y0[:, end])
        c1 = np.einsum("ij,ij->i", ll, e[:, q] - e[:, end])
        z = np.zeros(len(todo))
        c = np.stack([c0, c1, z, z], axis=1)
        m = (_norm(y0[:, q]) + _norm(y0[:, end]) + _norm(e[:, q]) + _norm(e[:, end]))
        eps = KEPS * UNIT * m + _TINY
        dl, vl, fl = delta[todo], V[todo], feps[todo]

        def wide(k, lo1, hi1, y0=y0, e=e, dl=dl, fl=fl):
            # the point moves with the edge's end: touching from the band's start on
            d = _dist(kind, _at(y0[k], e[k], lo1), fl[k], dl[k])
            return np.where(d <= dl[k], lo1, np.inf)

        t = _earliest(kind, y0, e, lo[todo], hi[todo], c, eps, dl, vl, wide, fl)
        best[todo] = np.minimum(best[todo], t)
    return best


def point_triangle(p0, p1, a0, a1, b0, b1, c0, c1):
    """Earliest time a linearly moving point touches a linearly moving triangle.

    Parameters
    ----------
    p0, p1 : (K, 3) float64
        The point at ``t = 0`` and ``t = 1`` (a (3,) array is one query;
        arrays broadcast against each other).
    a0, a1, b0, b1, c0, c1 : (K, 3) float64
        The triangle's vertices at ``t = 0`` and ``t = 1``.

    Returns
    -------
    CCD
        ``hit`` (K,) bool and ``toi`` (K,) float64, the earliest contact time
        in ``[0, 1]`` (``inf`` where there is none). Never later than the
        true contact; near misses within ``2 * NEAR`` of the query's size may
        count (see the module's notes).

    Raises
    ------
    InvalidMeshError
        An argument is not (K, 3), the lengths differ, or a value is not finite.

    Examples
    --------
    >>> tri = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0]])
    >>> hit, toi = point_triangle([0.2, 0.2, 1.0], [0.2, 0.2, -1.0],
    ...                           tri[0], tri[0], tri[1], tri[1], tri[2], tri[2])
    >>> bool(hit[0]), round(float(toi[0]), 12)
    (True, 0.5)
    """
    arr = _check((p0, p1, a0, a1, b0, b1, c0, c1), ("p0", "p1", "a0", "a1", "b0", "b1", "c0", "c1"))
    return _solve(_PT, arr)


def edge_edge(a0, a1, b0, b1, c0, c1, d0, d1):
    """Earliest time two linearly moving segments ``ab`` and ``cd`` touch.

    Parameters
    ----------
    a0, a1, b0, b1 : (K, 3) float64
        The first segment's ends at ``t = 0`` and ``t = 1``.
    c0, c1, d0, d1 : (K, 3) float64
        The second segment's ends.

    Returns
    -------
    CCD
        ``hit`` (K,) bool and ``toi`` (K,) float64 (``inf`` where no hit);
        the same guarantees as :func:`point_triangle`.

    Raises
    ------
    InvalidMeshError
        An argument is not (K, 3), the lengths differ, or a value is not finite.

    Examples
    --------
    >>> hit, toi = edge_edge([0.0, 0, 0], [0.0, 0, 0], [1.0, 0, 0], [1.0, 0, 0],
    ...                      [0.5, -1, 1], [0.5, -1, -1], [0.5, 1, 1], [0.5, 1, -1])
    >>> bool(hit[0]), round(float(toi[0]), 12)
    (True, 0.5)
    """
    arr = _check((a0, a1, b0, b1, c0, c1, d0, d1), ("a0", "a1", "b0", "b1", "c0", "c1", "d0", "d1"))
    return _solve(_EE, arr)


def point_triangle_cubic(p0, p1, a0, a1, b0, b1, c0, c1):
    """The collision cubic of :func:`point_triangle` (eq. 7.6) and its rounding bound.

    Returns
    -------
    coefficients : (K, 4) float64
        Lowest degree first, in coordinates relative to ``a0``; zero
        coefficients where table 7.1's special motions lower the degree.
    eps : (K,) float64
        A bound on the rounding error of ``f`` on ``[0, 1]``.

    Examples
    --------
    >>> z = np.zeros(3)
    >>> c, eps = point_triangle_cubic([0.2, 0.2, 1.0], [0.2, 0.2, -1.0], z, z,
    ...                               [1.0, 0, 0], [1.0, 0, 0], [0.0, 1, 0], [0.0, 1, 0])
    >>> c  # static plane, moving point: linear (table 7.1, line 2)
    array([[ 1., -2.,  0.,  0.]])
    """
    arr = _check((p0, p1, a0, a1, b0, b1, c0, c1), ("p0", "p1", "a0", "a1", "b0", "b1", "c0", "c1"))
    X0, D, cub, eps, _, _ = _setup(_PT, arr)
    return cub, eps


def edge_edge_cubic(a0, a1, b0, b1, c0, c1, d0, d1):
    """The collision cubic of :func:`edge_edge` (eq. 7.9) and its rounding bound.

    Returns
    -------
    coefficients : (K, 4) float64
        Lowest degree first, relative to ``a0``; table 7.2's special motions
        give exact zeros.
    eps : (K,) float64

    Examples
    --------
    >>> z = np.zeros(3)
    >>> c, eps = edge_edge_cubic(z, z, [1.0, 0, 0], [1.0, 0, 0], [0.5, -1, 1], [0.5, -1, -1],
    ...                          [0.5, 1, 1], [0.5, 1, -1])
    >>> c  # one line static, the other translating: linear (table 7.2)
    array([[ 2., -4.,  0.,  0.]])
    """
    arr = _check((a0, a1, b0, b1, c0, c1, d0, d1), ("a0", "a1", "b0", "b1", "c0", "c1", "d0", "d1"))
    X0, D, cub, eps, _, _ = _setup(_EE, arr)
    return cub, eps


# --- triangles ---------------------------------------------------------------------------------

#: The 6 point-triangle queries (vertex of one, the other's vertices) and the
#: 9 edge-edge queries of two triangles A (0..2) and B (3..5).
_PT_Q = [(3, 0, 1, 2), (4, 0, 1, 2), (5, 0, 1, 2), (0, 3, 4, 5), (1, 3, 4, 5), (2, 3, 4, 5)]
_EE_Q = [(i, (i + 1) % 3, 3 + j, 3 + (j + 1) % 3) for i in range(3) for j in range(3)]


def _check_tris(x, name):
    try:
        a = np.asarray(x, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise InvalidMeshError(f"{name}: expected (K, 3, 3) triangles, got "
                               f"{type(x).__name__}") from err
    if a.ndim not in (2, 3):
        raise InvalidMeshError(f"{name}: expected shape (K, 3, 3), got ndim {a.ndim}")
    if a.shape[-2:] != (3, 3):
        raise InvalidMeshError(f"{name}: expected shape (K, 3, 3), got {a.shape}")
    if not np.isfinite(a).all():
        raise InvalidMeshError(f"{name}: expected finite coordinates, got NaN or inf")
    return a.reshape(-1, 3, 3)


def _plane_rejects(P0, P1, T0, T1):
    """Pairs whose three points P stay strictly on one side of the moving plane of T."""
    K = len(P0)
    ps, ng = np.ones(K, dtype=bool), np.ones(K, dtype=bool)
    for i in range(3):
        arr = np.stack([P0[:, i], P1[:, i], T0[:, 0], T1[:, 0], T0[:, 1], T1[:, 1], T0[:, 2],
                        T1[:, 2]])
        _, _, cub, eps, _, _, _ = _planes(_PT, arr)
        b = bernstein(cub.T)
        ps &= b.min(axis=1) > eps
        ng &= b.max(axis=1) < -eps
    return ps | ng


def triangle_triangle(a0, a1, b0, b1):
    """Earliest time two linearly moving triangles touch: 6 point-face and 9 edge-edge tests.

    Parameters
    ----------
    a0, a1 : (K, 3, 3) float64
        The first triangles' vertices at ``t = 0`` and ``t = 1``.
    b0, b1 : (K, 3, 3) float64
        The second triangles'.

    Returns
    -------
    CCD
        ``hit`` (K,) bool and ``toi`` (K,) float64, the earliest of the 15
        tests (``inf`` where none hits).

    Notes
    -----
    Section 7.5's early reject comes first: if all three vertices of one
    triangle stay strictly on one side of the other's moving plane
    (Bernstein bounds of their cubics), the triangles cannot touch.

    Examples
    --------
    >>> a = np.array([[[0.0, 0, 0], [1, 0, 0], [0, 1, 0]]])
    >>> b = np.array([[[0.2, 0.2, 1], [0.3, 0.2, 1], [0.2, 0.3, 1]]])
    >>> hit, toi = triangle_triangle(a, a, b, b - [0, 0, 2])
    >>> bool(hit[0]), round(float(toi[0]), 12)
    (True, 0.5)
    """
    A0, A1 = _check_tris(a0, "a0"), _check_tris(a1, "a1")
    B0, B1 = _check_tris(b0, "b0"), _check_tris(b1, "b1")
    try:
        A0, A1, B0, B1 = np.broadcast_arrays(A0, A1, B0, B1)
    except ValueError as err:
        raise InvalidMeshError("triangles: expected one length K for all, got "
                               f"{A0.shape}, {A1.shape}, {B0.shape}, {B1.shape}") from err
    K = len(A0)
    toi = np.full(K, np.inf)
    live = np.flatnonzero(~(_plane_rejects(B0, B1, A0, A1) | _plane_rejects(A0, A1, B0, B1)))
    if len(live):
        T0 = np.concatenate([A0[live], B0[live]], axis=1)  # (L, 6, 3)
        T1 = np.concatenate([A1[live], B1[live]], axis=1)
        L = len(live)
        for queries, kind in ((_PT_Q, _PT), (_EE_Q, _EE)):
            idx = np.array(queries)  # (q, 4)
            P0 = T0[:, idx].transpose(1, 0, 2, 3).reshape(-1, 4, 3)  # (q*L, 4, 3)
            P1 = T1[:, idx].transpose(1, 0, 2, 3).reshape(-1, 4, 3)
            arr = np.stack([P0[:, 0], P1[:, 0], P0[:, 1], P1[:, 1], P0[:, 2], P1[:, 2],
                            P0[:, 3], P1[:, 3]])
            t = _solve(kind, arr).toi.reshape(len(queries), L)
            toi[live] = np.minimum(toi[live], t.min(axis=0))
    return CCD(np.isfinite(toi), toi)


# --- meshes ------------------------------------------------------------------------------------


def _mesh_args(morph, v1, faces):
    if v1 is None and faces is None:
        try:
            v0, v1, faces = morph.source, morph.target, morph.faces
        except AttributeError as err:
            raise InvalidMeshError("first_contact: expected (v0, v1, faces) or an object with "
                                   f".source, .target and .faces, got {type(morph).__name__}"
                                   ) from err
    else:
        v0 = morph
    arrs = []
    for name, x in (("v0", v0), ("v1", v1)):
        try:
            a = np.asarray(x, dtype=np.float64)
        except (TypeError, ValueError) as err:
            raise InvalidMeshError(f"{name}: expected (N, 3) vertices, got "
                                   f"{type(x).__name__}") from err
        if a.ndim != 2 or a.shape[1] != 3:
            raise InvalidMeshError(f"{name}: expected shape (N, 3), got {a.shape}")
        if not np.isfinite(a).all():
            raise InvalidMeshError(f"{name}: expected finite coordinates, got NaN or inf")
        arrs.append(a)
    if arrs[0].shape != arrs[1].shape:
        raise InvalidMeshError(f"v0, v1: expected the same shape, got {arrs[0].shape} and "
                               f"{arrs[1].shape} (the morph moves every vertex)")
    f = np.asarray(faces)
    if f.ndim != 2 or f.shape[1] != 3:
        raise InvalidMeshError(f"faces: expected shape (F, 3), got {f.shape}")
    if f.size and not np.issubdtype(f.dtype, np.integer):
        raise InvalidMeshError(f"faces: expected integer vertex indices, got {f.dtype}")
    f = f.astype(np.int64)
    if f.size and (f.min() < 0 or f.max() >= len(arrs[0])):
        raise InvalidMeshError(f"faces: expected indices in [0, {len(arrs[0])}), got "
                               f"[{f.min()}, {f.max()}]")
    return arrs[0], arrs[1], f


def candidate_pairs(lo, hi):
    """Pairs of boxes that overlap; (P, 2) int64 indices with i < j, each pair once.

    Box centres go in a k-d tree (scipy's cKDTree), each axis in units of the
    largest half-size of the ordinary boxes along it; two boxes overlap only
    if their centres are closer than the sum of their half-sizes on every
    axis, so the tree's pairs within 2 (max norm), then the exact overlap
    test, find them all. Boxes
    much larger than the median look up their own neighbourhood in the tree
    (and each other directly).

    Parameters
    ----------
    lo, hi : (F, 3) float64
        Box corners.

    Examples
    --------
    >>> lo = np.array([[0.0, 0, 0], [0.5, 0.5, 0.5], [3, 3, 3]])
    >>> candidate_pairs(lo, lo + 1).tolist()
    [[0, 1]]
    """
    from scipy.spatial import cKDTree

    F = len(lo)
    if F < 2:
        return np.zeros((0, 2), dtype=np.int64)
    centre = 0.5 * (lo + hi)
    half = 0.5 * (hi - lo)  # (F, 3)
    big = np.any(half > 4.0 * np.median(half, axis=0) + _TINY, axis=1)
    small = np.flatnonzero(~big)
    # per axis, in units of the largest ordinary half-size: overlapping
    # ordinary boxes are then within 2 of each other in every coordinate
    unit = np.maximum(half[small].max(axis=0) if len(small) else np.ones(3), _TINY)
    c = centre / unit
    h = half / unit
    out = []
    if len(small) > 1:
        tree = cKDTree(c[small])
        pr = tree.query_pairs(2.0 * (1 + 1e-12), p=np.inf, output_type="ndarray")
        out.append(small[pr])
    bi = np.flatnonzero(big)
    if len(bi) and len(small):  # big boxes against the small ones, by the tree
        tree_s = cKDTree(c[small])
        near = tree_s.query_ball_point(c[bi], h[bi].max(axis=1) + 1.0 + 1e-12, p=np.inf)
        cnt = np.array([len(x) for x in near])
        if cnt.sum():
            out.append(np.stack([np.repeat(bi, cnt),
                                 small[np.concatenate([np.asarray(x, dtype=np.int64)
                                                       for x in near])]], axis=1))
    if len(bi) > 1:  # big against big, directly
        a, b = np.triu_indices(len(bi), 1)
        out.append(np.stack([bi[a], bi[b]], axis=1))
    pairs = np.concatenate(out) if out else np.zeros((0, 2), dtype=np.int64)
    pairs = pairs.astype(np.int64)
    if len(pairs):
        i, j = pairs[:, 0], pairs[:, 1]
        k = _overlapping(lo, hi, i, lo, hi, j)
        i, j = i[k], j[k]
        pairs = np.stack([np.minimum(i, j), np.maximum(i, j)], axis=1)
    return pairs


def _overlapping(lo_a, hi_a, ia, lo_b, hi_b, ib):
    """Indices ``k`` where box ``ia[k]`` of (lo_a, hi_a) and box ``ib[k]`` of (lo_b, hi_b)
    overlap (closed boxes), in order; one axis at a time, on the pairs left."""
    k = None
    for ax in np.argsort(-(np.maximum(hi_a.max(axis=0), hi_b.max(axis=0))
                           - np.minimum(lo_a.min(axis=0), lo_b.min(axis=0))), kind="stable"):
        a, b = (ia, ib) if k is None else (ia[k], ib[k])
        ok = lo_a[:, ax][a] <= hi_b[:, ax][b]
        ok &= lo_b[:, ax][b] <= hi_a[:, ax][a]
        k = np.flatnonzero(ok) if k is None else k[ok]
    return k


def first_contact(morph, v1=None, faces=None):
    """The first time a linearly deforming mesh touches itself, or None.

    Parameters
    ----------
    morph : MeshMorph-like or (N, 3) float64
        Either an object with ``.source`` and ``.target`` ((N, 3) vertex
        positions at ``t = 0`` and ``t = 1``) and ``.faces`` ((F, 3) vertex
        indices), or the source positions ``v0`` themselves.
    v1 : (N, 3) float64, optional
        The target positions, when ``morph`` is ``v0``.
    faces : (F, 3) int, optional
        The faces, when ``morph`` is ``v0``.

    Returns
    -------
    Contact or None
        ``Contact(time, faces=(i, j))``, the earliest contact of two faces
        that share no vertex (faces sharing a vertex or an edge are never
        tested: they touch all the time), or None if no such faces touch in
        ``[0, 1]``.

    Notes
    -----
    Broad phase: ``[0, 1]`` is cut into time slabs in which no vertex moves
    much farther than four median edge lengths (at most 16); in each, the box of
    each face's swept volume (its vertices at both ends of the slab; linear
    motion keeps the face inside it), grown by the near-miss tolerance, and
    their overlapping pairs (:func:`candidate_pairs`). Narrow phase: the
    pairs' 6 vertex-face and 9 edge-edge features, each solved once and only
    where the feature's own swept boxes overlap (box tests one axis at a time,
    the longest first, on the pairs left). Slabs go in time order, so the
    first with a contact has the earliest. Vertices must move linearly over ``[0, 1]``: for paths
    with more knots, call this on each knot interval.

    Examples
    --------
    >>> v0 = np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0],
    ...                [0.2, 0.2, 1], [0.3, 0.2, 1], [0.2, 0.3, 1]])
    >>> v1 = v0 - np.repeat([[0, 0, 0], [0, 0, 2]], 3, axis=0)  # the second face falls
    >>> c = first_contact(v0, v1, [[0, 1, 2], [3, 4, 5]])
    >>> round(c.time, 12), c.faces
    (0.5, (0, 1))
    >>> first_contact(v0, v0, [[0, 1, 2], [3, 4, 5]]) is None
    True
    """
    v0, v1, f = _mesh_args(morph, v1, faces)
    if len(f) < 2:
        return None
    size = float(np.linalg.norm(np.maximum(v0.max(0), v1.max(0)) - np.minimum(v0.min(0),
                                                                                v1.min(0))))
    pad = 2.0 * NEAR * size + 64.0 * UNIT * float(np.abs(np.concatenate([v0, v1])).max())
    # Time slabs: within each, a face's swept box is small (about an edge
    # long), and slabs are taken in time order, so the first slab with a
    # contact holds the earliest one.
    tri0 = v0[f]
    edge = float(np.median(_norm(tri0[:, 1] - tri0[:, 0])))
    travel = float(_norm(v1 - v0).max())
    slabs = int(np.clip(np.ceil(travel / max(4.0 * edge, _TINY)), 1, MAX_SLABS)) if edge > 0 else 1
    knots = np.linspace(0.0, 1.0, slabs + 1)
    pos = [v0 if k == 0 else v1 if k == slabs else v0 + knots[k] * (v1 - v0)
           for k in range(slabs + 1)]
    edges = _mesh_edges(f, len(v0))
    for k in range(slabs):
        found = _first_in_slab(pos[k], pos[k + 1], f, pad, edges)
        if found is not None:
            t, pair = found
            return Contact(float(knots[k] + t * (knots[k + 1] - knots[k])), pair)
    return None


def _mesh_edges(f, n):
    """The mesh's edges: (E, 2) vertex pairs (sorted, in the order of ``lo * n + hi``)
    and the (F, 3) edge index of each face's edges ``(f0, f1), (f1, f2), (f2, f0)``."""
    ea = np.sort(np.stack([f, np.roll(f, -1, axis=1)], axis=2), axis=2)  # (F, 3, 2)
    key = ea[..., 0] * n + ea[..., 1]
    ukey, fe = np.unique(key.ravel(), return_inverse=True)
    return np.stack([ukey // n, ukey % n], axis=1), fe.reshape(-1, 3)


def _gather_queries(x0, x1, idx):
    """Queries (8, M, 3) (a view of contiguous (8, 3, M) planes) of the vertex indices
    ``idx`` (4, M): each vertex at t = 0 and t = 1."""
    x0t, x1t = np.ascontiguousarray(x0.T), np.ascontiguousarray(x1.T)
    A = np.empty((8, 3, idx.shape[1]))
    for j in range(4):
        np.take(x0t, idx[j], axis=1, out=A[2 * j])
        np.take(x1t, idx[j], axis=1, out=A[2 * j + 1])
    return A.transpose(0, 2, 1)


def _first_in_slab(x0, x1, f, pad, edges=None):
    """Earliest contact while vertices move from ``x0`` to ``x1`` (N, 3): (time, pair) or None.

    Face pairs whose swept boxes overlap (adjacent ones dropped) give their
    6 vertex-face and 9 edge-edge features; each feature pair is solved once
    (neighbouring face pairs share most of them), and only where the
    feature's own swept boxes overlap (tested first: duplicates pass or fail
    together, so the one kept is the first face pair's, as if deduplicated
    first). ``edges``: :func:`_mesh_edges` of ``f``, if known.
    """
    t0, t1 = x0[f], x1[f]
    lo = np.minimum(t0.min(axis=1), t1.min(axis=1)) - pad
    hi = np.maximum(t0.max(axis=1), t1.max(axis=1)) + pad
    pairs = candidate_pairs(lo, hi)
    if len(pairs):
        fi, fj = f[pairs[:, 0]], f[pairs[:, 1]]
        adjacent = (fi[:, :, None] == fj[:, None, :]).any(axis=(1, 2))
        pairs = pairs[~adjacent]
    if len(pairs) == 0:
        return None
    nf = len(f)
    vlo, vhi = np.minimum(x0, x1) - pad, np.maximum(x0, x1) + pad
    best_t, best_pair = np.inf, None
    # vertex-face: each vertex of one face against the other face
    fid = np.concatenate([np.repeat(pairs[:, 0], 3), np.repeat(pairs[:, 1], 3)])
    vid = np.concatenate([f[pairs[:, 1]].ravel(), f[pairs[:, 0]].ravel()])
    src = np.concatenate([np.repeat(np.arange(len(pairs)), 3)] * 2)
    ok = _overlapping(vlo, vhi, vid, lo, hi, fid)
    fid, vid, src = fid[ok], vid[ok], src[ok]
    _, u = np.unique(vid * nf + fid, return_index=True)
    fid, vid, src = fid[u], vid[u], src[u]
    if len(fid):
        tri = f[fid]
        arr = _gather_queries(x0, x1, np.stack([vid, tri[:, 0], tri[:, 1], tri[:, 2]]))
        toi = _solve(_PT, arr).toi
        k = int(np.argmin(toi))
        if toi[k] < best_t:
            best_t, best_pair = float(toi[k]), src[k]
    # edge-edge: each edge of one face against each edge of the other, the edge
    # of the smaller index first
    ev, fe = _mesh_edges(f, len(x0)) if edges is None else edges
    e1 = np.repeat(fe[pairs[:, 0]], 3, axis=1).ravel()  # (9P,)
    e2 = np.tile(fe[pairs[:, 1]], (1, 3)).ravel()
    src = np.repeat(np.arange(len(pairs)), 9)
    e1, e2 = np.minimum(e1, e2), np.maximum(e1, e2)
    elo = np.minimum(vlo[ev[:, 0]], vlo[ev[:, 1]])
    ehi = np.maximum(vhi[ev[:, 0]], vhi[ev[:, 1]])
    ok = _overlapping(elo, ehi, e1, elo, ehi, e2)
    e1, e2, src = e1[ok], e2[ok], src[ok]
    _, u = np.unique(e1 * len(ev) + e2, return_index=True)
    e1, e2, src = e1[u], e2[u], src[u]
    if len(e1):
        arr = _gather_queries(x0, x1, np.stack([ev[e1, 0], ev[e1, 1], ev[e2, 0], ev[e2, 1]]))
        toi = _solve(_EE, arr).toi
        k = int(np.argmin(toi))
        if toi[k] < best_t:
            best_t, best_pair = float(toi[k]), src[k]
    if best_pair is None:
        return None
    best_pair = (int(pairs[best_pair, 0]), int(pairs[best_pair, 1]))
    return best_t, best_pair
