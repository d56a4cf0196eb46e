"""Removal of supermesh vertices, each hole re-triangulated in the parametric domain.

The engine under :mod:`mesh3d.feature_edges`. A removed interior vertex's
hole (its link polygon) is cut into counter-clockwise triangles by ear
clipping with exact orientation tests; a vertex on an edge that must stay
(a kept input edge) has its hole cut along the chord of that edge first,
so the edge stays. Where all the old faces on one side of the hole lie in
one input face, the new triangles are checked counter-clockwise in that
face's plane too (an affine chart: two barycentric coordinates), so they
tile the same piece of it in 3D and the face map stays exact; the domain is
not such a chart where split boundary faces bend. A hole that cannot be cut
keeps its vertex.

Only the faces around removed vertices are touched: the work is
proportional to them, not to the supermesh.
"""

from typing import NamedTuple

import numpy as np

from .predicates import orient

__all__ = ["Removal", "remove_vertices"]


class Removal(NamedTuple):
    """What :func:`remove_vertices` did.

    Attributes
    ----------
    removed : int
        Vertices removed.
    stuck : int
        Vertices asked for that stay because their hole could not be cut.
    vertices : (N,) int64
        For each vertex of the new supermesh, its index in the old one.
    kept_edges : (K, 2) int64
        The kept edges (given, and the chords that replaced pieces of them),
        as vertex pairs of the new supermesh.
    """

    removed: int
    stuck: int
    vertices: np.ndarray
    kept_edges: np.ndarray


def _link(v, vfaces, faces):
    """The neighbours of interior vertex v, counter-clockwise, or None if not one cycle."""
    nxt = {}
    for fi in vfaces[v]:
        a, b, c = faces[fi]
        if a == v:
            nxt[b] = c
        elif b == v:
            nxt[c] = a
        else:
            nxt[a] = b
    start = next(iter(nxt))
    ring = [start]
    cur = nxt[start]
    while cur != start:
        ring.append(cur)
        cur = nxt.get(cur)
        if cur is None or len(ring) > len(nxt):
            return None
    return ring if len(ring) == len(nxt) else None


def _ear_clip(poly, P):
    """Counter-clockwise triangles cutting the simple polygon ``poly`` (ids into P), or None.

    Ears are strictly convex corners with no other corner in or on them
    (exact tests); of the ears, the fattest in the domain is cut first
    (twice its area over the sum of its squared sides).
    """
    poly = list(poly)
    tris = []
    while len(poly) > 3:
        n = len(poly)
        best, best_score = -1, -1.0
        for i in range(n):
            a, b, c = poly[i - 1], poly[i], poly[(i + 1) % n]
            pa, pb, pc = P[a], P[b], P[c]
            if orient(pa, pb, pc) <= 0:
                continue
            free = True
            for x in poly:
                if x == a or x == b or x == c:
                    continue
                px = P[x]
                if orient(pa, pb, px) >= 0 and orient(pb, pc, px) >= 0 \
                        and orient(pc, pa, px) >= 0:
                    free = False
                    break
            if not free:
                continue
            area2 = (pb[0] - pa[0]) * (pc[1] - pa[1]) - (pb[1] - pa[1]) * (pc[0] - pa[0])
            sides = ((pb[0] - pa[0]) ** 2 + (pb[1] - pa[1]) ** 2 + (pc[0] - pb[0]) ** 2
                     + (pc[1] - pb[1]) ** 2 + (pa[0] - pc[0]) ** 2 + (pa[1] - pc[1]) ** 2)
            score = area2 / sides
            if score > best_score:
                best, best_score = i, score
        if best < 0:
            return None
        n = len(poly)
        tris.append((poly[best - 1], poly[best], poly[(best + 1) % n]))
        del poly[best]
    if orient(P[poly[0]], P[poly[1]], P[poly[2]]) <= 0:
        return None
    tris.append(tuple(poly))
    return tris


def _side_labels(v, half, closed, old, faces, tables):
    """Per face map: (the input face of the old faces on this side of the hole if they
    agree, a chart: each hole vertex's first two barycentric coordinates in it, and its
    three) or (-1, None, None). An old face is on this side when its edge opposite ``v``
    is a side of ``half`` (``closed``: the whole link, no chord)."""
    sides = set(zip(half, half[1:] + half[:1] if closed else half[1:]))
    side = []
    for fi in old:
        a, b, c = faces[fi]
        opposite = (b, c) if a == v else (c, a) if b == v else (a, b)
        if opposite in sides:
            side.append(fi)
    out = []
    for lab, cb in tables:
        ls = {lab[fi] for fi in side}
        if len(ls) == 1 and -1 not in ls:
            full = {}
            for fi in side:
                for k, x in enumerate(faces[fi]):
                    full[x] = cb[fi][k]
            chart = {x: (float(b[0]), float(b[1])) for x, b in full.items()}
            out.append((ls.pop(), chart, full))
        else:
            out.append((-1, None, None))
    return out


def _cut_hole(half, P, charts):
    """Triangles for a hole, counter-clockwise in the domain and in every chart, or None.

    A chart maps the hole's vertices into the plane of the one input face the
    hole lies in (two barycentric coordinates, an affine chart of that flat
    face): triangles counter-clockwise there too tile the same piece of the
    face in 3D. The domain is not always such a chart (split boundary faces
    bend at their boundary points), so the cut is tried in the domain first
    and then in each chart.
    """
    for coords in [P] + charts:
        tris = _ear_clip(half, coords)
        if tris is None:
            continue
        if all(orient(c[a], c[b], c[d]) > 0 for c in [P] + charts if c is not coords
               for a, b, d in tris):
            return tris
    return None


def _locate(uv, faces, pts):
    """A face of the triangulation (uv, faces) holding each point (the nearest if none)."""
    from scipy.spatial import cKDTree

    centres = uv[faces].mean(axis=1)
    k = min(16, len(faces))
    _, cand = cKDTree(centres).query(pts, k=k)
    cand = np.asarray(cand).reshape(len(pts), k)
    tri = uv[faces[cand]].reshape(-1, 3, 2)  # (K * k, 3, 2)
    b = _bary2(np.repeat(pts, k, axis=0)[:, None, :], tri).reshape(len(pts), k, 3)
    return cand[np.arange(len(pts)), np.argmax(b.min(axis=2), axis=1)]


def _bary2(points, tri):
    """Barycentric coordinates of points (K, m, 2) w.r.t. triangles (K, 3, 2): (K, m, 3)."""
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    e1, e2 = b - a, c - a
    det = e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0]
    d = points - a[:, None, :]
    l1 = (d[..., 0] * e2[:, None, 1] - d[..., 1] * e2[:, None, 0]) / det[:, None]
    l2 = (e1[:, None, 0] * d[..., 1] - e1[:, None, 1] * d[..., 0]) / det[:, None]
    return np.stack([1.0 - l1 - l2, l1, l2], axis=-1)


def remove_vertices(sm, removable, kept_edges, input_faces):
    """Remove the ``removable`` interior vertices of a supermesh.

    Parameters
    ----------
    sm : Supermesh
    removable : (N,) bool
        Interior vertices on at most one kept edge (which must pass
        straight through them: two kept pieces).
    kept_edges : (K, 2) int
        Supermesh edges that must stay (vertex pairs).
    input_faces : ((Fa, 3), (Fb, 3)) int arrays
        The faces of the source and the target, to locate new faces in.

    Returns
    -------
    Supermesh, Removal
        New faces after the old ones that stay; face maps of new faces whose
        side of the hole lay in one input face are exact, the others hold
        the input face under their centroid (and corner barycentric
        coordinates computed in the domain, for attributes only).
    """
    n = len(sm.uv)
    faces0 = sm.faces
    kept_edges = np.asarray(kept_edges, np.int64).reshape(-1, 2)
    kkey = np.minimum(kept_edges[:, 0], kept_edges[:, 1]) * n \
        + np.maximum(kept_edges[:, 0], kept_edges[:, 1])
    near = removable[kept_edges].any(axis=1)
    kept_set = set(kkey[near].tolist())
    local = np.nonzero(removable[faces0].any(axis=1))[0]
    faces = dict(zip(local.tolist(), faces0[local].tolist()))
    lab_s = dict(zip(local.tolist(), sm.source_face[local].tolist()))
    lab_t = dict(zip(local.tolist(), sm.target_face[local].tolist()))
    cb_s = dict(zip(local.tolist(), sm.corner_source_bary[local]))
    cb_t = dict(zip(local.tolist(), sm.corner_target_bary[local]))
    vfaces = {}
    for fi, tri in faces.items():
        for x in tri:
            vfaces.setdefault(x, set()).add(fi)
    ids = np.unique(faces0[local])
    P = dict(zip(ids.tolist(), map(tuple, sm.uv[ids].tolist())))  # only the touched vertices
    next_id = len(faces0)
    dead = []
    chords = []
    removed = np.zeros(n, bool)
    stuck = 0
    for v in np.nonzero(removable)[0].tolist():
        ring = _link(v, vfaces, faces)
        if ring is None:
            stuck += 1
            continue
        through = [x for x in ring if (min(v, x) * n + max(v, x)) in kept_set]
        if len(through) == 0:
            halves = [ring]
        elif len(through) == 2:
            i, j = sorted((ring.index(through[0]), ring.index(through[1])))
            halves = [ring[i:j + 1], ring[j:] + ring[:i + 1]]
        else:
            stuck += 1
            continue
        old = list(vfaces[v])
        new = []
        for half in halves:
            if len(half) < 3:
                continue
            labels = _side_labels(v, half, len(halves) == 1, old, faces,
                                  ((lab_s, cb_s), (lab_t, cb_t)))
            tris = _cut_hole(half, P, [chart for _, chart, _ in labels if chart is not None])
            if tris is None:
                new = None
                break
            new.append((labels, tris))
        if new is None:
            stuck += 1
            continue
        for labels, tris in new:
            for tri in tris:
                fi = next_id
                next_id += 1
                faces[fi] = list(tri)
                for (lab, cb), (value, _, full) in zip(((lab_s, cb_s), (lab_t, cb_t)), labels):
                    lab[fi] = value
                    cb[fi] = None if value < 0 else np.stack([full[x] for x in tri])
                for x in tri:
                    vfaces[x].add(fi)
        for fi in old:
            for x in faces.pop(fi):
                vfaces[x].discard(fi)
            dead.append(fi)
        del vfaces[v]
        if len(through) == 2:
            a, b = through
            kept_set.add(min(a, b) * n + max(a, b))
            chords.append((a, b))
        removed[v] = True
    return _assemble(sm, faces, (lab_s, lab_t), (cb_s, cb_t), dead, removed, stuck,
                     kept_edges, chords, input_faces)


def _assemble(sm, faces, labs, cbs, dead, removed, stuck, kept_edges, chords, input_faces):
    """The new supermesh: the old faces that stay, then the new ones, vertices compacted."""
    n, m0 = len(sm.uv), len(sm.faces)
    stay = np.ones(m0, bool)
    dead = np.array(dead, np.int64)
    stay[dead[dead < m0]] = False
    n_stay = int(stay.sum())
    new_ids = sorted(fi for fi in faces if fi >= m0)
    F_old = np.concatenate([sm.faces[stay],
                            np.array([faces[fi] for fi in new_ids], np.int64).reshape(-1, 3)])
    keep_v = np.nonzero(~removed)[0]
    remap = np.full(n, -1, np.int64)
    remap[keep_v] = np.arange(len(keep_v))
    F = remap[F_old]
    maps = []
    for fmap, cb_old, lab, cb, uv_in, F_in in (
            (sm.source_face, sm.corner_source_bary, labs[0], cbs[0], sm.uv_source, input_faces[0]),
            (sm.target_face, sm.corner_target_bary, labs[1], cbs[1], sm.uv_target, input_faces[1])):
        labels = np.concatenate([fmap[stay], np.array([lab[fi] for fi in new_ids], np.int64)])
        bary = np.concatenate([cb_old[stay], np.zeros((len(new_ids), 3, 3))])
        for k, fi in enumerate(new_ids):
            if cb[fi] is not None:
                bary[n_stay + k] = cb[fi]
        miss = np.nonzero(labels < 0)[0]
        if len(miss):  # the input face under the centroid, coordinates in the domain
            corners = sm.uv[F_old[miss]]
            labels[miss] = fmap[_locate(sm.uv, sm.faces, corners.mean(axis=1))]
            bary[miss] = _bary2(corners, uv_in[np.asarray(F_in)[labels[miss]]])
        maps.append((labels, bary))
    first_crossing = n - sm.n_crossings  # the overlay puts the crossings last
    out = sm._replace(
        uv=sm.uv[keep_v], faces=F, source_face=maps[0][0], target_face=maps[1][0],
        source_points=sm.source_points[keep_v], target_points=sm.target_points[keep_v],
        vertex_source_face=sm.vertex_source_face[keep_v],
        vertex_target_face=sm.vertex_target_face[keep_v],
        vertex_source_bary=sm.vertex_source_bary[keep_v],
        vertex_target_bary=sm.vertex_target_bary[keep_v],
        corner_source_bary=maps[0][1], corner_target_bary=maps[1][1],
        source_vertex=sm.source_vertex[keep_v], target_vertex=sm.target_vertex[keep_v],
        n_crossings=int((keep_v >= first_crossing).sum()))
    ke = remap[np.concatenate([kept_edges, np.array(chords, np.int64).reshape(-1, 2)])]
    ke = ke[(ke >= 0).all(axis=1)]
    return out, Removal(int(removed.sum()), stuck, keep_v, ke)
