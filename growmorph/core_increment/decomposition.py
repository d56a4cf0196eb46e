"""Decomposition: the core, and the parts that vanish into it or grow out of it.

From one arrangement of both outlines (:mod:`growmorph.arrangement`):

- the *core* is the largest face in both shapes (faces in both shapes never
  share an edge, so each is a connected piece of the intersection), or the
  one the caller names;
- *vanishing parts* are the edge-connected components of the faces in the
  source other than the core, *growing parts* the same for the target. A
  piece of the intersection that is not the core belongs to one vanishing
  and one growing part: it must vanish and grow back.

Each part meets the core along one chain C0 between two intersection
vertices (thesis 8.2.1; a second chain would enclose a hole in a simple
polygon). The rest of its outline is C1. Cases outside the thesis:

- a part that touches the core in a single point has ``contact="point"``:
  C0 is that point, both intersection vertices are it (simple polygons
  cannot produce one exactly, since the part's shape would then touch
  itself; rounding of nearly touching outlines can);
- a part around the whole core (one shape inside the other) is cut open
  along the shortest segment between the two outlines, ``contact="cut"``:
  both intersection vertices are the cut's end on the core;
- should rounding ever give a part several chains, the longest is C0 and
  the others stay on C1 (they are traversed back and forth, which leaves
  the region unchanged).
"""

from collections import defaultdict
from dataclasses import dataclass, field
from math import atan2, pi

import numpy as np
import shapely
from shapely.geometry import LinearRing, Point, Polygon

from ..arrangement import Arrangement, arrange
from ..errors import InvalidOptionError, NoOverlapError, UnsupportedShapeError
from ..geometry import as_ring
from ..tolerance import TINY, scale_of, tol
from ._decomposition_kernels import CHAIN_PARTS, chain_parts_compiled

__all__ = ["GROW", "VANISH", "Decomposition", "Part", "decompose"]

VANISH = "vanish"
GROW = "grow"


@dataclass(frozen=True)
class Part:
    """One part of the decomposition.

    Attributes
    ----------
    id : int
        Position along the core ring (see :class:`Decomposition`).
    kind : {'vanish', 'grow'}
    c0 : (n0 + 2, 2) float64
        The contact chain on the core, from ``v_I0`` to ``v_I1`` in core order.
    c1 : (n1 + 2, 2) float64
        The free chain, from ``v_I0`` to ``v_I1`` along the part's outline
        (an arc of the source outline for vanishing parts, of the target for
        growing ones).
    span : (int, int)
        Core ring indices of ``v_I0`` and ``v_I1`` as ``(start, start + edges)``;
        C0 is ``core[start : start + edges + 1]`` read cyclically.
    contact : {'chain', 'point', 'cut'}
    area : float
    """

    id: int
    kind: str
    c0: np.ndarray = field(repr=False)
    c1: np.ndarray = field(repr=False)
    span: tuple
    contact: str
    area: float

    @property
    def n0(self) -> int:
        """Vertices of C0 between the intersection vertices."""
        return len(self.c0) - 2

    @property
    def n1(self) -> int:
        """Vertices of C1 between the intersection vertices."""
        return len(self.c1) - 2

    @property
    def intersection(self) -> np.ndarray:
        """(2, 2) the intersection vertices ``v_I0, v_I1``."""
        return np.array([self.c1[0], self.c1[-1]])

    @property
    def ring(self) -> np.ndarray:
        """The part's outline: C1 then C0 back (may touch itself for cut parts)."""
        return np.concatenate([self.c1, self.c0[-2:0:-1]])

    def summary(self) -> dict:
        return {"id": self.id, "kind": self.kind, "contact": self.contact,
                "n0": self.n0, "n1": self.n1, "area": self.area}


@dataclass(frozen=True)
class Decomposition:
    """Core and parts of two overlapping shapes.

    Attributes
    ----------
    source, target : (N, 2) float64
        The normalised input rings (after resampling, if any).
    core : (N, 2) float64
        The core ring, counter-clockwise, starting at its lowest-x (then
        lowest-y) vertex; for a cut part at the cut.
    parts : tuple of Part
        Ordered by where C0 starts along the core ring (ties at one vertex:
        counter-clockwise around it); ``parts[i].id == i``.
    candidates : (K,) float64
        Areas of all pieces of the intersection, largest first; ``core=k``
        picks the k-th.
    """

    source: np.ndarray = field(repr=False)
    target: np.ndarray = field(repr=False)
    core: np.ndarray = field(repr=False)
    parts: tuple
    candidates: np.ndarray = field(repr=False)

    @property
    def vanishing(self) -> tuple:
        return tuple(p for p in self.parts if p.kind == VANISH)

    @property
    def growing(self) -> tuple:
        return tuple(p for p in self.parts if p.kind == GROW)

    def summary(self) -> dict:
        return {"core_vertices": len(self.core), "core_area": float(Polygon(self.core).area),
                "parts": [p.summary() for p in self.parts]}


def decompose(source, target, core=None) -> Decomposition:
    """Split two overlapping shapes into a core and vanishing and growing parts.

    Parameters
    ----------
    source, target : (N, 2) array-like or shapely.geometry.Polygon
    core : None, int or (x, y), optional
        Which piece of the intersection stays fixed: ``None`` the largest,
        an int the k-th largest, a point the piece that contains it.

    Returns
    -------
    Decomposition

    Raises
    ------
    InvalidShapeError, UnsupportedShapeError
        Bad input shapes (see :func:`growmorph.geometry.as_ring`).
    NoOverlapError
        The shapes do not overlap (disjoint or only touching).

    Examples
    --------
    >>> d = decompose([[0, 0], [2, 0], [2, 2], [0, 2]], [[1, 1], [3, 1], [3, 3], [1, 3]])
    >>> [(p.kind, p.n1) for p in d.parts]
    [('grow', 3), ('vanish', 3)]
    """
    a = as_ring(source, "source")
    b = as_ring(target, "target")
    return decompose_rings(a, b, core)


def decompose_rings(a, b, core=None) -> Decomposition:
    """:func:`decompose` for rings that are already normalised.

    The steps: one arrangement of both outlines; the pieces of the overlap
    and the core among them; the parts (edge-connected faces of one shape);
    each core edge labelled with the part on its other side; then each part's
    contact with the core (a chain, a point, or all around it).
    """
    arr = arrange(a, b)
    both = _overlap_faces(arr)
    core_face = _choose_core(arr, both, core)
    cyc, low = _core_cycle(arr, core_face)
    parts = None if arr.repeated else _chain_parts(arr, core_face, cyc, low)
    if parts is not None:  # the common case, in one compiled pass
        return Decomposition(a, b, arr.points[cyc], parts, arr.area[both])
    kinds, comps = _parts_by_kind(arr, core_face)
    labels = _core_edge_labels(arr, cyc, comps)
    if labels[0] >= 0 and (labels == labels[0]).all():  # one shape inside the other
        if len(comps) > 1:
            raise UnsupportedShapeError(
                "one shape surrounds the core and other parts touch it too; "
                "move the shapes so that their outlines cross"
            )
        part, core_ring = _cut_part(arr, comps[0], cyc, kinds[0])
        return Decomposition(a, b, core_ring, (part,), arr.area[both])
    parts = _contact_parts(arr, cyc, kinds, comps, _label_runs(labels))
    return Decomposition(a, b, arr.points[cyc], parts, arr.area[both])


def _overlap_faces(arr: Arrangement):
    """Faces in both shapes with an area, largest first; NoOverlapError if none."""
    scale = scale_of(arr.points)  # the noded vertices: both rings
    both = np.flatnonzero(arr.in_a & arr.in_b & (arr.area > tol.area * scale**2))
    if len(both) == 0:
        raise NoOverlapError(
            "source and target do not overlap (their intersection has no area); "
            "move the shapes so that their outlines cross"
        )
    return both[np.argsort(-arr.area[both], kind="stable")]


def _core_cycle(arr: Arrangement, core_face):
    """The core's vertex ids, counter-clockwise from the lowest-x (then lowest-y) one,
    and where that one is in the core face's cycle."""
    if arr.face_start[core_face + 1] - arr.face_start[core_face] > 1:
        raise UnsupportedShapeError("the core has a hole; this cannot happen for simple polygons")
    r = arr.face_start[core_face]
    cyc = arr.ids[arr.ring_start[r]:arr.ring_start[r + 1]]
    pts = arr.points[cyc]
    low = int(np.lexsort((pts[:, 1], pts[:, 0]))[0])
    return np.concatenate([cyc[low:], cyc[:low]]), low


def _chain_parts(arr: Arrangement, core_face, cyc, low):
    """The parts when every one meets the core along a chain, else None.

    The parts, their chains and their order are those of the Python steps
    (:func:`_parts_by_kind` to :func:`_contact_parts`), computed in one pass
    (:mod:`._decomposition_kernels`, whose notes list the cases it leaves to
    them). A part's area is summed over its faces as a set, as there.
    """
    status, kinds, starts, edges, c1_start, c1_ids, face_start, faces = chain_parts_compiled(
        arr.ids, arr.ring_start, arr.face_start, arr.head, arr.twin_face, arr.in_a, arr.in_b,
        core_face, low, len(arr.points))
    if status != CHAIN_PARTS:
        return None
    core_twice = arr.points[np.concatenate([cyc, cyc])]  # a contact chain may pass the start
    free = arr.points[c1_ids]
    areas = arr.area.tolist()
    starts, edges, kinds = starts.tolist(), edges.tolist(), kinds.tolist()
    c1_start, face_start, faces = c1_start.tolist(), face_start.tolist(), faces.tolist()
    parts = []
    for i, p in enumerate(sorted(range(len(starts)), key=starts.__getitem__)):
        start, length = starts[p], edges[p]
        area = sum(areas[f] for f in frozenset(faces[face_start[p]:face_start[p + 1]]))
        parts.append(Part(i, GROW if kinds[p] else VANISH,
                          core_twice[start:start + length + 1].copy(),
                          free[c1_start[p]:c1_start[p + 1]], (start, start + length), "chain",
                          area))
    return tuple(parts)


def _parts_by_kind(arr: Arrangement, core_face):
    """(kinds, face sets): vanishing parts first, then growing ones."""
    kinds, comps = [], []
    for kind, mask in ((VANISH, arr.in_a), (GROW, arr.in_b)):
        faces = set(np.flatnonzero(mask).tolist()) - {core_face}
        for comp in _components(arr, faces):
            kinds.append(kind)
            comps.append(comp)
    return kinds, comps


def _core_edge_labels(arr: Arrangement, cyc, comps):
    """For each core edge, the index of the part on its other side (-1: outside both)."""
    label_of = {}
    for idx in range(len(comps) - 1, -1, -1):  # vanishing parts win (they come first)
        for f in comps[idx]:
            label_of[f] = idx
    ids = cyc.tolist()
    return np.array([label_of.get(arr.owner.get((v, u)), -1)
                     for u, v in zip(ids, ids[1:] + ids[:1])])


def _label_runs(labels):
    """part label -> [(first core edge, edges)] of the runs of equal labels along the core."""
    n = len(labels)
    runs = defaultdict(list)
    change = np.flatnonzero(labels != np.concatenate([labels[-1:], labels[:-1]]))
    for k, s in enumerate(change):
        e = change[(k + 1) % len(change)]
        if labels[s] >= 0:
            runs[int(labels[s])].append((int(s), int((e - s) % n) or n))
    return runs


def _contact_parts(arr: Arrangement, cyc, kinds, comps, runs):
    """The parts with their chains, in splice order along the core (ids = positions)."""
    n = len(cyc)
    core_pts = arr.points[cyc]
    areas = arr.area.tolist()
    items = []
    for idx, comp in enumerate(comps):
        cycles = _boundary_cycles(arr, comp)
        area = sum(areas[f] for f in comp)
        if runs[idx]:
            start, edges = max(runs[idx], key=lambda r: r[1])
            c1_ids = _free_chain(cycles, cyc, start, edges)
            c0_ids = cyc[(start + np.arange(edges + 1)) % n]
            key = (start, 10.0)  # a chain starting at a vertex comes after point contacts there
            contact = "chain"
        else:
            start, c1_ids = _point_contact(cycles, cyc)
            edges = 0
            c0_ids = cyc[[start, start]]
            key = (start, _angle_ccw(core_pts[start - 1] - core_pts[start],
                                     arr.points[c1_ids[1]] - core_pts[start]))
            contact = "point"
        items.append((key, kinds[idx], arr.points[c0_ids], arr.points[c1_ids],
                      (start, start + edges), contact, area))
    items.sort(key=lambda it: it[0])
    return tuple(Part(i, kind, c0, c1, span, contact, area)
                 for i, (_, kind, c0, c1, span, contact, area) in enumerate(items))


def _choose_core(arr: Arrangement, both, core):
    if core is None:
        return int(both[0])
    if isinstance(core, (int, np.integer)) and not isinstance(core, bool):
        if not 0 <= core < len(both):
            raise InvalidOptionError(
                f"core: the shapes overlap in {len(both)} piece(s), so core must be in "
                f"0..{len(both) - 1}; got {core}"
            )
        return int(both[core])
    try:
        x, y = (float(c) for c in core)
    except (TypeError, ValueError) as err:
        raise InvalidOptionError(
            f"core: expected None, an index or an (x, y) point, got {core!r}"
        ) from err
    for f in both:
        if Polygon(arr.points[arr.shells[f]]).covers(Point(x, y)):
            return int(f)
    raise InvalidOptionError(f"core: the point ({x:g}, {y:g}) is not in the intersection")


def _components(arr: Arrangement, faces: set) -> list:
    """Edge-connected components of a set of faces, as frozensets."""
    out, todo = [], set(faces)
    while todo:
        seed = todo.pop()
        comp, stack = {seed}, [seed]
        while stack:
            for g in arr.neighbours(stack.pop()):
                if g in todo:
                    todo.discard(g)
                    comp.add(g)
                    stack.append(g)
        out.append(frozenset(comp))
    return out


def _angle_ccw(ref, d) -> float:
    """Angle in [0, 2 pi) from direction ``ref`` counter-clockwise to ``d``."""
    return (atan2(d[1], d[0]) - atan2(ref[1], ref[0])) % (2 * pi)


def _boundary_cycles(arr: Arrangement, comp, exclude=frozenset()) -> list:
    """Boundary cycles (vertex ids, interior on the left) of a set of faces."""
    if len(comp) == 1 and not exclude:
        return arr.cycles(next(iter(comp)))
    half = set()
    for f in comp:
        half.update(arr.half_edges[f])
    bnd = [h for h in half if (h[1], h[0]) not in half and h not in exclude]
    out = defaultdict(list)
    for u, v in bnd:
        out[u].append(v)
    p = arr.points
    used, cycles = set(), []
    for h0 in bnd:
        if h0 in used:
            continue
        cyc = [h0[0]]
        u, v = h0  # h0 itself is never looked up again: the walk stops on it
        while True:
            cands = out[v]
            if len(cands) == 1:
                w = cands[0]
            else:  # a pinch vertex: the first edge clockwise from the way back (never
                # the way back itself: (v, u) is not a boundary edge when (u, v) is)
                back = p[u] - p[v]
                w = min(cands, key=lambda c: (-_angle_ccw(back, p[c] - p[v])) % (2 * pi))
            if (v, w) == h0:
                break
            cyc.append(v)
            used.add((v, w))
            u, v = v, w
        cycles.append(np.array(cyc, dtype=np.int64))
    return cycles


def _free_chain(cycles, cyc, start, edges):
    """C1 of a part: its outline from v_I0 to v_I1 away from the core."""
    n = len(cyc)
    v0, after0 = int(cyc[start % n]), int(cyc[(start + 1) % n])
    v1, before1 = int(cyc[(start + edges) % n]), int(cyc[(start + edges - 1) % n])
    for r in cycles:
        ids = r.tolist()
        m = len(ids)
        # where the outline leaves the contact chain at v_I0 and enters it at v_I1
        i0 = next((i for i, x in enumerate(ids) if x == v0 and ids[i - 1] == after0), None)
        i1 = next((i for i, x in enumerate(ids) if x == v1 and ids[(i + 1) % m] == before1),
                  None)
        if i0 is not None and i1 is not None:
            length = (i1 - i0) % m
            return np.array((ids[i0:] + ids[:i0])[:length + 1], dtype=np.int64)
    raise UnsupportedShapeError("a part's outline does not contain its contact chain")


def _point_contact(cycles, cyc):
    """A part touching the core in one point: (core index, C1 loop of ids)."""
    where = {int(v): i for i, v in enumerate(cyc)}
    best = None
    for r in cycles:
        for k, v in enumerate(r.tolist()):
            if v in where and (best is None or where[v] < best[0]):
                best = (where[v], r, k)
    if best is None:
        raise UnsupportedShapeError("a part does not touch the core; the outlines are not simple")
    i, r, k = best
    loop = np.roll(r, -k)
    return i, np.append(loop, loop[0])


def _cut_part(arr: Arrangement, comp, cyc, kind):
    """The part around the whole core, cut open along the shortest segment."""
    core_pts = arr.points[cyc]
    contact = {(int(v), int(u)) for u, v in zip(cyc, np.roll(cyc, -1))}
    outer = [c for c in _boundary_cycles(arr, comp, exclude=frozenset(contact))]
    if len(outer) != 1:
        raise UnsupportedShapeError("a part around the core has several outer outlines")
    outer_pts = arr.points[outer[0]]
    seg = np.asarray(shapely.shortest_line(LinearRing(core_pts), LinearRing(outer_pts)).coords)
    core_ring = _insert_at(core_pts, seg[0])
    outer_ring = _insert_at(outer_pts, seg[1])
    same = bool(np.array_equal(seg[0], seg[1]))
    c0 = np.vstack([core_ring, core_ring[:1]])
    c1 = np.vstack([core_ring[:1], outer_ring, outer_ring[:1], core_ring[:1]])
    if same:
        c1 = c1[1:-1]
    area = float(arr.area[list(comp)].sum())
    return Part(0, kind, c0, c1, (0, len(core_ring)), "cut", area), core_ring


def _insert_at(ring, q):
    """The ring rolled to start at point ``q``, inserting it on its edge if needed."""
    hit = np.flatnonzero((ring == q).all(axis=1))
    if len(hit):
        return np.roll(ring, -int(hit[0]), axis=0)
    nxt = np.roll(ring, -1, axis=0)
    d = nxt - ring
    lens2 = np.maximum((d * d).sum(axis=1), TINY)
    s = np.clip(((q - ring) * d).sum(axis=1) / lens2, 0, 1)
    dist = np.hypot(*(ring + s[:, None] * d - q).T)
    i = int(np.argmin(dist))
    return np.vstack([q, np.roll(ring, -(i + 1), axis=0)])
