"""The linear baseline on shapes with several rings, and the ring pairing behind it."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from shapely.geometry import MultiPolygon, Point, Polygon, box
from shapely.ops import polylabel

import growmorph
from growmorph import InvalidOptionError
from growmorph.baselines import linear
from growmorph.baselines.rings import assign, pair_rings
from growmorph.geometry import signed_area
from growmorph.shapes import as_polygons

from ...conftest import star
from .holes import GLYPHS, even_odd, glyph, region_error, ring, window


def _one_ring_linear(a, b):
    """The linear baseline as it was before shapes had several rings (the reference)."""
    from growmorph.baselines._common import best_shift
    from growmorph.geometry import as_ring, subdivide_to

    a, b = as_ring(a), as_ring(b)
    n = max(len(a), len(b))
    p, q = subdivide_to(a, n), subdivide_to(b, n)
    q = np.roll(q, -best_shift(p, q), axis=0)
    return lambda t: p + t * (q - p)


@pytest.mark.parametrize("kind", ["array", "Polygon", "MultiPolygon of one"])
def test_simple_shapes_give_exactly_the_one_ring_morph(kind):
    a, b = star(6, 0.5, 1.0), star(9, 0.7, 1.3, 0.1)
    wrap = {"array": lambda r: r, "Polygon": Polygon,
            "MultiPolygon of one": lambda r: MultiPolygon([Polygon(r)])}[kind]
    m = linear(wrap(a), wrap(b))
    ref = _one_ring_linear(Polygon(a) if kind != "array" else a,
                           Polygon(b) if kind != "array" else b)
    for t in np.linspace(0, 1, 9):
        np.testing.assert_allclose(m.at(t), ref(t), rtol=0, atol=1e-15)
    assert m.rings == ((0, m.n_vertices),) and set(m.meta) >= {"shift", "vertices"}
    assert "ring_pairs" not in m.meta
    assert m.meta.get("certified") is not None  # one ring: the certificate as before


@pytest.mark.parametrize("pair", ["o-B", "B-8", "%-o", "i-A", "o-o shifted", "window-ring"])
def test_contract_on_shapes_with_holes(pair):
    a, b = {"o-B": (glyph("o"), glyph("B")), "B-8": (glyph("B"), glyph("8")),
            "%-o": (glyph("%"), glyph("o")), "i-A": (glyph("i"), glyph("A")),
            "o-o shifted": (glyph("o"), glyph("o", x=3.0)),
            "window-ring": (window(), ring(5, 5, 5, 2))}[pair]
    m = growmorph.morph(a, b, method="linear")
    f = m.frames(21)
    assert f.shape == (21, m.n_vertices, 2)
    starts = [lo for lo, _ in m.rings]
    assert starts[0] == 0 and m.rings[-1][1] == m.n_vertices
    assert all(hi == nxt for (_, hi), nxt in zip(m.rings, starts[1:]))
    # exact ends: the even-odd region of the rings is the input, and so is geometry()
    for t, ref in ((0.0, a), (1.0, b)):
        assert region_error(even_odd(m, t), ref) < 1e-9, t
        assert region_error(m.geometry(t), ref) < 1e-9, t
    # every ring keeps its kind: exteriors counter-clockwise, holes clockwise (or collapsed)
    kinds = [p["kind"] for p in m.meta["ring_pairs"]]
    for t in np.linspace(0, 1, 11):
        frame = m.at(t)
        for kind, (lo, hi) in zip(kinds, m.rings):
            area = signed_area(frame[lo:hi])
            assert area >= -1e-12 if kind == "exterior" else area <= 1e-12, (t, kind)


def test_multi_ring_morphs_are_certified_like_one_ring():
    from growmorph.baselines.rings import first_invalid_time

    m = growmorph.morph(glyph("o"), glyph("B"), method="linear")
    assert len(m.rings) == 3
    sampled = first_invalid_time(m, 201)
    assert sampled is not None
    # the certificate finds the first crossing no later than the frames show it
    assert m.meta["certified"] is False
    assert sampled - 1 / 200 <= m.meta["first_invalid_t"] <= sampled + 1e-12
    moved = growmorph.morph(glyph("o"), glyph("o", x=3.0), method="linear")
    assert len(moved.rings) == 2 and moved.meta["certified"] is True


def test_pieces_pair_by_position_and_holes_with_holes():
    left, right = box(0, 0, 2, 2), box(10, 0, 13, 3)
    a = MultiPolygon([left, right])
    b = MultiPolygon([box(10.5, 0.5, 12.5, 2.5), box(0.2, 0.2, 2.2, 2.2)])  # listed the other way
    m = growmorph.morph(a, b, method="linear")
    assert [(p["source"], p["target"]) for p in m.meta["ring_pairs"]] == [(0, 1), (1, 0)]
    mid = m.geometry(0.5)
    assert mid.geom_type == "MultiPolygon" and len(mid.geoms) == 2  # nothing flies across
    # a hole pairs only with a hole: the window's four holes with the ring's one
    m = growmorph.morph(window(), ring(5, 5, 5, 2), method="linear")
    kinds = [(p["kind"], p["source"] is None, p["target"] is None) for p in m.meta["ring_pairs"]]
    assert kinds[0] == ("exterior", False, False)
    assert kinds.count(("hole", False, False)) == 1 and kinds.count(("hole", False, True)) == 3


def test_an_unpaired_piece_shrinks_into_its_pole_holes_and_all():
    donut = box(20, 0, 30, 10).difference(box(21, 1, 23, 3))  # its pole is far from the hole
    a = MultiPolygon([box(0, 0, 4, 4), donut])
    b = box(0.5, 0.5, 4.5, 4.5)
    m = growmorph.morph(a, b, method="linear")
    vanish = [k for k, p in enumerate(m.meta["ring_pairs"]) if p["target"] is None]
    assert len(vanish) == 2  # the donut's exterior and its hole
    pole = np.array(m.meta["ring_pairs"][vanish[0]]["point"])
    best = donut.boundary.distance(polylabel(donut, tolerance=1e-6))
    assert donut.contains(Point(pole))
    assert donut.boundary.distance(Point(pole)) >= best - 1e-3 * 30  # to the pole's tolerance
    # linear paths into one point: a homothety about it, factor 1 - t
    for t in (0.25, 0.5, 0.9):
        frame = m.at(t)
        for k in vanish:
            lo, hi = m.rings[k]
            start = m.at(0.0)[lo:hi]
            np.testing.assert_allclose(frame[lo:hi], pole + (1 - t) * (start - pole),
                                       atol=1e-12)
    lo, hi = m.rings[vanish[0]]
    assert np.ptp(m.at(1.0)[lo:hi], axis=0).max() == 0  # collapsed at t = 1
    assert region_error(m.geometry(1.0), b) < 1e-9


def test_a_hole_is_born_at_its_pole_and_opens():
    a = box(0, 0, 10, 10)
    b = window()
    m = growmorph.morph(a, b, method="linear")
    born = [k for k, p in enumerate(m.meta["ring_pairs"]) if p["source"] is None]
    assert len(born) == 4
    for k in born:
        lo, hi = m.rings[k]
        point = np.array(m.meta["ring_pairs"][k]["point"])
        np.testing.assert_array_equal(m.at(0.0)[lo:hi], np.broadcast_to(point, (hi - lo, 2)))
        hole = Polygon(m.at(1.0)[lo:hi])
        assert hole.contains(Point(point))
        assert Polygon(m.at(0.5)[lo:hi]).area == pytest.approx(hole.area / 4)
    assert m.geometry(0.0).equals(a) and len(m.geometry(0.5).interiors) == 4


def test_assignment_costs_do_not_depend_on_units():
    rings_a = [np.array(box(x, 0, x + 1, 1).exterior.coords)[:-1] for x in (0, 5)]
    rings_b = [np.array(box(x, 0, x + 1, 1).exterior.coords)[:-1] for x in (5.2, 0.3)]
    assert assign(rings_a, rings_b, 1.0) == [(0, 1), (1, 0)]
    assert assign([r * 1e6 for r in rings_a], [r * 1e6 for r in rings_b], 1e6) == [(0, 1), (1, 0)]
    assert assign(rings_a, [], 1.0) == []
    pairs = pair_rings(as_polygons(window()), as_polygons(box(0, 0, 10, 10)))
    assert [p.kind for p in pairs] == ["exterior"] + ["hole"] * 4


def test_rings_must_cut_the_vertices_into_slices():
    m = growmorph.morph(glyph("o"), glyph("B"), method="linear")
    from growmorph.morphs import PathMorph

    for bad in ([(0, 3)], [(0, 0), (0, m.n_vertices)], [(0, 5), (6, m.n_vertices)], "x"):
        with pytest.raises(InvalidOptionError, match="rings: expected"):
            PathMorph(m.source, m.target, m.paths, "linear", rings=bad)


@settings(max_examples=25, deadline=None)
@given(st.sampled_from(GLYPHS), st.sampled_from(GLYPHS), st.floats(-3, 3), st.floats(-3, 3),
       st.floats(0.5, 2.0))
def test_any_glyph_pair_has_exact_ends(ca, cb, dx, dy, scale):
    a, b = glyph(ca), glyph(cb, size=10 * scale, x=dx, y=dy)
    m = growmorph.morph(a, b, method="linear")
    assert region_error(even_odd(m, 0.0), a) < 1e-9
    assert region_error(even_odd(m, 1.0), b) < 1e-9
    n_rings = sum(1 + len(p.interiors) for g in (a, b) for p in getattr(g, "geoms", [g]))
    pairs = [p for p in m.meta["ring_pairs"] if p["source"] is not None and p["target"] is not None]
    assert len(m.rings) == n_rings - len(pairs)


def test_sampled_validity_finds_rings_that_cross():
    from growmorph.baselines.rings import first_invalid_time

    # a piece shrinking into its pole while the other moves a little: apart all the time
    a = MultiPolygon([box(0, 0, 1, 1), box(3, 0, 4, 1)])
    m = growmorph.morph(a, box(0.2, 0.2, 1.2, 1.2), method="linear")
    assert first_invalid_time(m) is None
    out = growmorph.morph(box(0, 0, 10, 10).difference(box(4, 4, 6, 6)),
                          MultiPolygon([box(0, 0, 10, 10).difference(box(4, 4, 6, 6))]),
                          method="linear")
    assert first_invalid_time(out) is None  # nothing moves
    m = growmorph.morph(box(0, 0, 4, 4).difference(box(1, 1, 2, 2)),
                        box(10, 0, 14, 4).difference(box(12, 1, 13, 2)), method="linear")
    assert first_invalid_time(m) is None  # hole and exterior travel together
    from growmorph.morphs import PathMorph
    from growmorph.paths import VertexPaths

    # a hand-made morph whose hole slides out through the exterior's edge
    ext = np.array([[0, 0], [4, 0], [4, 4], [0, 4]], float)
    hole = np.array([[1, 1], [1, 2], [2, 2], [2, 1]], float)
    start = np.vstack([ext, hole])
    end = np.vstack([ext, hole + [5, 0]])
    paths = VertexPaths(np.tile([0.0, 1.0], (8, 1)), np.stack([start, end], axis=1))
    bad = PathMorph(start, end, paths, "linear", rings=[(0, 4), (4, 8)])
    t = first_invalid_time(bad, 101)
    assert t == pytest.approx(0.4, abs=0.011)  # the hole's right side reaches x = 4 at t = 0.4
