"""The validity certificate: exact crossing times, GEOS-valid frames, and its home in meta."""

import numpy as np
import pytest
import shapely
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import growmorph
from growmorph import PathMorph, VertexPaths, invalid_frames, validity
from growmorph.certificate import first_crossing_time

from ..conftest import region_error, square, star


def straight(a, b):
    """The linear morph a -> b as vertex paths."""
    a, b = np.asarray(a, float), np.asarray(b, float)
    vp = VertexPaths(np.tile([0.0, 1.0], (len(a), 1)), np.stack([a, b], axis=1))
    return PathMorph(a, b, vp, "linear")


def test_a_vertex_crossing_an_edge_is_found_at_its_exact_time():
    sq = square(0, 0, 1)
    end = sq.copy()
    end[2] = [-1.0, 0.5]  # vertex 2 = (1 - 2t, 1 - t/2) meets the edge x = 0 at t = 1/2
    v = validity(straight(sq, end))
    assert not v.certified and v.reason == "crossing"
    assert v.first_crossing_t == pytest.approx(0.5, abs=1e-12)
    assert v.first_invalid_t == pytest.approx(0.5, abs=1e-12)


def test_a_crossing_between_two_frames_is_not_missed():
    # a thin spike that pokes through the opposite edge and back within 0.01 of time
    a = np.array([[0, 0], [4, 0], [4, 1], [2.2, 1], [2, 0.9], [1.8, 1], [0, 1]], float)
    times = np.tile([0.0, 0.5, 1.0], (7, 1))
    pts = np.repeat(a[:, None], 3, axis=1)
    pts[4, 1] = [2.0, -0.005]  # at t = 0.5 vertex 4 is just below the bottom edge
    m = PathMorph(a, a, VertexPaths(times, pts), "linear")
    t = first_crossing_time(m)
    assert t == pytest.approx(0.5 * 0.9 / 0.905, rel=1e-9)
    assert not invalid_frames(m.frames(np.linspace(0, 1, 20))).any()  # 20 frames miss it
    assert validity(m).first_invalid_t == pytest.approx(t)


def test_certificate_agrees_with_dense_sampling_on_random_linear_morphs():
    rng = np.random.default_rng(3)
    for _ in range(25):
        a = star(6, 0.5, 1.0) + rng.normal(0, 0.05, (12, 2))
        b = star(6, 0.5, 1.0, phase=rng.uniform(0, 2)) + rng.normal(0, 0.3, (12, 2))
        m = straight(a, b)
        t = first_crossing_time(m)
        ts = np.linspace(0, 1, 2001)
        hit = np.flatnonzero(growmorph.crossing_frames(m.frames(ts), inner_only=False))
        if len(hit):
            assert t is not None and t <= ts[hit[0]] + 1e-12
        if t is not None and t < 0.999:  # the crossing lasts: sampling finds it soon after
            later = ts[(ts > t) & (ts < t + 0.02)]
            assert growmorph.crossing_frames(m.frames(later), inner_only=False).any() or \
                len(hit) == 0


def test_touching_and_spikes_make_frames_invalid_stacked_vertices_do_not():
    sq = square(0, 0, 2)
    stacked = np.array([[0, 0], [2, 0], [2, 0], [2, 0], [2, 2], [0, 2]], float)
    spike = np.array([[0, 0], [2, 0], [3, 0], [2, 0], [2, 2], [0, 2]], float)  # out and back
    touch = np.array([[0, 0], [2, 0], [2, 2], [1, 0], [0, 2]], float)  # vertex on an edge
    bow = np.array([[0, 0], [2, 2], [2, 0], [0, 2]], float)
    frames = np.stack([np.vstack([sq, sq[-1:], sq[-1:]]), stacked, spike,
                       np.vstack([touch, touch[-1:]]), np.vstack([bow, bow[-1:], bow[-1:]])])
    np.testing.assert_array_equal(invalid_frames(frames), [False, False, True, True, True])


def test_a_collapsed_frame_is_invalid():
    frames = np.zeros((1, 5, 2))
    assert invalid_frames(frames).tolist() == [True]


def test_perimeter_touches_the_core_and_geodesic_is_certified():
    a, b = square(), square(1, 1)
    per = validity(growmorph.morph(a, b, method="perimeter"))
    assert not per.certified and per.first_crossing_t is None  # touching, not crossing
    assert "Self-intersection" in per.reason and 0 < per.first_invalid_t < 1
    assert validity(growmorph.morph(a, b, method="geodesic")).certified


def test_meta_holds_the_certificate_computed_on_first_use():
    m = growmorph.morph(square(), square(1, 1), method="perimeter")
    assert "certified" not in dict.keys(m.meta)  # nothing computed yet
    assert m.meta.get("certified") is False
    assert m.meta["first_invalid_t"] == m.meta["validity"].first_invalid_t
    assert m.meta.get("no such key", 7) == 7
    with pytest.raises(KeyError):
        m.meta["no such key"]


def test_the_default_morph_is_certified_and_says_so():
    m = growmorph.morph(star(7, 0.5, 1.2), square(-0.6, -0.6, 1.2))
    assert m.method == "auto"
    assert m.meta["certified"] is True and m.meta["first_invalid_t"] is None
    assert set(m.meta["part_methods"].values()) == {"geodesic"}
    assert m.meta["schedule"] == "sequential"


def touching_at(t_touch):
    """A square whose top vertex dips onto the bottom edge at t_touch and rises again."""
    ring = np.array([[0, 0], [2, 0], [2, 2], [1, 1], [0, 2]], float)
    times = np.tile([0.0, t_touch, 1.0], (5, 1))
    times[:, 1] = t_touch
    pts = np.repeat(ring[:, None], 3, axis=1)
    pts[3, 1] = [1.0, 0.0]  # on the edge (0, 0)-(2, 0) at t_touch only
    return PathMorph(ring, ring, VertexPaths(times, pts), "linear")


@pytest.mark.parametrize("t_touch", [0.005, 0.5, 0.995])
def test_a_touch_at_a_sampled_frame_is_reported_at_that_frame(t_touch):
    m = touching_at(t_touch)
    v = validity(m)
    assert v.certified is False
    assert v.first_crossing_t is None  # it touches and goes back: no crossing
    assert v.first_invalid_t == pytest.approx(t_touch, abs=1e-12)
    assert "Self-intersection" in v.reason
    ok = validity(growmorph.morph(square(), square(1, 1), method="geodesic"))
    assert ok == (True, None, None, "")


def test_a_crossing_reports_its_time_twice_and_no_frame_reason():
    sq = square(0, 0, 1)
    end = sq.copy()
    end[2] = [-1.0, 0.5]
    v = validity(straight(sq, end), frames=5)  # no sampled inner frame is invalid before 1/2
    assert v == (False, pytest.approx(0.5), pytest.approx(0.5), "crossing")


def test_a_part_with_one_short_free_edge_still_appears():
    # the free chain of the thin notch part is one edge shorter than the sampling
    src = [[0, 0], [2, 0], [2, 2], [0, 2]]
    tgt = [[-1, -1], [3, -1], [3, 3], [1.02, 3], [1, 1], [0.98, 3], [-1, 3]]
    for a, b in ((src, tgt), (tgt, src)):
        for method in ("auto", "geodesic"):
            m = growmorph.morph(a, b, method=method)
            assert region_error(m.at(0), a) < 1e-9 and region_error(m.at(1), b) < 1e-9
            assert m.meta["certified"]


def test_wrong_endpoints_are_not_certified():
    sq = square(0, 0, 1)
    off = straight(sq, sq + [0.5, 0.0])
    off.target = sq  # claims to end where it does not
    v = validity(off)
    assert not v.certified and v.first_invalid_t == 1.0 and "not the input" in v.reason


@pytest.mark.parametrize("interpolation", ["linear", "cubic"])
def test_an_endpoint_collapsed_to_a_segment_is_not_the_input(interpolation):
    # the frame at t = 0 has two distinct vertices (all on two points): no shape
    sq = square(0, 0, 1)
    flat = np.array([[0, 0], [1, 0], [1, 0], [0, 0]], float)
    vp = VertexPaths(np.tile([0.0, 1.0], (4, 1)), np.stack([flat, sq], axis=1))
    v = validity(PathMorph(sq, sq, vp, "linear", interpolation=interpolation))
    assert not v.certified and v.first_invalid_t == 0.0
    assert v.reason == "the frame at t = 0 is not the input shape"


def test_cubic_morphs_are_checked_on_their_own_curves():
    rng = np.random.default_rng(5)
    for _ in range(10):
        a = star(6, 0.5, 1.0) + rng.normal(0, 0.05, (12, 2))
        b = square(-0.6, -0.6, 1.2)
        m = growmorph.morph(a, b, method="perimeter", interpolation="cubic")
        v = validity(m)
        ts = np.linspace(0, 1, 2001)
        hit = np.flatnonzero(growmorph.crossing_frames(m.frames(ts), inner_only=False))
        if len(hit):
            assert not v.certified and v.first_invalid_t <= ts[hit[0]] + 0.01


def test_what_the_certificate_cannot_take_is_refused():
    from growmorph import UnsupportedShapeError

    ea = growmorph.morph(square(), square(1, 1), method="edge-angle")
    with pytest.raises(UnsupportedShapeError, match="vertex paths"):
        validity(ea)
    ea.source = np.vstack([ea.source, ea.source])  # nor a stacked morph of several rings
    with pytest.raises(UnsupportedShapeError, match="vertex paths"):
        validity(ea)


def test_an_endpoint_tracing_the_input_is_recognised_without_an_overlay():
    from growmorph.certificate import _traces

    sq = square(0, 0, 2)
    extra = np.array([[0, 0], [0.5, 0], [1.5, 0], [2, 0], [2, 2], [0, 2], [0, 1]], float)
    assert _traces(extra, sq)
    assert _traces(np.roll(extra, 3, axis=0), sq)  # any start
    assert not _traces(extra[::-1].copy(), sq)  # the other way round
    back = extra.copy()
    back[1:3] = [[1.5, 0], [0.5, 0]]  # out and back along the edge: a spike
    assert not _traces(back, sq)
    off = extra.copy()
    off[1, 1] = 1e-6  # off the edge
    assert not _traces(off, sq)
    assert not _traces(extra[[0, 1, 2, 3, 4, 6]], sq)  # the corner (0, 2) missing
    assert not _traces(np.vstack([extra, [[0, 1.5]]]), sq)  # past the edge's end
    twice = np.array([[0, 0], [2, 0], [2, 2], [0, 2], [0, 0], [1, 0]], float)
    assert not _traces(twice, sq)


def test_an_endpoint_off_the_input_by_a_little_is_not_certified():
    sq = square(0, 0, 2)
    end = np.array([[0, 0], [1, -1e-4], [2, 0], [2, 2], [0, 2]], float)  # a dent
    start = np.array([[0, 0], [1, 0], [2, 0], [2, 2], [0, 2]], float)
    vp = VertexPaths(np.tile([0.0, 1.0], (5, 1)), np.stack([start, end], axis=1))
    m = PathMorph(sq, sq, vp, "linear")
    v = validity(m)
    assert not v.certified and v.first_invalid_t == 1.0
    exact = PathMorph(sq, sq, VertexPaths(vp.times, np.stack([start, start], axis=1)), "linear")
    assert validity(exact).certified


def test_a_frame_collapsed_to_one_point_or_not_finite_is_invalid():
    point = np.zeros((4, 2))
    nan = np.array([[0, 0], [1, 0], [np.nan, 1]], float)
    tri = np.array([[0, 0], [1, 0], [0, 1]], float)
    assert invalid_frames(np.stack([point, point + 1, point])).tolist() == [True] * 3
    assert invalid_frames(np.stack([tri, nan, tri])).tolist() == [False, True, False]
    # frame by frame: one collapsed frame among valid ones
    assert invalid_frames(np.stack([tri, point[:3], tri, tri])).tolist() == [False, True, False,
                                                                              False]


def nan_knot_morph(rings, knot):
    """The rings at rest on knots at t = 0, 0.25, 0.5, 1, vertex 2 not a number at ``knot``."""
    a = np.concatenate(rings)
    times = np.tile([0.0, 0.25, 0.5, 1.0], (len(a), 1))
    pts = np.repeat(a[:, None], 4, axis=1)
    pts[2, knot] = [np.nan, 0.5]
    stops = np.cumsum([0] + [len(r) for r in rings])
    return PathMorph(a, a, VertexPaths(times, pts), "linear",
                     rings=list(zip(stops[:-1].tolist(), stops[1:].tolist())))


@pytest.mark.parametrize("rings", [[square(0, 0, 1)], [square(0, 0, 1), square(3, 0, 1)]])
def test_a_knot_that_is_not_a_number_makes_frames_invalid_and_says_so(rings):
    # vertex 2 moves towards NaN from t = 0.25 on: those frames are no shape; t = 1 is its last knot
    v = validity(nan_knot_morph(rings, 2))
    assert not v.certified and v.first_invalid_t == 0.25 and v.first_crossing_t is None
    assert v.reason == "coordinates that are not finite numbers"
    assert validity(nan_knot_morph(rings, 2), threads=2) == v
    # a NaN at the first knot reaches the frame at t = 0: an endpoint that is not the input
    v = validity(nan_knot_morph(rings, 0))
    assert (v.certified, v.first_invalid_t) == (False, 0.0)
    assert v.reason == "the frame at t = 0 has coordinates that are not finite numbers"


def test_frames_of_fewer_than_three_vertices_are_all_invalid():
    for m in (0, 1, 2):
        frames = np.arange(5 * m * 2, dtype=float).reshape(5, m, 2)
        got = invalid_frames(frames)
        assert got.dtype == bool and got.tolist() == [True] * 5


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 4), st.integers(0, 4)), min_size=3, max_size=10))
def test_the_verdict_is_geos_validity_of_the_polygon(points):
    # small grids: touching, spikes, collinear runs, crossings and collapses
    ring = np.array(points, float)
    assert invalid_frames(ring[None]).tolist() == [not shapely.is_valid(shapely.polygons(ring))]


def test_two_distinct_points_repeated_make_an_invalid_frame():
    line = np.array([[0, 0], [0, 0], [1, 0], [1, 0], [0, 0]], float)
    spike_apex_twice = np.array([[0, 0], [2, 0], [3, 0], [3, 0], [2, 0], [2, 2], [0, 2]], float)
    assert invalid_frames(np.stack([line])).tolist() == [True]
    assert invalid_frames(np.stack([spike_apex_twice])).tolist() == [True]


@settings(max_examples=150, deadline=None)
@given(st.lists(st.tuples(st.integers(0, 6), st.integers(0, 6)), min_size=3, max_size=9),
       st.lists(st.integers(0, 8), max_size=6))
def test_repeated_vertices_never_change_the_verdict(points, repeats):
    # the frames go to GEOS with their repeats: it must judge them as the
    # ring with the repeats dropped (small integer grids make touching,
    # spikes and crossings common)
    ring = np.array(points, float)
    ring = ring[np.any(ring != np.roll(ring, 1, axis=0), axis=1)]  # no repeats, cyclically
    assume(len(ring) >= 3)
    padded = ring.copy()
    for k in sorted({r % len(ring) for r in repeats}, reverse=True):
        padded = np.insert(padded, k, padded[k], axis=0)
    valid = shapely.is_valid(shapely.Polygon(ring))
    assert invalid_frames(padded[None]).tolist() == [not valid]


def _offset_squares(method="perimeter"):
    sq = [[0, 0], [2, 0], [2, 2], [0, 2]]
    return growmorph.morph(sq, [[1, 1], [3, 1], [3, 3], [1, 3]], method=method)


def test_a_morph_is_freed_as_soon_as_it_is_dropped_even_with_its_lazy_certificate():
    # no reference cycle through meta: reference counting alone frees the
    # morph, its paths (the editor makes one per edit)
    import gc
    import weakref

    m = _offset_squares()
    m.frames(1000)  # evaluates many frames
    gone = weakref.ref(m)
    gc.disable()
    try:
        del m
        assert gone() is None
    finally:
        gc.enable()


def test_pickled_and_copied_morphs_keep_their_lazy_certificate():
    import copy
    import pickle

    m = _offset_squares()
    want = validity(m)
    for other in (pickle.loads(pickle.dumps(m)), copy.deepcopy(m)):
        assert "certified" not in dict(other.meta)  # not computed yet
        assert other.meta["certified"] == want.certified
        assert other.meta["validity"] == want
        np.testing.assert_array_equal(other.at(0.3), m.at(0.3))
    m.meta["certified"]
    assert pickle.loads(pickle.dumps(m)).meta["validity"] == want  # computed: carried


def test_the_meta_of_a_dropped_morph_says_why_it_has_no_certificate():
    meta = _offset_squares().meta
    assert meta.get("certified") is None and meta.get("part_methods")
    with pytest.raises(KeyError, match="the morph of this meta is gone"):
        meta["certified"]


def endpoint_morph(frame0, shape):
    """A morph at rest on ``frame0`` whose source is ``shape`` (only its endpoints matter)."""
    frame0 = np.asarray(frame0, float)
    vp = VertexPaths(np.tile([0.0, 1.0], (len(frame0), 1)), np.stack([frame0, frame0], axis=1))
    return PathMorph(np.asarray(shape, float), frame0, vp, "linear")


def test_an_endpoint_region_is_allowed_tol_relative_of_its_area_and_no_more():
    # clockwise, so that the walk along the input does not recognise it: the regions are compared
    shape = square(0, 0, 100.0)
    for lift, ok in ((1e-7, True), (4e-7, False)):  # area 50 * lift; 1e-9 * 1e4 allowed
        frame = shape[::-1].copy()
        frame[1, 1] += lift  # (100, 100) up: a sliver of area 50 * lift
        assert validity(endpoint_morph(frame, shape)).certified is ok


def test_far_from_the_origin_an_endpoint_may_differ_by_the_rounding_of_its_coordinates():
    off = 2.0 ** 30
    shape = square(off, off, 100.0)
    ulp = float(np.spacing(off))
    frame = shape[::-1].copy()
    frame[1, 1] += 2 * ulp  # two ulps up: an area of 100 * ulp, over 1e-9 of the square's
    assert 50 * 2 * ulp > 1e-9 * 1e4
    assert validity(endpoint_morph(frame, shape)).certified
    frame[1, 1] += 1e4 * ulp  # far more than rounding
    assert not validity(endpoint_morph(frame, shape)).certified
