"""Compatible triangulations of two polygons (thesis 4.2.4, after Alexa, Cohen-Or, Levin 2000).

Two triangulations are *compatible* when they have the same triangles over
the same vertex indices, each triangle positively oriented in both: then
every vertex has a place in each polygon and the triangles can be
interpolated. They are made here as the thesis describes:

1. **Outline correspondence.** The outlines are corresponded by a baseline
   (:func:`growmorph.baselines.sederberg`'s least work by default, or
   :func:`growmorph.baselines.merging`): ``K`` pairs of outline points.
   Sederberg's correspondence may give one vertex of a polygon several
   partners (it repeats the vertex); a polygon with a repeated vertex has
   an edge of length zero and no triangulation, so the repeats are spread:
   of a run of equal points the middle one stays the vertex, the others
   move onto the polygon's edges on either side, each at its own pair's
   parameter ``u_k`` (linear in ``u`` between the neighbouring vertices,
   :func:`_spread_repeats`). Every pair is still a pair of the correspondence,
   and each polygon keeps all its own vertices; a point moved onto an edge
   lies on the outline, so the outline is unchanged as a region.
2. **Triangulations.** Each polygon (its ``K`` points, some on edges) is
   triangulated over its outline points only, no Steiner points: then the
   map to the disc below needs no solve and cannot fold (a triangulation
   of the vertices of a convex polygon is always an embedding). By default
   the two are chosen together (:func:`joint_triangles`, a dynamic
   programme) so that they share every triangle that fits both polygons
   and is not a sliver: the overlay then adds crossings only where the
   shapes differ. ``triangulation='delaunay'`` triangulates each on its
   own by shapely's constrained Delaunay triangulation (the thesis's
   choice); on the 80 dev pairs that gives 16 times the crossings (43318
   against 2676) and, even after the clean-up of step 5, triangles 1000
   times thinner (2e-11 of the shape's area against 3e-8). The ``triangle``
   package would add quality Steiner points, but it is not a dependency
   (and its licence is not free for commercial use); interior points
   would need the mean-value map of :func:`mesh3d.parametrization.parametrize`.
3. **Disc.** Pair ``k`` goes to the same point of the unit circle in both,
   at the angle ``2 pi u_k``, ``u_k`` the correspondence's parameter: the
   running mean of the two outlines' arc-length fractions, so that a step
   along one outline only (a repeated vertex of the other) still moves on
   the circle. Both triangulations then triangulate the same inscribed
   ``K``-gon.
4. **Overlay.** :func:`mesh3d.overlay.overlay_triangulations` overlays the
   two in the disc exactly (thesis 4.2.2-4.2.3): each overlay triangle lies
   in one triangle of each, and each overlay vertex (the ``K`` outline
   points and the crossings of edges) has barycentric coordinates in both.
5. **Back.** Every overlay vertex is mapped into each polygon by its
   barycentric place. Each overlay triangle is an affine image of a piece
   of one input triangle, so it is counter-clockwise in exact arithmetic;
   every triangle is checked with exact orientation tests in both polygons,
   and a triangle that rounding made flat or clockwise is an error, never
   returned. Then edge flips and collapses of crossing vertices, made in
   both at once, remove the worst slivers (:mod:`growmorph.baselines._slivers`).

Dependency rule: growmorph's core does not import :mod:`mesh3d` at module
level (``mesh3d`` imports ``growmorph`` at its top); this module imports
``mesh3d.overlay`` and ``mesh3d.predicates`` inside the functions that use
them, and only those (neither reaches growmorph's front ends).
"""

import inspect
from typing import NamedTuple

import numpy as np
import shapely
from shapely.geometry import Polygon

from ..errors import GrowmorphError, InvalidOptionError, UnsupportedShapeError, check_choice
from ..geometry import as_ring
from ..shapes import is_simple
from ._merging import merged_rings
from ._sederberg import correspondence
from ._slivers import improve_triangles

__all__ = ["CORRESPONDENCES", "TRIANGULATIONS", "UNSHARED", "CompatibleTriangulation",
           "CompatibleTriangulationError", "compatible_triangulation", "interior_diagonals",
           "input_edges", "joint_triangles", "outline_pairs", "polygon_triangles", "triangle_areas"]

#: Outline correspondences :func:`compatible_triangulation` takes.
CORRESPONDENCES = ("sederberg", "merging")
#: Extra cost (log badness) of a triangle of one polygon that is no triangle of the other.
UNSHARED = 8.0
#: How :func:`compatible_triangulation` triangulates each polygon before the overlay.
TRIANGULATIONS = ("joint", "delaunay")


class CompatibleTriangulationError(GrowmorphError):
    """Two polygons got no compatible triangulation: a triangle came out flat or
    clockwise in one of them (rounding on crossings very close together), or
    a correspondence gave two outline points that coincide."""


class CompatibleTriangulation(NamedTuple):
    """One triangle list over two vertex arrays, positively oriented in both.

    Attributes
    ----------
    faces : (M, 3) int64
        Counter-clockwise in ``source_points`` and in ``target_points``.
    source_points, target_points : (N, 2) float64
        Each vertex in the source polygon and in the target polygon.
    boundary : (K,) int64
        The outline loop, counter-clockwise: ``arange(K)``, the ``K``
        corresponding outline points come first.
    parameters : (K,) float64
        Each outline point's place on the unit circle, a fraction of a turn.
    source_faces, target_faces : (Fa, 3), (Fb, 3) int64
        The two input triangulations, over the outline points ``0..K-1``.
    n_crossings : int
        Vertices the overlay made at crossings of a source and a target edge.
    flips, collapses : int
        Edits that improved the triangles after the overlay
        (:func:`growmorph.baselines._slivers.improve_triangles`; each
        collapse removed one crossing vertex, so ``N = K + n_crossings -
        collapses``).
    correspondence : str
    """

    faces: np.ndarray
    source_points: np.ndarray
    target_points: np.ndarray
    boundary: np.ndarray
    parameters: np.ndarray
    source_faces: np.ndarray
    target_faces: np.ndarray
    n_crossings: int
    flips: int
    collapses: int
    correspondence: str


def _arc_steps(ring):
    """Length of the step from each point to the next, over the perimeter (sums to 1)."""
    d = np.hypot(*(np.roll(ring, -1, axis=0) - ring).T)
    return d / d.sum()


def _spread_repeats(points, u):
    """``points`` with each run of equal consecutive points spread along the outline.

    The middle point of a run keeps the vertex; the others are placed on
    the outline by linear interpolation in ``u`` between the neighbouring
    vertices (runs are cyclic: the run through index 0 is one run).
    """
    k = len(points)
    same = np.all(points == np.roll(points, 1, axis=0), axis=1)  # same[i]: equal to i - 1
    if not same.any():
        return points
    starts = np.flatnonzero(~same)
    if not len(starts):
        raise CompatibleTriangulationError("a correspondence put every outline point on one vertex")
    # runs: starts[r] .. starts[r + 1] - 1 (cyclically); the middle index keeps the vertex
    ends = np.roll(starts, -1)
    lengths = (ends - starts) % k
    lengths[lengths == 0] = k
    mids = (starts + lengths // 2) % k
    # unwrapped parameters of the vertices, in cyclic order from the first run
    order = np.argsort(u[mids], kind="stable")
    vu, vp = u[mids][order], points[mids][order]
    x = np.interp(u, vu, vp[:, 0], period=1.0)
    y = np.interp(u, vu, vp[:, 1], period=1.0)
    out = np.column_stack([x, y])
    out[mids] = points[mids]  # the vertices exactly, not as interpolated
    return out


def outline_pairs(a, b, correspondence_method: str = "sederberg", **options):
    """Corresponding outline points of two rings, without repeats, and their circle parameters.

    Parameters
    ----------
    a, b : (N, 2), (M, 2) float64
        Counter-clockwise rings (:func:`growmorph.geometry.as_ring`).
    correspondence_method : {'sederberg', 'merging'}
    **options
        To the correspondence (``ks``, ``cs``, ``kb``, ``mb`` for sederberg;
        ``parametrisation``, ``align`` for merging).

    Returns
    -------
    p, q : (K, 2) float64
        Pair k is ``p[k]`` on ``a`` and ``q[k]`` on ``b``; each ring's own
        vertices are among its points, the others lie on its edges; no two
        consecutive points are equal.
    u : (K,) float64
        Increasing parameters in [0, 1): the mean of the two arc-length
        fractions of the correspondence's points (before spreading),
        starting at 0.
    """
    check_choice("correspondence_method", correspondence_method, CORRESPONDENCES)
    pairing = correspondence if correspondence_method == "sederberg" else merged_rings
    try:  # an option the correspondence does not take is the user's error, not a bug
        inspect.signature(pairing).bind(a, b, **options)
    except TypeError as err:
        raise InvalidOptionError(
            f"correspondence_method={correspondence_method!r}: {err}") from err
    if correspondence_method == "sederberg":
        i, j, _ = correspondence(a, b, **options)
        p, q = a[i], b[j]
    else:
        p, q, _ = merged_rings(a, b, **options)
    steps = 0.5 * (_arc_steps(p) + _arc_steps(q))
    u = np.concatenate([[0.0], np.cumsum(steps[:-1])])
    p, q = _spread_repeats(p, u), _spread_repeats(q, u)
    for name, r in (("source", p), ("target", q)):
        if len(np.unique(r, axis=0)) != len(r):
            raise CompatibleTriangulationError(
                f"the {correspondence_method} correspondence gave two equal {name} outline "
                "points that are not neighbours (or rounding merged two)")
    return p, q, u


def polygon_triangles(ring) -> np.ndarray:
    """Constrained Delaunay triangles of a simple ring over its vertex indices, counter-clockwise.

    Every vertex is used, also one on a straight stretch of the outline
    (GEOS keeps them; its triangles come clockwise and are reversed).
    """
    from mesh3d.predicates import orient2d

    ring = np.asarray(ring, dtype=np.float64)
    tris = shapely.get_parts(shapely.constrained_delaunay_triangles(Polygon(ring)))
    corners = shapely.get_coordinates(tris).reshape(len(tris), 4, 2)[:, :3]
    index = {pt: i for i, pt in enumerate(map(tuple, ring.tolist()))}
    try:
        faces = np.array([[index[pt] for pt in map(tuple, tri)] for tri in corners.tolist()],
                         dtype=np.int64).reshape(-1, 3)
    except KeyError as err:  # GEOS returns input coordinates; anything else is a bug
        raise CompatibleTriangulationError(f"triangulation: a corner {err} is no vertex") from None
    s = orient2d(ring[faces[:, 0]], ring[faces[:, 1]], ring[faces[:, 2]])
    faces = np.where((s < 0)[:, None], faces[:, ::-1], faces)
    if (s == 0).any() or len(faces) != len(ring) - 2:
        raise CompatibleTriangulationError(
            f"triangulation of a ring of {len(ring)} vertices gave {len(faces)} triangles, "
            f"{int((s == 0).sum())} flat (expected {len(ring) - 2}, none flat)")
    return faces


def input_edges(points, ring) -> np.ndarray:
    """(K, 2) the input edges each outline point lies on: ``(v - 1, v)`` for vertex v, ``(e, e)``.

    ``points`` run along ``ring`` in its order, holding all its vertices;
    a point that is no vertex lies on the edge from the last vertex before it.
    """
    n = len(ring)
    index = {pt: i for i, pt in enumerate(map(tuple, ring.tolist()))}
    vid = np.array([index.get(pt, -1) for pt in map(tuple, points.tolist())])
    first = int(np.flatnonzero(vid >= 0)[0])
    rolled = np.roll(vid, -first)
    last = np.maximum.accumulate(np.where(rolled >= 0, np.arange(len(vid)), 0))
    edge = np.roll(rolled[last], first)
    return np.column_stack([np.where(vid >= 0, (vid - 1) % n, edge), edge])


def _in_corner(ring, i, j) -> np.ndarray:
    """Whether the chord from vertex ``i`` towards vertex ``j`` starts into the polygon.

    A quick filter before GEOS, in floating point with a margin so that it
    refuses only chords clearly outside the corner at ``i`` (between the
    edge in and the edge out, counter-clockwise): those leave the polygon
    at once, and GEOS would refuse them too. A chord along an edge or
    nearly so is left to GEOS.
    """
    k = len(ring)
    a, b, c = ring[(i - 1) % k], ring[i], ring[(i + 1) % k]

    def sine(e, f):  # of the turn from direction e to direction f
        cross = e[:, 0] * f[:, 1] - e[:, 1] * f[:, 0]
        return cross / (np.hypot(*e.T) * np.hypot(*f.T))

    edge_in, edge_out, chord = b - a, c - b, ring[j] - b
    left_of_in, left_of_out = sine(edge_in, chord), sine(edge_out, chord)
    margin = -1e-9
    return np.where(sine(edge_in, edge_out) > 0,
                    np.minimum(left_of_in, left_of_out) > margin,  # convex: between the edges
                    np.maximum(left_of_in, left_of_out) > margin)  # reflex: not behind both


def interior_diagonals(ring, edges=None) -> np.ndarray:
    """(K, K) bool: which vertex pairs of a simple ring may be triangle sides.

    True for the ring's edges and for the chords whose inside lies in the
    polygon's inside, touching its outline nowhere (GEOS ``relate``, pattern
    ``TFF******``, after a prepared ``contains`` as a quick filter, and
    before both :func:`_in_corner`, which leaves about half the chords of a
    glyph outline to GEOS): a chord
    through another vertex or along a straight stretch is refused, so no
    triangle over these sides is flat. ``edges`` (:func:`input_edges`):
    chords between two points of one input edge are refused too, whatever
    GEOS says (points placed on an edge are on it only up to rounding).
    """
    ring = np.asarray(ring, dtype=np.float64)
    k = len(ring)
    ok = np.zeros((k, k), bool)
    nxt = (np.arange(k) + 1) % k
    ok[np.arange(k), nxt] = ok[nxt, np.arange(k)] = True
    i, j = np.triu_indices(k, 2)
    keep = ~((i == 0) & (j == k - 1))
    i, j = i[keep], j[keep]
    if not len(i):
        return ok
    poly = Polygon(ring)
    shapely.prepare(poly)
    # GEOS only for the chords that leave both ends into the polygon's corner there
    inside = _in_corner(ring, i, j) & _in_corner(ring, j, i)
    cand = np.flatnonzero(inside)
    chords = shapely.linestrings(np.stack([ring[i[cand]], ring[j[cand]]], axis=1))
    ok_geos = shapely.contains(poly, chords)
    ok_geos[ok_geos] = shapely.relate_pattern(chords[ok_geos], poly, "TFF******")
    inside[cand] = ok_geos
    if edges is not None:  # two points on one input edge: the chord runs along the outline
        ei, ej = edges[i], edges[j]
        along = ((ei[:, 0] == ej[:, 0]) | (ei[:, 0] == ej[:, 1]) | (ei[:, 1] == ej[:, 0])
                 | (ei[:, 1] == ej[:, 1]))
        inside &= ~along
    ok[i[inside], j[inside]] = ok[j[inside], i[inside]] = True
    return ok


def _by_diagonal(x, fill):
    """(K, K) table ``x`` kept by diagonal: ``out[d, i] = x[i, i + d]``, ``fill`` past the end."""
    k = len(x)
    d, i = np.indices((k, k))
    j = i + d
    ok = j < k
    out = np.full(x.shape, fill, dtype=x.dtype)
    out[ok] = x[i[ok], j[ok]]
    return out


def _windows(table, gap):
    """Views of a by-diagonal table for the sub-polygons ``i..j``, ``j = i + gap``.

    Returns ``x[i, m]`` and ``x[m, j]`` as ``(gap - 1, K - gap)`` arrays (row
    ``m - i - 1``, column ``i``) and ``x[i, j]`` as ``(1, K - gap)``: the first
    is a block of rows, the second walks each column's anti-diagonal
    (``table[gap - d, i + d]``, a strided view), the third one row.
    """
    n = table.shape[1] - gap
    s0, s1 = table.strides
    second = np.lib.stride_tricks.as_strided(table[gap - 1, 1:], shape=(gap - 1, n),
                                             strides=(s1 - s0, s1), writeable=False)
    return table[1:gap, :n], second, table[gap, :n][None, :]


def _backtrack(split, k):
    """Triangles of the sub-polygon ``0..k-1`` from the by-diagonal table of splits ``m - i``."""
    faces, stack = [], [(0, k - 1)]
    while stack:
        i, j = stack.pop()
        if j - i < 2:
            continue
        m = i + int(split[j - i, i])
        faces.append((i, m, j))
        stack += [(i, m), (m, j)]
    return np.array(faces, dtype=np.int64).reshape(-1, 3)


def joint_triangles(p, q, edges_p=None, edges_q=None):
    """Triangulations of two rings with the same vertex count that agree wherever they can.

    Both are optimal triangulations of their ring over its vertices
    (Klincsek's dynamic programme over the sub-polygons ``i..j``, O(K^3)
    arithmetic in O(K) numpy steps; the tables are kept by diagonal,
    ``table[j - i, i]``, so that every step reads strided views of them
    and gathers nothing) for one sum of costs per triangle
    ``(i, k, j)``: a triangle of both rings costs its log badness
    ``log((l1^2 + l2^2 + l3^2) / (4 sqrt(3) area))`` in the one plus that
    in the other; a triangle of one ring only (a side is no interior chord
    of the other) costs twice its own log badness plus :data:`UNSHARED`.
    Both programmes minimise the same costs, so where the cheapest is a
    triangulation of both they find the same one and the overlay adds
    nothing there; a triangle of one ring only is taken where sharing
    would cost a sliver worse than ``exp(UNSHARED)`` times, and the overlay
    puts crossings there. ``UNSHARED = 8`` was measured on the 80 dev pairs
    (sederberg's correspondence): 2676 crossings in all and the thinnest
    triangle 2.7e-8 of its shape's area after :func:`improve_triangles`,
    against 5588 and 2.8e-10 with 4, 1584 and the same 2.7e-8 with 16
    (but a worse median triangle), 1196 and 3.6e-19 when sharing comes
    first whatever it costs; constrained Delaunay triangulations of each
    (:func:`polygon_triangles`) give 43318 crossings and 2.0e-11.

    Returns
    -------
    fa, fb : (K - 2, 3) int64
        Counter-clockwise triangles over the indices ``0..K-1``.
    """
    k = len(p)
    rings = {}
    for key, ring, edges in (("a", p, edges_p), ("b", q, edges_q)):
        dx = ring[None, :, 0] - ring[:, None, 0]  # dx[i, j]: x of ring[j] - ring[i]
        dy = ring[None, :, 1] - ring[:, None, 1]
        rings[key] = (_by_diagonal(interior_diagonals(ring, edges), False),
                      _by_diagonal(dx, 0.0), _by_diagonal(dy, 0.0),
                      _by_diagonal(dx * dx + dy * dy, 0.0))
    cost = {"a": np.full((k, k), np.inf), "b": np.full((k, k), np.inf)}  # cost[j - i, i]
    split = {"a": np.zeros((k, k), np.int64), "b": np.zeros((k, k), np.int64)}
    for c in cost.values():
        c[1, :k - 1] = 0.0
    norm = 4 * np.sqrt(3)
    for gap in range(2, k):
        cols = np.arange(k - gap)
        inside, bad = {}, {}
        for key, (valid, dx, dy, d2) in rings.items():
            v1, v2, v3 = _windows(valid, gap)
            x1, _, x3 = _windows(dx, gap)
            y1, _, y3 = _windows(dy, gap)
            s1, s2, s3 = _windows(d2, gap)
            area = 0.5 * (x1 * y3 - y1 * x3)  # of (i, m, j): (m - i) x (j - i)
            with np.errstate(divide="ignore", invalid="ignore"):
                log_bad = np.log((s1 + s2 + s3) / (norm * area))
            inside[key] = v1 & v2 & v3
            bad[key] = np.where(inside[key] & (area > 0), log_bad, np.inf)
        shared = inside["a"] & inside["b"]
        both = bad["a"] + bad["b"]
        for key in ("a", "b"):
            c1, c2, _ = _windows(cost[key], gap)
            tri = np.where(shared, both, 2 * bad[key] + UNSHARED)
            total = np.where(inside[key], c1 + c2 + tri, np.inf)
            best = np.argmin(total, axis=0)
            cost[key][gap, cols] = total[best, cols]
            split[key][gap, cols] = best + 1
    if not (np.isfinite(cost["a"][k - 1, 0]) and np.isfinite(cost["b"][k - 1, 0])):
        raise CompatibleTriangulationError("triangulation: no triangulation over the ring's "
                                           "vertices was found (internal error)")
    return _backtrack(split["a"], k), _backtrack(split["b"], k)


def _positive(points, faces) -> np.ndarray:
    from mesh3d.predicates import orient2d

    return orient2d(points[faces[:, 0]], points[faces[:, 1]], points[faces[:, 2]]) > 0


def _mapped(ids, weights, points):
    """Points ``sum_k weights[:, k] * points[ids[:, k]]`` (barycentric places)."""
    return ((weights[:, 0, None] * points[ids[:, 0]] + weights[:, 1, None] * points[ids[:, 1]])
            + weights[:, 2, None] * points[ids[:, 2]])


def compatible_triangulation(source, target, correspondence_method: str = "sederberg",
                             triangulation: str = "joint", improve: bool = True,
                             **options) -> CompatibleTriangulation:
    """A compatible triangulation of two simple polygons (see the module notes for the steps).

    Parameters
    ----------
    source, target : (N, 2) array-like or shapely.geometry.Polygon
        Simple polygons (no holes, one piece).
    correspondence_method : {'sederberg', 'merging'}
        The outline correspondence (:func:`outline_pairs`); ``options`` go to it.
    triangulation : {'joint', 'delaunay'}
        How each polygon is triangulated before the overlay:
        ``'joint'`` (:func:`joint_triangles`) the two agree wherever a
        triangle fits both polygons, so the overlay adds few crossings;
        ``'delaunay'`` each on its own, shapely's constrained Delaunay
        triangulation (:func:`polygon_triangles`), as the thesis does.
    improve : bool
        After the overlay, flip edges and merge crossing vertices into
        neighbours, in both shapes at once, where that makes the worst
        triangles better (:mod:`growmorph.baselines._slivers`): the overlay's
        slivers would otherwise make ill-conditioned affine maps.

    Returns
    -------
    CompatibleTriangulation
        Outline point ``k`` is the ``k``-th corresponding pair.

    Raises
    ------
    UnsupportedShapeError
        A shape with holes or several pieces.
    CompatibleTriangulationError
        A triangle came out flat or clockwise in either polygon (checked
        exactly), or two outline points coincide.

    Examples
    --------
    >>> ct = compatible_triangulation([[0, 0], [2, 0], [2, 2], [0, 2]],
    ...                               [[0, 0], [3, 0], [3, 1], [0, 1]])
    >>> ct.faces.shape[1], len(ct.boundary), ct.source_points.shape == ct.target_points.shape
    (3, 4, True)
    """
    from mesh3d.overlay import overlay_triangulations

    check_choice("triangulation", triangulation, TRIANGULATIONS)
    if not (is_simple(source) and is_simple(target)):
        raise UnsupportedShapeError(
            "compatible triangulations take two simple polygons (no holes, one piece each): "
            "a polygon with holes is no disc, and the overlay maps discs")
    a, b = as_ring(source, "source"), as_ring(target, "target")
    p, q, u = outline_pairs(a, b, correspondence_method, **options)
    if triangulation == "joint":
        fa, fb = joint_triangles(p, q, input_edges(p, a), input_edges(q, b))
    else:
        fa, fb = polygon_triangles(p), polygon_triangles(q)
    angle = 2 * np.pi * u
    circle = np.column_stack([np.cos(angle), np.sin(angle)])
    ov = overlay_triangulations(circle, fa, circle, fb)
    k = len(p)
    if not (np.array_equal(ov.a_vertex[:k], np.arange(k))
            and np.array_equal(ov.b_vertex[:k], np.arange(k))):
        raise CompatibleTriangulationError("overlay: the outline points were renumbered "
                                           "(internal error)")
    pa = _mapped(ov.a_ids, ov.a_weights, p)
    pb = _mapped(ov.b_ids, ov.b_weights, q)
    pa[:k], pb[:k] = p, q  # the outline exactly
    faces = np.asarray(ov.faces, dtype=np.int64)
    for name, pts in (("source", pa), ("target", pb)):
        bad = np.flatnonzero(~_positive(pts, faces))
        if len(bad):
            raise CompatibleTriangulationError(
                f"compatible triangulation: {len(bad)} of {len(faces)} triangles are flat or "
                f"clockwise in the {name} (first {bad[:5].tolist()}): crossings too close "
                "together for floating point; try correspondence_method='merging' or "
                "'sederberg' (the other one)")
    n_crossings = len(pa) - k
    flips = collapses = 0
    if improve:
        faces, pa, pb, flips, collapses = improve_triangles(faces, pa, pb, k)
    return CompatibleTriangulation(faces, pa, pb, np.arange(k), u, fa, fb, n_crossings,
                                   flips, collapses, correspondence_method)


def triangle_areas(points, faces) -> np.ndarray:
    """Signed areas of triangles (positive counter-clockwise)."""
    e1 = points[faces[:, 1]] - points[faces[:, 0]]
    e2 = points[faces[:, 2]] - points[faces[:, 0]]
    return 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])

