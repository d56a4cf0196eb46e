"""The faces of two crossing rings in general position, as a compiled loop.

GEOS's noding and polygonizing cost about 45 microseconds each even for
two rings of ten vertices, most of a small pair's arrangement
(:mod:`growmorph.arrangement`). When the rings are in general position, the
arrangement is simple enough to build directly:

- every crossing is proper: for every pair of edges whose boxes meet, the
  four orientations (each end of one edge against the other's line) have
  certain signs, by Shewchuk's error bound for the floating-point
  orientation, so no vertex lies on the other ring and no edges overlap;
- the crossings lie well inside both edges and apart along each edge
  (their parameters ``1e-9`` apart and from the ends), the two edges are
  not nearly parallel, and all the points are distinct;
- the rings cross at least once, so the arrangement is connected: every
  bounded face is one cycle, with no holes, and one cycle (negative area)
  bounds the outside.

Then the noded rings are the rings with their crossings inserted in order;
at a crossing the four half-edges leaving it turn in an order fixed by which
way one ring crosses the other; faces are traced with each face on the left
of its half-edges; and a face lies in a ring exactly when one of its
half-edges runs along that ring in the ring's own (counter-clockwise)
direction. Anything else (touching, shared edges or vertices, nesting,
disjoint rings, or more edge pairs than ``max_pairs``) is left to GEOS:
:func:`crossing_faces` says so and the caller falls back.

A crossing's coordinates are computed in double-double arithmetic and
rounded once, as GEOS does: the growth methods downstream see a difference
of 1e-14 in a crossing (a point computed along one edge, off the other's
line by its rounding) as a different part (geodesic lost its certificate on
three dev pairs with such points). Written plain and
compiled at import by :func:`growmorph._jit.kernel`.
"""

import numpy as np

from ._growable import grown_compiled
from ._jit import kernel

__all__ = ["crossing_faces_compiled"]

#: Shewchuk's bound on the error of a floating-point orientation, relative to
#: the sum of its two products' magnitudes: (3 + 16 eps) eps, eps = 2^-53.
ORIENT_ERROR = 3.3306690738754716e-16
#: Dekker's splitter for doubles: 2^27 + 1.
SPLITTER = 134217729.0
#: How far apart, as a share of an edge, crossings must lie from each other and
#: from the edge's ends; and how far from parallel two crossing edges must be.
MARGIN = 1e-9


def orientation(ax, ay, bx, by, cx, cy):
    """``(sign, value)`` of the orientation of ``c`` against the line ``a -> b``:
    +1 left, -1 right, 0 when the floating-point value cannot tell."""
    left = (bx - ax) * (cy - ay)
    right = (by - ay) * (cx - ax)
    det = left - right
    bound = ORIENT_ERROR * (abs(left) + abs(right))
    if det > bound:
        return 1, det
    if -det > bound:
        return -1, det
    return 0, det


orientation_compiled = kernel(orientation)


def _two_sum(a, b):
    """``a + b`` as a double and its rounding error (Knuth)."""
    s = a + b
    bb = s - a
    return s, (a - (s - bb)) + (b - bb)


_two_sum_compiled = kernel(_two_sum)


def _two_product(a, b):
    """``a * b`` as a double and its rounding error (Dekker, by splitting)."""
    p = a * b
    t = SPLITTER * a
    ah = t - (t - a)
    al = a - ah
    t = SPLITTER * b
    bh = t - (t - b)
    bl = b - bh
    return p, ((ah * bh - p) + ah * bl + al * bh) + al * bl


_two_product_compiled = kernel(_two_product)


def _dd_add(ah, al, bh, bl):
    s, e = _two_sum_compiled(ah, bh)
    e += al + bl
    return _two_sum_compiled(s, e)


_dd_add_compiled = kernel(_dd_add)


def _dd_mul(ah, al, bh, bl):
    p, e = _two_product_compiled(ah, bh)
    e += ah * bl + al * bh
    return _two_sum_compiled(p, e)


_dd_mul_compiled = kernel(_dd_mul)


def _dd_div(ah, al, bh, bl):
    q1 = ah / bh
    ph, pl = _dd_mul_compiled(q1, 0.0, bh, bl)
    rh, rl = _dd_add_compiled(ah, al, -ph, -pl)
    q2 = rh / bh
    return _two_sum_compiled(q1, q2)


_dd_div_compiled = kernel(_dd_div)


def crossing_point(p1x, p1y, p2x, p2y, q1x, q1y, q2x, q2y):
    """The point where the lines p1 p2 and q1 q2 cross, in double-double
    arithmetic and rounded once, as GEOS computes it (homogeneous
    coordinates: the cross product of the two lines' coefficients): within
    about an ulp of the exact crossing, whatever the lines' angle."""
    px = _two_sum_compiled(p1y, -p2y)
    py = _two_sum_compiled(p2x, -p1x)
    a = _two_product_compiled(p1x, p2y)
    b = _two_product_compiled(p2x, p1y)
    pw = _dd_add_compiled(a[0], a[1], -b[0], -b[1])
    qx = _two_sum_compiled(q1y, -q2y)
    qy = _two_sum_compiled(q2x, -q1x)
    a = _two_product_compiled(q1x, q2y)
    b = _two_product_compiled(q2x, q1y)
    qw = _dd_add_compiled(a[0], a[1], -b[0], -b[1])
    a = _dd_mul_compiled(py[0], py[1], qw[0], qw[1])
    b = _dd_mul_compiled(qy[0], qy[1], pw[0], pw[1])
    x = _dd_add_compiled(a[0], a[1], -b[0], -b[1])
    a = _dd_mul_compiled(qx[0], qx[1], pw[0], pw[1])
    b = _dd_mul_compiled(px[0], px[1], qw[0], qw[1])
    y = _dd_add_compiled(a[0], a[1], -b[0], -b[1])
    a = _dd_mul_compiled(px[0], px[1], qy[0], qy[1])
    b = _dd_mul_compiled(qx[0], qx[1], py[0], py[1])
    w = _dd_add_compiled(a[0], a[1], -b[0], -b[1])
    xh, xl = _dd_div_compiled(x[0], x[1], w[0], w[1])
    yh, yl = _dd_div_compiled(y[0], y[1], w[0], w[1])
    return xh + xl, yh + yl


crossing_point_compiled = kernel(crossing_point)


def crossing_faces(a, b, max_pairs):
    """The faces of the overlay of rings ``a`` and ``b`` (counter-clockwise, simple),
    when they cross in general position (see the module notes).

    Returns ``(ok, coords, sizes, area, in_a, in_b)``: with ``ok`` False the
    rest is empty and GEOS must do it; else each face's cycle,
    counter-clockwise and closed by its first vertex again (``sizes``
    coordinates each, closing one included, as :func:`growmorph.
    _arrangement_kernels.face_cycles` takes them), its area, and whether it
    lies in ``a`` and in ``b``.
    """
    n, m = a.shape[0], b.shape[0]
    empty = (False, np.zeros((0, 2)), np.zeros(0, np.int64), np.zeros(0),
             np.zeros(0, np.bool_), np.zeros(0, np.bool_))
    if n < 3 or m < 3 or n * m > max_pairs:
        return empty
    # the crossings: A edge, B edge, parameter along each, point, which way B crosses A
    cap = 16
    ci = np.empty(cap, np.int64)
    cj = np.empty(cap, np.int64)
    ct = np.empty(cap)
    cs = np.empty(cap)
    cx = np.empty(cap)
    cy = np.empty(cap)
    cw = np.empty(cap, np.int64)
    nc = 0
    for i in range(n):
        ax, ay = a[i, 0], a[i, 1]
        bx, by = a[(i + 1) % n, 0], a[(i + 1) % n, 1]
        for j in range(m):
            px, py = b[j, 0], b[j, 1]
            qx, qy = b[(j + 1) % m, 0], b[(j + 1) % m, 1]
            if (max(px, qx) < min(ax, bx) or max(ax, bx) < min(px, qx)
                    or max(py, qy) < min(ay, by) or max(ay, by) < min(py, qy)):
                continue
            s1, d1 = orientation_compiled(ax, ay, bx, by, px, py)
            s2, d2 = orientation_compiled(ax, ay, bx, by, qx, qy)
            s3, d3 = orientation_compiled(px, py, qx, qy, ax, ay)
            s4, d4 = orientation_compiled(px, py, qx, qy, bx, by)
            if s1 == 0 or s2 == 0 or s3 == 0 or s4 == 0:
                return empty  # a vertex on (or too near) the other ring's line
            if s1 == s2 or s3 == s4:
                continue  # apart
            t = d3 / (d3 - d4)  # along a's edge
            s = d1 / (d1 - d2)  # along b's edge
            ux, uy, vx, vy = bx - ax, by - ay, qx - px, qy - py
            sine = ux * vy - uy * vx
            if not (MARGIN < t < 1 - MARGIN and MARGIN < s < 1 - MARGIN
                    and abs(sine) > MARGIN * np.hypot(ux, uy) * np.hypot(vx, vy)):
                return empty
            if nc == cap:
                cap *= 2
                ci, cj, cw = grown_compiled(ci, nc, cap), grown_compiled(cj, nc, cap), \
                    grown_compiled(cw, nc, cap)
                ct, cs = grown_compiled(ct, nc, cap), grown_compiled(cs, nc, cap)
                cx, cy = grown_compiled(cx, nc, cap), grown_compiled(cy, nc, cap)
            ci[nc], cj[nc], ct[nc], cs[nc] = i, j, t, s
            cx[nc], cy[nc] = crossing_point_compiled(ax, ay, bx, by, px, py, qx, qy)
            cw[nc] = 1 if s1 < 0 else -1  # b's edge goes from a's right to its left: +1
            nc += 1
    if nc == 0:
        return empty  # apart or nested: GEOS
    # the noded rings: vertex ids 0..n-1 (a), n..n+m-1 (b), then the crossings
    na_, nb_ = n + nc, m + nc
    ring_a = _noded_compiled(n, ci[:nc], ct[:nc], 0, n + m)
    ring_b = _noded_compiled(m, cj[:nc], cs[:nc], n, n + m)
    if ring_a[0] < 0 or ring_b[0] < 0:
        return empty  # two crossings too close along one edge
    n_pts = n + m + nc
    px = np.empty(n_pts)
    py = np.empty(n_pts)
    px[:n], py[:n] = a[:, 0], a[:, 1]
    px[n:n + m], py[n:n + m] = b[:, 0], b[:, 1]
    px[n + m:], py[n + m:] = cx[:nc], cy[:nc]
    if not _distinct_compiled(px, py):
        return empty
    # half-edges: 0..2na-1 along a' (forward 2k, backward 2k + 1), then b'
    n_half = 2 * (na_ + nb_)
    tail = np.empty(n_half, np.int64)
    head = np.empty(n_half, np.int64)
    for k in range(na_):
        u, v = ring_a[k], ring_a[(k + 1) % na_]
        tail[2 * k], head[2 * k] = u, v
        tail[2 * k + 1], head[2 * k + 1] = v, u
    off = 2 * na_
    for k in range(nb_):
        u, v = ring_b[k], ring_b[(k + 1) % nb_]
        tail[off + 2 * k], head[off + 2 * k] = u, v
        tail[off + 2 * k + 1], head[off + 2 * k + 1] = v, u
    # at each vertex its outgoing half-edges in counter-clockwise order
    # (two at a ring vertex, four at a crossing)
    around = np.full((n_pts, 4), -1, np.int64)
    degree = np.zeros(n_pts, np.int64)
    pos_a = np.empty(n_pts, np.int64)  # a crossing's place in a' and in b'
    pos_b = np.empty(n_pts, np.int64)
    for k in range(na_):
        pos_a[ring_a[k]] = k
    for k in range(nb_):
        pos_b[ring_b[k]] = k
    for v in range(n + m):
        if v < n:
            k = pos_a[v]
            around[v, 0], around[v, 1] = 2 * k, 2 * ((k - 1) % na_) + 1
        else:
            k = pos_b[v]
            around[v, 0], around[v, 1] = off + 2 * k, off + 2 * ((k - 1) % nb_) + 1
        degree[v] = 2
    for c in range(nc):
        v = n + m + c
        ka, kb = pos_a[v], pos_b[v]
        af, ab = 2 * ka, 2 * ((ka - 1) % na_) + 1
        bf, bb = off + 2 * kb, off + 2 * ((kb - 1) % nb_) + 1
        if cw[c] > 0:  # b crosses a from right to left: a forward, b forward, a back, b back
            around[v, 0], around[v, 1], around[v, 2], around[v, 3] = af, bf, ab, bb
        else:
            around[v, 0], around[v, 1], around[v, 2], around[v, 3] = af, bb, ab, bf
        degree[v] = 4
    slot = np.empty(n_half, np.int64)  # a half-edge's place around its tail
    for v in range(n_pts):
        for q in range(degree[v]):
            slot[around[v, q]] = q
    # next half-edge, face on the left: at the head, the one clockwise from the twin
    nxt = np.empty(n_half, np.int64)
    for h in range(n_half):
        twin = h + 1 if h % 2 == 0 else h - 1
        v = head[h]
        nxt[h] = around[v, (slot[twin] - 1) % degree[v]]
    # trace the faces
    seen = np.zeros(n_half, np.bool_)
    cyc = np.empty(n_half, np.int64)
    start = np.zeros(n_half + 1, np.int64)
    f_area = np.empty(n_half)
    f_a = np.zeros(n_half, np.int64)  # +1: runs along a forward somewhere, -1: backward
    f_b = np.zeros(n_half, np.int64)
    nf = 0
    c_len = 0
    for h0 in range(n_half):
        if seen[h0]:
            continue
        h = h0
        twice = 0.0
        x0, y0 = px[tail[h0]], py[tail[h0]]  # from the first vertex: small faces keep their digits
        while not seen[h]:
            seen[h] = True
            cyc[c_len] = tail[h]
            c_len += 1
            u, v = tail[h], head[h]
            twice += (px[u] - x0) * (py[v] - y0) - (px[v] - x0) * (py[u] - y0)
            if h < off:
                f_a[nf] = 1 if h % 2 == 0 else -1
            else:
                f_b[nf] = 1 if h % 2 == 0 else -1
            h = nxt[h]
        if h != h0:
            return empty  # not a cycle: cannot happen for a consistent graph
        f_area[nf] = 0.5 * twice
        nf += 1
        start[nf] = c_len
    outside = 0
    for f in range(nf):
        if not f_area[f] > 0:
            outside += 1
    if outside != 1:
        return empty
    n_faces = nf - 1
    sizes = np.empty(n_faces, np.int64)
    area = np.empty(n_faces)
    in_a = np.empty(n_faces, np.bool_)
    in_b = np.empty(n_faces, np.bool_)
    coords = np.empty((c_len + n_faces, 2))
    w = 0
    g = 0
    for f in range(nf):
        if not f_area[f] > 0:
            continue
        if f_a[f] == 0 or f_b[f] == 0:
            return empty  # a face with no edge of one ring: not in general position
        lo, hi = start[f], start[f + 1]
        for k in range(lo, hi):
            coords[w, 0], coords[w, 1] = px[cyc[k]], py[cyc[k]]
            w += 1
        coords[w, 0], coords[w, 1] = px[cyc[lo]], py[cyc[lo]]
        w += 1
        sizes[g] = hi - lo + 1
        area[g] = f_area[f]
        in_a[g] = f_a[f] > 0
        in_b[g] = f_b[f] > 0
        g += 1
    return True, coords[:w], sizes, area, in_a, in_b


def _noded(count, edge, t, first_id, crossing_id0):
    """A ring of ``count`` vertices (ids ``first_id`` on) with its crossings inserted
    in order along each edge (crossing ``c`` has id ``crossing_id0 + c``); ``[-1]``
    when two crossings of one edge lie within ``MARGIN`` of each other."""
    nc = edge.shape[0]
    order = np.argsort(edge * 2.0 + t, kind="mergesort")  # by edge, then along it
    out = np.empty(count + nc, np.int64)
    w = 0
    k = 0
    for i in range(count):
        out[w] = first_id + i
        w += 1
        last = -1.0
        while k < nc and edge[order[k]] == i:
            c = order[k]
            if t[c] - last <= MARGIN:
                return np.full(1, -1, np.int64)
            last = t[c]
            out[w] = crossing_id0 + c
            w += 1
            k += 1
    return out


_noded_compiled = kernel(_noded)


def _distinct(xs, ys):
    """Whether no two points are equal."""
    order = np.argsort(xs, kind="mergesort")
    for k in range(1, len(order)):
        p, q = order[k - 1], order[k]
        if xs[p] == xs[q]:
            # a run of equal x: compare every pair of it by y
            lo = k - 1
            while lo > 0 and xs[order[lo - 1]] == xs[p]:
                lo -= 1
            for r in range(lo, k):
                if ys[order[r]] == ys[q]:
                    return False
    return True


_distinct_compiled = kernel(_distinct)


crossing_faces_compiled = kernel(crossing_faces)
