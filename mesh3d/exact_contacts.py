"""Rounding-close contacts of two group meshes made exact before their overlay.

:func:`mesh3d.multi_merge.merge` overlays two groups of inputs in one
parameter domain. A group's crossing vertices lie on its inputs' edges only
up to rounding, yet the same segment can be in both groups: an edge between
two boundary points of an input that comes again (or of two inputs with one
boundary), cut into pieces in one group, whole or cut elsewhere in the
other. The exact overlay would see the rounding (crossings 1e-17 from a
vertex, flat or flipped faces). So vertices of the second group within
``SNAP_UV`` (1e-12) of a vertex of the first move onto it, and each group's
edges are split at the other's vertices within ``SNAP_UV`` of them: the
vertex joins the edge at its exact place in the domain, and on every input
at its fraction of the edge. The split faces are fans, as at the boundary:
their fan edges are no input edges and may cross the other group's, a few
faces more than needed.
"""

import numpy as np

from .errors import OverlayError
from .mesh import fan_triangles, unique_edges
from .overlay import SNAP_UV, _bary_in, _snap_vertices
from .parametrization import flipped_faces

__all__ = ["made_exact", "points_near_edges", "split_at_points"]


def points_near_edges(uv, faces, pts):
    """Points of ``pts`` within SNAP_UV of the inside of an edge of (uv, faces).

    Candidates share a cell of a uniform grid with the edge's box grown by
    SNAP_UV (floor of a monotonic map: a point in the box is in one of its
    cells); a candidate is near when its distance from the edge's line is at
    most SNAP_UV, its projection falls inside the edge, and it is farther
    than SNAP_UV from both ends (a point at an end is the vertices' business,
    :func:`mesh3d.overlay._snap_vertices`). Points at a vertex of (uv, faces)
    bit for bit are left out.

    Returns
    -------
    edges, edge_of_halfedge
        :func:`mesh3d.mesh.unique_edges` of ``faces``.
    e, p, t : (K,) int64, int64, float64
        Edge rows, point rows and the fraction of each point along ``u -> w`` (``u < w``).
    """
    edges, eoh = unique_edges(faces)
    empty = np.empty(0, np.int64)
    if not len(pts) or not len(edges):
        return edges, eoh, empty, empty, np.empty(0)
    p0, p1 = uv[edges[:, 0]], uv[edges[:, 1]]
    lo = np.minimum(uv.min(axis=0), pts.min(axis=0))
    hi = np.maximum(uv.max(axis=0), pts.max(axis=0))
    g = max(1, int(np.sqrt(len(edges) / 2)))
    scale = g / np.maximum(hi - lo, 1e-300)
    c0 = np.clip(np.floor((np.minimum(p0, p1) - SNAP_UV - lo) * scale), 0, g - 1).astype(np.int64)
    c1 = np.clip(np.floor((np.maximum(p0, p1) + SNAP_UV - lo) * scale), 0, g - 1).astype(np.int64)
    nx, ny = c1[:, 0] - c0[:, 0] + 1, c1[:, 1] - c0[:, 1] + 1
    cnt = nx * ny
    edge = np.repeat(np.arange(len(edges)), cnt)
    k = np.arange(cnt.sum()) - np.repeat(np.cumsum(cnt) - cnt, cnt)
    cell = (c0[edge, 0] + k % nx[edge]) * g + c0[edge, 1] + k // nx[edge]
    pc = np.clip(np.floor((pts - lo) * scale), 0, g - 1).astype(np.int64)
    pkey = pc[:, 0] * g + pc[:, 1]
    by = np.argsort(pkey, kind="stable")
    per_cell = np.bincount(pkey, minlength=g * g)
    first = (np.cumsum(per_cell) - per_cell)[cell]
    num = per_cell[cell]
    rows = np.repeat(np.arange(len(cell)), num)
    k = np.arange(num.sum()) - np.repeat(np.cumsum(num) - num, num)
    e, p = edge[rows], by[first[rows] + k]
    # the distance from the line first, on every candidate; the rest on the few near it
    d = p1 - p0
    length = np.sqrt(np.einsum("ij,ij->i", d, d))
    de, r = d[e], pts[p] - p0[e]
    on_line = np.abs(de[:, 0] * r[:, 1] - de[:, 1] * r[:, 0]) <= SNAP_UV * length[e]
    e, p, de, r = e[on_line], p[on_line], de[on_line], r[on_line]
    t = np.einsum("ij,ij->i", r, de) / length[e] ** 2
    to_ends = np.minimum(np.linalg.norm(r, axis=1), np.linalg.norm(pts[p] - p1[e], axis=1))
    inside = (to_ends > SNAP_UV) & (t > 0) & (t < 1)
    e, p, t = e[inside], p[inside], t[inside]
    if len(p):  # a point that is a vertex already needs no split
        new = ~np.isin(pts[p, 0] + 1j * pts[p, 1], uv[:, 0] + 1j * uv[:, 1])
        e, p, t = e[new], p[new], t[new]
    return edges, eoh, e, p, t


def split_at_points(V2, uv2, F2, origin, ci, cw, F, pts, near):
    """Split the edges of a split group mesh at the other group's points near them.

    ``near``: :func:`points_near_edges` of (uv2, F2) and ``pts``. Each
    point becomes a vertex of this mesh at its exact coordinates in the
    domain, and on every frame at its fraction ``t`` of the edge it is near
    (so it lies on the edge on every input); a face with one split edge
    becomes a fan from the opposite corner, a face with two or three a fan
    around its centroid (as the boundary split does). ``ci, cw``: each
    vertex as a combination of the corners of its input face ``F[origin]``.
    Returns the same six arrays, grown.
    """
    edges, eoh, e, p, t = near
    if not len(e):
        return V2, uv2, F2, origin, ci, cw
    n = len(V2)
    order = np.lexsort((t, e))
    e, p, t = e[order], p[order], t[order]
    u, w = edges[e, 0], edges[e, 1]
    new_uv = [pts[p]]
    new_V = [(1 - t)[:, None] * V2[u] + t[:, None] * V2[w]]
    # a face beside each split edge names the input face whose corners combine the new point;
    # on an input edge the far corners have weight 0 exactly, so either face beside it will do
    is_split = np.zeros(len(edges), bool)
    is_split[e] = True
    side = np.empty(len(edges), np.int64)
    side[eoh.ravel()] = np.repeat(np.arange(len(F2)), 3)
    corners = F[origin[side[e]]]
    bu = _bary_in(ci[u], cw[u], corners)
    bw = _bary_in(ci[w], cw[w], corners)
    new_ci, new_cw = [corners], [(1 - t)[:, None] * bu + t[:, None] * bw]
    chain = {}  # (u, w) directed -> new vertex ids in order from u to w
    for k, (a, b) in enumerate(zip(u.tolist(), w.tolist())):
        chain.setdefault((a, b), []).append(n + k)
    for (a, b), c in list(chain.items()):
        chain[(b, a)] = c[::-1]
    F_out, orig_out = F2.tolist(), origin.tolist()
    nxt = n + len(e)
    for fi in np.nonzero(is_split[eoh].any(axis=1))[0].tolist():
        f = F_out[fi]
        tris, centred = fan_triangles(f, chain, nxt)
        if centred:
            nxt += 1
            new_uv.append(uv2[f].mean(axis=0)[None])
            new_V.append(V2[f].mean(axis=0)[None])
            cf = np.repeat(F[origin[fi]][None], 3, axis=0)
            new_ci.append(cf[:1])
            new_cw.append(_bary_in(ci[f], cw[f], cf).mean(axis=0)[None])
        F_out[fi] = tris[0]
        F_out += tris[1:]
        orig_out += [orig_out[fi]] * (len(tris) - 1)
    uv_out = np.concatenate([uv2] + new_uv)
    F_out = np.array(F_out, np.int64)
    if len(flipped_faces(uv_out, F_out)):
        raise OverlayError("merge: splitting edges at the other group's vertices flipped a face "
                           "(internal error)")
    return (np.concatenate([V2] + new_V), uv_out, F_out, np.array(orig_out, np.int64),
            np.concatenate([ci] + new_ci), np.concatenate([cw] + new_cw))


def made_exact(A, B):
    """Make the rounding-close contacts of two split group meshes exact.

    ``A``, ``B``: (V2, uv2, F2, origin, ci, cw, F) each. B vertices within
    SNAP_UV of an A vertex move onto it; then each mesh's edges are split at
    the other's vertices within SNAP_UV of them (:func:`split_at_points`),
    until neither has such a vertex (a fan edge of a split can run along a
    subdivided edge of the other mesh; each round adds vertices of the other
    mesh, so the rounds end).
    """
    A, B = list(A), list(B)
    B[1] = _snap_vertices(A[1], B[1], B[2])
    for _ in range(len(A[1]) + len(B[1]) + 1):
        near_a = points_near_edges(A[1], A[2], B[1])
        near_b = points_near_edges(B[1], B[2], A[1])
        if not len(near_a[2]) and not len(near_b[2]):
            return A[:6], B[:6]
        uv_a = A[1]  # B's splits are at A's vertices of this round
        A[:6] = split_at_points(*A, B[1], near_a)
        B[:6] = split_at_points(*B, uv_a, near_b)
    raise OverlayError("merge: splitting edges at close vertices did not end (internal error)")
