"""Topology merging: the supermesh of two disc meshes (thesis 4.1-4.2).

Both meshes are parametrised onto the unit disc (:mod:`mesh3d.parametrization`)
with one shared boundary polygon, then overlaid there:

1. *Boundary.* The two boundary loops are aligned (an anchor vertex pair or
   the best rotation) and each loop's boundary edges are split at the other
   loop's vertices, so both meshes have the same boundary polygon, vertex for
   vertex, with bit-identical coordinates. A split face is a fan on the split
   edge; a face with two split edges gets a vertex at its centroid.
   Interior target vertices near a source vertex in the domain are then
   moved onto it when no target triangle flips (:mod:`mesh3d.vertex_snapping`;
   ``snap``): shared vertices instead of slivers and crossings.
2. *Vertex-place correspondence* (3.7.1): every vertex of one mesh is located
   in the other: a float hint (a uniform grid of the faces) accepted by exact
   orientation tests, else by walking along a straight line from the
   previous hit.
3. *Edge insertion* (4.2.2): the proper crossings of source and target edges
   are decided by exact tests on the candidate pairs of a uniform grid and
   ordered along each edge; the piece between two crossings lies in the face
   of the other mesh on the far side of the first (an edge may start or end
   on a vertex of the other mesh); an edge of both meshes (the shared
   boundary, identical regions) is one piece. Every other edge with a
   degenerate contact (an end on an edge of the other mesh, both ends on its
   vertices, a vertex of the other mesh on it, an overlap) is walked through
   the other mesh face to face, listing the edges it crosses, the vertices it passes
   through and the edges it runs along, in order. With ``walk=True`` every
   edge of both meshes is walked (the thesis's algorithm as written; same
   result, slower).
4. *Global re-triangulation* (4.2.3): the merged planar graph's faces are
   exactly the non-empty intersections ``A_f ∩ B_g`` of a source and a
   target triangle, convex polygons whose corners are strict; each is
   assembled from the pieces of edges that have ``f`` and ``g`` on their left
   and cut into a fan, from the corner that makes the fattest fan.

Every decision is an exact orientation test (:mod:`mesh3d.predicates`) on
input coordinates: no crossing is missed or counted twice, shared vertices,
vertices on edges and overlapping edges are recognised exactly. The one
float step, sorting the crossings along an edge by their parameter, is
checked combinatorially (each piece must lie in the face that the next
crossing's edge bounds, the first and last in the faces holding the edge's
ends); an edge failing the check, or with two crossings within 1e-12, is
walked instead. Only the coordinates of crossing points are rounded. Each
supermesh face lies in exactly one source face and one target face
(``source_face``, ``target_face``), and each supermesh vertex knows its face
and barycentric coordinates in both meshes.
"""

import functools
import gc
from typing import NamedTuple

import numpy as np

from growmorph.errors import check_choice

from .errors import InvalidMeshError, OverlayError
from .mesh import check_disc, fan_triangles, unique_edges
from .parametrization import WEIGHTS, _solve, align_boundaries, boundary_fractions, signed_areas
from .predicates import CCW_ERRBOUND_A as _BOUND
from .predicates import orient, orient2d, orient2d_xy
from .vertex_snapping import DEFAULT_FRACTION, snap_to_vertices

__all__ = ["PlanarOverlay", "Supermesh", "overlay_triangulations", "supermesh"]

#: Boundary vertices of the two meshes closer than this fraction of the loop share one place.
SNAP = 1e-9
#: Vertices of the two parametrisations closer than this (the unit disc's scale) share one place.
SNAP_UV = 1e-12


def _no_gc(fn):
    """Run ``fn`` with Python's cyclic garbage collector paused.

    The overlay makes hundreds of thousands of small tuples (locations,
    half-edge keys, walk events) and no reference cycles; the collector's
    passes over them cost about a sixth of the time. Reference counting
    still frees everything; the collector runs again afterwards.
    """
    @functools.wraps(fn)
    def wrapper(*args, **kwargs):
        was = gc.isenabled()
        gc.disable()
        try:
            return fn(*args, **kwargs)
        finally:
            if was:
                gc.enable()
    return wrapper


class _Tri:
    """A planar triangulation with half-edges and vertex fans for walking."""

    def __init__(self, uv, faces):
        self.uv = np.asarray(uv, dtype=np.float64)
        self.faces = np.asarray(faces, dtype=np.int64)
        self.P = list(map(tuple, self.uv.tolist()))
        self.F = list(map(tuple, self.faces.tolist()))
        f = self.faces
        idx = np.tile(np.arange(len(f)), 3).tolist()
        u = np.concatenate([f[:, 0], f[:, 1], f[:, 2]]).tolist()
        w = np.concatenate([f[:, 1], f[:, 2], f[:, 0]]).tolist()
        x = np.concatenate([f[:, 2], f[:, 0], f[:, 1]]).tolist()
        keys = list(zip(u, w))
        self.he = dict(zip(keys, idx))  # (u, w) -> the face left of u -> w
        nxt = dict(zip(keys, x))  # (v, n) -> the neighbour of v after n, counter-clockwise
        vface = np.zeros(len(self.P), np.int64)
        vface[f.ravel()] = np.repeat(np.arange(len(f)), 3)
        vface = vface.tolist()
        self.vface = vface
        self._nxt = nxt
        self._fans = {}
        # undirected edges (sorted pairs u < w) and the faces left of u -> w and of w -> u
        self.edges, eoh = unique_edges(f)
        fwd = np.full(len(self.edges), -1, np.int64)
        bwd = np.full(len(self.edges), -1, np.int64)
        face = np.repeat(np.arange(len(f)), 3)
        up = (f < np.roll(f, -1, axis=1)).ravel()
        fwd[eoh.ravel()[up]] = face[up]
        bwd[eoh.ravel()[~up]] = face[~up]
        self.left, self.right = fwd, bwd

    def fan(self, v):
        """(neighbours, faces): neighbours counter-clockwise, faces[k] between k and k + 1."""
        got = self._fans.get(v)
        if got is not None:
            return got
        f = self.F[self.vface[v]]
        n0 = f[(f.index(v) + 1) % 3]
        # rotate clockwise to the first neighbour of an open fan (a boundary vertex);
        # the neighbour before ``start`` is the third corner of the face left of start -> v
        start = n0
        while (start, v) in self.he:
            prev = self._nxt[(start, v)]
            if prev == n0:  # a closed fan: any start will do
                break
            start = prev
        nbrs, faces = [start], []
        cur = start
        while True:
            g = self.he.get((v, cur))
            if g is None:
                break
            faces.append(g)
            cur = self._nxt[(v, cur)]
            if cur == start:
                break
            nbrs.append(cur)
        closed = len(faces) == len(nbrs)
        if closed:
            nbrs = nbrs + [start]
        got = (nbrs, faces)
        self._fans[v] = got
        return got


def _same_dir(a, b, q):
    """For collinear a, b, q (a != b, q != a): do b and q lie on the same side of a?"""
    if b[0] != a[0]:
        return (b[0] > a[0]) == (q[0] > a[0])
    return (b[1] > a[1]) == (q[1] > a[1])


def _cmp_along(a, b, q):
    """For q on the ray a -> b: -1 if q is before b, 0 at b, 1 beyond."""
    i = 0 if b[0] != a[0] else 1
    if q[i] == b[i]:
        return 0
    return -1 if (q[i] < b[i]) == (b[i] > a[i]) else 1


def _end_faces(T, end):
    """The faces of T whose closure holds a point at location ``end``."""
    if end[0] == "f":
        return {end[1]}
    if end[0] == "e":
        return {T.he.get((end[1], end[2]), -1), T.he.get((end[2], end[1]), -1)}
    return set(T.fan(end[1])[1])


def _walk(T, p, loc, q, end=None):
    """Walk the segment p -> q through T from p's location ``loc``.

    ``end``, q's location when known, saves the test whether q is in a face
    for every face that cannot hold it.

    Returns ``(events, pieces, end)``: events in order along the segment,
    ``('V', v)`` passing through a vertex of T, ``('X', (u, w))`` crossing the
    interior of edge (u, w) (u < w) at an interior point of the segment;
    pieces: for each of the len(events) + 1 pieces, the faces of T on its
    (left, right), equal when the piece runs inside a face, -1 outside T;
    end: q's location, ``('v', i)``, ``('e', u, w)`` or ``('f', f)``.
    """
    P, F, he = T.P, T.F, T.he
    events, pieces = [], []
    state = loc
    near = None if end is None else _end_faces(T, end)
    px, py = p
    qx, qy = q
    for _ in range(4 * len(F) + 8):
        kind = state[0]
        if kind == "in":  # inside face g, entered through u -> w (u left of p->q, w right)
            _, g, u, w = state
            a, b, c = F[g]
            c = a if (a != u and a != w) else (b if (b != u and b != w) else c)
            pc = P[c]
            pieces.append((g, g))
            if near is None or g in near:
                pu, pw = P[u], P[w]
                s1 = orient(pw, pc, q)
                s2 = orient(pc, pu, q)
                if s1 >= 0 and s2 >= 0:
                    if s1 == 0 and s2 == 0:
                        return events, pieces, ("v", c)
                    if s1 == 0:
                        return events, pieces, ("e", w, c)
                    if s2 == 0:
                        return events, pieces, ("e", c, u)
                    return events, pieces, ("f", g)
            # oc = orient(p, q, pc), its float filter inline (the hottest test)
            cx, cy = pc
            dl = (px - cx) * (qy - cy)
            dr = (py - cy) * (qx - cx)
            det = dl - dr
            if det > _BOUND * (abs(dl) + abs(dr)):
                oc = 1
            elif -det > _BOUND * (abs(dl) + abs(dr)):
                oc = -1
            else:
                oc = orient(p, q, pc)
            if oc > 0:
                events.append(("X", (w, c) if w < c else (c, w)))
                state = ("in", he[(c, w)], c, w)
            elif oc < 0:
                events.append(("X", (u, c) if u < c else (c, u)))
                state = ("in", he[(u, c)], u, c)
            else:
                events.append(("V", c))
                state = ("v", c)
        elif kind == "v":
            v = state[1]
            pv = P[v]
            nbrs, faces = T.fan(v)
            moved = False
            side = [orient(pv, P[n], q) for n in nbrs]
            for n, o in zip(nbrs, side):
                pn = P[n]
                if o == 0 and _same_dir(pv, pn, q):
                    pieces.append((he.get((v, n), -1), he.get((n, v), -1)))
                    c = _cmp_along(pv, pn, q)
                    if c < 0:
                        return events, pieces, ("e", v, n)
                    if c == 0:
                        return events, pieces, ("v", n)
                    events.append(("V", n))
                    state = ("v", n)
                    moved = True
                    break
            if moved:
                continue
            for k, g in enumerate(faces):
                n0, n1 = nbrs[k], nbrs[k + 1]
                if side[k] > 0 and side[k + 1] < 0:
                    o = orient(P[n0], P[n1], q)
                    pieces.append((g, g))
                    if o > 0:
                        return events, pieces, ("f", g)
                    if o == 0:
                        return events, pieces, ("e", n0, n1)
                    events.append(("X", (n0, n1) if n0 < n1 else (n1, n0)))
                    g2 = he.get((n1, n0))
                    if g2 is None:
                        raise OverlayError(f"overlay: a walk left the domain at edge {(n0, n1)}")
                    state = ("in", g2, n1, n0)
                    moved = True
                    break
            if not moved:
                raise OverlayError(f"overlay: no face around vertex {v} holds the direction "
                                   f"to {q}; the two meshes do not cover the same polygon")
        elif kind == "f":
            g = state[1]
            cor = F[g]
            pts = [P[x] for x in cor]
            s = [orient(pts[k], pts[(k + 1) % 3], q) for k in range(3)] \
                if near is None or g in near else (-1, -1, -1)
            if min(s) >= 0:
                pieces.append((g, g))
                zero = [k for k in range(3) if s[k] == 0]
                if len(zero) == 2:  # q is the corner the two edges share
                    i, j = zero
                    return events, pieces, ("v", cor[j] if j == i + 1 else cor[0])
                if zero:
                    k = zero[0]
                    return events, pieces, ("e", cor[k], cor[(k + 1) % 3])
                return events, pieces, ("f", g)
            o = [orient(p, q, pt) for pt in pts]
            pieces.append((g, g))
            for k in range(3):
                x, y = cor[k], cor[(k + 1) % 3]
                if o[k] < 0 and o[(k + 1) % 3] > 0:
                    events.append(("X", (x, y) if x < y else (y, x)))
                    g2 = he.get((y, x))
                    if g2 is None:
                        raise OverlayError(f"overlay: a walk left the domain at edge {(x, y)}")
                    state = ("in", g2, y, x)
                    break
            else:
                k = o.index(0)
                events.append(("V", cor[k]))
                state = ("v", cor[k])
        else:  # "e": p inside edge (u, w)
            _, u, w = state
            pu, pw = P[u], P[w]
            o = orient(pu, pw, q)
            if o != 0:
                g = he.get((u, w) if o > 0 else (w, u))
                if g is None:
                    raise OverlayError(f"overlay: a walk left the domain at edge {(u, w)}")
                state = ("in", g, u, w) if o > 0 else ("in", g, w, u)
            else:
                n, m = (w, u) if _same_dir(p, pw, q) else (u, w)
                pieces.append((he.get((m, n), -1), he.get((n, m), -1)))
                c = _cmp_along(p, P[n], q)
                if c < 0:
                    return events, pieces, ("e", u, w)
                if c == 0:
                    return events, pieces, ("v", n)
                events.append(("V", n))
                state = ("v", n)
    raise OverlayError("overlay: a walk did not end (internal error)")


def _norm(loc):
    return ("e", min(loc[1], loc[2]), max(loc[1], loc[2])) if loc[0] == "e" else loc


def _grid_hint(T, pts):
    """A face of T that probably holds each point (float tests), or -1.

    The faces are binned by their bounding boxes on a uniform grid; each
    point takes, of the faces in its cell, the one it is deepest inside
    (the largest of the smallest of its three edge determinants). A point
    inside a face lies in its box, and rounding the cell index is monotonic,
    so the face is among the candidates.
    """
    n = len(pts)
    hint = np.full(n, -1, np.int64)
    if not n or not len(T.faces):
        return hint
    uv, f = T.uv, T.faces
    lo = np.minimum(uv.min(axis=0), pts.min(axis=0))
    hi = np.maximum(uv.max(axis=0), pts.max(axis=0))
    g = max(1, int(np.sqrt(len(f) / 2)))
    scale = g / np.maximum(hi - lo, 1e-300)
    tri = uv[f]
    c0 = np.clip(np.floor((tri.min(axis=1) - lo) * scale), 0, g - 1).astype(np.int64)
    c1 = np.clip(np.floor((tri.max(axis=1) - lo) * scale), 0, g - 1).astype(np.int64)
    nx, ny = c1[:, 0] - c0[:, 0] + 1, c1[:, 1] - c0[:, 1] + 1
    cnt = nx * ny
    face = np.repeat(np.arange(len(f)), cnt)
    k = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    cell = (c0[face, 0] + k % nx[face]) * g + c0[face, 1] + k // nx[face]
    order = np.argsort(cell, kind="stable")
    cell, face = cell[order], face[order]
    pc = np.clip(np.floor((pts - lo) * scale), 0, g - 1).astype(np.int64)
    pcell = pc[:, 0] * g + pc[:, 1]
    first = np.searchsorted(cell, pcell, side="left")
    cnt = np.searchsorted(cell, pcell, side="right") - first
    has = np.nonzero(cnt)[0]
    cnt = cnt[has]
    rows = np.repeat(np.arange(len(has)), cnt)
    k = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    cand = face[first[has][rows] + k]
    q = pts[has][rows]
    corner = tri[cand]
    depth = None
    for i in range(3):
        a, b = corner[:, i], corner[:, (i + 1) % 3]
        d = (b[:, 0] - a[:, 0]) * (q[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (q[:, 0] - a[:, 0])
        depth = d if depth is None else np.minimum(depth, d)
    starts = np.concatenate([[0], np.cumsum(cnt)[:-1]])
    best = np.maximum.reduceat(depth, starts)
    pick = np.nonzero(depth == best[rows])[0]
    _, at = np.unique(rows[pick], return_index=True)  # the first deepest candidate
    hint[has] = cand[pick[at]]
    return hint


def _locate_all(T, points, order):
    """Location in T of each point: a float hint checked exactly, else a walk.

    A uniform grid proposes a face for every point at once (:func:`_grid_hint`);
    three exact orientation tests accept it (inside, on an edge, or on a
    corner). A point it misses or gets wrong (only when it is within rounding
    of an edge) is located by walking from the previous point of ``order``.
    """
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 2)
    n = len(pts)
    locs = [None] * n
    hint = _grid_hint(T, pts)
    ok = hint >= 0
    # points on a vertex of T (the shared boundary): an exact coordinate match
    key = T.uv[:, 0] + 1j * T.uv[:, 1]
    by = np.argsort(key, kind="stable")
    ks = key[by]
    want = pts[:, 0] + 1j * pts[:, 1]
    j = np.minimum(np.searchsorted(ks, want), max(len(ks) - 1, 0))
    hit = np.nonzero(ks[j] == want)[0] if len(ks) else np.empty(0, np.int64)
    # of equal keys the last vertex, as a dict of the coordinates would keep
    last = np.minimum(np.searchsorted(ks, want[hit], side="right") - 1, len(ks) - 1)
    for i, v in zip(hit.tolist(), by[last].tolist()):
        locs[i] = ("v", v)
    ok[hit] = False
    f = np.where(ok, hint, 0)
    c = T.faces[f]
    s = np.stack([orient2d(T.uv[c[:, k]], T.uv[c[:, (k + 1) % 3]], pts) for k in range(3)],
                 axis=1)
    ok &= (s >= 0).all(axis=1)
    zero = s == 0
    nz = zero.sum(axis=1)
    inside = np.nonzero(ok & (nz == 0))[0]
    for i, fi in zip(inside.tolist(), f[inside].tolist()):
        locs[i] = ("f", fi)
    for i in np.nonzero(ok & (nz > 0))[0].tolist():
        if nz[i] == 1:
            k = int(np.argmax(zero[i]))
            locs[i] = ("e", int(c[i, k]), int(c[i, (k + 1) % 3]))
        else:  # two edges through the point: their shared corner
            k = [j for j in range(3) if zero[i, j] and zero[i, (j + 2) % 3]][0]
            locs[i] = ("v", int(c[i, k]))
    # the others: walked from the location of the point before them in ``order``
    rank = np.empty(n, np.int64)
    rank[np.asarray(order, np.int64)] = np.arange(n)
    missing = [i for i in range(n) if locs[i] is None]
    missing.sort(key=rank.__getitem__)
    for i in missing:
        r = int(rank[i])
        start = 0
        if r > 0:
            prev = locs[order[r - 1]]
            start = T.F[prev[1]][0] if prev[0] == "f" else prev[1]
        q = points[i]
        if T.P[start] == q:
            loc = ("v", start)
        else:
            _, _, loc = _walk(T, T.P[start], ("v", start), q)
        locs[i] = loc
    return locs


def _bfs_order(faces, n):
    """Vertices in breadth-first order over the edges (consecutive ones are close)."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import breadth_first_order

    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    g = coo_matrix((np.ones(len(e)), (e[:, 0], e[:, 1])), shape=(n, n)).tocsr()
    order = breadth_first_order(g, int(faces[0, 0]), directed=False, return_predecessors=False)
    if len(order) < n:
        order = np.concatenate([order, np.setdiff1d(np.arange(n), order)])
    return order.tolist()


def _loc_weights_all(T, locs, pts):
    """(ids (N, 3), weights (N, 3)) of points at locations ``locs`` in T, zeros exact."""
    n = len(locs)
    ids = np.zeros((n, 3), np.int64)
    w = np.zeros((n, 3))
    kind = np.array([loc[0] for loc in locs]) if n else np.empty(0, "<U1")
    for code in ("v", "e", "f"):
        sel = np.nonzero(kind == code)[0]
        if not len(sel):
            continue
        if code == "v":
            ids[sel] = np.array([locs[i][1] for i in sel.tolist()])[:, None]
            w[sel, 0] = 1.0
        elif code == "e":
            uw = np.array([locs[i][1:] for i in sel.tolist()], np.int64)
            a, b = T.uv[uw[:, 0]], T.uv[uw[:, 1]]
            d = b - a
            t = np.clip(np.einsum("ij,ij->i", pts[sel] - a, d) / np.einsum("ij,ij->i", d, d),
                        0.0, 1.0)
            ids[sel] = np.column_stack([uw[:, 0], uw[:, 1], uw[:, 0]])
            w[sel] = np.column_stack([1 - t, t, np.zeros_like(t)])
        else:
            c = T.faces[np.array([locs[i][1] for i in sel.tolist()], np.int64)]
            pa, pb, pc = T.uv[c[:, 0]], T.uv[c[:, 1]], T.uv[c[:, 2]]
            q = pts[sel]

            def cr(x, y, z):
                return (y[:, 0] - x[:, 0]) * (z[:, 1] - x[:, 1]) - \
                    (y[:, 1] - x[:, 1]) * (z[:, 0] - x[:, 0])

            ww = np.maximum(np.column_stack([cr(q, pb, pc), cr(pa, q, pc), cr(pa, pb, q)]), 0.0)
            ids[sel] = c
            w[sel] = ww / ww.sum(axis=1, keepdims=True)
    return ids, w


class PlanarOverlay(NamedTuple):
    """The overlay of two planar triangulations of one polygon.

    Attributes
    ----------
    uv : (N, 2) float64
        Supermesh vertices; the first ``len(uv_a)`` are the A vertices.
    faces : (M, 3) int64
        Counter-clockwise triangles.
    face_a, face_b : (M,) int64
        The A face and the B face each triangle lies in.
    a_ids, a_weights : (N, 3) int64, (N, 3) float64
        Each vertex as a combination of A vertices (the corners of an A
        face, edge or vertex that holds it; unused slots have weight 0).
    b_ids, b_weights : (N, 3) int64, (N, 3) float64
        The same in B.
    a_vertex, b_vertex : (N,) int64
        The A (B) vertex a supermesh vertex is, or -1.
    crossing_edges : (K, 4) int64
        For the last K vertices, the crossings: ``(a0, a1, b0, b1)``, the A
        edge and the B edge (sorted vertex pairs) that cross there.
    n_walked : int
        Edges of A and B that were walked through the other mesh.
    """

    uv: np.ndarray
    faces: np.ndarray
    face_a: np.ndarray
    face_b: np.ndarray
    a_ids: np.ndarray
    a_weights: np.ndarray
    b_ids: np.ndarray
    b_weights: np.ndarray
    a_vertex: np.ndarray
    b_vertex: np.ndarray
    crossing_edges: np.ndarray
    n_walked: int


def _triangulate_cells(pf, pg, ps, pt, uv, n_faces_b):
    """Chain the directed pieces of each cell into its polygon and cut it into a fan.

    ``pf, pg``: the cell (A face, B face) left of piece ``ps -> pt`` (-1 outside).
    Each polygon is convex with strict corners (at most 6 of them); its fan
    starts at the corner whose thinnest triangle is the fattest.
    """
    keep = (pf >= 0) & (pg >= 0)
    pf, pg, ps, pt = pf[keep], pg[keep], ps[keep], pt[keep]
    n = len(uv)
    cell = pf * n_faces_b + pg
    comp = cell * n + ps
    order = np.argsort(comp)  # the keys are distinct (checked below)
    comp_s = comp[order]
    if len(comp_s) > 1 and (np.diff(comp_s) == 0).any():
        k = order[np.nonzero(np.diff(comp_s) == 0)[0][0]]
        raise OverlayError(f"overlay: cell of faces {(int(pf[k]), int(pg[k]))} is not a simple "
                           "polygon (internal error)")
    want = cell * n + pt
    # in a closed cell every piece's end starts exactly one piece: the ends, sorted, are the
    # starts, sorted, and the k-th smallest end's successor is the k-th smallest start
    by_end = np.argsort(want)
    if np.array_equal(want[by_end], comp_s):
        succ = np.empty(len(want), np.int64)
        succ[by_end] = order  # piece index of the successor of each piece
    else:
        j = np.minimum(np.searchsorted(comp_s, want), len(comp_s) - 1)
        k = np.nonzero(comp_s[j] != want)[0]
        k = k[0] if len(k) else by_end[np.nonzero(np.diff(want[by_end]) == 0)[0][0]]
        raise OverlayError(f"overlay: cell of faces {(int(pf[k]), int(pg[k]))} does not close "
                           "(internal error)")
    cell_s = cell[order]
    first = order[np.concatenate([[0], np.nonzero(np.diff(cell_s))[0] + 1])]
    size = np.diff(np.concatenate([np.nonzero(np.r_[True, np.diff(cell_s) != 0])[0],
                                   [len(cell_s)]]))
    tris, fa, fb = [], [], []
    for m in np.unique(size):
        if m < 3:
            raise OverlayError(f"overlay: a cell with {m} sides (internal error)")
        cur = first[size == m]
        ring = [cur]
        for _ in range(m - 1):
            cur = succ[cur]
            ring.append(cur)
        if (succ[cur] != ring[0]).any():
            raise OverlayError("overlay: a cell is not one loop (internal error)")
        poly = ps[np.stack(ring, axis=1)]  # (G, m) vertex ids, counter-clockwise
        px = [uv[poly[:, i], 0] for i in range(m)]  # corner coordinates, one array each
        py = [uv[poly[:, i], 1] for i in range(m)]
        best = np.full(len(poly), -np.inf)
        apex = np.zeros(len(poly), np.int64)
        for k in range(m):  # the fan from corner k: triangles (k, k + i, k + i + 1)
            worst = None
            for i in range(1, m - 1):
                j, h = (k + i) % m, (k + i + 1) % m
                ax, ay = px[j] - px[k], py[j] - py[k]
                bx, by = px[h] - px[k], py[h] - py[k]
                d = ax * by - ay * bx
                worst = d if worst is None else np.minimum(worst, d)
            better = worst > best
            best[better] = worst[better]
            apex[better] = k
        rows = np.arange(len(poly))[:, None]
        idx = (apex[:, None] + np.arange(m)[None, :]) % m
        r = poly[rows, idx]
        t = np.stack([np.repeat(r[:, :1], m - 2, axis=1), r[:, 1:-1], r[:, 2:]], axis=2)
        tris.append(t.reshape(-1, 3))
        fa.append(np.repeat(pf[ring[0]], m - 2))
        fb.append(np.repeat(pg[ring[0]], m - 2))
    if not tris:
        return np.empty((0, 3), np.int64), np.empty(0, np.int64), np.empty(0, np.int64)
    return np.concatenate(tris), np.concatenate(fa), np.concatenate(fb)


def _edge_index(edges, pairs, n):
    """Row of each sorted vertex pair in the sorted edge array ``edges``."""
    key = edges[:, 0] * n + edges[:, 1]
    return np.searchsorted(key, pairs[:, 0] * n + pairs[:, 1]) if len(pairs) else \
        np.empty(0, np.int64)


def _edges_to_walk(A, B, a_edges, loc_a, loc_b):
    """Edges of A that need a walk through B: an end on a B edge, or a B vertex
    on the edge (which covers edges overlapping B edges); the others meet B's
    edges only in proper crossings (and, at an end on a B vertex, in that
    vertex). An edge with both ends on B vertices (common once vertices are
    snapped together) takes the grid's way too (:func:`_edge_pieces`)."""
    na = len(A.P)
    kind = np.fromiter(({"f": 0, "v": 1}.get(loc[0], 2) for loc in loc_a), np.int8, len(loc_a))
    k0, k1 = kind[a_edges[:, 0]], kind[a_edges[:, 1]]
    walk = (k0 == 2) | (k1 == 2)
    on = [(min(loc[1], loc[2]), max(loc[1], loc[2])) for loc in loc_b if loc[0] == "e"]
    if on:
        walk[_edge_index(a_edges, np.array(on, np.int64), na)] = True
    return walk


def _grid_crossings(A, B, a_edges, b_edges, same=None):
    """Every pair (A edge, B edge) that crosses properly, decided exactly.

    Candidates share a cell of a uniform grid (two segments that meet have
    overlapping boxes, and float rounding of the cell index is monotonic, so
    they share a cell); four exact orientation tests decide each pair.
    ``same`` (Nb,) maps each B vertex to the A vertex at the same place, or
    -1: edges sharing an end cannot cross properly and are not tested.
    Returns the sorted vertex pairs ``(K, 2)`` of the A and the B edges, and
    their rows ``(K,)`` in ``a_edges`` and ``b_edges``.
    """
    pa0, pa1 = A.uv[a_edges[:, 0]], A.uv[a_edges[:, 1]]
    pb0, pb1 = B.uv[b_edges[:, 0]], B.uv[b_edges[:, 1]]
    lo = np.minimum(A.uv.min(axis=0), B.uv.min(axis=0))
    hi = np.maximum(A.uv.max(axis=0), B.uv.max(axis=0))
    g = max(1, int(np.sqrt((len(a_edges) + len(b_edges)) / 4)))
    scale = g / np.maximum(hi - lo, 1e-300)

    def cells(p0, p1):
        """Per edge its box and first cell (x, y), and its (cell, edge) entries by cell."""
        blo, bhi = np.minimum(p0, p1), np.maximum(p0, p1)
        c0 = np.clip(np.floor((blo - lo) * scale), 0, g - 1).astype(np.int64)
        c1 = np.clip(np.floor((bhi - lo) * scale), 0, g - 1).astype(np.int64)
        nx, ny = c1[:, 0] - c0[:, 0] + 1, c1[:, 1] - c0[:, 1] + 1
        cnt = nx * ny
        edge = np.repeat(np.arange(len(p0)), cnt)
        k = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
        cx = c0[edge, 0] + k % nx[edge]
        cy = c0[edge, 1] + k // nx[edge]
        cell = cx * g + cy
        order = np.argsort(cell, kind="stable")
        box = (blo[:, 0].copy(), blo[:, 1].copy(), bhi[:, 0].copy(), bhi[:, 1].copy())
        return cell[order], edge[order], box, c0[:, 0].copy(), c0[:, 1].copy()

    ca, ia, box_a, c0xa, c0ya = cells(pa0, pa1)
    cb, ib, box_b, c0xb, c0yb = cells(pb0, pb1)
    # every A entry against every B entry of its cell
    lo_b = np.searchsorted(cb, ca, side="left")
    hi_b = np.searchsorted(cb, ca, side="right")
    cnt = hi_b - lo_b
    rows = np.repeat(np.arange(len(ca)), cnt)
    k = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    ea, eb, cell = ia[rows], ib[lo_b[rows] + k], ca[rows]
    # a pair counts once, in the cell of its boxes' common lower-left corner (floor and
    # rounding are monotonic, so that cell is the larger of the two boxes' first cells);
    # the boxes must overlap (closed); and no shared end
    keep = (np.maximum(c0xa[ea], c0xb[eb]) * g + np.maximum(c0ya[ea], c0yb[eb])) == cell
    ea, eb = ea[keep], eb[keep]
    keep = ((box_a[0][ea] <= box_b[2][eb]) & (box_a[1][ea] <= box_b[3][eb])
            & (box_b[0][eb] <= box_a[2][ea]) & (box_b[1][eb] <= box_a[3][ea]))
    ea, eb = ea[keep], eb[keep]
    if same is not None:
        sb0, sb1 = same[b_edges[:, 0]], same[b_edges[:, 1]]  # A vertex at each B end, or -1
        s0, s1 = sb0[eb], sb1[eb]
        a0, a1 = a_edges[ea, 0], a_edges[ea, 1]
        shared = (((s0 == a0) | (s0 == a1)) & (s0 >= 0)) | (((s1 == a0) | (s1 == a1)) & (s1 >= 0))
        ea, eb = ea[~shared], eb[~shared]
    # the B edge's ends on opposite sides of the A edge, then the A edge's of the B edge
    xa0, ya0, xa1, ya1 = (np.ascontiguousarray(c) for c in (*pa0.T, *pa1.T))
    xb0, yb0, xb1, yb1 = (np.ascontiguousarray(c) for c in (*pb0.T, *pb1.T))
    A0, A1 = (xa0[ea], ya0[ea]), (xa1[ea], ya1[ea])
    o1 = orient2d_xy(*A0, *A1, xb0[eb], yb0[eb])
    o2 = orient2d_xy(*A0, *A1, xb1[eb], yb1[eb])
    keep = o1.astype(np.int64) * o2 < 0
    ea, eb = ea[keep], eb[keep]
    B0, B1 = (xb0[eb], yb0[eb]), (xb1[eb], yb1[eb])
    o3 = orient2d_xy(*B0, *B1, xa0[ea], ya0[ea])
    o4 = orient2d_xy(*B0, *B1, xa1[ea], ya1[ea])
    keep = o3.astype(np.int64) * o4 < 0
    ea, eb = ea[keep], eb[keep]
    return a_edges[ea], b_edges[eb], ea, eb


def _edge_pieces(A, B, a_edges, walk, loc_a, ea, eb, cids, vid, e_all, eb_all):
    """Pieces of the edges of A that only cross B edges properly, without walking.

    (A and B stand for either mesh; ``vid`` maps A's vertices to supermesh ids.)
    The crossings found on each such edge are sorted by their parameter
    along it; the piece after a crossing lies in the B face on the
    side of the edge's far end. Each piece's face must be the face before
    the next crossing, and the first and last the faces holding the edge's
    ends (at an end on a B vertex: a face around that vertex): an edge
    failing that (or with two crossings nearer than rounding) is returned
    in ``failed`` and walked instead. ``e_all``, ``eb_all``: the
    rows of the crossings' edges in ``a_edges`` (A.edges) and B.edges.
    """
    empty = np.empty(0, np.int64)
    sel = np.nonzero(~walk[e_all])[0]
    e, b0, b1, cid, be = e_all[sel], eb[sel, 0], eb[sel, 1], cids[sel], eb_all[sel]
    p0, p1 = A.uv[a_edges[e, 0]], A.uv[a_edges[e, 1]]
    q0, q1 = B.uv[b0], B.uv[b1]

    def det(o, x, y):
        return ((x[:, 0] - o[:, 0]) * (y[:, 1] - o[:, 1])
                - (x[:, 1] - o[:, 1]) * (y[:, 0] - o[:, 0]))

    d0, d1 = det(q0, q1, p0), det(q0, q1, p1)
    t = d0 / (d0 - d1)
    order = np.lexsort((t, e))
    e, b0, b1, cid, t, be = e[order], b0[order], b1[order], cid[order], t[order], be[order]
    far = orient2d(B.uv[b0], B.uv[b1], A.uv[a_edges[e, 1]])  # exact: which side a1 is on
    bl, br = B.left[be], B.right[be]  # the faces left of b0 -> b1 and of b1 -> b0
    after = np.where(far > 0, bl, br)
    before = np.where(far > 0, br, bl)
    edges = np.nonzero(~walk)[0]
    # the ends of these edges are inside B faces, ("f", face), or on B vertices, ("v", vertex)
    loc_id = np.fromiter((loc[1] for loc in loc_a), np.int64, len(loc_a))
    at_v = np.fromiter((loc[0] == "v" for loc in loc_a), bool, len(loc_a))
    start_of = np.full(len(a_edges), -1, np.int64)
    stop_of = np.full(len(a_edges), -1, np.int64)
    start_of[edges], stop_of[edges] = loc_id[a_edges[edges, 0]], loc_id[a_edges[edges, 1]]
    start_v = np.zeros(len(a_edges), bool)
    stop_v = np.zeros(len(a_edges), bool)
    start_v[edges], stop_v[edges] = at_v[a_edges[edges, 0]], at_v[a_edges[edges, 1]]

    def holds(face, vertex, on_vertex):
        """Whether ``face`` is the end's face (or a face around the end's vertex)."""
        corner = B.faces[np.maximum(face, 0)]
        around = (face >= 0) & (corner == vertex[:, None]).any(axis=1)
        return np.where(on_vertex, around, face == vertex)

    count = np.bincount(e, minlength=len(a_edges))
    first = np.r_[True, e[1:] != e[:-1]] if len(e) else np.empty(0, bool)
    last = np.r_[e[1:] != e[:-1], True] if len(e) else np.empty(0, bool)
    prev_after = np.r_[-2, after[:-1]]
    ok = np.where(first, holds(before, start_of[e], start_v[e]), before == prev_after)
    ok &= np.where(last, holds(after, stop_of[e], stop_v[e]), True)
    close = ~first & (np.abs(t - np.r_[0.0, t[:-1]]) <= 1e-12)
    close |= ~((t > 0) & (t < 1))  # rounding put a crossing off its edge (or t is NaN)
    bad_edges = np.unique(e[~ok | close])
    no_cross = edges[count[edges] == 0]
    # no crossing: one face holds both ends. With both ends on B vertices the
    # edge is a B edge (two vertices of one triangle; a B vertex inside the
    # edge sent it to the walk already), held by either face beside it; the
    # face picked at an end may be another one of its fan: then it is walked.
    one_face = np.where(start_v[no_cross], stop_of[no_cross], start_of[no_cross])
    bad_edges = np.union1d(bad_edges, no_cross[~holds(
        one_face, np.where(start_v[no_cross], start_of[no_cross], stop_of[no_cross]),
        start_v[no_cross] | stop_v[no_cross])])
    # the face of each edge's first piece
    first_face = start_of.copy()
    first_face[no_cross] = one_face
    on_v = np.nonzero(first & start_v[e])[0]
    first_face[e[on_v]] = before[on_v]
    if len(bad_edges):
        keep = ~np.isin(e, bad_edges)
        e, cid, after = e[keep], cid[keep], after[keep]
        first = np.r_[True, e[1:] != e[:-1]] if len(e) else np.empty(0, bool)
    good = np.setdiff1d(edges, bad_edges)
    if not len(good):
        return (empty, empty, empty, empty), bad_edges
    # points along each good edge: a0, its crossings in order, a1; labels: start, after...
    n_pts = count[good] + 2
    pos = np.concatenate([[0], np.cumsum(n_pts)])
    row_of = np.full(len(a_edges), -1, np.int64)
    row_of[good] = np.arange(len(good))
    pts = np.empty(pos[-1], np.int64)
    lab = np.empty(pos[-1], np.int64)  # face of the piece starting at each point
    pts[pos[:-1]] = vid[a_edges[good, 0]]  # supermesh ids of the edge's ends
    pts[pos[1:] - 1] = vid[a_edges[good, 1]]
    lab[pos[:-1]] = first_face[good]
    lab[pos[1:] - 1] = -1
    if len(e):
        r = row_of[e]
        rank = np.arange(len(e)) - np.maximum.accumulate(np.where(first, np.arange(len(e)), 0))
        at = pos[r] + 1 + rank
        pts[at] = cid
        lab[at] = after
    piece = np.ones(pos[-1], bool)
    piece[pos[1:] - 1] = False  # no piece starts at an edge's last point
    s_idx = np.nonzero(piece)[0]
    s, t_, g = pts[s_idx], pts[s_idx + 1], lab[s_idx]
    owner = np.repeat(good, n_pts - 1)
    fl, fr = A.left[owner], A.right[owner]
    return ((np.concatenate([fl, fr]), np.concatenate([g, g]), np.concatenate([s, t_]),
             np.concatenate([t_, s])), bad_edges)  # (A faces, B faces, from, to)


def _shared_edges(A, B, loc_a, idb):
    """Edges that are in both meshes (both ends on shared vertices): one piece each.

    ``loc_a``: each A vertex's location in B; ``idb``: each B vertex's
    supermesh id (an A vertex's id when it lies on one). Returns the masks of
    such A and B edges and their pieces (A faces, B faces, from, to), made on
    the A side, as a walk of the A edge would make them.
    """
    na, nb = len(A.P), len(B.P)
    a_at = np.fromiter((loc[1] if loc[0] == "v" else -1 for loc in loc_a), np.int64, na)
    u, w = a_at[A.edges[:, 0]], a_at[A.edges[:, 1]]
    cand = np.nonzero((u >= 0) & (w >= 0))[0]
    lo, hi = np.minimum(u[cand], w[cand]), np.maximum(u[cand], w[cand])
    key = B.edges[:, 0] * nb + B.edges[:, 1]
    j = np.minimum(np.searchsorted(key, lo * nb + hi), len(key) - 1)
    hit = key[j] == lo * nb + hi
    ea, eb = cand[hit], j[hit]
    shared_a = np.zeros(len(A.edges), bool)
    shared_b = np.zeros(len(B.edges), bool)
    shared_a[ea], shared_b[eb] = True, True
    forward = u[ea] < w[ea]  # B's edge runs the same way as A's (u < w)
    gl = np.where(forward, B.left[eb], B.right[eb])  # the B face left of the A edge
    gr = np.where(forward, B.right[eb], B.left[eb])
    fl, fr = A.left[ea], A.right[ea]
    s, t = A.edges[ea, 0], A.edges[ea, 1]
    if len(eb) and not (np.minimum(idb[B.edges[eb, 0]], idb[B.edges[eb, 1]]) == s).all():
        raise OverlayError("overlay: a shared edge's ends disagree (internal error)")
    return shared_a, shared_b, (np.concatenate([fl, fr]), np.concatenate([gl, gr]),
                                np.concatenate([s, t]), np.concatenate([t, s]))


@_no_gc
def overlay_triangulations(uv_a, faces_a, uv_b, faces_b, walk=False) -> PlanarOverlay:
    """Overlay two counter-clockwise planar triangulations of the same polygon.

    Parameters
    ----------
    uv_a : (Na, 2) float64
    faces_a : (Fa, 3) int64
    uv_b : (Nb, 2) float64
    faces_b : (Fb, 3) int64
        Both must triangulate one region (the same boundary polygon); boundary
        vertices of one may lie on boundary edges of the other. Every face
        strictly counter-clockwise.
    walk : bool
        Walk every edge of both meshes through the other (the thesis's 4.2.2
        as written). Default: find the proper crossings of all edge pairs on
        a uniform grid with exact tests, order them along each edge, and walk
        only the edges with degenerate contacts (an end on an edge of the
        other mesh, both ends on its vertices but not an edge of it, a vertex
        of the other on the edge); the result is the same supermesh, several
        times faster.

    Returns
    -------
    PlanarOverlay

    Raises
    ------
    OverlayError
        When the two triangulations do not cover one polygon.

    Examples
    --------
    A triangle against the same triangle split at the midpoint of an edge:

    >>> uv_a = np.array([[0, 0], [1, 0], [0, 1.]])
    >>> uv_b = np.array([[0, 0], [1, 0], [0, 1], [0.5, 0.5]])
    >>> ov = overlay_triangulations(uv_a, [[0, 1, 2]], uv_b, [[0, 1, 3], [0, 3, 2]])
    >>> len(ov.uv), sorted(map(sorted, ov.faces.tolist())), ov.face_b.tolist()
    (4, [[0, 1, 3], [0, 2, 3]], [0, 1])
    """
    from .parametrization import flipped_faces

    A = _Tri(uv_a, faces_a)
    B = _Tri(uv_b, faces_b)
    for name, T in (("source", A), ("target", B)):
        bad = flipped_faces(T.uv, T.faces)
        if len(bad):
            raise OverlayError(f"overlay: {name} face {bad[:5].tolist()} is clockwise or flat; "
                               "both triangulations must be counter-clockwise")
    na, nb = len(A.P), len(B.P)
    loc_b = _locate_all(A, B.P, _bfs_order(B.faces, nb))  # B vertices in A
    loc_a = _locate_all(B, A.P, _bfs_order(A.faces, na))  # A vertices in B

    # supermesh ids: A vertices, then B vertices not on an A vertex, then crossings
    idb = [0] * nb
    nxt = na
    for j, loc in enumerate(loc_b):
        if loc[0] == "v":
            idb[j] = loc[1]
        else:
            idb[j] = nxt
            nxt += 1
    n_vert = nxt
    # the pieces of the merged planar graph, directed, with the cell (A face, B face) on the left
    PF, PG, PS, PT = [], [], [], []
    a_edges, b_edges = A.edges, B.edges
    empty = (np.empty(0, np.int64),) * 4
    walk_a = np.ones(len(a_edges), bool) if walk else _edges_to_walk(A, B, a_edges, loc_a, loc_b)
    if walk:
        cross_id = {}  # (a_edge, b_edge) -> id, as the walks find them
        walk_b = np.ones(len(b_edges), bool)
        pieces_b = empty
    else:
        idb_arr = np.array(idb, np.int64)
        ea, eb, ia, ib = _grid_crossings(A, B, a_edges, b_edges,
                                         np.where(idb_arr < na, idb_arr, -1))
        cids = np.arange(n_vert, n_vert + len(ea))
        n_vert += len(ea)
        walk_b = _edges_to_walk(B, A, b_edges, loc_b, loc_a)
        shared_a, shared_b, pieces_shared = _shared_edges(A, B, loc_a, idb_arr)
        pieces_b, failed = _edge_pieces(B, A, b_edges, walk_b | shared_b, loc_b, eb, ea, cids,
                                        idb_arr, ib, ia)
        walk_b[failed] = True
        walk_b &= ~shared_b
        pieces_a, failed = _edge_pieces(A, B, a_edges, walk_a | shared_a, loc_a, ea, eb, cids,
                                        np.arange(na), ia, ib)
        walk_a[failed] = True
        walk_a &= ~shared_a
        pieces_a = tuple(np.concatenate(x) for x in zip(pieces_a, pieces_shared))
        # the walks look their crossings up by edge pair: only those edges' crossings
        sel = np.nonzero(walk_a[ia] | walk_b[ib])[0]
        cross_id = dict(zip(zip(map(tuple, ea[sel].tolist()), map(tuple, eb[sel].tolist())),
                            cids[sel].tolist()))
        n_on_b = np.bincount(ib, minlength=len(b_edges))

    # edge insertion by walking (4.2.2): the target edges with degenerate contacts (or all)
    for e in np.nonzero(walk_b)[0].tolist():
        b0, b1 = int(b_edges[e, 0]), int(b_edges[e, 1])
        events, pieces, end = _walk(A, B.P[b0], loc_b[b0], B.P[b1], loc_b[b1])
        if _norm(end) != _norm(loc_b[b1]):
            raise OverlayError(f"overlay: walking target edge {(b0, b1)} ends at {end}, but "
                               f"vertex {b1} was located at {loc_b[b1]} (internal error)")
        pts = [idb[b0]]
        n_x = 0
        for kind, x in events:
            if kind == "V":
                pts.append(x)
            else:
                key = (x, (b0, b1))
                cid = cross_id.get(key)
                if cid is None:
                    if not walk:
                        raise OverlayError(f"overlay: target edge {(b0, b1)} crosses source "
                                           f"edge {x}, which the exact test missed")
                    cid = cross_id[key] = n_vert
                    n_vert += 1
                pts.append(cid)
                n_x += 1
        if not walk and n_x != n_on_b[e]:
            raise OverlayError(f"overlay: the walk of target edge {(b0, b1)} and the exact "
                               "tests found different crossings (internal error)")
        pts.append(idb[b1])
        gl, gr = B.he.get((b0, b1), -1), B.he.get((b1, b0), -1)
        for k, (fl, fr) in enumerate(pieces):
            if fl != fr:  # along an A edge: the A side gives this piece
                continue
            s, t = pts[k], pts[k + 1]
            PF += (fl, fl)
            PG += (gl, gr)
            PS += (s, t)
            PT += (t, s)
    if walk:
        keys = list(cross_id.keys())
        ea = np.array([k[0] for k in keys], np.int64).reshape(-1, 2)
        eb = np.array([k[1] for k in keys], np.int64).reshape(-1, 2)
        cids = np.array(list(cross_id.values()), np.int64)

        pieces_a = empty
    # the A edges with degenerate contacts (or all): walked through B
    n_on = np.bincount(_edge_index(a_edges, ea, na), minlength=len(a_edges))
    for e in np.nonzero(walk_a)[0].tolist():
        a0, a1 = int(a_edges[e, 0]), int(a_edges[e, 1])
        events, pieces, end = _walk(B, A.P[a0], loc_a[a0], A.P[a1], loc_a[a1])
        if _norm(end) != _norm(loc_a[a1]):
            raise OverlayError(f"overlay: walking source edge {(a0, a1)} ends at {end}, but "
                               f"vertex {a1} was located at {loc_a[a1]} (internal error)")
        pts = [a0]
        n_x = 0
        for kind, x in events:
            if kind == "V":
                pts.append(idb[x])
            else:
                cid = cross_id.get(((a0, a1), x))
                if cid is None:
                    raise OverlayError(f"overlay: source edge {(a0, a1)} crosses target edge {x}"
                                       " but the target side did not find it")
                pts.append(cid)
                n_x += 1
        if n_x != n_on[e]:
            raise OverlayError(f"overlay: the walk of source edge {(a0, a1)} and the target "
                               "side found different crossings (internal error)")
        pts.append(a1)
        fl, fr = A.he.get((a0, a1), -1), A.he.get((a1, a0), -1)
        for k, (gl, gr) in enumerate(pieces):
            s, t = pts[k], pts[k + 1]
            PF += (fl, fr)
            PG += (gl, gr)
            PS += (s, t)
            PT += (t, s)
    pieces_b = (pieces_b[1], pieces_b[0], pieces_b[2], pieces_b[3])  # (A face, B face, ...)
    pf, pg, ps, pt = (np.concatenate([np.array(X, np.int64), Y, Z])
                      for X, Y, Z in zip((PF, PG, PS, PT), pieces_a, pieces_b))

    # positions and places in both meshes
    uv = np.empty((n_vert, 2))
    a_ids = np.empty((n_vert, 3), np.int64)
    a_w = np.zeros((n_vert, 3))
    b_ids = np.empty((n_vert, 3), np.int64)
    b_w = np.zeros((n_vert, 3))
    a_vertex = np.full(n_vert, -1, np.int64)
    b_vertex = np.full(n_vert, -1, np.int64)
    uv[:na] = A.uv
    a_ids[:na] = np.arange(na)[:, None]
    a_w[:na, 0] = 1.0
    a_vertex[:na] = np.arange(na)
    b_ids[:na], b_w[:na] = _loc_weights_all(B, loc_a, A.uv)
    on_b = np.array([loc[0] == "v" for loc in loc_a])
    b_vertex[np.nonzero(on_b)[0]] = [loc_a[i][1] for i in np.nonzero(on_b)[0].tolist()]
    idb_arr = np.array(idb, np.int64)
    b_vertex[idb_arr] = np.arange(nb)
    new = np.nonzero(idb_arr >= na)[0]
    s_new = idb_arr[new]
    uv[s_new] = B.uv[new]
    b_ids[s_new] = new[:, None]
    b_w[s_new] = (1.0, 0.0, 0.0)
    ids_new, w_new = _loc_weights_all(A, [loc_b[j] for j in new.tolist()], B.uv[new])
    a_ids[s_new], a_w[s_new] = ids_new, w_new
    if len(cids):
        order = np.argsort(cids)  # crossing vertices are the last ids, in order
        ea, eb, cids = ea[order], eb[order], cids[order]
        p0, p1 = A.uv[ea[:, 0]], A.uv[ea[:, 1]]
        q0, q1 = B.uv[eb[:, 0]], B.uv[eb[:, 1]]

        def det(o, x, y):
            return ((x[:, 0] - o[:, 0]) * (y[:, 1] - o[:, 1])
                    - (x[:, 1] - o[:, 1]) * (y[:, 0] - o[:, 0]))

        d0, d1 = det(q0, q1, p0), det(q0, q1, p1)
        t = np.clip(d0 / (d0 - d1), 0.0, 1.0)  # along the A edge
        e0, e1 = det(p0, p1, q0), det(p0, p1, q1)
        s = np.clip(e0 / (e0 - e1), 0.0, 1.0)  # along the B edge
        # the point from the longer-relative parameter: average both estimates
        uv[cids] = 0.5 * ((p0 + t[:, None] * (p1 - p0)) + (q0 + s[:, None] * (q1 - q0)))
        a_ids[cids] = np.column_stack([ea[:, 0], ea[:, 1], ea[:, 0]])
        a_w[cids] = np.column_stack([1 - t, t, np.zeros_like(t)])
        b_ids[cids] = np.column_stack([eb[:, 0], eb[:, 1], eb[:, 0]])
        b_w[cids] = np.column_stack([1 - s, s, np.zeros_like(s)])
        crossing_edges = np.column_stack([ea, eb])
    else:
        crossing_edges = np.empty((0, 4), np.int64)

    # global re-triangulation: each cell A_f ∩ B_g is one convex polygon
    faces, fa, fb = _triangulate_cells(pf, pg, ps, pt, uv, len(B.F))
    out = PlanarOverlay(uv, faces, fa, fb,
                        a_ids, a_w, b_ids, b_w, a_vertex, b_vertex, crossing_edges,
                        int(walk_a.sum() + walk_b.sum()))
    _check_tiling(out, A, B)
    return out


def _check_tiling(ov, A, B):
    """Each A face (B face) is tiled by its supermesh faces: areas add up."""
    area = signed_areas(ov.uv, ov.faces)
    for name, T, fmap in (("source", A, ov.face_a), ("target", B, ov.face_b)):
        ref = signed_areas(T.uv, T.faces)
        got = np.bincount(fmap, weights=area, minlength=len(ref))
        bad = np.nonzero(np.abs(got - ref) > 1e-6 * np.abs(ref) + 1e-13)[0]
        if len(bad):
            k = bad[0]
            raise OverlayError(
                f"overlay: the supermesh faces in {name} face {k} cover area {got[k]:.6g} of "
                f"{ref[k]:.6g} ({len(bad)} such faces); the two meshes do not cover one polygon")


class Supermesh(NamedTuple):
    """The supermesh of a source and a target disc mesh.

    Attributes
    ----------
    uv : (N, 2) float64
        Vertices in the common parametric domain (the unit disc's polygon).
    faces : (M, 3) int64
        Counter-clockwise in the domain, so oriented like both inputs.
    source_face, target_face : (M,) int64
        The face maps Phi_0 and Phi_1: the input face each supermesh face lies in.
    source_points, target_points : (N, 3) float64
        Each vertex on the source surface (t = 0) and on the target (t = 1).
    vertex_source_face, vertex_target_face : (N,) int64
        A source (target) face holding each vertex.
    vertex_source_bary, vertex_target_bary : (N, 3) float64
        Barycentric coordinates in that face (its corners in face order).
    corner_source_bary, corner_target_bary : (M, 3, 3) float64
        For corner k of supermesh face i, barycentric coordinates in
        ``source_face[i]`` (``target_face[i]``): what carries per-corner
        attributes over (thesis 4.3.3).
    source_vertex, target_vertex : (N,) int64
        The input vertex a supermesh vertex is, or -1 (crossings, boundary
        split points, centroids of split faces).
    uv_source, uv_target : (Na, 2), (Nb, 2) float64
        The parametrisations of the input vertices (target rotated by ``offset``).
    offset : float
        The target boundary's rotation, a fraction of a turn.
    n_crossings : int
        Crossing vertices (edges of the two meshes crossing in the domain).
    n_snapped : int
        Target vertices snapped onto source vertices in the domain
        (:mod:`mesh3d.vertex_snapping`; 0 with ``snap=0``).
    """

    uv: np.ndarray
    faces: np.ndarray
    source_face: np.ndarray
    target_face: np.ndarray
    source_points: np.ndarray
    target_points: np.ndarray
    vertex_source_face: np.ndarray
    vertex_target_face: np.ndarray
    vertex_source_bary: np.ndarray
    vertex_target_bary: np.ndarray
    corner_source_bary: np.ndarray
    corner_target_bary: np.ndarray
    source_vertex: np.ndarray
    target_vertex: np.ndarray
    uv_source: np.ndarray
    uv_target: np.ndarray
    offset: float
    n_crossings: int
    n_snapped: int = 0


def _match_fractions(fa, fb):
    """For each fraction of fb, the index of an fa within SNAP (circularly), or -1; one-to-one."""
    n = len(fa)
    idx = np.searchsorted(fa, fb)
    cand = np.stack([(idx - 1) % n, idx % n])
    d = np.abs(fa[cand] - fb[None, :])
    d = np.minimum(d, 1.0 - d)
    pick = np.argmin(d, axis=0)
    k = cand[pick, np.arange(len(fb))]
    dist = d[pick, np.arange(len(fb))]
    match = np.where(dist < SNAP, k, -1)
    # one-to-one: of several fb on one fa, the nearest keeps it
    order = np.argsort(dist, kind="stable")
    taken = set()
    for j in order.tolist():
        if match[j] >= 0:
            if match[j] in taken:
                match[j] = -1
            else:
                taken.add(int(match[j]))
    return match


def _split_boundary(V, F, loop, own, inserts):
    """Split boundary edges at the given points.

    ``own``: (B,) own arc-length fractions of the loop; ``inserts``: list of
    (own fraction, global fraction) to insert. Returns V2, F2, face_origin,
    comb_ids (N2, 3), comb_w (N2, 3), loop2 and the global fraction of each
    vertex of loop2 (NaN where the caller fills in the loop's own vertices).
    """
    nb = len(loop)
    ends = np.concatenate([own, [1.0]])
    per_edge = [[] for _ in range(nb)]
    for f_own, f_glob in inserts:
        k = int(np.searchsorted(own, f_own, side="right") - 1)
        lam = (f_own - ends[k]) / (ends[k + 1] - ends[k])
        per_edge[k].append((lam, f_glob))
    n = len(V)
    pts, comb_ids, comb_w = [], [], []
    new_ids = {}  # edge k -> list of new vertex ids in order along the edge
    for k in range(nb):
        if not per_edge[k]:
            continue
        u, w = int(loop[k]), int(loop[(k + 1) % nb])
        ids = []
        for lam, _ in sorted(per_edge[k]):
            ids.append(n + len(pts))
            pts.append((1 - lam) * V[u] + lam * V[w])
            comb_ids.append((u, w, u))
            comb_w.append((1 - lam, lam, 0.0))
        new_ids[(u, w)] = ids
    # faces: a fan on one split edge, a centroid fan on two or three
    F2 = F.tolist()
    origin = list(range(len(F)))
    touched = {}  # the faces with a split edge, in order
    if new_ids:
        split = np.array([u * n + w for u, w in new_ids], np.int64)
        he = (F * n + np.roll(F, -1, axis=1)).ravel()
        for h in np.nonzero(np.isin(he, split))[0].tolist():
            touched.setdefault(h // 3, []).append(h % 3)
    for fi in touched:
        f = F2[fi]
        tris, centred = fan_triangles(f, new_ids, n + len(pts))
        if centred:
            pts.append(V[list(f)].mean(axis=0))
            comb_ids.append(tuple(f))
            comb_w.append((1 / 3, 1 / 3, 1 / 3))
        F2[fi] = tris[0]
        for t in tris[1:]:
            F2.append(t)
            origin.append(fi)
    V2 = np.concatenate([V, np.array(pts).reshape(-1, V.shape[1])])
    ci = np.concatenate([np.repeat(np.arange(n)[:, None], 3, axis=1),
                         np.array(comb_ids, np.int64).reshape(-1, 3)])
    cw = np.concatenate([np.tile([1.0, 0.0, 0.0], (n, 1)), np.array(comb_w).reshape(-1, 3)])
    loop2, glob2 = [], []
    for k in range(nb):
        loop2.append(int(loop[k]))
        glob2.append(np.nan)
        u, w = int(loop[k]), int(loop[(k + 1) % nb])
        for vid, (_, fg) in zip(new_ids.get((u, w), []), sorted(per_edge[k])):
            loop2.append(vid)
            glob2.append(fg)
    return (V2, np.array(F2, np.int64), np.array(origin, np.int64), ci, cw,
            np.array(loop2, np.int64), np.array(glob2))


def _bary_in(ids, w, corners, rows=None, corner_rows=None):
    """Barycentric coordinates w.r.t. ``corners`` (K, 3) of points sum(w * V[ids]).

    With ``rows`` (``corner_rows``), the points are ``ids[rows], w[rows]``
    (the corners ``corners[corner_rows]``), gathered column by column.
    """
    def cols(table, sel):
        return [table[:, r] if sel is None else np.ascontiguousarray(table[:, r])[sel]
                for r in range(3)]

    i0, i1, i2 = cols(ids, rows)
    w0, w1, w2 = cols(w, rows)
    bary = np.empty((len(i0), 3))
    for c, col in enumerate(cols(corners, corner_rows)):
        # the same sums as (w * (ids == corner)).sum(), term by term
        bary[:, c] = (w0 * (i0 == col) + w1 * (i1 == col)) + w2 * (i2 == col)
    off = np.abs((bary[:, 0] + bary[:, 1]) + bary[:, 2] - 1.0)
    if not (off <= 1e-9).all():  # NaN weights are no point either
        raise OverlayError("overlay: a supermesh vertex is not on the face it maps to "
                           "(internal error)")
    return bary


def _snap_vertices(uv_a, uv_b, faces_b):
    """Move target vertices within SNAP_UV of a source vertex onto it.

    Two vertices a rounding error apart (the poles of two symmetric caps both
    land on the centre, give or take 1e-16) are one place for the user; kept
    apart they would give faces of area 1e-32. A snap that would flip a
    target face is not made.
    """
    from scipy.spatial import cKDTree

    from .parametrization import flipped_faces

    dist, idx = cKDTree(uv_a).query(uv_b, distance_upper_bound=SNAP_UV)
    near = np.nonzero(np.isfinite(dist) & (dist > 0))[0]
    if not len(near):
        return uv_b
    out = uv_b.copy()
    out[near] = uv_a[idx[near]]
    while True:
        flips = flipped_faces(out, faces_b)
        if not len(flips):
            return out
        undo = np.intersect1d(np.unique(faces_b[flips]), near)
        if not len(undo):
            raise OverlayError("overlay: snapping flipped a target face (internal error)")
        out[undo] = uv_b[undo]
        near = np.setdiff1d(near, undo)


def _on_input(faces, ids, w, comb_ids, comb_w, V2, F2, fmap_split, origin, F):
    """Points, face maps and barycentric coordinates on one input mesh.

    ``faces``: the supermesh's; ``ids, w``: each supermesh vertex in the split
    mesh (V2, F2), whose vertices are exact combinations (comb_ids, comb_w)
    of the input's; ``fmap_split``: each supermesh face's split face, and
    ``origin`` each split face's input face (F).
    """
    n = len(ids)
    # V2 rows lie on the input surface
    points = (w[:, 0, None] * V2[ids[:, 0]] + w[:, 1, None] * V2[ids[:, 1]]) \
        + w[:, 2, None] * V2[ids[:, 2]]
    # each split face's corners in barycentric coordinates of its input face
    m_split = _bary_in(comb_ids[F2].reshape(-1, 3), comb_w[F2].reshape(-1, 3),
                       np.repeat(F[origin], 3, axis=0)).reshape(-1, 3, 3)
    face = origin[fmap_split]  # per supermesh face, the input face
    cids = faces.ravel()
    csf = np.repeat(fmap_split, 3)
    cbary = _bary_in(ids, w, F2, cids, csf)
    # most split faces are input faces, corner for corner: their matrix is the identity,
    # and b @ I is b exactly; only the others are multiplied out
    other = ~(m_split == np.eye(3)).all(axis=(1, 2))
    sel = np.nonzero(other[csf])[0]
    cbary[sel] = np.einsum("kr,krc->kc", cbary[sel], m_split[csf[sel]])
    # each vertex takes the place of one of its corners (the last one listed)
    corner = np.full(n, -1, np.int64)
    corner[cids] = np.arange(len(cids))
    if (corner < 0).any():
        raise OverlayError("overlay: a supermesh vertex is on no face (internal error)")
    vsf = csf[corner]
    return points, face, origin[vsf], cbary[corner], cbary.reshape(-1, 3, 3)


def _checked(role, mesh):
    try:
        return check_disc(mesh)
    except InvalidMeshError as err:
        raise InvalidMeshError(f"{role} {err}") from err


@_no_gc
def supermesh(source, target, anchor=None, weights="mean-value", walk=False,
              snap=DEFAULT_FRACTION) -> Supermesh:
    """Merge the topologies of two disc meshes (thesis chapter 4).

    Parameters
    ----------
    source, target : trimesh.Trimesh or (V, F) pair
        Disc meshes (see :func:`mesh3d.mesh.check_disc`).
    anchor : (int, int), optional
        A source and a target boundary vertex that must correspond.
        Default: the best rotation (:func:`mesh3d.parametrization.align_boundaries`).
    weights : {'mean-value', 'tutte', 'harmonic'}
        Of both parametrisations.
    walk : bool
        Walk every edge (see :func:`overlay_triangulations`).
    snap : float
        Move interior target vertices onto source vertices closer than
        ``snap`` times the shortest domain edge at either (unless a target
        triangle would flip or shrink below a quarter of its area;
        :func:`mesh3d.vertex_snapping.snap_to_vertices`): fewer crossings and
        more shared vertices, so fewer faces, with the same exact tiling. On
        by default (0.5); 0: off, the two parametrisations overlaid as they
        are.

    Returns
    -------
    Supermesh

    Notes
    -----
    Where the thesis is silent: boundary vertices of the two meshes within
    ``SNAP`` (1e-9 of the loop) share one place on the circle, and target
    vertices within ``SNAP_UV`` (1e-12) of a source vertex in the domain are
    moved onto it, unless that flips a face; closer coincidences than that
    are left to the exact overlay, which then makes correct but tiny faces.

    Examples
    --------
    A triangle against the same triangle split at an interior point:

    >>> tri = ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> split = ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.3, 0.3, 0.2]],
    ...          [[0, 1, 3], [1, 2, 3], [2, 0, 3]])
    >>> sm = supermesh(tri, split, anchor=(0, 0))
    >>> len(sm.uv), len(sm.faces), sm.source_face.tolist(), sorted(sm.target_face.tolist())
    (4, 3, [0, 0, 0], [0, 1, 2])
    """
    check_choice("weights", weights, WEIGHTS)
    da, db = _checked("source", source), _checked("target", target)
    fa = boundary_fractions(da.vertices, da.boundary)
    fb = boundary_fractions(db.vertices, db.boundary)
    offset = align_boundaries(da, db, anchor)
    fbs = (fb + offset) % 1.0
    match_b = _match_fractions(fa, fbs)  # per B boundary vertex: the A one it meets, or -1
    matched_a = np.zeros(len(fa), bool)
    matched_a[match_b[match_b >= 0]] = True
    glob_b = np.where(match_b >= 0, fa[np.maximum(match_b, 0)], fbs)
    ins_a = [(float(glob_b[j]), float(glob_b[j])) for j in np.nonzero(match_b < 0)[0]]
    ins_b = [(float((fa[k] - offset) % 1.0), float(fa[k])) for k in np.nonzero(~matched_a)[0]]
    Va, Fa, orig_a, ci_a, cw_a, loop_a, g_a = _split_boundary(
        da.vertices, da.faces, da.boundary, fa, ins_a)
    Vb, Fb, orig_b, ci_b, cw_b, loop_b, g_b = _split_boundary(
        db.vertices, db.faces, db.boundary, fb, ins_b)
    own_a = np.isnan(g_a)
    g_a[own_a] = fa
    own_b = np.isnan(g_b)
    g_b[own_b] = glob_b
    buv_a = np.column_stack([np.cos(2 * np.pi * g_a), np.sin(2 * np.pi * g_a)])
    buv_b = np.column_stack([np.cos(2 * np.pi * g_b), np.sin(2 * np.pi * g_b)])
    uv_a = _solve(Va, Fa, loop_a, buv_a, weights)
    uv_b = _solve(Vb, Fb, loop_b, buv_b, weights)
    uv_b = _snap_vertices(uv_a, uv_b, Fb)
    n_snapped = 0
    if snap:
        na, nb = len(da.vertices), len(db.vertices)  # the inputs' own vertices, not split points
        snapped = snap_to_vertices(uv_a, Fa, uv_b, Fb, snap, movable=np.arange(len(Vb)) < nb,
                                   targets=np.arange(len(Va)) < na)
        uv_b, n_snapped = snapped.uv, len(snapped.moved)
    ov = overlay_triangulations(uv_a, Fa, uv_b, Fb, walk=walk)

    pa, fa_map, vfa, vba, cba = _on_input(ov.faces, ov.a_ids, ov.a_weights, ci_a, cw_a, Va, Fa,
                                          ov.face_a, orig_a, da.faces)
    pb, fb_map, vfb, vbb, cbb = _on_input(ov.faces, ov.b_ids, ov.b_weights, ci_b, cw_b, Vb, Fb,
                                          ov.face_b, orig_b, db.faces)
    na, nb = len(da.vertices), len(db.vertices)
    sv = np.where((ov.a_vertex >= 0) & (ov.a_vertex < na), ov.a_vertex, -1)
    tv = np.where((ov.b_vertex >= 0) & (ov.b_vertex < nb), ov.b_vertex, -1)
    return Supermesh(ov.uv, ov.faces, fa_map, fb_map, pa, pb, vfa, vfb, vba, vbb, cba, cbb,
                     sv, tv, uv_a[:na], uv_b[:nb], offset, len(ov.crossing_edges), n_snapped)
