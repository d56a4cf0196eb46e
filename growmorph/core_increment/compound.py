"""Core-increment for shapes with holes and several pieces (beyond the thesis).

The thesis grows one simple polygon out of another (8.2). A shape with
holes, or of several pieces, is reduced here to morphs of single rings that
never meet, by nesting and by time:

1. **Nesting.** Every ring of a shape is a node of a forest: depth 0 are
   the exteriors of the pieces that lie in no hole, their holes are at
   depth 1, a piece inside a hole (the dot of a target symbol) at depth 2,
   and so on. A ring stands for the region it encloses, its *filled
   outline*; a hole is handled as the region it cuts out.
2. **Pairing, level by level.** The top-level exteriors of source and
   target are paired by an assignment that maximises the area their filled
   outlines share (:func:`scipy.optimize.linear_sum_assignment`); within a
   pair, the children (holes, then pieces inside paired holes) are paired
   the same way, counting only the area inside the parent pair's core.
   Only overlapping rings pair; exteriors pair with exteriors, holes with
   holes.
3. **A pair** is morphed by single-ring core-increment of its filled
   outlines (:func:`growmorph.core_increment.core_increment`, the
   sequential schedule): an exterior withers into the core of the two
   pieces and grows out of it; a hole shrinks into the core of the two
   holes (material fills it) and grows out of it. A hole of both shapes
   that coincides is a pair without parts: it stays where it is. A pair
   whose core does not lie within its parent pair's core, or that
   core-increment refuses (the outlines only touch, their core has a hole)
   is unpaired instead.
4. **An unpaired ring** collapses into a point, so the vertex count stays
   constant (a collapsed ring is absent: it fills nothing): a source ring
   shrinks into it, a target ring is born from it. The point is the pole
   (the inside point farthest from the outline, shapely's ``polylabel``) of
   the ring's *kernel*, the points from which the whole ring is visible;
   the ring then shrinks by a homothety about it, each frame a scaled copy
   inside the ring. A ring with an empty kernel (not star-shaped) first
   withers by geodesic growth into a small octagon about its pole (the
   containment case: the octagon is the core; or, when that does not
   certify, by ``auto`` into a small triangle on one of its longest edges),
   and the seed then shrinks by a homothety (the last :data:`SEED_SHARE`
   of its time). A ring's unpaired descendants collapse with it, before it.
5. **Time.** Vanishing runs from the deepest level outwards, then growing
   from the top level inwards: phases ``V_D, ..., V_0, G_0, ..., G_D`` of
   equal length (phases in which nothing moves are dropped). At any time
   only rings of one depth move, each within its own filled outline: the
   rings inside it have already shrunk into its core (or collapsed), the
   ring around it is at rest and encloses it. For one pair of simple
   polygons this is the sequential schedule.

A piece that overlaps nothing of the other shape is unpaired: it shrinks
into (or grows from) its own pole. Travelling to the nearest core instead
is not offered.
"""

from dataclasses import dataclass, field

import numpy as np
import shapely
from shapely.geometry import Polygon

from ..errors import GrowmorphError, InvalidOptionError
from ..geometry import pole
from ..geometry import resample as resample_ring
from ..morphs import PathMorph
from ..paths import VertexPaths
from ..shapes import as_polygons, stack_rings
from ..tolerance import scale_of, tol
from .growing import GrowthPaths
from .merger import block_times

__all__ = ["RingPlan", "core_increment_rings", "resample_length"]


@dataclass(eq=False)  # nodes are compared by identity
class _Node:
    """One ring of a shape in the nesting forest."""

    ring: np.ndarray  # counter-clockwise outline of the region it encloses
    hole: bool
    index: int  # which input ring (per polygon: exterior, then holes)
    children: list = field(default_factory=list)
    depth: int = 0

    @property
    def polygon(self) -> Polygon:
        return Polygon(self.ring)


@dataclass(frozen=True)
class RingPlan:
    """How one ring of the morph moves (``m.meta["ring_plan"]``, one per ring).

    Attributes
    ----------
    kind : {'exterior', 'hole'}
    depth : int
        Nesting depth (0: top-level exteriors, 1: their holes ...).
    source, target : int or None
        Input ring indices (per polygon its exterior, then its holes;
        ``None``: the ring is absent there, collapsed to ``point``).
    motion : {'core-increment', 'homothety', 'seed'}
    point : (2,) float or None
        Where an unpaired ring is collapsed.
    windows : dict
        ``'vanish'``/``'grow'`` -> (t0, t1): when the ring moves.
    morph : PathMorph or None
        The single-ring core-increment morph of a pair, or of a ring into
        its seed (its decomposition, part methods, certificate), in its own time.
    """

    kind: str
    depth: int
    source: int | None
    target: int | None
    motion: str
    point: tuple | None
    windows: dict
    morph: PathMorph | None = field(default=None, repr=False)


def _forest(polygons) -> list:
    """The roots of the nesting forest of a shape's polygons (depths set)."""
    pieces, inside, index = [], [], 0
    for poly in polygons:
        inside.append(poly.polygon().representative_point())
        node = _Node(poly.exterior, False, index)
        index += 1
        for h in poly.holes:
            node.children.append(_Node(np.ascontiguousarray(h[::-1]), True, index))
            index += 1
        pieces.append(node)
    holes = [h for p in pieces for h in p.children]
    roots = []
    for piece, point in zip(pieces, inside):
        around = [h for h in holes if h not in piece.children and h.polygon.contains(point)]
        if around:  # the smallest hole around it is its parent
            min(around, key=lambda h: h.polygon.area).children.append(piece)
        else:
            roots.append(piece)

    def set_depth(node, d):
        node.depth = d
        for c in node.children:
            set_depth(c, d + 1)

    for r in roots:
        set_depth(r, 0)
    return roots


def _pairs(nodes_a, nodes_b, within, scale) -> list:
    """Pairs ``(i, j)`` of overlapping rings by the largest shared area inside ``within``."""
    if not nodes_a or not nodes_b:
        return []
    from scipy.optimize import linear_sum_assignment

    pa = np.array([n.polygon for n in nodes_a], dtype=object)
    pb = np.array([n.polygon for n in nodes_b], dtype=object)
    shared = shapely.intersection(pa[:, None], pb[None, :])
    if within is not None:
        shared = shapely.intersection(shared, within)
    overlap = shapely.area(shared)
    rows, cols = linear_sum_assignment(-overlap)
    floor = tol.area * scale ** 2
    return [(int(i), int(j)) for i, j in zip(rows, cols) if overlap[i, j] > floor]


def _kernel_pole(ring, scale):
    """A point from which the whole ring is visible, far from its outline; or None.

    The kernel is the ring's polygon cut by the inner half-planes of the
    edges at reflex vertices (the other edges cannot cut it).
    """
    poly = Polygon(ring)
    prv, nxt = np.roll(ring, 1, axis=0), np.roll(ring, -1, axis=0)
    d_in, d_out = ring - prv, nxt - ring
    turn = d_in[:, 0] * d_out[:, 1] - d_in[:, 1] * d_out[:, 0]
    reflex = np.flatnonzero(turn < -tol.collinear * scale ** 2)
    kernel = poly
    if len(reflex):
        starts = np.concatenate([prv[reflex], ring[reflex]])
        ends = np.concatenate([ring[reflex], nxt[reflex]])
        d = ends - starts
        d /= np.maximum(np.hypot(d[:, 0], d[:, 1]), 1e-300)[:, None]
        big = 4.0 * scale
        left = np.column_stack([-d[:, 1], d[:, 0]])
        a, b = starts - big * d, ends + big * d
        quads = np.stack([a, b, b + big * left, a + big * left], axis=1)
        halves = shapely.polygons(quads)
        kernel = shapely.intersection_all(np.concatenate([[poly], halves]))
    if kernel.is_empty or kernel.area <= tol.area * scale ** 2 * 1e3:
        return None
    if kernel.geom_type != "Polygon":
        kernel = max(shapely.get_parts(kernel), key=lambda g: g.area)
    return pole(kernel, scale)


#: Share of an unpaired ring's time spent shrinking its seed into the point.
SEED_SHARE = 0.2
#: Seed radius, as a share of the distance from the pole to the outline.
SEED_SIZE = 0.5
#: Where in its own time the withering into the seed is stopped.
SEED_STOP = 1.0 - 1e-3


def _truncated(vp: VertexPaths, stop: float):
    """(times, points, counts) of the paths up to ``stop``, the last knot at ``stop``."""
    n, k = vp.times.shape
    here = vp.evaluate([stop])[0]
    keep = (vp.times < stop) & (np.arange(k)[None, :] < vp.counts[:, None])
    counts = keep.sum(axis=1) + 1
    times = np.full((n, k + 1), stop)
    points = np.repeat(here[:, None], k + 1, axis=1)
    times[:, :k][keep], points[:, :k][keep] = vp.times[keep], vp.points[keep]
    return times, points, counts


def _collapse(ring, scale, options, vanish: bool):
    """Paths of a ring into one point (``vanish``) or out of it: (block in ring order,
    point, motion, morph)."""
    point = _kernel_pole(ring, scale)
    if point is not None:
        pts = np.stack([np.repeat(point[None], len(ring), 0), ring], axis=1)
        g = GrowthPaths(pts, np.full(len(ring), 2, np.int64))
        return block_times(g, "steps", vanish, (0.0, 1.0)), point, "homothety", None
    from . import core_increment

    # Not star-shaped: wither into a small octagon about the pole (one shape
    # inside the other: core-increment's containment case), then shrink that.
    # The user's method is not used here: the seed is ours, not a part.
    poly = Polygon(ring)
    point = pole(poly, scale)
    inradius = poly.exterior.distance(shapely.Point(point))
    angles = np.arange(8) * (np.pi / 4)
    octagon = np.column_stack([np.cos(angles), np.sin(angles)])
    # Geodesic growth inflates from the whole octagon (no cut); if it does
    # not certify, a triangle on the longest edge that fits is the seed: a
    # part on a chain, no containment, and auto takes it from there.
    m = core_increment(ring, point + SEED_SIZE * inradius * octagon,
                       **{**options, "method": "geodesic"})
    if not m.meta["certified"]:
        triangle = _edge_triangle(ring, poly)
        if triangle is not None:
            m = core_increment(ring, triangle, **{**options, "method": "auto"})
            point = triangle.mean(axis=0)
    # Stop just short of the seed: geodesic riders settle onto their
    # neighbours in a last instant, which a homothety would stretch out.
    t, p, c = _truncated(m.paths, SEED_STOP)
    n, k = t.shape
    times = np.ones((n, k + 1))
    points = np.repeat(point[None, None], n, 0).repeat(k + 1, 1)
    times[:, :k] = t * ((1.0 - SEED_SHARE) / SEED_STOP)
    points[:, :k] = p
    past = np.arange(k + 1)[None, :] >= c[:, None]
    times[past], points[past] = 1.0, point
    vanishing = (times, points, c + 1)
    return (vanishing if vanish else _reversed_block(vanishing)), point, "seed", m


def _edge_triangle(ring, poly):
    """A small triangle inside ``poly`` on one of its longest edges, or None."""
    nxt = np.roll(ring, -1, axis=0)
    d = nxt - ring
    lengths = np.hypot(d[:, 0], d[:, 1])
    for i in np.argsort(-lengths, kind="stable")[:8]:
        u, v = ring[i], nxt[i]
        inward = np.array([-d[i, 1], d[i, 0]]) / lengths[i]  # left of a counter-clockwise edge
        for h in (0.5, 0.25, 0.1):
            tri = np.array([u, v, 0.5 * (u + v) + h * lengths[i] * inward])
            if poly.covers(Polygon(tri)):
                return tri
    return None


def _reversed_block(block):
    """A growing block played backwards in [0, 1] (knots reversed per path)."""
    t, p, c = block
    n, k = t.shape
    q = np.arange(k)[None, :]
    idx = np.maximum(c[:, None] - 1 - q, 0)
    rows = np.arange(n)[:, None]
    return 1.0 - t[rows, idx], p[rows, idx], c


class _Builder:
    """Collects the rings of the morph with their local timings, then places them in time."""

    def __init__(self, options, scale):
        self.options = options
        self.scale = scale
        self.rings = []  # (block, hole, kinds, plan fields)

    def pair(self, a: _Node, b: _Node, parent_core):
        """Morph a pair; returns its core polygon, or None if it is not a pair after all."""
        from . import core_increment

        try:
            m = core_increment(a.ring, b.ring, **self.options)
        except GrowmorphError:
            return None
        dec = m.meta["decomposition"]
        core = Polygon(dec.core)
        if parent_core is not None and not parent_core.buffer(
                1e-9 * self.scale).covers(core):
            return None
        kinds = {p.kind for p in dec.parts}
        p = m.paths
        self.rings.append(((p.times, p.points, p.counts), a.hole, kinds,
                           dict(kind="hole" if a.hole else "exterior", depth=a.depth,
                                source=a.index, target=b.index, motion="core-increment",
                                point=None, morph=m)))
        return core

    def unpaired(self, node: _Node, vanish: bool):
        """Collapse a ring and everything inside it (source) or grow them (target)."""
        block, point, motion, m = _collapse(node.ring, self.scale, self.options, vanish)
        self.rings.append((block, node.hole, {"vanish" if vanish else "grow"},
                           dict(kind="hole" if node.hole else "exterior", depth=node.depth,
                                source=node.index if vanish else None,
                                target=None if vanish else node.index, motion=motion,
                                point=tuple(point.tolist()), morph=m)))
        for c in node.children:
            self.unpaired(c, vanish)

    def match(self, nodes_a, nodes_b, parent_core):
        """Pair two lists of sibling rings and recurse into the pairs."""
        done_a, done_b = set(), set()
        for i, j in _pairs(nodes_a, nodes_b, parent_core, self.scale):
            core = self.pair(nodes_a[i], nodes_b[j], parent_core)
            if core is None:
                continue
            done_a.add(i)
            done_b.add(j)
            self.match(nodes_a[i].children, nodes_b[j].children, core)
        for i, n in enumerate(nodes_a):
            if i not in done_a:
                self.unpaired(n, True)
        for j, n in enumerate(nodes_b):
            if j not in done_b:
                self.unpaired(n, False)

    def phases(self):
        """``(kind, depth) -> (t0, t1)`` for the phases in which something moves."""
        used = {(k, r[3]["depth"]) for r in self.rings for k in r[2]}
        deepest = max([d for _, d in used], default=0)
        order = [("vanish", d) for d in range(deepest, -1, -1)] + \
                [("grow", d) for d in range(deepest + 1)]
        order = [o for o in order if o in used]
        n = len(order)
        return {o: (k / n, (k + 1) / n) for k, o in enumerate(order)}

    def assemble(self):
        """(VertexPaths, ring slices, plans) of all rings in global time."""
        windows = self.phases()
        blocks, plans = [], []
        for (t, p, c), hole, kinds, about in self.rings:
            d = about["depth"]
            t = _place(t, p, c, kinds, windows.get(("vanish", d)), windows.get(("grow", d)))
            if hole:  # computed as the region it encloses: back to clockwise
                t, p, c = t[::-1], p[::-1], c[::-1]
            blocks.append((t, p, c))
            plans.append(RingPlan(windows={k: windows[(k, d)] for k in kinds}, **about))
        k = max(t.shape[1] for t, _, _ in blocks)
        m = sum(len(c) for _, _, c in blocks)
        times, points = np.empty((m, k)), np.empty((m, k, 2))
        counts = np.empty(m, np.int64)
        slices, r = [], 0
        for t, p, c in blocks:
            n, kk = t.shape
            times[r:r + n, :kk], times[r:r + n, kk:] = t, t[:, -1:]
            points[r:r + n, :kk], points[r:r + n, kk:] = p, p[:, -1:]
            counts[r:r + n] = c
            slices.append((r, r + n))
            r += n
        return VertexPaths(times, points, counts), tuple(slices), plans


def _place(t, p, c, kinds, vanish, grow):
    """Knot times of one ring, from its own [0, 1] into its phases.

    A ring with both kinds of parts ran vanishing in [0, 1/2] and growing
    in [1/2, 1] (the sequential schedule): each vertex is mapped by the
    window of what it does (its last knot at or before 1/2: vanishing).
    """
    def affine(x, window):
        lo, hi = window
        return lo + (hi - lo) * x

    if not kinds:  # nothing moves
        return t
    if kinds == {"vanish"}:
        return affine(t, vanish)
    if kinds == {"grow"}:
        return affine(t, grow)
    last = t[np.arange(len(c)), c - 1]
    early = (last <= 0.5)[:, None]
    return np.where(early, affine(2.0 * t, vanish), affine(2.0 * t - 1.0, grow))


def core_increment_rings(source, target, method: str = "auto", *, projection_steps: int = 1,
                         resample=None, timing: str = "steps", interpolation: str = "linear",
                         schedule: str | None = None) -> PathMorph:
    """Core-increment morph of shapes with holes and several pieces (see the module notes).

    Parameters
    ----------
    source, target : shapely Polygon (holes allowed), MultiPolygon or (N, 2) array
    method, projection_steps, timing, interpolation
        As for :func:`growmorph.core_increment.core_increment`, used for every
        pair of rings.
    resample : None, 'auto' or float
        Subdivide every ring first (``'auto'``: the mean edge length of all rings).
    schedule : None or 'sequential'
        Rings are always scheduled by depth; within a pair the vanishing
        parts run before the growing ones.

    Returns
    -------
    PathMorph
        With ``m.rings`` (exteriors counter-clockwise, holes clockwise),
        ``meta["ring_plan"]``: one :class:`RingPlan` per ring, and
        ``meta["source_rings"]``/``meta["target_rings"]``: where each input
        ring is in ``m.source``/``m.target`` (the numbering of ``RingPlan.source``).

    Examples
    --------
    A square with a square hole, and a shifted copy:

    >>> from shapely.geometry import Polygon
    >>> a = Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (1, 3), (3, 3), (3, 1)]])
    >>> from shapely import affinity
    >>> m = core_increment_rings(a, affinity.translate(a, 1, 0), method="geodesic")
    >>> [p.kind for p in m.meta["ring_plan"]], len(m.rings)
    (['exterior', 'hole'], 2)
    >>> abs(m.geometry(1.0).area - a.area) < 1e-9
    True
    """
    if schedule not in (None, "sequential"):
        raise InvalidOptionError(
            f"schedule: shapes with holes or several pieces always run vanishing first "
            f"(None or 'sequential'), got {schedule!r}")
    a = as_polygons(source, "source")
    b = as_polygons(target, "target")
    every = [r for poly in (*a, *b) for r in (poly.exterior, *poly.holes)]
    scale = scale_of(*every)
    length = resample_length(resample, every)
    if length is not None:
        a, b = (tuple(type(p)(resample_ring(p.exterior, length),
                              tuple(resample_ring(h, length) for h in p.holes)) for p in s)
                for s in (a, b))
    options = dict(method=method, projection_steps=projection_steps, timing=timing,
                   interpolation=interpolation, schedule="sequential")
    builder = _Builder(options, scale)
    builder.match(_forest(a), _forest(b), None)
    paths, slices, plans = builder.assemble()
    src, src_rings = stack_rings([r for poly in a for r in (poly.exterior, *poly.holes)])
    tgt, tgt_rings = stack_rings([r for poly in b for r in (poly.exterior, *poly.holes)])
    meta = {"ring_plan": plans, "schedule": "sequential",
            "source_rings": src_rings, "target_rings": tgt_rings,
            "options": {"method": method, "projection_steps": projection_steps,
                        "resample": resample, "timing": timing,
                        "interpolation": interpolation, "schedule": schedule}}
    return PathMorph(src, tgt, paths, method, interpolation, meta, rings=slices)


def resample_length(resample, rings):
    """The edge length asked for by ``resample`` (None: no resampling)."""
    if resample is None or resample is False:
        return None
    if isinstance(resample, str):
        if resample != "auto":
            raise InvalidOptionError(
                f"resample: expected None, 'auto' or an edge length, got {resample!r}")
        edges = [np.linalg.norm(np.diff(np.vstack([r, r[:1]]), axis=0), axis=1) for r in rings]
        return float(np.concatenate(edges).mean())
    try:
        return float(resample)
    except (TypeError, ValueError) as err:
        raise InvalidOptionError(
            f"resample: expected None, 'auto' or an edge length, got {resample!r}") from err
