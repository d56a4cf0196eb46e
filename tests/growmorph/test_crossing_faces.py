"""The direct overlay of two crossing rings (:mod:`growmorph._crossing_faces`) against GEOS,
exact rationals and known answers; and the cases it must leave to GEOS."""

from fractions import Fraction

import numpy as np
import pytest
import shapely
from hypothesis import example, given, settings
from hypothesis import strategies as st

from growmorph._crossing_faces import crossing_faces_compiled as crossing_faces
from growmorph._crossing_faces import crossing_point_compiled as crossing_point
from growmorph._crossing_faces import orientation_compiled as orientation
from growmorph.arrangement import _geos_arrangement, arrange
from growmorph.geometry import as_ring

from ..conftest import square, star

MANY = 10**9


def faces(ok_and_faces):
    """The faces as comparable rows: the cycle's points from its smallest, in a, in b, area
    (the areas agree with GEOS's to rounding: compare them with :func:`same_faces`)."""
    ok, coords, sizes, area, in_a, in_b = ok_and_faces
    assert ok
    rows, at = [], 0
    for k, size in enumerate(sizes):
        cycle = [tuple(p) for p in coords[at:at + size - 1]]
        at += size
        first = cycle.index(min(cycle))
        rows.append((tuple(cycle[first:] + cycle[:first]), bool(in_a[k]), bool(in_b[k]),
                     float(area[k])))
    return sorted(rows)


def same_faces(mine, theirs):
    assert [r[:3] for r in mine] == [r[:3] for r in theirs]
    # each area to rounding of the whole's (GEOS sums from another first vertex)
    areas, want = np.array([r[3] for r in mine]), np.array([r[3] for r in theirs])
    np.testing.assert_allclose(areas, want, rtol=1e-9, atol=1e-13 * want.sum())
    return True


def geos_faces(a, b):
    arr = _geos_arrangement(a, b)
    rows = []
    for f in range(len(arr.area)):
        cycle = [tuple(arr.points[v]) for v in arr.shells[f]]
        first = cycle.index(min(cycle))
        rows.append((tuple(cycle[first:] + cycle[:first]), bool(arr.in_a[f]), bool(arr.in_b[f]),
                     float(arr.area[f])))
    return sorted(rows)


def test_two_offset_squares_make_a_core_and_two_parts():
    a, b = as_ring(square(0, 0, 2)), as_ring(square(1, 1, 2))
    got = faces(crossing_faces(a, b, MANY))
    assert sorted((area, in_a, in_b) for _, in_a, in_b, area in got) == [
        (1.0, True, True), (3.0, False, True), (3.0, True, False)]
    points = {p for cycle, *_ in got for p in cycle}
    assert {(2.0, 1.0), (1.0, 2.0)} <= points and len(points) == 10
    assert same_faces(got, geos_faces(a, b))


@pytest.mark.parametrize("b, why", [
    (square(2, 0, 2), "a shared edge"),
    (square(2, 2, 2), "a shared vertex"),
    ([[1, 1], [3, 0], [3, 3]], "an edge through the other's vertex (2, 2)"),
    ([[2, 1], [4, 0], [4, 3]], "a vertex on the other's edge"),
    (square(0.5, 0.5, 1), "nested, no crossing"),
    (square(5, 5, 1), "apart"),
])
def test_what_is_not_in_general_position_is_left_to_geos(b, why):
    a, b = as_ring(square(0, 0, 2)), as_ring(b)
    assert not crossing_faces(a, b, MANY)[0], why
    assert arrange(a, b).area.tolist() == _geos_arrangement(a, b).area.tolist()  # GEOS's, then


def test_more_edge_pairs_than_allowed_are_left_to_geos():
    a, b = as_ring(square(0, 0, 2)), as_ring(square(1, 1, 2))
    assert crossing_faces(a, b, 16)[0] and not crossing_faces(a, b, 15)[0]


def test_crossings_closer_than_the_margin_along_an_edge_are_left_to_geos():
    a = as_ring(square(0, 0, 2))
    # a thin notch of b crosses a's top edge twice, 1e-12 apart
    b = as_ring([[1, 1], [1.0, 3], [1.0 + 1e-12, 3], [1.0 + 1e-12, 1.5], [3, 1.5], [3, 1]])
    assert not crossing_faces(a, b, MANY)[0]


@settings(max_examples=150, deadline=None)
@given(st.integers(5, 14), st.integers(5, 14), st.floats(0.0, 6.3), st.floats(-0.6, 0.6),
       st.floats(-0.6, 0.6), st.floats(0.3, 0.8))
def test_the_faces_are_geos_faces_wherever_it_takes_the_pair(na, nb, phase, dx, dy, inner):
    a = as_ring(star(na, 0.5, 1.0))
    b = as_ring(star(nb, inner, 1.1, x=dx, y=dy, phase=phase))
    got = crossing_faces(a, b, MANY)
    if got[0]:
        assert same_faces(faces(got), geos_faces(a, b))


FLOAT = st.floats(-100, 100, allow_nan=False, allow_infinity=False)


@settings(max_examples=300, deadline=None)
@given(st.lists(FLOAT, min_size=6, max_size=6))
def test_a_certain_orientation_has_the_exact_sign(c):
    sign, _ = orientation(*c)
    ax, ay, bx, by, cx, cy = map(Fraction, c)
    exact = (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)
    assert sign == 0 or sign == (1 if exact > 0 else -1)


@settings(max_examples=300, deadline=None)
@given(st.lists(FLOAT, min_size=8, max_size=8))
def test_the_crossing_point_is_the_exact_one_to_within_two_ulps(c):
    p1x, p1y, p2x, p2y, q1x, q1y, q2x, q2y = map(Fraction, c)
    d = (p2x - p1x) * (q2y - q1y) - (p2y - p1y) * (q2x - q1x)
    size = max(abs(v) for v in c)
    if abs(d) < Fraction(1, 10**3) * Fraction(size) ** 2 or size == 0:
        return  # near parallel: the crossing is far out or ill-conditioned
    t = ((q1x - p1x) * (q2y - q1y) - (q1y - p1y) * (q2x - q1x)) / d
    want = (p1x + t * (p2x - p1x), p1y + t * (p2y - p1y))
    got = crossing_point(*c)
    for g, w in zip(got, want):
        assert abs(Fraction(g) - w) <= 2 * np.spacing(abs(float(w)) + size)


def test_the_direct_arrangement_gives_geos_points_and_faces_on_real_outlines(dev_pairs):
    # glyph pairs of matplotlib's fonts, superimposed at their centroids
    taken = 0
    for pair in dev_pairs:
        a, b = as_ring(pair["source"]), as_ring(pair["target"])
        got = crossing_faces(a, b, MANY)
        if not got[0]:
            continue
        taken += 1
        noded = shapely.get_coordinates(shapely.node(shapely.multilinestrings(
            [shapely.linearrings(a), shapely.linearrings(b)])))
        assert {tuple(p) for p in got[1]} == {tuple(p) for p in noded}, pair["name"]
        assert same_faces(faces(got), geos_faces(a, b)), pair["name"]
    assert taken >= len(dev_pairs) // 2


# points found where the floating-point orientation of c against a -> b has the wrong sign
WRONG_SIGN = [(-31.608486234474586, -5.199978485268474, 0.8274202666275065, 0),
              (-31.766279195089243, 27.795774164493636, 0.2661559280453243, 0),
              (-31.50784725725425, -5.965225465693393, 0.05497907220557196, 0)]


@settings(max_examples=300, deadline=None)
@given(st.floats(-50, 50), st.floats(-50, 50), st.floats(0.01, 0.99), st.integers(-1, 1))
@example(*WRONG_SIGN[0])
@example(*WRONG_SIGN[1])
@example(*WRONG_SIGN[2])
def test_nearly_collinear_points_get_no_sign_or_the_exact_one(bx, by, t, nudge):
    # c on the line a -> b but for its rounding (and an ulp more or less): where
    # the floating-point value has the wrong sign, orientation must say it cannot tell
    ax, ay = 0.5, 0.25
    cx, cy = ax + t * (bx - ax), ay + t * (by - ay)
    cy = float(np.nextafter(cy, np.inf * nudge)) if nudge else cy
    sign, _ = orientation(ax, ay, bx, by, cx, cy)
    a, b, c = (tuple(map(Fraction, p)) for p in ((ax, ay), (bx, by), (cx, cy)))
    exact = (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0])
    assert sign == 0 or sign == (1 if exact > 0 else -1)


def test_small_faces_far_from_the_origin_keep_their_area():
    # squares of side 1e-3, a thousand units out: summed from the first vertex,
    # the areas keep their digits
    a = as_ring(square(1000.0, 1000.0, 1e-3))
    b = as_ring(square(1000.0 + 5e-4, 1000.0 + 5e-4, 1e-3))
    ok, coords, sizes, area, in_a, in_b = crossing_faces(a, b, MANY)
    assert ok
    np.testing.assert_allclose(sorted(area), [0.25e-6, 0.75e-6, 0.75e-6], rtol=1e-9)
