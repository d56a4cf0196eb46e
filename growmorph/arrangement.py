"""One noding of two boundaries, its faces, and which shape each face is in.

Both outlines are noded together once (``shapely.node``) and polygonized,
or, when they cross in general position, overlaid by one compiled pass
(:mod:`growmorph._crossing_faces`).
Every face ring is then made of the same vertex coordinates, so shared
vertices compare exactly: they get one integer id each, and faces become
cycles of ids. Adjacency is read off the half-edges (a half-edge ``u -> v``
of one face and ``v -> u`` of another), never by matching coordinates with
a tolerance.
"""

from dataclasses import dataclass, field

import numpy as np
import shapely

from ._arrangement_kernels import face_cycles_compiled
from ._crossing_faces import crossing_faces_compiled

__all__ = ["Arrangement", "arrange"]


@dataclass(frozen=True)
class Arrangement:
    """Faces of the overlay of two rings.

    The face cycles and half-edges are arrays (built in one compiled pass,
    :mod:`growmorph._arrangement_kernels`); :attr:`shells`, :attr:`holes`,
    :attr:`owner` and :attr:`half_edges` give them as Python objects, built
    on first use (the decomposition's common case reads the arrays only).

    Attributes
    ----------
    points : (V, 2) float64
        Every distinct vertex of the noded outlines; ids index this array.
    ids : (H,) int64
        The vertex ids of every face cycle, one after the other: per face
        its outer cycle, counter-clockwise, then its inner cycles, clockwise
        (only when a ring lies inside another without touching: containment).
    ring_start : (R + 1,) int64
        Cycle ``r`` is ``ids[ring_start[r]:ring_start[r + 1]]``.
    face_start : (F + 1,) int64
        Face ``f`` has the cycles ``face_start[f]`` to ``face_start[f + 1]``.
    head, face, twin_face : (H,) int64
        Per half-edge, one per position of ``ids`` (from the vertex there to
        the next of its cycle, its face on the left): the next vertex, the
        face, and the face of the half-edge back (-1: none).
    repeated : bool
        Some half-edge belongs to two faces (never for valid faces).
    area : (F,) float64
    in_a, in_b : (F,) bool
        Whether the face lies in the first / second shape.
    """

    points: np.ndarray
    ids: np.ndarray
    ring_start: np.ndarray
    face_start: np.ndarray
    head: np.ndarray
    face: np.ndarray
    twin_face: np.ndarray
    repeated: bool
    area: np.ndarray
    in_a: np.ndarray
    in_b: np.ndarray
    _cache: dict = field(default_factory=dict, repr=False, compare=False)

    @property
    def shells(self) -> list:
        """Per face its outer cycle of vertex ids, counter-clockwise."""
        return self._face_cycles()[0]

    @property
    def holes(self) -> list:
        """Per face its inner cycles, clockwise."""
        return self._face_cycles()[1]

    @property
    def owner(self) -> dict:
        """``(u, v) -> face`` for every half-edge with its face on the left."""
        out = self._cache.get("owner")
        if out is None:
            out = dict(zip(zip(self.ids.tolist(), self.head.tolist()), self.face.tolist()))
            self._cache["owner"] = out
        return out

    @property
    def half_edges(self) -> list:
        """Per face its half-edges, ``(u, v)`` tuples in cycle order."""
        out = self._cache.get("half_edges")
        if out is None:
            edges = list(zip(self.ids.tolist(), self.head.tolist()))
            lo = self.ring_start[self.face_start].tolist()
            out = [edges[a:b] for a, b in zip(lo, lo[1:])]
            self._cache["half_edges"] = out
        return out

    def _face_cycles(self):
        out = self._cache.get("cycles")
        if out is None:
            bounds = self.ring_start.tolist()
            rings = [self.ids[a:b] for a, b in zip(bounds, bounds[1:])]
            fs = self.face_start.tolist()
            out = ([rings[a] for a in fs[:-1]], [rings[a + 1:b] for a, b in zip(fs, fs[1:])])
            self._cache["cycles"] = out
        return out

    def cycles(self, face):
        return [self.shells[face], *self.holes[face]]

    def neighbours(self, face):
        """Faces sharing at least one edge with ``face`` (computed once per face)."""
        key = ("neighbours", face)
        out = self._cache.get(key)
        if out is None:
            owner = self.owner
            out = {owner.get((v, u)) for u, v in self.half_edges[face]}
            out.discard(None)
            out.discard(face)
            self._cache[key] = out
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


#: Edge pairs up to which two rings crossing in general position are overlaid by
#: :mod:`growmorph._crossing_faces` rather than GEOS. It tries every pair: with
#: two crossings (GEOS's best case) it is as fast as GEOS near 400 vertices a
#: ring, with many crossings 20-40x faster at any size
#: (``benchmarks/bench_arrangement.py``).
DIRECT_PAIRS = 160_000


def arrange(ring_a, ring_b) -> Arrangement:
    """Node two rings together and classify the faces.

    Two rings that cross in general position (no vertex on the other ring,
    no shared edge, crossings apart; see :mod:`growmorph._crossing_faces`)
    and have at most :data:`DIRECT_PAIRS` edge pairs are overlaid by one
    compiled pass: GEOS's noding and polygonizing cost about 0.1 ms even for
    small rings, and grow fast with the crossings. Everything else goes to
    GEOS, as always.

    Parameters
    ----------
    ring_a, ring_b : (N, 2) float64
        Normalised rings (see :func:`growmorph.geometry.as_ring`).
    """
    ok, coords, sizes, area, in_a, in_b = crossing_faces_compiled(
        np.ascontiguousarray(ring_a, dtype=np.float64),
        np.ascontiguousarray(ring_b, dtype=np.float64), DIRECT_PAIRS)
    if ok:
        cycles = face_cycles_compiled(coords, sizes, np.zeros(len(sizes), np.int64))
        return Arrangement(*cycles, area=area, in_a=in_a, in_b=in_b)
    return _geos_arrangement(ring_a, ring_b)


def _geos_arrangement(ring_a, ring_b) -> Arrangement:
    """:func:`arrange` by GEOS: noding, polygonizing, an interior point per face."""
    lines_a, lines_b = shapely.linearrings(ring_a), shapely.linearrings(ring_b)
    noded = shapely.node(shapely.multilinestrings([lines_a, lines_b]))
    # Shells counter-clockwise, holes clockwise: every face on the left of its half-edges.
    faces = shapely.orient_polygons(shapely.get_parts(shapely.polygonize([noded])))
    n_holes = shapely.get_num_interior_rings(faces).astype(np.int64)
    rings = shapely.get_rings(faces)  # per face: shell, then its holes
    sizes = shapely.get_num_coordinates(rings).astype(np.int64)
    coords = shapely.get_coordinates(rings)
    cycles = face_cycles_compiled(coords, sizes, n_holes)
    reps = _interior_points(faces)
    xs, ys = shapely.get_x(reps), shapely.get_y(reps)
    # a handful of points: preparing the polygons would cost more than it saves
    pa, pb = shapely.polygons(lines_a), shapely.polygons(lines_b)
    return Arrangement(
        *cycles,
        area=shapely.area(faces),
        in_a=shapely.contains_xy(pa, xs, ys),
        in_b=shapely.contains_xy(pb, xs, ys),
    )
