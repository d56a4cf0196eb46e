"""One noding of two boundaries, its faces, and which shape each face is in.

Both outlines are noded together once (``shapely.node``) and polygonized.
Every face ring is then made of the same vertex coordinates, so shared
vertices compare exactly: they get one integer id each, and faces become
cycles of ids. Adjacency is read off the half-edges (a half-edge ``u -> v``
of one face and ``v -> u`` of another), never by matching coordinates with
a tolerance.
"""

from dataclasses import dataclass, field

import numpy as np
import shapely

from .geometry import ring_polygon

__all__ = ["Arrangement", "arrange"]


@dataclass(frozen=True)
class Arrangement:
    """Faces of the overlay of two rings.

    Attributes
    ----------
    points : (V, 2) float64
        Every distinct vertex of the noded outlines; ids index this array.
    shells : list of (n,) int64
        Per face its outer cycle of vertex ids, counter-clockwise.
    holes : list of list of (n,) int64
        Per face its inner cycles, clockwise (only when a ring lies inside
        another without touching: containment).
    area : (F,) float64
    in_a, in_b : (F,) bool
        Whether the face lies in the first / second shape.
    owner : dict
        ``(u, v) -> face`` for every half-edge with its face on the left.
    half_edges : list of list of (int, int)
        Per face its half-edges.
    """

    points: np.ndarray
    shells: list
    holes: list
    area: np.ndarray
    in_a: np.ndarray
    in_b: np.ndarray
    owner: dict
    half_edges: list
    _neighbours: dict = field(default_factory=dict, repr=False, compare=False)

    def cycles(self, face):
        return [self.shells[face], *self.holes[face]]

    def neighbours(self, face):
        """Faces sharing at least one edge with ``face`` (computed once per face)."""
        out = self._neighbours.get(face)
        if out is None:
            owner = self.owner
            out = {owner.get((v, u)) for u, v in self.half_edges[face]}
            out.discard(None)
            out.discard(face)
            self._neighbours[face] = out
        return out


def _interior_points(faces):
    """A point strictly inside each face.

    GEOS's ``point_on_surface`` can return a boundary vertex when its scan
    line passes through vertices; then we take the centroid of the face's
    largest triangle of a constrained Delaunay triangulation instead.
    """
    reps = shapely.point_on_surface(faces)
    bad = np.flatnonzero(~shapely.contains_properly(faces, reps))
    for i in bad:
        tris = shapely.get_parts(shapely.constrained_delaunay_triangles(faces[i]))
        if len(tris):
            reps[i] = shapely.centroid(tris[np.argmax(shapely.area(tris))])
    return reps


def arrange(ring_a, ring_b) -> Arrangement:
    """Node two rings together and classify the faces.

    Parameters
    ----------
    ring_a, ring_b : (N, 2) float64
        Normalised rings (see :func:`growmorph.geometry.as_ring`).
    """
    noded = shapely.node(shapely.multilinestrings([shapely.linearrings(ring_a),
                                                   shapely.linearrings(ring_b)]))
    # Shells counter-clockwise, holes clockwise: every face on the left of its half-edges.
    faces = shapely.orient_polygons(shapely.get_parts(shapely.polygonize([noded])))
    n_holes = shapely.get_num_interior_rings(faces)
    rings = shapely.get_rings(faces)  # per face: shell, then its holes
    sizes = shapely.get_num_coordinates(rings)
    coords = shapely.get_coordinates(rings)
    keep = np.ones(len(coords), bool)
    keep[np.cumsum(sizes) - 1] = False  # drop each ring's closing vertex
    kept = coords[keep]
    # x + iy is exact, and sorting complex numbers is much faster than unique rows
    _, first, inverse = np.unique(kept[:, 0] + 1j * kept[:, 1], return_index=True,
                                  return_inverse=True)
    points = kept[first]
    inverse = inverse.ravel().astype(np.int64)
    bounds = np.concatenate([[0], np.cumsum(sizes - 1)])
    cycles = [inverse[bounds[i]:bounds[i + 1]] for i in range(len(sizes))]
    shells, holes, owner, half_edges = [], [], {}, []
    r = 0
    for fi, nh in enumerate(n_holes.tolist()):
        cycs = cycles[r:r + 1 + nh]
        r += 1 + nh
        edges = []
        for ids in cycs:
            lst = ids.tolist()
            edges.extend(zip(lst, lst[1:] + lst[:1]))
        for e in edges:
            owner[e] = fi
        shells.append(cycs[0])
        holes.append(cycs[1:])
        half_edges.append(edges)
    reps = _interior_points(faces)
    xs, ys = shapely.get_x(reps), shapely.get_y(reps)
    # a handful of points: preparing the polygons would cost more than it saves
    pa, pb = ring_polygon(ring_a), ring_polygon(ring_b)
    return Arrangement(
        points=points,
        shells=shells,
        holes=holes,
        area=shapely.area(faces),
        in_a=shapely.contains_xy(pa, xs, ys),
        in_b=shapely.contains_xy(pb, xs, ys),
        owner=owner,
        half_edges=half_edges,
    )
