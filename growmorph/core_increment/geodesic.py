"""Geodesic growing: every free vertex travels along its shortest path inside the part.

The thesis (9.2) asks for growth formulated in terms of differential
geometry. Here a part P with contact chain C0 grows as the sublevel set of the
distance to C0 measured inside P: at growth radius ``r`` the frame is
``{x in P : d_P(x, C0) <= r}``, sampled by the vertices of C1.

- Every vertex of C1 travels along its shortest path inside P from C0. Such a
  path is a polyline that bends at reflex vertices of P and leaves C0 either
  perpendicularly from an edge or from a vertex (the source is the whole
  chain, interior points of its edges included). At radius ``r`` the vertex
  sits at arc length ``r`` along its path, or at its final place if that is
  nearer than ``r``. Shortest paths from one source do not cross, so the
  vertices keep their order along the front.
- Every vertex of C0 between the intersection vertices must be where some
  path starts, or the collapsed part would not be the core exactly. Where no
  C1 vertex has its foot there: at a reflex corner of P a point of C1 is
  inserted where the feet pass over it (found by bisection along C1: feet
  move monotonically along C0 as one walks along C1); it lies in the
  corner's fan, and its own shortest path starts at the corner. At a convex
  corner the feet jump over it; its vertex slides along C0 to the foot of
  its nearer neighbour on the front in a vanishing instant and then rides
  that neighbour's path exactly (the corner of the front is cut by a chord
  there, which stays inside P).
- Vertices whose paths are one motion (the same line, direction and radius
  along it) share their knots, so stacked vertices coincide to the last bit:
  GEOS calls a zigzag of rounding size invalid.
- C1 is densified first (no edge longer than ``spacing``) so that the chords
  between neighbouring vertices on the front stay inside P. That is not
  proved here; it is checked: ``auto`` certifies the merged morph with
  :func:`growmorph.validity` and retries with a denser C1 where that fails,
  and the tests check GEOS validity of the frames on random pairs.
- Timing is the radius itself: knot ``q`` of a path carries its arc length
  from C0 (``GrowthPaths.radii``), and the part's time is ``r / r_max``, so
  the front moves at one speed everywhere, whatever ``timing`` says.
- A part around the whole core (one shape inside the other, ``closed=True``)
  inflates from the whole core outline: C0 is the closed core ring, the
  moving vertices are the outer ring's, and no fixed vertex stays on the cut.

Shortest paths are exact up to rounding: Dijkstra (``scipy.sparse.csgraph``)
over the visibility graph of P's reflex vertices, with a super-source joined
to each node by its straight distance to the nearest visible point of C0.
Visibility is decided by compiled loops (:mod:`._geodesic_kernels`, the same
arithmetic as the array code they replaced, bit for bit): the interior wedges
at the segment's ends, orientation tests against the edges of P whose boxes
meet the segment, and the wedges at boundary vertices it passes through. Only
bent paths that could be shorter than the straight one are tested, shortest
first.

A part grows in two compiled calls (:mod:`._geodesic_part`): one from its
chains to its flat paths, one for the knot sharing and the padding, with
numpy's ``arctan2`` between them (the motions' keys); a morph's parts grow
in one batch of those two calls (:func:`geodesic_parts`). The array code below
(``_Region``, ``_Source``, ``_Field`` and the functions around them, run by
``_geodesic_arrays``) is what those calls do, step by step and bit for bit:
it grows the parts the compiled calls leave to it (a region with two equal
vertices) and is the tests' oracle for them; scipy's Dijkstra serves node
graphs beyond ``_DENSE_NODES``.
"""

import bisect

import numpy as np

from ..tolerance import TINY, scale_of
from ._geodesic_kernels import (
    bent_feet_compiled,
    chain_roots_compiled,
    corner_search_compiled,
    node_graph_compiled,
    padded_paths_compiled,
    relax_dense_compiled,
    shared_knots_compiled,
    straight_feet_compiled,
    visible_segments_compiled,
)
from ._geodesic_part import (
    DEGENERATE,
    DONE,
    LARGE_GRAPH,
    NODE_GRAPH,
    NODE_SOURCE,
    UNSURE_ORIENTATION,
    grow_part_compiled,
    grow_parts_compiled,
    part_graph_compiled,
    part_paths_compiled,
    shared_padded_compiled,
    shared_padded_parts_compiled,
    vertex_order_compiled,
)
from .growing import GrowthPaths

__all__ = ["DEFAULT_SPACING", "geodesic", "geodesic_parts"]

#: Default C1 densification: no C1 edge longer than this share of the part's size.
DEFAULT_SPACING = 1 / 24
#: Up to this many reflex vertices, shortest paths relax densely in numpy.
_DENSE_NODES = 64
#: Bisection steps for the C1 point where the feet pass over a C0 vertex.
_BISECTIONS = 18
_TWO_PI = 2.0 * np.pi


def _cross(u, v):
    return u[..., 0] * v[..., 1] - u[..., 1] * v[..., 0]


_NO_WEDGE = np.zeros((0, 2))


def _points(x) -> np.ndarray:
    """``(n, 2)`` float64, C-contiguous: the layout the compiled loops take."""
    return np.ascontiguousarray(x, dtype=np.float64)


def _wedge_args(w):
    """``(known, out, in)`` arguments of a compiled loop for wedges ``w`` (or None)."""
    if w is None:
        return False, _NO_WEDGE, _NO_WEDGE
    return True, _points(w[0]), _points(w[1])


class _Region:
    """The part as rings with the interior on their left, for visibility tests."""

    def __init__(self, rings, scale):
        self.scale = scale
        a, nxt, prv = [], [], []
        start = 0
        for r in rings:
            n = len(r)
            a.append(r)
            idx = np.arange(n) + start
            nxt.append(np.concatenate([idx[1:], idx[:1]]))  # np.roll, without its overhead
            prv.append(np.concatenate([idx[-1:], idx[:-1]]))
            start += n
        self.v = np.concatenate(a)
        self.next = np.concatenate(nxt)
        self.prev = np.concatenate(prv)
        self.ea = self.v
        self.eb = self.v[self.next]
        self.eps_len = 1e-10 * scale
        self.eps_area = 1e-10 * scale * scale
        d_out = self.eb - self.v
        d_in = self.v[self.prev] - self.v
        self.turn = _cross(self.v - self.v[self.prev], d_out)
        self.elo = np.minimum(self.ea, self.eb)
        self.ehi = np.maximum(self.ea, self.eb)
        self.wedge_out, self.wedge_in = d_out, d_in
        self._keys = self._order = None
        # the region as the compiled visibility tests take it
        self.kernel_args = (np.hstack([self.ea, self.eb, self.elo, self.ehi, d_out, d_in]),
                            float(self.eps_len), float(self.eps_area))

    def locate(self, query) -> np.ndarray:
        """Index of the region vertex each query point is, exactly; -1 where none.

        The chains are cut from the region's own rings and densified with the
        old vertices kept bit for bit, so exact matching finds them; points
        between vertices are no vertex.
        """
        if self._keys is None:
            keys = self.v[:, 0] + 1j * self.v[:, 1]
            self._order = np.argsort(keys)
            self._keys = keys[self._order]
        q = np.asarray(query, np.float64)
        q = q[:, 0] + 1j * q[:, 1]
        pos = np.minimum(np.searchsorted(self._keys, q), len(self._keys) - 1)
        return np.where(self._keys[pos] == q, self._order[pos], -1)

    def reflex(self) -> np.ndarray:
        """Indices of vertices where the interior angle exceeds 180 degrees."""
        return np.flatnonzero(self.turn < -self.eps_area)

    @staticmethod
    def _in_wedge(d, w_out, w_in, tol=1e-9):
        """Whether ``d`` lies in the closed wedges swept CCW from ``w_out`` to ``w_in``."""
        base = np.arctan2(w_out[..., 1], w_out[..., 0])
        span = np.mod(np.arctan2(w_in[..., 1], w_in[..., 0]) - base, _TWO_PI)
        span = np.where(span < tol, _TWO_PI, span)  # a zero-width spike of P: all around
        ang = np.mod(np.arctan2(d[..., 1], d[..., 0]) - base, _TWO_PI)
        ang = np.where(ang > _TWO_PI - tol, 0.0, ang)
        return ang <= span + tol

    def visible(self, p, q, wp=None, wq=None) -> np.ndarray:
        """Whether segments ``p -> q`` lie in the closed region.

        ``wp``/``wq`` are ``(out, in)`` interior wedge directions at the ends
        (on the boundary), or None for an end inside the region. A segment
        that leaves both its ends into the interior wedge, crosses no edge
        properly and passes through no boundary vertex to the outside stays
        inside; only with an end of unknown wedge is its midpoint tested too.
        A segment of rounding size (``eps_len``) is visible wherever it is.
        The tests are compiled loops, one segment at a time
        (:func:`._geodesic_kernels.segment_visible`).
        """
        p, q = _points(p), _points(q)
        return visible_segments_compiled(p, q, *_wedge_args(wp), *_wedge_args(wq),
                                         *self.kernel_args)

    def _covers(self, m):
        """Whether points ``m`` are inside (even-odd) or on the boundary.

        The array form of the compiled test :func:`visible` uses
        (:func:`._geodesic_kernels.covers_point`); tests check both.
        """
        a, b = self.ea[None], self.eb[None]
        e = b - a
        my = m[:, 1][:, None]
        ay, by = a[..., 1], b[..., 1]
        up = (ay <= my) != (by <= my)
        with np.errstate(divide="ignore", invalid="ignore"):
            xi = a[..., 0] + (my - ay) * (b[..., 0] - a[..., 0]) / (by - ay)
        inside = (up & (m[:, 0][:, None] < xi)).sum(axis=1) % 2 == 1
        el2 = np.maximum((e * e).sum(axis=2), TINY)
        t = np.clip(((m[:, None] - a) * e).sum(axis=2) / el2, 0.0, 1.0)
        near = np.hypot(*(a + t[..., None] * e - m[:, None]).transpose(2, 0, 1))
        return inside | (near.min(axis=1) <= self.eps_len)


class _Source:
    """The contact chain C0: clamped projections, arc-length positions."""

    def __init__(self, c0, region: _Region, wedges, agrees: bool):
        c0 = _points(c0)
        self.a = np.ascontiguousarray(c0[:-1])
        self.b = np.ascontiguousarray(c0[1:])
        self.pts = c0
        seg = np.hypot(*(self.b - self.a).T)
        self.sigma = np.concatenate([[0.0], np.cumsum(seg)])  # arc length at each C0 vertex
        self.region = region
        # (out, in) at each C0 vertex, in P's orientation
        self.vertex_wedges = (_points(wedges[0]), _points(wedges[1]))
        self.agrees = bool(agrees)  # C0 runs along P's boundary orientation (P on its left)

    def direct(self, x, wx):
        """Straight distance from ``x`` to the nearest visible point of C0.

        Returns (dist, foot, sigma) with +inf where no point of C0 is visible.
        Each point's candidate feet (its clamped feet on C0's edges) are tried
        nearest first, lowest edge first among equals; the first one it sees
        is taken (:func:`._geodesic_kernels.straight_feet`).
        """
        region = self.region
        vo, vi = self.vertex_wedges
        return straight_feet_compiled(_points(x), *_wedge_args(wx), self.a, self.b, self.agrees,
                                      vo, vi, self.sigma, *region.kernel_args)


class _Field:
    """Geodesic distance to C0 inside P, with the shortest paths."""

    def __init__(self, region: _Region, source: _Source, nodes, points=None, wedges=None):
        """``points`` (with their ``wedges``): points whose straight distances to C0
        are wanted next, computed together with the nodes' (one pass instead of two)."""
        self.region, self.source = region, source
        self.nodes = nodes  # region vertex indices of the reflex vertices
        pts = region.v[nodes]
        wn = (region.wedge_out[nodes], region.wedge_in[nodes])
        self.node_wedges = wn
        r = len(nodes)
        if points is None:
            d0, self.node_foot, self.node_sigma = source.direct(pts, wn)
            self.direct_points = None
        else:
            both = source.direct(np.concatenate([pts, points]),
                                 (np.concatenate([wn[0], wedges[0]]),
                                  np.concatenate([wn[1], wedges[1]])))
            d0, self.node_foot, self.node_sigma = (b[:r] for b in both)
            self.direct_points = tuple(b[r:] for b in both)
        w = node_graph_compiled(pts, *wn, *region.kernel_args)  # visible node pairs: distance
        self.dist, self.pred = _shortest(d0, w)
        self.pts = pts
        self.root = chain_roots_compiled(self.pred)  # the first node of each node's path
        self._chains = {}

    def query(self, x, wx, direct=None):
        """(dist, via, foot, sigma) of points ``x``; ``via`` is the last reflex node or -1.

        ``direct``: their straight (dist, foot, sigma), if known already. A
        bent path via node u is ``|x - u| + D(u)`` long: only nodes that could
        beat the straight distance are tested for visibility, shortest first
        (:func:`._geodesic_kernels.bent_feet`).
        """
        x = _points(x)
        dist, foot, sigma = self.source.direct(x, wx) if direct is None else direct
        if not len(self.nodes):
            return dist, np.full(len(x), -1), foot, sigma
        region = self.region
        return bent_feet_compiled(
            x, *_wedge_args(wx), dist, foot, sigma, self.pts, self.dist, *self.node_wedges,
            self.node_foot, self.node_sigma, self.root, 1e-12 * region.scale, *region.kernel_args)

    def chain(self, k: int) -> list:
        """The nodes of node ``k``'s shortest path, from the one that sees C0 to ``k``."""
        if k not in self._chains:
            up = int(self.pred[k])
            self._chains[k] = (self.chain(up) if up >= 0 else []) + [k]
        return self._chains[k]

    def path(self, x, via, foot):
        """The shortest path of one point: [foot, bends..., x]."""
        bends = self.pts[self.chain(int(via))] if via >= 0 else np.zeros((0, 2))
        return np.concatenate([foot[None], bends, x[None]])

    def paths_radii(self, x, via: int, foot):
        """The shortest paths of points ``x`` (n, 2) bent last at node ``via``, and their
        knots' radii: ``(n, m, 2)`` and ``(n, m)``.

        The radii of the bends are Dijkstra's distances of the nodes, so paths
        through one node share their radii exactly.
        """
        nodes = self.chain(via)
        n, m = len(x), len(nodes) + 2
        pts = np.empty((n, m, 2))
        pts[:, 0], pts[:, 1:-1], pts[:, -1] = foot, self.pts[nodes], x
        rad = np.empty((n, m))
        rad[:, 0], rad[:, 1:-1] = 0.0, self.dist[nodes]
        rad[:, -1] = self.dist[nodes[-1]] + np.hypot(*(x - self.pts[nodes[-1]]).T)
        return pts, rad


def _shortest(d0, w):
    """Shortest distances from a super-source to every node, and predecessors.

    ``d0`` (r,) are the source's edges (inf: none), ``w`` (r, r) the node
    edges. Small graphs (the reflex vertices of one part: a few dozen) relax
    densely in numpy, Bellman-Ford style; larger ones go to
    ``scipy.sparse.csgraph.dijkstra``. Predecessor -1 means straight from C0.
    """
    r = len(d0)
    if r > _DENSE_NODES:
        # scipy only here, for the rare large graph: importing it costs a sixth of a
        # second, and growmorph imports this module with its front
        from scipy.sparse import csr_matrix
        from scipy.sparse.csgraph import dijkstra

        # a sparse graph built from its edges: scipy reads the entries of a dense
        # graph below about 1e-8 as "no edge", so a small part would lose them all
        src = np.flatnonzero(np.isfinite(d0))
        i, j = np.nonzero(np.isfinite(w))
        rows = np.concatenate([np.zeros(len(src), np.int64), 1 + i])
        cols = np.concatenate([1 + src, 1 + j])
        vals = np.maximum(np.concatenate([d0[src], w[i, j]]), TINY)
        graph = csr_matrix((vals, (rows, cols)), shape=(r + 1, r + 1))
        dist, pred = dijkstra(graph, directed=True, indices=0, return_predecessors=True)
        return dist[1:], np.where(pred[1:] > 0, pred[1:] - 1, -1)
    return relax_dense_compiled(np.ascontiguousarray(d0, np.float64),
                                np.ascontiguousarray(w, np.float64))


def _densify(chain, spacing):
    """The open polyline with every edge split into pieces no longer than ``spacing``.

    A chain of one edge is split in two at least: a part needs a moving
    vertex, or it would never appear (or vanish).
    """
    d = np.diff(chain, axis=0)
    pieces = np.maximum(1, np.ceil(np.hypot(d[:, 0], d[:, 1]) / spacing).astype(np.int64))
    if len(d) == 1:
        pieces = np.maximum(pieces, 2)
    start = np.repeat(np.arange(len(d)), pieces)
    frac = (np.arange(pieces.sum()) - np.repeat(np.cumsum(pieces) - pieces, pieces))
    frac = frac / np.repeat(pieces, pieces)
    return np.concatenate([chain[start] + frac[:, None] * d[start], chain[-1:]])


def geodesic(c1, c0, closed: bool = False, spacing: float | None = None,
             density: float = 1.0) -> GrowthPaths:
    """Geodesic growing paths of one part (see the module notes).

    Parameters
    ----------
    c1 : (n1 + 2, 2) float64
        The free chain from ``v_I0`` to ``v_I1`` (for ``closed``: the cut
        chain of a part around the whole core, as :mod:`.decomposition` gives it:
        it starts on the cut, so the first outer vertex's nearest core point is
        ``c0[0]``; the C0 corners are placed along the front from there).
    c0 : (n0 + 2, 2) float64
        The contact chain (for ``closed``: the core ring, closed).
    closed : bool
        The part surrounds the core: grow from the whole core outline.
    spacing : float, optional
        Longest C1 edge after densification (default: ``DEFAULT_SPACING``
        times the part's size, divided by ``density``).
    density : float
        How much denser than the default C1 is sampled (when ``spacing`` is
        not given).

    Returns
    -------
    GrowthPaths
        With ``radii``: each knot's arc length from C0; ``closed`` set for a
        part around the core (its vertices replace the whole core ring).

    Examples
    --------
    A square part on a straight contact chain grows as a rectangle:

    >>> c0 = np.array([[0.0, 0.0], [2.0, 0.0]])
    >>> c1 = np.array([[0.0, 0.0], [0.0, 1.0], [2.0, 1.0], [2.0, 0.0]])
    >>> g = geodesic(c1, c0)
    >>> float(g.radii.max())
    1.0
    """
    c1, c0 = _points(c1), _points(c0)
    given = np.nan if spacing is None else float(spacing)
    setting = (bool(closed), given, DEFAULT_SPACING, float(density))
    rounds = (_BISECTIONS + 1) // 2
    none = np.zeros((0, 2))
    status, flat, v, n_first, chain = grow_part_compiled(c1, c0, *setting, _DENSE_NODES, rounds,
                                                         none, 0, none)
    if status == UNSURE_ORIENTATION:  # a ring of rounding size: numpy's sign decides
        rings, chain = _rings_and_chain(c1, c0, closed)
        status, flat, v, n_first, chain = grow_part_compiled(
            c1, c0, *setting, _DENSE_NODES, rounds, _points(np.concatenate(rings)),
            len(rings[0]), _points(chain))
    if status == DEGENERATE:
        rings = [v[:n_first], v[n_first:]] if closed else [v]
        return _geodesic_arrays(rings, chain, c0, closed, spacing, density)
    if status == LARGE_GRAPH:
        state = part_graph_compiled(v, vertex_order_compiled(v)[0], n_first, c0, chain,
                                    *setting)
        dist, pred = _shortest(state[NODE_SOURCE], state[NODE_GRAPH])
        flat = part_paths_compiled(state, dist, np.asarray(pred, np.int64), rounds)
    pts, rad, owner, n, length, u, scale = flat
    if n == 0:
        return _pad(pts, rad, owner, 0, closed)
    # the steps' directions by numpy's arctan2, as the motions' keys always had
    # them (the compiled loops' atan2 may differ in the last bit)
    out_p, out_r, counts = shared_padded_compiled(pts, rad, owner, length,
                                                  np.arctan2(u[:, 1], u[:, 0]),
                                                  1e-9 * float(scale), n)
    return GrowthPaths(out_p, counts, radii=out_r, closed=closed)


def geodesic_parts(chains, density: float = 1.0) -> list:
    """:func:`geodesic` of many parts at the default spacing (over ``density``):
    ``[GrowthPaths]`` for ``chains``, a sequence of ``(c1, c0, closed)``, the same
    to the bit.

    The parts grow in two compiled calls for all of them
    (:func:`._geodesic_part.grow_parts`, :func:`._geodesic_part.shared_padded_parts`)
    with one numpy ``arctan2`` between, where one call of :func:`geodesic`
    makes two compiled calls and a dozen numpy calls per part: at five
    parts a morph and some sixty knots a part, the calls cost more than the
    growth. The parts those calls leave to the caller (unsure orientation,
    a degenerate region, a large node graph) grow by :func:`geodesic`. A
    part's arrays are views of the tables of the whole batch.
    """
    chains = [(_points(c1), _points(c0), bool(closed)) for c1, c0, closed in chains]
    if not chains:
        return []
    c1s, c0s, closed = zip(*chains)
    status, pts, rad, owner, knot_at, length, u, step_at, n, scale = grow_parts_compiled(
        np.concatenate(c1s), np.array([len(c) for c in c1s]), np.concatenate(c0s),
        np.array([len(c) for c in c0s]), np.array(closed), DEFAULT_SPACING, float(density),
        _DENSE_NODES, (_BISECTIONS + 1) // 2)
    # the steps' directions by numpy's arctan2, as geodesic takes them (elementwise:
    # the same bits in one array as in one per part)
    ang = np.arctan2(u[:, 1], u[:, 0])
    points, radii, counts, knots, row_at = shared_padded_parts_compiled(
        status, pts, rad, owner, knot_at, length, ang, step_at, n, scale)
    out = []
    path_at = 0
    row_at = row_at.tolist()
    for p, (st, rows, k) in enumerate(zip(status.tolist(), n.tolist(), knots.tolist())):
        if st != DONE:
            out.append(geodesic(c1s[p], c0s[p], closed=closed[p], density=density))
        elif rows == 0:
            out.append(_pad(pts[:0], rad[:0], owner[:0], 0, closed[p]))
        else:
            lo, hi = row_at[p], row_at[p + 1]
            out.append(GrowthPaths(points[lo:hi].reshape(rows, k, 2),
                                   counts[path_at:path_at + rows],
                                   radii=radii[lo:hi].reshape(rows, k), closed=closed[p]))
            path_at += rows
    return out


def _rings_and_chain(c1, c0, closed):
    """The part's rings (interior on their left) and the chain its moving vertices
    are sampled from."""
    if closed:
        same_cut = not np.array_equal(c1[1], c1[-2]) or len(c1) < 4
        outer = c1[:-1] if same_cut else c1[1:-2]
        core = c0[:-1]
        rings = [outer, core[::-1]]  # interior on the left: outer CCW, core as a hole
        if _area(outer) < 0:
            rings = [outer[::-1], core]
        return rings, np.concatenate([outer, outer[:1]])
    ring = np.concatenate([c1, c0[-2:0:-1]])
    return [ring if _area(ring) >= 0 else ring[::-1]], c1


def _geodesic_arrays(rings, chain, c0, closed, spacing, density) -> GrowthPaths:
    """:func:`geodesic` by the array code: for a region with two equal vertices, where
    numpy's exact lookup answers in an order the compiled loops cannot repeat; the
    tests' oracle for the compiled part (:mod:`._geodesic_part`)."""
    scale = scale_of(*rings)
    spacing = DEFAULT_SPACING * scale / density if spacing is None else float(spacing)
    region = _Region(rings, scale)

    # wedges at C0's vertices, in the region's orientation
    c0_idx = region.locate(c0)
    c0_agrees = bool(region.next[c0_idx[0]] == c0_idx[1])
    source = _Source(c0, region, (region.wedge_out[c0_idx], region.wedge_in[c0_idx]), c0_agrees)
    # reflex vertices of C0 are nodes too (at distance 0): a point that sees
    # C0 only through such a corner (a reflex end of C0) bends there
    nodes = region.reflex()
    dense = _densify(chain, spacing)
    moving = dense[:-1] if closed else dense[1:-1]
    agrees = _chain_agrees(region, dense)
    wx = _chain_wedges(region, dense, closed, agrees)
    field = _Field(region, source, nodes, moving, wx)
    dist, via, foot, sigma = field.query(moving, wx, field.direct_points)
    lost = ~np.isfinite(dist)
    if lost.any():  # no C0 point visible (rounding at a degenerate contact): the nearest one
        d2 = (moving[lost][:, None] - source.pts[None]) ** 2
        foot[lost] = source.pts[np.argmin(d2.sum(axis=2), axis=1)]
        sigma[lost] = source.sigma[np.argmin(d2.sum(axis=2), axis=1)]
        via[lost] = -1
    # most paths are straight from C0: build those in one go
    straight = np.stack([foot, moving], axis=1)
    lengths = np.hypot(*(moving - foot).T)
    paths = list(straight)
    radii = list(np.column_stack([np.zeros(len(moving)), lengths]))
    bent = np.flatnonzero(via >= 0)
    for node in np.unique(via[bent]):  # points bent at one node share its bends
        rows = bent[via[bent] == node]
        for i, p, r in zip(rows, *field.paths_radii(moving[rows], int(node), foot[rows])):
            paths[i], radii[i] = p, r

    # the C0 vertices no path starts at get one of their own
    total = source.sigma[-1]
    ext_sigma = np.concatenate([[0.0], sigma, [total]]) if not closed else \
        np.concatenate([sigma, [total]])
    if closed:
        ext_sigma = _unwrap(ext_sigma, total)
    ext_pts = dense if not closed else np.concatenate([moving, moving[:1]])
    first_moving = 1 if not closed else 0
    js = np.arange(1, len(c0) - 1) if not closed else np.arange(0, len(c0) - 1)
    reflex = region.turn[c0_idx] < -region.eps_area
    exact, riders = _insert_c0_vertices(field, source, js, ext_pts, ext_sigma, agrees, closed,
                                        reflex)
    # entries in front order: (key, sigma of the foot, path, radii); a key is
    # a position along the extended chain, inserts sit inside their gap
    entries = [(i + first_moving, sigma[i], paths[i], radii[i]) for i in range(len(moving))]
    entries += [(gap + frac, sig, path, rad) for gap, frac, sig, path, rad in exact]
    entries += [(gap + frac, sig, None, j) for gap, frac, sig, j in riders]
    entries.sort(key=lambda e: (e[0], e[1]))
    order = _resolve_riders(entries, source, closed)
    shared = _share_knots([o[0] for o in order], [o[1] for o in order], scale)
    return _pad(*shared, closed)


def _area(ring) -> float:
    x, y = ring[:, 0], ring[:, 1]
    # the rolled copies as np.roll(., -1) makes them, without its overhead
    return 0.5 * float(np.dot(x, np.concatenate([y[1:], y[:1]]))
                       - np.dot(np.concatenate([x[1:], x[:1]]), y))


def _chain_wedges(region: _Region, dense, closed, agrees):
    """(out, in) interior wedges at the moving points of the densified chain."""
    pts = dense[:-1] if closed else dense[1:-1]
    idx = region.locate(pts)
    at_vertex = idx >= 0
    prev = dense[:-2] if not closed else np.concatenate([dense[-2:-1], dense[:-2]])
    nxt = dense[2:] if not closed else dense[1:]
    # on an edge: the half-plane to the left of the chain's direction in the region
    fwd = nxt - pts
    back = prev - pts
    wo = np.where(at_vertex[:, None], region.wedge_out[idx], fwd)
    wi = np.where(at_vertex[:, None], region.wedge_in[idx], back)
    # the chain may run against the region's orientation: then its wedge is mirrored
    if not agrees:
        wo2 = np.where(at_vertex[:, None], wo, back)
        wi2 = np.where(at_vertex[:, None], wi, fwd)
        wo, wi = wo2, wi2
    return wo, wi


def _chain_agrees(region: _Region, dense) -> bool:
    """Whether the chain runs in the region's boundary direction (interior on its left)."""
    idx = region.locate(dense)
    on = idx >= 0
    later = np.flatnonzero(on[1:] & (idx[1:] != idx[0])) + 1
    return True if not len(later) else bool(region.next[idx[0]] == idx[later[0]])


def _arc(path):
    seg = np.hypot(*np.diff(path, axis=0).T)
    return np.concatenate([[0.0], np.cumsum(seg)])


def _unwrap(sigma, total):
    out = sigma.copy()
    for k in range(1, len(out)):
        while out[k] < out[k - 1] - 0.5 * total:
            out[k] += total
    return out


def _insert_c0_vertices(field: _Field, source: _Source, js, ext_pts, ext_sigma, agrees, closed,
                        reflex):
    """Where the C0 vertices ``js`` that no path starts at join the front.

    Returns ``exact``: (gap, frac, sigma, path, radii) and ``riders``:
    (gap, frac, sigma, j). The new vertex goes between ``ext_pts[gap]`` and
    ``ext_pts[gap + 1]``, ``frac`` of the way in foot position along C0.

    - A reflex corner of P (``reflex[j]``) has a fan of points whose nearest
      source point is the corner itself: the point of C1 where the feet pass
      over it lies in that fan (found by bisection along C1), and its own
      shortest path starts at the corner.
    - At a convex (or flat) corner the feet jump over it: its vertex is a
      *rider* (:func:`_resolve_riders`).
    """
    eps = 1e-9 * max(source.sigma[-1], TINY)
    run = np.maximum.accumulate(ext_sigma)
    want = source.sigma[js]
    covered = np.abs(ext_sigma[None, :] - want[:, None]).min(axis=1) <= eps
    js, want = js[~covered], want[~covered]
    if not len(js):
        return [], []
    gap = np.clip(np.searchsorted(run, want, side="left") - 1, 0, len(ext_pts) - 2)
    a, b = ext_pts[gap], ext_pts[gap + 1]
    d = b - a
    wedge = (d, -d) if agrees else (-d, d)  # the chain's inner half-plane
    # A four-way search: three probes per corner and round cut the interval
    # to a quarter (compiled: :func:`._geodesic_kernels.corner_search`).
    region = field.region
    found, s_found = corner_search_compiled(
        _points(a), _points(d), _points(wedge[0]), _points(wedge[1]), want, reflex[js], eps,
        (_BISECTIONS + 1) // 2, bool(closed), ext_sigma[gap], float(source.sigma[-1]),
        source.a, source.b, source.agrees, *source.vertex_wedges, source.sigma,
        field.pts, field.dist, *field.node_wedges, field.node_foot, field.node_sigma, field.root,
        1e-12 * region.scale, *region.kernel_args)
    span = ext_sigma[gap + 1] - ext_sigma[gap]
    with np.errstate(divide="ignore", invalid="ignore"):
        frac = np.where(span > 0, (want - ext_sigma[gap]) / span, 0.5)
    frac = np.clip(frac, 1e-9, 1 - 1e-9)
    exact, riders = [], []
    hits = np.flatnonzero(found)
    xs = a[hits] + s_found[hits, None] * d[hits]
    vias = field.query(xs, (wedge[0][hits], wedge[1][hits]))[1] if len(hits) else []
    for k, x, via in zip(hits, xs, vias):
        path = field.path(x, via, source.pts[js[k]])
        exact.append((int(gap[k]), float(frac[k]), float(want[k]), path, _arc(path)))
    for k in np.flatnonzero(~found):
        riders.append((int(gap[k]), float(frac[k]), float(want[k]), int(js[k])))
    return exact, riders


def _resolve_riders(entries, source: _Source, closed):
    """Paths for the riders among ``entries`` (those whose path is None).

    A rider is a convex C0 corner that no shortest path starts at. Its vertex
    slides along C0 to the foot of the nearer of its two neighbours on the
    front (the entries with paths before and after its run of riders, nearer
    by foot position along C0) in a vanishing instant, and from then on rides
    that neighbour's path knot for knot, so the two stay stacked exactly. The
    corner is then cut by the chord between the front's vertices on either
    side, which stays inside P there: both lie above the two edges' offset
    lines, a convex region. Returns [(path, radii)] in front order.
    """
    n = len(entries)
    paths = [e[2] for e in entries]
    radii = [e[3] if e[2] is not None else None for e in entries]
    sig = [e[1] for e in entries]
    holders = [i for i in range(n) if paths[i] is not None and radii[i][-1] > 0]
    joined = set()
    for i in range(n):
        if paths[i] is not None:
            continue
        j = entries[i][3]
        # the nearest holders before and after i (holders are in front order)
        before = bisect.bisect_left(holders, i)
        left = holders[before - 1] if before else None
        right = holders[before] if before < len(holders) else None
        if closed:  # the front is a loop
            left = holders[-1] if left is None and right is not None else left
            right = holders[0] if right is None and left is not None else right
        cand = []
        if left is not None:
            cand.append((abs(sig[i] - sig[left]), left))
        if right is not None:
            cand.append((abs(sig[right] - sig[i]), right))
        start = source.pts[j]
        if not cand:  # nothing moves in this part: the corner stays put
            paths[i], radii[i] = np.vstack([start, start]), np.array([0.0, 0.0])
            continue
        h = min(cand)[1]
        paths[i], radii[i] = _ride_along(paths, radii, h, start, joined)
    return [(paths[i], radii[i]) for i in range(n)]


def _ride_along(paths, radii, i, start, joined):
    """A path from ``start`` that joins path ``i`` at once and rides it exactly.

    Path ``i`` gets (once: ``joined`` remembers) a knot at a vanishing radius
    (a millionth of its first step) where riders join it, so all of them
    interpolate between the same knots from then on.
    """
    if i not in joined:
        p, r = paths[i], radii[i]
        delta = 1e-6 * r[1]
        join = p[0] + (delta / r[1]) * (p[1] - p[0])
        paths[i] = np.concatenate([p[:1], join[None], p[1:]])
        radii[i] = np.concatenate([r[:1], [delta], r[1:]])
        joined.add(i)
    return np.concatenate([start[None], paths[i][1:]]), radii[i].copy()


def _share_knots(paths, radii, scale):
    """Give segments that are one motion the same knots; flat ``(points, radii, owner, n)``.

    Vertices whose paths run along one line in one direction with the same
    radius at each point (points of a C1 edge that runs straight away from
    their foot or bend, riders on their holder) are stacked while the front
    is behind them. Stacked vertices must be equal to the last bit, or a
    frame holds zigzags of rounding size that GEOS rightly calls invalid: so
    every segment gets as knots the ends of the other segments of its motion
    that end inside its radius range, and all of them interpolate between the
    same points at the same radii.
    """
    if not paths:
        return np.zeros((0, 2)), np.zeros(0), np.zeros(0, np.int64), 0
    lens = np.array([len(p) for p in paths])
    pts = _points(np.concatenate(paths))
    rad = np.concatenate(radii).astype(np.float64, copy=False)
    owner = np.repeat(np.arange(len(paths), dtype=np.int64), lens)
    # the steps' directions by numpy's arctan2, as the motions' keys always had
    # them (the compiled loops' atan2 may differ in the last bit)
    d = np.diff(pts, axis=0)
    length = np.hypot(d[:, 0], d[:, 1])
    u = np.divide(d, length[:, None], out=np.zeros_like(d), where=length[:, None] > 0)
    pts, rad, owner = shared_knots_compiled(pts, rad, owner, length,
                                            np.arctan2(u[:, 1], u[:, 0]), 1e-9 * float(scale))
    return pts, rad, owner, len(paths)


def _pad(pts, rad, owner, n, closed) -> GrowthPaths:
    """Padded GrowthPaths of ``n`` paths given flat (knots of path ``owner``, in order);
    zero-length steps dropped so knot radii increase."""
    if n == 0:
        return GrowthPaths(np.zeros((0, 2, 2)), np.zeros(0, np.int64),
                           radii=np.zeros((0, 2)), closed=closed)
    out_p, out_r, counts = padded_paths_compiled(_points(pts), np.asarray(rad, np.float64),
                                                 np.asarray(owner, np.int64), int(n))
    # a path that does not move (a vertex on C0) is two equal knots
    return GrowthPaths(out_p, np.maximum(counts, 2), radii=out_r, closed=closed)
