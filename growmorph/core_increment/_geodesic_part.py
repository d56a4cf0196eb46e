"""One part's geodesic growth as compiled loops, from its rings to its flat paths.

:mod:`.geodesic` explains the method and keeps its array code (``_Region``,
``_Source``, ``_Field`` and the functions around them); this module does
the same work for one part in one compiled call
(:func:`grow_part_compiled`): the region's rings and wedges, exact
vertex lookup, the densified chain and its wedges, the straight and bent
feet, the node graph and its shortest paths, the lost points, the paths,
the C0-corner search, the front order and the riders, down to the flat
knots whose steps' directions the knot sharing keys by. The visibility
tests and searches are :mod:`._geodesic_kernels`' loops.

The numbers are the array code's, bit for bit: every expression in its
order, ties broken as it breaks them (stable sorts, the first of equal
candidates). Three things can stay outside, in numpy, because a loop cannot
promise numpy's bits or tie order there:

- the orientation of the part's ring where it is too close to call:
  numpy's ``dot`` sums in BLAS's order, so where the sign of the loop's
  area could differ from numpy's (:func:`_orientation`), the caller orients
  the rings by :func:`.geodesic._area` (``UNSURE_ORIENTATION``);
- the steps' direction angles of the knot sharing: numpy's vectorised
  ``arctan2`` differs from the C library's ``atan2`` in the last bit on
  some inputs, and those angles are keys, so the caller computes them
  between :func:`grow_part_compiled` and :func:`shared_padded_compiled`;
- shortest paths over more than ``dense_nodes`` reflex vertices
  (``scipy.sparse.csgraph.dijkstra``, whose tie order a loop would have to
  copy): :func:`grow_part_compiled` then stops with ``LARGE_GRAPH`` and
  the caller runs :func:`part_graph_compiled`, scipy and
  :func:`part_paths_compiled`.

A region with two equal vertices, or a C0 vertex that is none of its
vertices, is ``DEGENERATE``: numpy's exact lookup (``_Region.locate``)
then answers in the order of its unstable sort, which a loop cannot
repeat, so the caller runs the array code.

Functions are written plain and compiled at import by
:func:`growmorph._jit.kernel` (``NUMBA_DISABLE_JIT=1`` runs them as Python).
"""

import numpy as np

from .._jit import kernel
from ..tolerance import TINY
from ._geodesic_kernels import (
    EDGE_A,
    EDGE_B,
    EDGE_HI,
    EDGE_IN,
    EDGE_LO,
    EDGE_OUT,
    bent_feet_compiled,
    chain_roots_compiled,
    corner_search_compiled,
    lex_order_compiled,
    node_graph_compiled,
    padded_paths_compiled,
    relax_dense_compiled,
    shared_knots_compiled,
    straight_feet_compiled,
)

__all__ = ["DEGENERATE", "DONE", "LARGE_GRAPH", "NODES", "NODE_GRAPH", "NODE_SOURCE",
           "UNSURE_ORIENTATION", "arc_lengths_compiled", "chain_wedges_compiled",
           "densified_compiled", "grow_part_compiled", "grow_parts_compiled", "locate_compiled",
           "part_graph_compiled", "part_paths_compiled", "part_rings_compiled",
           "region_arrays_compiled", "shared_padded_compiled", "shared_padded_parts_compiled",
           "unwrap_compiled", "vertex_order_compiled"]

#: :func:`grow_part` statuses: the flat paths are there; the node graph is
#: too large for the dense relaxation (scipy's Dijkstra, by the caller); the
#: region is degenerate for the exact lookup (the array code, by the caller).
DONE, LARGE_GRAPH, DEGENERATE = 0, 1, 2
#: :func:`grow_part`'s status where the ring's orientation is too close to call.
UNSURE_ORIENTATION = 3
#: Where :func:`part_graph`'s state holds the nodes, their straight distances
#: to C0 and their visibility graph (``_shortest``'s input).
NODES, NODE_SOURCE, NODE_GRAPH = 12, 17, 18


def region_arrays(v, n_first):
    """``_Region``'s arrays of rings ``v[:n_first]`` and ``v[n_first:]`` (each closed
    implicitly, interior on the left): ``(next, prev, edges, wedge_out, wedge_in,
    turn)``; ``edges`` is the edge table of :mod:`._geodesic_kernels`."""
    n = len(v)
    nxt = np.empty(n, np.int64)
    prv = np.empty(n, np.int64)
    for lo, hi in ((0, n_first), (n_first, n)):
        for i in range(lo, hi):
            nxt[i] = i + 1 if i + 1 < hi else lo
            prv[i] = i - 1 if i > lo else hi - 1
    edges = np.empty((n, 12))
    w_out, w_in = np.empty((n, 2)), np.empty((n, 2))
    turn = np.empty(n)
    for i in range(n):
        j, p = nxt[i], prv[i]
        for c in range(2):
            w_out[i, c] = v[j, c] - v[i, c]
            w_in[i, c] = v[p, c] - v[i, c]
            edges[i, EDGE_A + c] = v[i, c]
            edges[i, EDGE_B + c] = v[j, c]
            edges[i, EDGE_LO + c] = min(v[i, c], v[j, c])
            edges[i, EDGE_HI + c] = max(v[i, c], v[j, c])
            edges[i, EDGE_OUT + c] = w_out[i, c]
            edges[i, EDGE_IN + c] = w_in[i, c]
        turn[i] = (v[i, 0] - v[p, 0]) * w_out[i, 1] - (v[i, 1] - v[p, 1]) * w_out[i, 0]
    return nxt, prv, edges, w_out, w_in, turn


region_arrays_compiled = kernel(region_arrays)


def _before(ax, ay, bx, by):
    """Lexicographic order of points, numpy's order of complex numbers ``x + iy``."""
    return ax < bx or (ax == bx and ay < by)


_before_compiled = kernel(_before)


def vertex_order(v):
    """Indices sorting points ``v`` by ``(x, y)``, and whether two of them are equal."""
    order = lex_order_compiled(v[:, 0].copy(), v[:, 1].copy(), v[:, 1].copy())
    dup = False
    for t in range(1, len(order)):
        a, b = order[t - 1], order[t]
        if v[a, 0] == v[b, 0] and v[a, 1] == v[b, 1]:
            dup = True
    return order, dup


vertex_order_compiled = kernel(vertex_order)


def locate(v, order, q):
    """Index of the vertex of ``v`` (sorted by ``order``) each point ``q`` is exactly;
    -1 where none (``_Region.locate`` where the vertices are distinct)."""
    n = len(order)
    out = np.full(len(q), -1, np.int64)
    for i in range(len(q)):
        qx, qy = q[i, 0], q[i, 1]
        lo, hi = 0, n
        while lo < hi:  # the first vertex not before q
            mid = (lo + hi) // 2
            k = order[mid]
            if _before_compiled(v[k, 0], v[k, 1], qx, qy):
                lo = mid + 1
            else:
                hi = mid
        if lo < n and v[order[lo], 0] == qx and v[order[lo], 1] == qy:
            out[i] = order[lo]
    return out


locate_compiled = kernel(locate)


def densified(chain, spacing):
    """``_densify``: the polyline with every edge cut into ``ceil(length / spacing)``
    equal pieces (two at least for a chain of one edge), its vertices kept."""
    ne = len(chain) - 1
    pieces = np.empty(ne, np.int64)
    total = 0
    for e in range(ne):
        h = np.hypot(chain[e + 1, 0] - chain[e, 0], chain[e + 1, 1] - chain[e, 1])
        pieces[e] = max(1, np.int64(np.ceil(h / spacing)))
        if ne == 1 and pieces[e] < 2:
            pieces[e] = 2
        total += pieces[e]
    out = np.empty((total + 1, 2))
    t = 0
    for e in range(ne):
        dx, dy = chain[e + 1, 0] - chain[e, 0], chain[e + 1, 1] - chain[e, 1]
        for k in range(pieces[e]):
            f = k / pieces[e]
            out[t, 0], out[t, 1] = chain[e, 0] + f * dx, chain[e, 1] + f * dy
            t += 1
    out[total, 0], out[total, 1] = chain[ne, 0], chain[ne, 1]
    return out


densified_compiled = kernel(densified)


def chain_wedges(dense, idx, closed, agrees, w_out, w_in):
    """``_chain_wedges``: the (out, in) interior wedges at the moving points of the
    densified chain, given the region vertex ``idx`` each dense point is (or -1)."""
    m = len(dense) - 1 if closed else len(dense) - 2
    wo, wi = np.empty((m, 2)), np.empty((m, 2))
    for i in range(m):
        t = i if closed else i + 1  # the point in dense
        k = idx[t]
        if k >= 0:
            for c in range(2):
                wo[i, c], wi[i, c] = w_out[k, c], w_in[k, c]
            continue
        before = (len(dense) - 2 if i == 0 else i - 1) if closed else i
        for c in range(2):
            fwd = dense[t + 1, c] - dense[t, c]
            back = dense[before, c] - dense[t, c]
            if agrees:
                wo[i, c], wi[i, c] = fwd, back
            else:  # the chain runs against the region: its wedge mirrored
                wo[i, c], wi[i, c] = back, fwd
    return wo, wi


chain_wedges_compiled = kernel(chain_wedges)


def unwrap(sigma, total):
    """``_unwrap`` in place: each foot position taken laps on (``+ total``) while it
    lies more than half a lap below its predecessor's."""
    for k in range(1, len(sigma)):
        while sigma[k] < sigma[k - 1] - 0.5 * total:
            sigma[k] += total


unwrap_compiled = kernel(unwrap)


def arc_lengths(path):
    """``_arc``: arc length at each knot of a path (``(m, 2)``), cumulated in order."""
    m = len(path)
    out = np.empty(m)
    if m == 0:
        return out
    out[0] = 0.0
    acc = 0.0
    for k in range(1, m):
        s = np.hypot(path[k, 0] - path[k - 1, 0], path[k, 1] - path[k - 1, 1])
        acc = s if k == 1 else acc + s
        out[k] = acc
    return out


arc_lengths_compiled = kernel(arc_lengths)


def part_graph(v, order, n_first, c0, chain, closed, spacing, spacing_share, density):
    """The part's set-up up to its node graph (``geodesic`` before ``_shortest``).

    ``order``: :func:`vertex_order` of ``v``; ``spacing`` NaN: ``spacing_share
    * scale / density``. Returns the state tuple :func:`part_paths` takes;
    its ``d0, w`` are ``_shortest``'s input.
    """
    lo0, lo1, hi0, hi1 = np.inf, np.inf, -np.inf, -np.inf
    for i in range(len(v)):  # scale_of: the bounding box's diagonal
        lo0, hi0 = min(lo0, v[i, 0]), max(hi0, v[i, 0])
        lo1, hi1 = min(lo1, v[i, 1]), max(hi1, v[i, 1])
    scale = max(np.hypot(hi0 - lo0, hi1 - lo1), TINY)
    if np.isnan(spacing):
        spacing = spacing_share * scale / density
    nxt, _, edges, w_out, w_in, turn = region_arrays_compiled(v, n_first)
    eps_len = 1e-10 * scale
    eps_area = 1e-10 * scale * scale
    # C0: its vertices in the region, edges, wedges, arc length
    c0_idx = locate_compiled(v, order, c0)
    c0_agrees = nxt[c0_idx[0]] == c0_idx[1]
    ca, cb = c0[:-1].copy(), c0[1:].copy()
    sigma0 = arc_lengths_compiled(c0)
    vo, vi = w_out[c0_idx], w_in[c0_idx]
    # the reflex nodes and their straight feet
    nodes = np.flatnonzero(turn < -eps_area)
    npts, nwo, nwi = v[nodes], w_out[nodes], w_in[nodes]
    d0, nfoot, nsig = straight_feet_compiled(npts, True, nwo, nwi, ca, cb, c0_agrees, vo, vi,
                                             sigma0, edges, eps_len, eps_area)
    # the densified chain, its direction and wedges, its moving points' straight feet
    dense = densified_compiled(chain, spacing)
    idx = locate_compiled(v, order, dense)
    agrees = True
    for t in range(1, len(dense)):
        if idx[t] >= 0 and idx[t] != idx[0]:
            # idx[0] may be -1: the last vertex's successor, as numpy indexes
            agrees = nxt[idx[0] if idx[0] >= 0 else len(v) - 1] == idx[t]
            break
    wxo, wxi = chain_wedges_compiled(dense, idx, closed, agrees, w_out, w_in)
    moving = dense[:-1].copy() if closed else dense[1:-1].copy()
    ddist, dfoot, dsig = straight_feet_compiled(moving, True, wxo, wxi, ca, cb, c0_agrees, vo,
                                                vi, sigma0, edges, eps_len, eps_area)
    w = node_graph_compiled(npts, nwo, nwi, edges, eps_len, eps_area)
    return (scale, edges, eps_len, eps_area, turn, c0_idx,
            ca, cb, c0_agrees, vo, vi, sigma0, npts, nwo, nwi, nfoot, nsig, d0, w,
            dense, moving, agrees, wxo, wxi, ddist, dfoot, dsig, closed)


part_graph_compiled = kernel(part_graph)


def _node_chain(pred, k):
    """The nodes of node ``k``'s shortest path, from the one that sees C0 to ``k``."""
    m = 0
    u = k
    while u >= 0:
        m += 1
        u = pred[u]
    out = np.empty(m, np.int64)
    u = k
    for t in range(m - 1, -1, -1):
        out[t] = u
        u = pred[u]
    return out


_node_chain_compiled = kernel(_node_chain)


def part_paths(state, dist, pred, rounds):
    """The part's flat paths from its set-up and the nodes' shortest paths
    (``geodesic`` after ``_shortest``, up to ``_share_knots``' angles).

    ``rounds``: the C0-corner search's rounds. Returns ``(pts, rad, owner, n,
    length, u, scale)``: the knots of ``n`` paths in front order, path after
    path, and of every step between consecutive knots its length and unit
    direction (zero where it has no length).
    """
    (scale, edges, eps_len, eps_area, turn, c0_idx,
     ca, cb, c0_agrees, vo, vi, sigma0, npts, nwo, nwi, nfoot, nsig, d0, w,
     dense, moving, agrees, wxo, wxi, ddist, dfoot, dsig, closed) = state
    r = len(npts)
    root = chain_roots_compiled(pred)
    cut = 1e-12 * scale
    c0 = np.empty((len(ca) + 1, 2))
    c0[:-1], c0[-1] = ca, cb[-1]
    nm = len(moving)
    if r:
        mdist, via, foot, sig = bent_feet_compiled(
            moving, True, wxo, wxi, ddist, dfoot, dsig, npts, dist, nwo, nwi, nfoot, nsig, root,
            cut, edges, eps_len, eps_area)
    else:
        mdist, via, foot, sig = ddist, np.full(nm, -1, np.int64), dfoot, dsig
    for i in range(nm):
        if np.isfinite(mdist[i]):
            continue
        # no C0 point visible (rounding at a degenerate contact): the nearest one
        best, kbest = np.inf, 0
        for k in range(len(c0)):
            dx, dy = moving[i, 0] - c0[k, 0], moving[i, 1] - c0[k, 1]
            d2 = dx * dx + dy * dy
            if d2 < best:
                best, kbest = d2, k
        foot[i, 0], foot[i, 1] = c0[kbest, 0], c0[kbest, 1]
        sig[i] = sigma0[kbest]
        via[i] = -1

    # the C0 vertices no path starts at: where the front passes over them
    total = sigma0[-1]
    ne = nm + 1 if closed else nm + 2
    ext_sigma = np.empty(ne)
    ext_pts = np.empty((ne, 2))
    first_moving = 0 if closed else 1
    ext_sigma[first_moving:first_moving + nm] = sig
    ext_pts[first_moving:first_moving + nm] = moving
    ext_sigma[-1] = total
    if closed:
        ext_pts[-1] = moving[0]
        unwrap_compiled(ext_sigma, total)
    else:
        ext_sigma[0] = 0.0
        ext_pts[:] = dense
    eps = 1e-9 * max(total, TINY)
    run = ext_sigma.copy()
    for k in range(1, ne):
        run[k] = max(run[k - 1], run[k])
    first_j = 0 if closed else 1
    js = np.empty(max(len(c0) - 1 - first_j, 0), np.int64)
    nj = 0
    for j in range(first_j, len(c0) - 1):
        near = np.inf
        for k in range(ne):
            near = min(near, abs(ext_sigma[k] - sigma0[j]))
        if not near <= eps:  # no path starts at it yet
            js[nj] = j
            nj += 1
    js = js[:nj]
    want = sigma0[js]
    gap = np.searchsorted(run, want, side="left") - 1
    for c in range(nj):
        gap[c] = min(max(gap[c], 0), ne - 2)
    a = ext_pts[gap]
    d = ext_pts[gap + 1] - a
    wo, wi = (d, -d) if agrees else (-d, d)
    searching = np.empty(nj, np.bool_)
    for c in range(nj):
        searching[c] = turn[c0_idx[js[c]]] < -eps_area  # a reflex corner of P
    found, s_found = corner_search_compiled(
        a, d, wo, wi, want, searching, eps, rounds, closed, ext_sigma[gap], total,
        ca, cb, c0_agrees, vo, vi, sigma0, npts, dist, nwo, nwi, nfoot, nsig, root, cut,
        edges, eps_len, eps_area)
    frac = np.empty(nj)
    for c in range(nj):
        span = ext_sigma[gap[c] + 1] - ext_sigma[gap[c]]
        f = (want[c] - ext_sigma[gap[c]]) / span if span > 0 else 0.5
        frac[c] = min(max(f, 1e-9), 1 - 1e-9)
    hits = np.flatnonzero(found)
    nh = len(hits)
    xs = np.empty((nh, 2))
    for t in range(nh):
        c = hits[t]
        xs[t, 0], xs[t, 1] = a[c, 0] + s_found[c] * d[c, 0], a[c, 1] + s_found[c] * d[c, 1]
    hvia = np.full(nh, -1, np.int64)
    if nh and r:
        hwo, hwi = wo[hits], wi[hits]
        hd, hf, hs = straight_feet_compiled(xs, True, hwo, hwi, ca, cb, c0_agrees, vo, vi,
                                            sigma0, edges, eps_len, eps_area)
        hvia = bent_feet_compiled(xs, True, hwo, hwi, hd, hf, hs, npts, dist, nwo, nwi, nfoot,
                                  nsig, root, cut, edges, eps_len, eps_area)[1]

    # the base paths: moving points, then the corners' own, then riders (none yet)
    n = nm + nj
    count = np.empty(n, np.int64)
    for i in range(nm):
        count[i] = 2 if via[i] < 0 else len(_node_chain_compiled(pred, via[i])) + 2
    for t in range(nh):
        count[nm + t] = 2 if hvia[t] < 0 else len(_node_chain_compiled(pred, hvia[t])) + 2
    for t in range(nh, nj):
        count[nm + t] = 0
    start = np.zeros(n + 1, np.int64)
    for e in range(n):
        start[e + 1] = start[e] + count[e]
    bp = np.empty((start[n], 2))
    br = np.empty(start[n])
    for i in range(nm):
        s = start[i]
        bp[s, 0], bp[s, 1], br[s] = foot[i, 0], foot[i, 1], 0.0
        e = s + count[i] - 1
        bp[e, 0], bp[e, 1] = moving[i, 0], moving[i, 1]
        if via[i] < 0:
            br[e] = np.hypot(moving[i, 0] - foot[i, 0], moving[i, 1] - foot[i, 1])
            continue
        bends = _node_chain_compiled(pred, via[i])
        for t in range(len(bends)):
            bp[s + 1 + t, 0], bp[s + 1 + t, 1] = npts[bends[t], 0], npts[bends[t], 1]
            br[s + 1 + t] = dist[bends[t]]
        last = bends[len(bends) - 1]
        br[e] = dist[last] + np.hypot(moving[i, 0] - npts[last, 0], moving[i, 1] - npts[last, 1])
    hit_order = np.empty(nj, np.int64)  # corners: the hits first, then the riders
    t = 0
    for c in range(nj):
        if found[c]:
            hit_order[t] = c
            t += 1
    for c in range(nj):
        if not found[c]:
            hit_order[t] = c
            t += 1
    for t in range(nh):
        s, e = start[nm + t], start[nm + t] + count[nm + t] - 1
        c = hits[t]
        bp[s, 0], bp[s, 1] = c0[js[c], 0], c0[js[c], 1]
        if hvia[t] >= 0:
            bends = _node_chain_compiled(pred, hvia[t])
            for b in range(len(bends)):
                bp[s + 1 + b, 0], bp[s + 1 + b, 1] = npts[bends[b], 0], npts[bends[b], 1]
        bp[e, 0], bp[e, 1] = xs[t, 0], xs[t, 1]
        br[s:e + 1] = arc_lengths_compiled(bp[s:e + 1])

    # the front order: by position along the extended chain, then foot position
    key = np.empty(n)
    ksig = np.empty(n)
    for i in range(nm):
        key[i], ksig[i] = float(i + first_moving), sig[i]
    for t in range(nj):
        c = hit_order[t]
        key[nm + t], ksig[nm + t] = float(gap[c]) + frac[c], want[c]
    o = lex_order_compiled(key, ksig, ksig)

    # riders: the nearer of the holders around them on the front (_resolve_riders)
    holders = np.empty(n, np.int64)
    nhold = 0
    for pos in range(n):
        e = o[pos]
        if count[e] > 0 and br[start[e] + count[e] - 1] > 0:
            holders[nhold] = pos
            nhold += 1
    ride = np.full(n, -1, np.int64)  # front position of the holder a rider rides
    joined = np.zeros(n, np.bool_)
    before = 0
    for pos in range(n):
        if before < nhold and holders[before] < pos:
            before += 1
        if count[o[pos]] > 0:
            continue
        left = holders[before - 1] if before > 0 else -1
        right = holders[before] if before < nhold else -1
        if closed:  # the front is a loop
            if left < 0 and right >= 0:
                left = holders[nhold - 1]
            if right < 0 and left >= 0:
                right = holders[0]
        h = -1
        if left >= 0 and right >= 0:
            dl = abs(ksig[o[pos]] - ksig[o[left]])
            dr = abs(ksig[o[right]] - ksig[o[pos]])
            # min((dl, left), (dr, right)), as the array code picks
            h = right if (dr < dl or (dr == dl and right < left)) else left
        elif left >= 0:
            h = left
        elif right >= 0:
            h = right
        if h >= 0:
            ride[pos] = h
            joined[h] = True

    # flat knots in front order; a joined holder gets its join knot after its first
    size = np.empty(n, np.int64)
    for pos in range(n):
        e = o[pos]
        if count[e] > 0:
            size[pos] = count[e] + (1 if joined[pos] else 0)
        elif ride[pos] >= 0:
            size[pos] = count[o[ride[pos]]] + 1
        else:
            size[pos] = 2
    nk = 0
    for pos in range(n):
        nk += size[pos]
    pts = np.empty((nk, 2))
    rad = np.empty(nk)
    owner = np.empty(nk, np.int64)
    jp = np.empty((n, 2))  # join knot and radius of each joined holder
    jr = np.empty(n)
    for pos in range(n):
        e = o[pos]
        if joined[pos]:
            s = start[e]
            delta = 1e-6 * br[s + 1]
            f = delta / br[s + 1]
            jp[pos, 0] = bp[s, 0] + f * (bp[s + 1, 0] - bp[s, 0])
            jp[pos, 1] = bp[s, 1] + f * (bp[s + 1, 1] - bp[s, 1])
            jr[pos] = delta
    t = 0
    for pos in range(n):
        e = o[pos]
        if count[e] > 0 or ride[pos] >= 0:
            src = e if count[e] > 0 else o[ride[pos]]
            hp = pos if count[e] > 0 else ride[pos]
            s = start[src]
            if count[e] > 0:
                pts[t, 0], pts[t, 1], rad[t] = bp[s, 0], bp[s, 1], br[s]
            else:  # the rider's corner, at the holder's first radius
                j = js[hit_order[e - nm]]
                pts[t, 0], pts[t, 1], rad[t] = c0[j, 0], c0[j, 1], br[s]
            owner[t] = pos
            t += 1
            if joined[hp]:
                pts[t, 0], pts[t, 1], rad[t], owner[t] = jp[hp, 0], jp[hp, 1], jr[hp], pos
                t += 1
            for k in range(s + 1, s + count[src]):
                pts[t, 0], pts[t, 1], rad[t], owner[t] = bp[k, 0], bp[k, 1], br[k], pos
                t += 1
        else:  # nothing moves in this part: the corner stays put
            j = js[hit_order[e - nm]]
            for _ in range(2):
                pts[t, 0], pts[t, 1], rad[t], owner[t] = c0[j, 0], c0[j, 1], 0.0, pos
                t += 1
    # the steps' lengths and unit directions, as _share_knots takes them
    length = np.empty(max(nk - 1, 0))
    u = np.zeros((max(nk - 1, 0), 2))
    for k in range(nk - 1):
        dx, dy = pts[k + 1, 0] - pts[k, 0], pts[k + 1, 1] - pts[k, 1]
        length[k] = np.hypot(dx, dy)
        if length[k] > 0:
            u[k, 0], u[k, 1] = dx / length[k], dy / length[k]
    return pts, rad, owner, n, length, u, scale


part_paths_compiled = kernel(part_paths)


def _orientation(ring, lo, hi):
    """Whether the ring ``ring[lo:hi]`` winds counter-clockwise
    (``_area >= 0``), and whether that is certain.

    ``_area`` is the difference of two ``np.dot`` sums, which BLAS adds in an
    order of its own; a sum in any order is within ``n u`` of the sum of the
    magnitudes of its terms (``u`` the unit roundoff), so where the
    difference here exceeds four times that, numpy's has its sign.
    """
    n = hi - lo
    s1 = s2 = m = 0.0
    for t in range(n):
        a, b = lo + t, lo + (t + 1) % n
        p1, p2 = ring[a, 0] * ring[b, 1], ring[b, 0] * ring[a, 1]
        s1 += p1
        s2 += p2
        m += abs(p1) + abs(p2)
    diff = s1 - s2
    return diff >= 0, abs(diff) > 4.0 * (n + 2) * 2.0 ** -53 * m


_orientation_compiled = kernel(_orientation)


def part_rings(c1, c0, closed):
    """``geodesic._rings_and_chain`` in one array: ``(v, n_first, chain, certain)``.

    ``v``: the part's rings end to end, interior on their left (the outer
    ring's ``n_first`` points first); ``chain``: the chain the moving
    vertices are sampled from; ``certain``: the orientation test's verdict
    is numpy's for sure (:func:`_orientation`).
    """
    n1, n0 = len(c1), len(c0)
    if closed:
        same_cut = n1 < 4 or not (c1[1, 0] == c1[n1 - 2, 0] and c1[1, 1] == c1[n1 - 2, 1])
        lo, hi = (0, n1 - 1) if same_cut else (1, n1 - 2)
        ccw, certain = _orientation_compiled(c1, lo, hi)
        m = hi - lo
        v = np.empty((m + n0 - 1, 2))
        for t in range(m):  # the outer ring, counter-clockwise
            v[t] = c1[lo + t] if ccw else c1[hi - 1 - t]
        for t in range(n0 - 1):  # the core as a hole, clockwise
            v[m + t] = c0[n0 - 2 - t] if ccw else c0[t]
        chain = np.empty((m + 1, 2))
        chain[:m] = c1[lo:hi]
        chain[m] = c1[lo]
        return v, m, chain, certain
    m = n1 + n0 - 2
    ring = np.empty((m, 2))
    ring[:n1] = c1
    for t in range(n0 - 2):  # C0's inner vertices, backwards
        ring[n1 + t] = c0[n0 - 2 - t]
    ccw, certain = _orientation_compiled(ring, 0, m)
    v = ring if ccw else ring[::-1].copy()
    return v, m, c1.copy(), certain


part_rings_compiled = kernel(part_rings)


def grow_part(c1, c0, closed, spacing, spacing_share, density, dense_nodes, rounds, rings,
              n_first, chain):
    """One part's flat paths in one call: :func:`part_rings` (unless ``rings``, with
    ``n_first`` and ``chain``, are given: not empty), :func:`part_graph`, the dense
    relaxation, :func:`part_paths`.

    ``c1, c0``: the part's chains as ``geodesic`` takes them; the rest as
    :func:`part_graph` and :func:`part_paths` take it. One entry, not one per
    step: a compiled call compiles its callees into itself, so every level
    of calls costs seconds of first compilation.

    Returns ``(status, flat, v, n_first, chain)``: ``flat`` is
    :func:`part_paths`' result for ``DONE``, empty otherwise
    (``UNSURE_ORIENTATION``: the caller orients the rings in numpy and
    passes them; ``LARGE_GRAPH``, ``DEGENERATE``: see the module notes); ``v,
    n_first, chain``: the rings and chain used.
    """
    empty = (np.zeros((0, 2)), np.zeros(0), np.zeros(0, np.int64), 0, np.zeros(0),
             np.zeros((0, 2)), 0.0)
    if len(rings):
        v = rings
    else:
        v, n_first, chain, certain = part_rings_compiled(c1, c0, closed)
        if not certain:
            return UNSURE_ORIENTATION, empty, v, n_first, chain
    order, dup = vertex_order_compiled(v)
    c0_idx = locate_compiled(v, order, c0)
    if dup or c0_idx.min() < 0:
        return DEGENERATE, empty, v, n_first, chain
    state = part_graph_compiled(v, order, n_first, c0, chain, closed, spacing, spacing_share,
                                density)
    if len(state[NODES]) > dense_nodes:
        return LARGE_GRAPH, empty, v, n_first, chain
    dist, pred = relax_dense_compiled(state[NODE_SOURCE], state[NODE_GRAPH])
    return DONE, part_paths_compiled(state, dist, pred, rounds), v, n_first, chain


grow_part_compiled = kernel(grow_part)


def shared_padded(pts, rad, owner, length, ang, q, n):
    """``_share_knots`` and ``_pad`` of the flat paths: padded ``(points, radii,
    counts)``, a path that does not move two equal knots."""
    pts, rad, owner = shared_knots_compiled(pts, rad, owner, length, ang, q)
    out_p, out_r, counts = padded_paths_compiled(pts, rad, owner, n)
    for i in range(n):
        counts[i] = max(counts[i], 2)
    return out_p, out_r, counts


shared_padded_compiled = kernel(shared_padded)


def grow_parts(c1s, c1_len, c0s, c0_len, closed, spacing_share, density, dense_nodes, rounds):
    """:func:`grow_part` of many parts (default spacing, rings by :func:`part_rings`)
    in one call, their flat paths laid end to end.

    Part ``p``'s chains are the ``c1_len[p]`` points of ``c1s`` after the
    previous parts' and the ``c0_len[p]`` points of ``c0s`` after theirs,
    ``closed[p]`` as ``geodesic`` takes it.
    One call for a morph's parts instead of one each: a compiled call costs
    microseconds of boxing for its dozen arguments and nested results.

    Returns ``(status, pts, rad, owner, knot_at, length, u, step_at, n,
    scale)``: per part its :func:`grow_part` status, and for a ``DONE`` part
    its flat paths in ``pts[knot_at[p]:knot_at[p + 1]]`` (and ``rad``,
    ``owner``), its steps in ``length[step_at[p]:step_at[p + 1]]`` (and
    ``u``), its ``n`` paths and its scale; a part of any other status has
    none (the caller grows it alone, by ``geodesic``).
    """
    m = len(closed)
    none = np.zeros((0, 2))
    status = np.empty(m, np.int64)
    n = np.zeros(m, np.int64)
    scale = np.zeros(m)
    knot_at = np.zeros(m + 1, np.int64)
    step_at = np.zeros(m + 1, np.int64)
    flats = []
    c1_at = c0_at = 0
    for p in range(m):
        c1 = c1s[c1_at:c1_at + c1_len[p]]
        c0 = c0s[c0_at:c0_at + c0_len[p]]
        c1_at += c1_len[p]
        c0_at += c0_len[p]
        s, flat, _, _, _ = grow_part_compiled(c1, c0, closed[p], np.nan, spacing_share, density,
                                              dense_nodes, rounds, none, 0, none)
        status[p] = s
        flats.append(flat)
        if s == DONE:
            n[p], scale[p] = flat[3], flat[6]
            knot_at[p + 1] = knot_at[p] + len(flat[1])
            step_at[p + 1] = step_at[p] + len(flat[4])
        else:
            knot_at[p + 1], step_at[p + 1] = knot_at[p], step_at[p]
    pts = np.empty((knot_at[m], 2))
    rad = np.empty(knot_at[m])
    owner = np.empty(knot_at[m], np.int64)
    length = np.empty(step_at[m])
    u = np.empty((step_at[m], 2))
    for p in range(m):
        if status[p] != DONE:
            continue
        flat = flats[p]
        lo, hi, slo, shi = knot_at[p], knot_at[p + 1], step_at[p], step_at[p + 1]
        pts[lo:hi] = flat[0]
        rad[lo:hi] = flat[1]
        owner[lo:hi] = flat[2]
        length[slo:shi] = flat[4]
        u[slo:shi] = flat[5]
    return status, pts, rad, owner, knot_at, length, u, step_at, n, scale


grow_parts_compiled = kernel(grow_parts)


def shared_padded_parts(status, pts, rad, owner, knot_at, length, ang, step_at, n, scale):
    """:func:`shared_padded` of every ``DONE`` part of :func:`grow_parts` with paths,
    ``ang`` the steps' direction angles; the padded tables laid end to end.

    Returns ``(points, radii, counts, knots, row_at)``: part ``p``'s ``n[p]``
    paths of ``knots[p]`` knots are rows ``row_at[p]:row_at[p + 1]`` of
    ``points`` (``(rows, 2)``, a path's knots one row each) and of ``radii``
    (``(rows,)``), its counts ``counts[path_at[p]:...]`` with ``path_at``
    the running sum of ``n``; parts left out have none. The padding is
    :func:`._geodesic_kernels.padded_paths`' written straight into the
    tables (no table per part to copy).
    """
    m = len(status)
    row_at = np.zeros(m + 1, np.int64)
    path_at = np.zeros(m + 1, np.int64)
    knots = np.zeros(m, np.int64)
    for p in range(m):
        path_at[p + 1] = path_at[p] + (n[p] if status[p] == DONE else 0)
    counts = np.zeros(path_at[m], np.int64)
    shared = []
    for p in range(m):  # the knots shared, the kept knots counted per path
        if status[p] != DONE or n[p] == 0:
            row_at[p + 1] = row_at[p]
            shared.append((pts[:0], rad[:0], owner[:0]))
            continue
        lo, hi, slo, shi = knot_at[p], knot_at[p + 1], step_at[p], step_at[p + 1]
        sp, sr, so = shared_knots_compiled(pts[lo:hi], rad[lo:hi], owner[lo:hi],
                                           length[slo:shi], ang[slo:shi], 1e-9 * scale[p])
        shared.append((sp, sr, so))
        at = path_at[p]
        for t in range(len(sr)):  # a knot whose radius does not exceed its predecessor's goes
            if t == 0 or so[t] != so[t - 1] or sr[t] - sr[t - 1] > 0:
                counts[at + so[t]] += 1
        k = 2
        for i in range(n[p]):
            k = max(k, counts[at + i])
        knots[p] = k
        row_at[p + 1] = row_at[p] + n[p] * k
    points = np.empty((row_at[m], 2))
    radii = np.empty(row_at[m])
    for p in range(m):
        sp, sr, so = shared[p]
        if len(sr) == 0:
            continue
        kept = np.empty(len(sr), np.int64)
        nk = 0
        for t in range(len(sr)):
            if t == 0 or so[t] != so[t - 1] or sr[t] - sr[t - 1] > 0:
                kept[nk] = t
                nk += 1
        k, at, r0 = knots[p], path_at[p], row_at[p]
        end = 0
        for i in range(n[p]):  # every slot the path's last kept knot first
            end += counts[at + i]
            last = kept[end - 1] if end > 0 else kept[nk - 1]  # as numpy indexes
            for c in range(k):
                r = r0 + i * k + c
                points[r, 0], points[r, 1], radii[r] = sp[last, 0], sp[last, 1], sr[last]
        t = 0
        for i in range(n[p]):  # block i of the kept knots is path i's
            for c in range(counts[at + i]):
                src = kept[t]
                r = r0 + so[src] * k + c
                points[r, 0], points[r, 1], radii[r] = sp[src, 0], sp[src, 1], sr[src]
                t += 1
        for i in range(n[p]):  # a path that does not move: two equal knots
            counts[at + i] = max(counts[at + i], 2)
    return points, radii, counts, knots, row_at


shared_padded_parts_compiled = kernel(shared_padded_parts)
