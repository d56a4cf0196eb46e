"""Controls of a space of shapes (thesis 5.4): barycentric and Meyer's coordinates, Bezier."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from growmorph import InvalidOptionError
from growmorph.multimorph import (
    ShapeSpace,
    bernstein,
    de_casteljau,
    linear_morph,
    polygon_coordinates,
    rational_bernstein,
    regular_polygon,
    triangle_coordinates,
)
from growmorph.multimorph.controls import UNIT_TRIANGLE

from .test_multimorph import random_shapes

unit = st.floats(0, 1)


# -- barycentric picks (5.4.1) -----------------------------------------------------------------
@pytest.mark.parametrize("triangle", [UNIT_TRIANGLE, ((3.0, -1.0), (-2.5, 4.0), (7.1, 6.3))])
def test_picks_at_the_corners_return_the_basis_shapes_exactly(triangle):
    S = ShapeSpace(random_shapes(0, 5, 9))
    corners = (4, 1, 2)
    for corner, shape in zip(triangle, corners):
        np.testing.assert_array_equal(S.barycentric(corner, corners, triangle), S.shapes[shape])


def test_a_pick_on_an_edge_is_the_morph_of_its_two_shapes():
    S = ShapeSpace(random_shapes(1, 3, 9))
    edge = linear_morph(S.shapes[0], S.shapes[1], 0.3)
    np.testing.assert_allclose(S.barycentric([0.3, 0.0]), edge, atol=1e-14)
    inside = S.triangle_weights([0.2, 0.3])
    assert (inside > 0).all()


@settings(max_examples=60, deadline=None)
@given(x=st.floats(-3, 3), y=st.floats(-3, 3))
def test_triangle_coordinates_reproduce_the_point_and_sum_to_one(x, y):
    tri = np.array([[0.5, -1.0], [2.0, 0.3], [-0.7, 1.9]])
    lam = triangle_coordinates([x, y], tri)
    assert lam.sum() == pytest.approx(1.0)
    np.testing.assert_allclose(lam @ tri, [x, y], atol=1e-12)
    inside = (lam >= 0).all()
    from shapely.geometry import Point, Polygon

    assert inside == Polygon(tri).buffer(1e-9).contains(Point(x, y)) or min(abs(lam)) < 1e-9


def test_outside_the_triangle_extrapolates_or_takes_the_nearest_point():
    S = ShapeSpace(random_shapes(2, 3, 6))
    w = S.triangle_weights([1.0, 1.0])  # beyond the hypotenuse
    assert w.sum() == pytest.approx(1.0) and w[0] < 0
    near = S.triangle_weights([1.0, 1.0], extrapolate=False)
    np.testing.assert_allclose(near, [0.0, 0.5, 0.5], atol=1e-12)
    far = S.triangle_weights([[-1.0, -1.0], [0.2, 0.2]], extrapolate=False)
    np.testing.assert_allclose(far[0], [1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(far[1], S.triangle_weights([0.2, 0.2]), atol=1e-12)


def test_a_degenerate_triangle_or_bad_corners_are_refused():
    S = ShapeSpace(random_shapes(2, 3, 6))
    with pytest.raises(InvalidOptionError, match="one line"):
        S.barycentric([0, 0], triangle=((0, 0), (1, 1), (2, 2)))
    with pytest.raises(InvalidOptionError, match="three"):
        S.barycentric([0, 0], corners=(0, 1))


# -- Meyer's coordinates (5.4.1) ---------------------------------------------------------------
def test_meyer_coordinates_in_a_triangle_are_the_barycentric_ones():
    tri = np.array([[0.0, 0.0], [2.0, 0.5], [0.4, 1.7]])
    p = np.array([[0.7, 0.6], [0.1, 0.05], [1.0, 0.6]])
    np.testing.assert_allclose(polygon_coordinates(p, tri), triangle_coordinates(p, tri),
                               atol=1e-12)


@settings(max_examples=60, deadline=None)
@given(m=st.integers(3, 9), a=unit, r=st.floats(0, 0.999), flip=st.booleans())
def test_meyer_coordinates_are_positive_inside_and_reproduce_the_point(m, a, r, flip):
    poly = regular_polygon(m) * [1.0, 0.6]  # convex, not regular
    if flip:
        poly = poly[::-1]
    ang = 2 * np.pi * a
    p = r * np.cos(np.pi / m) * 0.6 * np.array([np.cos(ang), np.sin(ang)])
    w = polygon_coordinates(p, poly)
    assert w.sum() == pytest.approx(1.0)
    np.testing.assert_allclose(w @ poly, p, atol=1e-9)  # linear precision
    assert (w > 0).all()  # the thesis's limitation: every shape takes part inside


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_meyer_coordinates_have_linear_precision_in_irregular_polygons(seed):
    from scipy.spatial import ConvexHull

    rng = np.random.default_rng(seed)
    cloud = rng.normal(size=(12, 2)) * [3.0, 1.0]
    poly = cloud[ConvexHull(cloud).vertices]
    w = rng.dirichlet(np.ones(len(poly)), size=20)
    pts = w @ poly  # convex combinations: inside
    lam = polygon_coordinates(pts, poly)
    np.testing.assert_allclose(lam.sum(axis=1), 1, atol=1e-12)
    np.testing.assert_allclose(lam @ poly, pts, atol=1e-9)
    assert (lam >= 0).all()


def test_meyer_on_an_edge_mixes_two_shapes_at_a_corner_one():
    poly = regular_polygon(5)
    mid = 0.3 * poly[1] + 0.7 * poly[2]
    w = polygon_coordinates(mid, poly)
    np.testing.assert_allclose(w, [0, 0.3, 0.7, 0, 0], atol=1e-12)
    np.testing.assert_allclose(polygon_coordinates(poly[3], poly), np.eye(5)[3], atol=1e-12)


def test_meyer_shape_space_cannot_reach_a_mixture_of_three_of_five():
    """Thesis 5.4.1: no point of the pentagon gives a mixture of exactly three shapes."""
    S = ShapeSpace(random_shapes(3, 5, 8))
    rng = np.random.default_rng(0)
    pts = rng.uniform(-1, 1, (4000, 2))
    from shapely import contains_xy
    from shapely.geometry import Polygon

    pts = pts[contains_xy(Polygon(regular_polygon(5)), pts[:, 0], pts[:, 1])]
    nonzero = (S.meyer_weights(pts) > 1e-12).sum(axis=1)
    assert set(nonzero.tolist()) == {5}
    np.testing.assert_array_equal(S.meyer(regular_polygon(5)[2]), S.shapes[2])


def test_meyer_refuses_non_convex_polygons_and_outside_points():
    with pytest.raises(InvalidOptionError, match="convex"):
        polygon_coordinates([0.1, 0.1], [[0, 0], [2, 0], [0.5, 0.5], [0, 2]])
    with pytest.raises(InvalidOptionError, match="inside"):
        polygon_coordinates([3.0, 0.0], regular_polygon(4))


# -- Bezier curves (5.4.2) ---------------------------------------------------------------------
@settings(max_examples=60, deadline=None)
@given(k=st.integers(1, 8), t=st.floats(-0.5, 1.5), seed=st.integers(0, 1000))
def test_de_casteljau_with_the_linear_morph_is_the_bernstein_form(k, t, seed):
    S = ShapeSpace(random_shapes(seed, k, 6, 3))
    np.testing.assert_allclose(de_casteljau(linear_morph, S.shapes, t), S.bezier(t),
                               rtol=0, atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(k=st.integers(2, 6), t=unit, seed=st.integers(0, 1000))
def test_rational_de_casteljau_matches_rational_bernstein(k, t, seed):
    S = ShapeSpace(random_shapes(seed, k, 5))
    r = np.random.default_rng(seed).uniform(0.2, 5.0, k)
    np.testing.assert_allclose(de_casteljau(linear_morph, S.shapes, t, weights=r),
                               S.bezier(t, weights=r), rtol=0, atol=1e-12)


def test_bernstein_weights_sum_to_one_and_the_curve_interpolates_its_ends():
    ts = np.linspace(0, 1, 11)
    b = bernstein(5, ts)
    assert b.shape == (11, 5)
    np.testing.assert_allclose(b.sum(axis=1), 1, atol=1e-14)
    S = ShapeSpace(random_shapes(4, 4, 6))
    np.testing.assert_array_equal(S.bezier(0.0), S.shapes[0])
    np.testing.assert_array_equal(S.bezier(1.0), S.shapes[3])
    assert S.bezier(ts).shape == (11, 6, 2)
    np.testing.assert_allclose(rational_bernstein(np.ones(5), ts), b, atol=1e-15)


def test_multiplicity_and_rational_weights_pull_the_curve_towards_a_shape():
    """Thesis Figure 5.3c: repeating the middle shape brings the curve closer to it."""
    S = ShapeSpace(random_shapes(6, 3, 10))
    once = S.distance(S.bezier(0.5), S.shapes[1])
    twice = S.distance(S.bezier(0.5, order=(0, 1, 1, 2)), S.shapes[1])
    heavy = S.distance(S.bezier(0.5, weights=[1, 4, 1]), S.shapes[1])
    assert twice < once and heavy < once
    np.testing.assert_allclose(S.bezier_weights(0.5, order=(0, 1, 1, 2)),
                               [0.125, 0.75, 0.125], atol=1e-15)


def test_bezier_options_are_checked():
    S = ShapeSpace(random_shapes(6, 3, 10))
    with pytest.raises(InvalidOptionError, match="positive"):
        S.bezier(0.5, weights=[1, -1, 1])
    with pytest.raises(InvalidOptionError, match="expected 3 weights"):
        S.bezier_morph(weights=[1, 1])
    with pytest.raises(InvalidOptionError, match="finite"):
        S.bezier(np.nan)
