"""The certificate across rings: simple rings, never crossing or touching each other,
collapsed rings absent; the even-odd frame geometry; a float count of frames."""

import numpy as np
import pytest
import shapely
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import Polygon

import growmorph
from growmorph import InvalidOptionError, PathMorph, VertexPaths, validity
from growmorph.certificate import first_crossing_time

from ..conftest import square


def moving(rings_start, rings_end, times=None):
    """The morph in which every vertex of the rings moves straight from start to end."""
    a = np.concatenate([np.asarray(r, float) for r in rings_start])
    b = np.concatenate([np.asarray(r, float) for r in rings_end])
    stops = np.cumsum([len(r) for r in rings_start]).tolist()
    slices = list(zip([0] + stops[:-1], stops))
    t = np.tile([0.0, 1.0], (len(a), 1)) if times is None else times
    return PathMorph(a, b, VertexPaths(t, np.stack([a, b], axis=1)), "linear", rings=slices)


def hole(x, y, s):
    return square(x, y, s)[::-1].copy()  # clockwise


# a U: the notch is 2 <= x <= 4, y >= 2
U = np.array([[0, 0], [6, 0], [6, 6], [4, 6], [4, 2], [2, 2], [2, 6], [0, 6]], float)


def test_a_hole_moving_inside_its_exterior_is_certified_and_meta_says_so():
    src = Polygon(square(s=4), [hole(1, 1, 1)])
    m = growmorph.morph(src, Polygon(square(0.5, 0.5, 4), [hole(2, 2, 1)]), method="linear")
    assert len(m.rings) == 2
    assert validity(m) == (True, None, None, "")
    assert m.meta["certified"] is True and m.meta["first_invalid_t"] is None


def test_a_hole_passing_through_its_exterior_is_found_at_its_exact_time():
    # the hole walks from the left arm to the right arm of the U, across the notch
    m = moving([U, hole(0.5, 3, 1)], [U, hole(4.5, 3, 1)])
    # its right edge x = 1.5 + 4t meets the notch's side x = 2 at t = 1/8
    assert first_crossing_time(m) == pytest.approx(0.125, abs=1e-12)
    v = validity(m)
    assert v == (False, pytest.approx(0.125), pytest.approx(0.125), "crossing")


def test_two_exteriors_meeting_are_found():
    m = moving([square(0, 0, 1), square(3, 0, 1)], [square(0, 0, 1), square(1.5, 0, 1)])
    # the second square's left side x = 3 - 1.5t reaches x = 1 at t = 4/3: never
    assert validity(m).certified
    m = moving([square(0, 0, 1), square(3, 0, 1)], [square(0, 0, 1), square(0.5, 0.2, 1)])
    t = first_crossing_time(m)  # its corner (3, 0.2t) reaches x = 1 at t = 0.8
    assert t == pytest.approx(0.8, abs=1e-12)


def test_a_hole_touching_its_exterior_at_a_sampled_frame_is_reported_there():
    ext, h = square(s=4), hole(1, 1, 2)
    times = np.tile([0.0, 0.5, 1.0], (8, 1))
    pts = np.repeat(np.vstack([ext, h])[:, None], 3, axis=1)
    pts[4:, 1, 0] -= 1.0  # at t = 0.5 the hole's left side lies on the exterior's x = 0
    m = PathMorph(pts[:, 0], pts[:, 2], VertexPaths(times, pts), "linear", rings=[(0, 4), (4, 8)])
    v = validity(m)
    assert not v.certified and v.first_crossing_t is None  # it touches and goes back
    assert v.first_invalid_t == pytest.approx(0.5) and v.reason  # GEOS: a shared stretch


def test_holes_that_meet_in_one_point_are_valid_as_for_geos():
    # two square holes meeting at a corner (as in some icons), the shape moving right
    ext, h1, h2 = square(s=6), hole(1, 1, 2), hole(3, 3, 2)
    assert Polygon(ext, [h1, h2]).is_valid
    start = np.vstack([ext, h1, h2])
    times = np.tile([0.0, 1.0], (12, 1))
    pts = np.stack([start, start + [0.5, 0.0]], axis=1)
    m = PathMorph(pts[:, 0], pts[:, 1], VertexPaths(times, pts), "linear",
                  rings=[(0, 4), (4, 8), (8, 12)])
    assert validity(m).certified


def test_a_collapsed_hole_is_absent_and_must_be_clear_once_it_opens():
    ext = square(s=4)
    seg = np.array([[-1, 2], [1, 2], [1, 2], [-1, 2]], float)  # a segment across x = 0
    mid = seg + [2.0, 0.0]
    born = np.array([[1, 1], [1, 3], [3, 3], [3, 1]], float)  # clockwise once open
    times = np.tile([0.0, 0.5, 1.0], (8, 1))
    pts = np.stack([np.vstack([ext, seg]), np.vstack([ext, mid]), np.vstack([ext, born])], axis=1)
    m = PathMorph(pts[:, 0], pts[:, 2], VertexPaths(times, pts), "linear", rings=[(0, 4), (4, 8)])
    assert validity(m).certified  # it crossed x = 0 only while a segment
    assert m.geometry(0.25).area == pytest.approx(16.0)  # absent from the frame
    # the same hole opening while it still sticks out: invalid once open
    pts[4:, 1] = np.array([[-1, 1.5], [-1, 2.5], [1, 2.5], [1, 1.5]])
    m = PathMorph(pts[:, 0], pts[:, 2], VertexPaths(times, pts), "linear", rings=[(0, 4), (4, 8)])
    v = validity(m)
    assert not v.certified and 0 < v.first_invalid_t <= 0.5


def test_a_ring_the_wrong_way_round_for_its_nesting_is_not_certified():
    # a clockwise ring outside every exterior: even-odd fills it, so geometry does too
    m = moving([square(s=2), hole(4, 0, 1)], [square(s=2), hole(4, 0.5, 1)])
    g = m.geometry(0.5)
    assert g.is_valid and g.area == pytest.approx(5.0)  # no longer dropped
    v = validity(m)
    assert not v.certified and "nonzero" in v.reason


def test_geometry_is_the_even_odd_region_of_nested_rings():
    # exterior, hole, island in the hole, listed in a shuffled order and with odd orientations
    rings = [square(2, 2, 2), square(0, 0, 6), square(1, 1, 4)]
    m = moving(rings, rings)
    g = m.geometry(0.3)
    want = Polygon(square(0, 0, 6), [square(1, 1, 4)]).union(Polygon(square(2, 2, 2)))
    assert g.is_valid and g.symmetric_difference(want).area < 1e-12


def test_geometry_of_crossing_rings_is_invalid():
    m = moving([square(s=2), square(1, 1, 2)], [square(s=2), square(1, 1, 2)])
    assert not m.geometry(0.5).is_valid


@pytest.mark.parametrize("count", [21.0, np.float64(21), np.int32(21), 21])
def test_a_float_count_that_is_integral_is_a_count(count):
    m = growmorph.morph(square(), square(1, 1), method="linear")
    f = m.frames(count)
    assert f.shape == (21, 4, 2)
    np.testing.assert_array_equal(f, m.frames(np.linspace(0, 1, 21)))


@pytest.mark.parametrize("count", [0.5, 2.5, float("nan"), 0.0, -3, "many"])
def test_a_count_that_is_no_whole_number_of_frames_is_refused(count):
    m = growmorph.morph(square(), square(1, 1), method="linear")
    with pytest.raises(InvalidOptionError, match="frame"):
        m.frames(count)


def test_one_time_is_still_a_sequence():
    m = growmorph.morph(square(), square(1, 1), method="linear")
    np.testing.assert_array_equal(m.frames([0.5])[0], m.at(0.5))


def rings_valid(frame, rings):
    """Independent check of one frame: open rings simple and disjoint (GEOS)."""
    lines = []
    for lo, hi in rings:
        r = frame[lo:hi]
        r = r[np.any(r != np.roll(r, 1, axis=0), axis=1)]
        if len(r) >= 3 and Polygon(r).area > 1e-9:
            lines.append(np.vstack([r, r[:1]]))
    return bool(lines) and shapely.is_simple(shapely.MultiLineString(lines))


@settings(max_examples=30, deadline=None)
@given(dx=st.floats(-2.0, 2.0), dy=st.floats(-2.0, 2.0), hx=st.floats(0.3, 2.7),
       hy=st.floats(0.3, 2.7), s=st.floats(0.2, 1.0))
def test_certified_ring_morphs_have_clear_rings_in_every_dense_frame(dx, dy, hx, hy, s):
    src = Polygon(square(s=4), [hole(1, 1, 1)])
    tgt = Polygon(U * 0.5 + [dx, dy], [hole(min(hx, 2.5) * 0.4 + dx, 0.2 + dy, 0.2 * s)])
    m = growmorph.morph(src, tgt, method="linear")
    v = validity(m)
    dense = m.frames(np.linspace(0, 1, 1001))
    ok = [rings_valid(f, m.rings) for f in dense]
    if v.certified:
        assert all(ok)
    if not all(ok[1:-1]):
        first_bad = np.linspace(0, 1, 1001)[1:-1][np.argmin(ok[1:-1])]
        assert not v.certified and v.first_invalid_t <= first_bad + 1e-9


def test_a_collapsed_ring_crossing_another_does_not_count_as_a_crossing():
    ext = square(s=4)
    seg = np.array([[0.5, 2], [2.5, 2], [2.5, 2], [0.5, 2]], float)
    born = np.array([[1, 1], [1, 3], [3, 3], [3, 1]], float)
    times = np.tile([0.0, 0.4, 0.7, 1.0], (8, 1))
    stages = [seg, seg - [2.0, 0.0], seg + [0.5, 0.0], born]  # out across x = 0 and back
    pts = np.stack([np.vstack([ext, r]) for r in stages], axis=1)
    m = PathMorph(pts[:, 0], pts[:, 3], VertexPaths(times, pts), "linear", rings=[(0, 4), (4, 8)])
    assert first_crossing_time(m) is None and validity(m).certified
    # opened (a thin rectangle) on the same walk, it crosses x = 0 at t = 0.5 / 2 * 0.4 = 0.1
    pts[6:8, :3, 1] += 0.1
    m = PathMorph(pts[:, 0], pts[:, 3], VertexPaths(times, pts), "linear", rings=[(0, 4), (4, 8)])
    assert first_crossing_time(m) == pytest.approx(0.1, abs=1e-12)
