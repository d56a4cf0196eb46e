"""Geodesic growing: known fronts, exact stacking, valid frames on random pairs."""

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from shapely.geometry import Point, Polygon

import growmorph
from growmorph import invalid_frames
from growmorph.certificate import first_crossing_time
from growmorph.core_increment.geodesic import geodesic

from ..conftest import overlapping_polygons, region_error, square


def front(g, r):
    """Positions of a part's moving vertices at growth radius ``r``."""
    out = []
    for pts, rad, c in zip(g.points, g.radii, g.counts):
        pts, rad = pts[:c], rad[:c]
        if r >= rad[-1]:
            out.append(pts[-1])
            continue
        k = int(np.searchsorted(rad, r, side="right"))
        f = (r - rad[k - 1]) / (rad[k] - rad[k - 1])
        out.append(pts[k - 1] + f * (pts[k] - pts[k - 1]))
    return np.array(out)


def part_frame(g, c1, r):
    return np.vstack([c1[:1], front(g, r), c1[-1:]])


def test_rectangle_on_a_straight_chain_grows_as_a_rectangle_of_height_r():
    c0 = np.array([[0.0, 0.0], [4.0, 0.0]])
    c1 = np.array([[0.0, 0.0], [0.0, 2.0], [4.0, 2.0], [4.0, 0.0]])
    g = geodesic(c1, c0)
    assert g.radii.max() == pytest.approx(2.0)
    for r in (0.0, 0.3, 1.0, 1.7, 2.0):
        poly = Polygon(part_frame(g, c1, r))
        assert poly.is_valid or r == 0  # at r = 0 the part is C0 itself
        assert poly.area == pytest.approx(4.0 * r, abs=1e-12)
        np.testing.assert_allclose(poly.bounds, [0, 0, 4, r], atol=1e-12)


def l_shape():
    """An L: C0 is its left end; the upright arm is behind the reflex corner (2, 1)."""
    c0 = np.array([[0.0, 0.0], [0.0, 1.0]])
    c1 = np.array([[0.0, 0.0], [3.0, 0.0], [3.0, 3.0], [2.0, 3.0], [2.0, 1.0], [0.0, 1.0]])
    return c1, c0


def test_l_shape_front_turns_around_the_reflex_corner_on_a_circle():
    c1, c0 = l_shape()
    g = geodesic(c1, c0)
    corner = np.array([2.0, 1.0])
    # the farthest point (3, 3) is reached over the corner: 2 + sqrt(5)
    assert g.radii.max() == pytest.approx(2.0 + np.sqrt(5.0), rel=1e-12)
    for r in (2.4, 3.0, 3.6):
        p = front(g, r)
        ends = g.points[np.arange(len(g)), g.counts - 1]
        flying = np.hypot(*(p - ends).T) > 1e-12
        shadow = flying & (p[:, 1] > 1 + 1e-9) & (p[:, 0] > 2 + 1e-9)
        assert shadow.sum() >= 3  # the test looks at real vertices
        np.testing.assert_allclose(np.hypot(*(p[shadow] - corner).T), r - 2.0, atol=1e-9)
        # and those paths bend at the corner
        for i in np.flatnonzero(shadow):
            assert (np.abs(g.points[i, :g.counts[i]] - corner).sum(axis=1) < 1e-12).any()
        assert Polygon(part_frame(g, c1, r)).is_valid


def test_every_vertex_moves_at_unit_speed_along_its_shortest_path():
    c1, c0 = l_shape()
    g = geodesic(c1, c0)
    for pts, rad, c in zip(g.points, g.radii, g.counts):
        steps = np.hypot(*np.diff(pts[:c], axis=0).T)
        if c == 2 and rad[1] > 0 and steps[0] < rad[1] - 1e-9:
            continue  # a corner's rider slides along C0 in a vanishing instant
        np.testing.assert_allclose(np.diff(rad[:c]), steps, atol=1e-9)


def test_containment_inflates_through_offset_squares_with_round_corners():
    inner, outer = square(-1, -1, 2), square(-3, -3, 6)
    m = growmorph.morph(inner, outer, method="geodesic")
    core = Polygon(inner)
    r_max = 2 * np.sqrt(2.0)  # the outer corners are reached last
    for t in (0.1, 0.3, 0.6):
        r = t * r_max
        ring = m.at(t)
        poly = Polygon(ring)
        assert poly.is_valid
        # vertices still in flight are exactly r from the core
        d = np.array([core.exterior.distance(Point(p)) for p in ring])
        inside_outer = np.all(np.abs(ring) < 3 - 1e-9, axis=1)
        np.testing.assert_allclose(d[inside_outer], r, atol=1e-9)
        # the frame is the core offset by r (round corners), up to the chords
        assert poly.symmetric_difference(core.buffer(r, 64)).area < 0.02 * poly.area
    assert region_error(m.at(0), inner) < 1e-12
    assert region_error(m.at(1), outer) < 1e-12


def test_stacked_vertices_coincide_exactly():
    # points of a C1 edge that runs straight away from C0 share their motion
    c0 = np.array([[0.0, 0.0], [1.0, 0.0]])
    c1 = np.array([[0.0, 0.0], [0.0, 3.0], [1.0, 3.0], [1.0, 0.0]])
    g = geodesic(c1, c0)
    for r in np.linspace(0, 3, 13):
        p = front(g, r)
        same = np.all(np.isclose(p[1:], p[:-1], atol=1e-9), axis=1)
        np.testing.assert_array_equal(p[1:][same], p[:-1][same])


def test_growing_from_nothing_keeps_every_c0_vertex():
    # C0 with inner vertices (convex and reflex ones): at r = 0 the part is C0 itself
    c0 = np.array([[0, 0], [1, 0.5], [2, 0], [3, 0.6], [4, 0]], float)
    c1 = np.array([[0, 0], [0, 2], [4, 2], [4, 0]], float)
    g = geodesic(c1, c0)
    start = g.points[:, 0]
    for v in c0[1:-1]:
        assert (np.abs(start - v).sum(axis=1) == 0).any()
    assert Polygon(np.vstack([c1[:1], start, c1[-1:], c0[-2:0:-1]])).area == pytest.approx(0)


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(overlapping_polygons(wobble=True))
def test_property_geodesic_endpoints_are_exact_and_its_certificate_is_sound(pair):
    a, b = pair
    m = growmorph.morph(a, b, method="geodesic")
    frames = m.frames(101)
    assert region_error(frames[0], a) < 1e-9
    assert region_error(frames[-1], b) < 1e-9
    # geodesic growth alone is not proved crossing-free (a thin notch can make
    # neighbouring chords cross): what is claimed must hold
    if m.meta["certified"]:
        assert not invalid_frames(frames[1:-1]).any()


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(overlapping_polygons(wobble=True))
def test_property_the_default_morph_is_valid_whenever_it_says_so(pair):
    a, b = pair
    m = growmorph.morph(a, b)
    frames = m.frames(201)
    if m.meta["certified"]:
        assert not invalid_frames(frames[1:-1]).any()
        assert first_crossing_time(m) is None
    else:
        assert m.meta["first_invalid_t"] is not None


def test_a_thin_notch_is_where_geodesic_alone_fails_and_auto_falls_back():
    # found by hypothesis: the source has a thin notch at (-0.77, -0.78)
    a = np.array([[1.0, 0.0], [0.91354546, 0.40673664], [0.66913061, 0.74314483],
                  [0.30901699, 0.95105652], [-0.10452846, 0.9945219], [-0.5, 0.8660254],
                  [-0.80901699, 0.58778525], [-0.9781476, 0.20791169], [-1.05020803, -0.49195033],
                  [-0.45929878, -1.10615354], [-0.765625, -0.78034822], [-0.10452846, -0.9945219],
                  [0.30901699, -0.95105652], [0.66913061, -0.74314483], [0.91354546, -0.40673664]])
    b = np.array([[1.0, 0.0], [-0.5, 0.8660254], [-0.5, -0.8660254]])
    geo = growmorph.morph(a, b, method="geodesic")
    assert not geo.meta["certified"] and 0.5 < geo.meta["first_invalid_t"] < 0.7
    m = growmorph.morph(a, b)
    assert m.meta["certified"] and "geodesic" not in m.meta["part_methods"].values()
    assert not invalid_frames(m.frames(201)[1:-1]).any()
