"""Geodesic growing, step by step: the C0 vertices, riders, shared knots and the public entry.

The private steps are checked against what their docstrings promise, the
public :func:`geodesic` against independent oracles: a brute-force geodesic
distance (visibility graph of every vertex of the part, visibility decided
by shapely, scipy's Dijkstra), shapely's distances to the chains, and known
answers on rectangles, roofs, valleys, notched cores and containment.
"""

from types import SimpleNamespace

import numpy as np
import pytest
import scipy.sparse
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from scipy.sparse.csgraph import dijkstra
from shapely.geometry import LineString, Polygon

from growmorph.core_increment import geodesic as geo
from growmorph.core_increment.geodesic import DEFAULT_SPACING, geodesic

# --------------------------------------------------------------------------
# _share_knots


def flat(paths):
    """Flat (points, radii, owner) of paths given as [(points, radii)]."""
    pts = np.concatenate([np.asarray(p, float) for p, _ in paths])
    rad = np.concatenate([np.asarray(r, float) for _, r in paths])
    owner = np.repeat(np.arange(len(paths)), [len(p) for p, _ in paths])
    return pts, rad, owner


def share(paths, scale=1.0):
    return geo._share_knots([np.asarray(p, float) for p, _ in paths],
                            [np.asarray(r, float) for _, r in paths], scale)


def assert_shared(got, want):
    pts, rad, owner = flat(want)
    np.testing.assert_array_equal(got[0], pts)
    np.testing.assert_array_equal(got[1], rad)
    np.testing.assert_array_equal(got[2], owner)
    assert got[3] == len(want)


def test_share_knots_of_no_paths_is_empty():
    pts, rad, owner, n = geo._share_knots([], [], 1.0)
    assert pts.shape == (0, 2) and rad.shape == (0,) and owner.shape == (0,) and n == 0
    assert owner.dtype == np.int64 and pts.dtype == rad.dtype == np.float64


def test_share_knots_gives_each_segment_the_knots_of_its_motion_strictly_inside_it():
    # a, b, c run along y = 0 in +x with radius x (one motion); d is parallel
    # (same direction and radius origin) on y = 1: another line, another motion
    a = ([[0, 0], [3, 0]], [0, 3])
    d = ([[0, 1], [2, 1]], [0, 2])
    b = ([[1, 0], [2, 0]], [1, 2])
    c = ([[0, 0], [1, 0]], [0, 1])
    got = share([a, d, b, c])
    # a takes the knot at radius 1 once (b's start and c's end are one knot)
    assert_shared(got, [([[0, 0], [1, 0], [2, 0], [3, 0]], [0, 1, 2, 3]), d, b, c])


def test_share_knots_of_two_overlapping_segments():
    p = ([[0, 0], [2, 0]], [0, 2])
    q = ([[1, 0], [3, 0]], [1, 3])
    got = share([p, q])
    assert_shared(got, [([[0, 0], [1, 0], [2, 0]], [0, 1, 2]),
                        ([[1, 0], [2, 0], [3, 0]], [1, 2, 3])])


def test_share_knots_on_a_slanted_line_keeps_bends_and_follows_the_radius():
    # one motion along u = (0.6, 0.8); the second path bends first (its
    # radius at the bend is the arc length so far)
    p = ([[0, 0], [3, 4]], [0, 5])
    q = ([[-1, 0], [0.6, 0.8], [1.8, 2.4]], [0, 1, 3])
    got = share([p, q])
    assert_shared(got, [([[0, 0], [0.6, 0.8], [1.8, 2.4], [3, 4]], [0, 1, 3, 5]), q])


@pytest.mark.parametrize("paths", [
    # a fan from one point: other directions are other motions
    [([[0, 0], [2, 0]], [0, 2]), ([[0, 0], [0, 1]], [0, 1]),
     ([[0, 0], [-1.2, 1.6]], [0, 2]), ([[0, 0], [0.6, 0.8]], [0, 1])],
    # one line and direction, radii shifted by one: not one motion
    [([[0, 0], [2, 0]], [0, 2]), ([[0, 0], [2, 0]], [1, 3])],
    # opposite directions on one line
    [([[0, 0], [2, 0]], [0, 2]), ([[2, 0], [0, 0]], [0, 2])],
])
def test_share_knots_leaves_different_motions_alone(paths):
    assert_shared(share(paths), paths)


def test_share_knots_ignores_steps_shorter_than_a_billionth_of_the_scale():
    tiny = ([[0, 0], [1e-9, 0]], [0, 1e-9])  # exactly 1e-9 long: no motion
    long = ([[0, 0], [1, 0]], [0, 1])
    assert_shared(share([tiny, long]), [tiny, long])
    longer = ([[0, 0], [2e-9, 0]], [0, 2e-9])
    got = share([longer, long])
    assert_shared(got, [longer, ([[0, 0], [2e-9, 0], [1, 0]], [0, 2e-9, 1])])


def test_share_knots_tolerance_scales_with_the_part():
    # at size 1000 a sideways offset of 1e-9 is rounding: one motion
    s = 1000.0
    p = ([[0, 0], [2 * s, 0]], [0, 2 * s])
    q = ([[s, 1e-9], [3 * s, 1e-9]], [s, 3 * s])
    got = share([p, q], scale=s)
    assert_shared(got, [([[0, 0], [s, 1e-9], [2 * s, 0]], [0, s, 2 * s]),
                        ([[s, 1e-9], [2 * s, 0], [3 * s, 1e-9]], [s, 2 * s, 3 * s])])
    # at size 0.001 an offset of 1e-8 is a hundred-thousandth: two lines
    s = 1e-3
    p = ([[0, 0], [2 * s, 0]], [0, 2 * s])
    q = ([[s, 1e-8], [3 * s, 1e-8]], [s, 3 * s])
    assert_shared(share([p, q], scale=s), [p, q])
    # and a step of 5e-10 is real there, the same step is not at size 1000
    p = ([[0, 0], [5e-10, 0]], [0, 5e-10])
    q = ([[0, 0], [1e-3, 0]], [0, 1e-3])
    assert_shared(share([p, q], scale=1e-3),
                  [p, ([[0, 0], [5e-10, 0], [1e-3, 0]], [0, 5e-10, 1e-3])])
    assert_shared(share([p, q], scale=1e3), [p, q])


def interpolate(pts, rad, r):
    """The position at radius ``r`` on a path (knots ``pts`` at radii ``rad``)."""
    if r >= rad[-1]:
        return pts[-1]
    k = int(np.searchsorted(rad, r, side="right"))
    f = (r - rad[k - 1]) / (rad[k] - rad[k - 1])
    return pts[k - 1] + f * (pts[k] - pts[k - 1])


@settings(max_examples=60, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 2), st.integers(0, 6), st.integers(1, 5)),
                min_size=2, max_size=12),
       st.floats(0.0, 2 * np.pi), st.sampled_from([1e-3, 1.0, 1e3]))
def test_property_shared_knots_keep_every_path_and_stack_its_motion_exactly(segs, angle, s):
    # segments on three parallel lines in one direction, radius = position along the line
    u = np.array([np.cos(angle), np.sin(angle)])
    n = np.array([-u[1], u[0]])
    paths = [(np.array([a * u + line * n, (a + b) * u + line * n]) * s,
              np.array([a, a + b], float) * s) for line, a, b in segs]
    pts, rad, owner, k = share(paths, scale=s)
    assert k == len(paths)
    for i, (p, r) in enumerate(paths):
        mine = owner == i
        # the original knots stay, in order, and the new ones lie on the path
        assert np.array_equal(pts[mine][[0, -1]], p) and np.array_equal(rad[mine][[0, -1]], r)
        assert np.all(np.diff(rad[mine]) > 0)
        for x, rx in zip(pts[mine], rad[mine]):
            np.testing.assert_allclose(x, interpolate(p, r, rx), atol=1e-12 * s)
    # stacked paths (one line) take the same knots: positions agree to the bit
    for i in range(len(paths)):
        for j in range(i):
            lo = max(paths[i][1][0], paths[j][1][0])
            hi = min(paths[i][1][1], paths[j][1][1])
            if segs[i][0] != segs[j][0] or lo >= hi:
                continue
            for r in np.linspace(lo, hi, 7):
                a = interpolate(pts[owner == i], rad[owner == i], r)
                b = interpolate(pts[owner == j], rad[owner == j], r)
                assert np.array_equal(a, b)


# --------------------------------------------------------------------------
# _ride_along and _resolve_riders


def test_ride_along_joins_the_path_at_a_millionth_of_its_first_step_once():
    paths = [np.array([[1.0, 2.0], [1.0, 6.0], [4.0, 10.0]])]
    radii = [np.array([0.0, 4.0, 9.0])]
    joined = set()
    start = np.array([0.0, 0.0])
    p, r = geo._ride_along(paths, radii, 0, start, joined)
    join = np.array([1.0, 2.0 + 4e-6])
    np.testing.assert_allclose(paths[0], [[1, 2], join, [1, 6], [4, 10]], rtol=0, atol=1e-15)
    np.testing.assert_allclose(radii[0], [0, 4e-6, 4, 9], rtol=1e-15, atol=0)
    assert joined == {0}
    np.testing.assert_array_equal(p, np.vstack([start, paths[0][1:]]))
    np.testing.assert_array_equal(r, radii[0])
    assert r is not radii[0]
    # a second rider shares the join knot: the path is not split again
    p2, r2 = geo._ride_along(paths, radii, 0, np.array([5.0, 5.0]), joined)
    assert len(paths[0]) == 4 and len(radii[0]) == 4
    np.testing.assert_array_equal(p2[1:], p[1:])
    np.testing.assert_array_equal(r2, r)


def test_ride_along_splits_a_slanted_first_step_on_its_line():
    paths = [np.array([[3.0, 1.0], [6.0, 5.0]])]
    radii = [np.array([0.0, 5.0])]
    geo._ride_along(paths, radii, 0, np.array([0.0, 0.0]), set())
    np.testing.assert_allclose(paths[0][1], [3.0 + 3e-6, 1.0 + 4e-6], rtol=0, atol=1e-15)
    np.testing.assert_allclose(radii[0][1], 5e-6, rtol=1e-12)


def holder(key, sig, start, end):
    start, end = np.asarray(start, float), np.asarray(end, float)
    return (key, sig, np.array([start, end]), np.array([0.0, float(np.hypot(*(end - start)))]))


def rider(key, sig, j):
    return (key, sig, None, j)


CORNERS = SimpleNamespace(pts=np.array([[0.0, 0.0], [10.0, 0.0], [20.0, 0.0], [30.0, 0.0]]))


def rides(result, k, h):
    """Whether entry ``k`` of the result rides entry ``h`` (after its first knot)."""
    p, r = result[k]
    hp, hr = result[h]
    return np.array_equal(p[1:], hp[1:]) and np.array_equal(r, hr)


@pytest.mark.parametrize("sigs, nearer", [
    ((0.9, 1.0, 1.5), 0),   # the left neighbour's foot is nearer
    ((0.2, 1.0, 1.1), 2),   # the right one's
    ((1.0, 1.5, 1.9), 2),
])
def test_a_rider_rides_the_neighbour_with_the_nearer_foot(sigs, nearer):
    entries = [holder(1, sigs[0], [1, 0], [1, 3]), rider(1.5, sigs[1], 1),
               holder(2, sigs[2], [2, 0], [2, 4])]
    out = geo._resolve_riders(entries, CORNERS, False)
    assert len(out) == 3
    assert rides(out, 1, nearer)
    np.testing.assert_array_equal(out[1][0][0], CORNERS.pts[1])  # it starts at its corner
    other = 2 - nearer
    assert len(out[other][0]) == 2  # the other holder gets no join knot
    assert len(out[nearer][0]) == 3


def test_a_rider_compares_with_the_next_holders_not_the_farther_ones():
    entries = [holder(0, 0.1, [0, 0], [0, 1]), holder(1, 0.5, [1, 0], [1, 1]),
               holder(2, 0.95, [2, 0], [2, 1]), rider(2.5, 1.0, 2),
               holder(3, 1.2, [3, 0], [3, 1]), holder(4, 1.4, [4, 0], [4, 1])]
    out = geo._resolve_riders(entries, CORNERS, False)
    assert rides(out, 3, 2)
    entries = [holder(0, 0.1, [0, 0], [0, 1]), holder(1, 0.5, [1, 0], [1, 1]),
               holder(2, 0.7, [2, 0], [2, 1]), rider(2.5, 1.0, 2),
               holder(3, 1.2, [3, 0], [3, 1]), holder(4, 1.21, [4, 0], [4, 1])]
    out = geo._resolve_riders(entries, CORNERS, False)
    assert rides(out, 3, 4)


def test_a_run_of_riders_rides_the_holders_around_it_and_skips_still_paths():
    still = (0, 0.95, np.array([[5.0, 0.0], [5.0, 0.0]]), np.array([0.0, 0.0]))
    entries = [holder(0, 0.5, [1, 0], [1, 1]), still, rider(1.2, 1.0, 1),
               rider(1.4, 2.0, 2), holder(2, 2.2, [2, 0], [2, 1])]
    out = geo._resolve_riders(entries, CORNERS, False)
    assert rides(out, 2, 0)  # the still path is no holder, however near
    assert rides(out, 3, 4)
    np.testing.assert_array_equal(out[1][0], still[2])
    assert np.all(np.isfinite(np.concatenate([p for p, _ in out])))


def test_riders_with_nothing_moving_stay_at_their_corners():
    entries = [rider(0.5, 1.0, 1), rider(0.7, 2.0, 2)]
    out = geo._resolve_riders(entries, CORNERS, False)
    for (p, r), j in zip(out, (1, 2)):
        np.testing.assert_array_equal(p, [CORNERS.pts[j], CORNERS.pts[j]])
        np.testing.assert_array_equal(r, [0.0, 0.0])


@pytest.mark.parametrize("closed, want", [(True, 2), (False, 1)])
def test_on_a_closed_front_a_first_rider_may_ride_the_last_holder(closed, want):
    entries = [rider(0, 5.0, 0), holder(1, 1.0, [1, 0], [1, 1]),
               holder(2, 4.9, [2, 0], [2, 1])]
    out = geo._resolve_riders(entries, CORNERS, closed)
    assert rides(out, 0, want)


@pytest.mark.parametrize("closed, want", [(True, 0), (False, 1)])
def test_on_a_closed_front_a_last_rider_may_ride_the_first_holder(closed, want):
    entries = [holder(0, 0.1, [1, 0], [1, 1]), holder(1, 5.0, [2, 0], [2, 1]),
               rider(2, 0.2, 3)]
    out = geo._resolve_riders(entries, CORNERS, closed)
    assert rides(out, 2, want)


# --------------------------------------------------------------------------
# geodesic (and the C0 vertices it inserts) against a brute-force oracle


def outer_of(c1):
    """The outer ring of a part around the core, from its cut chain."""
    return c1[1:-2] if np.array_equal(c1[1], c1[-2]) else c1[:-1]


def part_polygon(c1, c0, closed):
    if closed:
        return Polygon(outer_of(c1), [c0[:-1]])
    return Polygon(np.vstack([c1, c0[-2:0:-1]]))


def size_of(*chains):
    return float(np.hypot(*np.ptp(np.vstack(chains), axis=0)))


def geodesic_distance(poly, c0, pts):
    """Distances inside ``poly`` from the chain ``c0`` to ``pts``, by brute force.

    Dijkstra over every vertex of the part and the points, joined where
    shapely says the segment lies in the (slightly fattened) part; each node
    is joined to C0 at its projection on every edge and at the edge's ends
    where those are visible (a nearest point hidden from a node is reached
    over another vertex).
    """
    scale = size_of(np.asarray(poly.exterior.coords))
    fat = poly.buffer(1e-9 * scale)
    rings = [poly.exterior] + list(poly.interiors)
    nodes = np.vstack([np.asarray(r.coords)[:-1] for r in rings] + [pts])
    n = len(nodes)

    def seen(p, q):
        return shapely.covers(fat, shapely.linestrings(np.stack([p, q], axis=1)))

    a, b = c0[:-1], c0[1:]
    e = b - a
    t = np.clip(((nodes[:, None] - a[None]) * e[None]).sum(-1) / (e * e).sum(-1)[None], 0, 1)
    d0 = np.full(n, np.inf)
    for cand in (a[None] + t[..., None] * e[None], np.broadcast_to(a[None], t.shape + (2,)),
                 np.broadcast_to(b[None], t.shape + (2,))):
        for k in range(len(a)):
            dd = np.hypot(*(cand[:, k] - nodes).T)
            ok = seen(nodes, cand[:, k]) | (dd <= 1e-12 * scale)
            d0 = np.where(ok, np.minimum(d0, dd), d0)
    i, j = np.triu_indices(n, 1)
    vis = seen(nodes[i], nodes[j])
    i, j = i[vis], j[vis]
    w = np.hypot(*(nodes[i] - nodes[j]).T)
    src = np.flatnonzero(np.isfinite(d0))
    # sparse, with explicit tiny weights: a dense graph drops weights below 1e-8
    rows = np.concatenate([np.zeros(len(src), int), 1 + i, 1 + j])
    cols = np.concatenate([1 + src, 1 + j, 1 + i])
    vals = np.maximum(np.concatenate([d0[src], w, w]), 1e-300)
    graph = scipy.sparse.csr_matrix((vals, (rows, cols)), shape=(n + 1, n + 1))
    return dijkstra(graph, directed=True, indices=0)[1 + n - len(pts):]


def dense_points(c1, spacing, closed):
    """The moving vertices: C1 with every edge cut into equal pieces no longer than ``spacing``."""
    chain = np.vstack([outer_of(c1), outer_of(c1)[:1]]) if closed else c1
    out = [chain[0]]
    for a, b in zip(chain[:-1], chain[1:]):
        k = max(1, int(np.ceil(np.hypot(*(b - a)) / spacing)), 2 if len(chain) == 2 else 1)
        out += [a + (b - a) * i / k for i in range(1, k + 1)]
    out = np.array(out)
    return out[:-1] if closed else out[1:-1]


def path_of(g, k):
    return g.points[k, :g.counts[k]], g.radii[k, :g.counts[k]]


def sliding(g, scale):
    """Riders: paths whose first step (along C0) is longer than its radius."""
    steps = np.hypot(*(g.points[:, 1] - g.points[:, 0]).T)
    return steps > g.radii[:, 1] + 1e-9 * scale


def check_part(c1, c0, g, closed=False, spacing=None):
    """Every promise of :func:`geodesic` on one part; returns (riders, extras)."""
    c1, c0 = np.asarray(c1, float), np.asarray(c0, float)
    poly = part_polygon(c1, c0, closed)
    scale = size_of(*([outer_of(c1), c0] if closed else [c1, c0]))
    spacing = DEFAULT_SPACING * scale if spacing is None else spacing
    n = len(g)
    assert g.closed == closed
    ends = g.points[np.arange(n), g.counts - 1]
    starts = g.points[:, 0]
    # paths start on C0 and end on C1
    assert shapely.distance(LineString(c0), shapely.points(starts)).max() <= 1e-12 * scale
    along = LineString(np.vstack([outer_of(c1), outer_of(c1)[:1]]) if closed else c1)
    assert shapely.distance(along, shapely.points(ends)).max() <= 1e-12 * scale
    # in front order along C1 (a part around the core: around the outer ring once)
    pos = shapely.line_locate_point(along, shapely.points(ends))
    for k in range(1, n) if closed else ():  # once around: past the start again
        if pos[k] < pos[k - 1] - 0.5 * along.length:
            pos[k:] += along.length
    assert np.all(np.diff(pos) >= -1e-9 * scale)
    riders = sliding(g, scale)
    fat = poly.buffer(1e-9 * scale)
    for k in range(n):
        p, r = path_of(g, k)
        assert r[0] == 0.0
        assert np.all(np.diff(r) > 0) or (len(r) == 2 and r[1] == 0)
        inside = p[1:] if riders[k] else p  # a rider's slide takes no time
        assert fat.covers(LineString(inside)) or not np.ptp(inside, axis=0).any()
        if not riders[k]:  # radii are arc lengths
            arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(p, axis=0).T))])
            np.testing.assert_allclose(r, arc, rtol=0, atol=1e-9 * scale)
    # each path is a shortest path: as long as the brute-force distance
    d = geodesic_distance(poly, c0, ends)
    np.testing.assert_allclose(g.radii[np.arange(n), g.counts - 1][~riders], d[~riders],
                               rtol=1e-9, atol=1e-12 * scale)
    # one path per moving vertex, and one more per C0 vertex no path starts at
    dense = dense_points(c1, spacing, closed)
    mine = np.hypot(*(ends[:, None] - dense[None]).transpose(2, 0, 1)) <= 1e-12 * scale
    own = mine & ~riders[:, None]
    assert np.all(own.sum(axis=0) == 1)
    extras = np.flatnonzero(~own.any(axis=1))
    assert len(g) == len(dense) + len(extras)
    corners = c0[:-1] if closed else c0[1:-1]
    at = (starts[:, None] == corners[None]).all(axis=2)  # exactly at a corner
    assert at.any(axis=0).all()  # every C0 vertex is where some path starts
    assert np.all(at[extras].sum(axis=1) == 1)
    assert np.all(at[extras].sum(axis=0) <= 1)
    assert not (at[extras].any(axis=0) & at[~np.isin(np.arange(n), extras)].any(axis=0)).any()
    # riders move with a neighbour on the front, to the bit
    for k in np.flatnonzero(riders):
        assert k in extras
        others = [h for h in range(n) if not riders[h]]
        before = [h for h in others if h < k]
        after = [h for h in others if h > k]
        near = ([before[-1]] if before else []) + ([after[0]] if after else [])
        if closed:
            near += [others[0], others[-1]]
        p, r = path_of(g, k)
        grid = np.linspace(r[1], r[-1], 9)
        assert any(all(np.array_equal(interpolate(p, r, x), interpolate(*path_of(g, h), x))
                       for x in grid) for h in near)
    return riders, extras


def roof(e, x0):
    """A part over a flat roof at (x0, e): its fan meets C1 in a sliver."""
    c0 = np.array([[-1, 0], [x0, e], [1, 0]], float)
    c1 = np.array([[-1, 0], [-1, 1], [1, 1], [1, 0]], float)
    return c1, c0


def mirrored(*chains):
    return [c * [-1.0, 1.0] for c in chains]


def exact_path_at(g, corner, scale):
    """The one path from ``corner``, which must not slide (it is a C0 reflex corner's own)."""
    k = np.flatnonzero((g.points[:, 0] == corner).all(axis=1))
    assert len(k) == 1
    assert not sliding(g, scale)[k[0]]
    return path_of(g, k[0])


@pytest.mark.parametrize("mirror", [False, True])
@pytest.mark.parametrize("x0", [0.01, 0.045, 0.085])
@pytest.mark.parametrize("e", [1e-6, 4e-7])
def test_a_flat_reflex_corner_gets_its_own_path_from_its_thin_fan(e, x0, mirror):
    c1, c0 = roof(e, x0)
    if mirror:
        c1, c0 = mirrored(c1, c0)
    g = geodesic(c1, c0, spacing=0.1)
    riders, extras = check_part(c1, c0, g, spacing=0.1)
    assert len(extras) == 1 and not riders.any()
    p, r = exact_path_at(g, c0[1], 2.0)
    # straight up from the corner to the top edge, where its fan meets it
    assert len(p) == 2 and p[1][1] == 1.0
    assert abs(p[1][0] - c0[1][0]) <= 2 * e + 1e-12


def test_several_corners_are_searched_at_once_on_edges_of_their_own():
    # three flat roofs under three C1 edges of different directions
    c0 = np.array([[-1, 0], [-0.52, 2e-6], [0.05, 0], [0.53, 3e-6], [1, 0]], float)
    c1 = np.array([[-1, 0], [-1, 1], [0, 1.3], [1, 1], [1, 0]], float)
    for a, b in ((c1, c0), mirrored(c1, c0)):
        g = geodesic(a, b, spacing=0.1)
        riders, extras = check_part(a, b, g, spacing=0.1)
        starts = g.points[extras, 0]
        for corner in b[[1, 3]]:
            exact_path_at(g, corner, 2.0)
        assert len(starts) >= 2


def test_a_flat_c0_vertex_rides_even_where_a_probe_would_sit_on_it():
    # (0.05, 0) is flat: the feet jump over it (no fan), although the point of
    # C1 right above it (the middle of its gap) has its foot exactly there
    c0 = np.array([[-1, 0], [0.05, 0], [1, 0]], float)
    c1 = np.array([[-1, 0], [-1, 1], [1, 1], [1, 0]], float)
    g = geodesic(c1, c0, spacing=0.1)
    riders, extras = check_part(c1, c0, g, spacing=0.1)
    assert len(extras) == 1 and riders[extras].all()
    np.testing.assert_array_equal(g.points[extras[0], 0], c0[1])


@pytest.mark.parametrize("mirror", [False, True])
def test_a_valley_corner_rides_its_nearer_neighbour_on_the_front(mirror):
    c0 = np.array([[-1, 0], [0.03, -0.2], [1, 0]], float)
    c1 = np.array([[-1, 0], [-1, 1], [1, 1], [1, 0]], float)
    if mirror:
        c1, c0 = mirrored(c1, c0)
    g = geodesic(c1, c0, spacing=0.1)
    riders, extras = check_part(c1, c0, g, spacing=0.1)
    assert len(extras) == 1 and riders[extras].all()


def test_corners_that_paths_start_at_get_no_second_path():
    # wide roofs: their fans hold moving vertices already
    c0 = np.array([[-1, 0], [-0.5, 0.3], [0, 0], [0.5, 0.3], [1, 0]], float)
    c1 = np.array([[-1, 0], [-1, 1], [1, 1], [1, 0]], float)
    g = geodesic(c1, c0, spacing=0.1)
    riders, extras = check_part(c1, c0, g, spacing=0.1)
    assert len(extras) == 1  # the valley at (0, 0) only
    np.testing.assert_array_equal(g.points[extras[0], 0], c0[2])


def test_a_corner_past_the_last_moving_vertex_joins_the_last_gap():
    # the last C0 edge rises steeply to v_I1: the roof before it faces the
    # last piece of C1 only
    c0 = np.array([[-1, 0], [0.7, 0.0], [0.8, 0.5], [1, 0.5]], float)
    c1 = np.array([[-1, 0], [-1, 1], [1, 1], [1, 0.5]], float)
    for a, b in ((c1, c0), mirrored(c1, c0)):
        g = geodesic(a, b, spacing=0.1)
        check_part(a, b, g, spacing=0.1)


@pytest.mark.parametrize("s", [1e-3, 1.0, 1e3])
def test_growth_does_not_depend_on_the_part_s_size(s):
    c1, c0 = roof(4e-7, 0.01)
    ref = geodesic(c1, c0, spacing=0.1)
    for a, b in ((c1 * s, c0 * s), mirrored(c1 * s, c0 * s)):
        g = geodesic(a, b, spacing=0.1 * s)
        check_part(a, b, g, spacing=0.1 * s)
        assert len(g) == len(ref)
        np.testing.assert_allclose(np.abs(g.points) / s, np.abs(ref.points), atol=1e-12)
        np.testing.assert_allclose(g.radii / s, ref.radii, atol=1e-12)


def test_spacing_and_density_set_how_densely_c1_is_sampled():
    c0 = np.array([[0.0, 0.0], [4.0, 0.0]])
    c1 = np.array([[0.0, 0.0], [0.0, 2.0], [4.0, 2.0], [4.0, 0.0]])
    size = np.hypot(4.0, 2.0)
    default = DEFAULT_SPACING * size
    for kw, spacing in (({}, default), ({"density": 2.0}, default / 2),
                        ({"density": 0.5}, default * 2),
                        ({"spacing": 0.5}, 0.5), ({"spacing": 0.5, "density": 3.0}, 0.5)):
        g = geodesic(c1, c0, **kw)
        check_part(c1, c0, g, spacing=spacing)
        assert len(g) == len(dense_points(c1, spacing, False))
    assert len(geodesic(c1, c0, spacing=0.5)) == 4 + 8 + 4 - 1
    # a C1 of one edge still gets a moving vertex
    g = geodesic(np.array([[0.0, 0.0], [4.0, 0.0]]),
                 np.array([[0.0, 0.0], [2.0, -1.0], [4.0, 0.0]]), spacing=10.0)
    assert len(g) == 2 and g.radii.max() > 0


def ring_part(core, outer, touching=False, mirror=False):
    """A part around ``core`` inside ``outer``, cut as the decomposition cuts it: from
    ``core[0]`` to ``outer[0]``, its nearest point (or the same point, touching)."""
    c0 = np.vstack([core, core[:1]])
    c1 = np.vstack([outer, outer[:1]]) if touching else \
        np.vstack([core[:1], outer, outer[:1], core[:1]])
    if mirror:
        c1, c0 = mirrored(c1, c0)
    return c1, c0


def polygon_core(n, r=1.0, x=0.0):
    a = np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([x + r * np.cos(a), r * np.sin(a)])


SQUARE = np.array([[3, 0], [3, 3], [-3, 3], [-3, -3], [3, -3]], float)


@pytest.mark.parametrize("s, mirror", [(1e-3, False), (1.0, True)])
def test_a_part_around_the_core_grows_from_every_core_vertex(s, mirror):
    c1, c0 = ring_part(polygon_core(64) * s, SQUARE * s, mirror=mirror)
    g = geodesic(c1, c0, closed=True)
    riders, extras = check_part(c1, c0, g, closed=True)
    assert len(extras) >= 8 and not riders.any()  # thin fans: corners of their own
    c1, c0 = ring_part(polygon_core(64), SQUARE, mirror=mirror)
    ref = geodesic(c1, c0, closed=True)
    np.testing.assert_allclose(g.radii, s * ref.radii, rtol=0, atol=1e-12 * s)
    # the outer corners are reached last, over the core's nearest vertex
    assert g.radii.max() == pytest.approx(s * (3 * np.sqrt(2) - 1), rel=1e-12)


@pytest.mark.parametrize("mirror", [False, True])
def test_a_part_around_the_core_touching_it_grows_from_the_core_outline(mirror):
    c1, c0 = ring_part(polygon_core(40, x=2.0), SQUARE, touching=True, mirror=mirror)
    g = geodesic(c1, c0, closed=True)
    check_part(c1, c0, g, closed=True)
    # the outer ring's vertices all move (the touching one stays put)
    assert len(g) >= len(dense_points(c1, DEFAULT_SPACING * 6 * np.sqrt(2), True))


@pytest.mark.parametrize("mirror", [False, True])
def test_paths_around_a_notched_core_bend_around_it(mirror):
    # a core with a deep notch on the left: the notch's far side is reached round its lips
    core = np.array([[1, 0], [1, 1], [-1, 1], [-1, 0.2], [0.5, 0.2], [0.5, -0.2], [-1, -0.2],
                     [-1, -1], [1, -1]], float)
    c1, c0 = ring_part(core, SQUARE, mirror=mirror)
    g = geodesic(c1, c0, closed=True)
    check_part(c1, c0, g, closed=True)
    assert (g.counts > 2).any()  # some paths bend at a lip of the notch


@st.composite
def star_parts(draw):
    """A star-shaped polygon cut into C0 (some consecutive vertices) and C1 (the rest)."""
    n = draw(st.integers(5, 12))
    radii = np.array(draw(st.lists(st.floats(0.3, 1.5), min_size=n, max_size=n)))
    jitter = np.array(draw(st.lists(st.floats(0.0, 0.8), min_size=n, max_size=n)))
    a = (np.arange(n) + jitter) * 2 * np.pi / n
    ring = np.column_stack([np.cos(a), np.sin(a)]) * radii[:, None]
    k = draw(st.integers(2, n - 2))  # C0 has k edges
    c0 = ring[:k + 1]
    c1 = np.vstack([ring[:1], ring[n - 1:k:-1], ring[k:k + 1]])
    return c1, c0


@settings(max_examples=12, deadline=None)
@given(star_parts(), st.booleans())
def test_property_every_path_is_shortest_and_every_c0_vertex_starts_one(part, mirror):
    c1, c0 = mirrored(*part) if mirror else part
    ring = np.vstack([c1, c0[-2:0:-1]])
    assume(Polygon(ring).is_valid)
    g = geodesic(c1, c0, spacing=0.2)
    check_part(c1, c0, g, spacing=0.2)


def test_points_next_to_a_reflex_end_of_c0_grow_straight_from_it():
    # found by hypothesis: v_I0 = (0.5, 0) is a dent of a star; the first
    # C1 edge leaves it into the part, C0's first edge is hidden behind it
    c0 = np.array([[0.5, 0.0], [0.8660254, 0.5], [0.5, 0.8660254]])
    c1 = np.array([[0.5, 0.0], [0.96592583, -0.25881905], [0.25, -0.4330127], [0.0, -1.0],
                   [-0.5, -0.8660254], [-0.8660254, -0.5], [-1.0, 0.0], [-0.8660254, 0.5],
                   [-0.5, 0.8660254], [0.0, 1.0], [0.5, 0.8660254]])
    g = geodesic(c1, c0, spacing=0.2)
    first = g.points[0, g.counts[0] - 1]
    assert g.radii[0, g.counts[0] - 1] == pytest.approx(np.hypot(*(first - c0[0])))
