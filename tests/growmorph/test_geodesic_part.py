"""One part's geodesic growth as one compiled call against the array code, bit for bit.

``geodesic`` runs :mod:`growmorph.core_increment._geodesic_part`; the array
code it replaced (``geodesic._geodesic_arrays`` with ``_Region``,
``_Source``, ``_Field`` and the functions around them) is the oracle:
whole parts (open and around the core, riders and corners of their own,
node graphs past the dense relaxation's size, the thesis's spiral) and each
compiled piece against its array piece. Equality is exact (``tobytes``).
The same tests run with ``NUMBA_DISABLE_JIT=1``.
"""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import growmorph
from growmorph.core_increment import _geodesic_kernels as K
from growmorph.core_increment import _geodesic_part as P
from growmorph.core_increment import geodesic as geo
from growmorph.examples import spiral_arm
from growmorph.tolerance import scale_of

PROPERTY = settings(max_examples=20, deadline=None, derandomize=True,
                    suppress_health_check=[HealthCheck.too_slow])
SCALES = (1e-3, 1.0, 1e3)


def same(got, want):
    got, want = np.asarray(got), np.asarray(want)
    assert got.shape == want.shape and got.dtype == want.dtype
    assert got.tobytes() == want.tobytes(), (got, want)


def same_growth(got, want):
    same(got.points, want.points)
    same(got.counts, want.counts)
    same(got.radii, want.radii)
    assert got.closed == want.closed


def arrays_of(c1, c0, closed=False, spacing=None, density=1.0):
    """The array code's growth of a part, as ``geodesic`` set it up."""
    c1, c0 = np.asarray(c1, float), np.ascontiguousarray(c0, float)
    rings, chain = geo._rings_and_chain(c1, c0, closed)
    return geo._geodesic_arrays(rings, chain, c0, closed, spacing, density)


def status_of(c1, c0, closed=False):
    c1, c0 = np.asarray(c1, float), np.ascontiguousarray(c0, float)
    rings, chain = geo._rings_and_chain(c1, c0, closed)
    v = np.ascontiguousarray(np.concatenate(rings))
    return P.grow_part_compiled(c1, c0, closed, np.nan, geo.DEFAULT_SPACING, 1.0,
                                geo._DENSE_NODES, 9, v, len(rings[0]),
                                np.ascontiguousarray(chain))[0]


def check(c1, c0, closed=False, spacing=None, density=1.0):
    g = geo.geodesic(c1, c0, closed=closed, spacing=spacing, density=density)
    same_growth(g, arrays_of(c1, c0, closed, spacing, density))
    return g


# ------------------------------------------------------------ test parts

def random_star(rng, n, scale, lo=0.35):
    ang = np.sort(rng.uniform(0, 2 * np.pi, n))
    rad = rng.uniform(lo, 1.0, n)
    return scale * np.column_stack([rad * np.cos(ang), rad * np.sin(ang)])


def star_part(seed, scale, n=None):
    """A random star cut into C1 (from ring[0] to ring[cut]) and C0 (back to ring[0])."""
    rng = np.random.default_rng(seed)
    ring = random_star(rng, n or int(rng.integers(6, 16)), scale)
    cut = int(rng.integers(2, len(ring) - 2))
    c0 = np.concatenate([ring[cut:], ring[:1]])[::-1]
    return ring[:cut + 1], c0, rng


def ring_part(core, outer, touching=False):
    """A part around ``core`` inside ``outer``, cut as the decomposition cuts it."""
    c0 = np.vstack([core, core[:1]])
    c1 = np.vstack([outer, outer[:1]]) if touching else \
        np.vstack([core[:1], outer, outer[:1], core[:1]])
    return c1, c0


def polygon(n, r=1.0, x=0.0, phase=0.0):
    a = phase + np.linspace(0, 2 * np.pi, n, endpoint=False)
    return np.column_stack([x + r * np.cos(a), r * np.sin(a)])


SQUARE = np.array([[3, 0], [3, 3], [-3, 3], [-3, -3], [3, -3]], float)


# ------------------------------------------------------------ whole parts

@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES), st.sampled_from([None, 1.0, 2.5]))
def test_open_parts_are_the_array_codes(seed, scale, density):
    c1, c0, _ = star_part(seed, scale)
    check(c1, c0, density=density or 1.0)
    check(c1[::-1], c0[::-1], spacing=scale / 7)  # the other way round


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES), st.booleans())
def test_parts_around_a_core_are_the_array_codes(seed, scale, touching):
    rng = np.random.default_rng(seed)
    outer = 3 * random_star(rng, int(rng.integers(5, 12)), scale, lo=0.8)
    core = polygon(int(rng.integers(3, 12)), 0.8 * scale, x=0.3 * scale * rng.uniform(-1, 1),
                   phase=rng.uniform(0, 1))
    if touching:  # the outer ring passes through the core's first vertex
        outer = np.vstack([core[:1], outer[1:]])
    c1, c0 = ring_part(core, outer, touching)
    check(c1, c0, closed=True)
    check(c1[::-1], c0[::-1], closed=True)


def test_known_parts_with_riders_and_corners_of_their_own():
    # a flat valley corner rides; a reflex corner of P gets its own path; a notched core
    check(np.array([[0, 0], [0, 1], [2, 1], [2, 0]], float),
          np.array([[0, 0], [1, 0], [2, 0]], float))
    check(np.array([[0, 0], [0, 2], [4, 2], [4, 0]], float),
          np.array([[0, 0], [2, 0.3], [4, 0]], float))
    check(np.array([[0, 0], [0, 2], [4, 2], [4, 0]], float),
          np.array([[0, 0], [2, -0.3], [4, 0]], float))
    core = np.array([[1, 0], [1, 1], [-1, 1], [-1, 0.2], [0.5, 0.2], [0.5, -0.2], [-1, -0.2],
                     [-1, -1], [1, -1]], float)
    g = check(*ring_part(core, SQUARE), closed=True)
    assert (g.counts > 2).any()  # bent round the notch's lips
    g = check(*ring_part(polygon(64), SQUARE), closed=True)
    assert len(g) > 64


def test_a_node_graph_past_the_dense_size_goes_through_scipy_the_same():
    # a corridor with baffles from either side: its tips are reflex, its paths zigzag
    baffles = 70
    bottom = [[0.0, 0.0]]
    for k in range(1, baffles + 1, 2):
        bottom += [[k - 0.05, 0.0], [k, 1.5], [k + 0.05, 0.0]]
    top = [[baffles + 1.0, 2.0]]
    for k in range(baffles, 0, -2):
        top += [[k + 0.05, 2.0], [k, 0.5], [k - 0.05, 2.0]]
    c1 = np.array(bottom + [[baffles + 1.0, 0.0]] + top + [[0.0, 2.0]])
    c0 = np.array([[0.0, 0.0], [0.0, 2.0]])
    assert status_of(c1, c0) == P.LARGE_GRAPH
    g = check(c1, c0)
    assert g.counts.max() > 20


def test_a_region_with_two_equal_vertices_is_left_to_the_array_code():
    # C1 touches itself at (1, 1): numpy's lookup of that point depends on its sort
    c1 = np.array([[0, 0], [0, 2], [1, 1], [2, 2], [2, 1.5], [1, 1], [2, 0.5], [2, 0]], float)
    c0 = np.array([[0, 0], [2, 0]], float)
    assert status_of(c1, c0) == P.DEGENERATE
    check(c1, c0)
    # a C0 vertex that is no vertex of the region is degenerate too
    c1 = np.array([[0, 0], [0, 1], [2, 1], [2, 0]], float)
    assert status_of(c1, np.array([[0, 0], [1, 0], [2.5, 0]], float)) == P.DEGENERATE
    assert status_of(c1, np.array([[0, 0], [1, 0], [2, 0]], float)) == P.DONE


def spiral_parts(turns, n):
    """The parts geodesic growth gets from the thesis's spiral morph, both ways."""
    disc, body = spiral_arm(turns=turns, n=n)
    parts = []
    real = geo.geodesic

    def record(c1, c0, closed=False, spacing=None, density=1.0):
        parts.append((np.array(c1), np.array(c0), closed, spacing, density))
        return real(c1, c0, closed=closed, spacing=spacing, density=density)

    def record_batch(chains):  # the morph's parts grow in one batch
        chains = list(chains)
        parts.extend((np.array(c1), np.array(c0), closed, None, 1.0) for c1, c0, closed in chains)
        return real_batch(chains)

    real_batch = geo.geodesic_parts
    mp = pytest.MonkeyPatch()
    mp.setattr(geo, "geodesic", record)
    mp.setattr(geo, "geodesic_parts", record_batch)
    try:
        growmorph.morph(disc, body, method="geodesic")
        growmorph.morph(body, disc, method="geodesic")
    finally:
        mp.undo()
    return parts


@pytest.mark.parametrize("turns, n", [(1.0, 60), (2.0, 150)])
def test_the_spiral_s_parts_are_the_array_codes(turns, n):
    parts = spiral_parts(turns, n)
    assert parts
    for c1, c0, closed, spacing, density in parts:
        check(c1, c0, closed, spacing, density)
    if turns == 2.0:
        assert any(status_of(c1, c0, closed) == P.LARGE_GRAPH for c1, c0, closed, *_ in parts)


# ------------------------------------------------------------ the pieces

@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES))
def test_region_arrays_are_the_region_s(seed, scale):
    rng = np.random.default_rng(seed)
    outer = random_star(rng, int(rng.integers(3, 12)), scale)
    rings = [outer] if rng.uniform() < 0.5 else [outer, 0.2 * outer[::-1]]
    region = geo._Region(rings, scale_of(*rings))
    nxt, prv, edges, w_out, w_in, turn = P.region_arrays_compiled(
        np.ascontiguousarray(region.v), len(rings[0]))
    same(nxt, region.next)
    same(prv, region.prev)
    same(w_out, region.wedge_out)
    same(w_in, region.wedge_in)
    same(turn, region.turn)
    # columns as named
    same(edges[:, K.EDGE_A:K.EDGE_A + 2], region.ea)
    same(edges[:, K.EDGE_B:K.EDGE_B + 2], region.eb)
    same(edges[:, K.EDGE_OUT:K.EDGE_OUT + 2], region.wedge_out)
    same(edges[:, K.EDGE_IN:K.EDGE_IN + 2], region.wedge_in)
    np.testing.assert_array_equal(edges[:, K.EDGE_LO:K.EDGE_LO + 2], region.elo)
    np.testing.assert_array_equal(edges[:, K.EDGE_HI:K.EDGE_HI + 2], region.ehi)


@PROPERTY
@given(st.integers(0, 10**6))
def test_locate_is_the_region_s_exact_lookup(seed):
    rng = np.random.default_rng(seed)
    # a coarse grid: many equal x, points on and off the vertices, signed zeros
    v = np.unique(rng.integers(-3, 4, (20, 2)).astype(float), axis=0)
    v = v[rng.permutation(len(v))]
    v[v == 0] *= rng.choice([-1.0, 1.0], int((v == 0).sum()))
    q = np.vstack([v[rng.integers(0, len(v), 15)], rng.integers(-4, 5, (15, 2)).astype(float),
                   rng.uniform(-3, 3, (5, 2)), [[-0.0, 0.0], [0.0, -0.0]]])
    region = geo._Region([v], 1.0)
    order, dup = P.vertex_order_compiled(np.ascontiguousarray(v))
    assert not dup
    same(P.locate_compiled(np.ascontiguousarray(v), order, q), region.locate(q))
    # sorted by (x, y), as numpy sorts complex numbers
    same(order, np.argsort(v[:, 0] + 1j * v[:, 1], kind="stable"))
    assert P.vertex_order_compiled(np.vstack([v, v[:1]]))[1]


def test_locate_known_answers():
    v = np.array([[1.0, 2.0], [0.0, 0.0], [1.0, -1.0], [-1.0, 5.0]])
    order, dup = P.vertex_order_compiled(v)
    same(order, np.array([3, 1, 2, 0]))
    assert not dup
    q = np.array([[1.0, -1.0], [-0.0, 0.0], [1.0, 0.0], [-1.0, 5.0], [2.0, 2.0]])
    same(P.locate_compiled(v, order, q), np.array([2, 1, -1, 3, -1]))


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES))
def test_densified_is_densify(seed, scale):
    rng = np.random.default_rng(seed)
    chain = scale * rng.uniform(-1, 1, (int(rng.integers(2, 9)), 2))
    for spacing in (scale * 0.07, scale * 0.3, scale * 10.0):
        same(P.densified_compiled(chain, spacing), geo._densify(chain, spacing))


def test_densified_known_counts():
    one = np.array([[0.0, 0.0], [1.0, 0.0]])
    same(P.densified_compiled(one, 10.0), np.array([[0, 0], [0.5, 0], [1, 0]], float))
    same(P.densified_compiled(one, 0.3), np.array([[0, 0], [0.25, 0], [0.5, 0], [0.75, 0],
                                                   [1, 0]], float))
    two = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])
    same(P.densified_compiled(two, 10.0), two)


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES), st.booleans())
def test_chain_wedges_are_the_array_codes(seed, scale, closed):
    c1, c0, rng = star_part(seed, scale)
    if closed:
        outer = 3 * random_star(rng, int(rng.integers(4, 10)), scale, lo=0.8)
        rings, chain = [outer, polygon(5, 0.5 * scale)[::-1]], np.vstack([outer, outer[:1]])
    else:
        rings, chain = geo._rings_and_chain(c1, np.ascontiguousarray(c0), False)
    if rng.uniform() < 0.5:
        chain = chain[::-1].copy()  # against the region's orientation
    region = geo._Region(rings, scale_of(*rings))
    dense = geo._densify(chain, scale / 5)
    agrees = geo._chain_agrees(region, dense)
    idx = region.locate(dense)
    wo, wi = P.chain_wedges_compiled(dense, idx, closed, agrees, region.wedge_out,
                                     region.wedge_in)
    want = geo._chain_wedges(region, dense, closed, agrees)
    same(wo, want[0])
    same(wi, want[1])


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES))
def test_arc_lengths_are_arc(seed, scale):
    rng = np.random.default_rng(seed)
    path = scale * rng.uniform(-1, 1, (int(rng.integers(2, 12)), 2))
    same(P.arc_lengths_compiled(path), geo._arc(path))


def test_arc_lengths_known_answers():
    same(P.arc_lengths_compiled(np.array([[0.0, 0.0], [3.0, 4.0], [3.0, 4.0], [3.0, 5.0]])),
         np.array([0.0, 5.0, 5.0, 6.0]))
    assert len(P.arc_lengths_compiled(np.zeros((0, 2)))) == 0


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES))
def test_shared_padded_is_share_knots_and_pad(seed, scale):
    rng = np.random.default_rng(seed)
    # stacked motions: points of one line at one radius, some sharing, some not
    n = int(rng.integers(1, 8))
    paths, radii = [], []
    for _ in range(n):
        a, b = sorted(rng.choice([0.0, 0.5, 1.0, 1.5, 2.0], 2, replace=False))
        y = rng.choice([0.0, 1.0])
        paths.append(scale * np.array([[a, y], [b, y]]))
        radii.append(scale * np.array([a, b]))
    pts, rad, owner, k = geo._share_knots(paths, radii, scale)
    want = geo._pad(pts, rad, owner, k, False)
    flat = np.concatenate(paths)
    d = np.diff(flat, axis=0)
    length = np.hypot(d[:, 0], d[:, 1])
    u = np.divide(d, length[:, None], out=np.zeros_like(d), where=length[:, None] > 0)
    got = P.shared_padded_compiled(flat, np.concatenate(radii),
                                   np.repeat(np.arange(n), 2), length,
                                   np.arctan2(u[:, 1], u[:, 0]), 1e-9 * scale, n)
    same(got[0], want.points)
    same(got[1], want.radii)
    same(got[2], want.counts)


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES), st.booleans(), st.booleans())
def test_part_rings_are_rings_and_chain(seed, scale, closed, flip):
    c1, c0, rng = star_part(seed, scale)
    if closed:
        outer = 3 * random_star(rng, int(rng.integers(4, 10)), scale, lo=0.8)
        c1, c0 = ring_part(polygon(int(rng.integers(3, 8)), 0.5 * scale), outer,
                           touching=rng.uniform() < 0.3)
    if flip:
        c1, c0 = c1[::-1].copy(), c0[::-1].copy()
    c0 = np.ascontiguousarray(c0)
    v, n_first, chain, certain = P.part_rings_compiled(c1, c0, closed)
    rings, want_chain = geo._rings_and_chain(c1, c0, closed)
    assert certain
    same(v, np.concatenate(rings))
    assert n_first == len(rings[0])
    same(chain, np.asarray(want_chain, float))


def test_a_sliver_far_from_the_origin_is_oriented_by_numpy():
    # its area is below what the sums' rounding could flip: numpy's sign decides
    c1 = np.array([[1e8, 1e8], [1e8 + 1, 1e8 + 1e-9], [1e8 + 2, 1e8]])
    c0 = np.array([[1e8, 1e8], [1e8 + 2, 1e8]])
    assert not P.part_rings_compiled(c1, c0, False)[3]
    none = np.zeros((0, 2))
    status = P.grow_part_compiled(c1, c0, False, np.nan, geo.DEFAULT_SPACING, 1.0,
                                  geo._DENSE_NODES, 9, none, 0, none)[0]
    assert status == P.UNSURE_ORIENTATION
    check(c1, c0)
    # a sliver as thin near the origin is certain: no cancellation
    thin = np.array([[0.0, 0.0], [1.0, 1e-9], [2.0, 0.0]])
    assert P.part_rings_compiled(thin, np.array([[0.0, 0.0], [2.0, 0.0]]), False)[3]


@PROPERTY
@given(st.integers(0, 10**6))
def test_unwrap_is_the_array_codes(seed):
    rng = np.random.default_rng(seed)
    total = rng.uniform(0.5, 10.0)
    # foot positions around a loop: small steps, some back, laps at random places
    sigma = np.mod(np.cumsum(rng.uniform(-0.6, 1.0, 40) * total / 8), total)
    sigma[rng.integers(0, 40, 5)] = rng.uniform(0, total, 5)
    got = sigma.copy()
    P.unwrap_compiled(got, total)
    same(got, geo._unwrap(sigma, total))


def test_unwrap_known_answers():
    got = np.array([0.5, 0.9, 0.1, 0.3, 0.2, 0.95, 0.05])
    P.unwrap_compiled(got, 1.0)
    np.testing.assert_allclose(got, [0.5, 0.9, 1.1, 1.3, 1.2, 0.95, 1.05])
    got = np.array([0.8, 0.29, 0.31])  # a drop of 0.51 is a lap
    P.unwrap_compiled(got, 1.0)
    np.testing.assert_allclose(got, [0.8, 1.29, 0.31 + 1.0])
    got = np.array([0.8, 0.31])  # a drop of 0.49 is not
    P.unwrap_compiled(got, 1.0)
    np.testing.assert_allclose(got, [0.8, 0.31])


@PROPERTY
@given(st.integers(0, 10**6), st.floats(-13, 0), st.booleans())
def test_a_certain_orientation_is_the_exact_one(seed, tilt, far):
    # slivers whose area the float sums may lose: wherever the test is certain,
    # its sign is the exact sign of the ring's area and numpy's
    from fractions import Fraction

    rng = np.random.default_rng(seed)
    base = 1e8 if far else 0.0
    n = int(rng.integers(3, 9))
    x = base + np.sort(rng.uniform(0, 4, n))
    y = base + rng.choice([-1, 1], n) * 10.0 ** tilt * rng.uniform(0, 1, n)
    ring = np.column_stack([x, y])
    ccw, certain = P._orientation_compiled(ring, 0, n)
    exact = sum(Fraction(ring[k, 0]) * Fraction(ring[(k + 1) % n, 1])
                - Fraction(ring[(k + 1) % n, 0]) * Fraction(ring[k, 1]) for k in range(n))
    if certain:
        assert ccw == (exact >= 0) == (geo._area(ring) >= 0)
    if not far and tilt > -6:
        assert certain  # no cancellation near the origin


# ------------------------------------------------------------ many parts in one batch

def corridor():
    """A part whose node graph is past the dense relaxation's size (see above)."""
    bottom = [[0.0, 0.0]]
    for k in range(1, 71, 2):
        bottom += [[k - 0.05, 0.0], [k, 1.5], [k + 0.05, 0.0]]
    top = [[71.0, 2.0]]
    for k in range(70, 0, -2):
        top += [[k + 0.05, 2.0], [k, 0.5], [k - 0.05, 2.0]]
    return np.array(bottom + [[71.0, 0.0]] + top + [[0.0, 2.0]]), np.array([[0.0, 0.0],
                                                                            [0.0, 2.0]])


def same_batch(chains, density=1.0):
    got = geo.geodesic_parts(chains, density=density)
    assert len(got) == len(chains)
    for g, (c1, c0, closed) in zip(got, chains):
        same_growth(g, geo.geodesic(c1, c0, closed=closed, density=density))
        same_growth(g, arrays_of(c1, c0, closed, density=density))
    return got


@PROPERTY
@given(st.integers(0, 10**6), st.sampled_from(SCALES), st.integers(1, 6),
       st.sampled_from([1.0, 2.0]))
def test_a_batch_of_parts_is_each_part_s_growth(seed, scale, count, density):
    rng = np.random.default_rng(seed)
    chains = []
    for k in range(count):
        if rng.uniform() < 0.3:  # a part around a core
            outer = 3 * random_star(rng, int(rng.integers(5, 12)), scale, lo=0.8)
            core = polygon(int(rng.integers(3, 12)), 0.8 * scale, phase=rng.uniform(0, 1))
            chains.append((*ring_part(core, outer), True))
        else:
            c1, c0, _ = star_part(seed + k, scale)
            chains.append((c1, c0, False))
    same_batch(chains, density)


def test_a_batch_leaves_the_parts_the_compiled_call_cannot_grow_to_geodesic():
    # a degenerate region, a node graph past the dense size, a sliver of unsure
    # orientation, a part that moves nothing, between ordinary parts
    square_c1 = np.array([[0, 0], [0, 1], [2, 1], [2, 0]], float)
    square_c0 = np.array([[0, 0], [1, 0], [2, 0]], float)
    pinched = np.array([[0, 0], [0, 2], [1, 1], [2, 2], [2, 1.5], [1, 1], [2, 0.5], [2, 0]],
                       float)
    sliver = np.array([[1e8, 1e8], [1e8 + 1, 1e8 + 1e-9], [1e8 + 2, 1e8]])
    chains = [(square_c1, square_c0, False),
              (pinched, np.array([[0, 0], [2, 0]], float), False),
              (*corridor(), False),
              (sliver, np.array([[1e8, 1e8], [1e8 + 2, 1e8]]), False),
              (*ring_part(polygon(7, 0.8), SQUARE), True)]
    assert [status_of(c1, c0, closed) for c1, c0, closed in chains[:3]] == \
        [P.DONE, P.DEGENERATE, P.LARGE_GRAPH]
    got = same_batch(chains)
    assert got[2].counts.max() > 20
    same_batch(chains, density=2.0)
    assert geo.geodesic_parts([]) == []


def test_a_batch_holds_the_compiled_tables_of_its_parts():
    # grow_parts lays the parts' flat paths end to end, shared_padded_parts their
    # padded tables: each part's slice is grow_part's and shared_padded's
    c1s = [np.array([[0, 0], [0, 1], [2, 1], [2, 0]], float),
           np.array([[0, 0], [0, 2], [4, 2], [4, 0]], float)]
    c0s = [np.array([[0, 0], [1, 0], [2, 0]], float), np.array([[0, 0], [2, -0.3], [4, 0]])]
    status, pts, rad, owner, knot_at, length, u, step_at, n, scale = P.grow_parts_compiled(
        np.concatenate(c1s), np.array([4, 4]), np.concatenate(c0s), np.array([3, 3]),
        np.array([False, False]), geo.DEFAULT_SPACING, 1.0, geo._DENSE_NODES, 9)
    ang = np.arctan2(u[:, 1], u[:, 0])
    points, radii, counts, knots, row_at = P.shared_padded_parts_compiled(
        status, pts, rad, owner, knot_at, length, ang, step_at, n, scale)
    path_at = 0
    none = np.zeros((0, 2))
    for p in range(2):
        st, flat, *_ = P.grow_part_compiled(c1s[p], c0s[p], False, np.nan, geo.DEFAULT_SPACING,
                                            1.0, geo._DENSE_NODES, 9, none, 0, none)
        assert st == status[p] == P.DONE
        lo, hi, slo, shi = knot_at[p], knot_at[p + 1], step_at[p], step_at[p + 1]
        for got, want in zip((pts[lo:hi], rad[lo:hi], owner[lo:hi], length[slo:shi],
                              u[slo:shi]), (flat[0], flat[1], flat[2], flat[4], flat[5])):
            same(got, want)
        assert (n[p], scale[p]) == (flat[3], flat[6])
        out_p, out_r, cnt = P.shared_padded_compiled(flat[0], flat[1], flat[2], flat[4],
                                                     np.arctan2(flat[5][:, 1], flat[5][:, 0]),
                                                     1e-9 * flat[6], flat[3])
        assert knots[p] == out_p.shape[1]
        same(points[row_at[p]:row_at[p + 1]], out_p.reshape(-1, 2))
        same(radii[row_at[p]:row_at[p + 1]], out_r.ravel())
        same(counts[path_at:path_at + n[p]], cnt)
        path_at += n[p]
