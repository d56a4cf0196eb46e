"""One noding of two boundaries, its faces, and which shape each face is in.

Both outlines are noded together once (``shapely.node``) and polygonized.
Every face ring is then made of the same vertex coordinates, so shared
vertices compare exactly: they get one integer id each, and faces become
cycles of ids. Adjacency is read off the half-edges (a half-edge ``u -> v``
of one face and ``v -> u`` of another), never by matching coordinates with
a tolerance.
"""

from dataclasses import dataclass

import numpy as np
import shapely
from shapely.geometry import MultiLineString

from .geometry import ring_polygon, signed_area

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
    """

    points: np.ndarray
    shells: list
    holes: list
    area: np.ndarray
    in_a: np.ndarray
    in_b: np.ndarray
    owner: dict

    def cycles(self, face):
        return [self.shells[face], *self.holes[face]]

    def neighbours(self, face):
        """Faces sharing at least one edge with ``face``."""
        out = set()
        for cyc in self.cycles(face):
            for u, v in zip(cyc, np.roll(cyc, -1)):
                g = self.owner.get((int(v), int(u)))
                if g is not None and g != face:
                    out.add(g)
        return out


def _coords(ring):
    c = np.asarray(ring.coords)[:-1]
    return c


def arrange(ring_a, ring_b) -> Arrangement:
    """Node two rings together and classify the faces.

    Parameters
    ----------
    ring_a, ring_b : (N, 2) float64
        Normalised rings (see :func:`growmorph.geometry.as_ring`).
    """
    closed = [np.vstack([r, r[:1]]) for r in (ring_a, ring_b)]
    noded = shapely.node(MultiLineString(closed))
    faces = shapely.get_parts(shapely.polygonize(shapely.get_parts(noded)))
    rings = []
    for f in faces:
        shell = _coords(f.exterior)
        if signed_area(shell) < 0:
            shell = shell[::-1]
        holes = []
        for h in f.interiors:
            c = _coords(h)
            holes.append(c[::-1] if signed_area(c) > 0 else c)
        rings.append((shell, holes))
    allpts = np.concatenate([c for s, hs in rings for c in (s, *hs)]) if rings else np.empty((0, 2))
    points, inverse = np.unique(allpts, axis=0, return_inverse=True)
    inverse = inverse.ravel()
    shells, holes, owner = [], [], {}
    pos = 0
    for fi, (s, hs) in enumerate(rings):
        cycs = []
        for c in (s, *hs):
            ids = inverse[pos:pos + len(c)].astype(np.int64)
            pos += len(c)
            cycs.append(ids)
            for u, v in zip(ids.tolist(), np.roll(ids, -1).tolist()):
                owner[(u, v)] = fi
        shells.append(cycs[0])
        holes.append(cycs[1:])
    reps = shapely.point_on_surface(faces)
    xs, ys = shapely.get_x(reps), shapely.get_y(reps)
    pa, pb = ring_polygon(ring_a), ring_polygon(ring_b)
    shapely.prepare(pa)
    shapely.prepare(pb)
    return Arrangement(
        points=points,
        shells=shells,
        holes=holes,
        area=shapely.area(faces),
        in_a=shapely.contains_xy(pa, xs, ys),
        in_b=shapely.contains_xy(pb, xs, ys),
        owner=owner,
    )
