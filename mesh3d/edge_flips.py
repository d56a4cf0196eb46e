"""Flips of the supermesh's auxiliary edges (thesis 4.4.2).

The global re-triangulation (4.2.3) cuts each cell, the intersection of a
source face and a target face, into a fan; the fan's diagonals are
*auxiliary* edges: they lie on no edge of either input, so flipping one
changes neither shape. An edge is flipped when that raises the smallest
angle of its two triangles, the angles measured in 3D at t = 0 and at t = 1
together (the smaller of the two frames counts), so one frame is not
improved at the other's cost. Edges of the inputs (the two faces on either
side of them differ in a face map) are never flipped.

Both triangles of a flippable edge lie in one source and one target face;
a flip is made only when their quadrilateral is strictly convex in the
parametric domain and in the planes of both input faces (exact orientation
tests on the corners' barycentric coordinates: the cells of split boundary
faces are not convex in the domain's image of the face), so the new
triangles tile the same quadrilateral at t = 0 and t = 1: the tiling stays
exact and the face maps stay as they are.
"""

from typing import NamedTuple

import numpy as np

from .predicates import orient2d

__all__ = ["FlipReport", "flip_auxiliary_edges", "interior_edges", "min_angles"]


class FlipReport(NamedTuple):
    """What :func:`flip_auxiliary_edges` did.

    Attributes
    ----------
    flips : int
        Edges flipped.
    rounds : int
        Passes over the mesh (each flips a set of edges with no face in common).
    auxiliary : int
        Auxiliary edges of the supermesh before flipping.
    """

    flips: int
    rounds: int
    auxiliary: int


def min_angles(points, faces):
    """Smallest interior angle of each triangle, in radians ((F,) float64; 0 if degenerate)."""
    p = points[faces]
    out = np.full(len(faces), np.pi)
    for k in range(3):
        a = p[:, (k + 1) % 3] - p[:, k]
        b = p[:, (k + 2) % 3] - p[:, k]
        cross = np.cross(a, b)
        s = np.linalg.norm(cross, axis=1) if cross.ndim == 2 else np.abs(cross)
        out = np.minimum(out, np.arctan2(s, np.einsum("ij,ij->i", a, b)))
    return out


def interior_edges(faces):
    """Interior edges as face pairs: (f, k_f, g, k_g), edge k of f is faces[f, k] -> [f, k + 1]."""
    n = int(faces.max()) + 1
    u = faces.ravel()
    w = np.roll(faces, -1, axis=1).ravel()
    key = np.minimum(u, w) * n + np.maximum(u, w)
    order = np.argsort(key, kind="stable")
    ks = key[order]
    same = np.nonzero(ks[1:] == ks[:-1])[0]
    h0, h1 = order[same], order[same + 1]
    return h0 // 3, h0 % 3, h1 // 3, h1 % 3


def _convex(u, w, a, b):
    """Is the quadrilateral u, b, w, a (the two triangles (u, w, a), (w, u, b)) strictly
    convex, so that its other diagonal a-b makes two counter-clockwise triangles?"""
    return (orient2d(u, b, a) > 0) & (orient2d(b, w, a) > 0)


def flip_auxiliary_edges(sm, fixed=None, max_rounds=200):
    """Flip auxiliary edges of a supermesh to raise its smallest angles at t = 0 and t = 1.

    Parameters
    ----------
    sm : Supermesh
    fixed : (K, 2) int array, optional
        Further edges (vertex pairs) that must not be flipped. Edges between
        faces with different face maps are never flipped.
    max_rounds : int
        A bound on the passes; each pass flips every improving edge whose
        two faces no other chosen edge uses, best first.

    Returns
    -------
    Supermesh, FlipReport
        The supermesh with new ``faces`` and corner barycentric coordinates
        (the same vertices, face maps and face count).

    Notes
    -----
    A flip is made only when the quadrilateral is strictly convex in the
    parametric domain and in both input faces (exact orientation tests) and the smaller of the two
    triangles' smallest angles, over both frames, grows by more than
    1e-9 rad; each flip raises the sorted vector of those values, so the
    passes end.
    """
    faces = sm.faces.copy()
    csb = sm.corner_source_bary.copy()
    ctb = sm.corner_target_bary.copy()
    fs, ft = sm.source_face, sm.target_face
    P0, P1, uv = sm.source_points, sm.target_points, sm.uv
    n = len(uv)
    fixed_keys = None
    if fixed is not None and len(fixed):
        fx = np.sort(np.asarray(fixed, np.int64), axis=1)
        fixed_keys = np.unique(fx[:, 0] * n + fx[:, 1])
    flips = rounds = 0
    auxiliary = None
    while rounds < max_rounds:
        f, kf, g, kg = interior_edges(faces)
        ok = (fs[f] == fs[g]) & (ft[f] == ft[g])
        u, w = faces[f, kf], faces[f, (kf + 1) % 3]
        if fixed_keys is not None:
            key = np.minimum(u, w) * n + np.maximum(u, w)
            ok &= ~np.isin(key, fixed_keys)
        if auxiliary is None:
            auxiliary = int(ok.sum())
        f, kf, g, kg, u, w = f[ok], kf[ok], g[ok], kg[ok], u[ok], w[ok]
        a = faces[f, (kf + 2) % 3]  # f = (u, w, a)
        b = faces[g, (kg + 2) % 3]  # g = (w, u, b)
        convex = _convex(uv[u], uv[w], uv[a], uv[b])
        for cb in (csb, ctb):  # and in each input face's plane (affine coordinates)
            convex &= _convex(cb[f, kf, :2], cb[f, (kf + 1) % 3, :2],
                              cb[f, (kf + 2) % 3, :2], cb[g, (kg + 2) % 3, :2])
        old = np.minimum.reduce([min_angles(P, faces[f]) for P in (P0, P1)]
                                + [min_angles(P, faces[g]) for P in (P0, P1)])
        t1 = np.stack([u, b, a], axis=1)
        t2 = np.stack([b, w, a], axis=1)
        new = np.minimum.reduce([min_angles(P, t) for P in (P0, P1) for t in (t1, t2)])
        gain = np.where(convex, new - old, -np.inf)
        cand = np.nonzero(gain > 1e-9)[0]
        if not len(cand):
            break
        cand = cand[np.argsort(-gain[cand], kind="stable")]
        used = np.zeros(len(faces), bool)
        pick = []
        for c, ff, gg in zip(cand.tolist(), f[cand].tolist(), g[cand].tolist()):
            if not (used[ff] or used[gg]):
                used[ff] = used[gg] = True
                pick.append(c)
        pick = np.array(pick, np.int64)
        ff, gg = f[pick], g[pick]
        for cb in (csb, ctb):  # each new corner keeps its barycentric coordinates in the cell
            bu = cb[ff, kf[pick]]
            bw = cb[ff, (kf[pick] + 1) % 3]
            ba = cb[ff, (kf[pick] + 2) % 3]
            bb = cb[gg, (kg[pick] + 2) % 3]
            cb[ff] = np.stack([bu, bb, ba], axis=1)
            cb[gg] = np.stack([bb, bw, ba], axis=1)
        faces[ff] = t1[pick]
        faces[gg] = t2[pick]
        flips += len(pick)
        rounds += 1
    out = sm._replace(faces=faces, corner_source_bary=csb, corner_target_bary=ctb)
    return out, FlipReport(flips, rounds, auxiliary or 0)
