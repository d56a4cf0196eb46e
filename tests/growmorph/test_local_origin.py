"""Shapes far from the origin are morphed near it and translated back exactly
(:mod:`growmorph._local_origin`, used by :func:`growmorph.morph`)."""

import pickle
from fractions import Fraction

import numpy as np
import pytest
import shapely
from hypothesis import example, given, settings
from hypothesis import strategies as st
from shapely import affinity
from shapely.geometry import MultiPolygon, Polygon

import growmorph
from growmorph._local_origin import common_offset, local_core, to_local, to_world
from growmorph.errors import InvalidShapeError
from growmorph.geometry import as_ring
from growmorph.shapes import as_polygons, stack_rings

from ..conftest import circle, square, star

EVERY_METHOD = sorted(growmorph.METHODS)


def grid(ring, bits=20):
    """``ring`` rounded to multiples of ``2**-bits``: plus an offset below ``2**32`` it
    stays exact, so a shape and its translated copy are the same shape."""
    return np.round(np.asarray(ring, dtype=np.float64) * 2.0 ** bits) / 2.0 ** bits


def pair():
    return grid(star(12, 0.5, 1.0)), grid(circle(32, 0.8, 0.3, 0.1))


def holed():
    """A disc with a hole, and two discs: rings paired, and a piece without a partner."""
    a = Polygon(grid(circle(40, 1.5)), [grid(circle(12, 0.4))[::-1]])
    b = MultiPolygon([Polygon(grid(circle(30, 1.0, 0.2))), Polygon(grid(circle(10, 0.3, 3.0)))])
    return a, b


def assert_within_ulp(got, want, off):
    """Frames ``got`` within two ulps of the offset (per axis) of ``want``: one for the
    world knots, one for the interpolation between them."""
    gap = np.abs(got - want).reshape(-1, 2).max(axis=0)
    ulp = np.spacing(np.abs(np.asarray(off, dtype=np.float64)))
    assert np.all(gap <= 2 * ulp), (gap, ulp)


def moved(shape, off):
    if isinstance(shape, shapely.Geometry):
        return affinity.translate(shape, *off)
    return np.asarray(shape) + off


# ------------------------------------------------------------------ the offset

def test_shapes_near_the_origin_get_no_offset():
    assert common_offset(square(), square(1, 1)) is None
    # size 2 sqrt 2, q = 4: a centre at 15 < 4 q stays where it is
    assert common_offset(square(14, 14), square(14, 14)) is None
    # a glyph of size 100 a little off the origin
    assert common_offset(grid(star(12, 50, 100, 120, -300)), grid(circle(32, 80, 130))) is None


@pytest.mark.parametrize(("x", "y", "want"), [
    (1000.0, 0.0, (1000.0, 0.0)),          # centre 1001: 1001 / 4 = 250.25 -> 250 q
    (-1e6, 5.0, (-1e6, 0.0)),              # y centre 6 < 4 q: no offset there
    (1e6 + 3.0, 1e6 - 9.0, (1e6 + 4.0, 1e6 - 8.0)),  # rounded to multiples of q
    (15.0, 0.0, (16.0, 0.0)),              # centre 16 = 4 q exactly: moved
])
def test_far_shapes_get_a_multiple_of_q(x, y, want):
    """A square of side 2 with its corner at (x, y): size 2 sqrt 2, q = 4."""
    c = common_offset(square(x, y), square(x, y))
    assert c.tolist() == list(want)
    assert np.all(c / 4.0 == np.round(c / 4.0))


def test_the_offset_is_a_multiple_of_the_power_of_two_above_the_size():
    a, b = square(3e5, -7e8, s=100.0), square(3e5 + 30, -7e8 + 20, s=100.0)
    c = common_offset(a, b)
    # size: the common box is 130 x 120, diagonal 176.9; q = 256
    assert np.all(c / 256 == np.round(c / 256))
    assert np.all(np.abs(c - [3e5 + 65, -7e8 + 60]) <= 128)
    c_half = common_offset(a, square(3e5, -7e8, s=60.0))  # size 141.4: q = 256 still
    assert np.all(c_half / 256 == np.round(c_half / 256))
    c_small = common_offset(square(3e5, -7e8, s=10.0), square(3e5, -7e8, s=10.0))  # q = 16
    assert c_small.tolist() == [3e5, -7e8]


@pytest.mark.parametrize("shape", [
    "not a shape", [[1e9, 0, 0], [1e9, 1, 0], [1e9 + 1, 1, 0]],
    [[np.nan, 1e9], [1e9, 1e9], [1e9 + 1, 1e9]], Polygon(), shapely.Point(1e9, 1e9),
    Polygon([(1e9, 0, 1), (1e9 + 1, 0, 1), (1e9, 1, 1)]),
])
def test_unreadable_shapes_get_no_offset(shape):
    """The method then sees them as they are, and says what is wrong."""
    far = square(1e9, 1e9)
    assert common_offset(shape, far) is None and common_offset(far, shape) is None


def test_polygons_are_read_with_their_holes_and_pieces():
    a, b = holed()
    c = common_offset(moved(a, (2.0 ** 30, -(2.0 ** 22))), moved(b, (2.0 ** 30, -(2.0 ** 22))))
    assert c.tolist() == [2.0 ** 30, -(2.0 ** 22)]


coordinate = st.floats(-1.0, 1.0, allow_nan=False)


@settings(max_examples=300, deadline=None)
@given(st.lists(st.tuples(coordinate, coordinate), min_size=3, max_size=12),
       st.floats(1e-6, 1e6), st.floats(-1e300, 1e300), st.floats(-1e300, 1e300))
@example([(0.0, 0.0), (0.0, 0.0), (1.6056044645359118e-118, 0.0)], 1.0, 0.0, 3.56440673251734e190)
def test_translating_to_the_local_origin_is_exact(unit, size, x0, y0):
    """Every input coordinate minus ``c`` is the exact difference, and adding ``c``
    back gives the coordinate bit for bit (Sterbenz's lemma)."""
    pts = np.array(unit) * size + [x0, y0]
    if not np.isfinite(pts).all():
        return
    c = common_offset(pts, pts[::-1])
    if c is None:
        return
    local = to_local(pts, c)
    for x, lx, cx in zip(pts.ravel(), local.ravel(), np.tile(c, len(pts))):
        assert Fraction(float(lx)) == Fraction(float(x)) - Fraction(float(cx))
    assert np.array_equal(local + c, pts)
    span = float(np.hypot(*np.ptp(pts, axis=0)))
    # near the origin now: within q < 2 size where moved, within 4.5 q where not
    assert np.abs(local[:, c != 0]).max() <= 2 * span
    assert np.abs(local).max() <= 9 * span


def test_a_shape_far_smaller_than_its_distance_from_the_origin_gets_no_offset():
    # size 1.6e-118 at 3.6e190: the offset in units of the size overflows (found by
    # the property test above); such a ring is below its coordinates' rounding anyway
    pts = np.array([[0.0, 3.56440673251734e190], [0.0, 3.56440673251734e190],
                    [1.6056044645359118e-118, 3.56440673251734e190]])
    assert common_offset(pts, pts[::-1]) is None


def test_to_local_leaves_the_inputs_alone():
    a = square(1e7, 1e7)
    keep = a.copy()
    c = common_offset(a, a)
    local = to_local(a, c)
    local[0] = 0.0
    assert np.array_equal(a, keep)
    poly = Polygon(a, [square(1e7 + 0.5, 1e7 + 0.5, 1.0)[::-1]])
    out = to_local(poly, c)
    assert len(out.interiors) == 1 and np.array_equal(
        shapely.get_coordinates(out) + c, shapely.get_coordinates(poly))


def test_the_core_point_is_translated_and_indices_are_not():
    c = np.array([1024.0, -2048.0])
    assert local_core((1025.5, -2047), c) == (1.5, 1.0)
    assert local_core(1, c) == 1 and local_core(None, c) is None
    assert local_core("largest", c) == "largest"  # not a point: the method refuses it


# ------------------------------------------------------------------ the morph

def test_pairs_near_the_origin_are_morphed_untouched():
    a, b = star(12, 0.5, 1.0), circle(32, 0.8, 0.3, 0.1)
    for method in ("geodesic", "linear"):
        m = growmorph.morph(a, b, method=method)
        direct = growmorph.METHODS[method](a, b, method=method)
        assert np.array_equal(m.paths.points, direct.paths.points)
        assert np.array_equal(m.paths.times, direct.paths.times)


@pytest.mark.parametrize(("method", "kind"), [
    (method, kind) for method in EVERY_METHOD for kind in ("ring", "holes")
    if (method, kind) != ("arap", "holes")])  # arap takes simple polygons only
def test_far_morphs_are_the_origin_morphs_translated(method, kind):
    """The offset is ``c`` itself and the shapes sit on a grid: the local shapes are the
    origin's exactly, so the far morph is the origin morph plus ``c``, rounded once."""
    a, b = pair() if kind == "ring" else holed()
    off = np.array([2.0 ** 30, -3 * 2.0 ** 22])
    m0 = growmorph.morph(a, b, method=method)
    m = growmorph.morph(moved(a, off), moved(b, off), method=method)
    assert type(m) is type(m0) and m.method == m0.method and m.rings == m0.rings
    ts = np.linspace(0.0, 1.0, 11)
    assert_within_ulp(m.frames(ts), m0.frames(ts) + off, off)
    assert np.array_equal(m.source, m0.source + off) and np.array_equal(m.target, m0.target + off)
    assert sorted(m.meta) == sorted(m0.meta) or method == "auto"
    # the input vertices come back bit for bit in the end frames
    for t, shape in ((0.0, m.source), (1.0, m.target)):
        frame = {tuple(p) for p in m.at(t).tolist()}
        assert {tuple(p) for p in shape.tolist()} <= frame


def test_every_method_is_translated_back_not_redone():
    """No morph of any method holds what the translation back does not know (else it
    would be computed again where the shapes are, at twice the cost)."""
    off = np.array([2.0 ** 24, 2.0 ** 24])
    for a, b in (pair(), holed()):
        a, b = moved(a, off), moved(b, off)
        c = common_offset(a, b)
        for method, fn in growmorph.METHODS.items():
            if method == "arap" and isinstance(a, Polygon):
                continue
            local = fn(to_local(a, c), to_local(b, c), method=method)
            assert to_world(local, c) is not None, method


def test_an_unknown_attribute_is_not_translated_half():
    a, b = pair()
    local = growmorph.morph(a, b, method="linear")
    local.anchor = np.array([0.0, 0.0])  # a position to_world knows nothing about
    assert to_world(local, np.array([1024.0, 0.0])) is None
    local = growmorph.morph(a, b, method="linear")
    local.meta["pivot"] = (0.0, 0.0)
    assert to_world(local, np.array([1024.0, 0.0])) is None


def test_the_meta_is_in_world_coordinates():
    a, b = pair()
    off = np.array([2.0 ** 31, 2.0 ** 20])  # the grid of 2**-20 stays exact up to 2**32
    m0 = growmorph.morph(a, b, method="geodesic")
    m = growmorph.morph(a + off, b + off, method="geodesic")
    d0, d = m0.meta["decomposition"], m.meta["decomposition"]
    np.testing.assert_array_equal(d.core, d0.core + off)
    np.testing.assert_array_equal(d.source, d0.source + off)
    for p, p0 in zip(d.parts, d0.parts, strict=True):
        np.testing.assert_array_equal(p.c0, p0.c0 + off)
        np.testing.assert_array_equal(p.c1, p0.c1 + off)
        assert p.area == p0.area and p.span == p0.span
    assert m.meta["part_methods"] == m0.meta["part_methods"]


def test_the_meta_of_several_rings_is_in_world_coordinates():
    a, b = holed()
    off = (2.0 ** 30, 2.0 ** 30)
    for method in ("geodesic", "linear", "edge-angle"):
        m0 = growmorph.morph(a, b, method=method)
        m = growmorph.morph(moved(a, off), moved(b, off), method=method)
        if method == "geodesic":
            for plan, plan0 in zip(m.meta["ring_plan"], m0.meta["ring_plan"], strict=True):
                assert (plan.point is None) == (plan0.point is None)
                if plan.point is not None:
                    assert np.allclose(plan.point, np.add(plan0.point, off), rtol=0, atol=1e-6)
                if plan0.morph is not None:
                    np.testing.assert_array_equal(plan.morph.source, plan0.morph.source + off)
                    np.testing.assert_array_equal(plan.morph.meta["decomposition"].core,
                                                  plan0.morph.meta["decomposition"].core + off)
        else:
            for about, about0 in zip(m.meta["ring_pairs"], m0.meta["ring_pairs"], strict=True):
                if about0["point"] is not None:
                    assert np.allclose(about["point"], np.add(about0["point"], off), atol=1e-6)
        assert m.meta["source_rings"] == m0.meta["source_rings"]
        rings = [r for p in as_polygons(moved(a, off)) for r in (p.exterior, *p.holes)]
        src, _ = stack_rings(rings)
        np.testing.assert_array_equal(m.source, src)


def test_arap_mesh_and_triangulation_are_in_world_coordinates():
    a, b = pair()
    off = np.array([-(2.0 ** 31), 2.0 ** 26])
    m0 = growmorph.morph(a, b, method="arap")
    m = growmorph.morph(a + off, b + off, method="arap")
    tri, tri0 = m.meta["triangulation"], m0.meta["triangulation"]
    np.testing.assert_array_equal(tri.source_points, tri0.source_points + off)
    np.testing.assert_array_equal(m.mesh_frames([0.0, 1.0])[1], tri.target_points)
    mid = m.mesh_frames([0.5])[0] - off
    assert np.abs(mid - m0.mesh_frames([0.5])[0]).max() <= 2 * np.spacing(2.0 ** 31)
    np.testing.assert_array_equal(m.meta["faces"], m0.meta["faces"])


def test_the_caller_core_point_picks_the_core_far_away():
    """A U and a bar across its arms overlap in two pieces of equal area: the point
    picks one, in the caller's coordinates, and ``meta["options"]`` gives it back."""
    u = np.array([[0, 0], [3, 0], [3, 3], [2, 3], [2, 1], [1, 1], [1, 3], [0, 3]], float)
    bar = np.array([[-1, 2], [4, 2], [4, 2.5], [-1, 2.5]], float)
    off = np.array([2.0 ** 25, 2.0 ** 25])
    cores = []
    for point in ((0.5, 2.25), (2.5, 2.25)):
        m0 = growmorph.morph(u, bar, method="perimeter", core=point)
        world = tuple(np.add(point, off).tolist())
        m = growmorph.morph(u + off, bar + off, method="perimeter", core=world)
        assert m.meta["options"]["core"] == world
        np.testing.assert_array_equal(m.meta["decomposition"].core,
                                      m0.meta["decomposition"].core + off)
        cores.append(m.meta["decomposition"].core)
    assert cores[0][:, 0].max() < cores[1][:, 0].min()  # two different pieces


def test_errors_name_the_caller_coordinates():
    """A refused shape is refused where it is: the message has its coordinates."""
    bow = np.array([[0, 0], [2, 2], [2, 0], [0, 2]], float) + 1e7
    with pytest.raises(InvalidShapeError, match="10000001"):
        growmorph.morph(bow, square(1e7, 1e7), method="geodesic")


def test_the_lazy_certificate_is_the_world_morph_s():
    a, b = pair()
    m = growmorph.morph(a + [1e6, -1e6], b + [1e6, -1e6], method="geodesic")
    assert "certified" not in dict(m.meta)  # not computed yet
    v = growmorph.validity(m)
    assert m.meta["certified"] is v.certified is True and m.meta["validity"] == v
    again = pickle.loads(pickle.dumps(m))
    assert again.meta["certified"] is True
    np.testing.assert_array_equal(again.frames(5), m.frames(5))


def test_an_uncertified_certificate_is_computed_again_in_world_coordinates():
    """``auto``'s certificate of a local morph that is not certified names local points
    (GEOS's reasons); it is dropped and computed on the world morph when asked for."""
    square_a, square_b = square(0, 0, 2), square(1, 1, 2)
    local = growmorph.morph(square_a, square_b, method="perimeter")
    local.meta.update(certified=False, first_invalid_t=0.5, validity="local")
    world = to_world(local, np.array([1024.0, 0.0]))
    assert "validity" not in dict(world.meta)
    assert world.meta["validity"] == growmorph.validity(world)
    local.meta.update(certified=True, first_invalid_t=None, validity="kept")
    assert to_world(local, np.array([1024.0, 0.0])).meta["validity"] == "kept"


# ------------------------------------------------------------------ the bug

@pytest.mark.parametrize("method", ["geodesic", "auto"])
@pytest.mark.parametrize("off", [(1e3, 1e3), (1e4, 1e4), (1e6, 1e6), (1e7, 1e7), (1e8, 1e8),
                                 (-1e3, -1e3), (-1e7, -1e7), (-1e8, -1e8), (1e8, -3e3),
                                 (0.0, 1e7), (-5e5, 2e8)])
def test_the_star_and_circle_are_certified_far_away(method, off):
    """The morph that lost its certificate at 1e3 (geodesic) and 1e7 (auto)."""
    a, b = star(12, 0.5, 1.0), circle(32, 0.8, 0.3, 0.1)
    assert growmorph.validity(growmorph.morph(a, b, method=method)).certified
    m = growmorph.morph(a + off, b + off, method=method)
    assert growmorph.validity(m).certified
    assert np.array_equal(m.source, as_ring(a + off)) and np.array_equal(m.target, as_ring(b + off))


def test_a_polygon_with_a_hole_far_away():
    a, b = holed()
    m0 = growmorph.morph(a, b, method="auto")
    assert m0.meta["certified"]
    for off in ((1e5, -1e5), (2.0 ** 18, -(2.0 ** 18)), (-3e5, 0.0)):
        m = growmorph.morph(moved(a, off), moved(b, off), method="auto")
        assert m.meta["certified"] and growmorph.validity(m).certified
        for t, shape in ((0.0, moved(a, off)), (1.0, moved(b, off))):
            assert m.geometry(t).symmetric_difference(shape).area <= 1e-9 * shape.area


@st.composite
def star_pairs(draw):
    """Two star-shaped rings about nearby centres on a grid, of size about 2 to 4."""
    def ring(n):
        radii = np.array(draw(st.lists(st.floats(0.6, 1.6), min_size=n, max_size=n)))
        angles = np.linspace(0, 2 * np.pi, n, endpoint=False)
        return np.column_stack([radii * np.cos(angles), radii * np.sin(angles)])

    a = ring(draw(st.integers(5, 14)))
    shift = np.array(draw(st.tuples(st.floats(-0.5, 0.5), st.floats(-0.5, 0.5))))
    return grid(a), grid(ring(draw(st.integers(5, 14))) + shift)


@settings(max_examples=40, deadline=None)
@given(star_pairs(), st.integers(-(2 ** 10), 2 ** 10), st.integers(-(2 ** 10), 2 ** 10),
       st.integers(6, 20))
def test_far_star_pairs_morph_as_at_the_origin(shapes, kx, ky, bits):
    """Offsets ``k * 2**bits`` (up to 2**30, 3e8 times the size): multiples of 64, a
    multiple of q (<= 8 here), and at least 4 q unless 0, so the offset is ``c`` and the
    local shapes are the origin's exactly. The frames are the origin's plus the offset to
    an ulp of it, and the certificate the same as at the origin where the offset is
    within 1e5 sizes (past that the certificate's own tolerances, relative to the size,
    are finer than the coordinates' rounding: see ``test_certificate_far_away``)."""
    a, b = shapes
    off = np.array([kx, ky], dtype=np.float64) * 2.0 ** bits
    m0 = growmorph.morph(a, b, method="auto")
    m = growmorph.morph(a + off, b + off, method="auto")
    ts = np.linspace(0.0, 1.0, 9)
    assert_within_ulp(m.frames(ts), m0.frames(ts) + off, off)
    assert np.array_equal(m.source, m0.source + off)
    if np.abs(off).max() <= 1e5 * 4:
        assert growmorph.validity(m).certified == growmorph.validity(m0).certified
        assert m.meta["certified"] == m0.meta["certified"]


@settings(max_examples=40, deadline=None)
@given(star_pairs(), st.floats(-1e9, 1e9), st.floats(-1e9, 1e9))
def test_any_offset_morphs_as_its_local_shapes(shapes, ox, oy):
    """Any offset: the shapes the user gives (rounded by the offset) are morphed as their
    local copies are, the frames those plus ``c`` to an ulp, the input vertices exact."""
    a, b = shapes[0] + [ox, oy], shapes[1] + [ox, oy]
    m = growmorph.morph(a, b, method="auto")
    c = common_offset(a, b)
    if c is None:
        return
    local = growmorph.morph(to_local(a, c), to_local(b, c), method="auto")
    ts = np.linspace(0.0, 1.0, 9)
    assert_within_ulp(m.frames(ts), local.frames(ts) + c, c)
    assert np.array_equal(m.source, local.source + c)
    assert {tuple(p) for p in m.source.tolist()} <= {tuple(p) for p in m.at(0.0).tolist()}
    if max(abs(ox), abs(oy)) <= 1e5 * 4:
        assert growmorph.validity(m).certified == growmorph.validity(local).certified


def test_certificate_far_away():
    """3e8 sizes from the origin the morph is the origin's to an ulp (above), and its
    certificate from ``auto`` (of the local morph, kept) says so; so does the certificate
    computed on the world morph, whose endpoint test allows a few ulps of the coordinates
    (vertices the morph adds on input edges round off them by an ulp of 2**30)."""
    a, b = holed()
    off = (2.0 ** 30, 2.0 ** 30)
    m = growmorph.morph(moved(a, off), moved(b, off), method="auto")
    assert m.meta["certified"]
    assert growmorph.validity(m).certified
