"""The certificate's compiled loops (see :mod:`growmorph.certificate`): the exact
crossing search, the knot simplification before it, the endpoint trace and the
sampled frames' rings without their repeated vertices.

:func:`growmorph.certificate.first_crossing_time` explains the method; this
module is its arithmetic, in the same order as the array code it replaced
(the same first crossing times and verdicts, bit for bit, on 720 morphs of the
dev corpora when it was written), but as loops: the broad phase meets tens
of thousands of box pairs per morph and the narrow phase solves a quadratic
for each, and as numpy calls over those pairs the gathers and temporaries
cost several times the arithmetic.

The layout: paths are ``times (M, K)`` and ``xs, ys (M, K)`` with ``counts``
knots per path (padded with the last knot), times in [0, 1] and sorted along
each path. Pieces of motion are the time intervals between consecutive
knots of one vertex (vertex pieces) or of an edge's two ends (edge pieces),
cut at the ``slabs`` grid times. Each piece's box is moved in x by its slab
times ``3 * scale`` (boxes of different slabs never meet, the shapes are
at most ``scale`` wide).

Functions are written plain and compiled at import by
:func:`growmorph._jit.kernel` (``NUMBA_DISABLE_JIT=1`` runs them as Python).
"""

import math

import numpy as np

from ._counting_sort import bucket_order_compiled, float_order_compiled, sort_run_compiled
from ._growable import grown_compiled
from ._jit import kernel
from .geometry import distinct_vertices_compiled
from .tolerance import TINY

__all__ = ["COLLAPSED_END", "LOOK_CLOSER", "TRACED", "crossing_candidates_compiled",
           "first_crossings_compiled", "simplify_compiled", "traced_end_compiled",
           "traces_compiled"]


def place(times, xs, ys, counts, row, t):
    """Position ``(x, y)`` of vertex ``row`` at time ``t``: linear between its knots.

    The segment is the number of inner knots at or before ``t`` (clipped to
    the path's last segment); before the first knot and after the last the
    vertex rests (the fraction is clipped to [0, 1]).
    """
    n = counts[row]
    lo, hi = 1, n - 1  # inner knots 1 .. n - 2: count those <= t
    while lo < hi:
        mid = (lo + hi) // 2
        if times[row, mid] <= t:
            lo = mid + 1
        else:
            hi = mid
    seg = min(max(lo - 1, 0), max(n - 2, 0))
    t0 = times[row, seg]
    h = times[row, seg + 1] - t0
    f = (t - t0) / h if h > 0 else 1.0
    f = min(max(f, 0.0), 1.0)
    x0, y0 = xs[row, seg], ys[row, seg]
    return x0 + f * (xs[row, seg + 1] - x0), y0 + f * (ys[row, seg + 1] - y0)


place_compiled = kernel(place)


def simplify(times, points, counts, scale):
    """The same motion with the knots where nothing bends dropped: ``(times, xs, ys, counts)``.

    A knot between two segments of equal velocity (each coordinate within
    ``1e-9 * scale``; geodesic growth shares knots between stacked vertices,
    perimeter growth walks straight core edges) does not bend the motion,
    and fewer knots make fewer pieces. Knots next to a segment of no
    duration stay. The result is padded with each path's last knot.
    """
    m, k = times.shape
    keep = np.zeros((m, k), np.bool_)
    kept = np.zeros(m, np.int64)
    tol = 1e-9 * scale
    for i in range(m):
        n = counts[i]
        keep[i, 0] = True
        for j in range(1, n - 1):
            dt0 = times[i, j] - times[i, j - 1]
            dt1 = times[i, j + 1] - times[i, j]
            same = False
            if dt0 > 0 and dt1 > 0:
                same = True
                for d in range(2):
                    v0 = (points[i, j, d] - points[i, j - 1, d]) / dt0
                    v1 = (points[i, j + 1, d] - points[i, j, d]) / dt1
                    if not abs(v1 - v0) <= tol:
                        same = False
            keep[i, j] = not same
        keep[i, n - 1] = True
        for j in range(n):
            kept[i] += keep[i, j]
    kk = max(2, kept.max()) if m else 2
    out_t = np.empty((m, kk))
    out_x = np.empty((m, kk))
    out_y = np.empty((m, kk))
    for i in range(m):
        c = 0
        for j in range(counts[i]):
            if keep[i, j]:
                out_t[i, c] = times[i, j]
                out_x[i, c] = points[i, j, 0]
                out_y[i, c] = points[i, j, 1]
                c += 1
        for j in range(c, kk):
            out_t[i, j] = out_t[i, c - 1]
            out_x[i, j] = out_x[i, c - 1]
            out_y[i, j] = out_y[i, c - 1]
    return out_t, out_x, out_y, kept


simplify_compiled = kernel(simplify)


def cut(times, counts, rows, grid, out_owner, out_t0, out_t1, out_slab):
    """Pieces of motion of every vertex (``rows`` one column) or edge (two).

    The knots of the piece's rows and the grid, clipped to [0, 1] and
    sorted; every two consecutive distinct times make a piece (owner, t0,
    t1, slab). Returns the number of pieces written.
    """
    m, k = times.shape
    width = rows.shape[1]
    g = len(grid)
    buf = np.empty(width * k + g)
    n = 0
    for i in range(m):
        c = 0
        for w in range(width):
            r = rows[i, w]
            for j in range(k):
                buf[c] = min(max(times[r, j], 0.0), 1.0)
                c += 1
        for j in range(g):
            buf[c] = grid[j]
            c += 1
        # sorted in place: a few sorted runs, insertion sort moves little
        for j in range(1, c):
            x = buf[j]
            h = j
            while h > 0 and buf[h - 1] > x:
                buf[h] = buf[h - 1]
                h -= 1
            buf[h] = x
        for j in range(c - 1):
            t0, t1 = buf[j], buf[j + 1]
            if t1 > t0:
                mid = 0.5 * (t0 + t1)
                s = np.searchsorted(grid, mid, side="right") - 1
                out_owner[n] = i
                out_t0[n] = t0
                out_t1[n] = t1
                out_slab[n] = min(s, g - 2)
                n += 1
    return n


cut_compiled = kernel(cut)


def cross(ux, uy, wx, wy):
    return ux * wy - uy * wx


cross_compiled = kernel(cross)


def proper(px, py, qx, qy, ax, ay, bx, by, eps):
    """Whether segments p-q and a-b cross properly (each one's ends strictly on
    both sides of the other's line, by more than ``eps`` times its length).

    The sides' signs first: ends on one side (or on the line) fail for any
    margin, and most pairs fail there, before the two lengths are taken.
    """
    d1x, d1y = qx - px, qy - py
    d2x, d2y = bx - ax, by - ay
    o1 = cross_compiled(d1x, d1y, ax - px, ay - py)
    o2 = cross_compiled(d1x, d1y, bx - px, by - py)
    o3 = cross_compiled(d2x, d2y, px - ax, py - ay)
    o4 = cross_compiled(d2x, d2y, qx - ax, qy - ay)
    if not (((o1 > 0 and o2 < 0) or (o1 < 0 and o2 > 0))
            and ((o3 > 0 and o4 < 0) or (o3 < 0 and o4 > 0))):
        return False
    ea = eps * np.hypot(d1x, d1y)
    eb = eps * np.hypot(d2x, d2y)
    return (((o1 > ea and o2 < -ea) or (o1 < -ea and o2 > ea))
            and ((o3 > eb and o4 < -eb) or (o3 < -eb and o4 > eb)))


proper_compiled = kernel(proper)


def contacts(q0x, q0y, q1x, q1y, a0x, a0y, a1x, a1y, b0x, b0y, b1x, b1y, eps, scale, out):
    """Roots in [0, 1] of ``cross(b - a, q - a)`` (all linear in the piece's own
    time) with q inside the edge: writes up to two into ``out``, returns how many.

    A double root (the quadratic touching zero) is written twice; a pair
    that stays on the line (all coefficients about zero) has none: sliding
    along an edge is not a crossing.
    """
    e0x, e0y = b0x - a0x, b0y - a0y
    dex, dey = (b1x - b0x) - (a1x - a0x), (b1y - b0y) - (a1y - a0y)
    w0x, w0y = q0x - a0x, q0y - a0y
    dwx, dwy = (q1x - q0x) - (a1x - a0x), (q1y - q0y) - (a1y - a0y)
    c0 = cross_compiled(e0x, e0y, w0x, w0y)
    c1 = cross_compiled(e0x, e0y, dwx, dwy) + cross_compiled(dex, dey, w0x, w0y)
    c2 = cross_compiled(dex, dey, dwx, dwy)
    zero = eps * scale  # cross products are lengths squared
    if not (abs(c0) + abs(c1) + abs(c2)) > zero:
        return 0
    disc = c1 * c1 - 4 * c2 * c0
    if not disc >= -zero * zero:
        return 0
    sq = math.sqrt(max(disc, 0.0))
    quad = abs(c2) > zero
    if abs(c0) <= zero:  # in contact at the start
        r1 = 0.0
        r2 = -c1 / c2 if quad else np.nan
    elif quad:
        r1 = (-c1 - math.copysign(sq, c1)) / (2 * c2)
        r2 = c0 / (c2 * r1)
    else:  # linear (c1 = 0 too: no root; as Python, the kernel would warn)
        r1 = -c0 / c1 if c1 != 0 else np.nan
        r2 = np.nan
    n = 0
    for r in (r1, r2):
        if not (np.isfinite(r) and r >= 0 and r <= 1):
            continue
        etx, ety = e0x + dex * r, e0y + dey * r
        wtx, wty = w0x + dwx * r, w0y + dwy * r
        s = (etx * wtx + ety * wty) / max(etx * etx + ety * ety, 1e-300)
        if s >= -1e-9 and s <= 1 + 1e-9:
            out[n] = r
            n += 1
    return n


contacts_compiled = kernel(contacts)


def pair_order(cv, ce, ct, m):
    """The order of contacts by vertex, then edge, then time (stable).

    Counting sorts by edge, then by vertex (keys below ``m``, few contacts
    each), then each pair's run, of a few contacts, on time.
    """
    order = bucket_order_compiled(ce, m)[1]
    order = order[bucket_order_compiled(cv[order], m)[1]]
    lo = 0
    for hi in range(1, len(order) + 1):
        if hi < len(order) and cv[order[hi]] == cv[order[lo]] and ce[order[hi]] == ce[order[lo]]:
            continue
        sort_run_compiled(order, lo, hi, ct)
        lo = hi
    return order


pair_order_compiled = kernel(pair_order)


#: Columns of a vertex piece's row: its box (xlo, ylo, xhi, yhi; x moved by its
#: slab), its times t0, t1, its ends x0, y0, x1, y1, and 1 if it moves.
VERTEX_ROW = 11
#: Columns of an edge piece's row: its box (widened by eps), t0, t1, its ends'
#: positions a0, a1, b0, b1 (x, y each), and 1 if it moves.
EDGE_ROW = 15


def vertex_pieces(times, xs, ys, counts, grid, shift):
    """``(rows, owner)``: every vertex's pieces of motion (:data:`VERTEX_ROW`
    columns) and their vertex, in order of their boxes' left sides."""
    m = times.shape[0]
    cap = m * (times.shape[1] + len(grid))
    owner = np.empty(cap, np.int64)
    t0 = np.empty(cap)
    t1 = np.empty(cap)
    slab = np.empty(cap, np.int64)
    n = cut_compiled(times, counts, np.arange(m).reshape(m, 1), grid, owner, t0, t1, slab)
    rows = np.empty((n, VERTEX_ROW))
    for i in range(n):
        x0, y0 = place_compiled(times, xs, ys, counts, owner[i], t0[i])
        x1, y1 = place_compiled(times, xs, ys, counts, owner[i], t1[i])
        dx = shift * slab[i]
        rows[i, 0] = min(x0, x1) + dx
        rows[i, 1] = min(y0, y1)
        rows[i, 2] = max(x0, x1) + dx
        rows[i, 3] = max(y0, y1)
        rows[i, 4], rows[i, 5] = t0[i], t1[i]
        rows[i, 6], rows[i, 7], rows[i, 8], rows[i, 9] = x0, y0, x1, y1
        rows[i, 10] = (x0 != x1) or (y0 != y1)
    order = float_order_compiled(rows[:, 0])
    return rows[order], owner[:n][order]


vertex_pieces_compiled = kernel(vertex_pieces)


def edge_pieces(times, xs, ys, counts, nxt, grid, shift, eps):
    """``(rows, owner)``: every edge's pieces of motion (:data:`EDGE_ROW` columns)
    and their edge (by its first vertex), in order of their boxes' left sides.

    Pieces of zero length at both ends (between stacked vertices) are left
    out: such an edge cannot be crossed properly.
    """
    m = times.shape[0]
    ends = np.empty((m, 2), np.int64)
    ends[:, 0] = np.arange(m)
    ends[:, 1] = nxt
    cap = m * (2 * times.shape[1] + len(grid))
    edge = np.empty(cap, np.int64)
    t0 = np.empty(cap)
    t1 = np.empty(cap)
    slab = np.empty(cap, np.int64)
    n = cut_compiled(times, counts, ends, grid, edge, t0, t1, slab)
    rows = np.empty((n, EDGE_ROW))
    owner = np.empty(n, np.int64)
    kept = 0
    for i in range(n):
        a = edge[i]
        b = nxt[a]
        ax0, ay0 = place_compiled(times, xs, ys, counts, a, t0[i])
        ax1, ay1 = place_compiled(times, xs, ys, counts, a, t1[i])
        bx0, by0 = place_compiled(times, xs, ys, counts, b, t0[i])
        bx1, by1 = place_compiled(times, xs, ys, counts, b, t1[i])
        if not ((ax0 != bx0) or (ay0 != by0) or (ax1 != bx1) or (ay1 != by1)):
            continue
        dx = shift * slab[i]
        rows[kept, 0] = min(min(ax0, ax1), min(bx0, bx1)) + dx - eps
        rows[kept, 1] = min(min(ay0, ay1), min(by0, by1)) - eps
        rows[kept, 2] = max(max(ax0, ax1), max(bx0, bx1)) + dx + eps
        rows[kept, 3] = max(max(ay0, ay1), max(by0, by1)) + eps
        rows[kept, 4], rows[kept, 5] = t0[i], t1[i]
        rows[kept, 6], rows[kept, 7], rows[kept, 8], rows[kept, 9] = ax0, ay0, ax1, ay1
        rows[kept, 10], rows[kept, 11], rows[kept, 12], rows[kept, 13] = bx0, by0, bx1, by1
        rows[kept, 14] = (ax0 != ax1) or (ay0 != ay1) or (bx0 != bx1) or (by0 != by1)
        owner[kept] = a
        kept += 1
    order = float_order_compiled(rows[:kept, 0])
    return rows[order], owner[order]


edge_pieces_compiled = kernel(edge_pieces)


def piece_contacts(vp, vown, ep, eown, nxt, eps, scale):
    """``(t, v, e)``: the roots of every vertex piece against every edge piece near it.

    The broad phase is a sweep in x over both tables (sorted by their
    boxes' left sides) in two halves: the edge pieces whose box starts
    within a vertex piece's x range, then the vertex pieces whose box starts
    strictly within an edge piece's (together every pair that overlaps in
    x, once). Then y, the pieces' time spans (they must overlap), two
    pieces that both rest (nothing starts between them) and adjacency; each
    pair left meets the narrow phase at once, reading rows that the sweep
    has just read.
    """
    nv, ne = len(vp), len(ep)
    cap = 1024
    ct = np.empty(cap)
    cv = np.empty(cap, np.int64)
    ce = np.empty(cap, np.int64)
    nc = 0
    roots = np.empty(2)
    for half in range(2):
        f = 0
        for o in range(nv if half == 0 else ne):
            if half == 0:
                xlo, ylo, xhi, yhi = vp[o, 0], vp[o, 1], vp[o, 2], vp[o, 3]
                while f < ne and ep[f, 0] < xlo:
                    f += 1
            else:
                xlo, ylo, xhi, yhi = ep[o, 0], ep[o, 1], ep[o, 2], ep[o, 3]
                while f < nv and vp[f, 0] <= xlo:
                    f += 1
            q = f
            while True:
                if half == 0:
                    if q >= ne or ep[q, 0] > xhi:
                        break
                    iv, ie = o, q
                    oy0, oy1 = ep[q, 1], ep[q, 3]
                else:
                    if q >= nv or vp[q, 0] > xhi:
                        break
                    iv, ie = q, o
                    oy0, oy1 = vp[q, 1], vp[q, 3]
                q += 1
                if not (oy0 <= yhi and ylo <= oy1):
                    continue
                tv0, tv1, te0, te1 = vp[iv, 4], vp[iv, 5], ep[ie, 4], ep[ie, 5]
                lo = max(tv0, te0)
                hi = min(tv1, te1)
                if not hi > lo:
                    continue
                if vp[iv, 10] == 0.0 and ep[ie, 14] == 0.0:
                    continue
                v = vown[iv]
                e = eown[ie]
                if v == e or v == nxt[e]:
                    continue
                # everything is linear on [lo, hi]: interpolate within the pieces
                hv = tv1 - tv0
                he = te1 - te0
                fv0, fv1 = (lo - tv0) / hv, (hi - tv0) / hv
                fe0, fe1 = (lo - te0) / he, (hi - te0) / he
                px0, py0, px1, py1 = vp[iv, 6], vp[iv, 7], vp[iv, 8], vp[iv, 9]
                dqx, dqy = px1 - px0, py1 - py0
                q0x, q0y = px0 + fv0 * dqx, py0 + fv0 * dqy
                q1x, q1y = px0 + fv1 * dqx, py0 + fv1 * dqy
                ax0, ay0, ax1, ay1 = ep[ie, 6], ep[ie, 7], ep[ie, 8], ep[ie, 9]
                bx0, by0, bx1, by1 = ep[ie, 10], ep[ie, 11], ep[ie, 12], ep[ie, 13]
                dax, day, dbx, dby = ax1 - ax0, ay1 - ay0, bx1 - bx0, by1 - by0
                a0x, a0y = ax0 + fe0 * dax, ay0 + fe0 * day
                a1x, a1y = ax0 + fe1 * dax, ay0 + fe1 * day
                b0x, b0y = bx0 + fe0 * dbx, by0 + fe0 * dby
                b1x, b1y = bx0 + fe1 * dbx, by0 + fe1 * dby
                # A vertex stacked on an end of the edge for the whole piece
                # (equal to the bit at both ends, all three linear: equal
                # throughout) sits on the edge's end, never inside it: no
                # crossing starts there, and such pairs are most of the
                # candidates of growth morphs. Rounding keeps the pair.
                if ((q0x == a0x and q0y == a0y and q1x == a1x and q1y == a1y)
                        or (q0x == b0x and q0y == b0y and q1x == b1x and q1y == b1y)):
                    continue
                n_roots = contacts_compiled(q0x, q0y, q1x, q1y, a0x, a0y, a1x, a1y,
                                            b0x, b0y, b1x, b1y, eps, scale, roots)
                for j in range(n_roots):
                    r = roots[j]
                    # a root at the end of a piece is the root at the start
                    # of the next pieces, looked at anyway (nothing starts at 1)
                    if not (r < 1.0 or hi >= 1.0):
                        continue
                    if nc == cap:
                        cap *= 2
                        ct = grown_compiled(ct, nc, cap)
                        cv = grown_compiled(cv, nc, cap)
                        ce = grown_compiled(ce, nc, cap)
                    ct[nc] = lo + r * (hi - lo)
                    cv[nc] = v
                    ce[nc] = e
                    nc += 1
    return ct[:nc], cv[:nc], ce[:nc]


piece_contacts_compiled = kernel(piece_contacts)


def crossings_after(ct, cv, ce, times, xs, ys, counts, nxt, prv, eps):
    """The contacts ``(t, v, e)`` after which the vertex's edges cross the edge
    properly, and the time looked at: ``(t, v, e, after)``.

    Each contact once (by pair, then time: the same contact seen by two
    pieces or as a double root), looked at just after it: half-way to the
    next root of the same pair, or a small step if none follows soon.
    """
    order = pair_order_compiled(cv, ce, ct, len(nxt))
    ct, cv, ce = ct[order], cv[order], ce[order]
    nc = len(ct)
    keep = np.ones(nc, np.bool_)
    for i in range(1, nc):
        keep[i] = ct[i] != ct[i - 1] or cv[i] != cv[i - 1] or ce[i] != ce[i - 1]
    ct, cv, ce = ct[keep], cv[keep], ce[keep]
    nc = len(ct)
    hit = np.zeros(nc, np.bool_)
    after = np.empty(nc)
    last_v, last_a = -1, np.nan
    ux = uy = qx = qy = wx = wy = 0.0
    for i in range(nc):
        t = ct[i]
        same_next = i + 1 < nc and cv[i + 1] == cv[i] and ce[i + 1] == ce[i]
        nxt_t = ct[i + 1] if same_next else 1.0
        a = min(t + min(0.5 * (nxt_t - t), 1e-6), 1.0)
        if a <= t:
            a = min(t + 1e-9, 1.0)
        after[i] = a
        v, e = cv[i], ce[i]
        f = nxt[e]
        w = nxt[v]
        u = prv[v]
        if v != last_v or a != last_a:  # the vertex's side, shared by its run of contacts
            ux, uy = place_compiled(times, xs, ys, counts, u, a)
            qx, qy = place_compiled(times, xs, ys, counts, v, a)
            wx, wy = place_compiled(times, xs, ys, counts, w, a)
            last_v, last_a = v, a
        ax, ay = place_compiled(times, xs, ys, counts, e, a)
        bx, by = place_compiled(times, xs, ys, counts, f, a)
        if not (u == e or u == f or v == e or v == f):
            if proper_compiled(ux, uy, qx, qy, ax, ay, bx, by, eps):
                hit[i] = True
                continue
        if not (v == e or v == f or w == e or w == f):
            hit[i] = proper_compiled(qx, qy, wx, wy, ax, ay, bx, by, eps)
    return ct[hit], cv[hit], ce[hit], after[hit]


crossings_after_compiled = kernel(crossings_after)


def crossing_candidates(times, xs, ys, counts, nxt, prv, eps, scale, slabs):
    """Every contact of a vertex with a non-adjacent edge after which they cross.

    Returns ``(t, v, e, after)``: the time of the contact, the vertex, the
    edge (by its first vertex) and the time just after, at which the
    vertex's edges cross the edge properly (see
    :func:`growmorph.certificate.first_crossing_time`). The steps: pieces
    of motion of every vertex and edge, their contacts (a sweep and the
    quadratics), the look after each contact.
    """
    grid = np.linspace(0.0, 1.0, slabs + 1)
    shift = 3.0 * scale
    vp, vown = vertex_pieces_compiled(times, xs, ys, counts, grid, shift)
    ep, eown = edge_pieces_compiled(times, xs, ys, counts, nxt, grid, shift, eps)
    ct, cv, ce = piece_contacts_compiled(vp, vown, ep, eown, nxt, eps, scale)
    return crossings_after_compiled(ct, cv, ce, times, xs, ys, counts, nxt, prv, eps)


crossing_candidates_compiled = kernel(crossing_candidates)


def first_crossings(times, points, counts, nxt, prv, eps, scale, slabs):
    """:func:`simplify` and :func:`crossing_candidates` in one call (one hand-over of
    the GIL: the certificate's helper thread runs it first thing)."""
    times, xs, ys, counts = simplify_compiled(times, points, counts, scale)
    return crossing_candidates_compiled(times, xs, ys, counts, nxt, prv, eps, scale, slabs)


first_crossings_compiled = kernel(first_crossings)



def traces(ring, shape, off_tol):
    """Whether ``ring`` runs along ``shape``: its vertices in order and every other
    vertex of ``ring`` strictly inside the edge of ``shape`` it lies on, moving forward.

    One walk around the ring from the first vertex equal to the shape's
    first: a vertex equal to the next vertex of the shape moves on to the
    next edge; any other vertex must lie on the current edge (at most
    ``off_tol`` from its line), strictly between its ends and strictly past
    the vertex before it (no spike). At the end every shape vertex must
    have been met. True means the ring's region is the shape's; False only
    means "not recognised".
    """
    n, m = shape.shape[0], ring.shape[0]
    if n < 3 or m < n:
        return False
    start = -1
    for i in range(m):
        if ring[i, 0] == shape[0, 0] and ring[i, 1] == shape[0, 1]:
            start = i
            break
    if start < 0:
        return False
    k = 0  # the current edge: shape[k] -> shape[k + 1]
    before = 0.0  # the previous vertex's place along it
    for step in range(1, m):
        px, py = ring[(start + step) % m, 0], ring[(start + step) % m, 1]
        if k + 1 < n and px == shape[k + 1, 0] and py == shape[k + 1, 1]:
            k += 1
            before = 0.0
            continue
        ax, ay = shape[k, 0], shape[k, 1]
        b = (k + 1) % n
        dx, dy = shape[b, 0] - ax, shape[b, 1] - ay
        wx, wy = px - ax, py - ay
        length2 = max(dx * dx + dy * dy, TINY)
        s = (wx * dx + wy * dy) / length2
        off = abs(dx * wy - dy * wx) / math.sqrt(length2)
        if not (off <= off_tol and s > 0 and s < 1 and s > before):
            return False
        before = s
    return k == n - 1


traces_compiled = kernel(traces)


#: :func:`traced_end`'s verdicts: the frame runs along the input; it has fewer
#: than three distinct vertices; anything else (not finite, or not recognised:
#: the caller looks closer).
TRACED, COLLAPSED_END, LOOK_CLOSER = 0, 1, 2


def traced_end(frame, shape, off_tol):
    """An end frame against its input in one call: :data:`TRACED` where, finite and
    without its repeated vertices (cyclically, :func:`growmorph.geometry.distinct_vertices`),
    it :func:`traces` ``shape``."""
    bad, ring, _, _ = distinct_vertices_compiled(frame)
    if bad >= 0:
        return LOOK_CLOSER
    if len(ring) < 3:
        return COLLAPSED_END
    return TRACED if traces_compiled(ring, shape, off_tol) else LOOK_CLOSER


traced_end_compiled = kernel(traced_end)
