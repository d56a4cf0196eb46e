"""Triangle meshes on entry: conversion, checks, boundary loop.

A mesh is a pair of arrays: vertices ``(N, 3) float64`` and faces
``(F, 3) int64`` of vertex indices, counter-clockwise when seen from the
side the face normal points to. :func:`check_mesh` converts ``(V, F)`` pairs
or a ``trimesh.Trimesh`` and checks, in this order: types and shapes, finite
coordinates, indices in range, no degenerate faces (a repeated vertex or zero
area), no duplicate faces, no unused vertices, every edge on one or two
faces, consistent orientation, manifold vertices (one fan of faces around
each). :func:`check_disc` also wants one connected piece with exactly one
boundary loop and Euler characteristic 1: a topological disc, which is what
the parametrisation of chapter 4 takes.

Every failed check raises :class:`~mesh3d.errors.InvalidMeshError` naming
what is wrong and where (face, edge and vertex indices), and what to do.
The caller's arrays are never changed.
"""

from typing import NamedTuple

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from growmorph.tolerance import TINY, tol

from .errors import InvalidMeshError

__all__ = ["DiscMesh", "as_arrays", "boundary_loop", "check_disc", "check_mesh",
           "euler_characteristic", "fan_triangles", "unique_edges"]

_SHOW = 5  # how many offending items a message lists


class DiscMesh(NamedTuple):
    """A checked disc mesh.

    Attributes
    ----------
    vertices : (N, 3) float64
    faces : (F, 3) int64
        Counter-clockwise seen from the normals' side.
    boundary : (B,) int64
        The boundary loop, each vertex once, in the direction that keeps the
        faces on its left (counter-clockwise seen from the normals' side).
    """

    vertices: np.ndarray
    faces: np.ndarray
    boundary: np.ndarray


def _few(items) -> str:
    items = list(items)
    text = ", ".join(str(i) for i in items[:_SHOW])
    return text + (f", ... ({len(items)} in all)" if len(items) > _SHOW else "")


def as_arrays(mesh, faces=None):
    """Convert a mesh to fresh ``(V, F)`` arrays and check types, shapes and values.

    Parameters
    ----------
    mesh : trimesh.Trimesh or (V, F) pair or (N, 3) array-like
        A ``trimesh.Trimesh``, a pair ``(vertices, faces)``, or the vertices
        when ``faces`` is given. Vertices may be ``(N, 2)``; they get z = 0.
    faces : (F, 3) array-like of int, optional

    Returns
    -------
    vertices : (N, 3) float64
    faces : (F, 3) int64

    Examples
    --------
    >>> V, F = as_arrays([[0, 0], [1, 0], [0, 1]], [[0, 1, 2]])
    >>> V.shape, F.dtype.name
    ((3, 3), 'int64')
    """
    if faces is None:
        if hasattr(mesh, "vertices") and hasattr(mesh, "faces"):  # trimesh.Trimesh and alikes
            mesh, faces = mesh.vertices, mesh.faces
        elif isinstance(mesh, (tuple, list)) and len(mesh) == 2:
            mesh, faces = mesh
        else:
            raise InvalidMeshError(
                "expected a trimesh.Trimesh or a (vertices, faces) pair, "
                f"got {type(mesh).__name__}")
    try:
        V = np.array(mesh, dtype=np.float64)
    except (TypeError, ValueError) as err:
        raise InvalidMeshError(f"vertices: expected an (N, 3) array of numbers ({err})") from err
    if V.ndim != 2 or V.shape[1] not in (2, 3):
        raise InvalidMeshError(f"vertices: expected shape (N, 3) or (N, 2), got {V.shape}")
    if len(V) < 3:
        raise InvalidMeshError(f"vertices: expected at least 3, got {len(V)}")
    bad = np.nonzero(~np.isfinite(V).all(axis=1))[0]
    if len(bad):
        raise InvalidMeshError(f"vertices: non-finite coordinates at vertex {_few(bad)}")
    if V.shape[1] == 2:
        V = np.column_stack([V, np.zeros(len(V))])
    F = np.asarray(faces)
    if F.ndim != 2:
        raise InvalidMeshError(f"faces: expected shape (F, 3), got {F.shape}")
    if F.shape[1] != 3:
        raise InvalidMeshError(f"faces: expected triangles, shape (F, 3), got {F.shape}; "
                               "triangulate polygons first (e.g. trimesh.load triangulates)")
    if len(F) == 0:
        raise InvalidMeshError("faces: expected at least one face, got none")
    if not np.issubdtype(F.dtype, np.integer):
        try:
            Ff = F.astype(np.float64)
        except (TypeError, ValueError) as err:
            raise InvalidMeshError(
                f"faces: expected integer vertex indices, got {F.dtype}") from err
        if not (np.isfinite(Ff).all() and (Ff == np.round(Ff)).all()):
            raise InvalidMeshError(f"faces: expected integer vertex indices, got {F.dtype} values")
        F = Ff
    F = np.array(F, dtype=np.int64)
    bad = np.nonzero(((F < 0) | (F >= len(V))).any(axis=1))[0]
    if len(bad):
        raise InvalidMeshError(f"faces: vertex index out of range 0..{len(V) - 1} in face "
                               f"{_few(bad)} (first: {F[bad[0]].tolist()})")
    return V, F


def unique_edges(faces):
    """Undirected edges of a face array.

    Parameters
    ----------
    faces : (F, 3) int64

    Returns
    -------
    edges : (E, 2) int64
        Sorted pairs ``(u, w)``, ``u < w``, each once.
    edge_of_halfedge : (F, 3) int64
        Index into ``edges`` of face ``f``'s edge from corner ``k`` to ``k + 1``.

    Examples
    --------
    >>> e, h = unique_edges(np.array([[0, 1, 2], [2, 1, 3]]))
    >>> e.tolist(), h.tolist()
    ([[0, 1], [0, 2], [1, 2], [1, 3], [2, 3]], [[0, 2, 1], [2, 3, 4]])
    """
    faces = np.asarray(faces, dtype=np.int64)
    he = np.sort(np.stack([faces, np.roll(faces, -1, axis=1)], axis=2).reshape(-1, 2), axis=1)
    n = int(he.max()) + 1 if len(he) else 1
    if n < 3_000_000_000:  # one int64 key per edge: much faster than unique rows
        key, inv = np.unique(he[:, 0] * n + he[:, 1], return_inverse=True)
        edges = np.column_stack([key // n, key % n])
    else:
        edges, inv = np.unique(he, axis=0, return_inverse=True)
    return edges, inv.reshape(faces.shape)


def fan_triangles(face, inserted, centre):
    """The triangles that replace ``face`` once vertices are inserted on its edges.

    ``inserted[(u, w)]`` lists the new vertices on the directed edge ``u -> w``
    in order from ``u``. With one split edge the face becomes a fan from the
    opposite corner; with two or three, a fan around ``centre``, the id of a
    new vertex inside the face (its centroid) that the caller makes. Both keep
    the face's orientation. Returns the triangles and whether ``centre`` is used.
    """
    f = list(face)
    split = [c for c in range(3) if (f[c], f[(c + 1) % 3]) in inserted]
    if len(split) == 1:
        c = split[0]
        ring = [f[c]] + list(inserted[(f[c], f[(c + 1) % 3])]) + [f[(c + 1) % 3]]
        apex = f[(c + 2) % 3]
        return [(ring[i], ring[i + 1], apex) for i in range(len(ring) - 1)], False
    ring = []
    for c in range(3):
        ring.append(f[c])
        ring += inserted.get((f[c], f[(c + 1) % 3]), [])
    return [(ring[i], ring[(i + 1) % len(ring)], centre) for i in range(len(ring))], True


def euler_characteristic(faces, n_vertices=None) -> int:
    """``V - E + F`` of a face array (``V``: vertices used, or ``n_vertices``).

    Examples
    --------
    >>> euler_characteristic(np.array([[0, 1, 2], [2, 1, 3]]))
    1
    """
    faces = np.asarray(faces, dtype=np.int64)
    nv = len(np.unique(faces)) if n_vertices is None else int(n_vertices)
    return nv - len(unique_edges(faces)[0]) + len(faces)


def _boundary_halfedges(faces):
    """(H, 2) directed edges of faces whose reverse is no face's edge."""
    he = np.stack([faces, np.roll(faces, -1, axis=1)], axis=2).reshape(-1, 2)
    n = int(faces.max()) + 1
    key = he[:, 0] * n + he[:, 1]
    rkey = he[:, 1] * n + he[:, 0]
    return he[~np.isin(rkey, key)]


def boundary_loop(faces) -> np.ndarray:
    """The boundary loop of a disc's faces, faces on its left.

    Parameters
    ----------
    faces : (F, 3) int64
        Consistently oriented, manifold, one boundary loop (see :func:`check_disc`).

    Returns
    -------
    (B,) int64
        Boundary vertices in order, starting at the smallest index.

    Examples
    --------
    >>> boundary_loop(np.array([[0, 1, 2], [2, 1, 3]])).tolist()
    [0, 1, 3, 2]
    """
    faces = np.asarray(faces, dtype=np.int64)
    bh = _boundary_halfedges(faces)
    if len(bh) == 0:
        raise InvalidMeshError("mesh: expected a disc, got a closed surface (no boundary edges); "
                               "cut it open, e.g. take the faces within a geodesic ball")
    nxt = dict(zip(bh[:, 0].tolist(), bh[:, 1].tolist()))
    if len(nxt) != len(bh):
        raise InvalidMeshError("mesh: a vertex starts two boundary edges (non-manifold vertex)")
    start = int(bh[:, 0].min())
    loop = [start]
    v = nxt[start]
    while v != start:
        loop.append(v)
        if len(loop) > len(bh):
            raise InvalidMeshError("mesh: the boundary edges do not close into a loop")
        v = nxt[v]
    if len(loop) != len(bh):
        raise InvalidMeshError(
            f"mesh: expected one boundary loop (a disc), got {_count_loops(nxt)} loops of "
            f"{len(bh)} boundary edges in all; the loop through vertex {start} has {len(loop)}; "
            "fill the holes or cut the mesh to a disc")
    return np.array(loop, dtype=np.int64)


def _count_loops(nxt: dict) -> int:
    seen, loops = set(), 0
    for s in nxt:
        if s in seen:
            continue
        loops += 1
        v = s
        while v not in seen:
            seen.add(v)
            v = nxt[v]
    return loops


def _check_orientation(faces, edges, eoh):
    """Raise unless every interior edge is traversed once in each direction."""
    he = np.stack([faces, np.roll(faces, -1, axis=1)], axis=2).reshape(-1, 2)
    forward = (he[:, 0] < he[:, 1]).astype(np.int64)
    e = eoh.ravel()
    nfwd = np.bincount(e, weights=forward, minlength=len(edges))
    nall = np.bincount(e, minlength=len(edges))
    bad = np.nonzero((nall == 2) & (nfwd != 1))[0]
    if not len(bad):
        return
    # Orientable after all? Two-colour the faces: across a consistent edge the
    # faces keep their orientation, across an inconsistent one one of them flips.
    order = np.argsort(e, kind="stable")
    es = e[order]
    first = np.searchsorted(es, np.arange(len(edges)))
    pairs = first[nall == 2]
    f0, f1 = order[pairs] // 3, order[pairs + 1] // 3
    flip = (nfwd[nall == 2] != 1).astype(np.int64)
    nf = len(faces)
    adj = [[] for _ in range(nf)]
    for a, b, s in zip(f0.tolist(), f1.tolist(), flip.tolist()):
        adj[a].append((b, s))
        adj[b].append((a, s))
    colour = [-1] * nf
    orientable = True
    for root in range(nf):
        if colour[root] >= 0:
            continue
        colour[root] = 0
        stack = [root]
        while stack and orientable:
            a = stack.pop()
            for b, s in adj[a]:
                want = colour[a] ^ s
                if colour[b] < 0:
                    colour[b] = want
                    stack.append(b)
                elif colour[b] != want:
                    orientable = False
                    break
    k = bad[0]
    where = np.nonzero(e == k)[0] // 3
    edge = edges[k].tolist()
    if not orientable:
        raise InvalidMeshError(
            f"mesh: not orientable (a Moebius-like band): no choice of face orientations is "
            f"consistent; e.g. faces {where.tolist()} traverse edge {edge} in the same direction")
    raise InvalidMeshError(
        f"mesh: faces are not consistently oriented: faces {where.tolist()} traverse edge {edge} "
        f"in the same direction ({len(bad)} such edges); the mesh is orientable, so flip the "
        "faces of one side (e.g. trimesh.repair.fix_winding)")


def _check_vertex_fans(faces, edges, eoh, n_vertices):
    """Raise unless the faces around each vertex form one fan (no bow-ties)."""
    nf = len(faces)
    corner = np.arange(3 * nf).reshape(nf, 3)
    e = eoh.ravel()
    order = np.argsort(e, kind="stable")
    es = e[order]
    same = np.nonzero(es[1:] == es[:-1])[0]  # consecutive half-edges of one interior edge
    h0, h1 = order[same], order[same + 1]  # flat half-edge ids f*3 + k (edge from corner k)
    f0, k0 = h0 // 3, h0 % 3
    f1, k1 = h1 // 3, h1 % 3
    # half-edge (f0: u -> w) and (f1: w -> u): corner k0 of f0 is u, corner k1+1 of f1 is u
    u_a, u_b = corner[f0, k0], corner[f1, (k1 + 1) % 3]
    w_a, w_b = corner[f0, (k0 + 1) % 3], corner[f1, k1]
    rows = np.concatenate([u_a, w_a])
    cols = np.concatenate([u_b, w_b])
    g = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(3 * nf, 3 * nf))
    _, label = connected_components(g, directed=False)
    vert = faces.ravel()
    pairs = np.unique(vert * (3 * nf) + label)  # (vertex, fan) pairs, one int64 each
    fans = np.bincount(pairs // (3 * nf), minlength=n_vertices)
    bad = np.nonzero(fans > 1)[0]
    if len(bad):
        raise InvalidMeshError(
            f"mesh: non-manifold vertex {_few(bad)}: the faces around it form "
            f"{int(fans[bad[0]])} separate fans (pieces touching at a point); split the vertex")


def check_mesh(mesh, faces=None):
    """Convert and check a triangle mesh: manifold and consistently oriented.

    Parameters
    ----------
    mesh : trimesh.Trimesh or (V, F) pair or (N, 3) array-like
    faces : (F, 3) array-like of int, optional

    Returns
    -------
    vertices : (N, 3) float64
    faces : (F, 3) int64

    Raises
    ------
    InvalidMeshError
        Naming the first failed check and where it fails.

    Examples
    --------
    >>> V, F = check_mesh([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 2]])
    >>> check_mesh([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [[0, 1, 2]])
    Traceback (most recent call last):
    ...
    mesh3d.errors.InvalidMeshError: faces: zero area at face 0 ...
    """
    V, F = as_arrays(mesh, faces)
    rep = np.nonzero((F[:, 0] == F[:, 1]) | (F[:, 1] == F[:, 2]) | (F[:, 2] == F[:, 0]))[0]
    if len(rep):
        raise InvalidMeshError(f"faces: degenerate (a vertex repeated) at face {_few(rep)} "
                               f"(first: {F[rep[0]].tolist()}); remove these faces")
    size = max(float(np.linalg.norm(V.max(axis=0) - V.min(axis=0))), TINY)
    tri = V[F]
    area = 0.5 * np.linalg.norm(np.cross(tri[:, 1] - tri[:, 0], tri[:, 2] - tri[:, 0]), axis=1)
    flat = np.nonzero(area <= tol.area * size * size)[0]
    if len(flat):
        raise InvalidMeshError(
            f"faces: zero area at face {_few(flat)} (first: vertices {F[flat[0]].tolist()}, "
            f"area {area[flat[0]]:.3g}, mesh size {size:.3g}); remove or merge them")
    key = np.sort(F, axis=1)
    n = len(V)
    if n < 2_000_000:  # one int64 key per face
        _, first, counts = np.unique((key[:, 0] * n + key[:, 1]) * n + key[:, 2],
                                     return_index=True, return_counts=True)
    else:
        _, first, counts = np.unique(key, axis=0, return_index=True, return_counts=True)
    if (counts > 1).any():
        k = key[first[counts > 1][0]]
        dup = np.nonzero((key == k).all(axis=1))[0]
        raise InvalidMeshError(f"faces: duplicate faces {dup.tolist()} on vertices {k.tolist()} "
                               f"({int((counts > 1).sum())} such groups); keep one of each")
    unused = np.setdiff1d(np.arange(len(V)), F.ravel())
    if len(unused):
        raise InvalidMeshError(f"vertices: not used by any face: vertex {_few(unused)}; "
                               "remove them (trimesh: mesh.remove_unreferenced_vertices())")
    edges, eoh = unique_edges(F)
    nall = np.bincount(eoh.ravel(), minlength=len(edges))
    over = np.nonzero(nall > 2)[0]
    if len(over):
        k = over[0]
        on = np.nonzero((eoh == k).any(axis=1))[0]
        raise InvalidMeshError(
            f"mesh: non-manifold edge {edges[k].tolist()} is shared by {int(nall[k])} faces "
            f"{on.tolist()} ({len(over)} such edges); a surface has at most two faces per edge")
    _check_orientation(F, edges, eoh)
    _check_vertex_fans(F, edges, eoh, len(V))
    return V, F


def check_disc(mesh, faces=None) -> DiscMesh:
    """Convert and check a mesh that must be a topological disc.

    On top of :func:`check_mesh`: one connected piece, exactly one boundary
    loop and Euler characteristic ``V - E + F = 1``.

    Parameters
    ----------
    mesh : trimesh.Trimesh or (V, F) pair or (N, 3) array-like
    faces : (F, 3) array-like of int, optional

    Returns
    -------
    DiscMesh
        ``vertices (N, 3)``, ``faces (F, 3)``, ``boundary (B,)``.

    Examples
    --------
    >>> d = check_disc([[0, 0], [1, 0], [0, 1], [1, 1]], [[0, 1, 2], [2, 1, 3]])
    >>> d.boundary.tolist()
    [0, 1, 3, 2]
    """
    V, F = check_mesh(mesh, faces)
    edges, _ = unique_edges(F)
    g = coo_matrix((np.ones(len(edges)), (edges[:, 0], edges[:, 1])), shape=(len(V), len(V)))
    n_parts, label = connected_components(g, directed=False)
    if n_parts > 1:
        sizes = np.bincount(label)
        raise InvalidMeshError(
            f"mesh: expected one connected piece (a disc), got {n_parts} pieces of "
            f"{_few(sizes.tolist())} vertices; keep one (trimesh: mesh.split())")
    loop = boundary_loop(F)
    chi = len(V) - len(edges) + len(F)
    if chi != 1:
        genus = (1 - chi) // 2
        raise InvalidMeshError(
            f"mesh: expected a disc (Euler characteristic V - E + F = 1), got {chi} with one "
            f"boundary loop: a surface of genus {genus} with a hole; cut it to a disc")
    return DiscMesh(V, F, loop)
