"""merging, sederberg and edge-angle on shapes with holes and several pieces."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely import affinity
from shapely.geometry import MultiPolygon, Point, Polygon, box

import growmorph
from growmorph import InvalidOptionError, UnsupportedShapeError
from growmorph.baselines import EdgeAngleMorph
from growmorph.baselines.rings import StackedMorph
from growmorph.geometry import signed_area

from .holes import GLYPHS, even_odd, glyph, region_error, window

RING_METHODS = ["linear", "merging", "sederberg", "edge-angle"]


def framed_square(x=0.0, y=0.0):
    """A 10 x 10 square with a 4 x 4 square hole off its centre."""
    return box(x, y, x + 10, y + 10).difference(box(x + 2, y + 3, x + 6, y + 7))


def edge_lengths(ring):
    return np.hypot(*(np.roll(ring, -1, axis=0) - ring).T)


def assert_exact_ends(m, a, b):
    for t, ref in ((0.0, a), (1.0, b)):
        assert region_error(even_odd(m, t), ref) < 1e-9, t
        assert region_error(m.geometry(t), ref) < 1e-9, t


@pytest.mark.parametrize("method", RING_METHODS)
def test_a_framed_square_to_a_shifted_copy_translates(method):
    a, shift = framed_square(), np.array([3.0, -1.5])
    b = affinity.translate(a, *shift)
    m = growmorph.morph(a, b, method=method)
    assert len(m.rings) == 2 and [p["kind"] for p in m.meta["ring_pairs"]] == ["exterior", "hole"]
    assert_exact_ends(m, a, b)
    for t in np.linspace(0, 1, 11):
        g = m.geometry(t)
        assert g.geom_type == "Polygon" and len(g.interiors) == 1, t  # the hole stays a hole
        assert region_error(g, affinity.translate(a, *(t * shift))) < 1e-9, t
        frame = m.at(t)
        (lo0, hi0), (lo1, hi1) = m.rings
        assert signed_area(frame[lo0:hi0]) > 0 > signed_area(frame[lo1:hi1]), t


@pytest.mark.parametrize("method", RING_METHODS)
def test_two_pieces_pair_by_position(method):
    a = MultiPolygon([box(0, 0, 2, 2), box(10, 0, 13, 3)])
    b = MultiPolygon([box(10.5, 0.5, 12.5, 2.5), box(0.2, 0.2, 2.2, 2.2)])  # listed the other way
    m = growmorph.morph(a, b, method=method)
    assert [(p["source"], p["target"]) for p in m.meta["ring_pairs"]] == [(0, 1), (1, 0)]
    assert_exact_ends(m, a, b)
    mid = m.geometry(0.5)
    assert mid.geom_type == "MultiPolygon" and len(mid.geoms) == 2  # nothing flies across
    left, right = sorted(mid.geoms, key=lambda g: g.centroid.x)
    assert left.centroid.distance(Point(1.1, 1.1)) < 1e-9
    assert right.centroid.distance(Point(11.5, 1.5)) < 0.3  # squares of 3 and 2: close to halfway


@pytest.mark.parametrize("method", RING_METHODS)
def test_unpaired_holes_are_born_as_a_point(method):
    a, b = box(0, 0, 10, 10), window()
    m = growmorph.morph(a, b, method=method)
    born = [k for k, p in enumerate(m.meta["ring_pairs"]) if p["source"] is None]
    assert len(born) == 4
    assert_exact_ends(m, a, b)
    for k in born:
        lo, hi = m.rings[k]
        point = np.array(m.meta["ring_pairs"][k]["point"])
        np.testing.assert_array_equal(m.at(0.0)[lo:hi], np.broadcast_to(point, (hi - lo, 2)))
        assert Polygon(m.at(1.0)[lo:hi]).contains(Point(point))
        assert signed_area(m.at(0.5)[lo:hi]) < 0  # opening, and clockwise: a hole
    assert len(m.geometry(0.5).interiors) == 4 and m.geometry(0.0).equals(a)


@pytest.mark.parametrize("method", RING_METHODS)
def test_an_unpaired_piece_shrinks_into_a_point(method):
    a = MultiPolygon([box(0, 0, 4, 4), framed_square(20, 0)])
    b = box(0.5, 0.5, 4.5, 4.5)
    m = growmorph.morph(a, b, method=method)
    gone = [k for k, p in enumerate(m.meta["ring_pairs"]) if p["target"] is None]
    assert [m.meta["ring_pairs"][k]["kind"] for k in gone] == ["exterior", "hole"]
    points = {tuple(m.meta["ring_pairs"][k]["point"]) for k in gone}
    assert len(points) == 1  # exterior and hole into the same point, the piece's pole
    for k in gone:
        lo, hi = m.rings[k]
        assert np.ptp(m.at(1.0)[lo:hi], axis=0).max() == 0
    assert_exact_ends(m, a, b)
    assert m.geometry(0.5).geom_type == "MultiPolygon"


def test_edge_angle_keeps_its_structure_per_ring():
    a = framed_square()
    b = affinity.rotate(a, 70, origin=(4, 3))
    m = growmorph.morph(a, b, method="edge-angle")
    assert isinstance(m, StackedMorph) and len(m.parts) == 2
    assert all(isinstance(p, EdgeAngleMorph) for p in m.parts)
    assert m.rings == ((0, m.parts[0].n_vertices), (m.parts[0].n_vertices, m.n_vertices))
    assert_exact_ends(m, a, b)
    # a rotated copy: every ring keeps its edge lengths and its area all the way
    start = m.at(0.0)
    for t in np.linspace(0.1, 0.9, 5):
        frame = m.at(t)
        for lo, hi in m.rings:
            real = edge_lengths(frame[lo:hi]) > 1e-9
            np.testing.assert_allclose(np.sort(edge_lengths(frame[lo:hi])[real]),
                                       np.sort(edge_lengths(start[lo:hi])[edge_lengths(
                                           start[lo:hi]) > 1e-9]), rtol=1e-9)
            assert signed_area(frame[lo:hi]) == pytest.approx(signed_area(start[lo:hi]),
                                                              rel=1e-9)
    # and every part closes at every t
    for part in m.parts:
        lengths, angles = part.lengths_and_directions(np.linspace(0, 1, 21))
        gap = np.hypot((lengths * np.cos(angles)).sum(axis=1),
                       (lengths * np.sin(angles)).sum(axis=1))
        assert gap.max() < 1e-12 * lengths.sum(axis=1).max()


def test_edge_angle_with_merging_correspondence_and_an_unpaired_ring():
    m = growmorph.morph(glyph("o"), glyph("B"), method="edge-angle",
                        correspondence_method="merging")
    kinds = [type(p).__name__ for p in m.parts]
    assert kinds.count("EdgeAngleMorph") == 2 and kinds.count("PathMorph") == 1
    assert m.meta["correspondence"] == "merging"
    assert all(p["parametrisation"] == "arc" for p in m.meta["ring_pairs"]
               if p["source"] is not None and p["target"] is not None)
    assert_exact_ends(m, glyph("o"), glyph("B"))


def test_sederberg_work_is_the_sum_over_pairs():
    m = growmorph.morph(glyph("B"), glyph("8"), method="sederberg")
    works = [p["work"] for p in m.meta["ring_pairs"] if "work" in p]
    assert len(works) == 3 and all(w > 0 for w in works)
    assert m.meta["work"] == pytest.approx(sum(works))


def test_merging_by_angle_refuses_a_hole_that_is_not_star_shaped():
    u_hole = [(2, 2), (8, 2), (8, 8), (6, 8), (6, 4), (4, 4), (4, 8), (2, 8)]
    a = Polygon(box(0, 0, 10, 10).exterior.coords, [u_hole])
    b = affinity.translate(a, 1, 1)
    with pytest.raises(UnsupportedShapeError,
                       match=r"source piece 0 hole 0 with target piece 0 hole 0: .*"
                             r"not star-shaped.*use parametrisation='arc'"):
        growmorph.morph(a, b, method="merging", parametrisation="angle")
    with pytest.raises(UnsupportedShapeError, match="not star-shaped"):
        growmorph.morph(a, b, method="edge-angle", correspondence_method="merging",
                        parametrisation="angle")
    m = growmorph.morph(a, b, method="merging", parametrisation="arc")
    assert_exact_ends(m, a, b)


@pytest.mark.parametrize("method", ["merging", "sederberg", "edge-angle"])
def test_options_are_checked_for_shapes_with_holes(method):
    with pytest.raises(InvalidOptionError):
        growmorph.morph(glyph("o"), glyph("B"), method=method, nonsense=1)


# ---------------------------------------------------------------- properties

@st.composite
def shapes_with_holes(draw):
    """A star-shaped exterior with 0-3 round holes inside it and apart, or a glyph."""
    if draw(st.booleans()):
        return glyph(draw(st.sampled_from(GLYPHS)), size=draw(st.floats(5, 20)),
                     x=draw(st.floats(-4, 4)), y=draw(st.floats(-4, 4)))
    n = draw(st.integers(5, 14))
    radii = np.array(draw(st.lists(st.floats(4.0, 8.0), min_size=n, max_size=n)))
    ang = np.arange(n) * 2 * np.pi / n + draw(st.floats(0, 1))
    cx, cy = draw(st.floats(-3, 3)), draw(st.floats(-3, 3))
    shell = Polygon(np.column_stack([cx + radii * np.cos(ang), cy + radii * np.sin(ang)]))
    holes = []
    for _ in range(draw(st.integers(0, 3))):
        r = draw(st.floats(0.3, 1.0))
        centre = Point(cx + draw(st.floats(-3.5, 3.5)), cy + draw(st.floats(-3.5, 3.5)))
        disc = centre.buffer(r, quad_segs=draw(st.integers(2, 6)))
        if shell.buffer(-0.1).contains(disc) and all(h.distance(disc) > 0.1 for h in holes):
            holes.append(disc)
    out = shell
    for h in holes:
        out = out.difference(h)
    return out


@pytest.mark.parametrize("method", ["merging", "sederberg", "edge-angle"])
@settings(max_examples=20, deadline=None)
@given(a=shapes_with_holes(), b=shapes_with_holes())
def test_any_pair_of_shapes_has_exact_ends(method, a, b):
    m = growmorph.morph(a, b, method=method)
    assert region_error(even_odd(m, 0.0), a) < 1e-9
    assert region_error(even_odd(m, 1.0), b) < 1e-9
    frames = m.frames(3)
    assert frames.shape == (3, m.n_vertices, 2) and m.rings[-1][1] == m.n_vertices
    kinds = [p["kind"] for p in m.meta["ring_pairs"]] if len(m.rings) > 1 else ["exterior"]
    for t in (0.0, 1.0):  # at the ends every ring present has the orientation of its kind
        frame = m.at(t)
        for kind, (lo, hi) in zip(kinds, m.rings):
            area = signed_area(frame[lo:hi])
            assert area >= 0 if kind == "exterior" else area <= 0, (t, kind)


# ---------------------------------------------------------------- sampled validity

def test_a_ring_laid_flat_is_absent_not_a_crossing():
    from growmorph.baselines.rings import collapsed, first_invalid_time
    from growmorph.morphs import PathMorph
    from growmorph.paths import VertexPaths

    assert collapsed([[1, 1]] * 4) and collapsed([[0, 0], [1, 1], [2, 2], [1, 1]])
    assert collapsed([[0, 0], [1, 1e-15], [2, 0], [1, -1e-15]])  # rounding of a flat ring
    assert not collapsed(1e-6 * np.array([[0, 0], [1, 0], [1, 1], [0, 1]]))  # small but real
    # a hole that opens from a segment (back and forth) inside a fixed square
    ext = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)
    flat = np.array([[1, 2], [2, 2], [3, 2], [2, 2]], float)
    hole = np.array([[1, 2], [2, 1], [3, 2], [2, 3]], float)
    start, end = np.vstack([ext, flat]), np.vstack([ext, hole])
    paths = VertexPaths(np.tile([0.0, 1.0], (8, 1)), np.stack([start, end], axis=1))
    m = PathMorph(start, end, paths, "linear", rings=[(0, 4), (4, 8)])
    assert first_invalid_time(m) is None
    # the same hole opening across the exterior's edge is caught
    wide = hole * [2.0, 1.0] - [1.0, 0.0]
    paths = VertexPaths(np.tile([0.0, 1.0], (8, 1)),
                        np.stack([start, np.vstack([ext, wide])], axis=1))
    m = PathMorph(start, end, paths, "linear", rings=[(0, 4), (4, 8)])
    assert first_invalid_time(m, 101) == pytest.approx(0.5, abs=0.011)  # x = 0 reached at t = 1/2


def test_sederberg_refuses_rings_whose_tables_do_not_fit(monkeypatch):
    from growmorph.baselines import _sederberg

    a, b = glyph("o"), glyph("B")
    growmorph.morph(a, b, method="sederberg")  # fits as it is
    monkeypatch.setattr(_sederberg, "MAX_TABLE_BYTES", 1e5)
    with pytest.raises(UnsupportedShapeError,
                       match=r"^source piece 0 with target piece 0: rings of \d+ and \d+ "
                             r"vertices need .* GB .*use method='merging' or 'linear'"):
        growmorph.morph(a, b, method="sederberg")
    with pytest.raises(UnsupportedShapeError, match="least-work tables"):
        growmorph.morph(a, b, method="edge-angle")
