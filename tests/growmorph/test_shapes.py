"""Shapes of several rings: conversion, normalisation, validation and back."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import GeometryCollection, MultiPolygon, Point, Polygon, box

from growmorph import InvalidShapeError
from growmorph.geometry import signed_area
from growmorph.shapes import (
    PolygonRings,
    as_polygons,
    as_rings,
    describe,
    is_simple,
    ring_kinds,
    to_geometry,
)

from .baselines.holes import GLYPHS, glyph, window


def test_an_array_is_one_ring_as_before():
    cw = np.array([[0, 0], [0, 1], [1, 1], [1, 0]], float)
    before = cw.copy()
    (p,) = as_polygons(cw)
    assert p.holes == () and signed_area(p.exterior) > 0
    np.testing.assert_array_equal(cw, before)  # the caller's array is unchanged
    np.testing.assert_array_equal(p.exterior, cw[::-1])


@pytest.mark.parametrize("reverse", [False, True])
def test_exteriors_run_ccw_and_holes_cw_whatever_the_input(reverse):
    outer = [(0, 0), (10, 0), (10, 10), (0, 10)]
    hole = [(2, 2), (2, 4), (4, 4), (4, 2)]
    if reverse:
        outer, hole = outer[::-1], hole[::-1]
    (p,) = as_polygons(Polygon(outer, [hole]))
    assert signed_area(p.exterior) == pytest.approx(100)
    assert [signed_area(h) for h in p.holes] == [pytest.approx(-4)]
    assert ring_kinds(as_rings(Polygon(outer, [hole]))) == ["exterior", "hole"]
    assert all(not np.array_equal(r[0], r[-1]) for r in (p.exterior, *p.holes))  # no closing


@pytest.mark.parametrize("char, pieces, holes", [("B", 1, 2), ("o", 1, 1), ("8", 1, 2),
                                                 ("%", 3, 2), ("i", 2, 0)])
def test_glyphs(char, pieces, holes):
    g = glyph(char)
    polys = as_polygons(g)
    assert len(polys) == pieces and sum(len(p.holes) for p in polys) == holes
    back = to_geometry(polys)
    assert back.is_valid and back.symmetric_difference(g).area < 1e-12 * g.area
    assert to_geometry(as_rings(g)).symmetric_difference(g).area < 1e-12 * g.area
    assert describe(g) == describe(polys) == (
        f"{pieces} piece{'s' if pieces > 1 else ''}"
        + (f" with {holes} hole{'s' if holes > 1 else ''}" if holes else ""))


@pytest.mark.parametrize("shape, message", [
    (GeometryCollection([box(0, 0, 1, 1)]), "expected a Polygon, a MultiPolygon or an "
                                            r"\(N, 2\) array, got a GeometryCollection"),
    (Polygon(), "the polygon is empty"),
    (MultiPolygon(), "the multipolygon is empty"),
    (Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(5, 5), (6, 5), (6, 6)]]),
     "hole 0 is not inside the exterior"),
    (Polygon([(0, 0), (9, 0), (9, 9), (0, 9)], [[(1, 1), (4, 1), (4, 4), (1, 4)],
                                                [(3, 3), (6, 3), (6, 6), (3, 6)]]),
     "holes 0 and 1 overlap"),
    (Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (2, 1), (3, 1)]]),
     "hole 0: the polygon has zero area"),
    (Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(1, 1), (3, 3), (3, 1), (1, 2.5)]]),
     r"hole 0: the outline is not simple \(Self-intersection"),
    (Polygon([(0, 0), (4, 0), (4, 4), (0, 4)],
             [[(0, 0), (2, 1), (1, 2)], [(0, 0), (3, 1), (1, 3)]]),
     "holes 0 and 1 overlap"),
    (Polygon([(0, 0), (4, 0), (4, 4), (0, 4)], [[(0, 1), (2, 1), (2, 3), (0, 3)]]),
     r"the rings touch or cross at \(.*\)"),
    (MultiPolygon([box(0, 0, 2, 2), box(1, 1, 3, 3)]), "pieces 0 and 1 overlap"),
    (MultiPolygon([box(0, 0, 1, 1), box(1, 0, 2, 1)]), "pieces touch along a line"),
    (lambda: MultiPolygon([box(0, 0, 1, 1), Polygon([(2, 0), (3, np.nan), (2, 1)])]),
     r"piece 1: exterior: vertex 1 is not finite"),
])
@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning")  # the NaN case
def test_bad_shapes_say_what_is_wrong(shape, message):
    shape = shape() if callable(shape) else shape
    with pytest.raises(InvalidShapeError, match=message):
        as_polygons(shape, "source")


def test_the_message_names_the_shape():
    with pytest.raises(InvalidShapeError, match=r"^target: piece 1: hole 0 is not inside"):
        as_polygons(MultiPolygon([box(0, 0, 1, 1), Polygon(
            [(5, 0), (9, 0), (9, 4), (5, 4)], [[(1, 1), (2, 1), (2, 2)]])]), "target")


def test_is_simple():
    assert is_simple([[0, 0], [1, 0], [0, 1]]) and is_simple(box(0, 0, 1, 1))
    assert not is_simple(window()) and not is_simple(glyph("i"))
    assert is_simple(MultiPolygon([box(0, 0, 1, 1)]))


def test_polygon_rings_round_trip():
    p = PolygonRings(np.array([[0, 0], [3, 0], [3, 3], [0, 3]], float),
                     (np.array([[1, 1], [1, 2], [2, 2], [2, 1]], float),))
    assert p.polygon().area == pytest.approx(8) and to_geometry([p]).area == pytest.approx(8)
    assert to_geometry([]).is_empty


@st.composite
def holey(draw):
    """A disc or square with holes: small discs at distinct places inside it."""
    n = draw(st.integers(0, 4))
    outer = (Point(0, 0).buffer(10, quad_segs=draw(st.integers(2, 8)))
             if draw(st.booleans()) else box(-7, -7, 7, 7))
    holes = []
    for _ in range(n):
        x, y = draw(st.floats(-4, 4)), draw(st.floats(-4, 4))
        r = draw(st.floats(0.2, 1.0))
        h = Point(x, y).buffer(r, quad_segs=3)
        if all(h.distance(o) > 0.05 for o in holes):
            holes.append(h)
    shape = outer
    for h in holes:
        shape = shape.difference(h)
    return shape


@settings(max_examples=40, deadline=None)
@given(holey(), st.booleans())
def test_any_polygon_with_holes_round_trips(shape, orient):
    from shapely.geometry.polygon import orient as shapely_orient

    if orient:
        shape = shapely_orient(shape, -1.0)  # exterior cw, holes ccw: still normalised
    polys = as_polygons(shape)
    kinds = ring_kinds(as_rings(shape))
    assert kinds == ["exterior"] + ["hole"] * len(shape.interiors)
    back = to_geometry(polys)
    assert back.is_valid
    assert back.symmetric_difference(shape).area <= 1e-12 * shape.area
    assert as_polygons(back)[0].exterior.shape == polys[0].exterior.shape


@pytest.mark.parametrize("char", GLYPHS)
def test_every_glyph_is_accepted(char):
    g = glyph(char, size=100)
    rings = as_rings(g)
    assert all(r.dtype == np.float64 and r.shape[1] == 2 for r in rings)
    assert len(rings) == sum(1 + len(p.interiors) for p in getattr(g, "geoms", [g]))
