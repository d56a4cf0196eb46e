import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

from growmorph import InvalidShapeError, UnsupportedShapeError, as_ring, proper_crossings, resample
from growmorph.geometry import crossing_frames, distinct_vertices_compiled, signed_area

from ..conftest import square


def test_as_ring_orients_ccw_and_drops_closing_vertex():
    cw = [[0, 0], [0, 1], [1, 1], [1, 0], [0, 0]]
    ring = as_ring(cw)
    assert ring.shape == (4, 2) and ring.dtype == np.float64
    assert signed_area(ring) == pytest.approx(1.0)


def test_as_ring_does_not_change_the_callers_array():
    a = square()[::-1].copy()
    before = a.copy()
    as_ring(a)
    np.testing.assert_array_equal(a, before)


def test_as_ring_accepts_polygons_and_rejects_holes():
    ring = as_ring(Polygon(square()))
    assert len(ring) == 4
    holed = Polygon(square(s=4), [square(1, 1, 1)[::-1]])
    with pytest.raises(UnsupportedShapeError, match="hole"):
        as_ring(holed)


@pytest.mark.parametrize("bad, match", [
    ("abc", "numbers"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], r"shape \(N, 2\)"),
    ([1.0, 2.0, 3.0], "ndim"),
    ([[0, 0], [1, np.nan], [0, 1]], "not finite"),
    ([[0, 0], [1, 0]], "at least 3"),
    ([[0, 0], [1, 0], [1, 0], [0, 0]], "at least 3"),
    ([[0, 0], [1, 0], [2, 0]], "zero area"),
    ([[0, 0], [4, 0], [4, 4], [0, 4], [2, -1]], "not simple"),
    ([["a", "b"], ["c", "d"], ["e", "f"]], "numbers"),
])
def test_as_ring_rejects_bad_input_with_a_message(bad, match):
    with pytest.raises(InvalidShapeError, match=match):
        as_ring(bad, "source")


def test_resample_keeps_every_vertex_and_bounds_edges():
    ring = square(s=3.0)
    out = resample(ring, 0.7)
    edges = np.linalg.norm(np.roll(out, -1, axis=0) - out, axis=1)
    assert edges.max() <= 0.7 + 1e-12
    for v in ring:  # the outline is kept exactly
        assert (np.abs(out - v).sum(axis=1) == 0).any()
    assert Polygon(out).symmetric_difference(Polygon(ring)).area < 1e-12


def test_crossings_known_answers():
    eight = [[0, 0], [2, 2], [2, 0], [0, 2]]  # a figure eight (bow tie)
    assert proper_crossings(eight) == 1
    assert proper_crossings(square()) == 0
    # A zero-width spike folded back on itself and vertices stacked on an edge
    spike = [[0, 0], [2, 0], [2, 1], [3, 1], [2, 1], [2, 2], [0, 2], [1, 2], [1, 2]]
    assert proper_crossings(spike) == 0
    # Touching at a vertex is not a crossing
    touch = [[0, 0], [2, 0], [1, 1], [2, 2], [0, 2], [1, 1]]
    assert proper_crossings(touch) == 0


def test_crossing_frames_skips_endpoints():
    eight = np.array([[0, 0], [2, 2], [2, 0], [0, 2]], float)
    frames = np.stack([eight, eight, eight])
    np.testing.assert_array_equal(crossing_frames(frames), [0, 1, 0])
    np.testing.assert_array_equal(crossing_frames(frames, inner_only=False), [1, 1, 1])


def test_a_bow_tie_is_reported_as_crossing_at_its_crossing_point():
    with pytest.raises(InvalidShapeError, match=r"not simple \(Self-intersection\[1 1\]\)"):
        as_ring([[0, 0], [2, 2], [2, 0], [0, 2]])
    with pytest.raises(InvalidShapeError, match="all vertices on a line"):
        as_ring([[0, 0], [1, 1], [3, 3]])


def test_holes_and_pieces_are_unsupported_with_the_way_out():
    from shapely.geometry import MultiPolygon

    two = MultiPolygon([Polygon(square()), Polygon(square(5, 5))])
    with pytest.raises(UnsupportedShapeError, match=r"2 piece\(s\) and 0 hole.*growmorph.morph"):
        as_ring(two, "source")


def test_thin_shapes_are_fine_and_one_piece_is_a_polygon():
    from shapely.geometry import MultiPolygon

    assert len(as_ring([[0, 0], [1, 0], [1, 1e-6], [0, 1e-6]])) == 4
    assert len(as_ring(MultiPolygon([Polygon([[0, 0], [1, 0], [1, 1]])]))) == 3
    with pytest.raises(InvalidShapeError, match="multipolygon is empty"):
        as_ring(MultiPolygon())


@pytest.mark.parametrize("dense_below, most", [(0, 30), (10**9, 30), (None, 120)])
def test_box_pairs_are_exactly_the_boxes_that_meet(dense_below, most):
    # the sweep alone, the table alone, and the default's mix of both
    from growmorph.geometry import box_pairs

    options = {} if dense_below is None else {"dense_below": dense_below}
    rng = np.random.default_rng(11)
    for trial in range(60):
        na, nb = rng.integers(0, most, 2)
        alo = np.round(rng.uniform(0, 10, (na, 2)), 1)  # ties and touching on purpose
        ahi = alo + np.round(rng.uniform(0, 3, (na, 2)), 1)
        blo = np.round(rng.uniform(0, 10, (nb, 2)), 1)
        bhi = blo + np.round(rng.uniform(0, 3, (nb, 2)), 1)
        i, j = box_pairs(alo, ahi, blo, bhi, **options)
        assert i.dtype == np.int64 and j.dtype == np.int64
        got = list(zip(i.tolist(), j.tolist()))
        want = {(x, y) for x in range(na) for y in range(nb)
                if alo[x, 0] <= bhi[y, 0] and blo[y, 0] <= ahi[x, 0]
                and alo[x, 1] <= bhi[y, 1] and blo[y, 1] <= ahi[x, 1]}
        assert len(got) == len(set(got)) and set(got) == want, trial


@pytest.mark.parametrize("bad, match", [
    ([[0, 0], [1, 0]], r"^source: a polygon needs at least 3 distinct vertices, 2 provided$"),
    ([[0, 0], [1, 0], [float("nan"), 1]], r"^source: vertex 2 is not finite"),
    ([[[0, 0]]], r"^source: expected a 2-d \(N, 2\) array, got ndim=3$"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0]], r"^source: expected shape \(N, 2\), got \(3, 3\)$"),
])
def test_shape_errors_name_the_shape_and_the_fault(bad, match):
    with pytest.raises(InvalidShapeError, match=match):
        as_ring(bad, "source")


def test_as_ring_normalises_without_touching_the_input():
    ring = np.array([[0, 0], [0, 1], [1, 1], [1, 0], [0, 0]], float)  # clockwise, closed
    before = ring.copy()
    out = as_ring(ring)
    np.testing.assert_array_equal(ring, before)
    assert len(out) == 4 and signed_area(out) > 0
    dup = np.array([[0, 0], [1, 0], [1, 0], [1, 1]], float)  # a repeated vertex
    assert len(as_ring(dup)) == 3


# -- known answers, one function at a time -------------------------------------------------

def test_signed_area_known_values():
    assert signed_area(square()) == 4.0
    assert signed_area(square()[::-1]) == -4.0
    assert signed_area([[0, 0], [3, 0], [0, 1]]) == 1.5
    # not centred at the origin: every term of the shoelace matters
    assert signed_area(square(5, -7, 3)) == 9.0
    assert signed_area([[1, 1], [4, 1], [4, 2], [2, 2], [2, 5], [1, 5]]) == 3 + 3


def test_ring_polygon_is_the_ring():
    from growmorph.geometry import ring_polygon

    poly = ring_polygon([[0, 0], [2, 0], [0, 2]])
    assert poly.area == 2.0
    np.testing.assert_array_equal(np.asarray(poly.exterior.coords)[:-1], [[0, 0], [2, 0], [0, 2]])


@pytest.mark.parametrize("bad, match", [
    (Polygon(), r"^source: the polygon is empty$"),
    (__import__("shapely").LineString([(0, 0), (1, 1)]),
     r"^source: expected a Polygon or an \(N, 2\) array, got a LineString$"),
    (Polygon(square(s=4), [square(1, 1, 1)[::-1]]),
     r"^source: the shape has 1 piece\(s\) and 1 hole\(s\), and this takes one outline; "
     r"growmorph.morph takes shapes with holes and several pieces with every method "
     r"\(growmorph.shapes.as_polygons gives their rings\)$"),
    ([[1, 1], [1, 1], [1, 1]], r"^source: a polygon needs at least 3 distinct vertices, "
                               r"1 provided$"),
    ([[0, 0], [1, 0], [2, 0], [3, 0]], r"^source: the polygon has zero area \(all vertices on "
                                       r"a line\)$"),
    ([[0, 0], [2, 2], [2, 0], [0, 2]], r"^source: the outline is not simple "
                                       r"\(Self-intersection\[1 1\]\); remove the "
                                       r"self-intersection or loop$"),
    (object(), r"^source: expected an \(N, 2\) array of numbers, got object$"),
])
def test_as_ring_messages_word_for_word(bad, match):
    with pytest.raises((InvalidShapeError, UnsupportedShapeError), match=match):
        as_ring(bad, "source")


def test_as_ring_of_a_multipolygon_counts_pieces_and_holes():
    from shapely.geometry import MultiPolygon

    holed = Polygon(square(s=4), [square(1, 1, 1)[::-1]])
    two = MultiPolygon([holed, Polygon(square(10, 10))])
    with pytest.raises(UnsupportedShapeError, match=r"^s: the shape has 2 piece\(s\) and "
                                                    r"1 hole\(s\)"):
        as_ring(two, "s")


def test_as_ring_drops_only_repeats():
    # a closing vertex, a repeat in the middle and a repeat of the first: the
    # copies at the start go, the last (closing) one stays
    ring = as_ring([[0, 0], [0, 0], [2, 0], [2, 0], [2, 2], [0, 2], [0, 0]])
    np.testing.assert_array_equal(ring, [[2, 0], [2, 2], [0, 2], [0, 0]])
    np.testing.assert_array_equal(as_ring([[0, 0], [2, 0], [2, 0], [2, 2], [0, 2]]), square())
    # counter-clockwise input is kept as it is, in its order
    np.testing.assert_array_equal(as_ring(square(1, 1)), square(1, 1))
    # clockwise input is reversed
    np.testing.assert_array_equal(as_ring(square()[::-1]), square()[::-1][::-1])


def test_as_ring_keeps_thin_but_real_shapes_and_rejects_flat_ones():
    # far from the origin and thin: not on a line
    thin = np.array([[1e3, 1e3], [1e3 + 1, 1e3], [1e3 + 1, 1e3 + 1e-4], [1e3, 1e3 + 1e-4]])
    assert len(as_ring(thin)) == 4
    # on a line up to rounding
    flat = np.array([[0, 0], [1, 1e-17], [2, 0], [1, -1e-17]])
    with pytest.raises(InvalidShapeError, match="all vertices on a line"):
        as_ring(flat)


def test_resample_known_answer():
    out = resample(square(s=3.0), 1.0)  # every side in 3 pieces of length 1
    np.testing.assert_allclose(out, [[0, 0], [1, 0], [2, 0], [3, 0], [3, 1], [3, 2], [3, 3],
                                     [2, 3], [1, 3], [0, 3], [0, 2], [0, 1]], atol=1e-15)
    # 3 / 0.7 -> 5 pieces of 0.6 per side; a short edge is left alone
    out = resample([[0, 0], [3, 0], [3, 0.5]], 0.7)
    np.testing.assert_allclose(out[:6, 0], [0, 0.6, 1.2, 1.8, 2.4, 3.0])
    assert len(out) == 5 + 1 + 5  # the hypotenuse (3.04) is cut in 5 too


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_resample_refuses_bad_lengths(bad):
    from growmorph import InvalidOptionError

    with pytest.raises(InvalidOptionError,
                       match=r"^resample: expected an edge length > 0, got "):
        resample(square(), bad)


def test_a_pentagram_crosses_itself_five_times():
    a = np.pi / 2 + np.arange(5) * 4 * np.pi / 5  # every second corner of a pentagon
    star5 = np.column_stack([np.cos(a), np.sin(a)])
    assert proper_crossings(star5) == 5
    assert proper_crossings(star5 + [100.0, -50.0]) == 5
    assert proper_crossings(star5[:3]) == 0  # a triangle never crosses
    frames = np.stack([star5, star5, square()[[0, 1, 2, 3, 0]][:5], star5])
    np.testing.assert_array_equal(crossing_frames(frames), [0, 5, 0, 0])
    np.testing.assert_array_equal(crossing_frames(frames, inner_only=False), [5, 5, 0, 5])


def test_crossings_of_small_stacks():
    tri = np.array([[0, 0], [1, 0], [0, 1]], float)
    np.testing.assert_array_equal(crossing_frames(np.stack([tri] * 3)), [0, 0, 0])
    eight = np.array([[0, 0], [2, 2], [2, 0], [0, 2]], float)
    np.testing.assert_array_equal(crossing_frames(np.stack([eight] * 2)), [0, 0])
    np.testing.assert_array_equal(crossing_frames(np.stack([eight] * 2), inner_only=False),
                                  [1, 1])


def test_crossing_needs_both_edges_to_straddle_each_other():
    # edge 2-3 ends exactly on edge 0-1's line beyond it: a T, not a crossing
    t_shape = [[0, 0], [4, 0], [4, 1], [2, 0.0], [2, 3], [0, 3]]
    assert proper_crossings(t_shape) == 0
    # a vertex a hair past an edge, by more than the collinear tolerance
    past = [[0, 0], [4, 0], [4, 1], [2, -1e-6], [2, 3], [0, 3]]
    assert proper_crossings(past) == 2
    # within the tolerance relative to the given scale it is collinear
    assert proper_crossings(past, scale=1e4) == 0


def test_subdivide_to_splits_the_longest_edges_first():
    from growmorph.geometry import subdivide_to

    rect = np.array([[0, 0], [4, 0], [4, 1], [0, 1]], float)
    np.testing.assert_allclose(subdivide_to(rect, 6),
                               [[0, 0], [2, 0], [4, 0], [4, 1], [2, 1], [0, 1]])
    # 4 / 3 > 1: the long edges take three pieces each before a short one splits
    np.testing.assert_allclose(subdivide_to(rect, 8)[:4], [[0, 0], [4 / 3, 0], [8 / 3, 0],
                                                          [4, 0]])
    out = subdivide_to(rect, 3)
    np.testing.assert_array_equal(out, rect)
    assert out is not rect


def test_arc_parameters_known_answer():
    from growmorph.geometry import arc_parameters

    np.testing.assert_allclose(arc_parameters(square()), [0, 0.25, 0.5, 0.75])
    np.testing.assert_allclose(arc_parameters([[0, 0], [4, 0], [4, 1], [0, 1]]),
                               [0, 0.4, 0.5, 0.9])


def test_messages_name_the_shape_by_default():
    with pytest.raises(InvalidShapeError, match=r"^shape: a polygon needs at least 3 distinct"):
        as_ring([[0, 0], [1, 0]])


def test_as_ring_judges_thinness_by_the_shapes_own_size_not_its_place():
    # 1 x 2e-9, away from the origin: thin, not flat. (Much further out the
    # shoelace sum of signed_area loses such a thin area to rounding.)
    thin = np.array([[0, 0], [1, 0], [1, 2e-9], [0, 2e-9]]) + 1e3
    assert len(as_ring(thin)) == 4


@pytest.mark.parametrize("mirror", [1.0, -1.0])
def test_a_slanted_t_touches_and_does_not_cross(mirror):
    # the stem (1, 1)-(4, 0) ends on the bar (6, 0)-(2, 0), and the next edge
    # leaves on the stem's side: touching only, whichever way the ring runs
    # and on whichever side of the bar the stem stands
    ring = np.array([[1, 1], [4, 0], [5, 2], [6, 0], [2, 0]], float) * [1.0, mirror]
    assert proper_crossings(ring) == 0
    assert proper_crossings(ring[::-1]) == 0
    # with the stem's end pushed through, the stem and the next edge cross the bar
    crossing = ring.copy()
    crossing[1] = [4, -0.1 * mirror]
    assert proper_crossings(crossing) == 2 and proper_crossings(crossing[::-1]) == 2


def test_crossing_frames_of_integer_frames():
    eight = [[0, 0], [2, 2], [2, 0], [0, 2]]
    out = crossing_frames([eight, eight, eight])
    assert out.dtype == np.int64 and out.tolist() == [0, 1, 0]
    assert crossing_frames([eight, eight]).dtype == np.int64


def test_box_pairs_of_no_boxes():
    from growmorph.geometry import box_pairs

    none = np.empty((0, 2))
    some = np.array([[0.0, 0.0]])
    for i, j in (box_pairs(none, none, some, some + 1), box_pairs(some, some + 1, none, none),
                 box_pairs(none, none, some, some + 1, dense_below=0)):
        assert i.shape == (0,) and j.shape == (0,)
        assert i.dtype == np.int64 and j.dtype == np.int64


def test_subdivide_to_compares_piece_lengths_across_edges():
    from growmorph.geometry import subdivide_to

    # sides 1 and 0.7: the first split of a short side (0.35) comes before the
    # second of a long one (1/3), so four new vertices halve every side
    rect = np.array([[0, 0], [1, 0], [1, 0.7], [0, 0.7]])
    np.testing.assert_allclose(subdivide_to(rect, 8), [[0, 0], [0.5, 0], [1, 0], [1, 0.35],
                                                       [1, 0.7], [0.5, 0.7], [0, 0.7],
                                                       [0, 0.35]])
    # one new vertex: the middle of the longest side (the hypotenuse)
    tri = np.array([[0, 0], [4, 0], [0, 3]], float)
    np.testing.assert_allclose(subdivide_to(tri, 4), [[0, 0], [4, 0], [2, 1.5], [0, 3]])
    np.testing.assert_array_equal(subdivide_to(tri, 3), tri)
    # sides 4 and 3, four new vertices: every side once (2 and 1.5 beat 4/3)
    box = np.array([[0, 0], [4, 0], [4, 3], [0, 3]], float)
    np.testing.assert_allclose(subdivide_to(box, 8), [[0, 0], [2, 0], [4, 0], [4, 1.5],
                                                      [4, 3], [2, 3], [0, 3], [0, 1.5]])


def test_signed_area_far_from_the_origin_keeps_a_thin_shape():
    from growmorph.geometry import signed_area

    thin = np.array([[0, 0], [1, 0], [1, 1e-8], [0, 1e-8]]) + 1e5
    assert signed_area(thin) == pytest.approx(1e-8, rel=1e-3)  # 1e5 + 1e-8 rounds a little
    assert len(as_ring(thin)) == 4  # not "zero area"


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 3), st.integers(0, 3)), min_size=3, max_size=8))
def test_as_ring_accepts_exactly_the_rings_geos_calls_valid_polygons(coords):
    # as_ring tests GEOS's ring simplicity, not polygon validity; on small
    # grids (touching, spikes, collinear runs, repeats) both agree, and so
    # does the flatness test that the area lets it skip
    pts = np.array(coords, float)
    keep = np.any(pts != np.roll(pts, 1, axis=0), axis=1)
    distinct = pts[keep] if keep.any() else pts[:1]
    try:
        ring = as_ring(pts)
    except InvalidShapeError as err:
        ok, why = False, str(err)
    else:
        ok, why = True, ""
    if len(distinct) < 3:
        assert not ok and "at least 3 distinct" in why
        return
    centred = distinct - distinct.mean(axis=0)
    flat = np.linalg.svd(centred, compute_uv=False)[-1] <= 1e-9
    poly = Polygon(distinct)
    if flat:
        assert not ok and "on a line" in why
    elif not poly.is_valid:
        assert not ok and "not simple" in why
    elif poly.area == 0:
        assert not ok and "zero area" in why
    else:
        assert ok and signed_area(ring) == pytest.approx(poly.area)


@settings(max_examples=100, deadline=None)
@given(st.integers(1, 40), st.integers(1, 3), st.floats(-1e6, 1e6), st.floats(1e-6, 1e6))
def test_bounding_box_and_scale_are_the_corners_and_diagonal_of_any_point_stack(n, t, shift, size):
    from growmorph.tolerance import TINY, bounding_box, scale_of

    rng = np.random.default_rng(n * 7 + t)
    pts = shift + size * rng.standard_normal((t, n, 2))
    lo, hi = bounding_box(pts)
    flat = pts.reshape(-1, 2)
    np.testing.assert_array_equal(lo, [flat[:, 0].min(), flat[:, 1].min()])
    np.testing.assert_array_equal(hi, [flat[:, 0].max(), flat[:, 1].max()])
    assert scale_of(pts) == max(float(np.hypot(*(hi - lo))), TINY)
    assert scale_of(pts[0], pts[-1]) == scale_of(np.concatenate([pts[0], pts[-1]]))
    assert scale_of(np.zeros((3, 2))) == TINY


@pytest.mark.parametrize("size", [1e-6, 1.0, 1e6])
def test_as_ring_flatness_and_zero_area_are_relative_to_the_shape_size(size):
    # a diamond of vertices off one line by 1e-14 or 1.2e-12 of the size: on a
    # line at any size (singular value 1.7e-12 of the size, against 2e-12), even
    # with an area (1.2e-12) the SVD-free shortcut must not take for a shape's
    for rel in (1e-14, 1.2e-12):
        flat = size * np.array([[0.0, 0.0], [0.5, -rel], [1.0, 0.0], [0.5, rel]])
        with pytest.raises(InvalidShapeError, match=r"^source: the polygon has zero area \(all "):
            as_ring(flat, "source")
    # a real outline of no area to speak of (a thin L, far from flat): zero area
    e = 1e-14
    thin_l = size * np.array([[0, 0], [1, 0], [1, 1], [1 - e, 1], [1 - e, e], [0, e]])
    with pytest.raises(InvalidShapeError, match=r"^target: the polygon has zero area$"):
        as_ring(thin_l, "target")
    # a thin L of 1e-6 of the size is a shape
    e = 1e-6
    ok_l = size * np.array([[0, 0], [1, 0], [1, 1], [1 - e, 1], [1 - e, e], [0, e]])
    assert signed_area(as_ring(ok_l)) == pytest.approx(size**2 * e * (2 - e), rel=1e-6)


def test_as_ring_of_one_point_or_of_one_repeated_point_names_the_count():
    for pts in ([[1.0, 2.0]], [[1.0, 2.0]] * 4):
        with pytest.raises(InvalidShapeError, match=r"^shape: a polygon needs at least 3 "
                                                     r"distinct vertices, 1 provided$"):
            as_ring(pts)


def test_without_repeats_drops_each_vertex_equal_to_the_one_before_it_cyclically():
    from growmorph.geometry import without_repeats

    ring = [[0, 0], [0, 0], [1, 0], [1, 1], [1, 1], [0, 1], [0, 0]]
    assert without_repeats(ring).tolist() == [[1, 0], [1, 1], [0, 1], [0, 0]]
    # equal coordinates in other places are no repeat: (1, 0) then (0, 1) swaps them
    assert without_repeats([[1, 0], [0, 1], [1, 1]]).tolist() == [[1, 0], [0, 1], [1, 1]]
    assert without_repeats([[2, 3]] * 4).tolist() == []
    assert without_repeats(np.zeros((0, 2))).shape == (0, 2)


def numpy_distinct_vertices(pts):
    """``distinct_vertices`` as numpy computed it before it was compiled."""
    if not np.isfinite(pts).all():
        return int(np.flatnonzero(~np.isfinite(pts).all(axis=1))[0]), None, None, None
    keep = np.ones(len(pts), bool)
    keep[1:] = np.any(pts[1:] != pts[:-1], axis=1)
    if len(pts) > 1:
        keep[0] = bool(np.any(pts[0] != pts[-1]))
    if len(pts) and not keep.any():
        keep[0] = True
    kept = pts[keep]
    lo = kept.min(axis=0) if len(kept) else None
    hi = kept.max(axis=0) if len(kept) else None
    return -1, kept, lo, hi


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.lists(st.tuples(st.sampled_from([0.0, -0.0, 1.0, 2.5, -3.0, 1e300, np.nan, np.inf]),
                          st.sampled_from([0.0, -0.0, 1.0, -1.0, 7.0, -np.inf])),
                max_size=9))
def test_distinct_vertices_is_the_numpy_pass(rows):
    pts = np.array(rows, dtype=np.float64).reshape(-1, 2)
    bad, kept, lo, hi = distinct_vertices_compiled(pts)
    want_bad, want_kept, want_lo, want_hi = numpy_distinct_vertices(pts)
    assert bad == want_bad
    if bad >= 0:
        return
    assert kept.shape == want_kept.shape and kept.tobytes() == want_kept.tobytes()
    if len(kept):  # the box's values (the sign of a zero corner is not read)
        np.testing.assert_array_equal(lo, want_lo)
        np.testing.assert_array_equal(hi, want_hi)


def test_distinct_vertices_known_answers():
    bad, kept, lo, hi = distinct_vertices_compiled(
        np.array([[0, 0], [0, 0], [2, 0], [2, 2], [0, 2], [0, 0]], float))
    assert bad == -1 and kept.tolist() == [[2, 0], [2, 2], [0, 2], [0, 0]]
    assert lo.tolist() == [0, 0] and hi.tolist() == [2, 2]
    assert distinct_vertices_compiled(np.array([[1, 1], [1, 1.0]]))[1].tolist() == [[1, 1]]
    assert distinct_vertices_compiled(np.array([[1, 1], [np.inf, 1.0]]))[0] == 1
    assert distinct_vertices_compiled(np.zeros((0, 2)))[1].shape == (0, 2)
