"""Curved point insertion on PN triangles (thesis 4.4.1; Vlachos et al. 2001).

A flat input face is replaced, for placing new supermesh vertices only, by
the cubic triangular Bezier patch that its three corners and their vertex
normals define (a *PN triangle*). The patch passes through the corners, is
tangent there to the planes of the normals, and its boundary curves depend
only on the edge's two ends and their normals, so two faces sharing an edge
give a point on that edge the same position: the curved supermesh has no
cracks. Parallel normals give a flat patch (the flat face), so a cube stays
a cube.

>>> import numpy as np
>>> P = np.array([[[0, 0, 0], [1, 0, 0], [0, 1, 0.]]])
>>> up = np.tile([0, 0, 1.0], (1, 3, 1))
>>> pn_points(P, up, np.array([[1 / 3, 1 / 3, 1 / 3]])).round(12).tolist()
[[0.333333333333, 0.333333333333, 0.0]]
"""

import numpy as np

__all__ = ["input_vertex_normals", "pn_control_points", "pn_points"]


def input_vertex_normals(mesh, vertices, faces):
    """The vertex normals of an input mesh.

    A ``trimesh.Trimesh`` gives its own ``vertex_normals`` (those of the file
    when it had them); a ``(V, F)`` pair gets area-weighted normals
    (:func:`mesh3d.normals.reference_vertex_normals`). A vertex whose normal is
    undefined (all its faces flat) gets the normal of its first face, and a
    vertex with no usable normal at all gets zero, which makes the patch
    flat at that corner.
    """
    from .normals import reference_vertex_normals

    n = None
    given = getattr(mesh, "vertex_normals", None)
    if given is not None:
        n = np.array(given, dtype=np.float64)
        if n.shape != vertices.shape or not np.isfinite(n).all():
            n = None
    if n is None:
        n = np.asarray(reference_vertex_normals(vertices, faces, "area"), dtype=np.float64)
    length = np.linalg.norm(n, axis=1)
    bad = ~(length > 0)
    if bad.any():  # a fallback for vertices whose faces cancel out
        fn = np.cross(vertices[faces[:, 1]] - vertices[faces[:, 0]],
                      vertices[faces[:, 2]] - vertices[faces[:, 0]])
        first = np.full(len(vertices), -1, np.int64)
        first[faces[::-1].ravel()] = np.repeat(np.arange(len(faces))[::-1], 3)
        rows = np.nonzero(bad & (first >= 0))[0]
        n[rows] = fn[first[rows]]
        length = np.linalg.norm(n, axis=1)
    with np.errstate(invalid="ignore", divide="ignore"):
        out = n / length[:, None]
    out[~(length > 0)] = 0.0
    return out


def pn_control_points(P, N):
    """The ten control points of the PN triangles of ``K`` faces.

    Parameters
    ----------
    P, N : (K, 3, 3) float64
        Corner positions and unit corner normals.

    Returns
    -------
    dict
        ``{(i, j, k): (K, 3)}`` with ``i + j + k = 3``: the exponents of the
        barycentric coordinates of corners 0, 1, 2.
    """
    P = np.asarray(P, np.float64)
    N = np.asarray(N, np.float64)
    b = {(3, 0, 0): P[:, 0], (0, 3, 0): P[:, 1], (0, 0, 3): P[:, 2]}

    def near(i, j):  # the edge control point next to corner i, towards corner j
        w = np.einsum("kd,kd->k", P[:, j] - P[:, i], N[:, i])
        return (2 * P[:, i] + P[:, j] - w[:, None] * N[:, i]) / 3.0

    for i, j in ((0, 1), (1, 0), (1, 2), (2, 1), (2, 0), (0, 2)):
        key = [0, 0, 0]
        key[i], key[j] = 2, 1
        b[tuple(key)] = near(i, j)
    edges = sum(b[k] for k in b if 2 in k) / 6.0
    centre = P.mean(axis=1)
    b[(1, 1, 1)] = edges + (edges - centre) / 2.0
    return b


def pn_points(P, N, bary):
    """Points on the PN triangles of ``K`` faces at barycentric coordinates.

    Parameters
    ----------
    P, N : (K, 3, 3) float64
        Corner positions and unit corner normals of the face each point is in.
    bary : (K, 3) float64
        Barycentric coordinates of each point in its face.

    Returns
    -------
    (K, 3) float64
        At a corner (bary a unit vector) exactly that corner.
    """
    bary = np.asarray(bary, np.float64)
    b = pn_control_points(P, N)
    out = np.zeros((len(bary), 3))
    for (i, j, k), c in b.items():
        coef = 6.0 / (_fact(i) * _fact(j) * _fact(k))
        out += (coef * bary[:, 0] ** i * bary[:, 1] ** j * bary[:, 2] ** k)[:, None] * c
    corner = (bary == 1.0)  # keep the input vertices bit for bit
    rows, cols = np.nonzero(corner)
    out[rows] = P[rows, cols]
    return out


def _fact(n):
    return (1, 1, 2, 6)[n]
