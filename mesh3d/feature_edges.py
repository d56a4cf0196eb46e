"""Adaptive insertion of feature edges (thesis 4.4.3).

An input edge is a *feature* edge when the dihedral angle of its two faces
(the angle between their normals; 0 for coplanar faces) exceeds a
threshold; the others are *auxiliary*: they keep the mesh triangular but
carry little of its shape. Only feature edges need to be in the supermesh.

The supermesh is built exactly first (:func:`mesh3d.overlay.supermesh`) and
then the vertices that only auxiliary edges need are removed, each hole
re-triangulated in the parametric domain:

- a crossing of an auxiliary edge with any edge, an input vertex none of
  whose edges is a kept feature edge, and the centroids of split boundary
  faces go;
- input vertices on kept edges, crossings of two kept edges and the
  boundary stay.

A removed vertex that lies on a kept edge (a crossing of a kept and an
auxiliary edge, a vertex on a kept edge of the other mesh) has its hole cut
by the chord along that edge first, so kept edges stay edges. Every test
is an exact orientation test on the domain's coordinates; a hole that
cannot be cut into counter-clockwise triangles keeps its vertex. The face
count of a disc triangulation is ``2 n_interior + n_boundary - 2``, so the
faces saved are twice the interior vertices removed.

With ``approximate='target'`` (the thesis: target feature edges inserted
into the whole source) every source edge is kept, so each face still lies
in one source face and t = 0 is exact; the faces only approximate the
target, whose auxiliary edges they cross. With ``'both'`` the threshold
applies to both inputs and both ends are approximations.
"""

from typing import NamedTuple

import numpy as np

from growmorph.errors import InvalidOptionError, check_choice

from .edge_flips import interior_edges
from .vertex_removal import remove_vertices

__all__ = ["APPROXIMATE", "AdaptiveReport", "dihedral_angles", "drop_artificial_vertices",
           "keep_feature_edges"]

APPROXIMATE = ("target", "both")


class AdaptiveReport(NamedTuple):
    """What :func:`keep_feature_edges` did.

    Attributes
    ----------
    removed : int
        Supermesh vertices removed.
    kept_vertices : int
        Removable vertices kept because their hole could not be cut.
    feature_source, feature_target : int
        Supermesh edges on kept source (target) edges.
    fixed : (K, 2) int64
        The supermesh edges on kept input edges, as vertex pairs of the new
        supermesh (edge flips must leave them).
    vertices : (N,) int64
        For each vertex of the new supermesh, its index in the exact one.
    """

    removed: int
    kept_vertices: int
    feature_source: int
    feature_target: int
    fixed: np.ndarray
    vertices: np.ndarray


def _unit_normals(V, F):
    n = np.cross(V[F[:, 1]] - V[F[:, 0]], V[F[:, 2]] - V[F[:, 0]])
    return n / np.linalg.norm(n, axis=1)[:, None]


def dihedral_angles(N, f, g):
    """Angles in degrees between the unit normals ``N[f]`` and ``N[g]`` (0: coplanar)."""
    c = np.einsum("ij,ij->i", N[f], N[g])
    s = np.linalg.norm(np.cross(N[f], N[g]), axis=1)
    return np.degrees(np.arctan2(s, c))


def _edge_faces(faces):
    """Interior edges: vertex pairs (u, w) and the faces on their two sides."""
    f, kf, g, _ = interior_edges(faces)
    return faces[f, kf], faces[f, (kf + 1) % 3], f, g


def _classify(sm, kept_a, kept_b, u, w):
    """Removable vertices (interior, needed by no kept edge) and the kept edges."""
    n = len(sm.uv)
    ka = np.bincount(np.concatenate([u[kept_a], w[kept_a]]), minlength=n)
    kb = np.bincount(np.concatenate([u[kept_b], w[kept_b]]), minlength=n)
    hu = sm.faces.ravel()
    hw = np.roll(sm.faces, -1, axis=1).ravel()
    _, inv, count = np.unique(np.minimum(hu, hw) * n + np.maximum(hu, hw), return_inverse=True,
                              return_counts=True)
    boundary = np.zeros(n, bool)
    boundary[hu[count[inv] == 1]] = True
    needed = boundary | ((ka > 0) & (kb > 0)) | ((sm.source_vertex >= 0) & (ka > 0)) \
        | ((sm.target_vertex >= 0) & (kb > 0))
    kept = kept_a | kept_b
    return ~needed, np.column_stack([u[kept], w[kept]])


def keep_feature_edges(sm, source, target, feature_angle, approximate="target"):
    """Remove from a supermesh the vertices that only auxiliary input edges need.

    Parameters
    ----------
    sm : Supermesh
        The exact supermesh of ``source`` and ``target``.
    source, target : (V, F) pair
        The input arrays (``mesh3d.mesh.as_arrays``).
    feature_angle : float
        Degrees; input edges whose dihedral angle is larger are kept exactly.
    approximate : {'target', 'both'}
        Whose auxiliary edges may go: the target's only (t = 0 stays exact)
        or both inputs'.

    Returns
    -------
    Supermesh, AdaptiveReport
        Kept vertices keep their places on both inputs (``source_points``,
        ``target_points`` are exact); faces that no longer lie in one input
        face get the face that holds their centroid in the domain as face
        map, and their corners barycentric coordinates in it computed in the
        domain (used for attributes only; they may be slightly outside
        [0, 1]).
    """
    check_choice("approximate", approximate, APPROXIMATE)
    try:
        angle = float(feature_angle)
    except (TypeError, ValueError):
        raise InvalidOptionError(f"feature_angle: expected degrees (a number), "
                                 f"got {feature_angle!r}") from None
    if not np.isfinite(angle) or angle < 0:
        raise InvalidOptionError(f"feature_angle: expected degrees >= 0, got {feature_angle!r}")
    (Va, Fa), (Vb, Fb) = source, target
    fs, ft = sm.source_face, sm.target_face
    u, w, f, g = _edge_faces(sm.faces)
    kept_a = fs[f] != fs[g]
    if approximate == "both":
        kept_a &= dihedral_angles(_unit_normals(Va, Fa), fs[f], fs[g]) > angle
    kept_b = (ft[f] != ft[g]) & (dihedral_angles(_unit_normals(Vb, Fb), ft[f], ft[g]) > angle)
    removable, kept = _classify(sm, kept_a, kept_b, u, w)
    out, rem = remove_vertices(sm, removable, kept, (Fa, Fb))
    return out, AdaptiveReport(rem.removed, rem.stuck, int(kept_a.sum()), int(kept_b.sum()),
                               rem.kept_edges, rem.vertices)


def drop_artificial_vertices(sm, source_faces, target_faces):
    """Remove the supermesh vertices that lie on no edge of either input.

    Splitting the boundaries (:func:`mesh3d.overlay.supermesh`) fans split
    faces to an opposite corner or a centroid; those fan edges are no input
    edges, yet the overlay crosses them with the other mesh's edges. Their
    crossings and the centroids are removed here and the holes cut again
    exactly inside the same input faces (every input edge is kept), so the
    tiling stays exact: a smaller supermesh with the same face maps.

    Returns
    -------
    Supermesh, Removal
    """
    fs, ft = sm.source_face, sm.target_face
    u, w, f, g = _edge_faces(sm.faces)
    removable, kept = _classify(sm, fs[f] != fs[g], ft[f] != ft[g], u, w)
    return remove_vertices(sm, removable, kept, (source_faces, target_faces))
