"""The arrangement's vertex ids and half-edges in one compiled pass (see :mod:`.arrangement`).

GEOS gives the faces of the noded outlines as rings of coordinates, each
closed by a copy of its first vertex. :func:`face_cycles` turns them into
the integer form the decomposition works on:

- vertex ids: the distinct coordinates sorted by x, then y; a vertex's
  coordinates are those of its first appearance (rings in GEOS's order).
  These are the ids numpy's ``unique`` gave to the coordinates as complex
  numbers ``x + iy`` (a stable sort; ``0.0`` and ``-0.0`` are one value);
- one half-edge per position of a ring: from the vertex there to the next
  one of its ring; its face; and the face of its twin, the half-edge
  ``v -> u`` of ``u -> v`` (-1 when no face has it). Should two faces have
  the same half-edge (never for GEOS's valid faces), the later face is
  the twin's face, as a dictionary filled face by face would keep it, and
  ``repeated`` says so.

Per call a few thousand integer steps; as numpy calls and a Python
dictionary of half-edges this was most of the arrangement's own time.
Functions are written plain and compiled at import by
:func:`growmorph._jit.kernel` (``NUMBA_DISABLE_JIT=1`` runs them as Python).
"""

import numpy as np

from ._counting_sort import bucket_order_compiled
from ._jit import kernel

__all__ = ["face_cycles_compiled"]


def face_cycles(coords, sizes, n_holes):
    """Vertex ids, rings and half-edges of the faces GEOS gave.

    Parameters
    ----------
    coords : (C, 2) float64
        Every ring's coordinates, rings one after the other, each closed.
    sizes : (R,) int64
        Coordinates per ring, closing one included.
    n_holes : (F,) int64
        Holes per face: face ``f`` is its shell, then its holes, in ring order.

    Returns
    -------
    points : (V, 2) float64
    ids : (H,) int64
        The rings' vertex ids without their closing vertices.
    ring_start : (R + 1,) int64
        Ring ``r`` is ``ids[ring_start[r]:ring_start[r + 1]]``.
    face_start : (F + 1,) int64
        Face ``f`` is rings ``face_start[f]`` to ``face_start[f + 1]``.
    head, face, twin_face : (H,) int64
        Per half-edge (one per position of ``ids``): the next vertex id of
        its ring, its face, and the face of its twin (-1: none).
    repeated : bool
        Some half-edge belongs to two faces.
    """
    n_rings = sizes.shape[0]
    n_faces = n_holes.shape[0]
    ring_start = np.zeros(n_rings + 1, np.int64)
    for r in range(n_rings):
        ring_start[r + 1] = ring_start[r] + sizes[r] - 1
    n_half = ring_start[n_rings]
    kept = np.empty((n_half, 2), np.float64)
    src = 0
    for r in range(n_rings):
        for k in range(sizes[r] - 1):
            kept[ring_start[r] + k, 0] = coords[src + k, 0]
            kept[ring_start[r] + k, 1] = coords[src + k, 1]
        src += sizes[r]
    # stable sort by x, then y: equal points keep their order, the first is the id's point
    by_y = np.argsort(kept[:, 1], kind="mergesort")
    xs = np.empty(n_half, np.float64)
    for i in range(n_half):
        xs[i] = kept[by_y[i], 0]
    by_x = np.argsort(xs, kind="mergesort")
    ids = np.empty(n_half, np.int64)
    first = np.empty(n_half, np.int64)
    n_points = 0
    for i in range(n_half):
        h = by_y[by_x[i]]
        if i == 0 or not (kept[h, 0] == kept[first[n_points - 1], 0]
                          and kept[h, 1] == kept[first[n_points - 1], 1]):
            first[n_points] = h
            n_points += 1
        ids[h] = n_points - 1
    points = np.empty((n_points, 2), np.float64)
    for v in range(n_points):
        points[v, 0] = kept[first[v], 0]
        points[v, 1] = kept[first[v], 1]
    face_start = np.zeros(n_faces + 1, np.int64)
    for f in range(n_faces):
        face_start[f + 1] = face_start[f] + 1 + n_holes[f]
    head = np.empty(n_half, np.int64)
    face = np.empty(n_half, np.int64)
    for f in range(n_faces):
        for r in range(face_start[f], face_start[f + 1]):
            lo, hi = ring_start[r], ring_start[r + 1]
            for h in range(lo, hi):
                head[h] = ids[h + 1] if h + 1 < hi else ids[lo]
                face[h] = f
    # half-edges by tail vertex, in ring order
    out_start, out = bucket_order_compiled(ids, n_points)
    twin_face = np.full(n_half, -1, np.int64)
    repeated = False
    for h in range(n_half):
        u, v = ids[h], head[h]
        for k in range(out_start[v], out_start[v + 1]):
            g = out[k]
            if head[g] == u:
                twin_face[h] = face[g]  # the last one found: the later face
        for k in range(out_start[u], out_start[u + 1]):
            g = out[k]
            if g != h and head[g] == v:
                repeated = True
    return points, ids, ring_start, face_start, head, face, twin_face, repeated


face_cycles_compiled = kernel(face_cycles)
