"""Geodesic growing's visibility tests and nearest-source searches as compiled loops.

:mod:`.geodesic` explains the method; this module is its innermost
arithmetic, written as loops over one point (or segment) at a time instead
of numpy calls over tables. A visibility query of geodesic growth holds a
few dozen segments against a few dozen edges, so as numpy calls its cost
was the calls' overhead, not the arithmetic.

The numbers are those of the array code they replace, bit for bit: every
expression is written in the array code's order (``a - b`` before the
product, a sum of two products as ``x0 * y0 + x1 * y1``, the same
tolerances), and the searches visit their candidates in the order that gives
the array code's pick (a stable order by distance, the lowest index among
equal distances). Lengths are ``np.hypot`` (compiled, the C library's
``hypot``, which numpy's is; Python's own ``math.hypot`` differs from it in
the last bit, so plain-Python runs use numpy's too). One thing is not the
same bit for bit: angles come from the C library's ``atan2``, and numpy's
(vectorised) may differ from it in the last bit. Angles only meet the
wedge test, whose slack (1e-9 radians) is seven orders above that, so no
verdict changes unless a direction lies a billionth of a radian off a
wedge's side to within rounding.

Layout: points and directions are ``(n, 2)`` float64 arrays; the region is
passed as one table ``edges`` ``(n, 12)``, a row per edge ``a -> b``: ``a``,
``b``, the edge's box (low, high corner) and the interior wedge (out, in)
at its start vertex (each boundary vertex starts one edge); columns
``EDGE_A, EDGE_B, EDGE_LO, EDGE_HI, EDGE_OUT, EDGE_IN`` (x, then y). One
table, not six arrays: every array a compiled call takes costs two atomic
reference counts, which were a third of the time of a visibility test. A
wedge is given as its two sides; an end without a wedge has ``has_w`` False
and its sides are ignored.

Functions are written plain and compiled at import by
:func:`growmorph._jit.kernel` (``NUMBA_DISABLE_JIT=1`` runs them as Python).
"""

import math

import numpy as np

from .._jit import kernel
from ..tolerance import TINY

__all__ = ["EDGE_A", "EDGE_B", "EDGE_HI", "EDGE_IN", "EDGE_LO", "EDGE_OUT",
           "bent_feet_compiled", "bent_feet_into_compiled", "chain_roots_compiled",
           "corner_search_compiled", "in_wedge_compiled", "lex_order_compiled",
           "node_graph_compiled", "padded_paths_compiled", "relax_dense_compiled",
           "shared_knots_compiled", "stable_order_compiled", "straight_feet_compiled",
           "straight_feet_into_compiled", "visible_segments_compiled", "wedge_by_angles_compiled"]

_TWO_PI = 2.0 * np.pi
#: Columns of the ``edges`` table (x; y is the next one).
EDGE_A, EDGE_B, EDGE_LO, EDGE_HI, EDGE_OUT, EDGE_IN = 0, 2, 4, 6, 8, 10
#: Angular slack of the wedge test (radians), as in ``_Region._in_wedge``.
_WEDGE_TOL = 1e-9
#: Sine of the angle beyond which :func:`in_wedge` decides by signs.
_FAR = 1e-6
#: Products of squared lengths inside this range are normal numbers.
_NORMAL_LO, _NORMAL_HI = 1e-280, 1e280


def wedge_by_angles(dx, dy, ox, oy, ix, iy):
    """Whether direction ``d`` lies in the closed wedge swept CCW from ``o`` to ``i``.

    ``_Region._in_wedge`` for one direction: a zero-width wedge (a spike of the
    region) is all around; a direction a rounding error clockwise of ``o`` is in.
    """
    base = math.atan2(oy, ox)
    span = np.mod(math.atan2(iy, ix) - base, _TWO_PI)
    if span < _WEDGE_TOL:
        span = _TWO_PI
    ang = np.mod(math.atan2(dy, dx) - base, _TWO_PI)
    if ang > _TWO_PI - _WEDGE_TOL:
        ang = 0.0
    return ang <= span + _WEDGE_TOL


wedge_by_angles_compiled = kernel(wedge_by_angles)


def in_wedge(dx, dy, ox, oy, ix, iy):
    """:func:`wedge_by_angles`' verdict, by cross products where that is certain.

    Three ``atan2`` calls cost some 80 ns; most directions are far from the
    wedge's sides, and there the verdict follows from signs alone. Where
    ``d`` and ``i`` are each more than ``_FAR`` radians (sine) off ``o``'s
    line and off each other, angles measured from ``o`` compare as: ``d``
    before ``i`` iff ``d`` is in the upper half-plane of ``o`` and ``i`` in
    the lower, or both in one and ``i`` is CCW of ``d``. That margin is three
    orders above the angle test's slack and twelve above its rounding, so
    both give the same verdict. A half-plane (``i`` within half that margin
    of ``-o``, the wedge of a point on an edge) is decided by ``d``'s side of
    ``o`` alone where ``d`` is that far off ``o``'s line. Anywhere closer (or
    with lengths whose squares leave the normal range) the angles decide.
    """
    oo = ox * ox + oy * oy
    dd = dx * dx + dy * dy
    ii = ix * ix + iy * iy
    od, oi, di = oo * dd, oo * ii, dd * ii
    if od > _NORMAL_LO and oi > _NORMAL_LO and di > _NORMAL_LO and od < _NORMAL_HI \
            and oi < _NORMAL_HI and di < _NORMAL_HI:
        cd = ox * dy - oy * dx  # d's side of o
        ci = ox * iy - oy * ix  # i's side of o
        cdi = dx * iy - dy * ix  # i's side of d
        far2 = _FAR * _FAR
        if cd * cd > far2 * od:
            if ci * ci > far2 * oi and cdi * cdi > far2 * di:
                if (cd > 0) != (ci > 0):
                    return cd > 0
                return cdi > 0
            if ox * ix + oy * iy < 0 and 4.0 * ci * ci < far2 * oi:
                # a half-plane (i within half the margin of -o): d's side of o decides
                return cd > 0
    return wedge_by_angles_compiled(dx, dy, ox, oy, ix, iy)


in_wedge_compiled = kernel(in_wedge)


def clamped_param(x, y, ax, ay, ex, ey):
    """Where ``(x, y)`` projects on the segment from ``a`` along ``e``, clamped to [0, 1]."""
    el2 = ex * ex + ey * ey
    if el2 < TINY:
        el2 = TINY
    s = ((x - ax) * ex + (y - ay) * ey) / el2
    if s < 0.0:
        return 0.0
    if s > 1.0:
        return 1.0
    return s


clamped_param_compiled = kernel(clamped_param)


def covers_point(mx, my, edges, eps_len):
    """Whether point ``m`` is inside the region (even-odd) or within ``eps_len`` of its boundary."""
    crossings = 0
    near = np.inf
    for k in range(len(edges)):
        ax, ay, bx, by = edges[k, 0], edges[k, 1], edges[k, 2], edges[k, 3]
        if (ay <= my) != (by <= my):
            xi = ax + (my - ay) * (bx - ax) / (by - ay)
            if mx < xi:
                crossings += 1
        ex, ey = bx - ax, by - ay
        t = clamped_param_compiled(mx, my, ax, ay, ex, ey)
        h = np.hypot(ax + t * ex - mx, ay + t * ey - my)
        if h < near:
            near = h
    return crossings % 2 == 1 or near <= eps_len


covers_point_compiled = kernel(covers_point)


def segment_clear(px, py, qx, qy, edges, eps_len, eps_area):
    """Whether segment ``p -> q`` crosses no region edge properly and passes through
    no boundary vertex to the outside (the ends' wedges are the caller's).

    Only edges whose boxes meet the segment's box grown by ``eps_len`` are
    tested, as ``geometry.box_pairs`` finds them: a vertex near the segment's
    line counts as on it only there.
    """
    dx, dy = qx - px, qy - py
    lox, hix = min(px, qx) - eps_len, max(px, qx) + eps_len
    loy, hiy = min(py, qy) - eps_len, max(py, qy) + eps_len
    dd = dx * dx + dy * dy
    if dd < TINY:
        dd = TINY
    for k in range(len(edges)):
        if not (lox <= edges[k, 6] and edges[k, 4] <= hix and loy <= edges[k, 7]
                and edges[k, 5] <= hiy):
            continue
        ax, ay, bx, by = edges[k, 0], edges[k, 1], edges[k, 2], edges[k, 3]
        ex, ey = bx - ax, by - ay
        o1 = dx * (ay - py) - dy * (ax - px)
        o2 = dx * (by - py) - dy * (bx - px)
        o3 = ex * (py - ay) - ey * (px - ax)
        o4 = ex * (qy - ay) - ey * (qx - ax)
        if ((o1 > eps_area and o2 < -eps_area) or (o1 < -eps_area and o2 > eps_area)) and (
                (o3 > eps_area and o4 < -eps_area) or (o3 < -eps_area and o4 > eps_area)):
            return False
        # the edge's start vertex on the segment: the segment must stay inside there
        if abs(o1) <= eps_area:
            s = ((ax - px) * dx + (ay - py) * dy) / dd
            if s > 1e-9 and s < 1 - 1e-9:
                wox, woy, wix, wiy = edges[k, 8], edges[k, 9], edges[k, 10], edges[k, 11]
                if not (in_wedge_compiled(dx, dy, wox, woy, wix, wiy)
                        and in_wedge_compiled(-dx, -dy, wox, woy, wix, wiy)):
                    return False
    return True


segment_clear_compiled = kernel(segment_clear)


def segment_visible(px, py, qx, qy, has_wp, wpox, wpoy, wpix, wpiy,
                    has_wq, wqox, wqoy, wqix, wqiy, edges, eps_len, eps_area):
    """Whether segment ``p -> q`` lies in the closed region (``_Region.visible``
    for one segment; ``wpo, wpi``: the wedge's sides at ``p``, ``wqo, wqi`` at ``q``).

    A segment of rounding size (at most ``eps_len``) is visible wherever it
    is. Otherwise it must leave each end with a known wedge into that wedge,
    be clear of the edges, and, with an end of unknown wedge, have its
    midpoint covered.
    """
    dx, dy = qx - px, qy - py
    # hypot >= the larger coordinate: only a segment within eps_len on both needs it
    if abs(dx) <= eps_len and abs(dy) <= eps_len and np.hypot(dx, dy) <= eps_len:
        return True
    if has_wp and not in_wedge_compiled(dx, dy, wpox, wpoy, wpix, wpiy):
        return False
    if has_wq and not in_wedge_compiled(-dx, -dy, wqox, wqoy, wqix, wqiy):
        return False
    if not segment_clear_compiled(px, py, qx, qy, edges, eps_len, eps_area):
        return False
    if has_wp and has_wq:
        return True
    return covers_point_compiled(0.5 * (px + qx), 0.5 * (py + qy), edges, eps_len)


segment_visible_compiled = kernel(segment_visible)


def visible_segments(p, q, has_wp, wp_out, wp_in, has_wq, wq_out, wq_in, edges, eps_len,
                     eps_area):
    """:func:`segment_visible` of every segment ``p[i] -> q[i]``: an ``(n,)`` bool array."""
    n = len(p)
    ok = np.empty(n, np.bool_)
    for i in range(n):
        po0 = po1 = pi0 = pi1 = qo0 = qo1 = qi0 = qi1 = 0.0  # no wedge: not read
        if has_wp:
            po0, po1, pi0, pi1 = wp_out[i, 0], wp_out[i, 1], wp_in[i, 0], wp_in[i, 1]
        if has_wq:
            qo0, qo1, qi0, qi1 = wq_out[i, 0], wq_out[i, 1], wq_in[i, 0], wq_in[i, 1]
        ok[i] = segment_visible_compiled(p[i, 0], p[i, 1], q[i, 0], q[i, 1],
                                         has_wp, po0, po1, pi0, pi1, has_wq, qo0, qo1, qi0, qi1,
                                         edges, eps_len, eps_area)
    return ok


visible_segments_compiled = kernel(visible_segments)


def straight_feet(x, has_wx, wx_out, wx_in, a, b, agrees, vertex_out, vertex_in, sigma,
                  edges, eps_len, eps_area):
    """Straight distance from each ``x`` to its nearest visible point of C0 (``_Source.direct``).

    C0's edges are ``a[j] -> b[j]``; ``sigma`` the arc length at its
    vertices, ``vertex_out/in`` the region's wedges there; ``agrees``: C0 runs
    with the region's boundary (the region on its left). Each point's
    candidates are its clamped feet on the edges, a foot within 1e-12 of an
    edge's end being that vertex exactly; they are tried nearest first
    (lowest edge first among equal distances), each with the wedge at the
    foot (the edge's inner half-plane, or the vertex's wedge), and the first
    visible one is taken.

    Returns ``(dist, foot, sig)``: ``+inf``, ``(0, 0)`` and 0 where no foot is
    visible.
    """
    n = len(x)
    dist, foot, sig = np.empty(n), np.empty((n, 2)), np.empty(n)
    straight_feet_into_compiled(x, has_wx, wx_out, wx_in, a, b, agrees, vertex_out, vertex_in,
                                sigma, edges, eps_len, eps_area, dist, foot, sig,
                                np.empty((5, len(a))))
    return dist, foot, sig


straight_feet_compiled = kernel(straight_feet)


def straight_feet_into(x, has_wx, wx_out, wx_in, a, b, agrees, vertex_out, vertex_in, sigma,
                       edges, eps_len, eps_area, dist, foot, sig, scratch):
    """:func:`straight_feet` into ``dist, foot, sig`` (``(n,)``, ``(n, 2)``, ``(n,)``),
    with ``scratch`` ``(5, len(a))`` for the feet: the C0-corner search calls it
    some thirty times a corner, and each array a call allocates costs as
    much as a point's feet on a short C0."""
    n, k = len(x), len(a)
    fx, fy, ss, dj, d2 = scratch[0], scratch[1], scratch[2], scratch[3], scratch[4]
    flip = 1.0 if agrees else -1.0
    for i in range(n):
        dist[i], foot[i, 0], foot[i, 1], sig[i] = np.inf, 0.0, 0.0, 0.0  # none seen yet
        x0, x1 = x[i, 0], x[i, 1]
        for j in range(k):
            ax, ay, bx, by = a[j, 0], a[j, 1], b[j, 0], b[j, 1]
            ex, ey = bx - ax, by - ay
            s = clamped_param_compiled(x0, x1, ax, ay, ex, ey)
            px, py = ax + s * ex, ay + s * ey
            if s <= 1e-12:
                px, py = ax, ay
            if s >= 1 - 1e-12:
                px, py = bx, by
            fx[j], fy[j], ss[j] = px, py, s
            dx, dy = px - x0, py - x1
            d2[j] = dx * dx + dy * dy
        # the nearest foot, the lowest edge among equal hypots: where the squares
        # are normal numbers, a foot whose square exceeds the least by 1e-12 is
        # surely farther (hypot and the square are each within 2 ulps), so only
        # the others need hypot now; the rest get it if the first is not seen
        m2 = np.inf
        lazy = True
        for j in range(k):
            if not d2[j] >= 0.0:  # NaN: no shortcut
                lazy = False
            m2 = min(m2, d2[j])
        lazy = lazy and m2 > _NORMAL_LO and m2 < _NORMAL_HI
        window = m2 * (1.0 + 1e-12)
        first = -1
        for j in range(k):
            if lazy and d2[j] > window:
                dj[j] = np.nan  # not yet computed
                continue
            dj[j] = np.hypot(fx[j] - x0, fy[j] - x1)
            if first < 0 or dj[j] < dj[first]:
                first = j
        order = np.empty(0, np.int64)
        for pos in range(k):
            if pos == 0:
                j = first
            else:
                if pos == 1:
                    for t in range(k):
                        if dj[t] != dj[t]:
                            dj[t] = np.hypot(fx[t] - x0, fy[t] - x1)
                    order = np.argsort(dj, kind="mergesort")
                j = order[pos]
            s = ss[j]
            at_a, at_b = s <= 1e-12, s >= 1 - 1e-12
            if at_b:
                wo0, wo1 = vertex_out[j + 1, 0], vertex_out[j + 1, 1]
                wi0, wi1 = vertex_in[j + 1, 0], vertex_in[j + 1, 1]
            elif at_a:
                wo0, wo1 = vertex_out[j, 0], vertex_out[j, 1]
                wi0, wi1 = vertex_in[j, 0], vertex_in[j, 1]
            else:  # the edge's inner half-plane
                wo0, wo1 = flip * (b[j, 0] - a[j, 0]), flip * (b[j, 1] - a[j, 1])
                wi0, wi1 = -wo0, -wo1
            if has_wx:
                xo0, xo1, xi0, xi1 = wx_out[i, 0], wx_out[i, 1], wx_in[i, 0], wx_in[i, 1]
            else:
                xo0, xo1, xi0, xi1 = wo0, wo1, wi0, wi1
            if segment_visible_compiled(x0, x1, fx[j], fy[j], has_wx, xo0, xo1, xi0, xi1,
                                        True, wo0, wo1, wi0, wi1, edges, eps_len, eps_area):
                dist[i] = dj[j]
                foot[i, 0], foot[i, 1] = fx[j], fy[j]
                if at_a:
                    sig[i] = sigma[j]
                elif at_b:
                    sig[i] = sigma[j + 1]
                else:
                    sig[i] = sigma[j] + s * (sigma[j + 1] - sigma[j])
                break


straight_feet_into_compiled = kernel(straight_feet_into)


def bent_feet(x, has_wx, wx_out, wx_in, dist, foot, sig, node_pts, node_dist, node_out, node_in,
              node_foot, node_sigma, root, cut, edges, eps_len, eps_area):
    """Shortest paths bent at a reflex node where they beat the straight ones (``_Field.query``).

    A path via node ``u`` is ``|x - u| + node_dist[u]`` long; the nodes that
    beat the straight distance ``dist`` by more than ``cut`` are tried
    shortest first (lowest node first among equals), and the first one ``x``
    sees is taken: the shortest visible one. Its foot and sigma are those of
    ``root[u]``, the first node of its path.

    Returns new ``(dist, via, foot, sig)``; ``via`` is -1 where the straight
    path stays.
    """
    n, r = len(x), len(node_pts)
    dist, foot, sig = dist.copy(), foot.copy(), sig.copy()
    via = np.empty(n, np.int64)
    bent_feet_into_compiled(x, has_wx, wx_out, wx_in, dist, foot, sig, node_pts, node_dist,
                            node_out, node_in, node_foot, node_sigma, root, cut, edges, eps_len,
                            eps_area, via, np.empty(r), np.empty(r, np.int64))
    return dist, via, foot, sig


bent_feet_compiled = kernel(bent_feet)


def bent_feet_into(x, has_wx, wx_out, wx_in, dist, foot, sig, node_pts, node_dist, node_out,
                   node_in, node_foot, node_sigma, root, cut, edges, eps_len, eps_area, via, lb,
                   tried):
    """:func:`bent_feet` in place: ``dist, foot, sig`` updated, ``via`` written;
    ``lb`` and ``tried`` ``(len(node_pts),)`` scratch (see :func:`straight_feet_into`)."""
    n, r = len(x), len(node_pts)
    tried[:] = -1  # the point that tried node j last
    for i in range(n):
        via[i] = -1
        x0, x1 = x[i, 0], x[i, 1]
        limit = dist[i] - cut
        m = 0
        for j in range(r):
            ex, ey = x0 - node_pts[j, 0], x1 - node_pts[j, 1]
            e2 = ex * ex + ey * ey
            # a node whose bound surely reaches the limit needs no hypot: where e2
            # is a normal number its square root is within 3 ulps of hypot
            if e2 > _NORMAL_LO and e2 < _NORMAL_HI and (
                    np.sqrt(e2) * (1.0 - 1e-14) + node_dist[j] >= limit):
                lb[j] = np.inf  # no candidate: its bound is never read
                continue
            lb[j] = np.hypot(ex, ey) + node_dist[j]
            if lb[j] < limit:
                m += 1
        for _ in range(m):
            # the next candidate in a stable sort by bound: the lowest untried one,
            # the lowest node among equals (a search per step: the first is mostly seen)
            j = -1
            for k in range(r):
                if tried[k] != i and lb[k] < limit and (j < 0 or lb[k] < lb[j]):
                    j = k
            tried[j] = i
            xo0 = xo1 = xi0 = xi1 = 0.0  # no wedge at x: not read
            if has_wx:
                xo0, xo1, xi0, xi1 = wx_out[i, 0], wx_out[i, 1], wx_in[i, 0], wx_in[i, 1]
            if segment_visible_compiled(
                    x0, x1, node_pts[j, 0], node_pts[j, 1], has_wx, xo0, xo1, xi0, xi1,
                    True, node_out[j, 0], node_out[j, 1], node_in[j, 0], node_in[j, 1],
                    edges, eps_len, eps_area):
                dist[i] = lb[j]
                via[i] = j
                f = root[j]
                foot[i, 0], foot[i, 1] = node_foot[f, 0], node_foot[f, 1]
                sig[i] = node_sigma[f]
                break


bent_feet_into_compiled = kernel(bent_feet_into)


def relax_dense(d0, w):
    """Shortest distances from a super-source and predecessors (``_shortest``'s dense case).

    Bellman-Ford rounds over the full table, each round from the previous
    round's distances (not updated in place), a node's predecessor the lowest
    one among equal offers: the array code's rounds, as loops.
    """
    r = len(d0)
    dist = d0.copy()
    pred = np.full(r, -1, np.int64)
    for _ in range(r):
        new_dist, new_pred = dist.copy(), pred.copy()
        changed = False
        for j in range(r):
            kbest = 0
            best = dist[0] + w[0, j]
            for k in range(1, r):
                v = dist[k] + w[k, j]
                if v < best:
                    best, kbest = v, k
            if best < dist[j]:
                new_dist[j], new_pred[j] = best, kbest
                changed = True
        if not changed:
            break
        dist, pred = new_dist, new_pred
    return dist, pred


relax_dense_compiled = kernel(relax_dense)


def chain_roots(pred):
    """The first node of each node's predecessor chain (the one whose predecessor is -1)."""
    r = len(pred)
    root = np.arange(r)
    for k in range(r):
        u = k
        for _ in range(r):
            if pred[u] < 0:
                break
            u = pred[u]
        root[k] = u
    return root


chain_roots_compiled = kernel(chain_roots)


def node_graph(pts, node_out, node_in, edges, eps_len, eps_area):
    """The visibility graph of the reflex nodes: ``w[i, j]`` their distance where they
    see each other (each end leaves into its wedge), ``+inf`` elsewhere."""
    r = len(pts)
    w = np.full((r, r), np.inf)
    for i in range(r):
        for j in range(i + 1, r):
            if segment_visible_compiled(pts[i, 0], pts[i, 1], pts[j, 0], pts[j, 1],
                                        True, node_out[i, 0], node_out[i, 1], node_in[i, 0],
                                        node_in[i, 1], True, node_out[j, 0], node_out[j, 1],
                                        node_in[j, 0], node_in[j, 1], edges, eps_len, eps_area):
                h = np.hypot(pts[i, 0] - pts[j, 0], pts[i, 1] - pts[j, 1])
                w[i, j] = h
                w[j, i] = h
    return w


node_graph_compiled = kernel(node_graph)


def lex_order(k0, k1, k2):
    """Indices that sort entries stably by ``k0``, then ``k1``, then ``k2``:
    ``np.lexsort((k2, k1, k0))``, each key in numpy's order (ascending, NaN last).

    A bottom-up merge sort over runs of 16 sorted by insertion, written out
    here: numba's own mergesort (``np.argsort(kind="mergesort")``) took
    five microseconds for 200 values, and the knot sharing sorts five times
    per part. Entries move only past ones strictly after them, so equal
    entries keep their order. Two runs already in order (the right one's
    first not before the left one's last) are copied, not merged: the
    front's keys and the knots' radii come mostly in order.
    """
    n = len(k0)
    idx = np.arange(n)
    buf = np.empty(n, np.int64)
    run = 16
    for lo in range(0, n, run):
        for t in range(lo + 1, min(lo + run, n)):
            k = idx[t]
            s = t
            while s > lo:
                j = idx[s - 1]
                # entry k before entry j, key by key (NaN after numbers, equal to NaN)
                if k0[k] < k0[j] or (k0[j] != k0[j] and k0[k] == k0[k]):
                    pass
                elif k0[j] < k0[k] or (k0[k] != k0[k] and k0[j] == k0[j]):
                    break
                elif k1[k] < k1[j] or (k1[j] != k1[j] and k1[k] == k1[k]):
                    pass
                elif k1[j] < k1[k] or (k1[k] != k1[k] and k1[j] == k1[j]):
                    break
                elif not (k2[k] < k2[j] or (k2[j] != k2[j] and k2[k] == k2[k])):
                    break
                idx[s] = j
                s -= 1
            idx[s] = k
    width = run
    while width < n:
        for lo in range(0, n, 2 * width):
            mid, hi = min(lo + width, n), min(lo + 2 * width, n)
            i, j, t = lo, mid, lo
            if mid < hi:  # the runs already in order (the right one's first not
                # before the left one's last): a copy
                a, b = idx[mid - 1], idx[mid]
                ordered = False
                if k0[b] < k0[a] or (k0[a] != k0[a] and k0[b] == k0[b]):
                    pass
                elif k0[a] < k0[b] or (k0[b] != k0[b] and k0[a] == k0[a]):
                    ordered = True
                elif k1[b] < k1[a] or (k1[a] != k1[a] and k1[b] == k1[b]):
                    pass
                elif k1[a] < k1[b] or (k1[b] != k1[b] and k1[a] == k1[a]):
                    ordered = True
                else:
                    ordered = not (k2[b] < k2[a] or (k2[a] != k2[a] and k2[b] == k2[b]))
                if ordered:
                    for t in range(lo, hi):
                        buf[t] = idx[t]
                    continue
            while i < mid and j < hi:
                a, b = idx[i], idx[j]
                # take b first only if it sorts strictly before a
                if k0[b] < k0[a] or (k0[a] != k0[a] and k0[b] == k0[b]):
                    first = True
                elif k0[a] < k0[b] or (k0[b] != k0[b] and k0[a] == k0[a]):
                    first = False
                elif k1[b] < k1[a] or (k1[a] != k1[a] and k1[b] == k1[b]):
                    first = True
                elif k1[a] < k1[b] or (k1[b] != k1[b] and k1[a] == k1[a]):
                    first = False
                else:
                    first = k2[b] < k2[a] or (k2[a] != k2[a] and k2[b] == k2[b])
                if first:
                    buf[t] = b
                    j += 1
                else:
                    buf[t] = a
                    i += 1
                t += 1
            while i < mid:
                buf[t] = idx[i]
                i += 1
                t += 1
            while j < hi:
                buf[t] = idx[j]
                j += 1
                t += 1
        idx, buf = buf, idx
        width *= 2
    return idx


lex_order_compiled = kernel(lex_order)


def stable_order(values):
    """Indices that sort ``values`` stably (equal values keep their order, NaN last):
    ``np.argsort(values, kind="stable")`` by :func:`lex_order`."""
    return lex_order_compiled(values, values, values)


stable_order_compiled = kernel(stable_order)


def shared_knots(pts, rad, owner, length, ang, q):
    """``_share_knots`` after its paths are laid flat: the knots with every segment's
    motion's knots inserted strictly inside its radius range.

    ``pts, rad, owner``: the knots of all paths, path after path; ``length[k]``
    and ``ang[k]``: the length and direction angle of the step from knot ``k``
    to ``k + 1`` (numpy's ``hypot`` and ``arctan2``, computed by the caller so
    that the keys are the array code's to the bit); ``q``: the length up to
    which a step is no segment.

    A segment's motion is its key: the rounded angle, offset of its line and
    radius at the line's origin. Motions are numbered in the lexicographic
    order of their keys; each motion's knots (its segments' starts, then their
    ends) are sorted by ``motion * big + radius`` and one of each equal key is
    kept, the first; every segment takes those of its motion's knots whose key
    lies strictly between its own ends' keys, in order, after its start.

    Returns ``(pts, rad, owner)``: the inputs themselves when nothing is shared.
    """
    nk = len(rad)
    seg = np.empty(max(nk - 1, 0), np.int64)
    m = 0
    for k in range(nk - 1):
        if owner[k] == owner[k + 1] and length[k] > q:
            seg[m] = k
            m += 1
    if m < 2:
        return pts, rad, owner
    seg = seg[:m]
    keys = np.empty((m, 3), np.int64)
    for s in range(m):
        k = seg[s]
        dx, dy = pts[k + 1, 0] - pts[k, 0], pts[k + 1, 1] - pts[k, 1]
        u0, u1 = dx / length[k], dy / length[k]
        offset = u0 * pts[k, 1] - u1 * pts[k, 0]
        origin = rad[k] - (u0 * pts[k, 0] + u1 * pts[k, 1])
        keys[s, 0] = np.int64(np.rint(ang[k] * 1e9))
        keys[s, 1] = np.int64(np.rint(offset / q))
        keys[s, 2] = np.int64(np.rint(origin / q))
    # motions numbered in key order (a lexsort as three stable passes)
    o = lex_order_compiled(keys[:, 0].copy(), keys[:, 1].copy(), keys[:, 2].copy())
    group = np.empty(m, np.int64)
    size = np.zeros(m, np.int64)
    g = 0
    for t in range(m):
        if t > 0 and (keys[o[t], 0] != keys[o[t - 1], 0] or keys[o[t], 1] != keys[o[t - 1], 1]
                      or keys[o[t], 2] != keys[o[t - 1], 2]):
            g += 1
        group[o[t]] = g
        size[g] += 1
    n_shared = 0
    for s in range(m):
        if size[group[s]] > 1:
            n_shared += 1
    if n_shared == 0:
        return pts, rad, owner
    # the shared segments by motion, in segment order within one: a stable sort
    # of their motion numbers 0 .. g, by counting
    at = np.zeros(g + 2, np.int64)
    for s in range(m):
        if size[group[s]] > 1:
            at[group[s] + 1] += 1
    for t in range(g + 1):
        at[t + 1] += at[t]
    js = np.empty(n_shared, np.int64)
    gs = np.empty(n_shared, np.int64)
    for s in range(m):
        gr = group[s]
        if size[gr] > 1:
            js[at[gr]], gs[at[gr]] = seg[s], gr
            at[gr] += 1
    # the knots of each motion, by key; the first of equal keys kept
    big = 1.0
    for k in range(nk):
        if abs(rad[k]) > big:
            big = abs(rad[k])
    big = 4.0 * big + 1.0  # keeps the motions apart
    key = np.empty(2 * n_shared)
    kr = np.empty(2 * n_shared)
    kp = np.empty((2 * n_shared, 2))
    for c in range(n_shared):
        for end in range(2):
            t = c + end * n_shared
            kr[t] = rad[js[c] + end]
            kp[t, 0], kp[t, 1] = pts[js[c] + end, 0], pts[js[c] + end, 1]
            key[t] = float(gs[c]) * big + kr[t]
    o = stable_order_compiled(key)
    unique = np.empty(2 * n_shared, np.int64)
    kept = 0
    for t in range(2 * n_shared):
        if t == 0 or key[o[t]] - key[o[t - 1]] > 0:
            unique[kept] = o[t]
            kept += 1
    o = unique[:kept]
    key, kr, kp = key[o], kr[o], kp[o]
    # each segment's knots strictly inside its range, by knot after which they go
    first = np.full(nk, 0, np.int64)
    last = np.full(nk, 0, np.int64)
    total = 0
    for c in range(n_shared):
        g = float(gs[c]) * big
        lo = np.searchsorted(key, g + rad[js[c]], side="right")
        hi = np.searchsorted(key, g + rad[js[c] + 1], side="left")
        if hi > lo:
            first[js[c]], last[js[c]] = lo, hi
            total += hi - lo
    if total == 0:
        return pts, rad, owner
    out_p = np.empty((nk + total, 2))
    out_r = np.empty(nk + total)
    out_o = np.empty(nk + total, np.int64)
    t = 0
    for k in range(nk):
        out_p[t, 0], out_p[t, 1], out_r[t], out_o[t] = pts[k, 0], pts[k, 1], rad[k], owner[k]
        t += 1
        for i in range(first[k], last[k]):
            out_p[t, 0], out_p[t, 1], out_r[t], out_o[t] = kp[i, 0], kp[i, 1], kr[i], owner[k]
            t += 1
    return out_p, out_r, out_o


shared_knots_compiled = kernel(shared_knots)


def padded_paths(pts, rad, owner, n):
    """``_pad``'s layout: ``(points (n, k, 2), radii (n, k), counts (n,))`` of the flat
    knots, a knot dropped where its radius does not exceed its predecessor's on the
    same path, every path padded with its last knot."""
    total = len(rad)
    keep = np.empty(total, np.bool_)
    counts = np.zeros(n, np.int64)
    for t in range(total):
        keep[t] = t == 0 or owner[t] != owner[t - 1] or rad[t] - rad[t - 1] > 0
        if keep[t]:
            counts[owner[t]] += 1
    k = 2
    for i in range(n):
        if counts[i] > k:
            k = counts[i]
    kept = np.flatnonzero(keep)
    out_p = np.empty((n, k, 2))
    out_r = np.empty((n, k))
    end = 0
    for i in range(n):
        end += counts[i]
        last = kept[end - 1]  # as numpy indexes: -1 is the last knot
        for c in range(k):
            out_p[i, c, 0], out_p[i, c, 1], out_r[i, c] = pts[last, 0], pts[last, 1], rad[last]
    t = 0
    for i in range(n):  # block i of the kept knots is path i's
        for c in range(counts[i]):
            src = kept[t]
            out_p[owner[src], c, 0], out_p[owner[src], c, 1] = pts[src, 0], pts[src, 1]
            out_r[owner[src], c] = rad[src]
            t += 1
    return out_p, out_r, counts


padded_paths_compiled = kernel(padded_paths)


def corner_search(a, d, wo, wi, want, searching, eps, rounds, closed, gap_sigma, total,
                  c0_a, c0_b, agrees, c0_out, c0_in, c0_sigma,
                  node_pts, node_dist, node_out, node_in, node_foot, node_sigma, root, cut,
                  edges, eps_len, eps_area):
    """The point of each C1 gap ``a -> a + d`` where the feet pass over C0 arc length
    ``want`` (``_insert_c0_vertices``' four-way search).

    Per corner (where ``searching``) and round: three probes at a quarter, a
    half and three quarters of the interval ``[lo, hi]`` (from ``[0, 1]``);
    each probe's foot position on C0 is that of its shortest path (straight
    or bent at a node, as ``_Field.query`` finds it, with the gap's wedge
    ``(wo, wi)``; on a ``closed`` C0 a position more than half the length
    below the gap's start ``gap_sigma`` is taken one lap on). A probe within
    ``eps`` of ``want`` is the answer (the first such); else the interval
    becomes the one between the last probe below ``want`` and the next.

    Returns ``(found, s)``: whether a probe hit, and its fraction along the gap.
    """
    n = len(want)
    found = np.zeros(n, np.bool_)
    s_found = np.zeros(n)
    x = np.empty((3, 2))
    xo, xi = np.empty((3, 2)), np.empty((3, 2))
    mid = np.empty(3)
    # the probes' feet and the searches' scratch, once for all rounds
    dist, foot, sig, via = np.empty(3), np.empty((3, 2)), np.empty(3), np.empty(3, np.int64)
    scratch = np.empty((5, len(c0_a)))
    lb, tried = np.empty(len(node_pts)), np.empty(len(node_pts), np.int64)
    for c in range(n):
        if not searching[c]:
            continue
        lo, hi = 0.0, 1.0
        for p in range(3):
            xo[p, 0], xo[p, 1], xi[p, 0], xi[p, 1] = wo[c, 0], wo[c, 1], wi[c, 0], wi[c, 1]
        for _ in range(rounds):
            for p in range(3):
                mid[p] = lo + (hi - lo) * (0.25 * (p + 1))
                x[p, 0], x[p, 1] = a[c, 0] + mid[p] * d[c, 0], a[c, 1] + mid[p] * d[c, 1]
            straight_feet_into_compiled(x, True, xo, xi, c0_a, c0_b, agrees, c0_out, c0_in,
                                        c0_sigma, edges, eps_len, eps_area, dist, foot, sig,
                                        scratch)
            if len(node_pts):
                bent_feet_into_compiled(
                    x, True, xo, xi, dist, foot, sig, node_pts, node_dist, node_out, node_in,
                    node_foot, node_sigma, root, cut, edges, eps_len, eps_area, via, lb, tried)
            hit, below = -1, 0
            for p in range(3):
                s = sig[p]
                if closed and s < gap_sigma[c] - 0.5 * total:
                    s = s + total
                if hit < 0 and abs(s - want[c]) <= eps:
                    hit = p
                if s < want[c]:
                    below += 1
            if hit >= 0:
                found[c], s_found[c] = True, mid[hit]
                break
            new_lo = mid[below - 1] if below > 0 else lo
            new_hi = mid[below] if below < 3 else hi
            lo, hi = new_lo, new_hi
    return found, s_found


corner_search_compiled = kernel(corner_search)
