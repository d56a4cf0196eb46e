"""Core-increment on shapes with holes and several pieces (growmorph.core_increment.compound)."""

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely import affinity
from shapely.geometry import MultiPolygon, Polygon

import growmorph
from growmorph.core_increment import core_increment_rings
from growmorph.errors import InvalidOptionError
from growmorph.geometry import signed_area

from ..conftest import overlapping_polygons

SQUARE_WITH_HOLE = Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (1, 3), (3, 3), (3, 1)]])
O_SHAPE = Polygon([(0, 0), (4, 0), (4, 6), (0, 6)], [[(1, 1), (1, 5), (3, 5), (3, 1)]])
BAR = Polygon([(1.5, -1), (2.5, -1), (2.5, 7), (1.5, 7)])
TS = np.linspace(0, 1, 201)


def box(x0, y0, x1, y1):
    return Polygon([(x0, y0), (x1, y0), (x1, y1), (x0, y1)])


def exact_ends(m, a, b):
    return (m.geometry(0.0).symmetric_difference(a).area <= 1e-9 * a.area
            and m.geometry(1.0).symmetric_difference(b).area <= 1e-9 * b.area)


def invalid_times(m):
    return [t for t in TS if not m.geometry(t).is_valid]


@pytest.mark.parametrize("method", ["geodesic", "auto"])
def test_a_shifted_square_with_a_hole_keeps_its_hole_and_stays_valid(method):
    b = affinity.translate(SQUARE_WITH_HOLE, 1.0, 0.5)
    m = growmorph.morph(SQUARE_WITH_HOLE, b, method=method)
    plans = m.meta["ring_plan"]
    assert [(p.kind, p.motion, p.source, p.target) for p in plans] == [
        ("exterior", "core-increment", 0, 0), ("hole", "core-increment", 1, 1)]
    # four phases: the hole shrinks, the outline withers, grows, the hole grows
    assert plans[1].windows == {"vanish": (0.0, 0.25), "grow": (0.75, 1.0)}
    assert plans[0].windows == {"vanish": (0.25, 0.5), "grow": (0.5, 0.75)}
    assert exact_ends(m, SQUARE_WITH_HOLE, b)
    assert invalid_times(m) == []
    assert m.meta["source_rings"] == ((0, 4), (4, 8)) == m.meta["target_rings"]
    assert m.meta["certified"] and growmorph.validity(m).certified
    frames = m.frames(11)
    (lo0, hi0), (lo1, hi1) = m.rings
    for f in frames[[0, -1]]:  # exteriors counter-clockwise, holes clockwise
        assert signed_area(f[lo0:hi0]) > 0 and signed_area(f[lo1:hi1]) < 0


def test_while_one_ring_moves_the_others_rest():
    b = affinity.translate(SQUARE_WITH_HOLE, 1.0, 0.5)
    m = growmorph.morph(SQUARE_WITH_HOLE, b, method="geodesic")
    (lo0, hi0), (lo1, hi1) = m.rings
    early, late = m.at(np.linspace(0.0, 0.25, 9)), m.at(np.linspace(0.5, 0.75, 9))
    assert (early[:, lo0:hi0] == early[0, lo0:hi0]).all()  # the outline waits for the hole
    assert (late[:, lo1:hi1] == late[0, lo1:hi1]).all()  # the hole waits for the outline
    assert not (early[:, lo1:hi1] == early[0, lo1:hi1]).all()
    assert not (late[:, lo0:hi0] == late[0, lo0:hi0]).all()


def test_a_hole_the_target_fills_closes_into_its_pole_by_a_homothety():
    m = growmorph.morph(O_SHAPE, BAR)
    plans = m.meta["ring_plan"]
    hole = next(p for p in plans if p.kind == "hole")
    assert (hole.source, hole.target, hole.motion) == (1, None, "homothety")
    assert hole.windows == {"vanish": (0.0, 1 / 3)}
    # on the medial segment of the rectangular hole, 1 from its outline
    assert hole.point[0] == pytest.approx(2.0) and 2.0 - 1e-3 <= hole.point[1] <= 4.0 + 1e-3
    lo, hi = m.rings[plans.index(hole)]
    ring = m.at(np.linspace(0, 1 / 3, 7))[:, lo:hi]
    areas = [-signed_area(r) for r in ring]
    assert areas[0] == pytest.approx(8.0) and areas[-1] == 0.0
    assert all(x > y for x, y in zip(areas, areas[1:]))
    # scaled copies about the pole: every frame is the hole shrunk by one factor
    s = np.sqrt(areas[3] / areas[0])
    assert np.allclose(ring[3], hole.point + s * (ring[0] - hole.point))
    assert exact_ends(m, O_SHAPE, BAR) and invalid_times(m) == []


def test_a_hole_of_the_target_inside_source_material_is_born_and_opens():
    m = growmorph.morph(BAR, O_SHAPE)
    hole = next(p for p in m.meta["ring_plan"] if p.kind == "hole")
    assert (hole.source, hole.target) == (None, 1) and hole.windows == {"grow": (2 / 3, 1.0)}
    lo, hi = m.rings[m.meta["ring_plan"].index(hole)]
    assert (m.at(0.5)[lo:hi] == hole.point).all()  # collapsed (absent) until its phase
    assert exact_ends(m, BAR, O_SHAPE) and invalid_times(m) == []


def test_reversing_the_morph_plays_it_backwards():
    ab, ba = growmorph.morph(O_SHAPE, BAR), growmorph.morph(BAR, O_SHAPE)
    for t in (0.1, 0.3, 0.5, 0.8):
        assert ab.geometry(t).symmetric_difference(ba.geometry(1 - t)).area < 1e-9


def test_holes_that_meet_in_a_point_are_certified_with_the_input_rings_known():
    # two holes meeting at a corner (valid for GEOS, as in some icons), the shape shifted
    a = Polygon([(0, 0), (6, 0), (6, 6), (0, 6)],
                [[(1, 1), (1, 3), (3, 3), (3, 1)], [(3, 3), (3, 5), (5, 5), (5, 3)]])
    assert a.is_valid
    m = growmorph.morph(a, affinity.translate(a, 0.3, 0.2))
    assert growmorph.validity(m).certified


def test_a_hole_both_shapes_share_stays_where_it_is():
    a = SQUARE_WITH_HOLE
    b = Polygon([(-1, -1), (6, -1), (6, 5), (-1, 5)], [list(a.interiors[0].coords)])
    m = growmorph.morph(a, b, method="geodesic")
    i = [p.kind for p in m.meta["ring_plan"]].index("hole")
    lo, hi = m.rings[i]
    frames = m.frames(21)[:, lo:hi]
    assert (frames == frames[0]).all()
    assert exact_ends(m, a, b) and invalid_times(m) == []


def test_a_piece_that_overlaps_nothing_shrinks_into_its_own_pole():
    a = MultiPolygon([box(0, 0, 2, 2), box(5, 0, 6, 1)])
    b = box(1, 1, 3, 3)
    m = growmorph.morph(a, b, method="geodesic")
    plans = m.meta["ring_plan"]
    lone = next(p for p in plans if p.target is None)
    assert lone.source == 1 and lone.motion == "homothety"
    assert np.allclose(lone.point, (5.5, 0.5))
    lo, hi = m.rings[plans.index(lone)]
    assert np.allclose(m.at(1.0)[lo:hi], lone.point)
    assert exact_ends(m, a, b) and invalid_times(m) == []
    assert isinstance(m.geometry(0.0), MultiPolygon) and m.geometry(1.0).geom_type == "Polygon"


def test_a_ring_that_is_not_star_shaped_withers_into_a_seed_that_shrinks():
    u = Polygon([(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)])
    spiral = Polygon([(0, 0), (6, 0), (6, 6), (1, 6), (1, 2), (4, 2), (4, 4), (3, 4), (3, 3),
                      (2, 3), (2, 5), (5, 5), (5, 1), (0, 1)])
    assert spiral.is_valid
    far = affinity.translate(spiral, 20, 0)
    m = growmorph.morph(MultiPolygon([u, far]), u, method="geodesic")
    lone = next(p for p in m.meta["ring_plan"] if p.target is None)
    assert lone.motion == "seed" and lone.morph.meta["decomposition"].parts[0].contact == "cut"
    lo, hi = m.rings[m.meta["ring_plan"].index(lone)]
    seed = m.at(0.8)[lo:hi]  # nearly the octagon about the pole, then a homothety into it
    octagon = 2 * np.sqrt(2) * np.max(np.sum((seed - lone.point) ** 2, axis=1))
    assert Polygon(seed).area == pytest.approx(octagon, rel=0.02)
    assert np.allclose(m.at(0.9)[lo:hi], lone.point + 0.5 * (seed - lone.point))
    assert np.allclose(m.at(1.0)[lo:hi], lone.point)
    assert exact_ends(m, MultiPolygon([u, far]), u) and invalid_times(m) == []


def test_a_piece_inside_a_hole_is_nested_and_paired_inside_it():
    target_symbol = box(0, 0, 10, 10).difference(box(2, 2, 8, 8)).union(box(4, 4, 6, 6))
    b = affinity.translate(target_symbol, 0.7, 0.4)
    m = growmorph.morph(target_symbol, b, method="geodesic")
    plans = m.meta["ring_plan"]
    assert sorted((p.kind, p.depth) for p in plans) == [("exterior", 0), ("exterior", 2),
                                                         ("hole", 1)]
    assert all(p.motion == "core-increment" for p in plans)
    dot = next(p for p in plans if p.depth == 2)
    outer = next(p for p in plans if p.depth == 0)
    # the innermost ring vanishes first and grows last
    assert dot.windows["vanish"][1] <= outer.windows["vanish"][0]
    assert dot.windows["grow"][0] >= outer.windows["grow"][1]
    assert exact_ends(m, target_symbol, b) and invalid_times(m) == []


def test_core_and_part_methods_are_for_simple_shapes_only():
    with pytest.raises(InvalidOptionError, match="simple polygons"):
        growmorph.morph(O_SHAPE, BAR, core=0)
    with pytest.raises(InvalidOptionError, match="schedule"):
        core_increment_rings(O_SHAPE, BAR, schedule="simultaneous")


def test_the_vertex_count_is_constant_and_the_ring_slices_cover_it():
    m = growmorph.morph(O_SHAPE, BAR, resample="auto")
    n = m.n_vertices
    assert m.frames(7).shape == (7, n, 2)
    assert m.rings[0][0] == 0 and m.rings[-1][1] == n
    assert all(lo < hi for lo, hi in m.rings)


@st.composite
def holed_pairs(draw):
    a, b = draw(overlapping_polygons(min_overlap=0.05))
    pa, pb = Polygon(a), Polygon(b)
    out = []
    for p in (pa, pb):
        s = draw(st.floats(0.15, 0.5))
        hole = affinity.scale(p, s, s, origin=p.centroid)
        out.append(p.difference(hole) if draw(st.booleans()) else p)
    return out


@settings(max_examples=25, deadline=None)
@given(holed_pairs())
def test_random_shapes_with_holes_morph_with_exact_ends(pair):
    a, b = pair
    m = growmorph.morph(a, b, method="geodesic")
    assert exact_ends(m, a, b)
    assert m.frames(5).shape[1] == m.n_vertices
    for lo, hi in m.rings:  # no ring changes orientation at the ends
        r0, r1 = m.at(0.0)[lo:hi], m.at(1.0)[lo:hi]
        s0, s1 = signed_area(r0), signed_area(r1)
        assert s0 * s1 >= 0


def test_shapely_reads_every_frame_as_a_polygon_or_multipolygon():
    m = growmorph.morph(O_SHAPE, BAR)
    assert {shapely.get_type_id(m.geometry(t)) for t in TS[::20]} <= {3, 6}


def test_the_fallback_seed_is_a_triangle_on_a_longest_edge_inside_the_ring():
    from growmorph.core_increment.compound import _edge_triangle

    ring = np.array([[0, 0], [10, 0], [10, 1], [1, 1], [1, 10], [0, 10]], float)
    tri = _edge_triangle(ring, Polygon(ring))
    assert {tuple(p) for p in tri[:2]} in ({(0, 0), (10, 0)}, {(1, 10), (0, 10)},
                                           {(10, 1), (1, 1)}, {(1, 1), (1, 10)},
                                           {(0, 10), (0, 0)})
    assert Polygon(ring).covers(Polygon(tri)) and Polygon(tri).area > 0
    # the longest edges first: the bottom (or the left side, as long)
    assert np.hypot(*(tri[1] - tri[0])) == pytest.approx(10.0)


# -- the pieces of the construction, with known answers --------------------------------------

def brute_kernel(ring):
    """The kernel by clipping a big box with the inner half-plane of every edge
    (Sutherland-Hodgman), independently of the code under test."""
    big = 10 * np.abs(ring).max() + 10
    poly = [np.array(p, float) for p in [(-big, -big), (big, -big), (big, big), (-big, big)]]
    for a, b in zip(ring, np.roll(ring, -1, axis=0)):
        d = b - a
        side = [d[0] * (p - a)[1] - d[1] * (p - a)[0] for p in poly]
        out = []
        for k in range(len(poly)):
            p, q, sp, sq = poly[k], poly[(k + 1) % len(poly)], side[k], side[(k + 1) % len(poly)]
            if sp >= 0:
                out.append(p)
            if (sp >= 0) != (sq >= 0):
                out.append(p + (q - p) * (sp / (sp - sq)))
        poly = out
        if len(poly) < 3:
            return Polygon()
    return Polygon(poly)


@pytest.mark.parametrize("ring, star", [
    (np.array([[0, 0], [4, 0], [4, 1], [1, 1], [1, 4], [0, 4]], float), True),  # an L
    (np.array([[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]], float), False),
    (np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float), True),
])
def test_the_kernel_pole_is_in_the_kernel_or_there_is_none(ring, star):
    from growmorph.core_increment.compound import _kernel_pole

    p = _kernel_pole(ring, 6.0)
    kernel = brute_kernel(ring)
    assert (p is not None) == star == (kernel.area > 1e-9)
    if star:
        assert kernel.buffer(1e-9).contains(shapely.Point(p))


@settings(max_examples=40, deadline=None)
@given(overlapping_polygons(wobble=True))
def test_the_kernel_pole_agrees_with_a_brute_force_kernel(pair):
    from growmorph.core_increment.compound import _kernel_pole
    from growmorph.geometry import as_ring

    ring = as_ring(pair[0])
    kernel = brute_kernel(ring)
    p = _kernel_pole(ring, 3.0)
    if kernel.area > 1e-6:
        assert p is not None and kernel.buffer(1e-9).contains(shapely.Point(p))
        # far from the kernel's outline: polylabel's pole to its tolerance
        assert kernel.exterior.distance(shapely.Point(p)) >= 0.5 * kernel.area / kernel.length
    if p is not None:
        assert kernel.buffer(1e-9).contains(shapely.Point(p))


def test_the_fallback_seed_is_this_triangle_for_a_square():
    from growmorph.core_increment.compound import _edge_triangle

    ring = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
    tri = _edge_triangle(ring, Polygon(ring))
    np.testing.assert_array_equal(tri, [[0, 0], [2, 0], [1, 1]])  # half the edge high


def test_a_ring_whose_octagon_seed_is_not_certified_withers_into_the_triangle(monkeypatch):
    import growmorph.core_increment as ci

    real = ci.core_increment

    def geodesic_never_certifies(a, b, method="auto", **kw):
        m = real(a, b, method=method, **kw)
        if method == "geodesic":
            m.meta["certified"] = False
        return m

    monkeypatch.setattr(ci, "core_increment", geodesic_never_certifies)
    u = Polygon([(0, 0), (3, 0), (3, 3), (2, 3), (2, 1), (1, 1), (1, 3), (0, 3)])
    a = MultiPolygon([box(10, 0, 12, 2), u])
    b = box(10.5, 0.5, 12.5, 2.5)
    m = real(a, b, method="geodesic")
    lone = next(p for p in m.meta["ring_plan"] if p.target is None)
    assert lone.motion == "seed" and lone.morph.meta["options"]["method"] == "auto"
    tri = lone.morph.target
    assert len(tri) == 3 and np.allclose(lone.point, tri.mean(axis=0))
    assert exact_ends(m, a, b) and invalid_times(m) == []


def test_plans_number_the_input_rings_as_source_rings_slices_them():
    a = MultiPolygon([SQUARE_WITH_HOLE, affinity.translate(SQUARE_WITH_HOLE, 10, 0)])
    b = MultiPolygon([affinity.translate(SQUARE_WITH_HOLE, 0.5, 0),
                      affinity.translate(box(0, 0, 4, 4), 10.5, 0)])
    m = growmorph.morph(a, b, method="geodesic")
    assert m.meta["source_rings"] == ((0, 4), (4, 8), (8, 12), (12, 16))
    assert m.meta["target_rings"] == ((0, 4), (4, 8), (8, 12))
    rings_a = [np.asarray(r.coords)[:-1] for p in a.geoms for r in (p.exterior, *p.interiors)]
    for plan in m.meta["ring_plan"]:
        if plan.source is not None:  # the plan's ring index is that ring of the input
            lo, hi = m.meta["source_rings"][plan.source]
            ring = m.source[lo:hi]
            want = Polygon(rings_a[plan.source])
            assert Polygon(ring).symmetric_difference(want).area < 1e-9
    kinds = sorted((p.kind, p.source, p.target) for p in m.meta["ring_plan"])
    assert ("hole", 3, None) in kinds  # the second piece's hole closes: b's piece has none
    assert exact_ends(m, a, b) and invalid_times(m) == []


def test_a_piece_in_nested_holes_belongs_to_the_smallest_hole_around_it():
    from growmorph.core_increment.compound import _forest
    from growmorph.shapes import as_polygons

    rings = box(0, 0, 20, 20).difference(box(2, 2, 18, 18)).union(
        box(4, 4, 16, 16).difference(box(6, 6, 14, 14))).union(box(9, 9, 11, 11))
    roots = _forest(as_polygons(rings))
    assert len(roots) == 1 and [c.hole for c in roots[0].children] == [True]
    inner = roots[0].children[0].children
    assert len(inner) == 1 and not inner[0].hole and inner[0].depth == 2
    dot = inner[0].children[0].children
    assert len(dot) == 1 and dot[0].depth == 4 and Polygon(dot[0].ring).area == 4.0


def test_rings_pair_by_the_largest_shared_area():
    from growmorph.core_increment.compound import _Node, _pairs

    def node(*xy):
        return _Node(np.array(box(*xy).exterior.coords)[:-1][::-1], False, 0)

    a = [node(0, 0, 4, 4), node(4, 0, 8, 4)]
    b = [node(1, 0, 5, 4), node(5, 0, 9, 4)]  # shared: a0-b0 12, a1-b0 4, a1-b1 12
    assert _pairs(a, b, None, 10.0) == [(0, 0), (1, 1)]
    assert _pairs(a, [node(20, 0, 24, 4)], None, 10.0) == []  # no overlap: no pair
    assert _pairs([], b, None, 10.0) == [] and _pairs(a, [], None, 10.0) == []


@pytest.mark.parametrize("value, want", [(None, None), (False, None), (0.5, 0.5), (2, 2.0)])
def test_resample_lengths(value, want):
    from growmorph.core_increment.compound import resample_length

    assert resample_length(value, [np.zeros((3, 2))]) == want


def test_resample_auto_is_the_mean_edge_and_bad_values_say_so():
    from growmorph.core_increment.compound import resample_length

    sq = np.array([[0, 0], [2, 0], [2, 2], [0, 2]], float)
    tri = np.array([[0, 0], [3, 0], [0, 4]], float)
    assert resample_length("auto", [sq, tri]) == pytest.approx((8 + 12) / 7)
    for bad in ("fine", "0.25", object()):
        with pytest.raises(InvalidOptionError, match="resample"):
            resample_length(bad, [sq])


def test_options_reach_every_pair_and_are_recorded():
    m = growmorph.morph(O_SHAPE, BAR, method="projection", projection_steps=2,
                        resample=0.5, timing="arc", interpolation="cubic")
    assert m.meta["options"] == {"method": "projection", "projection_steps": 2,
                                 "resample": 0.5, "timing": "arc",
                                 "interpolation": "cubic", "schedule": None}
    assert m.interpolation == "cubic" and m.meta["schedule"] == "sequential"
    pair = next(p for p in m.meta["ring_plan"] if p.motion == "core-increment")
    assert set(pair.morph.meta["part_methods"].values()) == {"projection-2"}
    assert pair.morph.meta["options"]["timing"] == "arc"
    for lo, hi in m.meta["source_rings"]:  # every input ring subdivided to edges <= 0.5
        ring = m.source[lo:hi]
        assert np.hypot(*np.diff(np.vstack([ring, ring[:1]]), axis=0).T).max() <= 0.5 + 1e-12
    assert exact_ends(m, O_SHAPE, BAR)
