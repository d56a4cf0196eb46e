"""Geodesic growing step by step: the region's visibility, straight distances to C0,
shortest paths through the reflex vertices, and the padded layout, each against an
oracle of its own (shapely for visibility, scipy's Dijkstra or a heap for distances)."""

import heapq

import numpy as np
import pytest
import shapely
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra
from shapely.geometry import LineString, Point, Polygon

from growmorph.core_increment import geodesic as geo
from growmorph.examples import spiral_arm
from growmorph.tolerance import scale_of

SCALES = (1e-3, 1.0, 1e3)


# ---------------------------------------------------------------- helpers

def open_part(c1, c0):
    """Region, source and reflex nodes of an open part, set up as ``geodesic`` does."""
    c1, c0 = np.asarray(c1, float), np.asarray(c0, float)
    ring = np.concatenate([c1, c0[-2:0:-1]])
    ring = ring if geo._area(ring) >= 0 else ring[::-1]
    scale = scale_of(ring)
    region = geo._Region([ring], scale)
    c0_idx = region.locate(c0)
    agrees = bool(region.next[c0_idx[0]] == c0_idx[1])
    source = geo._Source(c0, region, (region.wedge_out[c0_idx], region.wedge_in[c0_idx]), agrees)
    return region, source, region.reflex(), ring


def moving_points(region, c1, spacing):
    """The densified chain's moving points with their interior wedges."""
    dense = geo._densify(np.asarray(c1, float), spacing)
    agrees = geo._chain_agrees(region, dense)
    return dense[1:-1], geo._chain_wedges(region, dense, False, agrees)


def sees(poly, p, q, scale):
    """Oracle: whether the segments ``p -> q`` lie in the closed polygon (up to rounding)."""
    fat = poly.buffer(1e-11 * scale, join_style="mitre")
    p, q = np.atleast_2d(p), np.atleast_2d(q)
    lines = shapely.linestrings(np.stack([p, q], axis=1))
    same = np.hypot(*(p - q).T) <= 1e-12 * scale
    return same | shapely.covers(fat, lines)


def straight_oracle(poly, c0, x, scale, vertices=True):
    """Oracle: straight distance from each ``x`` to the nearest visible candidate point of
    C0: each C0 edge's nearest point and (``vertices``) every C0 vertex.

    Without the vertices it is ``_Source.direct``'s promise; a visible vertex that is no
    edge's nearest point is never the end of a shortest path (a point of C0 between it
    and its edge's nearest point is nearer, seen past a reflex vertex of P)."""
    a, b = c0[:-1], c0[1:]
    e = b - a
    s = np.clip(((x[:, None] - a[None]) * e[None]).sum(2) / (e * e).sum(1)[None], 0, 1)
    cand = a[None] + s[..., None] * e[None]
    if vertices:
        cand = np.concatenate([cand, np.broadcast_to(c0[None], (len(x), len(c0), 2))], axis=1)
    d = np.hypot(*(cand - x[:, None]).transpose(2, 0, 1))
    xs = np.repeat(x, cand.shape[1], axis=0)
    vis = sees(poly, xs, cand.reshape(-1, 2), scale).reshape(d.shape)
    return np.where(vis, d, np.inf).min(axis=1)


def geodesic_oracle(poly, c0, nodes_pts, x, scale):
    """Oracle: shortest distances inside the polygon from C0 to the nodes and to ``x``:
    scipy's Dijkstra over the shapely visibility graph of the nodes."""
    r = len(nodes_pts)
    d0 = straight_oracle(poly, c0, nodes_pts, scale) if r else np.zeros(0)
    i, j = np.triu_indices(r, 1)
    vis = sees(poly, nodes_pts[i], nodes_pts[j], scale) if len(i) else np.zeros(0, bool)
    w = np.hypot(*(nodes_pts[i] - nodes_pts[j]).T)[vis]
    i, j = i[vis], j[vis]
    src = np.flatnonzero(np.isfinite(d0))
    # a sparse graph from its edges: scipy reads a dense graph's entries below about
    # 1e-8 as "no edge", which would drop a node on C0 (distance 0)
    rows = np.concatenate([np.zeros(len(src), int), 1 + i, 1 + j])
    cols = np.concatenate([1 + src, 1 + j, 1 + i])
    vals = np.maximum(np.concatenate([d0[src], w, w]), 1e-300)
    graph = csr_matrix((vals, (rows, cols)), shape=(r + 1, r + 1))
    dn = dijkstra(graph, directed=True, indices=0)[1:]
    dx = straight_oracle(poly, c0, x, scale)
    if r:
        xi, nj = np.repeat(np.arange(len(x)), r), np.tile(np.arange(r), len(x))
        ok = sees(poly, x[xi], nodes_pts[nj], scale).reshape(len(x), r)
        bent = np.hypot(*(x[:, None] - nodes_pts[None]).transpose(2, 0, 1)) + dn[None]
        dx = np.minimum(dx, np.where(ok, bent, np.inf).min(axis=1))
    return dn, dx


def heap_dijkstra(d0, w):
    """Oracle for ``_shortest``: a textbook Dijkstra with a heap."""
    r = len(d0)
    dist = np.full(r, np.inf)
    heap = [(float(d), k) for k, d in enumerate(d0) if np.isfinite(d)]
    heapq.heapify(heap)
    done = np.zeros(r, bool)
    while heap:
        d, k = heapq.heappop(heap)
        if done[k]:
            continue
        done[k], dist[k] = True, d
        for j in np.flatnonzero(np.isfinite(w[k]) & ~done):
            heapq.heappush(heap, (d + w[k, j], int(j)))
    return dist


def snake():
    """A corridor of four walls: C0 is its left end, the far end is reached over
    several wall tips (reflex vertices), so shortest paths bend repeatedly."""
    c1 = np.array([[0, 0], [2, 0], [2, 3], [2.2, 3], [2.2, 0], [6, 0], [6, 3], [6.2, 3],
                   [6.2, 0], [10, 0], [10, 4], [8.2, 4], [8.2, 1], [8, 1], [8, 4], [4.2, 4],
                   [4.2, 1], [4, 1], [4, 4], [0, 4]], float)
    c0 = np.array([[0, 0], [-0.5, 1.5], [0, 2.5], [0, 4]], float)
    return c1, c0


def spiral_part(turns=1.0, n=30):
    """The arm of the thesis's spiral as a part: C0 is the chord across its base."""
    disc, body = spiral_arm(turns=turns, n=n, width=0.12, disc=16)
    c1 = body[len(disc) - 1:]
    c1 = np.vstack([c1, body[:1]])
    return c1, np.vstack([c1[:1], c1[-1:]])


def u_turn():
    """A U on its side: the upper arm is reached over its two reflex corners, the one
    first in ring order first."""
    c1 = np.array([[0, 0], [4, 0], [4, -4], [0, -4], [0, -3], [3, -3], [3, -1], [0, -1]],
                  float)
    return c1, np.array([[0.0, 0.0], [0.0, -1.0]])


def l_shape():
    c0 = np.array([[0.0, 0.0], [0.0, 1.0]])
    c1 = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [2.0, 3.0], [2.0, 1.0], [0.0, 1.0]])
    return c1, c0


def notched_square(scale=1.0):
    """A 4 x 4 square (CCW) with a V-notch from the top down to the tip (2, 2)."""
    return scale * np.array([[0, 0], [4, 0], [4, 4], [3, 4], [2, 2], [1, 4], [0, 4]], float)


# ---------------------------------------------------------------- _Region

def three_ring_region():
    outer = np.array([[0, 0], [9, 0], [9, 5], [0, 5]], float)
    hole_a = np.array([[1, 1], [1, 4], [3, 4], [3, 1]], float)  # clockwise: a hole
    hole_b = np.array([[5, 1], [5, 4], [6, 2.5], [8, 4], [8, 1]], float)  # a notched hole
    rings = [outer, hole_a, hole_b]
    return rings, geo._Region(rings, scale_of(*rings))


def test_region_of_three_rings_links_each_vertex_to_its_neighbours_in_its_own_ring():
    rings, region = three_ring_region()
    start = 0
    for ring in rings:
        n = len(ring)
        idx = np.arange(start, start + n)
        np.testing.assert_array_equal(region.v[idx], ring)
        np.testing.assert_array_equal(region.next[idx], np.roll(idx, -1))
        np.testing.assert_array_equal(region.prev[idx], np.roll(idx, 1))
        np.testing.assert_array_equal(region.eb[idx], np.roll(ring, -1, axis=0))
        start += n
    # the wedge at a vertex runs from its outgoing edge round to its incoming one
    np.testing.assert_array_equal(region.wedge_out, region.eb - region.v)
    np.testing.assert_array_equal(region.wedge_in, region.v[region.prev] - region.v)
    # reflex: the holes' corners, except the second hole's tip (6, 2.5), convex in P
    assert set(region.reflex()) == {4, 5, 6, 7, 8, 9, 11, 12}


def test_region_sees_around_holes_as_shapely_does_with_three_rings():
    rings, region = three_ring_region()
    poly = Polygon(rings[0], [rings[1], rings[2]])
    rng = np.random.default_rng(3)
    v = region.v
    i, j = np.triu_indices(len(v), 1)
    got = region.visible(v[i], v[j], (region.wedge_out[i], region.wedge_in[i]),
                         (region.wedge_out[j], region.wedge_in[j]))
    np.testing.assert_array_equal(got, sees(poly, v[i], v[j], 9.0))
    p = rng.uniform([0, 0], [9, 5], (300, 2))
    q = rng.uniform([0, 0], [9, 5], (300, 2))
    inside = shapely.covers(poly, shapely.points(p)) & shapely.covers(poly, shapely.points(q))
    got = region.visible(p[inside], q[inside])
    np.testing.assert_array_equal(got, sees(poly, p[inside], q[inside], 9.0))


def test_locate_finds_region_vertices_exactly_and_nothing_else():
    rings, region = three_ring_region()
    np.testing.assert_array_equal(region.locate(region.v), np.arange(len(region.v)))
    # beyond the last key (largest x, then y) and before the first: not vertices
    q = np.array([[9.0, 5.0 + 1e-9], [100.0, 0.0], [-1.0, -1.0], [4.5, 2.5],
                  [9.0, 5.0], [9.0 - 1e-15, 0.0]])
    np.testing.assert_array_equal(region.locate(q), [-1, -1, -1, -1, 2, -1])


@pytest.mark.parametrize("scale", SCALES)
def test_reflex_vertices_are_decided_relative_to_the_shape_size(scale):
    # a flat vertex (exactly collinear), a slightly reflex one (a turn of 1e-6 of the
    # size squared: reflex at any scale) and one reflex only by rounding (1e-14)
    ring = scale * np.array([[0, 0], [2, 0], [4, 0], [4, 4], [3, 4], [2, 4 - 1e-6],
                             [1, 4], [0.5, 4 - 1e-14], [0, 4]])
    region = geo._Region([ring], scale_of(ring))
    np.testing.assert_array_equal(region.reflex(), [5])


def test_in_wedge_known_directions():
    w = geo._Region._in_wedge
    e = np.array([1.0, 0.0])
    n = np.array([0.0, 1.0])
    quarter = (e, n)  # CCW from +x to +y
    dirs = np.array([[1, 1], [1, 0], [0, 1], [-1, 1], [1, -1], [-1, -1]], float)
    np.testing.assert_array_equal(w(dirs, *quarter), [True, True, True, False, False, False])
    # a reflex wedge: CCW from +y round to +x (three quarters)
    np.testing.assert_array_equal(w(dirs, n, e), [False, True, True, True, True, True])
    # a zero-width spike (out == in): every direction
    np.testing.assert_array_equal(w(dirs, e, e), [True] * 6)
    # just clockwise of the out edge by less than the tolerance: still inside,
    # also in a narrow wedge
    narrow = (e, np.array([np.cos(0.5), np.sin(0.5)]))
    d = np.array([[np.cos(1e-11), -np.sin(1e-11)], [np.cos(1e-6), -np.sin(1e-6)]])
    np.testing.assert_array_equal(w(d, *narrow), [True, False])
    # broadcasting over (n, k, 2) tables
    assert w(np.broadcast_to(dirs, (2, 6, 2)), *quarter).shape == (2, 6)


def wedges_at(region, idx):
    return region.wedge_out[idx], region.wedge_in[idx]


@pytest.mark.parametrize("scale", SCALES)
def test_visible_through_a_notch_tip_it_only_touches(scale):
    ring = notched_square(scale)
    region = geo._Region([ring], scale_of(ring))
    # horizontal segments through the tip (2, 2), both directions, interior ends
    p = scale * np.array([[1.5, 2.0], [2.5, 2.0], [1.0, 2.0], [1.2, 1.6], [1.2, 3.0]])
    q = scale * np.array([[2.5, 2.0], [1.5, 2.0], [3.0, 2.0], [2.8, 2.4], [2.8, 3.0]])
    np.testing.assert_array_equal(region.visible(p, q), [True, True, True, True, False])
    # across the notch's mouth, from corner to corner: outside, touching the boundary
    # only at its ends; known from the midpoint when the ends' wedges are unknown
    a, b = ring[3], ring[5]
    np.testing.assert_array_equal(region.visible(a[None], b[None]), [False])
    np.testing.assert_array_equal(
        region.visible(a[None], b[None], wedges_at(region, [3]), wedges_at(region, [5])),
        [False])
    # and from each end with its wedge, the other end's unknown
    np.testing.assert_array_equal(region.visible(a[None], b[None], wedges_at(region, [3])),
                                  [False])
    np.testing.assert_array_equal(
        region.visible(a[None], b[None], None, wedges_at(region, [5])), [False])
    # along the notch's sides and on into the square: inside
    p = np.array([ring[3], ring[4], ring[0]])
    q = np.array([ring[4], ring[5], ring[4]])
    wp = wedges_at(region, [3, 4, 0])
    wq = wedges_at(region, [4, 5, 4])
    np.testing.assert_array_equal(region.visible(p, q, wp, wq), [True, True, True])
    np.testing.assert_array_equal(region.visible(p, q), [True, True, True])


@pytest.mark.parametrize("scale", SCALES)
def test_visible_through_a_convex_vertex_is_out(scale):
    # the corner (0, 2) points left, its next edge goes down; (4, 2) points right
    # with its next edge going up: a horizontal segment through either corner leaves
    left = scale * np.array([[4, 0], [4, 4], [0, 2]], float)
    right = scale * np.array([[0, 0], [4, 2], [0, 4]], float)
    for ring, p, q in ((left, [-2, 2], [2, 2]), (right, [2, 2], [6, 2])):
        region = geo._Region([ring], scale_of(ring))
        p, q = scale * np.array([p], float), scale * np.array([q], float)
        np.testing.assert_array_equal(region.visible(p, q), [False])
        np.testing.assert_array_equal(region.visible(q, p), [False])


@pytest.mark.parametrize("scale", SCALES)
def test_visible_checks_the_wedge_it_is_given_at_each_end(scale):
    # the wedges given are what decides at the ends: a point on the bottom edge of a
    # square with the wedge of the exterior sees nothing above it
    ring = scale * np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)
    region = geo._Region([ring], scale_of(ring))
    p = scale * np.array([[2.0, 0.0]])
    q = scale * np.array([[2.0, 3.0]])
    up = (np.array([[1.0, 0.0]]), np.array([[-1.0, 0.0]]))
    down = (np.array([[-1.0, 0.0]]), np.array([[1.0, 0.0]]))
    assert region.visible(p, q, up)[0] and not region.visible(p, q, down)[0]
    assert region.visible(q, p, None, up)[0] and not region.visible(q, p, None, down)[0]
    assert region.visible(p, q, up, None)[0]
    # at both ends; the segment is the same, seen from q its direction is reversed
    top = scale * np.array([[2.0, 4.0]])
    assert region.visible(p, top, up, down)[0]
    assert not region.visible(p, top, up, up)[0]
    assert not region.visible(p, top, down, down)[0]


@pytest.mark.parametrize("scale", SCALES)
def test_visible_tolerates_rounding_but_not_more(scale):
    ring = scale * np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)
    region = geo._Region([ring], scale_of(ring))
    s = scale_of(ring)
    corner = ring[2]
    # segments of rounding size count as visible wherever they are, also across a
    # corner and with the wrong wedges
    tiny = np.array([corner - 1e-12 * s, corner + 1e-12 * s])
    out = (np.array([[-1.0, -1.0]]), np.array([[-1.0, -1.0]]) * [1, 1.0001])
    assert region.visible(tiny[:1], tiny[1:])[0]
    assert region.visible(tiny[:1], tiny[1:], out, out)[0]
    # a point 1e-12 of the size outside is on the boundary; 1e-6 outside is out
    m = np.array([[2 * scale, -1e-12 * s], [2 * scale, -1e-6 * s], [-1e-12 * s, 2 * scale],
                  [2 * scale, 4 * scale + 1e-6 * s]])
    np.testing.assert_array_equal(region._covers(m), [True, False, True, False])
    # a segment between interior points leaving by 1e-6 of the size is out
    p = scale * np.array([[1.0, 1.0], [1.0, 1.0]])
    q = np.array([[3 * scale, -1e-6 * s], [3 * scale, 0.0]])
    np.testing.assert_array_equal(region.visible(p, q), [False, True])


def random_star(rng, n=9, r_min=0.35):
    ang = np.sort(rng.uniform(0, 2 * np.pi, n))
    rad = rng.uniform(r_min, 1.0, n)
    return np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])


@settings(max_examples=30, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10**6), st.sampled_from(SCALES))
def test_property_visible_agrees_with_shapely_on_random_polygons(seed, scale):
    rng = np.random.default_rng(seed)
    ring = scale * random_star(rng, n=int(rng.integers(5, 12)))
    poly = Polygon(ring)
    region = geo._Region([ring], scale_of(ring))
    s = scale_of(ring)
    v = region.v
    i, j = np.triu_indices(len(v), 1)
    got = region.visible(v[i], v[j], wedges_at(region, i), wedges_at(region, j))
    np.testing.assert_array_equal(got, sees(poly, v[i], v[j], s))
    # one end at a vertex (with or without its wedge), the other inside
    x = shapely.get_coordinates(shapely.points(rng.uniform(-scale, scale, (60, 2))))
    x = x[shapely.covers(poly, shapely.points(x))]
    k = rng.integers(0, len(v), len(x))
    want = sees(poly, v[k], x, s)
    np.testing.assert_array_equal(region.visible(v[k], x, wedges_at(region, k)), want)
    np.testing.assert_array_equal(region.visible(x, v[k], None, wedges_at(region, k)), want)
    np.testing.assert_array_equal(region.visible(v[k], x), want)
    # both ends inside
    y = np.roll(x, 1, axis=0)
    np.testing.assert_array_equal(region.visible(x, y), sees(poly, x, y, s))


# ---------------------------------------------------------------- _Source

def bent_part():
    """C0 bends at a reflex corner (0.637, 0.27) of P; its first edge's end is not
    ``a + 1.0 * (b - a)`` in floats."""
    c0 = np.array([[-1.663, 0.57], [0.637, 0.27], [2.637, -0.73]])
    c1 = np.array([c0[0], [-1.663, 3.0], [5.0, 3.0], [5.0, 1.0], c0[-1]])
    return c1, c0


@pytest.mark.parametrize("shape", [bent_part, snake, spiral_part, l_shape])
def test_direct_distance_foot_and_sigma_agree_with_the_oracle(shape):
    # the nearest foot first, then the others nearest first: the oracle's answer
    c1, c0 = shape()
    region, source, _, ring = open_part(c1, c0)
    poly = Polygon(ring)
    s = region.scale
    line = LineString(c0)
    np.testing.assert_allclose(source.sigma, np.concatenate([[0], np.cumsum(
        np.hypot(*np.diff(c0, axis=0).T))]), rtol=1e-15)
    x, wx = moving_points(region, c1, s / 40)
    rng = np.random.default_rng(1)
    inner = rng.uniform(ring.min(0), ring.max(0), (200, 2))
    inner = inner[shapely.contains(poly, shapely.points(inner))]
    for pts, w in ((x, wx), (inner, None)):
        dist, foot, sigma = source.direct(pts, w)
        want = straight_oracle(poly, c0, pts, s, vertices=False)
        np.testing.assert_allclose(dist, want, rtol=1e-9, atol=1e-12 * s)
        ok = np.isfinite(dist)
        assert ok.any()  # the test looks at real feet
        np.testing.assert_allclose(np.hypot(*(foot[ok] - pts[ok]).T), dist[ok], rtol=1e-12)
        np.testing.assert_allclose(shapely.distance(line, shapely.points(foot[ok])), 0,
                                   atol=1e-12 * s)
        np.testing.assert_allclose(sigma[ok], line.project(shapely.points(foot[ok])),
                                   rtol=1e-12, atol=1e-12 * s)


def test_direct_feet_at_c0_vertices_are_the_vertices_exactly():
    c1, c0 = bent_part()
    region, source, _, ring = open_part(c1, c0)
    a, b, c = c0
    n0 = np.array([0.3, 2.3]) / np.hypot(0.3, 2.3)  # left normals of the two edges
    n1 = np.array([1.0, 2.0]) / np.sqrt(5.0)
    e0, e1 = b - a, c - b
    fan = [b + t * (np.cos(u) * n0 + np.sin(u) * n1) / np.hypot(*(np.cos(u) * n0 + np.sin(u) * n1))
           for t in (0.3, 0.7, 1.1) for u in np.linspace(0, np.pi / 2, 9)]
    # feet a rounding error away from the chain's ends, and beyond the last edge's end
    ends = [a + 1e-13 * e0 + t * n0 for t in (0.2, 0.5)]
    ends += [b + (1 - 1e-13) * e1 + t * n1 for t in (0.2, 0.5)]
    ends += [c + t * np.array([np.cos(0.8), np.sin(0.8)]) for t in (0.2, 0.5)]
    x = np.array(fan + ends)
    assert shapely.covers(Polygon(ring), shapely.points(x)).all()
    dist, foot, sigma = source.direct(x, None)
    want = np.array([b] * len(fan) + [a, a, c, c, c, c])
    np.testing.assert_array_equal(foot, want)
    np.testing.assert_array_equal(sigma, source.sigma[[1] * len(fan) + [0, 0, 2, 2, 2, 2]])
    np.testing.assert_allclose(dist, np.hypot(*(x - want).T), rtol=1e-15)


def cone(direction_deg, half_width_deg, n):
    """(out, in) wedges of ``n`` points: a cone around a direction."""
    lo = np.radians(direction_deg - half_width_deg)
    hi = np.radians(direction_deg + half_width_deg)
    lo, hi = np.broadcast_to(lo, n), np.broadcast_to(hi, n)
    return (np.column_stack([np.cos(lo), np.sin(lo)]), np.column_stack([np.cos(hi), np.sin(hi)]))


def cone_oracle(x, c0, wedges):
    """The nearest candidate foot (clamped foot on each edge, C0 straight) in each cone."""
    a, b = c0[:-1], c0[1:]
    e = b - a
    s = np.clip(((x[:, None] - a[None]) * e[None]).sum(2) / (e * e).sum(1)[None], 0, 1)
    feet = a[None] + s[..., None] * e[None]
    d = feet - x[:, None]
    ang = np.arctan2(d[..., 1], d[..., 0])
    lo = np.arctan2(wedges[0][:, 1], wedges[0][:, 0])[:, None]
    width = np.mod(np.arctan2(wedges[1][:, 1], wedges[1][:, 0])[:, None] - lo, 2 * np.pi)
    inside = np.mod(ang - lo, 2 * np.pi) <= width + 1e-9
    return np.where(inside, np.hypot(d[..., 0], d[..., 1]), np.inf).min(axis=1)


def test_direct_honours_the_wedges_at_the_points_in_one_block_and_in_several():
    # C0 is the bottom of a box in 400 edges: points go to _direct in blocks of 2500
    k = 400
    c0 = np.column_stack([np.linspace(0.0, 4.0, k + 1), np.zeros(k + 1)])
    c1 = np.array([[0.0, 0.0], [0.0, 1.0], [4.0, 1.0], [4.0, 0.0]])
    region, source, _, _ = open_part(c1, c0)
    rng = np.random.default_rng(5)
    for n in (7, 2600):  # one block, two blocks
        x = np.column_stack([rng.uniform(0.5, 3.5, n), rng.uniform(0.01, 0.05, n)])
        side = np.where(rng.random(n) < 0.5, -135.0, -45.0)  # down-left or down-right
        w = cone(side, 30.0, n)
        dist, foot, sigma = source.direct(x, w)
        np.testing.assert_allclose(dist, cone_oracle(x, c0, w), rtol=1e-12)
        # every foot lies in its point's cone, so not straight below it
        ang = np.degrees(np.arctan2(*(foot - x).T[::-1]))
        assert np.all(np.abs(ang - side) <= 30 + 1e-6)
        np.testing.assert_allclose(sigma, foot[:, 0], rtol=1e-12, atol=1e-15)
        # without wedges: straight down
        dist, foot, sigma = source.direct(x, None)
        np.testing.assert_allclose(dist, x[:, 1], rtol=1e-12)
        np.testing.assert_allclose(foot, np.column_stack([x[:, 0], np.zeros(n)]), atol=1e-15)


def test_direct_from_an_antennas_tip_does_not_see_c0_from_behind():
    # P has a zero-width antenna from the corner (4, 0) to (3, -1), below C0: from its
    # tip, C0's back is not visible (its edge's wedge is above it); the antenna is
    ring = np.array([[0, 0], [2, 0], [4, 0], [3, -1], [4, 0], [4, 2], [4, 4], [0, 4]], float)
    region = geo._Region([ring], scale_of(ring))
    c0 = ring[[0, 1, 2, 5]]
    idx = np.array([0, 1, 2, 5])
    source = geo._Source(c0, region, (region.wedge_out[idx], region.wedge_in[idx]), True)
    tip = np.array([[3.0, -1.0]])
    dist, foot, sigma = source.direct(tip, (region.wedge_out[[3]], region.wedge_in[[3]]))
    np.testing.assert_allclose(dist, [np.sqrt(2.0)], rtol=1e-15)
    np.testing.assert_array_equal(foot, [[4.0, 0.0]])
    np.testing.assert_array_equal(sigma, [4.0])


# ---------------------------------------------------------------- _Field and _shortest

def big_spiral():
    """A spiral arm with more reflex vertices than the dense relaxation takes."""
    return spiral_part(turns=1.5, n=70)


def scaled(shape, factor):
    def make():
        c1, c0 = shape()
        return factor * c1, factor * c0
    make.__name__ = f"{shape.__name__}_x{factor:g}"
    return make


FIELD_SHAPES = [snake, spiral_part, l_shape, u_turn, big_spiral, bent_part, scaled(snake, 1e-3),
                scaled(snake, 1e3), scaled(spiral_part, 1e-3)]


@pytest.mark.parametrize("shape", FIELD_SHAPES, ids=lambda f: f.__name__)
def test_field_distances_and_paths_agree_with_dijkstra_over_shapely_visibility(shape):
    c1, c0 = shape()
    region, source, nodes, ring = open_part(c1, c0)
    poly, s = Polygon(ring), region.scale
    line = LineString(c0)
    x, wx = moving_points(region, c1, s / 40)
    field = geo._Field(region, source, nodes, x, wx)
    direct = source.direct(x, wx)
    for got, want in zip(field.direct_points, direct):
        np.testing.assert_array_equal(got, want)
    node_pts = region.v[nodes]
    dn, dx = geodesic_oracle(poly, c0, node_pts, x, s)
    np.testing.assert_allclose(field.dist, dn, rtol=1e-9, atol=1e-12 * s)
    dist, via, foot, sigma = field.query(x, wx, field.direct_points)
    np.testing.assert_allclose(dist, dx, rtol=1e-9, atol=1e-12 * s)
    assert ((via == -1) | ((via >= 0) & (via < len(nodes)))).all()
    # the same without the straight distances given, and from a field built without points
    again = geo._Field(region, source, nodes)
    assert again.direct_points is None
    for got, want in zip(again.query(x, wx), (dist, via, foot, sigma)):
        np.testing.assert_array_equal(got, want)
    assert np.isfinite(dist).all()
    # each path: from its foot on C0, through the chain of its last node, to its point
    for i in range(len(x)):
        path = field.path(x[i], via[i], foot[i])
        np.testing.assert_array_equal(path[0], foot[i])
        np.testing.assert_array_equal(path[-1], x[i])
        assert sees(poly, path[:-1], path[1:], s).all()
        np.testing.assert_allclose(geo._arc(path)[-1], dist[i], rtol=1e-9)
        if via[i] >= 0:
            chain = field.chain(int(via[i]))
            assert chain[-1] == via[i] and field.root[via[i]] == chain[0]
            assert field.pred[chain[0]] == -1
            np.testing.assert_array_equal(path[1:-1], node_pts[chain])
            np.testing.assert_array_equal(foot[i], field.node_foot[chain[0]])
            np.testing.assert_array_equal(sigma[i], field.node_sigma[chain[0]])
    np.testing.assert_allclose(sigma, line.project(shapely.points(foot)), rtol=1e-12,
                               atol=1e-12 * s)
    np.testing.assert_allclose(shapely.distance(line, shapely.points(foot)), 0, atol=1e-12 * s)
    # points bent at one node share its bends and their radii
    for node in np.unique(via[via >= 0]):
        rows = np.flatnonzero(via == node)
        pts, rad = field.paths_radii(x[rows], int(node), foot[rows])
        for k, i in enumerate(rows):
            np.testing.assert_array_equal(pts[k], field.path(x[i], via[i], foot[i]))
            np.testing.assert_allclose(rad[k], geo._arc(pts[k]), rtol=1e-9, atol=1e-12 * s)
        np.testing.assert_array_equal(rad[:, 1:-1], np.broadcast_to(
            field.dist[field.chain(int(node))], (len(rows), rad.shape[1] - 2)))
        np.testing.assert_allclose(rad[:, -1], dist[rows], rtol=1e-12)
    # interior points without wedges
    rng = np.random.default_rng(2)
    inner = rng.uniform(ring.min(0), ring.max(0), (150, 2))
    inner = inner[shapely.contains(poly, shapely.points(inner))]
    np.testing.assert_allclose(field.query(inner, None)[0],
                               geodesic_oracle(poly, c0, node_pts, inner, s)[1],
                               rtol=1e-9, atol=1e-12 * s)
    if shape is u_turn:
        np.testing.assert_array_equal(field.pred, [-1, 0])
        assert (via == 1).sum() >= 5
    if "snake" in shape.__name__ or "spiral" in shape.__name__:  # it looks at deep chains
        assert max(len(field.chain(k)) for k in range(len(nodes))) >= 3
        assert (via >= 0).sum() >= 5


@settings(max_examples=25, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow])
@given(st.integers(0, 10**6), st.integers(2, 4))
def test_property_field_distances_agree_with_the_oracle_on_random_polygons(seed, n0):
    rng = np.random.default_rng(seed)
    ring = random_star(rng, n=int(rng.integers(7, 14)), r_min=0.2)
    c0 = ring[:n0]  # C0: the star's first vertices; C1 runs round the other way
    c1 = np.vstack([ring[:1], ring[n0 - 1:][::-1]])
    region, source, nodes, closed = open_part(c1, c0)
    poly, s = Polygon(closed), region.scale
    assume(poly.is_valid)  # the star's vertices in this order may cross
    x, wx = moving_points(region, c1, s / 30)
    field = geo._Field(region, source, nodes, x, wx)
    dn, dx = geodesic_oracle(poly, c0, region.v[nodes], x, s)
    np.testing.assert_allclose(field.dist, dn, rtol=1e-9, atol=1e-12 * s)
    dist, via, foot, sigma = field.query(x, wx, field.direct_points)
    np.testing.assert_allclose(dist, dx, rtol=1e-9, atol=1e-12 * s)
    for i in np.flatnonzero(via >= 0):
        path = field.path(x[i], via[i], foot[i])
        assert sees(poly, path[:-1], path[1:], s).all()
        np.testing.assert_allclose(geo._arc(path)[-1], dist[i], rtol=1e-9)


def test_the_end_of_c0_at_a_reflex_corner_is_seen_through_its_node():
    # C0 runs from (3, 1) left to (1, 1), P below it; at (1, 1) P's boundary turns back
    # over C0 to (2.5, 2): from that edge C0 is seen only at its end (1, 1). The
    # straight search tries each C0 edge's nearest point and misses it; the end is a
    # reflex node at distance 0, so the field bends there.
    c0 = np.array([[3.0, 1.0], [1.0, 1.0]])
    c1 = np.array([c0[0], [4.0, -1.0], [-1.0, -1.0], [0.0, 3.0], [2.5, 2.0], c0[1]])
    region, source, nodes, ring = open_part(c1, c0)
    assert region.turn[region.locate(c0[1:])[0]] < 0  # a reflex corner
    assert region.locate(c0[1:])[0] in nodes
    x = np.array([[1.75, 1.5], [1.375, 1.25]])  # on that edge, exactly
    assert shapely.covers(Polygon(ring), shapely.points(x)).all()
    assert not np.allclose(source.direct(x, None)[0], np.hypot(*(x - c0[1]).T))
    field = geo._Field(region, source, nodes)
    dist, via, foot, _ = field.query(x, None)
    np.testing.assert_allclose(dist, np.hypot(*(x - c0[1]).T), rtol=1e-12)
    np.testing.assert_array_equal(foot, np.tile(c0[1], (2, 1)))


@pytest.mark.parametrize("end", ["first", "last"])
def test_direct_from_an_antenna_at_an_end_of_c0_runs_along_the_antenna(end):
    # a zero-width antenna of P leaves C0's end vertex downwards, outside C0's edges'
    # half-planes: its tip sees that vertex along the antenna, and nothing else
    if end == "last":
        ring = np.array([[0, 0], [2, 0], [4, 0], [5, -1], [4, 0], [4, 4], [0, 4]], float)
        idx, tip, want = np.array([0, 1, 2]), 3, [4.0, 0.0]
    else:
        ring = np.array([[0, 0], [-1, -1], [0, 0], [2, 0], [4, 0], [4, 4], [0, 4]], float)
        idx, tip, want = np.array([2, 3, 4]), 1, [0.0, 0.0]
    region = geo._Region([ring], scale_of(ring))
    source = geo._Source(ring[idx], region, (region.wedge_out[region.locate(ring[idx])],
                                             region.wedge_in[region.locate(ring[idx])]), True)
    for wedge in ((region.wedge_out[[tip]], region.wedge_in[[tip]]), None):
        dist, foot, sigma = source.direct(ring[[tip]], wedge)
        np.testing.assert_allclose(dist, [np.sqrt(2.0)], rtol=1e-15)
        np.testing.assert_array_equal(foot, [want])
        np.testing.assert_array_equal(sigma, [want[0]])


def test_field_of_a_convex_part_has_no_bends():
    c1 = np.array([[0.0, 0.0], [0.0, 2.0], [3.0, 2.0], [3.0, 0.0]])
    c0 = np.array([[0.0, 0.0], [3.0, 0.0]])
    region, source, nodes, _ = open_part(c1, c0)
    assert len(nodes) == 0
    x, wx = moving_points(region, c1, 0.25)
    field = geo._Field(region, source, nodes, x, wx)
    dist, via, foot, sigma = field.query(x, wx)
    np.testing.assert_array_equal(via, -1)
    np.testing.assert_allclose(dist, x[:, 1])
    np.testing.assert_array_equal(field.path(x[3], -1, foot[3]), [foot[3], x[3]])


def random_graph(rng, r, density=0.3):
    w = rng.uniform(0.1, 2.0, (r, r))
    w = np.minimum(w, w.T)
    w[rng.random((r, r)) > density] = np.inf
    w = np.minimum(w, w.T)
    np.fill_diagonal(w, np.inf)
    d0 = np.where(rng.random(r) < 0.2, rng.uniform(0.5, 5.0, r), np.inf)
    return d0, w


@pytest.mark.parametrize("r", [1, 2, 5, 30, 64, 65, 90])
def test_shortest_agrees_with_a_heap_dijkstra(r):
    rng = np.random.default_rng(r)
    for _ in range(3):
        d0, w = random_graph(rng, r)
        if not np.isfinite(d0).any():
            d0[-1] = 1.0
        dist, pred = geo._shortest(d0, w)
        want = heap_dijkstra(d0, w)
        np.testing.assert_allclose(dist, want, rtol=1e-12, atol=1e-300)
        assert pred.dtype.kind == "i"
        reach = np.isfinite(want)
        assert ((pred == -1) | reach).all()
        straight = reach & (pred == -1)
        np.testing.assert_allclose(dist[straight], d0[straight], rtol=1e-12)
        bent = np.flatnonzero(reach & (pred >= 0))
        np.testing.assert_allclose(dist[bent], dist[pred[bent]] + w[pred[bent], bent],
                                   rtol=1e-12)
        np.testing.assert_array_equal(pred[~reach], -1)


@pytest.mark.parametrize("r", [6, 64, 70])
def test_shortest_along_a_chain_reached_from_its_last_node(r):
    # node r-1 sees C0; node k is reached through node k + 1 only: depth r
    d0 = np.full(r, np.inf)
    d0[-1] = 0.5
    w = np.full((r, r), np.inf)
    k = np.arange(r - 1)
    w[k, k + 1] = w[k + 1, k] = 1.0 + 0.01 * k
    dist, pred = geo._shortest(d0, w)
    np.testing.assert_allclose(dist, heap_dijkstra(d0, w), rtol=1e-12)
    np.testing.assert_array_equal(pred, np.append(k + 1, -1))


def tiny_chain(r):
    """The chain above with every length 1e-9 times as long (a part 1e-9 in size)."""
    d0 = np.full(r, np.inf)
    d0[-1] = 0.5e-9
    w = np.full((r, r), np.inf)
    k = np.arange(r - 1)
    w[k, k + 1] = w[k + 1, k] = 1e-9 * (1.0 + 0.01 * k)
    return d0, w


def test_shortest_of_up_to_64_nodes_keeps_edges_of_any_length():
    d0, w = tiny_chain(64)
    np.testing.assert_allclose(geo._shortest(d0, w)[0], heap_dijkstra(d0, w), rtol=1e-12)


def test_shortest_of_many_nodes_keeps_edges_of_any_length():
    d0, w = tiny_chain(70)
    np.testing.assert_allclose(geo._shortest(d0, w)[0], heap_dijkstra(d0, w), rtol=1e-12)


# ---------------------------------------------------------------- small steps

def test_densify_known_counts():
    one = np.array([[0.0, 0.0], [1.0, 0.0]])
    np.testing.assert_array_equal(geo._densify(one, 10.0), [[0, 0], [0.5, 0], [1, 0]])
    np.testing.assert_allclose(geo._densify(one, 0.3), [[0, 0], [0.25, 0], [0.5, 0], [0.75, 0],
                                                        [1, 0]])
    two = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.1]])
    np.testing.assert_array_equal(geo._densify(two, 10.0), two)
    three = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 0.1], [0.0, 0.1]])
    dense = geo._densify(three, 0.4)
    assert len(dense) == 3 + 1 + 3 + 1
    # the old vertices are kept bit for bit, no edge is longer than the spacing
    chain = np.array([[0.1, 0.7], [1.3, 0.2], [2.9, 1.1], [0.3, 0.3]])
    dense = geo._densify(chain, 0.37)
    for v in chain:
        assert (dense == v).all(axis=1).any()
    assert np.hypot(*np.diff(dense, axis=0).T).max() <= 0.37


def test_area_and_arc_known_answers():
    tri = np.array([[0.0, 0.0], [4.0, 0.0], [0.0, 3.0]])
    assert geo._area(tri) == 6.0 and geo._area(tri[::-1]) == -6.0
    pent = np.array([[0, 0], [4, 0], [5, 2], [2, 4], [-1, 2]], float)
    assert geo._area(pent) == pytest.approx(Polygon(pent).area, rel=1e-15)
    np.testing.assert_array_equal(geo._arc(np.array([[0, 0], [3, 4], [3, 6]], float)),
                                  [0, 5, 7])


def test_chain_agrees_and_wedges_on_a_square():
    ring = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)  # CCW, index 0 at (0, 0)
    region = geo._Region([ring], scale_of(ring))
    # along the ring from its last vertex through vertex 0 (the index sort's first)
    fwd = geo._densify(np.array([[0, 4], [0, 0], [4, 0]], float), 1.0)
    assert geo._chain_agrees(region, fwd)
    assert not geo._chain_agrees(region, fwd[::-1])
    # a chain touching no other vertex than its first: as the region by convention
    assert geo._chain_agrees(region, np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0]]))
    assert geo._chain_agrees(region, np.array([[0.0, 2.0], [0.0, 1.0], [0.0, 0.5]]))
    for chain, agrees in ((fwd, True), (fwd[::-1], False)):
        wo, wi = geo._chain_wedges(region, chain, False, agrees)
        pts = chain[1:-1]
        assert len(wo) == len(pts)
        # at (0, 0) the region's corner; on an edge the half-plane on the interior side
        probe = np.array([[1, 1], [1, -1], [-1, 1], [-1, -1], [1, 0], [0, 1]], float)
        for p, o, i in zip(pts, wo, wi):
            got = geo._Region._in_wedge(probe, np.broadcast_to(o, probe.shape),
                                        np.broadcast_to(i, probe.shape))
            want = [Polygon(ring).buffer(1e-9).covers(Point(p + 1e-3 * d)) for d in probe]
            np.testing.assert_array_equal(got, want)


def test_chain_wedges_of_a_closed_chain_around_a_hole():
    outer = np.array([[0, 0], [6, 0], [6, 6], [0, 6]], float)
    hole = np.array([[2, 2], [2, 4], [4, 4], [4, 2]], float)
    region = geo._Region([outer, hole], scale_of(outer))
    chain = geo._densify(np.vstack([outer, outer[:1]]), 1.5)
    agrees = geo._chain_agrees(region, chain)
    assert agrees
    wo, wi = geo._chain_wedges(region, chain, True, agrees)
    pts = chain[:-1]
    assert len(wo) == len(pts)
    poly = Polygon(outer, [hole])
    probe = np.array([[1, 1], [1, -1], [-1, 1], [-1, -1], [1, 0], [0, 1], [-1, 0], [0, -1]],
                     float)
    for p, o, i in zip(pts, wo, wi):
        got = geo._Region._in_wedge(probe, np.broadcast_to(o, probe.shape),
                                    np.broadcast_to(i, probe.shape))
        want = [poly.buffer(1e-9).covers(Point(p + 1e-3 * d)) for d in probe]
        np.testing.assert_array_equal(got, want)


def test_unwrap_known_answers():
    np.testing.assert_allclose(geo._unwrap(np.array([0.9, 0.95, 0.05, 0.1]), 1.0),
                               [0.9, 0.95, 1.05, 1.1])
    np.testing.assert_allclose(geo._unwrap(np.array([0.9, 0.1, 0.2]), 1.0), [0.9, 1.1, 1.2])
    np.testing.assert_allclose(geo._unwrap(np.array([0.1, 0.9, 0.15]), 1.0), [0.1, 0.9, 1.15])
    np.testing.assert_allclose(geo._unwrap(np.array([3.6, 0.4, 1.0]), 4.0), [3.6, 4.4, 5.0])
    np.testing.assert_allclose(geo._unwrap(np.array([3.6, 2.0]), 4.0), [3.6, 2.0])
    # several turns behind: unwrapped until within half a turn
    np.testing.assert_allclose(geo._unwrap(np.array([9.5, 0.5]), 1.0), [9.5, 9.5])
    s = np.array([0.2, 0.8])
    out = geo._unwrap(s, 1.0)
    np.testing.assert_array_equal(out, [0.2, 0.8])
    out[0] = 5.0
    assert s[0] == 0.2  # a copy


def test_pad_layout_known_answers():
    empty = geo._pad(np.zeros((0, 2)), np.zeros(0), np.zeros(0, np.int64), 0, True)
    assert empty.points.shape == (0, 2, 2) and empty.radii.shape == (0, 2)
    assert empty.counts.shape == (0,) and empty.counts.dtype == np.int64 and empty.closed
    assert not geo._pad(np.zeros((0, 2)), np.zeros(0), np.zeros(0, np.int64), 0, False).closed
    # one path of two knots
    one = geo._pad(np.array([[0.0, 0.0], [0.0, 2.0]]), np.array([0.0, 2.0]),
                   np.array([0, 0]), 1, False)
    np.testing.assert_array_equal(one.points, [[[0, 0], [0, 2]]])
    np.testing.assert_array_equal(one.counts, [2])
    assert one.points.shape == (1, 2, 2) and not one.closed
    # three paths; repeated radii (zero-length steps) are dropped in every path, shorter
    # paths are padded with their last knot, a path that stays put has two equal knots
    pts = np.array([[0, 0], [0, 1], [0, 1], [0, 3],      # path 0: a repeated knot
                    [5, 5], [5, 5],                      # path 1: stays put
                    [1, 0], [1, 1], [1, 1], [2, 2]], float)  # path 2: a repeated knot
    rad = np.array([0, 1, 1, 3, 0, 0, 0, 1, 1, 1 + np.sqrt(2)])
    owner = np.array([0, 0, 0, 0, 1, 1, 2, 2, 2, 2])
    g = geo._pad(pts, rad, owner, 3, True)
    np.testing.assert_array_equal(g.counts, [3, 2, 3])
    np.testing.assert_array_equal(g.points, [[[0, 0], [0, 1], [0, 3]],
                                             [[5, 5], [5, 5], [5, 5]],
                                             [[1, 0], [1, 1], [2, 2]]])
    np.testing.assert_array_equal(g.radii, [[0, 1, 3], [0, 0, 0], [0, 1, 1 + np.sqrt(2)]])
    assert g.closed
